# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
An ETA window [earliest, latest] for the arrival (issue #20: ``eta_window``).

A berth or a pilot booked for a window: the plan must arrive **by the
latest** (the required time of arrival of the voyage's objective,
``Voyage.required_s``) and **no earlier than the earliest**
(``required_s − window_s``).  :func:`plan` plans the voyage for its
objective by the latest (:func:`ship_routing.solve.objective.plan_voyage`);
when that plan would arrive before the earliest, the same route's speeds are
scheduled again for **least fuel arriving by the earliest**
(:func:`~ship_routing.solve.objective.schedule_route` with objective 'fuel'
and the earliest as the required time).  That is the optimum of every
objective under the window: for 'fuel' and 'cost' (fuel and charter × time
+ price × fuel are convex in the arrival time, so a minimum before the
earliest moves to it), and for 'time' the fastest arrival no earlier than
the earliest, sailed on the least fuel.  In calm water with P ∝ V³ and no
current that is the constant speed d/E (fuel c·d³/E², SPEC §11).

If even the least fuel regardless of time (the ship at its slowest
economical speeds, price of time λ = 0) arrives before the earliest, the
ship arrives then and **waits** off the port: ``route.options['wait_s']``
(the earliest less the arrival, else 0) says how long; the published ETAs
are those sailed.  ``route.options['eta_window_s']`` holds (earliest,
latest) in seconds after the departure.  The route itself is the
objective's (chosen by the latest), not chosen again for the earliest.
"""

import dataclasses
import math

#: An arrival this close (relative) before the earliest counts as on it: the speed schedule
#: meets a required time to its ARRIVAL_RTOL (1e-8) on the early side.
ON_TIME_RTOL = 1e-7


def plan(voyage, waves, start_xy, goal_xy, settings, **options):
    """Return the :class:`~ship_routing.solve.pipeline.Plan` of the voyage within its window."""
    from ship_routing.solve import objective
    from ship_routing.solve import pipeline
    result = objective.plan_voyage(voyage, waves, start_xy, goal_xy, settings, **options)
    if not voyage.window_s > 0.0:
        return result
    sea = pipeline.build_sea(voyage.ship_at(voyage.power_limit_kw), waves,
                             options.get('currents'), None, 0.0, options.get('chart_scale'),
                             wind=options.get('wind'))
    return dataclasses.replace(result, route=no_earlier(voyage, sea, result.route))


def _wait(earliest, arrival):
    """Return how long (s) an arrival waits for the earliest (0 within ON_TIME_RTOL)."""
    return 0.0 if arrival >= earliest * (1.0 - ON_TIME_RTOL) else earliest - arrival


def wait_s(voyage, arrival_s):
    """
    Return how long (s) a ship arriving ``arrival_s`` after departure waits for the window.

    0 without a window, on or after the earliest (within ``ON_TIME_RTOL``);
    NaN for an arrival that is not finite.
    """
    if not math.isfinite(arrival_s):
        return math.nan
    if not voyage.window_s > 0.0:
        return 0.0
    return _wait(voyage.required_s - voyage.window_s, arrival_s)


def to_the_earliest(voyage, sea, route, sched):
    """
    Return ``(schedule, wait_s, problem)``: ``sched`` of ``route`` made no earlier (module notes).

    ``sched`` a :class:`~ship_routing.solve.speed_schedule.SpeedSchedule`
    (or a route: anything with ``feasible``, ``travel_time_s`` and
    ``late_s``) of ``route`` (its ``xy`` and ``departure_time_s``) in
    ``sea``.  One that is late, not feasible, or on or after the earliest
    is kept (``schedule`` None); otherwise the route's speeds scheduled
    again for least fuel arriving by the earliest, None when that is
    refused (``problem`` says why) or not feasible.  ``wait_s`` how long
    the arrival then waits for the earliest.
    """
    from ship_routing.solve import objective
    earliest = voyage.required_s - voyage.window_s
    t = sched.travel_time_s
    if not (sched.feasible and math.isfinite(t)) or sched.late_s > 0.0 or \
            t >= earliest * (1.0 - ON_TIME_RTOL):
        return None, (_wait(earliest, t) if math.isfinite(t) else math.nan), None
    slow = dataclasses.replace(voyage, objective='fuel', required_s=earliest, window_s=0.0)
    try:
        slowed = objective.schedule_route(slow, sea, route)
    except ValueError as err:
        return None, earliest - t, str(err)
    if not slowed.feasible:
        return None, earliest - t, None
    return slowed, _wait(earliest, slowed.travel_time_s), None


def no_earlier(voyage, sea, route):
    """
    Return ``route`` sailed to arrive no earlier than the voyage's earliest (module notes).

    ``sea`` the :class:`~ship_routing.sea.motion.Sea` the route's speeds were
    scheduled in.  A route that is late, not feasible, or on or after the
    earliest keeps its speeds (:func:`to_the_earliest`).
    """
    from ship_routing.solve import objective
    window = (voyage.required_s - voyage.window_s, voyage.required_s)
    sched, wait, problem = to_the_earliest(voyage, sea, route, route)
    if sched is None:
        warnings = tuple(route.warnings) if problem is None else tuple(route.warnings) + (
            f'eta_window: not slowed to the earliest: {problem}',)
        return dataclasses.replace(route, options=dict(route.options, eta_window_s=window,
                                                       wait_s=wait), warnings=warnings)
    slowed = objective.with_schedule(
        route, sched, 'eta_window: slowed for least fuel to arrive no earlier than the '
        'earliest')
    # The voyage's own objective and latest arrival stay what the route reports.
    return dataclasses.replace(slowed, objective=route.objective, required_s=route.required_s,
                               late_s=0.0 if math.isfinite(route.required_s) else math.nan,
                               earliest_s=route.earliest_s,
                               options=dict(route.options, eta_window_s=window, wait_s=wait))

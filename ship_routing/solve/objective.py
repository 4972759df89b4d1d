# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
What a plan minimises: time at a power setting, fuel for a required arrival, or cost (issue #20).

A :class:`Voyage` names the ship's
:class:`~ship_routing.sea.performance.ShipPerformance`, the ``objective``
('time' | 'fuel' | 'cost'), the time allowed ``required_s`` (an RTA less the
departure), the power limit, the voyage's wave period and, for 'cost', the
charter rate (USD/day) and the fuel price (USD/t).

:func:`plan_voyage` plans the **route** with the time-optimal planner of
:func:`ship_routing.solve.pipeline.plan` (global search with time as state,
then the corridor optimiser) at a power setting
(:class:`~ship_routing.sea.performance.PowerSetting`) and the **speed on every
leg** with :func:`ship_routing.solve.speed_schedule.schedule` (a price of
time λ found by bisection to meet the RTA):

1. the fastest route at ``max_power_kw`` (the MCR by default), its
   schedule for the objective (for 'time' every leg at its greatest speed);
2. for 'fuel' and 'cost', the route of least fuel + λ·time with the speed
   a control at every point of the global search and the corridor
   optimiser (:mod:`ship_routing.solve.fuel_route`, λ the first schedule's
   price of time), scheduled again; kept when it is on time and better;
3. the route again at the first schedule's mean power P̄ (at a constant
   power the fuel is F(P̄)·T, so the least-time route at P̄ burns least fuel
   among constant-power voyages of its duration, and it arrives near the
   RTA), scheduled again; the better wins.  In a static sea only when the
   joint route did not beat the fastest: the joint route then minimises
   over routes and speeds together what this one minimises over routes at
   one power (on Hamilton's sea the two burnt the same to 2e-6).  In a sea
   that changes with time the joint route's search keeps a clock that is
   only approximately the ship's, so this route is planned first and the
   joint one (at the better schedule's λ) after it, as candidates both
   (off Ushant at 1.3·T0 the joint route at the fastest schedule's λ alone
   burnt 0.024 % more than this order).

When the RTA cannot be met the fastest route is kept, sailed at the power
limit, and the route's ``late_s`` and warnings say how late; an RTA at the
earliest arrival, within the schedule's arrival tolerance
(:func:`ship_routing.solve.speed_schedule.arrival_tolerance_s`), is met by
that fastest route and schedule.  With IMO
avoid rules (``safety``) the route's speed model and every leg's speed keep
out of the circular's regions.
"""

import dataclasses
import math

import numpy as np

from ship_routing.sea.performance import PowerSetting, ShipPerformance
from ship_routing.solve import speed_schedule
from ship_routing.solve.errors import ErrorCode, PlanningError
from ship_routing.validation import positive

OBJECTIVES = speed_schedule.OBJECTIVES
#: A second route is planned when the mean power is below the limit by this fraction.
REPLAN_MARGIN = 1e-3


@dataclasses.dataclass(frozen=True)
class Voyage:
    """
    The ship and what its plan minimises (module notes); SI, times relative to the departure.

    ``performance`` a :class:`ShipPerformance`; ``objective`` 'time' |
    'fuel' | 'cost'; ``required_s`` the time allowed from departure to
    arrival (NaN: none; required by 'fuel'); ``max_power_kw`` the power
    limit (None: the MCR); ``wave_period_s`` the voyage's Tp (needed when the
    ship has an added-resistance model); ``charter_usd_per_day`` and
    ``fuel_usd_per_t`` for 'cost'; ``window_s`` the width of an ETA window
    (s, >= 0): the plan arrives by ``required_s`` and no earlier than
    ``required_s − window_s`` (:mod:`ship_routing.solve.arrival_window`);
    ``safety`` a :class:`~ship_routing.sea.imo_avoidance.SafetyRules` (or
    None) whose avoid rules bound the route's speed model and every leg's
    scheduled speed (IMO MSC.1/Circ.1228).
    """

    performance: object
    objective: str = 'time'
    required_s: float = math.nan
    max_power_kw: float = None
    wave_period_s: float = None
    charter_usd_per_day: float = None
    fuel_usd_per_t: float = None
    window_s: float = 0.0
    safety: object = None

    def __post_init__(self):
        """Refuse a bad objective, time, power or price, naming it."""
        if not isinstance(self.performance, ShipPerformance):
            raise ValueError(f'performance must be a ShipPerformance (a ship file), got '
                             f'{self.performance!r}')
        if self.objective not in OBJECTIVES:
            raise ValueError(f'objective must be one of {list(OBJECTIVES)}, got '
                             f'{self.objective!r}')
        req = float(self.required_s)
        if not math.isnan(req) and not (math.isfinite(req) and req > 0.0):
            raise ValueError(f'arrive_by must be after the departure, got {req!r} s after it')
        if self.objective == 'fuel' and math.isnan(req):
            raise ValueError('objective fuel needs arrive_by (a required time of arrival), '
                             'got none')
        if self.objective == 'cost':
            for key in ('charter_usd_per_day', 'fuel_usd_per_t'):
                if getattr(self, key) is None:
                    raise ValueError(f'objective cost needs {key}, got none')
                positive(key, getattr(self, key))
        if self.max_power_kw is not None:
            p = positive('max_power_kw', self.max_power_kw)
            if p > self.performance.mcr_kw:
                raise ValueError(f"max_power_kw = {p!r} is above the ship's mcr_kw = "
                                 f'{self.performance.mcr_kw!r}')
        if self.wave_period_s is not None:
            positive('wave_period_s', self.wave_period_s)
        win = float(self.window_s)
        if not (math.isfinite(win) and win >= 0.0):
            raise ValueError(f'eta_window must run from the earliest to the latest arrival, '
                             f'got a width of {win!r} s')
        if win > 0.0 and not (math.isfinite(req) and win <= req):
            raise ValueError(f'eta_window needs its earliest arrival no earlier than the '
                             f'departure, got {req - win!r} s after it')

    @property
    def power_limit_kw(self):
        """Return the power limit (kW): ``max_power_kw`` or the MCR."""
        return float(self.performance.mcr_kw if self.max_power_kw is None
                     else self.max_power_kw)

    def ship_at(self, power_kw):
        """Return the :class:`PowerSetting` speed model at ``power_kw`` (with the avoid rules)."""
        model = PowerSetting(self.performance, power_kw, tp_s=self.wave_period_s)
        return model if self.safety is None else self.safety.limit(model)

    def avoidance(self):
        """Return the :class:`~ship_routing.sea.imo_avoidance.Avoidance` of the rules, or None."""
        if self.safety is None or not self.safety.avoided:
            return None
        return self.ship_at(self.power_limit_kw)

    def value(self, sched):
        """Return the objective's value of a schedule (s, kg or USD; lower is better)."""
        if self.objective == 'time':
            return sched.travel_time_s
        if self.objective == 'fuel':
            return sched.fuel_kg_total
        return (self.charter_usd_per_day * sched.travel_time_s / 86400.0
                + self.fuel_usd_per_t * sched.fuel_kg_total / 1000.0)


def route_value(route):
    """
    Return a sort key of a planned route by its own objective: on time first, then its value.

    'time': the travel time; 'fuel': (late, fuel); 'cost': (late, charter ×
    time + fuel price × fuel) with the prices in ``route.options['cost']``.
    Routes without a ship model sort by travel time.
    """
    objective = getattr(route, 'objective', 'time')
    if objective == 'time' or getattr(route, 'water_speed_ms', None) is None:
        return (False, route.travel_time_s)
    late = bool(route.late_s > 0.0)
    if objective == 'fuel':
        return (late, route.fuel_kg)
    charter, price = route.options.get('cost', (math.nan, math.nan))
    return (late, charter * route.travel_time_s / 86400.0 + price * route.fuel_kg / 1000.0)


def at_departure(voyage, arrive_by_s, departure_time_s):
    """Return ``voyage`` with the time allowed from ``departure_time_s`` to ``arrive_by_s``."""
    if voyage is None or arrive_by_s is None or not math.isfinite(arrive_by_s):
        return voyage
    required = float(arrive_by_s - departure_time_s)
    # An ETA window's earliest arrival already past at this departure binds nothing.
    return dataclasses.replace(voyage, required_s=required,
                               window_s=min(voyage.window_s, max(required, 0.0)))


def schedule_route(voyage, sea, route, price_guess=None):
    """Return the :class:`~ship_routing.solve.speed_schedule.SpeedSchedule` of a route."""
    return speed_schedule.schedule(
        voyage.performance, sea, route.xy, objective=voyage.objective,
        required_s=voyage.required_s, departure_time_s=route.departure_time_s,
        max_power_kw=voyage.power_limit_kw, wave_period_s=voyage.wave_period_s,
        charter_usd_per_day=voyage.charter_usd_per_day, fuel_usd_per_t=voyage.fuel_usd_per_t,
        avoidance=voyage.avoidance(), price_guess=price_guess)


def with_schedule(route, sched, note=''):
    """Return ``route`` sailed at the schedule's speeds: ETAs, speeds, fuel (a new Route)."""
    warnings = tuple(route.warnings)
    message = route.message
    if sched.message:
        message += '; speeds: ' + sched.message
    if note:
        message += '; ' + note
    if math.isfinite(sched.late_s) and sched.late_s > 0.0 or not sched.feasible:
        warnings += (sched.message,)
    ok = route.feasible and sched.feasible
    return dataclasses.replace(
        route, eta_s=sched.eta_s.copy(), ground_speed_ms=sched.ground_speed_ms.copy(),
        heading=np.append(sched.heading, sched.heading[-1]),
        travel_time_s=sched.travel_time_s if ok else math.inf, feasible=ok,
        success=route.success and ok, message=message, warnings=warnings,
        water_speed_ms=sched.water_speed_ms.copy(), power_kw=sched.power_kw.copy(),
        leg_fuel_kg=sched.fuel_kg.copy(),
        fuel_kg=sched.fuel_kg_total, co2_kg=sched.co2_kg, objective=sched.objective,
        required_s=sched.required_s, late_s=sched.late_s,
        earliest_s=sched.earliest_s)


def plan_voyage(voyage, waves, start_xy, goal_xy, settings, **options):
    """
    Return the :class:`~ship_routing.solve.pipeline.Plan` of a voyage's objective (module notes).

    Arguments as :func:`ship_routing.solve.pipeline.plan` (its ``ship`` is
    the voyage's power setting); the plan's route carries
    ``water_speed_ms``, ``power_kw`` per leg, ``fuel_kg``, ``co2_kg``,
    ``objective``, ``required_s``, ``late_s`` and ``earliest_s``.
    """
    from ship_routing.solve import pipeline
    limit = voyage.power_limit_kw
    try:
        ship = voyage.ship_at(limit)
    except ValueError as err:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'ship refused: {err}') from None
    fast = pipeline.plan(ship, waves, start_xy, goal_xy, settings, **options)
    sea = pipeline.build_sea(ship, waves, options.get('currents'), None, 0.0,
                             options.get('chart_scale'), wind=options.get('wind'))
    try:
        first = schedule_route(voyage, sea, fast.route)
    except ValueError as err:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'speed schedule refused: {err}') \
            from None
    head = 'route: the fastest at %.6g kW' % limit
    best, best_sched, note = fast, first, head
    if voyage.objective == 'time' or not first.feasible or first.late_s > 0.0 or \
            math.isinf(first.price_kg_per_s):
        pass                    # late, infeasible or the fastest schedule: nothing to trade
    elif speed_schedule.time_dependent(sea):
        # In a changing sea the joint route's clock is approximate: both candidates.
        best, best_sched, note = _mean_power(voyage, sea, fast, first, head, waves, start_xy,
                                             goal_xy, settings, options)
        best, best_sched, note = _joint(voyage, sea, best, best_sched, note, waves, start_xy,
                                        goal_xy, settings, options)
    else:
        best, best_sched, note = _joint(voyage, sea, best, best_sched, note, waves, start_xy,
                                        goal_xy, settings, options)
        if best is fast:
            best, best_sched, note = _mean_power(voyage, sea, fast, first, note, waves,
                                                 start_xy, goal_xy, settings, options)
    route = with_schedule(best.route, best_sched, note)
    if voyage.objective == 'cost':
        route = dataclasses.replace(route, options=dict(
            route.options, cost=(voyage.charter_usd_per_day, voyage.fuel_usd_per_t)))
    return dataclasses.replace(best, route=route)


def _mean_power(voyage, sea, fast, first, note, waves, start_xy, goal_xy, settings, options):
    """
    Return (plan, schedule, note): the least-time route at the first schedule's mean power.

    Planned when that power is below the limit by ``REPLAN_MARGIN``,
    scheduled for the objective and kept when it is on time and better
    than the fastest route's schedule ``first``.
    """
    from ship_routing.solve import pipeline
    limit = voyage.power_limit_kw
    mean = first.mean_power_kw if first.feasible else math.nan
    if not (math.isfinite(mean) and mean < limit * (1.0 - REPLAN_MARGIN)):
        return fast, first, note
    try:
        slow = pipeline.plan(voyage.ship_at(mean), waves, start_xy, goal_xy, settings,
                             **options)
        second = schedule_route(voyage, sea, slow.route, first.price_kg_per_s)
    except (PlanningError, ValueError) as err:
        return fast, first, note + ('; the route at the mean power %.6g kW was not planned: %s'
                                    % (mean, err))
    if second.feasible and not second.late_s > 0.0 and \
            voyage.value(second) < voyage.value(first):
        head = 'route: the fastest at %.6g kW' % limit
        return slow, second, ('route: the fastest at the mean power %.6g kW (%.4g %% less than '
                              'on the fastest route at %.6g kW)'
                              % (mean, 100.0 * (1.0 - voyage.value(second) / voyage.value(first)),
                                 limit)) + note[len(head):]
    return fast, first, note + '; the route at the mean power %.6g kW was not better' % mean


def _joint(voyage, sea, best, best_sched, note, waves, start_xy, goal_xy, settings, options):
    """
    Return (plan, schedule, note): the route of least fuel + λ·time if it beats ``best``.

    λ is the best schedule's price of time (:mod:`ship_routing.solve.fuel_route`:
    speed as a control in the global search and the corridor optimiser); the
    route found is scheduled exactly and kept when it is on time and better.
    Not planned after a schedule that is late, infeasible, burns nothing or
    has no finite λ.
    """
    from ship_routing.solve import fuel_route
    if not (best_sched.feasible and not best_sched.late_s > 0.0
            and math.isfinite(best_sched.price_kg_per_s) and best_sched.fuel_kg_total > 0.0):
        return best, best_sched, note
    try:
        joint = fuel_route.plan_priced(voyage, best_sched, waves, start_xy, goal_xy, settings,
                                       options, voyage.avoidance())
        sched = schedule_route(voyage, sea, joint.route, best_sched.price_kg_per_s)
    except (PlanningError, ValueError) as err:
        return best, best_sched, note + '; the joint route and speed were not planned: %s' % err
    if sched.feasible and not sched.late_s > 0.0 and \
            voyage.value(sched) < voyage.value(best_sched):
        return joint, sched, note + ('; route and speeds jointly at the price of time %.6g kg/s '
                                     '(%.4g %% less)' % (best_sched.price_kg_per_s, 100.0 * (
                                         1.0 - voyage.value(sched) / voyage.value(best_sched))))
    return best, best_sched, note + '; the joint route and speed were not better'

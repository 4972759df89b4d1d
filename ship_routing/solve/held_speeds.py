# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A published plan sailed as is through another sea: its route and its speed on every leg held.

A plan for a required arrival publishes, beside its waypoints, the speed
through water on every leg (``speed_kn`` per waypoint, the spacing of the
ETAs).  A ship that sails that plan without re-timing it holds the route
and each leg's speed through water (the speed log's reading, what the
engine's setting was chosen for) whatever sea it meets; its arrival and
fuel are then the sea's to decide.  :func:`hold` prices that: every leg at
its planned water speed V_k through ``sea``, with the speed schedule's own
formulas (:mod:`ship_routing.solve.speed_schedule`: the leg's course held,
speed made good G = √(V² − c⊥²) + c∥, brake power of the ship's balance at
the leg's Gauss–Legendre nodes, fuel SFOC·P over the leg's time), in a sea
that changes with time at the node times of the held speeds (a fixed point,
as the schedule's, to ``TIME_TOL_S``).

Held, not forced: where the sea does not let the ship make a leg's planned
speed (more than the power limit, or an IMO avoid rule, at a node; or,
below, no headway against the current or less than the SFOC curve's least
load) the leg is sailed at the nearest speed it allows, its greatest or its
least, as a ship at its power limit or its least steerage does; how many
legs were not held is reported (``not_held``), nothing is clipped silently.

Closed form (tests): calm water, P ∝ V³ (P = k·V³), a uniform current c
along the track: time d/(V + c) and fuel SFOC·k·V³·d/(V + c).
"""

import dataclasses
import math

import numpy as np

from ship_routing.solve import speed_schedule as ss
from ship_routing.validation import count


@dataclasses.dataclass(frozen=True)
class Held:
    """
    A plan's speeds held through a sea: ``schedule`` and how many legs were not held.

    ``schedule`` a :class:`~ship_routing.solve.speed_schedule.SpeedSchedule`
    (objective 'held': ``water_speed_ms`` the speeds sailed, ``late_s`` on
    ``required_s`` as a schedule's, ``price_kg_per_s`` NaN); ``not_held`` the
    number of legs sailed at another speed than planned (module notes).
    """

    schedule: object
    not_held: int


def sail(performance, sea, xy, water_speed_ms, *, departure_time_s=0.0, required_s=math.nan,
         max_power_kw=None, wave_period_s=None, avoidance=None,
         quadrature=ss.DEFAULT_QUADRATURE):
    """
    Return the :class:`Held` of the polyline ``xy`` (N+1, 2) at ``water_speed_ms`` (N,) per leg.

    Arguments as :func:`ship_routing.solve.speed_schedule.schedule`
    (``required_s`` only to say how late; ``max_power_kw`` default the MCR).
    """
    xy = np.asarray(xy, dtype=float)
    planned = np.asarray(water_speed_ms, dtype=float)
    n = xy.shape[0] - 1
    if planned.shape != (n,) or not np.all(np.isfinite(planned) & (planned > 0.0)):
        raise ValueError(f'water_speed_ms must hold one positive speed per leg ({n}), got '
                         f'{planned!r}')
    max_power_kw = performance.mcr_kw if max_power_kw is None else float(max_power_kw)
    q = count('quadrature', quadrature)
    times = np.full((n, q), float(departure_time_s))
    changing = ss.time_dependent(sea)
    for _ in range(ss.MAX_TIME_PASSES):
        legs = ss.Legs.at(performance, sea, xy, times, wave_period_s, max_power_kw, avoidance,
                          q)
        lo, hi, ok = legs.speed_range()
        v = np.where(ok, np.clip(planned, lo, hi), planned)
        t_leg = legs.price(v, 0.0)[1]
        if not (changing and np.all(np.isfinite(t_leg))):
            break
        new = ss.node_times(departure_time_s, t_leg, q)
        moved = float(np.max(np.abs(new - times)))
        times = new
        if moved <= ss.TIME_TOL_S:
            break
    required_s = float(required_s)
    tol_s = ss.arrival_tolerance_s(sea, required_s) if math.isfinite(required_s) else 0.0
    sched = legs.schedule(v, ok, hi, 'held', required_s=required_s, tol_s=tol_s)
    not_held = int(np.sum(ok & (v != planned)))
    message = sched.message if not sched.feasible else (
        'the planned speed through water held on every leg' if not not_held else
        f'{not_held} of {n} legs not at their planned speed through water (the power limit, '
        f'an avoid rule, no headway or the least load)')
    if sched.feasible and sched.late_s > 0.0:
        message += f'; {sched.late_s / 3600.0:.2f} h late'
    return Held(dataclasses.replace(sched, message=message), not_held)


def hold(voyage, sea, route):
    """
    Return the :class:`Held` of a planned ``route`` sailed through ``sea`` at its own speeds.

    ``voyage`` the :class:`~ship_routing.solve.objective.Voyage` the route
    was planned for (the ship, power limit, wave period, avoid rules and
    the required arrival); ``route`` its ``xy``, ``water_speed_ms`` and
    ``departure_time_s``.
    """
    return sail(voyage.performance, sea, route.xy, route.water_speed_ms,
                departure_time_s=route.departure_time_s, required_s=voyage.required_s,
                max_power_kw=voyage.power_limit_kw, wave_period_s=voyage.wave_period_s,
                avoidance=voyage.avoidance())


__all__ = ['Held', 'hold', 'sail']

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
What IMO MSC.1/Circ.1228's rules did on a planned route, leg by leg (issue #21's reports).

:func:`route_events` judges each leg at its midpoint and mid-time
(:func:`ship_routing.sea.adverse_weather.assess_route`):

* ``warn``: the phenomenon may occur at the speed and heading planned (a
  ship file's voyage: its speed schedule's, leg by leg);
* ``avoid``: it would occur at the speed the ship makes there without the
  rule (the same heading, :class:`~ship_routing.sea.imo_avoidance.Avoidance`'s
  bare model) and the ship slowed out of it; the leg's cost is the time it
  takes as planned less the time it takes without the rule, both sailed
  (:func:`ship_routing.solve.voyage.sail`) along the same track.

A route that turned away from a region instead of slowing shows no event on
its legs: what turning cost is the route with the rule against the route
without it (``ship-routing plan --explain``).

:func:`zone_costs` is what each penalty zone charged the route (its true
n mi inside and the hours paid, :mod:`ship_routing.sea.zone_penalty`), and
:func:`batch_safety` the one-row summary the batch tables show.
"""

import copy
from dataclasses import asdict, dataclass
import math

import numpy as np

from ship_routing.sea import adverse_weather as aw
from ship_routing.sea.imo_avoidance import Avoidance
from ship_routing.units import HOUR_S, NM_M


@dataclass(frozen=True)
class SafetyEvent:
    """
    One phenomenon on one leg: ``waypoint`` the leg leaving it, ``rule`` 'avoid' or 'warn'.

    ``speed_kn`` through the water as planned, ``free_speed_kn`` without the
    avoid rules on the same heading, ``encounter_deg`` α, ``encounter_period_s``
    T_E as planned, ``cost_s`` the time the slowing cost on the leg (0 for warn).
    """

    waypoint: int
    phenomenon: str
    rule: str
    speed_kn: float
    free_speed_kn: float
    encounter_deg: float
    encounter_period_s: float
    cost_s: float

    def to_dict(self):
        """Return the event as plain JSON values (hours for the cost)."""
        out = asdict(self)
        out['cost_h'] = out.pop('cost_s') / 3600.0
        return out

    def text(self):
        """Return the navigator's one-line note."""
        name = self.phenomenon.replace('_', ' ')
        if self.rule == 'warn':
            return 'WARNING %s may occur (%.1f kn, α %03.0f°, T_E %.1f s)' % (
                name, self.speed_kn, self.encounter_deg, self.encounter_period_s)
        return 'avoided %s: slowed %.1f -> %.1f kn (+%.2f h)' % (
            name, self.free_speed_kn, self.speed_kn, self.cost_s / 3600.0)


def free_sea(sea):
    """Return a copy of ``sea`` whose ship has no avoid rules (``sea`` when it has none)."""
    if not isinstance(sea.ship, Avoidance):
        return sea
    free = copy.copy(sea)               # every other part of the medium as it was
    free.ship = sea.ship.model
    return free


def route_events(sea, route, rules):
    """
    Return the :class:`SafetyEvent` tuple of ``route`` planned through ``sea`` (by waypoint).

    ``rules`` a :class:`~ship_routing.sea.imo_avoidance.SafetyRules` (None:
    no events); ``sea`` the medium the route was planned in (its ship an
    :class:`~ship_routing.sea.imo_avoidance.Avoidance` when a rule is avoid).
    """
    if rules is None or not (rules.avoided or rules.warned):
        return ()
    planned = aw.assess_route(sea, route, rules.ship, rules.margins)
    waves_up = aw.above(planned.hs_m, rules.min_hs_m)       # the gate as Avoidance's
    events = []
    for name in rules.warned:
        for k in np.flatnonzero(getattr(planned.assessment, name) & waves_up):
            events.append(_event(k, name, 'warn', planned, planned, 0.0))
    free = free_sea(sea)
    if rules.avoided and free is not sea:
        # What the rule did to the ship's speed: its capped full speed against the free one
        # (a speed schedule's slower legs are the schedule's choice, not the rule's).
        if getattr(route, 'water_speed_ms', None) is not None:
            planned = aw.assess_route(sea, route, rules.ship, rules.margins, scheduled=False)
        unlimited = aw.assess_route(free, route, rules.ship, rules.margins, scheduled=False)
        slowed = planned.speed_kn < unlimited.speed_kn * (1.0 - 1e-7)
        cost = _leg_costs(sea, free, route) if slowed.any() else None
        for name in rules.avoided:
            for k in np.flatnonzero(getattr(unlimited.assessment, name) & slowed & waves_up):
                events.append(_event(k, name, 'avoid', planned, unlimited, float(cost[k])))
    events.sort(key=lambda e: (e.waypoint, aw.PHENOMENA.index(e.phenomenon)))
    return tuple(events)


def _event(k, name, rule, planned, unlimited, cost_s):
    """Return the event of leg ``k``."""
    return SafetyEvent(
        waypoint=int(k), phenomenon=name, rule=rule, speed_kn=float(planned.speed_kn[k]),
        free_speed_kn=float(unlimited.speed_kn[k]),
        encounter_deg=float(planned.encounter_deg[k]),
        encounter_period_s=float(planned.assessment.encounter_period_s[k]), cost_s=cost_s)


def _leg_costs(sea, free, route):
    """Return each leg's sailed time in ``sea`` less its time in ``free`` (s), same track."""
    from ship_routing.solve import voyage
    times = []
    for medium in (sea, free):
        sailed = voyage.sail(medium, route.xy, departure_time_s=route.departure_time_s,
                             case=route.case)
        times.append(np.asarray(sailed.leg_time_s, dtype=float))
    cost = times[0] - times[1]
    return np.where(np.isfinite(cost), cost, math.inf)


def leg_notes(events, n_waypoints):
    """Return one note per waypoint: its events' texts joined ('' where none)."""
    notes = [[] for _ in range(n_waypoints)]
    for e in events:
        notes[e.waypoint].append(e.text())
    return ['; '.join(n) for n in notes]


def summary(events, rules, zones=None):
    """
    Return the JSON summary: the rules, the events and what slowing cost (h, each leg once).

    ``zones`` (:func:`zone_costs`) adds ``zones``: each penalty zone's n mi inside
    and hours paid.
    """
    out = {
        'rules': None if rules is None else dict(rules.rules),
        'events': [e.to_dict() for e in events],
        'avoided_cost_h': sum({e.waypoint: e.cost_s for e in events
                               if e.rule == 'avoid'}.values()) / 3600.0,
    }
    if zones is not None:
        out['zones'] = list(zones)
    return out


def diagnostic_values(events, rules, wave_period=True):
    """
    Return the flat values a status message carries (``/diagnostics``, issue #21).

    ``safety_rules`` (the rules on, '' for none), ``safety_events``,
    ``safety_avoided_cost_h``, ``safety_roll_period_s`` (the roll period
    judged with, measured or estimated) and one ``safety_wpNNN`` per waypoint with
    events (their texts); ``safety_note`` when a rule needs the waves' period
    and ``wave_period`` is False (those rules judged nothing).
    """
    if rules is None:
        return {'safety_rules': '', 'safety_events': 0, 'safety_avoided_cost_h': 0.0}
    from ship_routing.sea.imo_avoidance import NEED_PERIOD
    out = {'safety_rules': ', '.join('%s %s' % (n, r) for n, r in rules.rules.items()
                                     if r != 'off'),
           'safety_events': len(events),
           'safety_avoided_cost_h': summary(events, rules)['avoided_cost_h']}
    if rules.ship.roll_period_s is not None:
        out['safety_roll_period_s'] = float(rules.ship.roll_period_s)
    blind = [n for n in NEED_PERIOD if rules.rules[n] != 'off']
    if blind and not wave_period:
        out['safety_note'] = ('the wave_field has no period (tp): %s judged nothing'
                              % ', '.join(blind))
    notes = leg_notes(events, max((e.waypoint for e in events), default=-1) + 1)
    out.update(('safety_wp%03d' % k, text) for k, text in enumerate(notes) if text)
    return out


def zone_costs(penalty, route, chart_scale=None):
    """
    Return what each penalty zone charged ``route``: ``[{zone, inside_nm, paid_h}]``.

    ``penalty`` a :class:`~ship_routing.sea.zone_penalty.ZonePenalty` (None:
    ``[]``), priced as the planner priced it: the true length of each leg
    inside each zone (``∫ ds / k`` with the chart's scale ``chart_scale``)
    times its rate.
    """
    if penalty is None:
        return []
    xy = np.asarray(route.xy, dtype=float)
    inside = penalty.inside_m(xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1],
                              chart_scale).sum(axis=0)
    return [{'zone': name, 'inside_nm': float(m) / NM_M, 'paid_h': float(m) * rate / HOUR_S}
            for name, m, rate in zip(penalty.names, inside, penalty.rates)]


def zone_values(costs):
    """Return the status values of :func:`zone_costs`: total hours and one line of text."""
    if not costs:
        return {}
    return {'zone_penalty_h': sum(c['paid_h'] for c in costs),
            'zone_penalties': '; '.join('%s: %.1f n mi inside, %.2f h' % (
                c['zone'], c['inside_nm'], c['paid_h']) for c in costs)}


def batch_safety(events, rules, costs):
    """
    Return a batch row's safety summary (None when no rule and no penalty zone is on).

    ``avoided`` the number of avoid events and ``avoided_cost_h`` what
    slowing cost (:func:`summary`), ``warnings`` the number of warn events,
    ``zones`` :func:`zone_costs`; ``text`` all of it in one table cell.
    """
    if (rules is None or not (rules.avoided or rules.warned)) and not costs:
        return None
    cost_h = summary(events, rules)['avoided_cost_h']
    avoided = sum(e.rule == 'avoid' for e in events)
    warned = sum(e.rule == 'warn' for e in events)
    parts = []
    if rules is not None and rules.avoided:
        parts.append('avoided %d (+%.2f h)' % (avoided, cost_h))
    if rules is not None and rules.warned:
        parts.append('warn %d' % warned)
    parts.extend('%s %.2f h' % (c['zone'], c['paid_h']) for c in costs)
    return {'avoided': avoided, 'avoided_cost_h': cost_h, 'warnings': warned,
            'zones': costs, 'text': ', '.join(parts)}


def plan_values(ship, waves, route, rules, currents=None, land=None, min_speed_ms=0.0,
                chart_scale=None, penalty=None, wind=None):
    """
    Return :func:`diagnostic_values` of a route planned by the pipeline from these fields.

    With ``penalty`` zones, also :func:`zone_values` (``zone_penalty_h``, ``zone_penalties``).
    """
    zones = zone_values(zone_costs(penalty, route, chart_scale))
    if rules is None:
        return {**diagnostic_values((), None), **zones}
    from ship_routing.solve import pipeline
    sea = pipeline.build_sea(ship, waves, currents, land, min_speed_ms, chart_scale, wind=wind)
    return {**diagnostic_values(route_events(sea, route, rules), rules,
                                getattr(waves, 'tp', None) is not None), **zones}

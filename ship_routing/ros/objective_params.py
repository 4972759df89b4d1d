# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route planner's ship file and objective, from parameters (issue #20).

The keys of a scenario (:mod:`ship_routing.files.objectives`) as node
parameters: ``ship.file`` (a YAML ship file, :mod:`ship_routing.files.ship_file`;
empty: Hamilton's ``ship.model``), ``ship.power_kw`` (the power limit, 0: the
file's ``mcr_kw``), ``ship.wave_period_s`` (the voyage's T_p, 0: the
wave_field's own ``tp``, the median along the chord,
:mod:`ship_routing.sea.wave_period`), ``objective`` (time | fuel | cost),
``arrive_by`` (ISO 8601 UTC, empty: none), ``eta_window`` ([EARLIEST,
LATEST], both empty: none; instead of ``arrive_by``,
:mod:`ship_routing.solve.arrival_window`), ``cost.charter_usd_per_day`` and
``cost.fuel_usd_per_t`` (0: not given; both needed by ``cost``).

:func:`check` says why values cannot be used ('' when they can; the ship file
is read once per path and modification time); :func:`voyage` returns the
:class:`~ship_routing.solve.objective.Voyage` of a plan at its departure
(every plan: replans and ``plan_route``, which has no field for them);
:func:`diagnostic_values` the plan's fuel, CO₂, mean speed and power (nautical,
as the other diagnostics) and :func:`speed_per_pose` the speed through water
on the leg that leaves each pose (m/s).
"""

import datetime as dt
import functools
import math

import numpy as np
from ship_routing.ros import hazard_params
from ship_routing.ros.params import Spec
from ship_routing.units import ms_to_kn
from ship_routing.units import s_to_h

#: The objectives (ship_routing.solve.speed_schedule.OBJECTIVES, without importing scipy).
OBJECTIVES = ('time', 'fuel', 'cost')

PARAMETERS = (
    Spec('ship.file', '', 'A YAML ship file (issue #20: calm_power_kw, mcr_kw, sfoc_g_per_kwh, '
         'fuel, particulars; absolute or relative to the working directory): the ship is '
         'its speed-power-fuel model at ship.power_kw, planned for objective. Empty: '
         'ship.model.'),
    Spec('ship.power_kw', 0.0, "Power limit with ship.file (kW; 0: the file's mcr_kw).",
         0.0, 1.0e6),
    Spec('ship.wave_period_s', 0.0, "The voyage's wave period T_p for the file's added "
         "resistance (s; 0: the wave_field's tp, the median along the chord at the ship's "
         'calm-water speed).', 0.0, 30.0),
    Spec('objective', 'time', 'With ship.file: time (least time at ship.power_kw), fuel '
         '(least fuel arriving by arrive_by or eta_window) or cost (cost.charter_usd_per_day '
         '* time + cost.fuel_usd_per_t * fuel).', choices=OBJECTIVES),
    Spec('arrive_by', '', 'Required time of arrival, ISO 8601 UTC (e.g. '
         '2026-01-25T06:00:00Z); empty: none. Needs ship.file.'),
    Spec('eta_window', ['', ''], 'Arrival window [EARLIEST, LATEST] ISO 8601 UTC, instead of '
         'arrive_by: by LATEST, and no earlier than EARLIEST (slowing for least fuel, or '
         "waiting); ['', '']: none. Needs ship.file."),
    Spec('cost.charter_usd_per_day', 0.0, 'Charter rate (USD/day; 0: not given) for '
         'objective cost.', 0.0, 1.0e9),
    Spec('cost.fuel_usd_per_t', 0.0, 'Fuel price (USD/t; 0: not given) for objective cost.',
         0.0, 1.0e9),
)
#: The parameters this module reads.
NAMES = tuple(spec.name for spec in PARAMETERS)

#: The diagnostic values a plan with a ship file adds (NaN or '' without one).
DIAGNOSTIC_KEYS = ('objective', 'fuel_t', 'co2_t', 'mean_speed_kn', 'mean_power_kw',
                   'arrive_by_utc', 'late_h', 'earliest_arrival_h', 'eta_window_utc', 'wait_h',
                   'wave_period_s')


@functools.lru_cache(maxsize=4)
def _ship(path, stamp):
    from ship_routing.files.ship_file import load_ship     # scipy: only with a ship file
    return load_ship(path)


def performance(p):
    """Return the ShipPerformance of ``ship.file`` (None when empty; ValueError naming it)."""
    path = p['ship.file'].strip()
    if not path:
        return None
    try:
        return _ship(path, hazard_params.file_stamp(path))
    except ValueError as err:
        raise ValueError(f'ship.file: {err}') from None


def _utc(text, name):
    from ship_routing.files.export import parse_utc
    return parse_utc(text, name)


def _times(p):
    """Return ``(earliest, latest)`` texts of arrive_by / eta_window (None when not given)."""
    window = [str(v).strip() for v in p['eta_window']]
    arrive = p['arrive_by'].strip() or None
    if len(window) != 2:
        raise ValueError(f"eta_window must be [EARLIEST, LATEST] (or ['', '']), got {window}")
    if window == ['', '']:
        return None, arrive
    if '' in window:
        raise ValueError(f'eta_window must give both EARLIEST and LATEST, got {window}')
    if arrive is not None:
        raise ValueError(f"eta_window and arrive_by exclude each other (the window's latest "
                         f'is the required arrival), got eta_window {window} and arrive_by '
                         f'{arrive!r}')
    return window[0], window[1]


def check(p):
    """Return why the ship-file and objective parameters of ``p`` cannot be used, or ''."""
    try:
        earliest, latest = _times(p)
        for text, name in ((earliest, 'eta_window'), (latest, 'eta_window' if earliest
                                                      else 'arrive_by')):
            if text is not None:
                _utc(text, name)
        if earliest is not None and _utc(earliest, 'eta_window') > _utc(latest, 'eta_window'):
            return f'eta_window EARLIEST must not be after LATEST, got {[earliest, latest]}'
        perf = performance(p)
    except ValueError as err:
        return str(err)
    if perf is None:
        for name, given in (('objective', p['objective'] != 'time'),
                            ('arrive_by', bool(p['arrive_by'].strip())),
                            ('eta_window', earliest is not None)):
            if given:
                return (f'{name} needs ship.file (a ship with its power and fuel), got '
                        f'{name} {p[name]!r} and ship.file empty')
        return ''
    if p['ship.power_kw'] > perf.mcr_kw:
        return (f"ship.power_kw must be <= the ship file's mcr_kw {perf.mcr_kw:g}, got "
                f"{p['ship.power_kw']!r}")
    if p['objective'] == 'fuel' and latest is None:
        return 'objective fuel needs arrive_by or eta_window, got neither'
    if p['objective'] == 'cost':
        for name in ('cost.charter_usd_per_day', 'cost.fuel_usd_per_t'):
            if not p[name] > 0.0:
                return f'objective cost needs {name} > 0, got {p[name]!r}'
    return ''


def voyage(p, waves, start_xy, goal_xy, departure_s, departure_ns):
    """
    Return the :class:`~ship_routing.solve.objective.Voyage` of ``p`` at a departure, or None.

    ``waves`` the wave field (its ``tp`` settles a ``ship.wave_period_s`` of 0),
    ``departure_s`` the departure on its clock, ``departure_ns`` in UTC
    nanoseconds.  ValueError names the parameter (e.g. an ``arrive_by``
    before the departure).
    """
    perf = performance(p)
    if perf is None:
        return None
    from ship_routing.files import objectives as keys
    settings = {'power_kw': p['ship.power_kw'] or None,
                'wave_period_s': p['ship.wave_period_s'] or None}
    settings = keys.voyage_period(perf, settings, waves, start_xy, goal_xy, departure_s)
    cost = {name[5:]: p[name] for name in ('cost.charter_usd_per_day', 'cost.fuel_usd_per_t')
            if p[name] > 0.0} or None
    earliest, latest = _times(p)
    departure = dt.datetime.fromtimestamp(departure_ns // 10 ** 9, dt.timezone.utc) + \
        dt.timedelta(microseconds=(departure_ns % 10 ** 9) / 1000.0)
    return keys.voyage(perf, settings, p['objective'], latest, cost, departure,
                       earliest=earliest)


def power_setting(p, waves, start_xy, goal_xy, departure_s=0.0):
    """Return the ship file's PowerSetting at ``ship.power_kw`` (its period as :func:`voyage`)."""
    perf = performance(p)
    from ship_routing.files import objectives as keys
    from ship_routing.sea.performance import PowerSetting
    settings = {'power_kw': p['ship.power_kw'] or None,
                'wave_period_s': p['ship.wave_period_s'] or None}
    settings = keys.voyage_period(perf, settings, waves, start_xy, goal_xy, departure_s)
    return PowerSetting(perf, settings['power_kw'] or perf.mcr_kw,
                        tp_s=settings['wave_period_s'])


def _iso(departure_ns, seconds):
    when = dt.datetime.fromtimestamp(departure_ns * 1e-9 + seconds, dt.timezone.utc)
    return when.strftime('%Y-%m-%dT%H:%M:%SZ')


def diagnostic_values(route, voyage, departure_ns):
    """Return the :data:`DIAGNOSTIC_KEYS` of a plan (NaN and '' without a ship file)."""
    out = {'objective': 'time', 'fuel_t': math.nan, 'co2_t': math.nan,
           'mean_speed_kn': math.nan, 'mean_power_kw': math.nan, 'arrive_by_utc': '',
           'late_h': math.nan, 'earliest_arrival_h': math.nan, 'eta_window_utc': '',
           'wait_h': math.nan, 'wave_period_s': math.nan}
    speed = getattr(route, 'water_speed_ms', None)
    if voyage is None or speed is None:
        return out
    out['objective'] = route.objective
    out['fuel_t'] = route.fuel_kg / 1000.0
    out['co2_t'] = route.co2_kg / 1000.0
    dt_s = np.diff(np.asarray(route.eta_s, dtype=float))
    if dt_s.size and np.all(np.isfinite(dt_s)) and dt_s.sum() > 0.0:
        out['mean_speed_kn'] = float(ms_to_kn(np.sum(np.asarray(speed) * dt_s) / dt_s.sum()))
        out['mean_power_kw'] = float(np.sum(np.asarray(route.power_kw) * dt_s) / dt_s.sum())
    if math.isfinite(route.required_s):
        out['arrive_by_utc'] = _iso(departure_ns, route.required_s)
        out['late_h'] = s_to_h(route.late_s)
    out['earliest_arrival_h'] = s_to_h(route.earliest_s)
    window = route.options.get('eta_window_s')
    if window is not None:
        out['eta_window_utc'] = ' '.join(_iso(departure_ns, w) for w in window)
        out['wait_h'] = s_to_h(route.options['wait_s'])
    if voyage.wave_period_s is not None:
        out['wave_period_s'] = float(voyage.wave_period_s)
    return out


def speed_per_pose(route):
    """
    Return the speed through water (m/s) on the leg that leaves each pose (N+1,), or [].

    The last pose repeats the final leg's (as its heading does); empty
    without a ship file (Hamilton's models have no speed control).
    """
    speed = getattr(route, 'water_speed_ms', None)
    if speed is None or len(speed) == 0:
        return []
    speed = np.asarray(speed, dtype=float)
    return [float(v) for v in np.append(speed, speed[-1])]

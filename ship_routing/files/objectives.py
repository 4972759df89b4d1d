# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A scenario's ship file and objective keys (issue #20): what a plan minimises.

Layout (in the scenario; nautical at this edge, SI from here on)::

    ship:
      file: ship_kcs.yaml           # a ship file (ship_routing.files.ship_file),
                                    # relative to the scenario
      power_kw: 30000               # the power limit (default the file's mcr_kw)
      wave_period_s: 10             # the voyage's Tp (s); without it, with waves:
                                    # stawave2, the wave forecast's own period
                                    # (voyage_period below), else refused
      min_speed_kn: 0               # steerage floor, as with Hamilton's models
    objective: time                 # time | fuel | cost
    arrive_by: 2026-01-25T06:00:00Z # required time of arrival (needed by fuel)
    # eta_window: [2026-01-24T18:00:00Z, 2026-01-25T06:00:00Z]   # or a window:
    #                               # by the latest, no earlier than the earliest
    cost:                           # needed by objective: cost
      charter_usd_per_day: 30000
      fuel_usd_per_t: 600

``time`` minimises the travel time at the power limit; ``fuel`` the fuel
(and so CO₂) arriving by ``arrive_by``; ``cost`` charter × time + fuel
price × fuel (by ``arrive_by`` when given).  An ``eta_window`` [earliest,
latest] stands for ``arrive_by`` = latest, and the plan arrives no earlier
than the earliest (:mod:`ship_routing.solve.arrival_window`).  A Hamilton speed model
(``ship.model``) plans ``time`` only.  Bad values are refused naming the key.
"""

import dataclasses
import math
import os

from ship_routing import units
from ship_routing.files.export import parse_utc
import yaml

#: The keys of ``ship`` with a ship file.
SHIP_FILE_KEYS = ('file', 'power_kw', 'wave_period_s', 'min_speed_kn', 'roll_period_s', 'gm_m')
#: The keys of ``cost``.
COST_KEYS = ('charter_usd_per_day', 'fuel_usd_per_t')
#: The ship file's particulars the scenario's other rules read (safety, depth).
PARTICULARS = ('length_m', 'beam_m', 'draught_m', 'block_coefficient')
#: The stability keys given beside ``ship.file`` for the IMO rolling rules (not in the file).
STABILITY = ('roll_period_s', 'gm_m')


def is_ship_file(value):
    """Return True when the scenario's ``ship`` names a ship file (``{file: ...}``)."""
    return isinstance(value, dict) and 'file' in value


def _number(value, key, above=0.0):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not math.isfinite(float(value)) or not float(value) > above:
        raise ValueError('%s must be a finite number > %g, got %r' % (key, above, value))
    return float(value)


def read_ship(value, base_dir=None):
    """
    Return ``(performance, particulars, settings)`` of a ``ship: {file: ...}`` mapping.

    ``particulars`` the mapping the scenario's safety and depth rules read
    (``length_m``, ``beam_m``, ``draught_m``, ``block_coefficient`` from the
    file; ``roll_period_s`` or ``gm_m`` beside ``file``, for IMO's rolling rules);
    ``settings`` ``{power_kw, wave_period_s, min_speed_ms}`` (``wave_period_s``
    None when not given: :func:`voyage_period` settles it from the forecast).
    """
    unknown = sorted(set(map(str, value)) - set(SHIP_FILE_KEYS))
    if unknown:
        raise ValueError('ship.%s is not a known key with ship.file (allowed: %s), got %r'
                         % (unknown[0], ', '.join(SHIP_FILE_KEYS), value[unknown[0]]))
    path = value['file']
    if not isinstance(path, str) or not path.strip():
        raise ValueError('ship.file must be a file name, got %r' % (path,))
    if base_dir is not None and not os.path.isabs(path):
        path = os.path.join(base_dir, path)
    from ship_routing.files.ship_file import load_ship     # scipy: only with a ship file
    performance = load_ship(path)
    power = value.get('power_kw')
    power = None if power is None else _number(power, 'ship.power_kw')
    if power is not None and power > performance.mcr_kw:
        raise ValueError("ship.power_kw must be <= the ship file's mcr_kw %g, got %r"
                         % (performance.mcr_kw, value['power_kw']))
    period = None if value.get('wave_period_s') is None else _number(
        value['wave_period_s'], 'ship.wave_period_s')
    floor = value.get('min_speed_kn', 0.0)
    if isinstance(floor, bool) or not isinstance(floor, (int, float)) or \
            not math.isfinite(float(floor)) or float(floor) < 0.0:
        raise ValueError('ship.min_speed_kn must be a finite number >= 0, got %r' % (floor,))
    with open(path, encoding='utf-8') as handle:        # read and checked by load_ship
        raw = yaml.safe_load(handle)
    particulars = {k: raw[k] for k in PARTICULARS if k in raw}
    particulars.update({k: value[k] for k in STABILITY if k in value})
    return performance, particulars, {'power_kw': power, 'wave_period_s': period,
                                      'min_speed_ms': units.kn_to_ms(float(floor))}


def voyage_period(performance, settings, waves, start_xy, goal_xy, departure_time_s):
    """
    Return ``settings`` with the voyage's wave period settled (issue #20 item 4).

    The given ``wave_period_s``; else, when the ship has an added-resistance
    model, the wave forecast's own period: the median along the chord at the
    ship's passing times at its calm-water speed at the power limit
    (:func:`ship_routing.sea.wave_period.voyage_period_s`).  A forecast
    without a period refuses it, naming ``ship.wave_period_s``.
    """
    if settings['wave_period_s'] is not None or performance.waves is None:
        return settings
    from ship_routing.sea.wave_period import voyage_period_s
    power = settings['power_kw'] or performance.mcr_kw
    speed = float(performance.speed_through_water(power))
    if waves is None:
        raise ValueError('ship.wave_period_s is required with a ship file whose waves is '
                         "stawave2 and no wave forecast (the voyage's peak period Tp, s), "
                         'got nothing')
    try:
        period = voyage_period_s(waves, start_xy, goal_xy, departure_time_s, speed)
    except ValueError as err:
        raise ValueError('ship.wave_period_s is required with a ship file whose waves is '
                         'stawave2 when the wave forecast gives no period (%s), got nothing'
                         % err) from None
    return dict(settings, wave_period_s=period, wave_period_from='forecast')


def eta_window(value, arrive_by=None):
    """
    Return ``(earliest, latest)`` of an ``eta_window: [EARLIEST, LATEST]`` key, as given.

    None gives ``(None, arrive_by)``; the window and ``arrive_by`` together
    are refused (the window's LATEST is the required time of arrival).  The
    times are read by :func:`voyage`.
    """
    if value is None:
        return None, arrive_by
    if arrive_by is not None:
        raise ValueError("eta_window and arrive_by exclude each other (the window's latest is "
                         'the required arrival), got eta_window %r and arrive_by %r'
                         % (value, arrive_by))
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ValueError('eta_window must be [EARLIEST, LATEST] (two ISO 8601 UTC times), '
                         'got %r' % (value,))
    return value[0], value[1]


def _window_s(earliest, arrive, departure_utc):
    """Return the window's width (s) from ``earliest`` (text) to ``arrive`` (a datetime)."""
    first = parse_utc(earliest, 'eta_window earliest')
    if arrive is None:
        raise ValueError('eta_window needs its latest arrival, got earliest %r alone'
                         % (earliest,))
    width = (arrive - first).total_seconds()
    if width < 0.0:
        raise ValueError('eta_window earliest must not be after its latest %s, got %r'
                         % (arrive.isoformat(), earliest))
    if first < departure_utc:
        raise ValueError('eta_window earliest must not be before the departure %s, got %r'
                         % (departure_utc.isoformat(), earliest))
    return width


def voyage(performance, settings, objective, arrive_by, cost, departure_utc, earliest=None):
    """
    Return the :class:`~ship_routing.solve.objective.Voyage` of the keys, or None (module notes).

    ``performance`` None (a Hamilton speed model) allows ``objective: time``
    only and no ``arrive_by``, ``cost`` or ETA window; ``earliest`` the
    window's earliest arrival (``arrive_by`` its latest, :func:`eta_window`).
    """
    if performance is None and objective in (None, 'time') and arrive_by is None and \
            cost is None and earliest is None:
        return None                         # Hamilton's models: nothing to import or check
    from ship_routing.solve.objective import OBJECTIVES, Voyage   # scipy: only when asked
    objective = 'time' if objective is None else objective
    if objective not in OBJECTIVES:
        raise ValueError('objective must be one of %s, got %r'
                         % (', '.join(OBJECTIVES), objective))
    arrive = None if arrive_by is None else parse_utc(arrive_by, 'arrive_by')
    if performance is None:
        for key, given in (('objective', objective != 'time'),
                           ('eta_window', earliest is not None),
                           ('arrive_by', arrive is not None), ('cost', cost is not None)):
            if given:
                raise ValueError('%s needs a ship file (ship: {file: ...}) with its power '
                                 'and fuel, got ship.model and %s: %r'
                                 % (key, key, {'objective': objective, 'arrive_by': arrive_by,
                                               'cost': cost,
                                               'eta_window': [earliest, arrive_by]}[key]))
        return None
    prices = {}
    if cost is not None:
        if not isinstance(cost, dict):
            raise ValueError('cost must be a mapping {charter_usd_per_day, fuel_usd_per_t}, '
                             'got %r' % (cost,))
        unknown = sorted(set(map(str, cost)) - set(COST_KEYS))
        if unknown:
            raise ValueError('cost.%s is not a known key (allowed: %s), got %r'
                             % (unknown[0], ', '.join(COST_KEYS), cost[unknown[0]]))
        for key in COST_KEYS:
            if key in cost:
                prices[key] = _number(cost[key], 'cost.' + key)
    if objective == 'cost':
        for key in COST_KEYS:
            if key not in prices:
                raise ValueError('cost.%s is required with objective: cost, got nothing' % key)
    if objective == 'fuel' and arrive is None:
        raise ValueError('arrive_by is required with objective: fuel, got nothing')
    required = math.nan
    if arrive is not None:
        required = (arrive - departure_utc).total_seconds()
        if not required > 0.0:
            raise ValueError('arrive_by must be after the departure %s, got %r'
                             % (departure_utc.isoformat(), arrive_by))
    window = 0.0 if earliest is None else _window_s(earliest, arrive, departure_utc)
    return Voyage(performance, objective, required_s=required,
                  max_power_kw=settings['power_kw'], wave_period_s=settings['wave_period_s'],
                  window_s=window, **prices)


def with_objective(scenario, objective=None, arrive_by=None, window=None):
    """
    Return ``scenario`` with its objective and RTA replaced (``--objective``, ``--arrive-by``).

    ``window`` ``(EARLIEST, LATEST)`` (``--eta-window``) replaces the RTA by
    an ETA window; ``arrive_by`` replaces the scenario's window by an RTA.
    None keeps the scenario's own.  A scenario without a ship file refuses
    any objective but ``time``.
    """
    if objective is None and arrive_by is None and window is None:
        return scenario
    earliest = None
    if window is not None:
        if arrive_by is not None:
            raise ValueError('--eta-window and --arrive-by exclude each other, got %r and %r'
                             % (list(window), arrive_by))
        earliest, arrive_by = eta_window(list(window))
    current = scenario.voyage
    if current is None:
        voyage(None, None, objective, arrive_by, None, scenario.departure_utc, earliest)
        return scenario
    from ship_routing.solve.objective import OBJECTIVES
    objective = current.objective if objective is None else objective
    if objective not in OBJECTIVES:
        raise ValueError('objective must be one of %s, got %r'
                         % (', '.join(OBJECTIVES), objective))
    required, width = current.required_s, current.window_s
    if arrive_by is not None:
        arrive = parse_utc(arrive_by, 'arrive_by')
        required = (arrive - scenario.departure_utc).total_seconds()
        if not required > 0.0:
            raise ValueError('arrive_by must be after the departure %s, got %r'
                             % (scenario.departure_utc.isoformat(), arrive_by))
        width = 0.0 if earliest is None else _window_s(earliest, arrive, scenario.departure_utc)
    if objective == 'fuel' and math.isnan(required):
        raise ValueError('arrive_by is required with objective: fuel, got nothing')
    if objective == 'cost' and (current.charter_usd_per_day is None
                                or current.fuel_usd_per_t is None):
        raise ValueError("objective cost needs the scenario's cost: {charter_usd_per_day, "
                         'fuel_usd_per_t}, got nothing')
    return dataclasses.replace(scenario, voyage=dataclasses.replace(
        current, objective=objective, required_s=required, window_s=width))

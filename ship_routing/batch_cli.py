# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The batch subcommands of ``ship-routing``: ``sweep``, ``ensemble`` and ``fleet`` (issue #10).

Each is many plans through :mod:`ship_routing.batch` (serial, on a
LocalCluster on loopback, or on a cluster at ``--scheduler``), reported as
a table a navigator reads or stable-keyed JSON (``--json``): n mi, knots,
hours, degrees true, UTC ISO 8601, metres for wave heights; non-SI units
in the key names.  :func:`add_parsers` adds the three subparsers to
``ship-routing``'s; each ``func(args, out)`` writes its report to ``out``
and returns the exit code (0 planned, 1 nothing (or not everything)
planned; bad input raises ValueError naming the option, exit 2 in
``ship_routing.cli.main``).

Departures are on the forecasts' clock (SPEC §7, issue #8): seconds after
the scenario's ``reference_utc`` (the wave forecast's reference time), or
after the scenario's departure when it reads no forecast files.
"""

import contextlib
import csv
import dataclasses
import datetime as dt
import math
import os
import sys

from ship_routing import units
from ship_routing.files.report import format_table, to_json

#: Most departures one sweep plans.
MAX_DEPARTURES = 1000
#: Keys of ``sweep --json`` and of each of its ``departures``, in order.
SWEEP_KEYS = ('scenario', 'source', 'from', 'to', 'clock_utc', 'window_from_utc',
              'window_to_utc', 'every_h', 'n_departures', 'n_planned', 'best_index',
              'best_departure_utc', 'departures', 'plot', 'warnings', 'objective',
              'arrive_by_utc')
SWEEP_ROW_KEYS = ('index', 'departure_utc', 'arrival_utc', 'travel_time_h',
                  'great_circle_time_h', 'time_saved_h', 'distance_nm', 'max_hs_m',
                  'converged', 'best', 'solve_ms', 'error', 'fuel_t', 'late_h', 'co2_t',
                  'safety')
#: Keys of ``ensemble --json`` and of each of its ``routes``, in order.
ENSEMBLE_KEYS = ('scenario', 'source', 'from', 'to', 'departure_utc', 'objective',
                 'members', 'recommended', 'routes', 'plot', 'warnings', 'voyage_objective',
                 'criterion')
ENSEMBLE_ROUTE_KEYS = ('name', 'file', 'travel_time_h', 'arrival_utc', 'max_hs_m',
                       'converged', 'mean_h', 'p90_h', 'worst_h', 'times_h', 'recommended',
                       'error', 'fuel_t', 'co2_t', 'safety', 'fuel_mean_t', 'fuel_p90_t',
                       'fuel_worst_t', 'fuels_t', 'late_mean_h', 'late_p90_h', 'late_worst_h',
                       'lates_h', 'waits_h', 'held_fuel_mean_t', 'held_fuel_p90_t',
                       'held_fuel_worst_t', 'held_fuels_t', 'held_late_mean_h',
                       'held_late_p90_h', 'held_late_worst_h', 'held_lates_h', 'held_times_h',
                       'held_waits_h', 'legs_not_held')
#: Keys of ``fleet --json`` and of each of its ``voyages``, in order.
FLEET_KEYS = ('scenario', 'source', 'n_voyages', 'n_planned', 'voyages', 'exports',
              'warnings')
FLEET_VOYAGE_KEYS = ('name', 'from', 'to', 'ship', 'departure_utc', 'arrival_utc',
                     'travel_time_h', 'great_circle_time_h', 'time_saved_h', 'distance_nm',
                     'max_hs_m', 'converged', 'n_waypoints', 'error', 'warnings',
                     'objective', 'arrive_by_utc', 'late_h', 'fuel_t', 'co2_t', 'safety')
#: Columns of a fleet CSV of voyages (speed_kn only for the 'constant' ship model).
VOYAGE_CSV_COLUMNS = ('name', 'from_lat', 'from_lon', 'to_lat', 'to_lon', 'departure',
                      'ship', 'speed_kn')
#: Name of the deterministic forecast's route in an ensemble (batch.ensemble's key).
DETERMINISTIC = 'deterministic'


def _hours(seconds):
    """Return seconds as hours, None for None or a time that does not exist (inf/NaN)."""
    if seconds is None or not math.isfinite(seconds):
        return None
    return units.s_to_h(seconds)


def _text_h(value, fmt='.1f'):
    """Return hours as table text, '-' when missing."""
    return '-' if value is None else format(value, fmt)


def _yes(value):
    """Return a converged flag as table text."""
    return '-' if value is None else ('yes' if value else 'NO')


# --------------------------------------------------------------------------
# shared: the scenario, the clock, the run options


def _load(args, waves=None, member=None):
    """Return the scenario of ``args`` (``waves``, its ``member``, replace sea.waves)."""
    from ship_routing.files import scenario as scn
    return scn.load_scenario(args.scenario, waves=waves or getattr(args, 'waves', None),
                             currents=getattr(args, 'currents', None),
                             wind=getattr(args, 'wind', None),
                             land=getattr(args, 'land', None),
                             member=member if waves else None,
                             sea_over_land_cells=getattr(args, 'sea_over_land_cells', None))


def clock_zero(sc):
    """Return the UTC time of t = 0 on a scenario's clock (its forecasts', else its departure)."""
    return sc.reference_utc if sc.reference_utc is not None else sc.departure_utc


def seconds_on_clock(sc, when):
    """Return the aware UTC datetime ``when`` in seconds on the scenario's clock."""
    return (when - clock_zero(sc)).total_seconds()


def utc_on_clock(sc, seconds):
    """Return the UTC datetime of ``seconds`` on the scenario's clock (None for None/inf)."""
    if seconds is None or not math.isfinite(seconds):
        return None
    return clock_zero(sc) + dt.timedelta(seconds=float(seconds))


def settings_of(sc, min_speed_ms=None):
    """Return the :class:`~ship_routing.solve.pipeline.Settings` a scenario plans with."""
    from ship_routing.solve import pipeline
    return pipeline.Settings(case=sc.case, method=sc.method, spacing_m=sc.spacing_m,
                             min_speed_ms=sc.min_speed_ms if min_speed_ms is None
                             else min_speed_ms)


def fields_of(sc, shift_s=0.0):
    """
    Return the :class:`~ship_routing.batch.SeaFields` of a scenario.

    ``shift_s`` moves gridded fields' times onto another clock
    (:func:`~ship_routing.solve.pipeline.shift_times`); analytic seas do not
    change in time and are kept.
    """
    from ship_routing import batch
    from ship_routing.solve import pipeline

    def shifted(field):
        if field is None or shift_s == 0.0 or not hasattr(field, 't'):
            return field
        return pipeline.shift_times(field, shift_s)
    return batch.SeaFields(waves=shifted(sc.waves), currents=shifted(sc.currents),
                           land=sc.land, chart_scale=sc.chart_scale, penalty=sc.penalty,
                           wind=shifted(sc.wind))


def route_safety(rules, fields, ship, settings, route):
    """
    Return what the safety rules and zones did on a planned route (None: nothing on).

    :func:`ship_routing.solve.safety_report.batch_safety` of the route judged in
    its own sea (``fields`` a :class:`~ship_routing.batch.SeaFields`, ``ship``
    the speed model it was planned with, ``rules`` the IMO
    :class:`~ship_routing.sea.imo_avoidance.SafetyRules` or None): avoid
    events and what slowing cost, warn events, and each penalty zone's n mi
    inside and hours paid, as ``plan``'s report gives them.
    """
    if route is None:
        return None
    on = rules is not None and bool(rules.avoided or rules.warned)
    if not on and fields.penalty is None:
        return None
    from ship_routing.solve import safety_report
    events = safety_report.route_events(fields.sea(ship, settings), route, rules) if on else ()
    costs = safety_report.zone_costs(fields.penalty, route, fields.chart_scale)
    return safety_report.batch_safety(events, rules if on else None, costs)


def _own_warnings(sc):
    """Return the scenario's warnings except those about its own departure (moved ends)."""
    held = set(sc.forecast_warnings)
    return [w for w in sc.warnings if w not in held]


def _outside_forecast(sc, departures_s, label):
    """Return a warning when departures lie outside a forecast's valid times, else None."""
    out = []
    for role, field in (('waves', sc.waves), ('currents', sc.currents), ('wind', sc.wind)):
        times = getattr(field, 't', None)
        if times is None or len(times) < 2:
            continue
        early = [t for t in departures_s if t < times[0]]
        late = [t for t in departures_s if t > times[-1]]
        if early or late:
            n = len(departures_s)
            what = ('the %s is' % label if n == 1 else
                    '%d of the %d %ss are' % (len(early) + len(late), n, label))
            out.append('%s: %s outside the forecast (valid %s to %s): the nearest slab is '
                       'held' % (role, what, _iso(utc_on_clock(sc, times[0])),
                                 _iso(utc_on_clock(sc, times[-1]))))
    return out


def _iso(when):
    from ship_routing.files.export import iso_utc
    return iso_utc(when)


def _check_run_options(args):
    """Refuse ``--workers`` < 1 (ValueError names the option)."""
    if args.workers is not None and args.workers < 1:
        raise ValueError('--workers must be >= 1, got %r' % args.workers)


@contextlib.contextmanager
def _run_options(args):
    """
    Yield the :func:`ship_routing.batch.run` options of ``args``, with one client for all.

    ``--serial``: no Dask; ``--scheduler``: the cluster there; otherwise a
    LocalCluster of ``--workers`` (default: cores) on loopback, started and
    stopped here.  Without ``--json``, and when stderr is a terminal, Dask's
    progress bar is drawn there (never into a report, a pipe or a log).
    """
    if args.serial:
        yield {'serial': True}
        return
    from ship_routing import batch
    bar = not args.json and sys.stderr.isatty()
    with batch.client(None, args.scheduler, args.workers) as client, \
            contextlib.redirect_stdout(sys.stderr if bar else sys.stdout):
        yield {'client': client, 'progress': bar}


def _add_run_options(parser):
    """Add ``--serial``, ``--scheduler``, ``--workers`` (one of them) and ``--json``."""
    how = parser.add_mutually_exclusive_group()
    how.add_argument('--serial', action='store_true',
                     help='plan in this process, without Dask')
    how.add_argument('--scheduler', metavar='ADDRESS',
                     help='plan on the Dask cluster at ADDRESS (e.g. tcp://10.0.0.5:8786); '
                          'its workers need ship_routing installed, and plan up to twice as '
                          'fast started with dask worker ... --preload ship_routing.batch')
    how.add_argument('--workers', type=int, metavar='N',
                     help='plan on a LocalCluster of N worker processes on 127.0.0.1 '
                          '(default: one per core), started and stopped by the command')
    parser.add_argument('--json', action='store_true', help='print JSON instead of a table')


def _add_forecast_options(parser, waves=True):
    """Add ``--waves``, ``--currents``, ``--wind``, ``--land``, ``--sea-over-land-cells``."""
    if waves:
        parser.add_argument('--waves', metavar='FILE',
                            help='a wave forecast (GRIB2 or NetCDF, told by its content) '
                                 "replacing the scenario's sea.waves")
    parser.add_argument('--currents', metavar='FILE',
                        help='a current forecast (NetCDF or GRIB2, told by its content) '
                             "replacing the scenario's sea.currents")
    parser.add_argument('--wind', metavar='FILE',
                        help='a 10 m wind forecast (GRIB2 or NetCDF u10/v10, told by its '
                             "content) replacing the scenario's sea.wind")
    parser.add_argument('--land', choices=('builtin', 'none'),
                        help='builtin: the shipped coastline (the default of a scenario); '
                             'none: no land')
    from ship_routing.cli import add_sea_over_land_option
    add_sea_over_land_option(parser)


def _epilog(*parts):
    import textwrap
    return '\n\n'.join(textwrap.fill(text, 79) for text in parts)


# --------------------------------------------------------------------------
# sweep: the best departure over a window


def departure_times(start_utc, end_utc, every_h):
    """
    Return the departures (aware UTC) from ``start_utc`` to ``end_utc`` every ``every_h`` hours.

    Both ends included when the step lands on ``end_utc``; ValueError names
    ``--to`` (before ``--from``), ``--every-h`` (not > 0) or the count (over
    :data:`MAX_DEPARTURES`).
    """
    if not (isinstance(every_h, (int, float)) and math.isfinite(every_h) and every_h > 0.0):
        raise ValueError('--every-h must be a finite number of hours > 0, got %r' % (every_h,))
    if end_utc < start_utc:
        raise ValueError('--to must not be before --from, got --from %s --to %s'
                         % (_iso(start_utc), _iso(end_utc)))
    span_h = (end_utc - start_utc).total_seconds() / 3600.0
    count = int(math.floor(span_h / every_h + 1e-9)) + 1
    if count > MAX_DEPARTURES:
        raise ValueError('--from %s --to %s --every-h %g gives %d departures, more than %d: '
                         'a larger --every-h or a shorter window'
                         % (_iso(start_utc), _iso(end_utc), every_h, count, MAX_DEPARTURES))
    return [start_utc + dt.timedelta(hours=every_h * k) for k in range(count)]


def sweep_summary(sc, result, departures_utc, every_h, solve_note=None):
    """Return the report of a :class:`~ship_routing.batch.Sweep` (keys :data:`SWEEP_KEYS`)."""
    rows = []
    fields, settings = fields_of(sc), settings_of(sc)
    for k, (row, outcome) in enumerate(zip(result.rows(), result.outcomes)):
        route = outcome.route
        rows.append({
            'index': k,
            'departure_utc': _iso(departures_utc[k]),
            'arrival_utc': _iso(utc_on_clock(sc, row['arrival_time_s'])),
            'travel_time_h': _hours(row['travel_time_s']),
            'great_circle_time_h': None if route is None else _hours(
                route.great_circle_time_s),
            'time_saved_h': _hours(row['time_saved_s']),
            'distance_nm': None if route is None else units.m_to_nm(route.distance_m),
            'max_hs_m': row['max_hs_m'],
            'converged': row['converged'],
            'best': row['best'],
            'solve_ms': 1e3 * outcome.solve_s,
            'error': row['error'],
            'fuel_t': None if row['fuel_kg'] is None else row['fuel_kg'] / 1000.0,
            'late_h': _hours(row['late_s']),
            'co2_t': _co2_t(route),
            'safety': route_safety(sc.safety, fields, sc.ship, settings, route)})
    best = result.best
    voyage = getattr(sc, 'voyage', None)
    required = math.nan if voyage is None else voyage.required_s
    summary = {
        'scenario': sc.name, 'source': sc.source,
        'from': list(sc.start), 'to': list(sc.goal),
        'clock_utc': _iso(clock_zero(sc)),
        'window_from_utc': _iso(departures_utc[0]),
        'window_to_utc': _iso(departures_utc[-1]),
        'every_h': every_h,
        'n_departures': len(rows),
        'n_planned': sum(r['travel_time_h'] is not None for r in rows),
        'best_index': best,
        'best_departure_utc': None if best is None else rows[best]['departure_utc'],
        'departures': [{key: r[key] for key in SWEEP_ROW_KEYS} for r in rows],
        'plot': None,
        'warnings': _own_warnings(sc) + _outside_forecast(
            sc, [seconds_on_clock(sc, d) for d in departures_utc], 'departure'),
        'objective': 'time' if voyage is None else voyage.objective,
        'arrive_by_utc': None if not math.isfinite(required) else _iso(
            sc.departure_utc + dt.timedelta(seconds=required))}
    return {key: summary[key] for key in SWEEP_KEYS}


SWEEP_COLUMNS = [
    ('mark', '', 's'),
    ('departure_utc', 'departure (UTC)', 's'),
    ('arrival_utc', 'arrival (UTC)', lambda v: v or '-'),
    ('travel_time_h', 'travel h', _text_h),
    ('time_saved_h', 'saved h', _text_h),
    ('max_hs_m', 'max Hs m', lambda v: _text_h(v)),
    ('converged', 'converged', _yes),
    ('error', 'note', lambda v: v or ''),
]
#: The columns of fuel and CO2 (issue #20), shown when a ship file gives them.
FUEL_COLUMN = ('fuel_t', 'fuel t', lambda v: _text_h(v))
CO2_COLUMN = ('co2_t', 'CO2 t', lambda v: _text_h(v))


def _co2_t(route):
    """Return a route's CO2 (t), or None without a ship file (or a route)."""
    if route is None or getattr(route, 'water_speed_ms', None) is None:
        return None
    return route.co2_kg / 1000.0


#: The column of the safety rules and zones (issue #21), shown when one is on.
SAFETY_COLUMN = ('safety', 'safety', lambda v: '' if not v else v['text'])


def _with_fuel(columns, rows):
    """Return ``columns`` with fuel, CO2 and safety before the note when a row has them."""
    if any(r.get('fuel_t') is not None for r in rows):
        extra = [FUEL_COLUMN] + ([CO2_COLUMN] if all('co2_t' in r for r in rows) else [])
        columns = columns[:-1] + extra + columns[-1:]
    if any(r.get('safety') for r in rows):
        columns = columns[:-1] + [SAFETY_COLUMN] + columns[-1:]
    return columns


def cmd_sweep(args, out):
    """Plan one route per departure over a window; report them and the best departure."""
    from ship_routing import batch
    from ship_routing.files.export import parse_utc
    _check_run_options(args)
    start = parse_utc(args.from_, '--from')
    end = parse_utc(args.to, '--to')
    departures = departure_times(start, end, args.every_h)
    if args.plot:
        _check_png('--plot', args.plot)
    from ship_routing.files import objectives
    sc = objectives.with_objective(_load(args), args.objective, args.arrive_by,
                                   args.eta_window)
    times_s = [seconds_on_clock(sc, d) for d in departures]
    arrive_by_s = None
    if sc.voyage is not None and math.isfinite(sc.voyage.required_s):
        arrive_by_s = seconds_on_clock(sc, sc.departure_utc) + sc.voyage.required_s
    with _run_options(args) as options:
        result = batch.sweep(sc.ship, fields_of(sc), sc.start_xy, sc.goal_xy, settings_of(sc),
                             times_s, voyage=sc.voyage, arrive_by_s=arrive_by_s, **options)
    summary = sweep_summary(sc, result, departures, args.every_h)
    if args.plot:
        from ship_routing.files import batch_report
        batch_report.plot_sweep(summary, args.plot)
        summary['plot'] = args.plot
    code = 0 if summary['n_planned'] else 1
    if args.json:
        out.write(to_json(summary) + '\n')
        return code
    out.write(sweep_text(summary))
    return code


def sweep_text(s):
    """Return the plain-text report of a sweep summary."""
    from ship_routing.files.report import position_text
    rows = [dict(r, mark='*' if r['best'] else '') for r in s['departures']]
    lines = ['%s (%s)' % (s['scenario'], s['source']),
             'From %s to %s' % (position_text(*s['from']), position_text(*s['to'])),
             'Departures %s to %s every %g h: %d planned of %d'
             % (s['window_from_utc'], s['window_to_utc'], s['every_h'], s['n_planned'],
                s['n_departures']), '',
             format_table(rows, _with_fuel(SWEEP_COLUMNS, rows)), '']
    if s['objective'] != 'time':
        lines.insert(3, 'Objective %s%s: the best departure is the least %s, on time first'
                     % (s['objective'], '' if s['arrive_by_utc'] is None else
                        ', arrive by %s' % s['arrive_by_utc'], s['objective']))
    if s['best_index'] is None:
        lines.append('No departure could be planned.')
    else:
        b = s['departures'][s['best_index']]
        lines.append('* best departure %s: arrival %s, %.1f h%s' % (
            b['departure_utc'], b['arrival_utc'], b['travel_time_h'],
            '' if b['time_saved_h'] is None else
            ', %.1f h saved on the great circle' % b['time_saved_h']))
    lines.append('saved h: against the great circle sailed at the same departure; '
                 'max Hs m: the largest significant wave height at the waypoints.')
    if any(r['safety'] for r in rows):
        lines.append(SAFETY_NOTE)
    for text in s['warnings']:
        lines.append('warning: %s' % text)
    if s['plot']:
        lines.append('Picture written to %s' % s['plot'])
    return '\n'.join(lines) + '\n'


#: What the safety column says, under a table that has one.
SAFETY_NOTE = ('safety: IMO avoid events (and the hours slowing cost), warn events, and the '
               'hours paid in each penalty zone.')


def _check_png(option, path):
    """Refuse a picture file that is not .png (ValueError names the option)."""
    if os.path.splitext(os.fspath(path))[1].lower() != '.png':
        raise ValueError('%s must name a .png file, got %r' % (option, path))


# --------------------------------------------------------------------------
# ensemble: a robust route over the members


def member_names(paths):
    """Return a unique name per member file: its base name without extension (#2 for repeats)."""
    names = []
    for path in paths:
        stem = os.path.splitext(os.path.basename(os.fspath(path)))[0] or 'member'
        name, k = stem, 1
        while name in names or name == DETERMINISTIC:
            k += 1
            name = '%s#%d' % (stem, k)
        names.append(name)
    return names


def member_entries(paths):
    """
    Return ``[(name, path, member)]``: one per member file, or per member a file holds.

    A file of several members (ECMWF ENS ``number``, a NetCDF ``member`` or
    ``realization``) gives one entry per member, named ``STEM:N``; a file
    of one member its :func:`member_names` name and member None.
    """
    from ship_routing.files import forecast
    out = []
    for name, path in zip(member_names(paths), paths):
        held = forecast.members(path)
        if held:
            out.extend(('%s:%s' % (name, m), path, m) for m in held)
        else:
            out.append((name, path, None))
    return out


def ensemble_inputs(args):
    """
    Return ``(scenario, members, deterministic, departure_s, clock_sc)`` for an ensemble.

    Each member is the scenario read again with ``waves=FILE`` (and its
    member, :func:`member_entries`; the same chart, box, currents and
    land); all seas are put on the first member's clock.  ``deterministic``
    is the scenario's own sea when it has waves (None otherwise);
    ``departure_s`` the departure on that clock.
    """
    if not args.member:
        raise ValueError('--member must name at least one wave file, got none')
    sc = _load(args)
    entries = member_entries(args.member)
    loaded = [_load(args, waves=path, member=m) for _, path, m in entries]
    clock = loaded[0]
    zero = clock_zero(clock)
    members = {}
    for (name, _, _), msc in zip(entries, loaded):
        members[name] = fields_of(msc, (clock_zero(msc) - zero).total_seconds())
    deterministic = None
    if sc.waves is not None:
        deterministic = fields_of(sc, (clock_zero(sc) - zero).total_seconds())
    departure = sc.departure_utc
    if args.departure is not None:
        from ship_routing.files.export import parse_utc
        departure = parse_utc(args.departure, '--departure')
    return sc, members, deterministic, (departure - zero).total_seconds(), clock


def ensemble_summary(sc, clock, result, files, departure_s, seas=None):
    """
    Return the report of a :class:`~ship_routing.batch.Ensemble` (keys ENSEMBLE_KEYS).

    ``seas`` (name -> SeaFields, each route's own sea) gives each route's
    ``safety`` (:func:`route_safety`; None without it).
    """
    routes = []
    settings = settings_of(sc)

    def tonnes(kg):
        return None if kg is None or not math.isfinite(kg) else kg / 1000.0

    def members(table, name, convert):
        return None if table is None else {m: convert(v) for m, v in table.get(name, {}).items()}

    for name, outcome in result.outcomes.items():
        route = outcome.route
        stats = result.stats.get(name, {})
        fuel = (result.fuel_stats or {}).get(name, {})
        late = (result.late_stats or {}).get(name, {})
        held_fuel = (result.held_fuel_stats or {}).get(name, {})
        held_late = (result.held_late_stats or {}).get(name, {})
        routes.append({
            'name': name,
            'file': files.get(name),
            'travel_time_h': None if route is None else _hours(route.travel_time_s),
            'arrival_utc': None if route is None else _iso(
                utc_on_clock(clock, departure_s + route.travel_time_s)),
            'max_hs_m': None if not math.isfinite(outcome.max_hs_m) else outcome.max_hs_m,
            'converged': None if route is None else bool(route.converged),
            'mean_h': _hours(stats.get('mean')),
            'p90_h': _hours(stats.get('p90')),
            'worst_h': _hours(stats.get('worst')),
            'times_h': {m: _hours(t) for m, t in result.times_s.get(name, {}).items()},
            'recommended': name == result.recommended,
            'error': outcome.error or None,
            'fuel_t': None if _co2_t(route) is None else route.fuel_kg / 1000.0,
            'co2_t': _co2_t(route),
            'safety': None if not seas or name not in seas else route_safety(
                sc.safety, seas[name], sc.ship, settings, route),
            'fuel_mean_t': tonnes(fuel.get('mean')),
            'fuel_p90_t': tonnes(fuel.get('p90')),
            'fuel_worst_t': tonnes(fuel.get('worst')),
            'fuels_t': None if result.fuel_kg is None else {
                m: tonnes(f) for m, f in result.fuel_kg.get(name, {}).items()},
            'late_mean_h': _hours(late.get('mean')),
            'late_p90_h': _hours(late.get('p90')),
            'late_worst_h': _hours(late.get('worst')),
            'lates_h': None if result.late_s is None else {
                m: _hours(t) for m, t in result.late_s.get(name, {}).items()},
            'waits_h': members(result.wait_s, name, _hours),
            'held_fuel_mean_t': tonnes(held_fuel.get('mean')),
            'held_fuel_p90_t': tonnes(held_fuel.get('p90')),
            'held_fuel_worst_t': tonnes(held_fuel.get('worst')),
            'held_fuels_t': members(result.held_fuel_kg, name, tonnes),
            'held_late_mean_h': _hours(held_late.get('mean')),
            'held_late_p90_h': _hours(held_late.get('p90')),
            'held_late_worst_h': _hours(held_late.get('worst')),
            'held_lates_h': members(result.held_late_s, name, _hours),
            'held_times_h': members(result.held_times_s, name, _hours),
            'held_waits_h': members(result.held_wait_s, name, _hours),
            'legs_not_held': members(result.not_held, name, int)})
    summary = {
        'scenario': sc.name, 'source': sc.source,
        'from': list(sc.start), 'to': list(sc.goal),
        'departure_utc': _iso(utc_on_clock(clock, departure_s)),
        'objective': result.objective,
        'members': [{'name': n, 'file': f} for n, f in files.items() if n != DETERMINISTIC],
        'recommended': result.recommended,
        'routes': [{key: r[key] for key in ENSEMBLE_ROUTE_KEYS} for r in routes],
        'plot': None,
        'warnings': _own_warnings(sc) + _outside_forecast(clock, [departure_s], 'departure'),
        'voyage_objective': result.voyage_objective, 'criterion': result.criterion}
    return {key: summary[key] for key in ENSEMBLE_KEYS}


ENSEMBLE_COLUMNS = [
    ('mark', '', 's'),
    ('name', 'route planned in', 's'),
    ('travel_time_h', 'own h', _text_h),
    ('mean_h', 'mean h', _text_h),
    ('p90_h', 'P90 h', _text_h),
    ('worst_h', 'worst h', _text_h),
    ('max_hs_m', 'max Hs m', _text_h),
    ('converged', 'converged', _yes),
    ('error', 'note', lambda v: v or ''),
]
#: The columns of a fuel or cost ensemble: each route's RTA schedule through every member.
ENSEMBLE_SCHEDULE_COLUMNS = [
    ('fuel_mean_t', 'fuel mean t', _text_h),
    ('fuel_p90_t', 'fuel P90 t', _text_h),
    ('fuel_worst_t', 'fuel worst t', _text_h),
    ('late_worst_h', 'late worst h', lambda v: _text_h(v, '.2f')),
    ('held_fuel_worst_t', 'held fuel worst t', _text_h),
    ('held_late_worst_h', 'held late worst h', lambda v: _text_h(v, '.2f')),
]


def cmd_ensemble(args, out):
    """Plan a route per ensemble member and recommend the one of least mean, P90 or worst time."""
    from ship_routing import batch
    from ship_routing.solve.errors import PlanningError
    _check_run_options(args)
    if args.plot:
        _check_png('--plot', args.plot)
    sc, members, deterministic, departure_s, clock = ensemble_inputs(args)
    files = {name: path for name, path, _ in member_entries(args.member)}
    if deterministic is not None:
        files[DETERMINISTIC] = next((os.fspath(f.source) for role, f in sc.forecasts
                                     if role == 'waves'), 'scenario sea.waves')
    try:
        with _run_options(args) as options:
            result = batch.ensemble(sc.ship, members, sc.start_xy, sc.goal_xy, settings_of(sc),
                                    departure_time_s=departure_s, deterministic=deterministic,
                                    objective=args.objective, voyage=sc.voyage, **options)
    except PlanningError as err:
        if args.json:
            out.write(to_json({'error': str(err)}) + '\n')
        else:
            out.write('No route could be planned in any member: %s\n' % err)
        return 1
    seas = dict(members)
    if deterministic is not None:
        seas[DETERMINISTIC] = deterministic
    summary = ensemble_summary(sc, clock, result, files, departure_s, seas)
    if args.plot:
        from ship_routing.files import batch_report
        batch_report.plot_ensemble(clock, members, result, departure_s, args.plot,
                                   title=batch_report.ensemble_title(
                                       sc.name, summary['departure_utc'], result))
        summary['plot'] = args.plot
    if args.json:
        out.write(to_json(summary) + '\n')
        return 0
    out.write(ensemble_text(summary))
    return 0


def ensemble_text(s):
    """Return the plain-text report of an ensemble summary."""
    from ship_routing.files.report import position_text
    rows = [dict(r, mark='*' if r['recommended'] else '') for r in s['routes']]
    columns = _with_fuel(ENSEMBLE_COLUMNS, rows)
    scheduled = any(r.get('fuels_t') is not None for r in rows)
    if scheduled:
        columns = columns[:-1] + ENSEMBLE_SCHEDULE_COLUMNS + columns[-1:]
    lines = ['%s (%s)' % (s['scenario'], s['source']),
             'From %s to %s, departure %s' % (position_text(*s['from']),
                                              position_text(*s['to']), s['departure_utc']),
             '%d members: %s' % (len(s['members']), ', '.join(
                 '%s (%s)' % (m['name'], m['file']) for m in s['members'])), '',
             format_table(rows, columns), '']
    if scheduled:
        from ship_routing import batch
        lines += ['* recommended: the route %s, least %s over the members'
                  % (s['recommended'], batch.criterion(s['objective'],
                                                       s.get('voyage_objective') or 'fuel')),
                  'own h: the route sailed in the forecast it was planned in; mean, P90, '
                  'worst (h and fuel t), late worst h: its schedule for the required arrival '
                  'made again in every member; held fuel worst t, held late worst h: the plan '
                  'as published, its speed through water on every leg held, through every '
                  'member.']
        waits = [(r['name'], m, h) for r in rows for key in ('waits_h', 'held_waits_h')
                 for m, h in (r.get(key) or {}).items() if h]
        if waits:
            lines.append('ETA window: %d routes sailed through members arrive before the '
                         'earliest and wait, up to %.2f h (waits_h, held_waits_h in --json).'
                         % (len(waits), max(h for _, _, h in waits)))
        capped = [(r['name'], m, n) for r in rows
                  for m, n in (r.get('legs_not_held') or {}).items() if n]
        if capped:
            lines.append('held: %s' % '; '.join(
                'route %s in %s: %d legs not at the planned speed (the power limit, an avoid '
                'rule, no headway or the least load)' % c for c in capped))
    else:
        lines += ['* recommended: the route %s, least %s travel time over the members'
                  % (s['recommended'], s['objective']),
                  'own h: the route sailed in the forecast it was planned in; mean, P90, '
                  'worst: sailed through every member.']
    if any(r['safety'] for r in rows):
        lines.append(SAFETY_NOTE + ' Each route in its own forecast.')
    for text in s['warnings']:
        lines.append('warning: %s' % text)
    if s['plot']:
        lines.append('Picture written to %s' % s['plot'])
    return '\n'.join(lines) + '\n'


# --------------------------------------------------------------------------
# fleet: many voyages against one forecast


def read_voyages(path):
    """
    Return the voyages of a YAML or CSV file as dicts: name, from, to, departure, ship.

    YAML: a list (or ``voyages:`` list) of ``{name, from: {lat, lon}, to,
    departure: ISO, ship: MODEL or {model: .., speed_kn: ..}}``.  CSV: the
    header :data:`VOYAGE_CSV_COLUMNS` (``speed_kn`` optional, for
    ``ship: constant``).  ValueError names the file, row and key.
    """
    ext = os.path.splitext(os.fspath(path))[1].lower()
    try:
        with open(path, encoding='utf-8', newline='') as handle:
            text = handle.read()
    except OSError as exc:
        raise ValueError('voyages file %r cannot be read: %s' % (os.fspath(path), exc)) from None
    if ext == '.csv':
        return _voyages_csv(text, path)
    if ext not in ('.yaml', '.yml'):
        raise ValueError('voyages file %r must end in .yaml, .yml or .csv, got %r'
                         % (os.fspath(path), ext))
    import yaml
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ValueError('voyages file %r is not valid YAML: %s' % (os.fspath(path), exc)) \
            from None
    if isinstance(data, dict) and set(data) == {'voyages'}:
        data = data['voyages']
    if not isinstance(data, list) or not data:
        raise ValueError('voyages file %r must hold a non-empty list of voyages (or '
                         'voyages: [...]), got %r' % (os.fspath(path), data))
    out = []
    for k, item in enumerate(data):
        if not isinstance(item, dict):
            raise ValueError('voyages[%d] must be a mapping, got %r' % (k, item))
        unknown = sorted(set(item) - {'name', 'from', 'to', 'departure', 'ship', 'objective',
                                      'arrive_by', 'cost'})
        missing = [key for key in ('name', 'from', 'to', 'departure', 'ship') if key not in item]
        if unknown or missing:
            raise ValueError('voyages[%d] must have the keys name, from, to, departure, ship '
                             '(missing %s, unknown %s), got %r' % (k, missing, unknown, item))
        ship = item['ship']
        out.append({'name': str(item['name']), 'from': item['from'], 'to': item['to'],
                    'departure': item['departure'],
                    'ship': {'model': ship} if isinstance(ship, str) else ship,
                    'objective': item.get('objective'), 'arrive_by': item.get('arrive_by'),
                    'cost': item.get('cost'),
                    '_base': os.path.dirname(os.path.abspath(os.fspath(path)))})
    return out


def _voyages_csv(text, path):
    """Return the voyages of CSV text (header :data:`VOYAGE_CSV_COLUMNS`)."""
    reader = csv.DictReader(text.splitlines())
    header = reader.fieldnames or []
    missing = [c for c in VOYAGE_CSV_COLUMNS if c != 'speed_kn' and c not in header]
    if missing:
        raise ValueError('voyages file %r must have the columns %s, missing %s'
                         % (os.fspath(path), ', '.join(VOYAGE_CSV_COLUMNS[:-1]), missing))
    out = []
    for k, row in enumerate(reader):
        where = 'voyages file %r row %d' % (os.fspath(path), k + 2)

        def number(key):
            try:
                return float(row[key])
            except (TypeError, ValueError):
                raise ValueError('%s: %s must be a number, got %r' % (where, key, row[key])) \
                    from None
        ship = {'model': (row['ship'] or '').strip()}
        if (row.get('speed_kn') or '').strip():
            ship['speed_kn'] = number('speed_kn')
        out.append({'name': (row['name'] or '').strip(),
                    'from': [number('from_lat'), number('from_lon')],
                    'to': [number('to_lat'), number('to_lon')],
                    'departure': (row['departure'] or '').strip(), 'ship': ship})
    if not out:
        raise ValueError('voyages file %r holds no voyage' % os.fspath(path))
    return out


def fleet_jobs(sc, voyages):
    """
    Return ``(jobs, notes)``: a :class:`~ship_routing.batch.Job` per voyage, scenario's chart.

    Each voyage's ends must lie in the scenario's forecast box
    (:meth:`~ship_routing.files.scenario.Scenario.search_box_xy`); an end on
    land (a harbour) is moved to the nearest navigable cell within
    ``MAX_END_MOVE_NM``, with a note.  ValueError names the voyage.
    """
    from ship_routing import batch
    from ship_routing.files import export
    from ship_routing.files import objectives as objective_keys
    from ship_routing.files import scenario as scn
    from ship_routing.files.report import position_text
    from ship_routing.geo import coastline
    names = [v['name'] for v in voyages]
    for name in names:
        if not name:
            raise ValueError('voyage name must be non-empty text, got %r' % (name,))
    if len(set(names)) != len(names):
        raise ValueError('voyage names must be unique, got %s' % names)
    x0, x1, y0, y1 = sc.search_box_xy()
    jobs, notes = [], {}
    for v in voyages:
        label = 'voyage %r' % v['name']
        try:
            ends = [scn._position(v[key], key) for key in ('from', 'to')]
            departure = export.parse_utc(v['departure'], 'departure')
            voyage = None
            if objective_keys.is_ship_file(v['ship']):
                performance, particulars, given = objective_keys.read_ship(v['ship'],
                                                                           v.get('_base'))
                given = objective_keys.voyage_period(
                    performance, given, sc.waves, sc.chart.to_chart(*ends[0]),
                    sc.chart.to_chart(*ends[1]), seconds_on_clock(sc, departure))
                voyage = objective_keys.voyage(performance, given, v.get('objective'),
                                               v.get('arrive_by'), v.get('cost'), departure)
                ship, min_speed_ms = voyage.ship_at(voyage.power_limit_kw), \
                    given['min_speed_ms']
            else:
                particulars = v['ship']
                ship, min_speed_ms = scn._ship(v['ship'])
                objective_keys.voyage(None, None, v.get('objective'), v.get('arrive_by'),
                                      v.get('cost'), departure)
            rules = voyage_rules(sc.safety, particulars)
            if voyage is not None and rules is not None and rules.avoided:
                voyage = dataclasses.replace(voyage, safety=rules)   # its schedule keeps out
            if rules is not None:
                ship = rules.limit(ship)         # the scenario's avoid rules, this ship's size
        except ValueError as exc:
            raise ValueError('%s: %s' % (label, exc)) from None
        notes[v['name']] = []
        xys = []
        for key, position in zip(('from', 'to'), ends):
            xy = tuple(float(c) for c in sc.chart.to_chart(*position))
            if not (x0 <= xy[0] <= x1 and y0 <= xy[1] <= y1):
                raise ValueError('%s: %s %s lies outside the forecast box of the scenario %r; '
                                 'plan it with a scenario of its own'
                                 % (label, key, position_text(*position), sc.source))
            if sc.land is not None and bool(sc.land.is_land(*xy)):
                try:
                    moved, dist = coastline.nearest_navigable(
                        sc.land, xy, units.nm_to_m(scn.MAX_END_MOVE_NM))
                except ValueError:
                    raise ValueError('%s: %s %s is on land with no navigable cell within %g '
                                     'n mi' % (label, key, position_text(*position),
                                               scn.MAX_END_MOVE_NM)) from None
                xy = tuple(float(c) for c in moved)
                notes[v['name']].append('%s %s lies in a cell without navigable sea (land '
                                        'or no forecast data): moved %.1f n mi to the '
                                        'nearest navigable cell' % (
                                            key, position_text(*position),
                                            units.m_to_nm(dist)))
            xys.append(xy)
        if xys[0] == xys[1]:
            raise ValueError('%s: to must differ from from, got %r' % (label, ends[1]))
        jobs.append(batch.Job(v['name'], ship, xys[0], xys[1],
                              settings_of(sc, max(min_speed_ms, sc.min_speed_ms)),
                              seconds_on_clock(sc, departure), voyage=voyage))
        v['_ends'], v['_departure'], v['_rules'] = ends, departure, rules
    return jobs, notes


#: A voyage's ship keys that make it a ship of its own size for the IMO rules.
OWN_PARTICULARS = ('length_m', 'roll_period_s', 'gm_m', 'beam_m', 'draught_m')


def voyage_rules(rules, ship):
    """
    Return the scenario's IMO ``rules`` for a voyage's ship (None when none is on).

    The scenario's rules and margins; the ship's particulars (length, roll
    period or GM and beam, as a scenario's ``ship`` gives them) when the
    voyage's ship (or its ship file) gives any, else the scenario's.
    ValueError names the missing key (e.g. the roll period of a rolling rule).
    """
    if rules is None:
        return None
    own = ship if isinstance(ship, dict) else {}
    if not any(k in own for k in OWN_PARTICULARS):
        return rules
    from ship_routing.files import scenario as scn
    from ship_routing.sea import adverse_weather as aw
    from ship_routing.sea import imo_avoidance as imo
    used = [n for n, r in rules.rules.items() if r != 'off']
    if own.get('length_m') is None:
        raise ValueError('ship.length_m is required with safety.%s: %s, got nothing'
                         % (used[0], rules.rules[used[0]]))
    length = scn._number(own['length_m'], 'ship.length_m', above=0.0)
    roll = scn._roll_period(own, length, [n for n in used if n in imo.NEED_ROLL], rules.rules)
    return imo.SafetyRules(rules.rules, aw.ShipParticulars(length, roll), rules.margins,
                           rules.min_hs_m)


def fleet_summary(sc, voyages, outcomes, notes, jobs=None):
    """
    Return the report of a fleet (keys :data:`FLEET_KEYS`) and the waypoints per voyage.

    With ``jobs`` (:func:`fleet_jobs`' own), each voyage's ``safety``
    (:func:`route_safety` with its ship) and the waypoints' safety notes.
    """
    import dataclasses
    from ship_routing.files import export
    from ship_routing.solve import safety_report
    rows, waypoints = [], {}
    fields = fields_of(sc)
    for k, (v, o) in enumerate(zip(voyages, outcomes)):
        route = o.route
        safety = None
        if route is not None:
            waypoints[v['name']] = export.route_waypoints(route, sc.chart, v['_departure'])
        if route is not None and jobs is not None:
            rules = v.get('_rules')
            on = rules is not None and bool(rules.avoided or rules.warned)
            sea = fields.sea(jobs[k].ship, jobs[k].settings)
            events = safety_report.route_events(sea, route, rules) if on else ()
            safety = safety_report.batch_safety(
                events, rules if on else None,
                safety_report.zone_costs(fields.penalty, route, fields.chart_scale))
            notes_of = safety_report.leg_notes(events, len(waypoints[v['name']]))
            waypoints[v['name']] = [dataclasses.replace(w, safety=n) for w, n in
                                    zip(waypoints[v['name']], notes_of)]
        ship = dict(v['ship'])
        rows.append({
            'name': v['name'], 'from': list(v['_ends'][0]), 'to': list(v['_ends'][1]),
            'ship': ship.pop('model') if len(ship) == 1 and 'model' in ship else ship,
            'departure_utc': _iso(v['_departure']),
            'arrival_utc': None if route is None else _iso(
                v['_departure'] + dt.timedelta(seconds=route.travel_time_s)),
            'travel_time_h': None if route is None else _hours(route.travel_time_s),
            'great_circle_time_h': None if route is None else _hours(route.great_circle_time_s),
            'time_saved_h': None if route is None else _hours(
                route.great_circle_time_s - route.travel_time_s),
            'distance_nm': None if route is None else units.m_to_nm(route.distance_m),
            'max_hs_m': None if not math.isfinite(o.max_hs_m) else o.max_hs_m,
            'converged': None if route is None else bool(route.converged),
            'n_waypoints': len(waypoints.get(v['name'], ())),
            'error': o.error or None,
            'warnings': notes[v['name']] + ([] if route is None else list(route.warnings)),
            'safety': safety})
        rows[-1].update(_voyage_keys(route, v['_departure']))
    summary = {'scenario': sc.name, 'source': sc.source, 'n_voyages': len(rows),
               'n_planned': len(waypoints),
               'voyages': [{key: r[key] for key in FLEET_VOYAGE_KEYS} for r in rows],
               'exports': [],
               'warnings': _outside_forecast(sc, [o.departure_time_s for o in outcomes],
                                             'departure')}
    return {key: summary[key] for key in FLEET_KEYS}, waypoints


def _voyage_keys(route, departure_utc):
    """Return a fleet row's objective, RTA, lateness, fuel and CO2 (None without them)."""
    out = {'objective': 'time' if route is None else route.objective, 'arrive_by_utc': None,
           'late_h': None, 'fuel_t': None, 'co2_t': None}
    if route is None or route.water_speed_ms is None:
        return out
    if math.isfinite(route.required_s):
        out['arrive_by_utc'] = _iso(departure_utc + dt.timedelta(seconds=route.required_s))
        out['late_h'] = _hours(route.late_s)
    out['fuel_t'] = route.fuel_kg / 1000.0
    out['co2_t'] = route.co2_kg / 1000.0
    return out


def fleet_geojson(summary, waypoints):
    """Return one RFC 7946 FeatureCollection: a route feature per planned voyage."""
    from ship_routing.files import export
    features = []
    for row in summary['voyages']:
        if row['name'] not in waypoints:
            continue
        props = {k: row[k] for k in ('ship', 'travel_time_h', 'great_circle_time_h',
                                     'time_saved_h', 'distance_nm', 'max_hs_m', 'objective',
                                     'arrive_by_utc', 'late_h', 'fuel_t', 'co2_t', 'safety')}
        collection = export.to_geojson(waypoints[row['name']], name=row['name'],
                                       properties=props)
        features.append(collection['features'][0])
    return {'type': 'FeatureCollection', 'features': features}


def fleet_csv(waypoints):
    """Return CSV text: ``name`` and the export.CSV_COLUMNS, one waypoint of a voyage a row."""
    import io
    from ship_routing.files import export
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator='\n')
    writer.writerow(('name',) + export.CSV_COLUMNS)
    for name, points in waypoints.items():
        for w in points:
            writer.writerow([name] + [export._csv_cell(getattr(w, key))
                                      for key in export.CSV_COLUMNS])
    return buffer.getvalue()


FLEET_COLUMNS = [
    ('name', 'voyage', 's'),
    ('ship', 'ship', lambda v: v if isinstance(v, str) else ' '.join(
        [str(v.get('model', v.get('file')))]
        + ['%s %g' % (k, x) for k, x in v.items() if k not in ('model', 'file')])),
    ('departure_utc', 'departure (UTC)', 's'),
    ('arrival_utc', 'arrival (UTC)', lambda v: v or '-'),
    ('travel_time_h', 'travel h', _text_h),
    ('time_saved_h', 'saved h', _text_h),
    ('distance_nm', 'n mi', lambda v: _text_h(v, '.0f')),
    ('max_hs_m', 'max Hs m', _text_h),
    ('converged', 'converged', _yes),
    ('error', 'note', lambda v: v or ''),
]


def cmd_fleet(args, out):
    """Plan every voyage of a file against one scenario's forecast; report and export them."""
    from ship_routing import batch
    _check_run_options(args)
    for option, path, ext in (('--export-geojson', args.export_geojson, ('.geojson', '.json')),
                              ('--export-csv', args.export_csv, ('.csv',))):
        if path is not None and os.path.splitext(path)[1].lower() not in ext:
            raise ValueError('%s must name a %s file, got %r' % (option, ' or '.join(ext), path))
    voyages = read_voyages(args.voyages)
    sc = _load(args)
    jobs, notes = fleet_jobs(sc, voyages)
    with _run_options(args) as options:
        outcomes = batch.run(jobs, {'forecast': fields_of(sc)}, **options)
    summary, waypoints = fleet_summary(sc, voyages, outcomes, notes, jobs)
    if args.export_geojson:
        with open(args.export_geojson, 'w', encoding='utf-8') as handle:
            handle.write(to_json(fleet_geojson(summary, waypoints)) + '\n')
        summary['exports'].append(args.export_geojson)
    if args.export_csv:
        with open(args.export_csv, 'w', encoding='utf-8', newline='') as handle:
            handle.write(fleet_csv(waypoints))
        summary['exports'].append(args.export_csv)
    code = 0 if summary['n_planned'] == summary['n_voyages'] else 1
    if args.json:
        out.write(to_json(summary) + '\n')
        return code
    lines = ['Fleet of %d voyages against %s (%s): %d planned'
             % (summary['n_voyages'], sc.name, sc.source, summary['n_planned']), '',
             format_table(summary['voyages'], _with_fuel(FLEET_COLUMNS, summary['voyages'])),
             '']
    if any(r['safety'] for r in summary['voyages']):
        lines.append(SAFETY_NOTE)
    for row in summary['voyages']:
        for text in row['warnings']:
            lines.append('%s: warning: %s' % (row['name'], text))
    for text in summary['warnings']:
        lines.append('warning: %s' % text)
    for path in summary['exports']:
        lines.append('Routes written to %s' % path)
    out.write('\n'.join(lines) + '\n')
    return code


# --------------------------------------------------------------------------
# the parsers


def add_parsers(sub):
    """Add the subcommands ``sweep``, ``ensemble`` and ``fleet`` to ``ship-routing``'s ``sub``."""
    import argparse
    raw = argparse.RawDescriptionHelpFormatter
    sweep = sub.add_parser(
        'sweep', help='the best departure time over a window', formatter_class=raw,
        description=_epilog('Plan one route of a scenario per departure from --from to --to '
                            "every --every-h hours (on the forecasts' clock) and mark the "
                            'departure of least travel time.'),
        epilog=_epilog('--json keys: ' + ', '.join(SWEEP_KEYS) + '.',
                       'Each of "departures": ' + ', '.join(SWEEP_ROW_KEYS) + '.',
                       'Exit code 0 with a route, 1 when no departure could be planned, '
                       '2 on bad input.'))
    sweep.add_argument('scenario', metavar='SCENARIO.yaml', help='the scenario file')
    sweep.add_argument('--from', dest='from_', required=True, metavar='ISO_UTC',
                       help='the first departure, e.g. 2026-01-15T00:00:00Z')
    sweep.add_argument('--to', required=True, metavar='ISO_UTC',
                       help='the last departure (included when a step lands on it)')
    sweep.add_argument('--every-h', type=float, required=True, metavar='H',
                       help='hours between departures (at most %d departures)'
                       % MAX_DEPARTURES)
    _add_forecast_options(sweep)
    from ship_routing.cli import add_objective_options
    add_objective_options(sweep)
    sweep.add_argument('--plot', metavar='FILE.png',
                       help='draw travel time and arrival against departure')
    _add_run_options(sweep)
    sweep.set_defaults(func=cmd_sweep)

    ens = sub.add_parser(
        'ensemble', help='a robust route over the members of an ensemble forecast',
        formatter_class=raw,
        description=_epilog('Plan a route in each --member (a wave file read as the '
                            "scenario's sea.waves; a file of several members, as ECMWF's "
                            "ENS, gives one member each) and in the scenario's own waves (the "
                            'deterministic forecast), sail every route through every member '
                            'and recommend the one of least --objective travel time; with a '
                            "ship file's objective fuel or cost, sail every route's schedule "
                            'for the required arrival through every member and recommend the '
                            'one of least --objective lateness, then fuel (or cost).'),
        epilog=_epilog('--json keys: ' + ', '.join(ENSEMBLE_KEYS) + '.',
                       'Each of "routes": ' + ', '.join(ENSEMBLE_ROUTE_KEYS) + '.',
                       'Exit code 0 with a recommendation, 1 when no member could be '
                       'planned, 2 on bad input.'))
    ens.add_argument('scenario', metavar='SCENARIO.yaml', help='the scenario file')
    ens.add_argument('--member', action='append', metavar='FILE',
                     help="a member's wave forecast (GRIB2 or NetCDF), or a file of several "
                          'members (each one a member, named FILE_STEM:N); repeat for each')
    ens.add_argument('--objective', choices=('mean', 'p90', 'worst'), default='mean',
                     help='the statistic of the travel times (fuel or cost: lateness, '
                          'then fuel or cost) over the members the recommended route '
                          'minimises (default mean)')
    ens.add_argument('--departure', metavar='ISO_UTC',
                     help="the departure (default: the scenario's)")
    _add_forecast_options(ens)
    ens.add_argument('--plot', metavar='FILE.png',
                     help='draw the member routes and the recommended one over the mean '
                          'significant wave height of the members')
    _add_run_options(ens)
    ens.set_defaults(func=cmd_ensemble)

    fleet = sub.add_parser(
        'fleet', help='plan a list of voyages against one forecast', formatter_class=raw,
        description=_epilog('Plan every voyage of a YAML or CSV file against the forecast '
                            'of --scenario (its chart, sea, land and solver settings) and '
                            'export them together. YAML: a list of {name, from: {lat, lon}, '
                            'to, departure, ship: MODEL or {model, speed_kn} or {file: '
                            'SHIP.yaml, power_kw, wave_period_s} (relative to the voyages '
                            'file), objective, arrive_by, cost}; CSV columns: '
                            + ', '.join(VOYAGE_CSV_COLUMNS) + ' (speed_kn optional).'),
        epilog=_epilog('--json keys: ' + ', '.join(FLEET_KEYS) + '.',
                       'Each of "voyages": ' + ', '.join(FLEET_VOYAGE_KEYS) + '.',
                       'Exit code 0 when every voyage is planned, 1 when one is not, '
                       '2 on bad input.'))
    fleet.add_argument('voyages', metavar='VOYAGES.yaml|.csv', help='the voyages file')
    fleet.add_argument('--scenario', required=True, metavar='SCENARIO.yaml',
                       help='the scenario whose forecast, chart, land and settings are used')
    _add_forecast_options(fleet)
    fleet.add_argument('--export-geojson', metavar='FILE.geojson',
                       help='write one FeatureCollection: a route LineString per voyage')
    fleet.add_argument('--export-csv', metavar='FILE.csv',
                       help='write one CSV: name and the waypoint columns of every voyage')
    _add_run_options(fleet)
    fleet.set_defaults(func=cmd_fleet)
    return sub


__all__ = ['add_parsers', 'clock_zero', 'cmd_ensemble', 'cmd_fleet', 'cmd_sweep',
           'departure_times', 'ensemble_inputs', 'fleet_csv', 'fleet_geojson', 'fleet_jobs',
           'member_names', 'read_voyages']

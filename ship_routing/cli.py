# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ``ship-routing`` command: plan, report in nautical units, plot, export.

SPEC §7.  Every subcommand prints a table a navigator reads by default and
stable-keyed JSON with ``--json``.  Inputs on the command line are nautical
(n mi, knots, feet, degrees); they are converted to SI here, at the edge, and
the solver's SI results are converted back for the report.
"""

import argparse
import atexit
import gc
import math
import sys
import textwrap
import time

from ship_routing import blas_threads
from ship_routing import units
from ship_routing.files.report import dash_missing, format_table, position_text, to_json

DEFAULT_HMAX_FT = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)


def _positive_float(name):
    """Return an argparse type that accepts a finite float > 0 for ``name``."""
    def parse(text):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError('%s must be a number, got %r' % (name, text))
        if not value > 0.0 or value == float('inf'):
            raise argparse.ArgumentTypeError('%s must be a finite number > 0, got %r'
                                             % (name, text))
        return value
    return parse


def _finite_float(name):
    """Return an argparse type that accepts a finite float for ``name``."""
    def parse(text):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError('%s must be a number, got %r' % (name, text))
        if value != value or value in (float('inf'), float('-inf')):
            raise argparse.ArgumentTypeError('%s must be finite, got %r' % (name, text))
        return value
    return parse


# --------------------------------------------------------------------------
# hamilton: the benchmark of SPEC §5


def solve_hamilton(case, hmax_ft, spacing_nm=60.0, **solver_options):
    """
    Solve the Hamilton benchmark for one wave height; return (sea, route, solve_s).

    ``solver_options`` go to :func:`ship_routing.solve.planner.plan_route`, e.g.
    ``method='relaxation'`` for the thesis' relaxation, ``'newton'`` for
    Newton on the chord frame (default ``'fast'``: the global search and
    the corridor optimiser).
    """
    from ship_routing.sea import hamilton_sea
    from ship_routing.sea import motion
    from ship_routing.solve import planner
    sea = motion.Sea(hamilton_sea.benchmark_ship(case),
                     waves=hamilton_sea.HamiltonSea(hmax_ft))
    start = time.perf_counter()
    route = planner.plan_route(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=case,
                               spacing_m=units.nm_to_m(spacing_nm), **solver_options)
    return sea, route, time.perf_counter() - start


def hamilton_row(case, hmax_ft, route, solve_s):
    """Return the report row of one benchmark solve, in nautical units (stable keys)."""
    return {
        'case': case,
        'hmax_ft': hmax_ft,
        'great_circle_time_h': units.s_to_h(route.great_circle_time_s),
        'min_time_h': units.s_to_h(route.travel_time_s),
        'time_saved_h': units.s_to_h(route.great_circle_time_s - route.travel_time_s),
        'max_displacement_nm': units.m_to_nm(route.max_displacement_m),
        'sweeps': int(route.sweeps),
        'solve_ms': 1e3 * solve_s,
        'converged': bool(route.converged),
    }


HAMILTON_COLUMNS = [
    ('hmax_ft', 'Hmax ft', '.0f'),
    ('great_circle_time_h', 'GC time h', '.2f'),
    ('min_time_h', 'min time h', '.2f'),
    ('time_saved_h', 'saved h', '.2f'),
    ('max_displacement_nm', 'max displ n mi', '+.1f'),
    ('sweeps', 'sweeps', 'd'),
    ('solve_ms', 'solve ms', '.0f'),
    ('converged', 'converged', lambda v: 'yes' if v else 'NO'),
]


def cmd_hamilton(args, out):
    """Run the Hamilton benchmark for each wave height and report it."""
    _check_hamilton_export(args)
    rows, solved = [], []
    for hmax in args.hmax:
        sea, route, solve_s = solve_hamilton(args.case, hmax, spacing_nm=args.spacing_nm,
                                             method=args.method)
        rows.append(hamilton_row(args.case, hmax, route, solve_s))
        solved.append((hmax, sea, route))
    if args.plot:
        from ship_routing.files import plotting
        plotting.plot_hamilton(solved, args.case, args.plot)
    exported = _hamilton_export(args, solved)
    if args.json:
        out.write(to_json(rows) + '\n')
        return 0
    out.write('Hamilton benchmark sea, Case %d (%s), %g n mi stations, '
              'great circle (0, 0) -> (4800, 0) n mi\n'
              % (args.case, 'James sectors' if args.case == 1 else 'eq. 13 continuous',
                 args.spacing_nm))
    out.write(format_table(rows, HAMILTON_COLUMNS) + '\n')
    out.write('max displ: largest displacement from the great circle, '
              'negative = south (starboard of an eastbound ship).\n')
    if args.plot:
        out.write('Picture written to %s\n' % args.plot)
    for path, fmt in exported:
        out.write('Route of Hmax %g ft written to %s (%s)\n' % (args.hmax[-1], path, fmt))
    return 0


def _check_hamilton_export(args):
    """Refuse a bad ``--export`` before solving: known extension, ``--origin`` for maps."""
    from ship_routing.files import export
    for path in args.export or ():
        fmt = export.route_format(path)
        if fmt in ('gpx', 'geojson') and args.origin is None:
            raise ValueError('--export %s needs --origin LAT LON: the benchmark chart has no '
                             'place on the earth until you give one (CSV alone does not)'
                             % path)
    if args.origin is not None:
        _position('--origin', *args.origin)
        if abs(args.origin[0]) >= 89.0:
            raise ValueError('--origin latitude must be within (-89, 89) degrees for a '
                             'Lambert chart, got %r' % args.origin[0])
    if args.departure is not None:
        export.parse_utc(args.departure, '--departure')


def hamilton_chart(origin):
    """
    Return the Lambert chart (SPEC §2.1) placing the benchmark's origin at ``origin``.

    ``origin`` is (lat, lon) of the departure, the chart origin; standard
    parallels 30° and 60° in its hemisphere, on the navigator's sphere.  The
    benchmark route then runs 4800 n mi along the chart's +x axis.
    """
    from ship_routing.geo.chart import LambertChart
    sign = -1.0 if origin[0] < 0.0 else 1.0
    return LambertChart(origin[0], origin[1], 30.0 * sign, 60.0 * sign)


def _hamilton_export(args, solved):
    """Write the route of the LAST Hmax solved to every ``--export`` file; return (path, fmt)."""
    if not args.export:
        return []
    from ship_routing.files import export
    hmax, _, route = solved[-1]
    chart = None if args.origin is None else hamilton_chart(args.origin)
    waypoints = export.route_waypoints(route, chart, args.departure)
    name = 'Hamilton benchmark, Case %d, Hmax %g ft' % (args.case, hmax)
    props = {'case': args.case, 'hmax_ft': hmax, 'great_circle_time_h':
             units.s_to_h(route.great_circle_time_s)}
    return [(path, export.write_route(path, waypoints, name=name, properties=props))
            for path in args.export]


# --------------------------------------------------------------------------
# plan: a route from a scenario file (SPEC §7)

#: Keys of a plan's objective and fuel (issue #20): null with Hamilton's speed models.
VOYAGE_KEYS = ('objective', 'arrive_by_utc', 'late_h', 'earliest_arrival_h', 'fuel_t',
               'co2_t', 'mean_speed_kn', 'mean_power_kw', 'eta_window_utc', 'wait_h')


def voyage_summary(scenario, route):
    """
    Return the plan's objective, RTA and fuel (keys VOYAGE_KEYS; nautical units).

    ``arrive_by_utc`` the required arrival, ``late_h`` how late on it (0 when
    met), ``earliest_arrival_h`` the fastest arrival on the route at the power
    limit (hours after departure), ``fuel_t`` and ``co2_t`` for the voyage,
    ``mean_speed_kn`` (through water) and ``mean_power_kw`` weighted by time;
    with an ETA window ``eta_window_utc`` [earliest, latest] and ``wait_h``
    how long the ship waits for the earliest (0 when it arrives no earlier).
    """
    import datetime as dt

    import numpy as np
    from ship_routing.files import export
    out = dict.fromkeys(VOYAGE_KEYS)
    out['objective'] = getattr(route, 'objective', 'time')
    speed = getattr(route, 'water_speed_ms', None)
    if speed is None:
        return out
    required = route.required_s
    if math.isfinite(required):
        out['arrive_by_utc'] = export.iso_utc(scenario.departure_utc
                                              + dt.timedelta(seconds=required))
        out['late_h'] = units.s_to_h(route.late_s)
    out['earliest_arrival_h'] = units.s_to_h(route.earliest_s)
    window = route.options.get('eta_window_s')
    if window is not None:
        out['eta_window_utc'] = [export.iso_utc(scenario.departure_utc + dt.timedelta(seconds=w))
                                 for w in window]
        out['wait_h'] = units.s_to_h(route.options['wait_s'])
    out['fuel_t'] = route.fuel_kg / 1000.0
    out['co2_t'] = route.co2_kg / 1000.0
    dt_s = np.diff(np.asarray(route.eta_s, dtype=float))
    if dt_s.size and np.all(np.isfinite(dt_s)) and dt_s.sum() > 0.0:
        out['mean_speed_kn'] = float(units.ms_to_kn(np.sum(np.asarray(speed) * dt_s)
                                                    / dt_s.sum()))
        out['mean_power_kw'] = float(np.sum(np.asarray(route.power_kw) * dt_s) / dt_s.sum())
    return out


#: Keys of ``plan --json``, in order (stable for scripts).
PLAN_KEYS = ('scenario', 'source', 'from', 'to', 'departure_utc', 'arrival_utc',
             'travel_time_h', 'great_circle_time_h', 'time_saved_h', 'distance_nm',
             'earth_distance_nm', 'great_circle_nm', 'great_circle_course_true_deg',
             'max_displacement_nm',
             'initial_heading_true_deg', 'case', 'method', 'converged', 'feasible',
             'message', 'solve_ms', 'n_waypoints', 'waypoints', 'exports', 'plot',
             'notes', 'warnings') + VOYAGE_KEYS + ('safety', 'explain')
#: Keys of each waypoint in ``plan --json`` (the ship_routing.files.export.Waypoint fields).
WAYPOINT_KEYS = ('index', 'lat_deg', 'lon_deg', 'x_m', 'y_m', 'elapsed_h', 'eta_utc',
                 'heading_true_deg', 'course_true_deg', 'sog_kn', 'speed_kn', 'power_kw',
                 'fuel_t', 'safety')
#: The waypoint table stays under this many rows unless --every is given.
PLAN_TABLE_ROWS = 24


def plan_summary(scenario, route, waypoints, solve_s, safety=None, explain=None):
    """
    Return the navigator's summary of a planned scenario (nautical units; keys PLAN_KEYS).

    ``distance_nm`` is the distance the route sails on the earth, as the
    solver priced it (chart lengths divided by the chart's scale factor);
    ``earth_distance_nm`` the sum of the great-circle legs between the
    waypoints (the same to the discretisation); ``great_circle_nm`` the
    great circle from departure to arrival.  ``max_displacement_nm`` is
    signed: + to port (left) of the great circle, − to starboard.
    ``exports`` and ``plot`` are filled in by the command; ``notes`` are
    what the forecast readers say about the files; ``warnings`` the
    scenario's (departure outside a forecast, end points moved off land) and
    the route's (a forecast held past its valid times); ``safety`` the IMO
    rules' verdict (:func:`ship_routing.solve.safety_report.summary`: rules,
    events per waypoint, what slowing cost, each penalty zone's n mi inside and
    hours paid), ``explain`` the rows of
    :func:`ship_routing.files.explain.explain` (None without ``--explain``).
    """
    import numpy as np
    from ship_routing.files import export
    from ship_routing.geo import sailings
    gc = sailings.great_circle(*scenario.start, *scenario.goal, earth=scenario.earth)
    lat = np.array([w.lat_deg for w in waypoints])
    lon = np.array([w.lon_deg for w in waypoints])
    legs = sailings.great_circle(lat[:-1], lon[:-1], lat[1:], lon[1:], earth=scenario.earth)
    finite = math.isfinite(route.travel_time_s)
    summary = {
        'scenario': scenario.name,
        'source': scenario.source,
        'from': list(scenario.start),
        'to': list(scenario.goal),
        'departure_utc': export.iso_utc(scenario.departure_utc),
        'arrival_utc': export.iso_utc(waypoints[-1].eta_utc),
        'travel_time_h': units.s_to_h(route.travel_time_s),
        'great_circle_time_h': units.s_to_h(route.great_circle_time_s),
        'time_saved_h': (units.s_to_h(route.time_saved_s)
                         if finite and math.isfinite(route.great_circle_time_s) else None),
        'distance_nm': units.m_to_nm(route.distance_m),
        'earth_distance_nm': units.m_to_nm(float(np.sum(legs.distance_m))),
        'great_circle_nm': units.m_to_nm(gc.distance_m),
        'great_circle_course_true_deg': float(gc.initial_course_deg),
        'max_displacement_nm': units.m_to_nm(route.max_displacement_m),
        'initial_heading_true_deg': waypoints[0].heading_true_deg,
        'case': int(route.case),
        'method': route.method,
        'converged': bool(route.converged),
        'feasible': bool(route.feasible),
        'message': route.message,
        'solve_ms': 1e3 * solve_s,
        'n_waypoints': len(waypoints),
        'waypoints': [w.to_dict() for w in waypoints],
        'exports': [],
        'plot': None,
        'notes': list(getattr(scenario, 'notes', ())),
        'warnings': list(getattr(scenario, 'warnings', ())) + list(route.warnings),
        'safety': safety,
        'explain': explain,
    }
    summary.update(voyage_summary(scenario, route))
    return {key: summary[key] for key in PLAN_KEYS}


def _table_every(n, every=None):
    """Return the stride of the waypoint table (``--every`` or one that keeps it short)."""
    if every is not None:
        return every
    return max(1, -(-n // PLAN_TABLE_ROWS))


def plan_table_rows(waypoints, every):
    """Return the table rows of every ``every``-th waypoint, always with the arrival."""
    chosen = list(range(0, len(waypoints), every))
    if chosen[-1] != len(waypoints) - 1:
        chosen.append(len(waypoints) - 1)
    rows = []
    for i in chosen:
        w = waypoints[i]
        rows.append({
            'wp': w.index,
            'position': position_text(w.lat_deg, w.lon_deg),
            'eta': w.eta_utc.strftime('%d %b %H%MZ') if w.eta_utc is not None else '-',
            'elapsed_h': w.elapsed_h,
            'steer': w.heading_true_deg, 'cmg': w.course_true_deg, 'sog': w.sog_kn,
            'stw': w.speed_kn, 'power': w.power_kw, 'fuel': w.fuel_t})
    return rows


PLAN_COLUMNS = [
    ('wp', 'WP', 'd'),
    ('position', 'position', 's'),
    ('eta', 'ETA (UTC)', 's'),
    ('elapsed_h', 'elapsed h', '.1f'),
    ('steer', 'steer °T', dash_missing('05.1f')),
    ('cmg', 'CMG °T', dash_missing('05.1f')),
    ('sog', 'SOG kn', dash_missing('.1f')),
]
#: The waypoint table's columns with a ship's speed-power-fuel model.
PLAN_FUEL_COLUMNS = PLAN_COLUMNS + [
    ('stw', 'STW kn', dash_missing('.2f')),
    ('power', 'power kW', dash_missing('.0f')),
    ('fuel', 'fuel t', dash_missing('.1f')),
]


def cmd_plan(args, out):
    """Plan the route of a scenario file, report it, and draw and export it on request."""
    from ship_routing.files import forecast_cache
    # The forecasts read are written to their cache while the plan is solved (issue 17).
    with forecast_cache.written_behind():
        return _plan(args, out)


def _plan(args, out):
    """:func:`cmd_plan` itself."""
    import dataclasses
    from ship_routing.files import explain
    from ship_routing.files import export
    from ship_routing.files import scenario as scn
    from ship_routing.solve import safety_report
    for path in args.export or ():
        export.route_format(path)
    from ship_routing.files import objectives
    sc = scn.load_scenario(args.scenario, waves=args.waves, currents=args.currents,
                           land=args.land, sea_over_land_cells=args.sea_over_land_cells,
                           wind=args.wind)
    sc = objectives.with_objective(sc, args.objective, args.arrive_by, args.eta_window)
    plot_time = None
    if args.plot_time is not None:
        plot_time = export.parse_utc(args.plot_time, '--plot-time')
    if args.plot:
        from ship_routing.files import plotting
        plotting.require_coastline()
    start = time.perf_counter()
    route = sc.plan()
    solve_s = time.perf_counter() - start
    waypoints = export.route_waypoints(route, sc.chart, sc.departure_utc)
    events = safety_report.route_events(sc.sea(), route, sc.safety)
    waypoints = [dataclasses.replace(w, safety=note) for w, note in
                 zip(waypoints, safety_report.leg_notes(events, len(waypoints)))]
    rows = explain.explain(sc, route) if args.explain else None
    zones = safety_report.zone_costs(sc.penalty, route, sc.chart_scale)
    summary = plan_summary(sc, route, waypoints, solve_s,
                           safety_report.summary(events, sc.safety, zones), rows)
    props = {k: summary[k] for k in ('departure_utc', 'arrival_utc', 'travel_time_h',
                                     'great_circle_time_h', 'time_saved_h', 'distance_nm',
                                     'max_displacement_nm') + VOYAGE_KEYS}
    # A route that cannot be sailed is reported, never handed to chart software.
    for path in (args.export or ()) if route.feasible else ():
        export.write_route(path, waypoints, name=sc.name, properties=props)
        summary['exports'].append(path)
    every = _table_every(len(waypoints), args.every)
    if args.plot:
        _plan_plot(args.plot, sc, route, waypoints, summary, every, plot_time)
        summary['plot'] = args.plot
    code = 0 if route.feasible else 1
    if args.json:
        out.write(to_json(summary) + '\n')
        return code
    out.write(_plan_text(summary, waypoints, every))
    return code


def _plan_plot(path, sc, route, waypoints, summary, every, plot_time):
    """Draw the plan on the earth: coastline, graticule, wave height at ``plot_time``, ETAs."""
    import numpy as np
    from ship_routing.files import export
    from ship_routing.files import plotting
    gc_xy = sc.great_circle_xy()
    stride = max(every, len(waypoints) // 6)
    labels = [(route.xy[r['wp']], 'WP%d %s' % (r['wp'], r['eta']))
              for r in plan_table_rows(waypoints, stride)
              if r['wp'] == len(waypoints) - 1 or len(waypoints) - 1 - r['wp'] > stride // 2]
    when = sc.departure_utc if plot_time is None else plot_time
    t = sc.departure_time_s + (when - sc.departure_utc).total_seconds()
    saved = summary['time_saved_h']
    title = '%s, departure %s: %.1f h' % (sc.name, export.iso_utc(sc.departure_utc),
                                          summary['travel_time_h'])
    if saved is not None and math.isfinite(saved):
        title += ', saves %.1f h on the great circle' % saved
    elif not math.isfinite(route.great_circle_time_s):
        title += ' (the great circle is not navigable)'
    plotting.plot_route(sc.wave_field(np.vstack((route.xy, gc_xy)), n=(241, 161), t=t),
                        route.xy, gc_xy, path, title, currents=sc.currents, labels=labels,
                        chart=sc.chart, wave_time_label=export.iso_utc(when),
                        currents_t=t)


def _plan_text(s, waypoints, every):
    """Return the navigator's plain-text report of a plan summary."""
    def hours(h):
        return '-' if h is None or not math.isfinite(h) else '%.1f h' % h
    lines = [
        '%s (%s)' % (s['scenario'], s['source']),
        'From %s to %s' % (position_text(*s['from']), position_text(*s['to'])),
        'Departure %s   arrival %s' % (s['departure_utc'], s['arrival_utc'] or '-'),
        '  %-21s %-9s %7.1f n mi'
        % ('minimum-time route' if s['objective'] == 'time' else 'least-%s route' % s['objective'],
           hours(s['travel_time_h']), s['distance_nm']),
        '  great circle          %-9s %7.1f n mi, initial course %05.1f°T'
        % (hours(s['great_circle_time_h']), s['great_circle_nm'],
           s['great_circle_course_true_deg']),
        '  time saved            %s' % hours(s['time_saved_h']),
        '  largest displacement  %+.1f n mi from the great circle (+ port, − starboard)'
        % s['max_displacement_nm'],
        '  first course to steer %05.1f°T' % s['initial_heading_true_deg'],
        '  solver                Case %d, %s, %s in %.0f ms'
        % (s['case'], s['method'], 'converged' if s['converged'] else 'NOT converged',
           s['solve_ms']),
    ]
    if s['fuel_t'] is not None:
        lines.append('  objective             %s%s' % (
            s['objective'], '' if s['arrive_by_utc'] is None else
            ', arrive by %s (%s)' % (s['arrive_by_utc'], 'met' if not s['late_h'] else
                                     '%.2f h LATE: the earliest arrival' % s['late_h'])))
        if s['eta_window_utc'] is not None:
            lines.append('  ETA window            %s to %s%s' % (
                s['eta_window_utc'][0], s['eta_window_utc'][1],
                ': waits %.2f h for the earliest' % s['wait_h'] if s['wait_h'] else ''))
        lines.append('  fuel                  %.2f t, CO2 %.2f t; mean speed through water '
                     '%s kn, mean power %s kW'
                     % (s['fuel_t'], s['co2_t'], '-' if s['mean_speed_kn'] is None else
                        '%.2f' % s['mean_speed_kn'], '-' if s['mean_power_kw'] is None else
                        '%.0f' % s['mean_power_kw']))
    if not s['feasible']:
        lines.append('  NO NAVIGABLE ROUTE (nothing exported): %s' % s['message'])
    for text in s['notes']:
        lines.append('  note: %s' % text)
    for text in s['warnings']:
        lines.append('  warning: %s' % text)
    lines.extend(_safety_text(s['safety'], s['explain']))
    lines.append('')
    lines.append('Waypoints (every %d of %d; steer, CMG and SOG on the leg leaving each):'
                 % (every, s['n_waypoints']))
    columns = PLAN_COLUMNS if s['fuel_t'] is None else PLAN_FUEL_COLUMNS
    lines.append(format_table(plan_table_rows(waypoints, every), columns))
    for path in s['exports']:
        lines.append('Route written to %s' % path)
    if s['plot']:
        lines.append('Picture written to %s' % s['plot'])
    return '\n'.join(lines) + '\n'


SAFETY_COLUMNS = [
    ('waypoint', 'WP', 'd'),
    ('phenomenon', 'phenomenon', 's'),
    ('rule', 'rule', 's'),
    ('free_speed_kn', 'free kn', '.1f'),
    ('speed_kn', 'sailed kn', '.1f'),
    ('encounter_deg', 'α °', '03.0f'),
    ('encounter_period_s', 'T_E s', '.1f'),
    ('cost_h', 'cost h', '.2f'),
]
EXPLAIN_COLUMNS = [
    ('rule', 'rule', 's'),
    ('time_h', 'time h', '+.2f'),
    ('detour_nm', 'detour n mi', '+.1f'),
    ('without_h', 'without it h', '.2f'),
]


def _safety_text(safety, rows):
    """Return the report's lines on the IMO rules (every event) and on --explain's rows."""
    lines = []
    if safety and safety['rules']:
        on = ', '.join('%s %s' % (k.replace('_', ' '), r)
                       for k, r in safety['rules'].items() if r != 'off')
        lines += ['', 'IMO MSC.1/Circ.1228 (%s): %d event(s), slowing cost %.2f h'
                  % (on, len(safety['events']), safety['avoided_cost_h'])]
        if safety['events']:
            lines.append(format_table(safety['events'], SAFETY_COLUMNS))
    for zone in (safety or {}).get('zones') or ():
        lines.append('penalty zone %s: %.1f n mi inside, %.2f h paid'
                     % (zone['zone'], zone['inside_nm'], zone['paid_h']))
    if rows:
        lines += ['', 'What each rule costs (the route planned again without it):',
                  format_table(rows, EXPLAIN_COLUMNS)]
    return lines


# --------------------------------------------------------------------------
# fields: what a forecast file holds

FIELDS_COLUMNS = [
    ('name', 'variable', 's'),
    ('units', 'units', 's'),
    ('dims', 'dims', 's'),
    ('min', 'min', dash_missing('.4g')),
    ('max', 'max', dash_missing('.4g')),
    ('missing', 'missing', 'd'),
    ('long_name', 'long name', 's'),
]


def _axis_text(axis, hemispheres):
    """Return a grid axis [first, last, step] as text: ``70.000 to 25.000 by -0.167``."""
    first, last, step = axis
    return '%.3f to %.3f%s (degrees %s)' % (first, last, '' if step is None else
                                            ' by %+.4g' % step, hemispheres)


def _bathymetry_info(path, fmt):
    """Return :func:`ship_routing.files.bathymetry.describe` of a NetCDF file, or None."""
    if fmt != 'NetCDF':
        return None
    from ship_routing.files import bathymetry
    try:
        return bathymetry.describe(path)
    except bathymetry.BathymetryError:
        return None                         # not a bathymetry (a forecast, say)


def _bathymetry_lines(info):
    """Return the table lines of a bathymetry file: its variable, depth range, dry cells."""
    low, high = info['depth_m']
    what = ('height, m positive up: depth = -value' if info['positive'] == 'up'
            else 'depth, m positive down')
    lines = ['  bathymetry      %s (%s)' % (info['variable'], what)]
    lines.append('  depth           %s over %d of %d cells' % (
        '-' if low is None else '%.6g to %.6g m' % (low, high),
        info['cells'] - info['above_sea_cells'] - info['missing'], info['cells']))
    lines.append('  dry             %d cells (at or above sea level: never navigable)'
                 % info['above_sea_cells'])
    if info['missing']:
        lines.append('  no value        %d cells (the coastline decides there)' % info['missing'])
    return lines


def cmd_fields(args, out):
    """Print what a forecast or bathymetry file holds: variables, grid, times, ranges."""
    from ship_routing.files import forecast
    info = forecast.describe(args.file)
    bathy = _bathymetry_info(args.file, info['format'])
    if bathy is not None:
        info['bathymetry'] = {k: bathy[k] for k in ('variable', 'positive', 'depth_m',
                                                    'above_sea_cells', 'missing', 'cells')}
    if args.json:
        out.write(to_json(info) + '\n')
        return 0
    grid, times = info['grid'], info['valid_utc']
    fmt = info['format']
    if info.get('header_bytes'):
        fmt += ', after a %d-byte WMO bulletin header' % info['header_bytes']
    lines = ['%s (%s)' % (info['path'], fmt),
             '  reference time  %s' % (info['reference_utc'] or '-'),
             '  valid times     %d: %s' % (len(times), ' to '.join(
                 dict.fromkeys([times[0], times[-1]])) if times else '-')]
    if len(times) > 1:
        lines[-1] += ' (first step %s)' % _step_text(times[0], times[1])
    if 'points' in grid:
        # Not a regular latitude-longitude grid: its points, and their range.
        lines += ['  grid            %s (%s): %d points (%s), latitude and longitude per point'
                  % (grid['words'], grid['type'], grid['points'], ' x '.join(
                      '%d %s' % (n, d) for n, d in zip(grid['shape'], grid['dims']))),
                  '  latitude        %.3f to %.3f (degrees north, over the points)'
                  % tuple(grid['lat'][:2]),
                  '  longitude       %.3f to %.3f (degrees east, over the points)'
                  % tuple(grid['lon'][:2])]
    else:
        lines += ['  grid            %d x %d (lat x lon)%s' % (
                      grid['shape'][0], grid['shape'][1],
                      ', %s' % grid['type'] if grid.get('type') else ''),
                  '  latitude        %s' % _axis_text(grid['lat'], 'north'),
                  '  longitude       %s' % _axis_text(grid['lon'], 'east')]
    if info.get('members'):
        values = info['members']['values']
        lines.append('  members         %d (%s = %s to %s)' % (
            len(values), info['members']['dim'], values[0], values[-1]))
    if info.get('level_types'):
        lines.append('  level types     %s' % ', '.join(info['level_types']))
    if bathy is not None:
        lines += _bathymetry_lines(bathy)
    lines.append('')
    rows = [{'name': name, 'units': v['units'] or '-', 'dims': ' '.join(v['dims']),
             'min': v['min'], 'max': v['max'], 'missing': v['missing'],
             'long_name': v['long_name'] or ''} for name, v in info['variables'].items()]
    lines.append(format_table(rows, FIELDS_COLUMNS))
    out.write('\n'.join(lines) + '\n')
    return 0


def _step_text(first, second):
    """Return the interval between two ISO times as text (``6 h``)."""
    from ship_routing.files import export
    hours = (export.parse_utc(second) - export.parse_utc(first)).total_seconds() / 3600.0
    return '%g h' % hours


# --------------------------------------------------------------------------
# sail: great circle, rhumb line and Ranta's composite (SPEC §2.3)


def _position(name, lat, lon):
    """Return (lat, lon) after checking the ranges; ValueError names the option."""
    if not -90.0 <= lat <= 90.0:
        raise ValueError('%s latitude must be within [-90, 90] degrees, got %r' % (name, lat))
    if not -360.0 <= lon <= 360.0:
        raise ValueError('%s longitude must be within [-360, 360] degrees, got %r'
                         % (name, lon))
    return lat, lon


def sail_summary(lat1, lon1, lat2, lon2, earth='sphere'):
    """Return the three sailings between two positions (n mi, degrees true; stable keys)."""
    from ship_routing.geo import sailings
    gc = sailings.great_circle(lat1, lon1, lat2, lon2, earth=earth)
    rl = sailings.rhumb_line(lat1, lon1, lat2, lon2, earth=earth)
    comp = sailings.composite_rhumb(lat1, lon1, lat2, lon2, earth=earth)
    return {
        'earth': earth,
        'from': [lat1, lon1],
        'to': [lat2, lon2],
        'great_circle_nm': units.m_to_nm(gc.distance_m),
        'initial_heading_deg': float(gc.initial_course_deg),
        'rhumb_nm': units.m_to_nm(rl.distance_m),
        'rhumb_course_deg': float(rl.course_deg),
        'composite_nm': units.m_to_nm(comp.distance_m),
        'composite_course_deg': float(comp.course_deg),
        'composite_corner': [float(comp.corner_lat_deg), float(comp.corner_lon_deg)],
    }


def cmd_sail(args, out):
    """Report the great circle, rhumb line and composite sailing."""
    lat1, lon1 = _position('--from', *args.from_)
    lat2, lon2 = _position('--to', *args.to)
    summary = sail_summary(lat1, lon1, lat2, lon2, args.earth)
    if args.json:
        out.write(to_json(summary) + '\n')
        return 0
    rows = [
        {'sailing': 'great circle', 'nm': summary['great_circle_nm'],
         'course': summary['initial_heading_deg'], 'note': 'initial heading'},
        {'sailing': 'rhumb line', 'nm': summary['rhumb_nm'],
         'course': summary['rhumb_course_deg'], 'note': 'constant course'},
        {'sailing': 'composite (Ranta)', 'nm': summary['composite_nm'],
         'course': summary['composite_course_deg'],
         'note': 'rhumb to %s, then the parallel' % position_text(*summary['composite_corner'])},
    ]
    out.write('From %s to %s, on the %s\n' % (
        position_text(*summary['from']), position_text(*summary['to']),
        "navigator's sphere (1 n mi = 1')" if args.earth == 'sphere' else 'WGS84 ellipsoid'))
    out.write(format_table(rows, [('sailing', 'sailing', 's'), ('nm', 'n mi', '.1f'),
                                  ('course', 'course °T', '05.1f'), ('note', '', 's')]) + '\n')
    return 0


# --------------------------------------------------------------------------
# fales: join a fair current or cross a foul one (SPEC §2.2)


def _band(text):
    """Parse DRIFT_KN:WIDTH_NM into (drift_kn, width_nm)."""
    try:
        drift, width = (float(v) for v in text.split(':'))
    except ValueError:
        raise argparse.ArgumentTypeError(
            '--band must be DRIFT_KN:WIDTH_NM (e.g. 1.5:20), got %r' % text)
    return drift, width


def fales_summary(speed_kn, perpendicular_nm, along_nm, axis_drift_kn, bands=None,
                  foul=False, counter_drift_kn=0.0):
    """Solve Fales' problem from nautical inputs; return the nautical JSON dict."""
    from ship_routing.sea import currents
    si_bands = None
    if bands:
        si_bands = [(units.kn_to_ms(d), units.nm_to_m(w)) for d, w in bands]
    solution = currents.fales_course(
        units.kn_to_ms(speed_kn), units.nm_to_m(perpendicular_nm), units.nm_to_m(along_nm),
        units.kn_to_ms(axis_drift_kn), bands=si_bands, foul=foul,
        counter_drift_ms=units.kn_to_ms(counter_drift_kn))
    return solution.to_nautical()


FALES_ROWS = [
    ('join_distance_nm', 'join the axis at BX', '%.2f n mi'),
    ('theta_deg', 'angle of PX from PB (theta)', '%.2f°'),
    ('course_offset_deg', 'track to axis (90° − theta)', '%.2f°'),
    ('crab_deg', 'crab into the set', '%.2f°'),
    ('steer_offset_deg', 'heading to axis', '%.2f°'),
    ('v1_kn', 'V1, made good to the axis', '%.2f kn'),
    ('v2_kn', 'V2, on the axis', '%.2f kn'),
    ('mean_drift_kn', 'mean drift across the bands', '%+.2f kn'),
    ('time_h', 'time by the axis', '%.3f h'),
    ('direct_time_h', 'time on the direct course', '%.3f h'),
    ('time_saved_h', 'time saved', '%.3f h'),
]


def cmd_fales(args, out):
    """Report Fales' optimum course to join or cross a current."""
    summary = fales_summary(args.speed_kn, args.perpendicular_nm, args.along_nm,
                            args.axis_drift_kn, args.band, args.foul, args.counter_drift_kn)
    if args.json:
        out.write(to_json(summary) + '\n')
        return 0
    out.write('Fales: %s a %s current, V = %g kn, PB = %g n mi, BA = %g n mi\n' % (
        'crossing' if args.foul else 'joining', 'foul' if args.foul else 'fair',
        args.speed_kn, args.perpendicular_nm, args.along_nm))
    width = max(len(label) for _, label, _ in FALES_ROWS)
    for key, label, fmt in FALES_ROWS:
        out.write('  %s  %s\n' % (label.ljust(width), fmt % summary[key]))
    out.write('  %s\n' % summary['message'])
    return 0


# --------------------------------------------------------------------------
# the parser


def build_parser():
    """Return the argparse parser of ``ship-routing``."""
    parser = argparse.ArgumentParser(
        prog='ship-routing',
        description='Minimum-time ship routes through waves and currents '
                    '(Hamilton 1961, Fales, Ranta).')
    sub = parser.add_subparsers(dest='command', required=True)

    ham = sub.add_parser('hamilton', help='the Hamilton benchmark sea (SPEC §5)',
                         description='Minimum-time route across the Hamilton benchmark sea '
                                     'for each maximum wave height.')
    ham.add_argument('--case', type=int, choices=(1, 2), default=2,
                     help='1: speed depends on position (James sectors); '
                          '2: on position and heading (eq. 13). Default 2.')
    ham.add_argument('--hmax', type=_finite_float('--hmax'), nargs='+',
                     default=list(DEFAULT_HMAX_FT), metavar='FT',
                     help='maximum wave heights in feet (default 0 5 ... 30)')
    ham.add_argument('--spacing-nm', type=_positive_float('--spacing-nm'), default=60.0,
                     help='station spacing in n mi (default 60, the thesis)')
    ham.add_argument('--method', choices=('fast', 'newton', 'relaxation'), default='fast',
                     help='fast: global search over the sea, then the corridor optimiser '
                          "(default); newton: issue #4's Newton on the chord frame; "
                          "relaxation: the thesis' relaxation")
    ham.add_argument('--plot', metavar='FILE.png', help='draw the wave field and the tracks')
    ham.add_argument('--json', action='store_true', help='print JSON instead of a table')
    _add_hamilton_export_options(ham)
    ham.set_defaults(func=cmd_hamilton)
    _add_plan_parser(sub)
    from ship_routing import batch_cli
    batch_cli.add_parsers(sub)          # sweep, ensemble, fleet (issue #10)
    from ship_routing import voyage_cli
    voyage_cli.add_parser(sub)          # voyage: sailed underway (issue #19)

    fields = sub.add_parser('fields', help='what a forecast or bathymetry file holds',
                            description='Print the variables, grid, valid times and value '
                                        'ranges of a GRIB or NetCDF forecast file (the format '
                                        'told by its content; a WMO bulletin header before '
                                        'GRIB is skipped); of a bathymetry file (GEBCO '
                                        'elevation or a CF depth grid) also its depth range '
                                        'and the cells above sea level. Exit code 2 for a '
                                        'file that cannot be read.')
    fields.add_argument('file', metavar='FILE', help='a GRIB or NetCDF file')
    fields.add_argument('--json', action='store_true', help='print JSON instead of a table')
    fields.set_defaults(func=cmd_fields)

    sail = sub.add_parser('sail', help='great circle, rhumb line and composite sailing',
                          description='Sailings between two positions (SPEC §2.3); '
                                      'decimal degrees, north and east positive.')
    sail.add_argument('--from', dest='from_', nargs=2, required=True, metavar=('LAT', 'LON'),
                      type=_finite_float('--from'))
    sail.add_argument('--to', nargs=2, required=True, metavar=('LAT', 'LON'),
                      type=_finite_float('--to'))
    sail.add_argument('--earth', choices=('sphere', 'wgs84'), default='sphere',
                      help="sphere: the navigator's sphere, 1 n mi = 1' (default); "
                           'wgs84: the ellipsoid')
    sail.add_argument('--json', action='store_true', help='print JSON instead of a table')
    sail.set_defaults(func=cmd_sail)

    fales = sub.add_parser('fales', help="Fales' course to join or cross a current",
                           description="Fales' optimum course from P to A on a current's "
                                       'axis (SPEC §2.2). Drifts are signed along BA: '
                                       'positive fair, negative foul.')
    fales.add_argument('--speed-kn', type=_positive_float('--speed-kn'), required=True,
                       help='speed in still water, kn')
    fales.add_argument('--perpendicular-nm', type=_positive_float('--perpendicular-nm'),
                       required=True, help='PB, distance from P to the axis, n mi')
    fales.add_argument('--along-nm', type=_positive_float('--along-nm'), required=True,
                       help='BA, distance along the axis to A, n mi')
    fales.add_argument('--axis-drift-kn', type=_finite_float('--axis-drift-kn'),
                       required=True,
                       help='drift at the axis, kn (fair > 0; with --foul the foul '
                            'drift, < 0)')
    fales.add_argument('--band', type=_band, action='append', metavar='DRIFT_KN:WIDTH_NM',
                       help='a band of current from P toward the axis, its maximum drift '
                            'and width; repeat for each band (widths sum to PB). Default: '
                            'one band of width PB rising from 0 to the axis drift.')
    fales.add_argument('--foul', action='store_true',
                       help='cross a foul current to still water or a counter-current')
    fales.add_argument('--counter-drift-kn', type=_finite_float('--counter-drift-kn'),
                       default=0.0,
                       help='with --foul: fair drift of the counter-current on the far '
                            'side (default 0, still water)')
    fales.add_argument('--json', action='store_true', help='print JSON instead of a table')
    fales.set_defaults(func=cmd_fales)
    return parser


def _add_hamilton_export_options(ham):
    """Add ``--export``, ``--origin`` and ``--departure`` to the hamilton parser."""
    ham.add_argument('--export', action='append', metavar='FILE',
                     help='write the route of the LAST --hmax solved to FILE: .gpx (GPX 1.1), '
                          '.geojson/.json (GeoJSON) or .csv; repeat for several. GPX and '
                          'GeoJSON need --origin')
    ham.add_argument('--origin', nargs=2, type=_finite_float('--origin'), metavar=('LAT', 'LON'),
                     help='place the benchmark on the earth: the departure (chart origin) at '
                          'LAT LON degrees, the route 4800 n mi along the chart +x axis of a '
                          "Lambert chart (30°, 60°) on the navigator's sphere")
    ham.add_argument('--departure', metavar='ISO_UTC',
                     help='departure time for the exported ETAs, e.g. 2026-01-15T00:00:00Z '
                          '(default: none, ETAs only as hours after departure)')


def _add_plan_parser(sub):
    """Add the ``plan`` subcommand."""
    plan = sub.add_parser(
        'plan', help='plan the route of a scenario file',
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description=textwrap.fill(
            'Plan the minimum-time route of a YAML scenario (layout: the docstring of '
            'ship_routing/scenario.py; example: examples/north_pacific.yaml) and print the '
            "navigator's summary and waypoints in n mi, knots, degrees true and UTC.", 79),
        epilog='\n\n'.join(textwrap.fill(text, 79) for text in (
            '--json keys: ' + ', '.join(PLAN_KEYS) + '.',
            'Each of "waypoints": ' + ', '.join(WAYPOINT_KEYS) + '.',
            'Heading (to steer), course (made good) and SOG are those of the leg leaving '
            'the waypoint (null at the arrival); times are UTC ISO 8601; '
            'max_displacement_nm is + to port, − to starboard of the great circle; '
            'distance_nm is measured on the chart (the length the solver prices), '
            'earth_distance_nm along the waypoints on the earth.',
            'Exit code 0 with a route, 1 when no navigable route exists, 2 on bad input.')))
    plan.add_argument('scenario', metavar='SCENARIO.yaml', help='the scenario file')
    plan.add_argument('--export', action='append', metavar='FILE',
                      help='write the route to FILE: .gpx (GPX 1.1), .geojson/.json '
                           '(GeoJSON) or .csv; repeat for several')
    plan.add_argument('--waves', metavar='FILE',
                      help='a wave forecast, GRIB2 (NOAA WAVEWATCH III, ECMWF) or NetCDF '
                           '(Copernicus Marine VHM0/VMDR, ERA5 swh/mwd), told by its content, '
                           "replacing the scenario's sea.waves")
    plan.add_argument('--currents', metavar='FILE',
                      help='a current forecast, NetCDF (Copernicus Marine uo/vo, HYCOM '
                           'water_u/water_v) or GRIB2 (ECMWF sve/svn), told by its content, '
                           "replacing the scenario's sea.currents")
    plan.add_argument('--wind', metavar='FILE',
                      help='a 10 m wind forecast, GRIB2 (NOAA GFS, ECMWF 10u/10v) or NetCDF '
                           "(ERA5 u10/v10), told by its content, replacing the scenario's "
                           'sea.wind (needs a ship file with a wind model)')
    plan.add_argument('--land', choices=('builtin', 'none'),
                      help='builtin: the shipped coastline (the default of a scenario); '
                           'none: no land')
    add_sea_over_land_option(plan)
    plan.add_argument('--plot', metavar='FILE.png',
                      help='draw the route and the great circle on the earth: coastline, '
                           'latitude-longitude graticule, significant wave height, ETAs')
    plan.add_argument('--plot-time', metavar='ISO_UTC',
                      help='the valid time of the wave height drawn by --plot, e.g. '
                           '2026-01-17T00:00:00Z (default: the departure)')
    plan.add_argument('--every', type=_positive_int('--every'), metavar='N',
                      help='print every N-th waypoint (default: keep the table under %d '
                           'rows); the arrival is always printed' % (PLAN_TABLE_ROWS + 1))
    add_objective_options(plan)
    plan.add_argument('--explain', action='store_true',
                      help='plan again without each safety rule and zone (IMO avoid rules, '
                           'zones, depth) and report the time and detour each costs')
    plan.add_argument('--json', action='store_true', help='print JSON instead of a report')
    plan.set_defaults(func=cmd_plan)


def add_objective_options(parser):
    """Add ``--objective``, ``--arrive-by`` or ``--eta-window`` (replacing the scenario's own)."""
    parser.add_argument('--objective', choices=('time', 'fuel', 'cost'),
                        help='what the plan minimises (needs ship: {file: ...}): time at the '
                             'power limit, fuel arriving by --arrive-by, or cost (charter and '
                             "fuel prices of the scenario's cost:); default the scenario's "
                             'objective, else time')
    when = parser.add_mutually_exclusive_group()
    when.add_argument('--arrive-by', metavar='ISO_UTC',
                      help='the required time of arrival, e.g. 2026-01-25T06:00:00Z '
                           "(replacing the scenario's arrive_by or eta_window)")
    when.add_argument('--eta-window', nargs=2, metavar=('EARLIEST', 'LATEST'),
                      help='an arrival window (ISO 8601 UTC): arrive by LATEST (the RTA) and '
                           'no earlier than EARLIEST, slowing for least fuel (or waiting) '
                           "when the plan would be early (replacing the scenario's own)")


def add_sea_over_land_option(parser):
    """Add ``--sea-over-land-cells N`` (replacing the scenario's sea.sea_over_land_cells)."""
    def parse(text):
        from ship_routing.sea import sea_over_land
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError('--sea-over-land-cells must be an integer, '
                                             'got %r' % (text,))
        try:
            return sea_over_land.check_cells(value, '--sea-over-land-cells')
        except ValueError as err:
            raise argparse.ArgumentTypeError(str(err))
    parser.add_argument('--sea-over-land-cells', type=parse, metavar='N',
                        help='carry the forecasts over their cells without data next to the '
                             'sea, up to N cells (sea-over-land fill; default: the '
                             "scenario's sea.sea_over_land_cells, else 3; 0: off), so that "
                             "the coastline, not the model's land-sea mask, decides land")


def _positive_int(name):
    """Return an argparse type that accepts an integer >= 1 for ``name``."""
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError('%s must be an integer, got %r' % (name, text))
        if value < 1:
            raise argparse.ArgumentTypeError('%s must be >= 1, got %r' % (name, text))
        return value
    return parse


def _exit_without_collecting():
    """
    Let the interpreter's exit skip the cyclic collections of what ``main`` left (once).

    At exit CPython clears every module and runs its cycle collector over
    the heap several times (``finalize_modules``): with numba, scipy and a
    plan's objects loaded, 0.1-0.3 s of a warm plan's wall time spent
    freeing memory the process gives back anyway.  :func:`gc.freeze` in an
    :mod:`atexit` handler (after the command, before the finalisation)
    moves every object into the permanent generation, which those
    collections skip; the other atexit handlers and the flush of the
    standard streams run as before.  A process that goes on (tests calling
    :func:`main`) is affected only when it exits.
    """
    if not getattr(_exit_without_collecting, 'registered', False):
        atexit.register(gc.freeze)
        _exit_without_collecting.registered = True


def main(argv=None, out=None):
    """Run ``ship-routing``; return the process exit code."""
    _exit_without_collecting()
    blas_threads.limit()
    out = out or sys.stdout
    parser = build_parser()
    args = parser.parse_args(argv)
    from ship_routing.geo.coastline import CoastlineError
    try:
        return args.func(args, out)
    except (ValueError, CoastlineError) as exc:
        # One line: a reader's message may carry the library's own newlines.
        sys.stderr.write('ship-routing: error: %s\n' % ' '.join(str(exc).split()))
        return 2


if __name__ == '__main__':
    sys.exit(main())

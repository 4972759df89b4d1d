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
import sys
import time

from ship_routing import units
from ship_routing.report import format_table, to_json

DEFAULT_HMAX_FT = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
#: Width of the linear blend across James' sector boundaries for Case 1, degrees.
JAMES_TRANSITION_DEG = 5.0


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


def hamilton_ship(case):
    """
    Return the ship model SPEC §5 prescribes for ``case`` (1: James, 2: eq. 13).

    Case 1 smooths James' 45°/135° sector boundaries over 5°, as SPEC §5
    allows ("a few degrees ... as the thesis did"): with sharp sectors the
    relaxation bounces across the jump and does not converge.
    """
    from ship_routing import speed_models
    if case == 1:
        return speed_models.JamesSectors(transition_deg=JAMES_TRANSITION_DEG)
    return speed_models.ContinuousWaveModel.named('eq13')


def solve_hamilton(case, hmax_ft, spacing_nm=60.0, **solver_options):
    """
    Solve the Hamilton benchmark for one wave height; return (sea, route, solve_s).

    ``solver_options`` go to :func:`ship_routing.planner.plan_route`, e.g.
    ``method='relaxation'`` for the thesis' relaxation (default ``'fast'``:
    Newton with the global first estimate and the restarts).
    """
    from ship_routing import hamilton_sea, motion, planner
    sea = motion.Sea(hamilton_ship(case), waves=hamilton_sea.HamiltonSea(hmax_ft))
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
    rows, solved = [], []
    for hmax in args.hmax:
        sea, route, solve_s = solve_hamilton(args.case, hmax, spacing_nm=args.spacing_nm,
                                             method=args.method)
        rows.append(hamilton_row(args.case, hmax, route, solve_s))
        solved.append((hmax, sea, route))
    if args.plot:
        from ship_routing import plotting
        plotting.plot_hamilton(solved, args.case, args.plot)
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
    return 0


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
    from ship_routing import sailings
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


def _position_text(lat, lon):
    """Format a position as degrees and minutes, e.g. 35°00.0'N 140°30.0'E."""
    def dm(value, pos, neg):
        hemi = pos if value >= 0 else neg
        value = abs(value)
        deg = int(value)
        minutes = (value - deg) * 60.0
        if round(minutes, 1) >= 60.0:
            deg, minutes = deg + 1, 0.0
        return "%d°%04.1f'%s" % (deg, minutes, hemi)
    lon = (lon + 180.0) % 360.0 - 180.0
    return '%s %s' % (dm(lat, 'N', 'S'), dm(lon, 'E', 'W'))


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
         'note': 'rhumb to %s, then the parallel' % _position_text(*summary['composite_corner'])},
    ]
    out.write('From %s to %s, on the %s\n' % (
        _position_text(*summary['from']), _position_text(*summary['to']),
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
    from ship_routing import currents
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
    ham.add_argument('--method', choices=('fast', 'relaxation'), default='fast',
                     help="fast: Newton's method from every start, with the global lattice "
                          "estimate (default); relaxation: the thesis' relaxation")
    ham.add_argument('--plot', metavar='FILE.png', help='draw the wave field and the tracks')
    ham.add_argument('--json', action='store_true', help='print JSON instead of a table')
    ham.set_defaults(func=cmd_hamilton)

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


def main(argv=None, out=None):
    """Run ``ship-routing``; return the process exit code."""
    out = out or sys.stdout
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args, out)
    except ValueError as exc:
        sys.stderr.write('ship-routing: error: %s\n' % exc)
        return 2


if __name__ == '__main__':
    sys.exit(main())

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Realistic-sea benchmark (issue #7 "Done when"): the planner against an independent reference.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/realistic_seas.py [--quick]
        [--cases NAME,...] [--json FILE] [--no-speed] [--free-vertices]
        [--reference-cache FILE]

Cases (:mod:`ship_routing.sea.synthetic`, 221 x 121 grid at 20 n mi, the route
4000 n mi along +x, Case 2, the eq. 13 ship, 60 n mi legs): 20 storm seas
(``storm-NN``, about half with a current band), the six land layouts on a
calm-to-moderate sea (``land-<layout>``, land cells 5 n mi) and three
moving-storm forecasts (``moving-N``).  For each: (a) the planner
``plan_route(sea, start, goal, case=2, spacing_m=60 n mi)`` (its default
method), (b) the old planner (``method='newton'`` when it exists, else the
default) and (c) the reference (``benchmarks/reference_solver.py``: dense
time-dependent DP, then the N-leg polyline polished on the true sailed time,
its legs held within 10 % of the 60 n mi spacing: the planner's problem, whose
stations are at that spacing; ``--free-vertices`` lets them slide freely, the
richer problem of N vertices placed anywhere).

Columns: planner wall ms, iterations (``route.sweeps``), planner T
(``route.travel_time_s``) and, as a check, the same legs timed by the
reference's integrator (``T_int``), the planner's model time when the route
has ``model_travel_time_s``, reference T, excess % of the planner over the
reference, legs on land (own check every 0.5 n mi along each leg), the
exception if any, the old planner's ms, T and the planner/old time ratio.
Then a summary and the speed rows (old planner timed in the same run).
Not a test: nothing is asserted.
"""

import argparse
import json
import math
import os
import statistics
import sys
import time
import traceback

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import reference_solver as ref  # noqa: E402
from ship_routing.sea import hamilton_sea, motion, speed_models, synthetic  # noqa: E402
from ship_routing.solve import planner  # noqa: E402
from ship_routing.units import nm_to_m, s_to_h  # noqa: E402

LEG_M = nm_to_m(60.0)
LAND_SPACING_M = nm_to_m(5.0)
N_STORMS = 20
N_MOVING = 3
#: Runs of each planner (alternated) for the Hamilton row: a 16 ms plan on a shared
#: machine varies by a few ms from run to run.
HAMILTON_RUNS = 15
CHECK_STEP_M = nm_to_m(0.5)


def eq13_ship():
    """Return the eq. 13 ship of Case 2."""
    return speed_models.ContinuousWaveModel.named('eq13')


def cases():
    """Return ``[(name, build)]``; ``build()`` gives ``(sea, start_xy, goal_xy)``."""
    out = []

    def storm(seed):
        def build():
            waves, currents = synthetic.storm_sea(seed)
            return motion.Sea(eq13_ship(), waves, currents), synthetic.START_XY, synthetic.GOAL_XY
        return build

    def land(k, name):
        def build():
            waves, currents = synthetic.storm_sea(100 + k, max_hs_m=4.0, n_storms=3)
            x0, x1 = waves.x[0], waves.x[-1]
            y0, y1 = waves.y[0], waves.y[-1]
            lx = np.arange(x0, x1 + 1.0, LAND_SPACING_M)
            ly = np.arange(y0, y1 + 1.0, LAND_SPACING_M)
            mask = synthetic.land_layout(name, lx, ly, seed=k)
            return (motion.Sea(eq13_ship(), waves, currents, mask), synthetic.START_XY,
                    synthetic.GOAL_XY)
        return build

    def moving(seed):
        def build():
            waves, currents = synthetic.moving_storm_sea(seed)
            return motion.Sea(eq13_ship(), waves, currents), synthetic.START_XY, synthetic.GOAL_XY
        return build

    for seed in range(N_STORMS):
        out.append(('storm-%02d' % seed, storm(seed)))
    for k, name in enumerate(synthetic.LAYOUTS):
        out.append(('land-' + name, land(k, name)))
    for seed in range(N_MOVING):
        out.append(('moving-%d' % seed, moving(seed)))
    return out


def old_method():
    """Return the old planner's method name ('newton' when the planner has it), or None."""
    return 'newton' if 'newton' in getattr(planner, 'METHODS', ()) else None


def run_planner(sea, start, goal, method=None, **options):
    """Return ``(route or None, wall ms, exception text or '')``."""
    kwargs = dict(options)
    if method is not None:
        kwargs['method'] = method
    t0 = time.perf_counter()
    try:
        route = planner.plan_route(sea, start, goal, case=2, **kwargs)
        error = ''
    except Exception as exc:  # noqa: B902 -- a benchmark records every failure
        route = None
        error = '%s: %s' % (type(exc).__name__, exc)
    return route, 1e3 * (time.perf_counter() - t0), error


def _h(seconds):
    if seconds is None or np.isnan(seconds):
        return None
    return s_to_h(seconds) if np.isfinite(seconds) else float('inf')


def _cached_reference(cache, key, compute):
    """Return the reference row for ``key`` from ``cache`` (a dict) or ``compute()`` it."""
    if cache is not None and key in cache:
        return cache[key]
    out = compute()
    if cache is not None:
        cache[key] = out
    return out


def run_case(name, build, with_reference=True, free_vertices=False, cache=None):
    """
    Run (a) the planner, (b) the old planner, (c) the reference on one case.

    The reference holds its legs within ``reference_solver.LEG_BAND`` of the
    planner's leg spacing (the planner's problem: stations at that spacing),
    or with ``free_vertices`` lets its waypoints slide along the route (a
    richer problem).  ``cache`` (a dict, e.g. loaded from ``--reference-cache``)
    keeps the reference's answers by case, leg count and mode: they do not
    depend on the planner.
    """
    sea, start, goal = build()
    row = {'case': name}
    route, ms, error = run_planner(sea, start, goal, spacing_m=LEG_M)
    row.update(planner_ms=ms, exception=error)
    n_legs = int(math.ceil(math.hypot(goal[0] - start[0], goal[1] - start[1]) / LEG_M))
    if route is not None:
        n_legs = int(route.n_legs)
        row['sweeps'] = int(route.sweeps)
        row['planner_T_h'] = _h(route.travel_time_s)
        model = getattr(route, 'model_travel_time_s', None)
        row['planner_model_T_h'] = _h(model) if model is not None else None
        try:
            t_int, _, ok = ref.travel_time(sea, route.xy, route.departure_time_s)
            row['planner_T_int_h'] = _h(t_int) if ok else None
        except Exception as exc:  # noqa: B902
            row['planner_T_int_h'] = None
            row['exception'] += ' [T_int %s]' % type(exc).__name__
        row['legs_on_land'] = int(ref.legs_on_land(sea, route.xy, CHECK_STEP_M).sum())
    row['n_legs'] = n_legs
    old = old_method()
    old_route, old_ms, old_error = run_planner(sea, start, goal, old, spacing_m=LEG_M)
    row.update(old_method=old or 'default', old_ms=old_ms, old_exception=old_error,
               old_T_h=_h(old_route.travel_time_s) if old_route is not None else None)
    if old_route is not None:
        try:
            t_old, _, ok = ref.travel_time(sea, old_route.xy)
            row['old_T_int_h'] = _h(t_old) if ok else None
        except Exception:  # noqa: B902
            row['old_T_int_h'] = None
    row['ratio_ms'] = ms / old_ms if old_ms > 0 else None
    if with_reference:
        def compute():
            r = ref.reference_route(sea, start, goal, n_legs,
                                    leg_m=None if free_vertices else LEG_M)
            return {'reference_T_h': _h(r.travel_time_s), 'reference_s': r.wall_s,
                    'reference_feasible': bool(r.feasible), 'reference_message': r.message,
                    'reference_dp_T_h': _h(r.dp_time_s)}
        key = '%s/%d/%s' % (name, n_legs, 'free' if free_vertices else 'legs')
        try:
            row.update(_cached_reference(cache, key, compute))
        except Exception as exc:  # noqa: B902
            row.update(reference_T_h=None, reference_error='%s: %s' % (type(exc).__name__, exc))
            traceback.print_exc()
    p, r = row.get('planner_T_h'), row.get('reference_T_h')
    row['excess_pct'] = 100.0 * (p - r) / r if p is not None and r is not None else None
    return row


def _f(value, fmt):
    return '-' if value is None else fmt % value


def print_table(rows):
    """Print the accuracy table."""
    head = ('%-22s %9s %5s %10s %10s %10s %10s %8s %4s %9s %10s %6s  %s'
            % ('case', 'plan ms', 'iter', 'plan T h', 'T_int h', 'model T h', 'ref T h',
               'excess%', 'land', 'old ms', 'old T h', 'ratio', 'exceptions'))
    print(head)
    print('-' * len(head))
    for row in rows:
        exc = '; '.join(e for e in (row.get('exception'), row.get('old_exception') and
                                    'old: ' + row['old_exception'],
                                    row.get('reference_error') and 'ref: ' + row[
                                        'reference_error']) if e)
        print('%-22s %9s %5s %10s %10s %10s %10s %8s %4s %9s %10s %6s  %s' % (
            row['case'], _f(row.get('planner_ms'), '%.0f'), _f(row.get('sweeps'), '%d'),
            _f(row.get('planner_T_h'), '%.4f'), _f(row.get('planner_T_int_h'), '%.4f'),
            _f(row.get('planner_model_T_h'), '%.4f'), _f(row.get('reference_T_h'), '%.4f'),
            _f(row.get('excess_pct'), '%+.4f'), _f(row.get('legs_on_land'), '%d'),
            _f(row.get('old_ms'), '%.0f'), _f(row.get('old_T_h'), '%.4f'),
            _f(row.get('ratio_ms'), '%.2f'), exc[:120]))


def summary(rows):
    """Return the summary dict: exceptions, worst excess, legs on land, planner ms."""
    excess = [r['excess_pct'] for r in rows if r.get('excess_pct') is not None]
    ms = [r['planner_ms'] for r in rows if r.get('planner_ms') is not None]
    return {
        'cases': len(rows),
        'exceptions': sum(1 for r in rows if r.get('exception')),
        'old_exceptions': sum(1 for r in rows if r.get('old_exception')),
        'reference_failures': sum(1 for r in rows if r.get('reference_T_h') is None),
        'worst_excess_pct': max(excess) if excess else None,
        'median_excess_pct': statistics.median(excess) if excess else None,
        'legs_on_land': sum(r.get('legs_on_land') or 0 for r in rows),
        'median_planner_ms': statistics.median(ms) if ms else None,
        'worst_planner_ms': max(ms) if ms else None,
    }


def _timed(sea, start, goal, runs=1, **options):
    """
    Best wall ms over ``runs`` of the planner and of the old planner, same options.

    The two alternate, run by run, so that a slow spell of a shared machine
    falls on both rather than on one of them.
    """
    methods = (None, old_method())
    best, errors = [None, None], ['', '']
    for _ in range(runs):
        for k, method in enumerate(methods):
            _, ms, errors[k] = run_planner(sea, start, goal, method, **options)
            best[k] = ms if best[k] is None else min(best[k], ms)
    return list(zip(best, errors))


def speed_rows(rows, quick=False):
    """Return the speed rows: gridded seas at 60 and 1 n mi legs, a land layout, Hamilton."""
    out = []
    storms = [r for r in rows if r['case'].startswith('storm-')]
    if storms:
        for label, f in (('median', statistics.median), ('worst', max)):
            p = f([r['planner_ms'] for r in storms])
            o = f([r['old_ms'] for r in storms])
            out.append({'row': 'grid 221x121, 60 n mi legs (%s of %d)' % (label, len(storms)),
                        'planner_ms': p, 'old_ms': o, 'ratio': p / o})
    for seed in (0, 1)[:1 if quick else 2]:
        waves, currents = synthetic.storm_sea(seed, current=True)
        sea = motion.Sea(eq13_ship(), waves, currents)
        (p, pe), (o, oe) = _timed(sea, synthetic.START_XY, synthetic.GOAL_XY,
                                  spacing_m=nm_to_m(1.0))
        out.append({'row': 'grid 221x121 + current, 1 n mi legs (storm %d)' % seed,
                    'planner_ms': p, 'old_ms': o, 'ratio': p / o, 'errors': pe + oe})
    land = [r for r in rows if r['case'].startswith('land-')]
    if land:
        r = next((x for x in land if x['case'] == 'land-strait'), land[0])
        out.append({'row': r['case'] + ', 60 n mi legs', 'planner_ms': r['planner_ms'],
                    'old_ms': r['old_ms'], 'ratio': r['ratio_ms']})
    ham = hamilton_sea.HamiltonSea(hmax_ft=20.0)
    sea = motion.Sea(hamilton_sea.benchmark_ship(2), ham)
    for method in (None, old_method()):                                         # warm
        run_planner(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, method, n_legs=80)
    (p, pe), (o, oe) = _timed(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY,
                              runs=HAMILTON_RUNS, n_legs=80)
    out.append({'row': 'Hamilton H=20 ft, Case 2, 80 legs (best of %d)' % HAMILTON_RUNS,
                'planner_ms': p,
                'old_ms': o, 'ratio': p / o, 'errors': pe + oe})
    return out


def main(argv=None):
    """Run the benchmark and print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--quick', action='store_true', help='a few cases only')
    parser.add_argument('--cases', default=None,
                        help='comma-separated case names (or prefixes) to run')
    parser.add_argument('--json', default=None, help='write the rows and summary here')
    parser.add_argument('--no-reference', action='store_true', help='skip the reference')
    parser.add_argument('--no-speed', action='store_true', help='skip the speed rows')
    parser.add_argument('--free-vertices', action='store_true',
                        help="the reference's waypoints slide freely along the route (legs of "
                             "any length) instead of keeping the planner's leg spacing")
    parser.add_argument('--reference-cache', default=None,
                        help='a JSON file keeping the reference answers between runs (they do '
                             'not depend on the planner)')
    args = parser.parse_args(argv)
    cache = None
    if args.reference_cache:
        cache = {}
        if os.path.exists(args.reference_cache):
            with open(args.reference_cache) as fh:
                cache = json.load(fh)
    chosen = cases()
    if args.cases:
        wanted = [w.strip() for w in args.cases.split(',') if w.strip()]
        chosen = [c for c in chosen if any(c[0] == w or c[0].startswith(w) for w in wanted)]
    elif args.quick:
        keep = ('storm-00', 'storm-02', 'land-strait', 'land-island_on_chord', 'moving-0')
        chosen = [c for c in chosen if c[0] in keep]
    print('planner default method vs old method %r; reference: dense DP + polish '
          '(benchmarks/reference_solver.py)' % (old_method() or 'default'))
    rows = []
    for name, build in chosen:
        row = run_case(name, build, with_reference=not args.no_reference,
                       free_vertices=args.free_vertices, cache=cache)
        rows.append(row)
        if args.reference_cache:
            with open(args.reference_cache, 'w') as fh:
                json.dump(cache, fh, indent=1, default=float)
        print('  %s done (planner %.0f ms, reference %s s)' % (
            name, row['planner_ms'], _f(row.get('reference_s'), '%.1f')), flush=True)
    print()
    print_table(rows)
    summ = summary(rows)
    print()
    print('summary: %d cases, %d exceptions (old planner %d, reference failures %d), worst '
          'excess %s %%, median excess %s %%, legs on land %d, planner ms median %s worst %s'
          % (summ['cases'], summ['exceptions'], summ['old_exceptions'],
             summ['reference_failures'], _f(summ['worst_excess_pct'], '%+.4f'),
             _f(summ['median_excess_pct'], '%+.4f'), summ['legs_on_land'],
             _f(summ['median_planner_ms'], '%.0f'), _f(summ['worst_planner_ms'], '%.0f')))
    speed = [] if args.no_speed else speed_rows(rows, args.quick)
    if speed:
        print()
        print('%-52s %11s %11s %7s' % ('speed row', 'planner ms', 'old ms', 'ratio'))
        for s in speed:
            print('%-52s %11s %11s %7s %s' % (
                s['row'], _f(s['planner_ms'], '%.0f'), _f(s['old_ms'], '%.0f'),
                _f(s['ratio'], '%.2f'), s.get('errors', '')))
    if args.json:
        with open(args.json, 'w') as fh:
            json.dump({'rows': rows, 'summary': summ, 'speed': speed}, fh, indent=1,
                      default=float)
    return 0


if __name__ == '__main__':
    sys.exit(main())

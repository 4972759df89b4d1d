# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The solver's time on the examples' plans: this tree against an older commit, in one run (issue 17).

For each scenario a child process (one per tree and run) reads the
scenario and its forecast files (not timed), then plans it
``--plans`` times with :meth:`ship_routing.files.scenario.Scenario.plan`,
the pipeline of ``ship-routing plan`` (end points, global search, corridor
optimiser, sailed ETAs): *first* is the first plan of the process (what
``ship-routing plan`` pays: the fields' splines are fitted at their first
sample), *again* the median of the later ones.  Wall and CPU time of the
child (CPU: ``time.process_time``; while others share the machine it is the
steadier measure).  The trees ("new": this one; "old": ``--old``, default
56266bc, checked out into a temporary ``git worktree``) run alternately by
``PYTHONPATH``, each run's numba cache warmed by a first, untimed process.
The plans must agree to the last bit (travel time and every waypoint's
repr): a row whose answers differ is marked.

Scenarios: the Ushant–New York example from its GRIB2 + NetCDF files with
the shipped coastline (written first by ``examples/make_forecast_files.py``
into a temporary directory), the same crossing eastbound two days later,
and the North Pacific example (Hamilton's analytic storm and a current band).
Also per tree: the points one plan asks of the compiled made-good and
navigable kernels (counted in one more, untimed plan) and the child's peak
RSS.

Usage::

    python benchmarks/plan_solve_benchmark.py [--old 56266bc] [--runs 3] [--plans 3]
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: The child: plan a scenario file ``--plans`` times; print one JSON line.
CHILD = r"""
import json, os, sys, time
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
from ship_routing.files import scenario as sc
path, plans = sys.argv[1], int(sys.argv[2])
os.chdir(os.path.dirname(path))
s = sc.load_scenario(os.path.basename(path))
out = []
for _ in range(plans):
    w, c = time.perf_counter(), time.process_time()
    route = s.plan()
    out.append((time.perf_counter() - w, time.process_time() - c))
answer = [repr(float(route.travel_time_s))] + [repr(v) for v in route.xy.ravel().tolist()]
import resource
peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
# One more plan, untimed, counting the points the compiled kernels are asked about.
from ship_routing.sea import motion_kernel as mk
points = {'made_good': 0, 'navigable': 0}
def counting(name, kernel, arg):
    def call(*args):
        points[name] += args[arg].size
        return kernel(*args)
    return call
mk._made_good_kernel = counting('made_good', mk._made_good_kernel, 2)
mk._navigable_kernel = counting('navigable', mk._navigable_kernel, 0)
s.plan()
print(json.dumps({'times': out, 'answer': answer, 'code': sc.__file__, 'peak_mb': peak_mb,
                  'points': points}))
"""

EASTBOUND = """name: New York to Ushant
departure: 2026-01-17T06:00:00Z
from: {lat: 40.45, lon: -73.75}
to: {lat: 48.35, lon: -5.45}
chart:
  earth: sphere
ship:
  model: eq13
sea:
  waves: {type: grib, path: forecast/ww3_north_atlantic.grib2}
  currents: {type: netcdf, path: forecast/cmems_north_atlantic.nc}
land: builtin
solver:
  case: 2
  spacing_nm: 30
  method: fast
"""


def _scenarios(work):
    """Write the forecast files and scenarios into ``work``; return ``[(label, path)]``."""
    subprocess.run([sys.executable, os.path.join(ROOT, 'examples', 'make_forecast_files.py'),
                    '--out', os.path.join(work, 'forecast')], check=True,
                   stdout=subprocess.DEVNULL)
    for name in ('ushant_new_york.yaml', 'north_pacific.yaml'):
        with open(os.path.join(ROOT, 'examples', name), encoding='utf-8') as src, \
                open(os.path.join(work, name), 'w', encoding='utf-8') as dst:
            dst.write(src.read())
    with open(os.path.join(work, 'new_york_ushant.yaml'), 'w', encoding='utf-8') as dst:
        dst.write(EASTBOUND)
    return [('Ushant-New York (files, coast)', os.path.join(work, 'ushant_new_york.yaml')),
            ('New York-Ushant (files, coast)', os.path.join(work, 'new_york_ushant.yaml')),
            ('North Pacific (analytic)', os.path.join(work, 'north_pacific.yaml'))]


def _child(tree, path, plans):
    env = dict(os.environ, PYTHONPATH=tree, OPENBLAS_NUM_THREADS='1', MPLBACKEND='Agg')
    # In the scenario's directory: ``python -c`` puts its working directory first on the
    # path, before PYTHONPATH (run from a tree, both children would import that tree).
    out = subprocess.run([sys.executable, '-c', CHILD, path, str(plans)], env=env, check=True,
                         capture_output=True, text=True, cwd=os.path.dirname(path)).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--old', default='56266bc', help='the commit to compare with')
    parser.add_argument('--runs', type=int, default=3, help='child processes per tree')
    parser.add_argument('--plans', type=int, default=3, help='plans per child process')
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix='plan_solve_bench_') as work:
        old_tree = os.path.join(work, 'old')
        subprocess.run(['git', '-C', ROOT, 'worktree', 'add', '--detach', old_tree, args.old],
                       check=True, capture_output=True)
        try:
            rows = []
            for label, path in _scenarios(work):
                trees = {'old': old_tree, 'new': ROOT}
                for tree in trees.values():
                    _child(tree, path, 1)              # numba's cache, untimed
                got = {name: [] for name in trees}
                for _ in range(args.runs):
                    for name, tree in trees.items():
                        got[name].append(_child(tree, path, args.plans))
                rows.append((label, got, trees))
        finally:
            subprocess.run(['git', '-C', ROOT, 'worktree', 'remove', '--force', old_tree],
                           check=False, capture_output=True)
    print('solve time of Scenario.plan (s), median of %d processes; first = the first plan of '
          'a process, again = the later ones' % args.runs)
    print('kernel points: asked of the compiled made-good and navigable kernels in one plan '
          '(the numpy path of several headings a position is not counted); peak: the '
          "child's peak RSS (imports, files, %d plans)" % args.plans)
    print('%-32s %-5s %9s %9s %9s %9s %10s %10s %7s  %s'
          % ('scenario', 'tree', 'first', 'first', 'again', 'again', 'made-good', 'navigable',
             'peak', 'answers'))
    print('%-32s %-5s %9s %9s %9s %9s %10s %10s %7s'
          % ('', '', 'wall', 'cpu', 'wall', 'cpu', 'points', 'points', 'MB'))
    for label, got, trees in rows:
        med = {}
        for name, runs in got.items():
            first = [r['times'][0] for r in runs]
            again = [t for r in runs for t in r['times'][1:]] or first
            med[name] = (statistics.median(w for w, _ in first),
                         statistics.median(c for _, c in first),
                         statistics.median(w for w, _ in again),
                         statistics.median(c for _, c in again),
                         runs[0]['points']['made_good'], runs[0]['points']['navigable'],
                         statistics.median(r['peak_mb'] for r in runs))
        for name, runs in got.items():
            assert all(r['code'].startswith(trees[name]) for r in runs), (name, runs[0]['code'])
        answers = {json.dumps(r['answer']) for runs in got.values() for r in runs}
        same = 'identical' if len(answers) == 1 else 'DIFFER'
        for name in ('old', 'new'):
            print('%-32s %-5s %9.3f %9.3f %9.3f %9.3f %10d %10d %7.0f  %s'
                  % ((label, name) + med[name] + (same,)))
        print('%-32s %-5s %9.2f %9.2f %9.2f %9.2f %10.2f %10.2f %7.2f' % (
            '', 'ratio', *(o / n if n else math.nan for o, n in zip(med['old'], med['new']))))


if __name__ == '__main__':
    main()

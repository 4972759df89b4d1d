# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Start-up of a plan: this tree against an older commit, cold and warm, in one run (issue 17).

Times whole processes, as a user starts them:

* ``plan``: ``ship-routing plan examples/ushant_new_york.yaml`` end to end
  from its GRIB2 + NetCDF files (written first by
  ``examples/make_forecast_files.py``), with the shipped coastline;
* ``sail``: ``ship-routing sail`` between the same two positions;
* ``node``: ``route_planner`` from its process start to its first plan
  (:mod:`ship_routing.ros.launcher`), with its default parameters (the
  shipped coastline on; the solve's deadline 300 s, not 30, which an older
  tree's cold run needs) and synthetic_sea's default field (Hamilton's sea
  on 81 x 41 cells, one slab), which this process publishes as
  ``wave_field``, and a ``goal_pose`` 900 n mi east of the chart origin:
  the case issue 17 measured (its coastline on 801 x 401 cells);
* ``node-forecast``: the same from the Ushant forecast, published as
  ``wave_field`` (72 MB: 21 slabs of 536 x 229 cells) and ``current_field``
  on the node's chart, and a ``goal_pose`` south-east of Nantucket.

The node cases' publisher uses ship_routing's Fast DDS profile as
forecast_publisher and synthetic_sea do (or Fast DDS' defaults:
``--publisher-dds default``); the node's peak (``VmHWM``) and resident
(``VmRSS``) memory are read as its first plan arrives.

Each is run with the code of this tree ("new") and of ``--old`` (default
main, checked out into a temporary ``git worktree``; eedb324 is the code
when issue 17 was filed), by ``PYTHONPATH``, alternately.  *Cold* = the first run
after an install: numba's cache and ship_routing's caches (the packed land
raster, GRIB indexes and headers) empty, in temporary
directories (``NUMBA_CACHE_DIR``, ``XDG_CACHE_HOME``,
``SHIP_ROUTING_CACHE_DIR``: also the forecast cache) and then the install's
warm-up run (``python -m ship_routing.warm_up``, as ``make venv`` runs it;
untimed; a tree without one has none); *bare* = the same caches empty and no
warm-up (``--no-bare`` leaves it out: it compiles every kernel, minutes on a
loaded machine).  Both trees' byte code is compiled first, as an install does.
*Warm* = later runs with those caches kept.  Wall time
(median of the warm runs) and peak RSS (``ru_maxrss`` of the one child,
``getrusage(RUSAGE_CHILDREN)`` in a wrapper process; for the node its
``VmHWM`` at its first plan).  The outputs of this tree must be those of
``--same-as`` (default 56266bc, the route before the start-up work; the old
commit's route differs legitimately, it predates the sea-over-land fill),
run once more with that code (``--same-as old``: the old code's own outputs,
with no run more): the printed plan (the solver's own
"converged in N ms" masked) and sailings character for character, the
node's path to the millimetre and ETAs to the millisecond.

Peak RSS counts the pages of the shared libraries a process maps, and how
many depends on how the page cache holds them: as pip wrote them, a
kernel with large page-cache folios maps numba's LLVM library nearly
whole (about 60 MB more in every process; see
:func:`ship_routing.warm_up.release_library_pages`).  The benchmark
releases that page cache first, as the install's warm-up does, so that
both trees are measured in the same state (``--library-pages as-found``
leaves it).

Usage::

    python benchmarks/startup_benchmark.py [--old main] [--same-as 56266bc|old] [--runs 3]
                                           [--skip-node] [--no-bare]
                                           [--cases plan,sail,node,node-forecast]
                                           [--publisher-dds shipped|default]
                                           [--library-pages released|as-found]
"""

import argparse
import json
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO = 'ushant_new_york.yaml'
FROM, TO = ('48.35', '-5.45'), ('40.45', '-73.75')
#: The node's goal: 30 n mi south-east of Nantucket (see the README on goals nearer New York).
NODE_GOAL = (41.0, -69.5)
#: The synthetic case's goal: this many n mi east of the chart origin (45 N 35 W by default).
SYNTHETIC_GOAL_NM = 900.0
SYNTHETIC_VALID_TIME = '2027-01-15T00:00:00Z'
SOLVE_MS = re.compile(r'converged in \d+ ms|"solve_ms": [0-9.eE+-]+')
VARIANTS = ('old', 'new')
#: route_planner's cases: on synthetic_sea's default field, on the Ushant forecast.
NODE_CASES = ('node', 'node-forecast')
#: The code whose outputs this tree's must equal (run once per case, not timed).
REFERENCE = 'ref'


def parse_args(argv=None):
    """Return the command-line options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--old', default='main', help='the commit to compare with')
    parser.add_argument('--same-as', default='56266bc',
                        help="the commit whose outputs this tree must reproduce ('old': --old's)")
    parser.add_argument('--no-bare', action='store_true',
                        help='leave out the bare runs (empty caches, no warm-up)')
    parser.add_argument('--runs', type=int, default=3, help='warm runs of each (default 3)')
    parser.add_argument('--skip-node', action='store_true', help='leave route_planner out')
    parser.add_argument('--cases', default='plan,sail,' + ','.join(NODE_CASES),
                        help='the cases to run, comma-separated (default plan,sail,'
                        + ','.join(NODE_CASES) + ')')
    parser.add_argument('--publisher-dds', choices=('shipped', 'default'), default='shipped',
                        help="the node case's publisher: with ship_routing's Fast DDS profile, "
                        "as forecast_publisher (default), or Fast DDS' defaults")
    parser.add_argument('--timeout', type=float, default=600.0, help='seconds per run')
    parser.add_argument('--library-pages', choices=('released', 'as-found'), default='released',
                        help="the environment's large shared libraries' page cache: released "
                        "first, as the install's warm-up leaves it (default), or as found "
                        '(e.g. as pip wrote it)')
    return parser.parse_args(argv)


def measure(argv):
    """``--measure OUT.json LOG -- CMD...``: run CMD, write its wall time and peak RSS."""
    out_json, log = argv[0], argv[1]
    cmd = argv[3:]
    start = time.perf_counter()
    with open(log, 'w') as stream:
        code = subprocess.call(cmd, stdout=stream, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - start
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(out_json, 'w') as stream:
        json.dump({'wall_s': wall, 'cpu_s': usage.ru_utime + usage.ru_stime,
                   'peak_mb': usage.ru_maxrss / 1024.0, 'code': code}, stream)
    return 0


class Bench:
    """The temporary worktree, forecast files, caches and environments of one run."""

    def __init__(self, args):
        self.args = args
        self.tmp = tempfile.mkdtemp(prefix='startup_bench_')
        self.trees = {'new': ROOT, 'old': os.path.join(self.tmp, 'old'),
                      REFERENCE: os.path.join(self.tmp, REFERENCE)}
        self.same_as_old = args.same_as == 'old'
        if self.same_as_old:
            del self.trees[REFERENCE]
        for name, commit in (('old', args.old), (REFERENCE, args.same_as)):
            if name not in self.trees:
                continue
            subprocess.run(['git', '-C', ROOT, 'worktree', 'add', '--detach', '--quiet',
                            self.trees[name], commit], check=True)
        for tree in self.trees.values():
            subprocess.run([sys.executable, '-m', 'compileall', '-q',
                            os.path.join(tree, 'ship_routing')], check=True)
        self.examples = os.path.join(self.tmp, 'examples')
        os.makedirs(self.examples)
        shutil.copy(os.path.join(ROOT, 'examples', SCENARIO), self.examples)
        subprocess.run([sys.executable, os.path.join(ROOT, 'examples', 'make_forecast_files.py'),
                        '--out', os.path.join(self.examples, 'forecast')], check=True,
                       env=self.env('new'), stdout=subprocess.DEVNULL)
        self.count = 0

    def close(self):
        """Remove the worktrees and every temporary file."""
        for name in ('old', REFERENCE):
            if name not in self.trees:
                continue
            subprocess.run(['git', '-C', ROOT, 'worktree', 'remove', '--force',
                            self.trees[name]], check=False)
        shutil.rmtree(self.tmp, ignore_errors=True)

    def caches(self, variant):
        """Return the cache directories of ``variant`` (kept between its warm runs)."""
        base = os.path.join(self.tmp, 'cache-' + variant)
        return {'NUMBA_CACHE_DIR': os.path.join(base, 'numba'),
                'XDG_CACHE_HOME': os.path.join(base, 'xdg'),
                'SHIP_ROUTING_CACHE_DIR': os.path.join(base, 'ship_routing')}

    def empty_caches(self, variant):
        """Forget every cache of ``variant``: the next run is cold."""
        for path in self.caches(variant).values():
            shutil.rmtree(path, ignore_errors=True)
            os.makedirs(path)

    def env(self, variant):
        """Return the environment of ``variant``'s processes."""
        env = dict(os.environ)
        env.update(self.caches(variant), PYTHONPATH=self.trees[variant], MPLBACKEND='Agg',
                   OPENBLAS_NUM_THREADS='1', PYTHONDONTWRITEBYTECODE='1')
        return env

    def install(self, variant):
        """
        Empty ``variant``'s caches and run its install's warm-up (untimed), if it has one.

        Return True if it has one.
        """
        self.empty_caches(variant)
        if not os.path.isfile(os.path.join(self.trees[variant], 'ship_routing', 'warm_up.py')):
            return False
        subprocess.run([sys.executable, '-m', 'ship_routing.warm_up'], check=True,
                       env=self.env(variant), cwd=self.examples, stdout=subprocess.DEVNULL,
                       timeout=self.args.timeout)
        return True

    def run(self, variant, cmd):
        """Run ``cmd`` with ``variant``'s code; return (wall s, CPU s, peak MB, output text)."""
        self.count += 1
        out_json = os.path.join(self.tmp, 'm%d.json' % self.count)
        log = os.path.join(self.tmp, 'm%d.log' % self.count)
        subprocess.run([sys.executable, os.path.abspath(__file__), '--measure', out_json, log,
                        '--'] + cmd, check=True, env=self.env(variant), cwd=self.examples,
                       timeout=self.args.timeout)
        with open(out_json) as stream:
            result = json.load(stream)
        with open(log) as stream:
            text = stream.read()
        if result['code'] not in (0, 1):
            raise RuntimeError('%s %s failed (exit %d):\n%s' % (variant, cmd, result['code'],
                                                                text[-3000:]))
        return result['wall_s'], result['cpu_s'], result['peak_mb'], text


def _cli(*args):
    return [sys.executable, '-m', 'ship_routing.cli'] + list(args)


class FirstPlan:
    """route_planner from its process start to its first plan: fields, a goal, parameters."""

    def __init__(self, clouds, goal, params, tmp, publisher_profile=True):
        self.clouds = clouds              # [(topic, PointCloud2)] published once matched
        self.goal = goal                  # chart (x, y) m of the goal_pose
        self.params = params              # the node's -p parameters (the rest its defaults)
        self.tmp = tmp
        self.count = 0
        self.publisher_profile = publisher_profile

    @classmethod
    def forecast(cls, scenario_path, tmp, publisher_profile=True):
        """Return the Ushant forecast case (72 MB of waves, 21 slabs), a goal off Nantucket."""
        from ship_routing.files import scenario as scn
        from ship_routing.ros import conversions as cv
        sc = scn.load_scenario(scenario_path)
        chart = sc.chart
        stamp = cv.parse_utc(sc.reference_utc.strftime('%Y-%m-%dT%H:%M:%SZ'))
        clouds = [('wave_field', cv.wave_field_to_cloud(sc.waves, 'map', stamp)),
                  ('current_field', cv.current_field_to_cloud(sc.currents, 'map', stamp))]
        # Off Nantucket: nearer New York the node finds no navigable route (see the README).
        goal = tuple(float(v) for v in chart.to_chart(*NODE_GOAL))
        params = {
            'chart.origin_lat_deg': chart.lat0_deg, 'chart.origin_lon_deg': chart.lon0_deg,
            'chart.standard_parallels_deg': '[%r, %r]' % (chart.lat1_deg, chart.lat2_deg),
            'ship.model': 'eq13', 'solver.station_spacing_nm': 30.0,
            'departure_time': sc.departure_utc.strftime('%Y-%m-%dT%H:%M:%SZ'),
            'default_start_xy_m': '[%r, %r]' % tuple(sc.start_xy), 'solver.timeout_s': 300.0}
        return cls(clouds, goal, params, tmp, publisher_profile)

    @classmethod
    def synthetic(cls, tmp, publisher_profile=True):
        """
        route_planner with its defaults on synthetic_sea's default field (issue 17's case).

        Hamilton's sea on 81 x 41 cells, one slab, no current, as synthetic_sea
        publishes it by default; the node's own defaults (chart origin 45 N
        35 W, 60 n mi stations, the shipped coastline: 801 x 401 cells of
        11112 m; the solve's deadline 300 s, not 30, as a cold run of older
        code compiles its kernels); a goal 900 n mi east of the origin.
        """
        from ship_routing.ros import conversions as cv
        from ship_routing.ros import synthetic_sea
        from ship_routing.units import nm_to_m
        p = {spec.name: spec.default for spec in synthetic_sea.PARAMETERS}
        p['valid_time'] = SYNTHETIC_VALID_TIME
        waves, _ = synthetic_sea.build_fields(p)
        clouds = [('wave_field', cv.wave_field_to_cloud(waves, 'map',
                                                        cv.parse_utc(p['valid_time'])))]
        # The defaults but the solve's deadline (30 s): a cold run of older code compiles.
        return cls(clouds, (nm_to_m(SYNTHETIC_GOAL_NM), 0.0), {'solver.timeout_s': 300.0}, tmp,
                   publisher_profile)

    def run(self, env):
        """
        Start the node in ``env``; return (s to its first path, CPU s, (VmHWM, VmRSS) MB, path).

        CPU, VmHWM (peak) and VmRSS (resident) are read from ``/proc`` as soon
        as the first path has arrived.
        """
        from nav_msgs.msg import Path
        from sensor_msgs.msg import PointCloud2
        from ship_routing.ros import conversions as cv
        from ship_routing.ros import launcher
        from ship_routing.ros import route_planner as rp
        from geometry_msgs.msg import PoseStamped
        self.count += 1
        domain = launcher.domain_id(offset=40 + self.count)
        log_dir = tempfile.mkdtemp(prefix='node_', dir=self.tmp)
        saved = dict(os.environ)
        if self.publisher_profile:
            # This process publishes as forecast_publisher does: with the shipped profile
            # (Fast DDS reads it once, at this process' first participant).
            from ship_routing.ros import dds_profile
            dds_profile.use_shipped_profile()
        client = launcher.Client(domain, name='startup_benchmark')
        # The node's environment is the variant's alone (it selects its own profile), and it
        # starts in its log folder: `python -m` puts its working directory before PYTHONPATH,
        # so a node started from the repository's root ran this tree's code for every variant.
        os.environ.clear()
        os.environ.update(env)
        cwd = os.getcwd()
        os.chdir(log_dir)
        try:
            paths = client.subscribe(Path, 'planned_path', rp.LATCHED_QOS)
            start = time.monotonic()
            with launcher.running(lambda: launcher.NodeProcess(
                    launcher.ROUTE_PLANNER, domain, log_dir, self.params)) as procs:
                for topic, cloud in self.clouds:
                    client.publish(PointCloud2, topic, cloud, rp.LATCHED_QOS, 120.0)
                client.publish(PoseStamped, 'goal_pose', cv.xy_to_pose(self.goal), rp.POSE_QOS,
                               120.0)
                path = client.wait_for_message(paths, lambda m: len(m.poses) > 2, 300.0)
                if path is None:
                    raise RuntimeError('no path: ' + procs[0].log()[-3000:])
                first = client.arrivals(paths)[-1] - start
                with open('/proc/%d/status' % procs[0].pid) as stream:
                    status = {line.split(':')[0]: int(line.split()[1]) for line in stream
                              if line.startswith(('VmHWM:', 'VmRSS:'))}
                with open('/proc/%d/stat' % procs[0].pid) as stream:
                    ticks = stream.read().rsplit(')', 1)[1].split()
                cpu = (int(ticks[11]) + int(ticks[12])) / os.sysconf('SC_CLK_TCK')
        finally:
            os.chdir(cwd)
            os.environ.clear()
            os.environ.update(saved)
            client.close()
        xy, eta, _, _ = cv.path_to_arrays(path)
        text = json.dumps({'xy_mm': [[round(1e3 * v) for v in p] for p in xy.tolist()],
                           'eta_ms': [round(1e3 * v) for v in eta.tolist()]})
        return first, cpu, (status['VmHWM'] / 1024.0, status['VmRSS'] / 1024.0), text

    @staticmethod
    def same(a, b):
        """Return True for the same path (to the millimetre) and ETAs (to the millisecond)."""
        return a == b


def node_cases(bench, wanted):
    """Return the node cases wanted [(name, FirstPlan)], none when ROS cannot be loaded."""
    if not wanted & set(NODE_CASES):
        return []
    try:
        import rclpy  # noqa: F401 -- only to know whether the node can run here
    except ImportError as exc:
        print('node left out: %s' % exc)
        return []
    profile = bench.args.publisher_dds == 'shipped'
    made = {'node': lambda: FirstPlan.synthetic(bench.tmp, profile),
            'node-forecast': lambda: FirstPlan.forecast(
                os.path.join(bench.examples, SCENARIO), bench.tmp, profile)}
    return [(name, made[name]()) for name in NODE_CASES if name in wanted]


def _measured(result):
    """Return (wall, CPU, peak MB, resident MB, output) of a runner's result (resident: NaN)."""
    wall, cpu, memory, out = result
    peak, resident = memory if isinstance(memory, tuple) else (memory, float('nan'))
    return wall, cpu, peak, resident, out


def series(bench, name, runner, same):
    """Run ``runner(variant)`` cold then warm for both variants, alternately; return rows."""
    results = {v: {'cold': None, 'warm': []} for v in VARIANTS}
    outputs = {v: [] for v in VARIANTS}
    nan = (float('nan'),) * 4
    for v in VARIANTS:
        results[v]['bare'] = nan
        if not bench.args.no_bare:
            # Empty caches, no warm-up: what a first run costs when the install did not warm.
            bench.empty_caches(v)
            *measured, out = _measured(runner(v))
            results[v]['bare'] = tuple(measured)
            outputs[v].append(out)
        # The first run after an install (`make venv` runs ship_routing.warm_up).
        results[v]['cold'] = results[v]['bare']
        if bench.install(v) or bench.args.no_bare:
            *measured, out = _measured(runner(v))
            results[v]['cold'] = tuple(measured)
            outputs[v].append(out)
    for _ in range(bench.args.runs):
        for v in VARIANTS:
            *measured, out = _measured(runner(v))
            results[v]['warm'].append(tuple(measured))
            outputs[v].append(out)
    # This tree's outputs against the reference code's, run once (or the old code's own).
    if bench.same_as_old:
        agree = all(same(a, b) for a in outputs['new'] for b in outputs['old'])
    else:
        bench.empty_caches(REFERENCE)
        reference = runner(REFERENCE)[3]
        agree = all(same(a, reference) for a in outputs['new'])
    rows = []
    for v in VARIANTS:
        warm = results[v]['warm']
        cold = results[v]['cold']
        bare = results[v]['bare']
        rows.append({'case': name, 'code': v, 'bare_s': bare[0], 'bare_cpu': bare[1],
                     'bare_mb': bare[2], 'cold_s': cold[0], 'cold_cpu': cold[1],
                     'cold_mb': cold[2], 'cold_res': cold[3],
                     'warm_s': statistics.median(w[0] for w in warm),
                     'warm_cpu': statistics.median(w[1] for w in warm),
                     'warm_mb': max(w[2] for w in warm), 'warm_res': max(w[3] for w in warm),
                     'same': agree if v == 'new' else None})
    return rows


def _masked(text):
    return SOLVE_MS.sub('converged in N ms', text)


def main(argv=None):
    """Run the benchmark; print the table."""
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ['--measure']:
        return measure(argv[1:])
    args = parse_args(argv)
    if args.library_pages == 'released':
        from ship_routing import warm_up
        warm_up.release_library_pages()
    bench = Bench(args)
    try:
        cases = [
            ('plan', lambda v: bench.run(v, _cli('plan', SCENARIO)),
             lambda a, b: _masked(a) == _masked(b)),
            ('sail', lambda v: bench.run(v, _cli('sail', '--from', *FROM, '--to', *TO)),
             lambda a, b: a == b),
        ]
        wanted = set(args.cases.split(','))
        for name, node in ([] if args.skip_node else node_cases(bench, wanted)):
            cases.append((name, lambda v, node=node: node.run(bench.env(v)), FirstPlan.same))
        cases = [case for case in cases if case[0] in wanted]
        rows = []
        for name, runner, same in cases:
            rows.extend(series(bench, name, runner, same))
    finally:
        bench.close()
    print('Start-up, %s (old) against this tree (new), %d warm runs each, alternating; '
          'bare = empty numba, land and forecast caches; cold = the same after the '
          "install's warm-up (ship_routing.warm_up, where the tree has one); same output: "
          "this tree's against %s's; the large libraries' page cache %s at the start"
          % (args.old, args.runs, args.same_as,
             args.library_pages.replace('-', ' ')))
    heads = ('case', 'code', 'bare s', 'bare cpu', 'cold s', 'cold cpu', 'cold MB', 'cold res',
             'warm s', 'warm cpu', 'warm MB', 'warm res', 'cold x', 'warm x', 'same output')
    print('%-13s %-4s %7s %8s %7s %8s %7s %8s %7s %8s %7s %8s %6s %6s  %s' % heads)
    for row in rows:
        old = next(r for r in rows if r['case'] == row['case'] and r['code'] == 'old')
        print('%-13s %-4s %7.2f %8.2f %7.2f %8.2f %7.0f %8.0f %7.2f %8.2f %7.0f %8.0f %6.2f %6.2f'
              '  %s' % (
                  row['case'], row['code'], row['bare_s'], row['bare_cpu'], row['cold_s'],
                  row['cold_cpu'], row['cold_mb'], row['cold_res'],
                  row['warm_s'], row['warm_cpu'], row['warm_mb'], row['warm_res'],
                  old['cold_s'] / row['cold_s'], old['warm_s'] / row['warm_s'],
                  {None: '-', True: 'yes', False: 'NO'}[row['same']]))
    print('s: wall time (warm: median), cpu: user + system CPU s of the process (the node: '
          'to its first plan), MB: peak RSS (the node: VmHWM at its first plan), res: the '
          "node's resident MB (VmRSS) when its first plan has arrived (warm: the largest); "
          'cold x, warm x: the old wall time over this one.')
    print('load average (1 min) at the end: %.1f on %d cores'
          % (os.getloadavg()[0], os.cpu_count()))
    return 0 if all(r['same'] is not False for r in rows) else 1


if __name__ == '__main__':
    sys.exit(main())

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Where a plan's time and points go, stage by stage (issue 17: a plan in about a second).

Plans a scenario (default: the Ushant-New York example from its GRIB2 +
NetCDF files with the shipped coastline, written first by
``examples/make_forecast_files.py`` into a temporary directory) with
:meth:`ship_routing.files.scenario.Scenario.plan`, ``--plans`` times in one
process, and prints for the last plan, per stage, the wall time spent in
it (exclusive of the stages it calls), the points asked of the medium's
speed made good (``Sea.made_good`` and ``Sea.point_prices``, whichever path
answers) and navigability (``Sea.navigable``), and the calls: the global
search (``graph``), the resampled graph route, the corridor frames
(``frame``), the first estimates' prices, the corridor optimiser
(``polish``: its dense checks apart, ``dense_check``), the sailed ETAs
(``sail``), the end points, Fales' estimate and the great circle's
evaluation; ``other`` is the rest of the pipeline.  Then the peak RSS.
The tree measured is the one on ``PYTHONPATH``: run it once per tree.

Usage::

    python benchmarks/plan_stages.py [--scenario FILE] [--plans 2]
"""

import argparse
import collections
import functools
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Stages:
    """Exclusive wall time, points and calls per stage (a stack of stage names)."""

    def __init__(self):
        self.stack = ['other']
        self.clear()

    def clear(self):
        """Forget what was counted."""
        self.seconds = collections.defaultdict(float)
        self.made_good = collections.defaultdict(int)
        self.navigable = collections.defaultdict(int)
        self.calls = collections.defaultdict(int)
        self.last = time.perf_counter()

    def _switch(self, push=None):
        now = time.perf_counter()
        self.seconds[self.stack[-1]] += now - self.last
        self.last = now
        if push is None:
            self.stack.pop()
        else:
            self.stack.append(push)

    def wrap(self, owner, attr, name):
        """Count the calls of ``owner.attr`` as the stage ``name``."""
        inner = getattr(owner, attr)

        @functools.wraps(inner)
        def staged(*args, **kwargs):
            self._switch(name)
            try:
                return inner(*args, **kwargs)
            finally:
                self._switch()
        setattr(owner, attr, staged)

    def count(self, owner, attr, kind, size):
        """Add ``size(args)`` points of ``kind`` to the current stage at each call."""
        inner = getattr(owner, attr)

        @functools.wraps(inner)
        def counted(*args, **kwargs):
            getattr(self, kind)[self.stack[-1]] += size(*args, **kwargs)
            self.calls[self.stack[-1]] += 1
            return inner(*args, **kwargs)
        setattr(owner, attr, counted)


def _size(*arrays):
    return int(np.prod(np.broadcast_shapes(*(np.shape(a) for a in arrays))))


def install(stages):
    """Wrap the pipeline's stages and the medium's entry points."""
    from ship_routing.sea import motion
    from ship_routing.solve import corridor, graph, legs, pipeline, planner, polish, track
    stages.count(motion.Sea, 'made_good', 'made_good',
                 lambda self, x, y, track, t=0.0: _size(x, y, track, t))
    stages.count(motion.Sea, 'navigable', 'navigable', lambda self, x, y, t=0.0: _size(x, y, t))
    prices = getattr(motion.Sea, 'point_prices', None)
    if prices is not None:
        @functools.wraps(prices)
        def counted_prices(self, x, y, track, before=None):
            out = prices(self, x, y, track, before)
            if out is None:
                return None

            def ask(rows, times):
                stages.made_good[stages.stack[-1]] += int(np.size(times))
                stages.calls[stages.stack[-1]] += 1
                return out(rows, times)
            return ask
        motion.Sea.point_prices = counted_prices
    stages.wrap(graph, 'search', 'graph')
    stages.wrap(planner, 'resample_route', 'resample')
    stages.wrap(corridor, 'CurvedFrame', 'frame')
    stages.wrap(corridor, 'corridor_stations', 'frame')
    stages.wrap(polish, 'travel_time', 'first_estimates')
    stages.wrap(polish, 'optimise_levels', 'polish')
    stages.wrap(planner, '_sail', 'sail')
    stages.wrap(legs, 'segments_sailable', 'dense_check')
    stages.wrap(pipeline, 'check_end_points', 'end_points')
    stages.wrap(pipeline, 'fales_initial', 'fales')
    stages.wrap(track, 'evaluate_track', 'great_circle_eval')


def _example(work):
    subprocess.run([sys.executable, os.path.join(ROOT, 'examples', 'make_forecast_files.py'),
                    '--out', os.path.join(work, 'forecast')], check=True,
                   stdout=subprocess.DEVNULL)
    path = os.path.join(work, 'ushant_new_york.yaml')
    with open(os.path.join(ROOT, 'examples', 'ushant_new_york.yaml'), encoding='utf-8') as src, \
            open(path, 'w', encoding='utf-8') as dst:
        dst.write(src.read())
    return path


def main():
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--scenario', default=None, help='a scenario file (default: the '
                        'Ushant-New York example)')
    parser.add_argument('--plans', type=int, default=2, help='plans in the process; the '
                        'last is shown')
    args = parser.parse_args()
    stages = Stages()
    install(stages)
    from ship_routing.files import scenario as sc
    with tempfile.TemporaryDirectory(prefix='plan_stages_') as work:
        path = args.scenario or _example(work)
        os.chdir(os.path.dirname(os.path.abspath(path)))
        s = sc.load_scenario(os.path.basename(path))
        walls = []
        for _ in range(args.plans):
            stages.clear()
            began = time.perf_counter()
            route = s.plan()
            walls.append(time.perf_counter() - began)
            stages.seconds[stages.stack[-1]] += time.perf_counter() - stages.last
    print('tree %s' % os.path.dirname(os.path.dirname(sc.__file__)))
    print('plans (s): %s; travel time %.6f h; peak RSS %.0f MB'
          % (' '.join('%.3f' % w for w in walls), route.travel_time_s / 3600.0,
             resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0))
    print('%-18s %8s %11s %11s %7s' % ('stage (last plan)', 's', 'made-good', 'navigable',
                                       'calls'))
    names = sorted(stages.seconds, key=lambda k: -stages.seconds[k])
    for name in names:
        print('%-18s %8.3f %11d %11d %7d' % (name, stages.seconds[name],
                                             stages.made_good[name], stages.navigable[name],
                                             stages.calls[name]))
    print('%-18s %8.3f %11d %11d %7d' % (
        'total', sum(stages.seconds.values()), sum(stages.made_good.values()),
        sum(stages.navigable.values()), sum(stages.calls.values())))


if __name__ == '__main__':
    main()

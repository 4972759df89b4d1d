# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The speed at a power setting: scipy's root against the compiled one (issue #20).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/ship_speed_benchmark.py [--rounds 1]
        # the Ushant rows need: python examples/make_forecast_files.py

The example ship ``examples/ship_kcs.yaml`` (STAWAVE-2, Blendermann wind).

1. Per call: :meth:`ShipPerformance.speed_through_water` (scipy's
   Chandrupatla, ``exact``) and :meth:`ShipPerformance.attainable_speed`
   (compiled; without a PowerSetting's first-iterate table) at the MCR on
   calls of n random points (Hs 0–8 m, any wave and wind direction, Tp
   4–20 s, wind 0–25 m/s), alternately, best of ``--calls`` in CPU time
   (``time.process_time``: on a shared machine a long call's wall time
   counts the other processes' turns); the largest relative difference of
   the speeds; and ``PowerSetting.speed`` at the MCR (the planner's call:
   the same root started from its power's first-iterate table), its
   ``ratio s`` against the exact root.
2. The Ushant–New York time-optimal plan at the MCR
   (``examples/ushant_new_york.yaml``: forecast files, currents, coastline,
   Lambert chart), old (``PowerSetting(exact=True)``) and new (compiled)
   alternately ``--rounds`` times with the voyage's Tp = 10 s everywhere
   (the wave field's period dropped: the sea of the old planner), then the
   new planner with the forecast's own period per point (Tp = 7 + 0.9·Hs
   in the example files).  Wall and CPU time of each plan, its travel
   time, fuel and the largest distance of its waypoints from the old plan's.
"""

import argparse
import dataclasses
import os
import time

import numpy as np

from ship_routing.files.ship_file import load_ship
from ship_routing.sea import fields
from ship_routing.sea.performance import PowerSetting
from ship_routing.solve import pipeline
from ship_routing.solve.objective import Voyage

HERE = os.path.dirname(os.path.abspath(__file__))
SHIP = os.path.join(HERE, '..', 'examples', 'ship_kcs.yaml')
SCENARIO = os.path.join(HERE, '..', 'examples', 'ushant_new_york.yaml')
TP_S = 10.0
NM = 1852.0


@dataclasses.dataclass(frozen=True)
class ExactVoyage(Voyage):
    """A :class:`Voyage` whose power setting solves the balance by scipy's root (the old path)."""

    def ship_at(self, power_kw):
        """Return the exact :class:`PowerSetting` (no avoid rules in this benchmark)."""
        return PowerSetting(self.performance, power_kw, tp_s=self.wave_period_s, exact=True)


def per_call(perf, sizes, calls):
    """Print the per-call table (module notes)."""
    rng = np.random.default_rng(20)
    setting = PowerSetting(perf, perf.mcr_kw, tp_s=TP_S)
    print('%7s %11s %12s %11s %8s %8s %11s %9s'
          % ('points', 'exact us', 'compiled us', 'setting us', 'ratio', 'ratio s',
             'setting/pt', 'max rel'))
    for n in sizes:
        hs = rng.uniform(0.0, 8.0, n)
        rel = rng.uniform(-np.pi, np.pi, n)
        tp = rng.uniform(4.0, 20.0, n)
        u = rng.uniform(0.0, 25.0, n)
        beta = rng.uniform(-np.pi, np.pi, n)
        args = (perf.mcr_kw, hs, rel, tp, u, beta)
        best = [np.inf, np.inf, np.inf]
        for _ in range(calls):
            for k, (f, a) in enumerate(((perf.speed_through_water, args),
                                        (perf.attainable_speed, args),
                                        (setting.speed, args[1:]))):
                began = time.process_time()
                f(*a)
                best[k] = min(best[k], time.process_time() - began)
        exact = perf.speed_through_water(*args)
        err = 0.0
        for fast in (perf.attainable_speed(*args), setting.speed(*args[1:])):
            assert np.array_equal(np.isnan(exact), np.isnan(fast))
            if np.isfinite(exact).any():
                err = max(err, float(np.nanmax(np.abs(fast / exact - 1.0))))
        print('%7d %11.1f %12.1f %11.1f %8.1f %8.1f %11.3f %9.1e'
              % (n, 1e6 * best[0], 1e6 * best[1], 1e6 * best[2], best[0] / best[1],
                 best[0] / best[2], 1e6 * best[2] / n, err))


def ushant(perf, rounds):
    """Print the Ushant rows (module notes)."""
    from ship_routing.files.scenario import load_scenario
    sc = load_scenario(SCENARIO)
    w = sc.waves
    voyage_tp = fields.WaveField(w.x, w.y, w.hs, w.dir_x, w.dir_y, tp=None, t=w.t,
                                 interpolation=getattr(w, 'interpolation', 'cubic'))
    settings = pipeline.Settings(spacing_m=sc.spacing_m, case=sc.case)

    def plan(voyage, waves):
        wall, cpu = time.perf_counter(), time.process_time()
        route = pipeline.plan(None, waves, sc.start_xy, sc.goal_xy, settings,
                              currents=sc.currents, land=sc.land,
                              departure_time_s=sc.departure_time_s,
                              chart_scale=sc.chart_scale, voyage=voyage).route
        return route, (time.perf_counter() - wall, time.process_time() - cpu)

    runs = []
    for r in range(rounds):
        for label, cls in (('old (scipy root)', ExactVoyage), ('new (compiled)', Voyage)):
            route, spent = plan(cls(perf, 'time', wave_period_s=TP_S), voyage_tp)
            runs.append((label, 'voyage %g s' % TP_S, route, spent))
    route, spent = plan(Voyage(perf, 'time', wave_period_s=TP_S), w)
    runs.append(('new (compiled)', 'forecast', route, spent))
    ref = runs[0][2]
    print('Ushant-New York time-optimal plan at the MCR, %s' % perf.name)
    print('%-18s %-12s %8s %8s %11s %10s %6s %13s'
          % ('planner', 'Tp', 'wall s', 'CPU s', 'travel h', 'fuel t', 'legs', 'vs old n mi'))
    for label, tp, route, (wall, cpu) in runs:
        xy, xy0 = np.asarray(route.xy), np.asarray(ref.xy)
        apart = float(np.max(np.hypot(*(xy - xy0).T))) / NM if xy.shape == xy0.shape \
            else float('nan')
        print('%-18s %-12s %8.2f %8.2f %11.4f %10.3f %6d %13.2e'
              % (label, tp, wall, cpu, route.travel_time_s / 3600.0, route.fuel_kg / 1000.0,
                 len(xy) - 1, apart))
    for k, what in ((0, 'wall'), (1, 'CPU')):
        old = [s[k] for label, tp, _, s in runs if label.startswith('old')]
        new = [s[k] for label, tp, _, s in runs if label.startswith('new') and tp != 'forecast']
        print('plan %s time old / new (voyage Tp, mean of %d each): %.1f'
              % (what, rounds, np.mean(old) / np.mean(new)))


def main(argv=None):
    """Print the tables (module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--rounds', type=int, default=1)
    parser.add_argument('--calls', type=int, default=5)
    parser.add_argument('--sizes', type=int, nargs='+', default=[1, 10, 100, 1000, 10000])
    parser.add_argument('--no-ushant', action='store_true')
    args = parser.parse_args(argv)
    perf = load_ship(SHIP)
    perf.attainable_speed(perf.mcr_kw, 1.0, 0.0, TP_S, 1.0, 0.0)     # compile (or load cache)
    per_call(perf, args.sizes, args.calls)
    if not args.no_ushant:
        ushant(perf, args.rounds)


if __name__ == '__main__':
    main()

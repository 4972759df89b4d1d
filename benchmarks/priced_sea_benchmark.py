# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The fuel plan's priced sea per point: its power table against the compiled balance (issue #20).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/priced_sea_benchmark.py [--calls 5]

:class:`~ship_routing.solve.fuel_route.PricedSea` of the example ship
``examples/ship_kcs.yaml`` (KCS-like, STAWAVE-2, Blendermann wind) at λ =
0.8 kg/s over a gridded sea of Hs 2–6 m, priced by ``made_good`` on
``--points`` random points × 16 track directions per call, three seas
alternately: ``table`` (no periods, no wind: the power table over Hs and
direction at the voyage's Tp = 10 s), ``period`` (the forecast's own Tp =
7 + 0.9·Hs per point: the compiled balance at each level) and ``wind``
(10.4 m/s uniform wind, no periods: likewise).  CPU µs per point (best of
``--calls``, ``time.process_time``) and the ratio to ``table``.
"""

import argparse
import os
import time

import numpy as np

from ship_routing.files.ship_file import load_ship
from ship_routing.sea import fields, motion
from ship_routing.sea.performance import PowerSetting
from ship_routing.solve.fuel_route import PricedSea

HERE = os.path.dirname(os.path.abspath(__file__))


def seas(perf):
    """Return the three priced seas of the module notes, by name."""
    x = np.linspace(0.0, 2.0e6, 16)
    y = np.linspace(-1.0e6, 1.0e6, 11)
    hs = 2.0 + 4.0 * np.random.default_rng(1).random((y.size, x.size))

    def priced(tp, wind):
        waves = fields.WaveField(x, y, hs, -np.ones_like(hs), 0.3 * np.ones_like(hs), tp=tp)
        inner = motion.Sea(PowerSetting(perf, perf.mcr_kw, tp_s=10.0), waves, wind=wind)
        return PricedSea(inner, perf, 0.8, 0.6, perf.mcr_kw, 10.0)

    return {'table': priced(None, None), 'period': priced(7.0 + 0.9 * hs, None),
            'wind': priced(None, fields.UniformWind(-10.0, 3.0))}


def main(argv=None):
    """Print the table (module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--points', type=int, default=2000)
    parser.add_argument('--calls', type=int, default=5)
    args = parser.parse_args(argv)
    perf = load_ship(os.path.join(HERE, '..', 'examples', 'ship_kcs.yaml'))
    rng = np.random.default_rng(2)
    x = rng.uniform(0.0, 2.0e6, args.points)
    y = rng.uniform(-1.0e6, 1.0e6, args.points)
    tracks = np.linspace(-np.pi, np.pi, 16)[:, None]
    by_name = seas(perf)
    best = {name: np.inf for name in by_name}
    for sea in by_name.values():
        sea.made_good(x, y, tracks)                 # compile or load the kernels, the table
    for _ in range(args.calls):
        for name, sea in by_name.items():
            began = time.process_time()
            sea.made_good(x, y, tracks)
            best[name] = min(best[name], time.process_time() - began)
    n = args.points * tracks.size
    print('%-8s %12s %8s' % ('sea', 'us/point', 'ratio'))
    for name, s in best.items():
        print('%-8s %12.3f %8.2f' % (name, 1e6 * s / n, s / best['table']))


if __name__ == '__main__':
    main()

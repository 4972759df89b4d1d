# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Interpolation benchmark (issue #7): bilinear vs cubic B-spline fields, run by hand.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/interpolation_benchmark.py [--repeats N]

A :class:`~ship_routing.sea.fields.WaveField` (hs, direction, period) and a
:class:`~ship_routing.sea.fields.CurrentField` on a 221 x 121 grid with two
time slabs, sampled at 1e3 ... 4e5 random points at a time between the slabs:
median wall time per call of ``interpolation='linear'`` and ``'cubic'``, and
of :meth:`ship_routing.sea.motion.Sea.made_good` with both fields of each
kind, and of :meth:`~ship_routing.sea.motion.Sea.navigable` (box, land and
data only: the dense check along legs) on the cubic sea.  The ``ndimage``
column evaluates the same splines with
``scipy.ndimage.map_coordinates(order=3, prefilter=False)`` (one call per
value and slab), the alternative the compiled kernel was chosen over.
Ratios are to the linear run in the same process.  Not a test: nothing is
asserted.
"""

import argparse
import os
import statistics
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402
from scipy import ndimage  # noqa: E402

from ship_routing.sea import fields, motion  # noqa: E402
from ship_routing.sea.speed_models import ContinuousWaveModel  # noqa: E402

SIZES = (1000, 10000, 100000, 400000)
NX, NY = 221, 121
SPAN_X_M, SPAN_Y_M = 8.9e6, 4.4e6
SLAB_S = 6 * 3600.0


def build(interpolation):
    """Return the wave and current fields (two slabs) with the given interpolation."""
    x = np.linspace(0.0, SPAN_X_M, NX)
    y = np.linspace(-0.5 * SPAN_Y_M, 0.5 * SPAN_Y_M, NY)
    gx, gy = np.meshgrid(x / SPAN_X_M, y / SPAN_Y_M)
    slabs = [0.0, 1.0]
    hs = np.stack([3.0 + 2.0 * np.sin(6.0 * gx + s) * np.cos(5.0 * gy) for s in slabs])
    angle = np.stack([2.0 * gx + 3.0 * gy + s for s in slabs])
    tp = 8.0 + hs
    waves = fields.WaveField(x, y, hs, np.cos(angle), np.sin(angle), tp=tp,
                             t=[0.0, SLAB_S], interpolation=interpolation)
    u = np.stack([0.8 * np.cos(4.0 * gy + s) * np.sin(3.0 * gx) for s in slabs])
    v = np.stack([-0.6 * np.sin(4.0 * gx - s) for s in slabs])
    currents = fields.CurrentField(x, y, u, v, t=[0.0, SLAB_S], interpolation=interpolation)
    return waves, currents


def ndimage_waves(field, x, y, t):
    """Evaluate ``field``'s splines with ``map_coordinates`` (hs, dir_x, dir_y, tp)."""
    ft = t / (field.t[-1] - field.t[0])
    coords = np.stack([np.interp(y, field.y, np.arange(field.y.size)) + 1.0,
                       np.interp(x, field.x, np.arange(field.x.size)) + 1.0])
    out = []
    for coef in field._coef:
        a = ndimage.map_coordinates(coef[0], coords, order=3, prefilter=False, mode='nearest')
        b = ndimage.map_coordinates(coef[1], coords, order=3, prefilter=False, mode='nearest')
        out.append((1.0 - ft) * a + ft * b)
    return out


def timed(fn, repeats):
    """Return the median wall time (s) of ``repeats`` calls of ``fn``."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--repeats', type=int, default=5)
    args = parser.parse_args()
    linear, cubic = build('linear'), build('cubic')
    ship = ContinuousWaveModel.named('eq13')
    seas = {name: motion.Sea(ship, waves=w, currents=c)
            for name, (w, c) in (('linear', linear), ('cubic', cubic))}
    rng = np.random.default_rng(7)
    cubic[0].sample(1.0, 1.0, 1.0)                         # compile (or load) the kernel
    header = (f'{"points":>8} | {"waves lin ms":>12} {"cubic ms":>9} {"ratio":>6} '
              f'{"ndimage ms":>10} {"ratio":>6} | {"curr lin ms":>11} {"cubic ms":>9} '
              f'{"ratio":>6} | {"made_good lin ms":>16} {"cubic ms":>9} {"ratio":>6} | '
              f'{"navigable ms":>12} {"/ made_good":>11}')
    print(header)
    print('-' * len(header))
    for n in SIZES:
        x = rng.uniform(0.0, SPAN_X_M, n)
        y = rng.uniform(-0.5 * SPAN_Y_M, 0.5 * SPAN_Y_M, n)
        t = 0.3 * SLAB_S
        track = rng.uniform(-np.pi, np.pi, n)
        repeats = args.repeats if n <= 100000 else max(1, args.repeats // 2)
        w_lin = timed(lambda: linear[0].sample(x, y, t), repeats)
        w_cub = timed(lambda: cubic[0].sample(x, y, t), repeats)
        w_nd = timed(lambda: ndimage_waves(cubic[0], x, y, t), repeats)
        c_lin = timed(lambda: linear[1].sample(x, y, t), repeats)
        c_cub = timed(lambda: cubic[1].sample(x, y, t), repeats)
        m_lin = timed(lambda: seas['linear'].made_good(x, y, track, t), repeats)
        m_cub = timed(lambda: seas['cubic'].made_good(x, y, track, t), repeats)
        nav = timed(lambda: seas['cubic'].navigable(x, y, t), repeats)
        print(f'{n:>8} | {1e3 * w_lin:>12.3f} {1e3 * w_cub:>9.3f} {w_cub / w_lin:>6.2f} '
              f'{1e3 * w_nd:>10.3f} {w_nd / w_lin:>6.2f} | {1e3 * c_lin:>11.3f} '
              f'{1e3 * c_cub:>9.3f} {c_cub / c_lin:>6.2f} | {1e3 * m_lin:>16.3f} '
              f'{1e3 * m_cub:>9.3f} {m_cub / m_lin:>6.2f} | {1e3 * nav:>12.3f} '
              f'{nav / m_cub:>11.3f}')


if __name__ == '__main__':
    main()

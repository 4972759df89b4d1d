# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
ETA benchmark (issue #7 item 5): SPEC §3.1's midpoint price against the legs sailed.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/eta_benchmark.py [--repeat N]

For a few seas and routes, :func:`ship_routing.solve.voyage.midpoint_times`
(the optimiser's midpoint rule) and :func:`ship_routing.solve.voyage.sail`
(each leg integrated to rtol = 1e-6) give the travel time; a sail at
rtol = 1e-10 in the same process is the reference its error is measured
against.  Columns: legs, midpoint T and sailed T (h), their relative
difference, the sail's largest ETA error against the reference (relative
to T) and its own error estimate, medium points asked and calls, passes,
median wall times (ms) and the sail's cost as a ratio to the midpoint
rule's (the baseline, same process).  Not a test: nothing is asserted.
"""

import argparse
import os
import statistics
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from ship_routing import units  # noqa: E402
from ship_routing.sea import hamilton_sea  # noqa: E402
from ship_routing.sea import motion  # noqa: E402
from ship_routing.sea import reference_problems as rp  # noqa: E402
from ship_routing.sea.fields import BandCurrent, CurrentField, WaveField  # noqa: E402
from ship_routing.solve import relaxation  # noqa: E402
from ship_routing.solve import voyage  # noqa: E402


def _bumped_route(start, goal, n_legs, amplitude_m):
    """Return ``n_legs`` legs from start to goal bowed by ``amplitude_m·sin(πξ/L)`` to the left."""
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    chord = goal - start
    length = np.hypot(*chord)
    along, left = chord / length, np.array([-chord[1], chord[0]]) / length
    xi = np.linspace(0.0, length, n_legs + 1)
    eta = amplitude_m * np.sin(np.pi * xi / length)
    return start + xi[:, None] * along + eta[:, None] * left


def _moving_storm(hours=400.0, step_h=6.0):
    """Return a storm (Gaussian hs up to 8 m) crossing the Hamilton route west to east."""
    nm = units.NM_M
    x = np.arange(-60.0, 4861.0, 60.0) * nm
    y = np.arange(-1200.0, 1201.0, 60.0) * nm
    t = np.arange(0.0, hours + step_h, step_h) * 3600.0
    gx, gy = np.meshgrid(x, y)
    hs = np.empty((t.size, y.size, x.size))
    for i, ti in enumerate(t):
        cx, cy = (600.0 + 14.0 * ti / 3600.0) * nm, (-300.0 + 1.5 * ti / 3600.0) * nm
        hs[i] = 1.0 + 7.0 * np.exp(-((gx - cx) ** 2 + (gy - cy) ** 2) / (2 * (400 * nm) ** 2))
    # The waves travel east-north-east (following seas for an eastbound ship).
    dx = np.full(hs.shape, np.cos(0.3))
    dy = np.full(hs.shape, np.sin(0.3))
    return WaveField(x, y, hs, dx, dy, t=t)


def cases():
    """Yield ``(name, medium, xy, case)`` of every benchmark row."""
    yield 'uniform', rp.uniform_medium(7.0), _bumped_route((0, 0), (5e5, 0), 10, 2e4), 2
    prob = rp.problem(2)
    route = relaxation.relax(prob.medium, prob.start_xy, prob.goal_xy, case=1, n_legs=10,
                             tol_m=1e-9)
    yield 'V = k*y (SPEC 4.2)', prob.medium, route.xy, 1
    sea = hamilton_sea.HamiltonSea(20.0)
    for case in (1, 2):
        medium = motion.Sea(hamilton_sea.benchmark_ship(case), waves=sea,
                            fixed_heading=0.0 if case == 1 else None)
        route = relaxation.relax(medium, sea.start_xy, sea.goal_xy, case=case,
                                 spacing_m=hamilton_sea.SPACING_M)
        yield f'Hamilton H=20 C{case}', medium, route.xy, case
    nm = units.NM_M
    gx = np.arange(-60.0, 4861.0, 60.0) * nm
    gy = np.arange(-1200.0, 1201.0, 60.0) * nm
    waves = sea.to_wave_field(gx, gy)
    band = BandCurrent(1.0, 300.0 * nm, axis_xy=(0.0, -200.0 * nm), axis_yaw=0.05)
    current = band.to_current_field(gx, gy)
    medium = motion.Sea(hamilton_sea.benchmark_ship(2), waves=waves,
                        currents=CurrentField(current.x, current.y, current.u, current.v))
    xy = _bumped_route(sea.start_xy, sea.goal_xy, 67, -250.0 * nm)
    yield 'gridded + current', medium, xy, 2
    storm = motion.Sea(hamilton_sea.benchmark_ship(2), waves=_moving_storm())
    yield 'moving storm', storm, _bumped_route(sea.start_xy, sea.goal_xy, 67, 200.0 * nm), 2


def _timed(fn, repeat):
    """Return ``(result, median ms)`` of ``repeat`` calls."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(1e3 * (time.perf_counter() - t))
    return out, statistics.median(times)


def main(argv=None):
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--repeat', type=int, default=5, help='runs per timing (median)')
    args = parser.parse_args(argv)
    head = ('sea', 'legs', 'mid T h', 'sail T h', 'rel diff', 'err/T', 'est/T', 'points',
            'calls', 'passes', 'mid ms', 'sail ms', 'ratio')
    print(('{:<20} {:>4} {:>10} {:>10} {:>9} {:>8} {:>8} {:>7} {:>5} {:>6} {:>7} {:>8} '
           '{:>6}').format(*head))
    for name, medium, xy, case in cases():
        mid, mid_ms = _timed(lambda: voyage.midpoint_times(medium, xy, case=case), args.repeat)
        sailed, sail_ms = _timed(lambda: voyage.sail(medium, xy, case=case), args.repeat)
        ref = voyage.sail(medium, xy, case=case, rtol=1e-10)
        big_t = sailed.travel_time_s
        err = float(np.max(np.abs(sailed.eta_s - ref.eta_s))) / big_t
        print(('{:<20} {:>4d} {:>10.5f} {:>10.5f} {:>9.2e} {:>8.1e} {:>8.1e} {:>7d} {:>5d} '
               '{:>6d} {:>7.2f} {:>8.2f} {:>6.1f}').format(
            name, len(xy) - 1, mid.travel_time_s / 3600.0, big_t / 3600.0,
            (big_t - mid.travel_time_s) / mid.travel_time_s, err,
            sailed.max_abs_error_estimate_s / big_t, sailed.evaluations, sailed.calls,
            sailed.passes, mid_ms, sail_ms, sail_ms / mid_ms))
    print('(V = k*y is dimensionless: its T in units of 3600 s)')


if __name__ == '__main__':
    main()

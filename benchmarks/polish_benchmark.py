# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Time the corridor optimiser (ship_routing.solve.polish) against newton.solve in one process.

Rows: the Hamilton sea (SPEC §5, Case 2, Hmax 20 ft) at 80 legs from a
nearby start (Newton's answer plus a 5 n mi wave), SPEC §4 problem 4 from
the chord, and the whole 4800 n mi route at 1 n mi legs coarse to fine.
The baseline is newton.solve (the Euler–Lagrange equations, midpoint rule)
on the same stations from the 5 n mi wave; ratios are polish / baseline.  Median of
``--repeat`` runs.

    OPENBLAS_NUM_THREADS=1 python benchmarks/polish_benchmark.py --repeat 5
"""

import argparse
import time

import numpy as np

from ship_routing import units
from ship_routing.sea import hamilton_sea, motion
from ship_routing.sea import reference_problems as rp
from ship_routing.solve import newton, polish, track
from ship_routing.solve.corridor import corridor_stations, CurvedFrame


def _median_ms(fn, repeat):
    """Return (median wall time in ms, last result) of ``repeat`` calls."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(1e3 * (time.perf_counter() - t0))
    return float(np.median(times)), out


def main():
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--repeat', type=int, default=3)
    args = parser.parse_args()
    rows = []

    sea = motion.Sea(hamilton_sea.benchmark_ship(2), waves=hamilton_sea.HamiltonSea(hmax_ft=20))
    start, goal = np.array(hamilton_sea.START_XY), np.array(hamilton_sea.GOAL_XY)
    st = track.make_stations(start, goal, n_legs=80)
    ref = newton.solve(sea, st, np.zeros(81), case=2)
    frame = CurvedFrame([start, goal])
    s, _ = corridor_stations(frame, [start, goal], n_legs=80)
    near = ref.eta + units.nm_to_m(5.0) * np.sin(3.0 * np.pi * s / frame.length_m)
    base, nres = _median_ms(lambda: newton.solve(sea, st, near, case=2), args.repeat)
    rows.append(('Hamilton C2 H20 80 legs', 'newton.solve (baseline)', base, base,
                 nres.iterations, nres.travel_time_s / 3600.0))
    for label, first, kw in (
            ('polish from the Newton answer', ref.eta, {}),
            ('polish from the Newton answer, midpoint', ref.eta, {'quadrature': 1}),
            ('polish from the 5 n mi wave', near, {}),
            ('polish from the 5 n mi wave, midpoint', near, {'quadrature': 1}),
            ('polish from the 5 n mi wave, tol 0.01 n mi', near,
             {'tol_m': units.nm_to_m(0.01)}),
            ('polish from the 5 n mi wave, exact Hessian', near, {'hess_rel': None})):
        ms, res = _median_ms(lambda: polish.optimise(sea, frame, s, first, **kw), args.repeat)
        rows.append(('Hamilton C2 H20 80 legs', label, ms, base, res.iterations,
                     res.travel_time_s / 3600.0))

    prob = rp.problem(4)
    pst = track.make_stations(prob.start_xy, prob.goal_xy, n_legs=80)
    pbase, pres = _median_ms(lambda: newton.solve(prob.medium, pst, np.zeros(81), case=2,
                                                  tol_m=1e-9), args.repeat)
    rows.append(('SPEC 4 problem 4 80 legs', 'newton.solve (baseline)', pbase, pbase,
                 pres.iterations, pres.travel_time_s))
    pframe = CurvedFrame([prob.start_xy, prob.goal_xy])
    ps, pe = corridor_stations(pframe, [prob.start_xy, prob.goal_xy], n_legs=80)
    ms, res = _median_ms(lambda: polish.optimise(prob.medium, pframe, ps, pe, tol_m=1e-9),
                         args.repeat)
    rows.append(('SPEC 4 problem 4 80 legs', 'polish from the chord', ms, pbase,
                 res.iterations, res.travel_time_s))

    x, y = st.frame.to_chart(st.xi, ref.eta)
    poly = np.column_stack((x, y))
    ls, le = corridor_stations(frame, poly, spacing_m=units.nm_to_m(1.0))
    label = 'Hamilton C2 H20 %d legs' % (ls.size - 1)
    for name, tol in (('levels tol 1e-3 n mi', units.nm_to_m(1e-3)),
                      ('levels tol 0.01 n mi', units.nm_to_m(0.01))):
        ms, res = _median_ms(lambda: polish.optimise_levels(sea, frame, ls, le, tol_m=tol),
                             max(1, args.repeat // 2))
        rows.append((label, name, ms, base, res.iterations, res.travel_time_s / 3600.0))

    print('| problem | method | ms | / baseline | iterations | T (h or s) |')
    print('| --- | --- | ---: | ---: | ---: | ---: |')
    for problem, method, ms, b, it, total in rows:
        print('| %s | %s | %.1f | %.1f | %d | %.6f |' % (problem, method, ms, ms / b, it, total))


if __name__ == '__main__':
    main()

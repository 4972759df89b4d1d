# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Graph search benchmark (issue #7 item 1), run by hand.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/graph_benchmark.py [--repeats N]

Seas: the analytic Hamilton sea (SPEC §5, Hmax 20 ft, Case 2, start (0, 0),
goal (4800 n mi, 0)); a 221 x 121 gridded sea (Hamilton waves sampled every
20 n mi, ``WaveField``, plus a ``CurrentField`` of two 1.5 kn bands), start
(200, 0) and goal (4200, 0) n mi; the same with a land layout (an island on
the chord and a peninsula from the south) on the 20 n mi grid and on 5 n mi
land cells; the gridded sea with five daily forecast slabs (time-dependent).
For each: nodes, edges, the median wall time of ``graph.search`` and of its
phases (lattice, navigability, pricing, assembly, kernel),
then the static shortest path on the same graph by the numba kernel, by
:func:`scipy.sparse.csgraph.dijkstra` and by a pure-Python ``heapq``
Dijkstra, with ratios to the numba kernel (the baseline, measured in the
same process).  The first numba call (compile or cache load) is excluded.
Not a test: nothing is asserted.
"""

import argparse
import heapq
import os
import statistics
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402
from scipy.sparse import csr_matrix  # noqa: E402
from scipy.sparse.csgraph import dijkstra  # noqa: E402

from ship_routing import units  # noqa: E402
from ship_routing.sea import hamilton_sea as hs  # noqa: E402
from ship_routing.sea.fields import CurrentField, LandMask, WaveField  # noqa: E402
from ship_routing.sea.motion import Sea  # noqa: E402
from ship_routing.solve import graph  # noqa: E402

NM = units.NM_M


def _axes():
    return (units.nm_to_m(np.linspace(0.0, 4400.0, 221)),
            units.nm_to_m(np.linspace(-1200.0, 1200.0, 121)))


def _currents(x, y, n_t=1):
    """Two bands of 1.5 kn: eastward north of the chord, westward south of it (n_t slabs)."""
    gx, gy = np.meshgrid(x, y)
    drift = units.kn_to_ms(1.5)
    slabs_u, slabs_v = [], []
    for k in range(n_t):
        shift = 150.0 * NM * k
        u = drift * (np.exp(-((gy - 300 * NM - shift) / (150 * NM)) ** 2)
                     - np.exp(-((gy + 400 * NM - shift) / (200 * NM)) ** 2))
        v = 0.3 * drift * np.sin(gx / (700 * NM))
        slabs_u.append(u)
        slabs_v.append(v)
    t = None if n_t == 1 else np.arange(n_t) * 24 * 3600.0
    return CurrentField(x, y, np.array(slabs_u), np.array(slabs_v), t=t)


def _waves(x, y, n_t=1):
    sea = hs.HamiltonSea(20.0)
    gx, gy = np.meshgrid(x, y)
    hss, dxs, dys = [], [], []
    for k in range(n_t):
        s = sea.sample(gx - 300 * NM * k, gy)
        hss.append(s.hs)
        dxs.append(s.dir_x)
        dys.append(s.dir_y)
    t = None if n_t == 1 else np.arange(n_t) * 24 * 3600.0
    return WaveField(x, y, np.array(hss), np.array(dxs), np.array(dys), t=t)


def _land(x, y, cell_nm=None):
    if cell_nm is not None:
        x = np.arange(x[0], x[-1] + 1.0, cell_nm * NM)
        y = np.arange(y[0], y[-1] + 1.0, cell_nm * NM)
    gx, gy = np.meshgrid(x, y)
    island = np.hypot(gx - 1500 * NM, gy - 20 * NM) < 150 * NM
    peninsula = (np.abs(gx - 3000 * NM) < 60 * NM) & (gy < 500 * NM)
    return LandMask(x, y, island | peninsula)


def scenarios():
    """Yield ``(name, sea, start, goal, case)``."""
    ship = hs.benchmark_ship(2)
    yield 'hamilton analytic', Sea(ship, waves=hs.HamiltonSea(20.0)), hs.START_XY, \
        hs.GOAL_XY, 2
    x, y = _axes()
    start, goal = (200 * NM, 0.0), (4200 * NM, 0.0)
    kw = {'outside': 'infeasible'}
    yield 'grid 221x121 + currents', Sea(ship, waves=_waves(x, y), currents=_currents(x, y),
                                         **kw), start, goal, 2
    yield 'grid + currents + land', Sea(ship, waves=_waves(x, y), currents=_currents(x, y),
                                        land=_land(x, y), **kw), start, goal, 2
    yield 'same, land cells 5 n mi', Sea(ship, waves=_waves(x, y), currents=_currents(x, y),
                                         land=_land(x, y, 5.0), **kw), start, goal, 2
    yield 'grid 5 slabs (time)', Sea(ship, waves=_waves(x, y, 5), currents=_currents(x, y, 5),
                                     **kw), start, goal, 2


def heapq_dijkstra(indptr, heads, cost, source, target):
    """Return the least cost from ``source`` to ``target``: pure Python, binary heap."""
    dist = {source: 0.0}
    done = set()
    heap = [(0.0, source)]
    while heap:
        d, u = heapq.heappop(heap)
        if u in done:
            continue
        done.add(u)
        if u == target:
            return d
        for e in range(indptr[u], indptr[u + 1]):
            v = int(heads[e])
            nd = d + cost[e]
            if nd < dist.get(v, np.inf):
                dist[v] = nd
                heapq.heappush(heap, (nd, v))
    return np.inf


def _median_ms(fn, repeats):
    out = []
    value = None
    for _ in range(repeats):
        t = time.perf_counter()
        value = fn()
        out.append(1e3 * (time.perf_counter() - t))
    return statistics.median(out), value


def main(argv=None):
    """Run the benchmark and print its table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--repeats', type=int, default=7)
    args = parser.parse_args(argv)
    warm = graph.build(Sea(hs.benchmark_ship(2), waves=hs.HamiltonSea(0.0)), hs.START_XY,
                       hs.GOAL_XY)
    graph.shortest(warm)                            # numba compile / cache load
    head = (f'{"sea":26s} {"nodes":>6s} {"edges":>7s} {"search":>7s} {"lattice":>7s} '
            f'{"navig.":>7s} {"pricing":>7s} {"assemb.":>7s} {"kernel":>7s} | {"numba":>6s} '
            f'{"scipy":>6s} '
            f'{"heapq":>7s} {"scipy/nb":>8s} {"heapq/nb":>8s} {"T h":>8s}')
    print(head)
    print('-' * len(head))
    for name, sea, start, goal, case in scenarios():
        runs = []
        for _ in range(args.repeats):
            route = graph.search(sea, start, goal, case=case)
            runs.append(route)
        total = statistics.median(sum(r.timings_ms.values()) for r in runs)
        phase = {k: statistics.median(r.timings_ms.get(k, 0.0) for r in runs)
                 for k in ('lattice', 'navigability', 'pricing', 'assembly', 'kernel')}
        g = graph.build(sea, start, goal, case=case)
        static = graph.Graph(**{**g.__dict__, 'delay': np.ascontiguousarray(g.delay[:1]),
                                'times': g.times[:1]})
        nb_ms, (arrival, _) = _median_ms(lambda: graph.shortest(static), args.repeats)
        n = static.node_xy.shape[0]
        matrix = csr_matrix((static.delay[0], static.heads, static.indptr), shape=(n, n))
        sp_ms, dist = _median_ms(lambda: dijkstra(matrix, indices=static.source),
                                 args.repeats)
        hq_ms, best = _median_ms(lambda: heapq_dijkstra(static.indptr, static.heads,
                                                        static.delay[0].tolist(),
                                                        static.source, static.target),
                                 max(1, args.repeats // 3))
        agree = abs(dist[static.target] - (arrival[static.target] - static.times[0])) <= \
            1e-9 * dist[static.target] and abs(best - dist[static.target]) <= \
            1e-9 * dist[static.target]
        print(f'{name:26s} {route.n_nodes:6d} {route.n_edges:7d} {total:7.1f} '
              f'{phase["lattice"]:7.1f} {phase["navigability"]:7.1f} {phase["pricing"]:7.1f} '
              f'{phase["assembly"]:7.1f} {phase["kernel"]:7.2f} | '
              f'{nb_ms:6.2f} {sp_ms:6.2f} {hq_ms:7.1f} '
              f'{sp_ms / nb_ms:8.1f} {hq_ms / nb_ms:8.1f} '
              f'{units.s_to_h(route.travel_time_s):8.2f}{"" if agree else "  DISAGREE"}')
    print('times in ms (median); kernel = in the search (time-dependent where the sea is); '
          'numba/scipy/heapq = static shortest path on the same graph to the goal '
          '(scipy: all nodes)')


if __name__ == '__main__':
    main()

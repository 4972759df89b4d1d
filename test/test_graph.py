# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The global search over the sea in two dimensions against known answers (issue #7)."""

import dataclasses
import itertools
import math
import os

import numpy as np
import pytest

from ship_routing.sea import reference_problems as rp
from ship_routing.sea.fields import CurrentField, LandMask, ScalarField, WaveField, WaveSample
from ship_routing.sea.motion import Sea, SpeedMadeGood
from ship_routing.sea.speed_models import ConstantSpeed, ContinuousWaveModel
from ship_routing.solve import graph
from ship_routing.solve import legs
from ship_routing.solve import track as trk


# --- helpers ----------------------------------------------------------------------------

def _small_graph(n, edges, delay, times):
    """Return a :class:`graph.Graph` of ``n`` nodes from (tail, head) pairs and (m, E) delays."""
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    order = np.argsort(edges[:, 0], kind='stable')
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(edges[order, 0], minlength=n), out=indptr[1:])
    return graph.Graph(node_xy=np.zeros((n, 2)), indptr=indptr,
                       heads=np.ascontiguousarray(edges[order, 1]),
                       delay=np.ascontiguousarray(np.asarray(delay, dtype=float)[:, order]),
                       times=np.asarray(times, dtype=float), source=0, target=n - 1,
                       lattice=graph.Lattice(0.0, 0.0, 1.0, 1, 1), time_dependent=len(times) > 1,
                       timings_ms={}, notes=[])


def _delay_at(delay_e, times, t):
    """Piecewise-linear delay of one edge at time t, held beyond the samples (written apart)."""
    if t <= times[0]:
        return delay_e[0]
    if t >= times[-1]:
        return delay_e[-1]
    k = int(np.searchsorted(times, t, side='right')) - 1
    f = (t - times[k]) / (times[k + 1] - times[k])
    if f == 0.0:
        return delay_e[k]
    return (1.0 - f) * delay_e[k] + f * delay_e[k + 1]


def _bellman_ford(n, edges, delay, times, t0):
    """Earliest arrivals by label correcting until nothing changes (FIFO: exact)."""
    arrival = np.full(n, np.inf)
    arrival[0] = t0
    for _ in range(n + 1):
        changed = False
        for e, (u, v) in enumerate(edges):
            if np.isfinite(arrival[u]):
                a = arrival[u] + _delay_at(delay[:, e], times, arrival[u])
                if a < arrival[v]:
                    arrival[v] = a
                    changed = True
        if not changed:
            break
    return arrival


def _enumerate(n, edges, delay, times, t0):
    """Earliest arrival at the last node over every simple path (exhaustive)."""
    best = np.inf
    for length in range(1, n):
        for mid in itertools.permutations(range(1, n - 1), length - 1):
            nodes = (0,) + mid + (n - 1,)
            t = t0
            for u, v in zip(nodes[:-1], nodes[1:]):
                es = [e for e, p in enumerate(edges) if tuple(p) == (u, v)]
                if not es:
                    t = np.inf
                    break
                t = min(t + _delay_at(delay[:, e], times, t) for e in es)
            best = min(best, t)
    return best


def _without_direct(g):
    """Remove the start -> goal edge (so that only lattice paths remain)."""
    for e in range(g.indptr[g.source], g.indptr[g.source + 1]):
        if g.heads[e] == g.target:
            g.delay[:, e] = np.inf
    return g


def _lattice_time(sea, start, goal, box, neighbours, spacing=1.0, case=2):
    g = _without_direct(graph.build(sea, start, goal, case=case, spacing_m=spacing,
                                    box=box, neighbours=neighbours))
    arrival, _ = graph.shortest(g)
    return arrival[g.target]


def _route_navigable(sea, xy, step):
    return legs.segments_navigable(sea, xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1], 0.0,
                                   step)


def _land_sea(land_fn, cell=500.0, extent=((-40e3, 140e3), (-70e3, 70e3))):
    """Return a 10 kn ship over a land mask of ``cell`` m cells where ``land_fn(x, y)`` is True."""
    x = np.arange(extent[0][0] + cell / 2, extent[0][1], cell)
    y = np.arange(extent[1][0] + cell / 2, extent[1][1], cell)
    gx, gy = np.meshgrid(x, y)
    return Sea(ConstantSpeed(10.0), land=LandMask(x, y, land_fn(gx, gy)))


# --- the fan ----------------------------------------------------------------------------

@pytest.mark.parametrize('neighbours, gap_deg', [(8, 45.0), (16, math.degrees(math.atan(0.5))),
                                                 (32, math.degrees(math.atan(1.0 / 3.0)))])
def test_fan_offsets_are_coprime_symmetric_and_gaps_known(neighbours, gap_deg):
    off = graph.fan(neighbours)
    assert off.shape == (neighbours, 2)
    assert all(math.gcd(int(i), int(j)) == 1 for i, j in off)
    assert len({tuple(o) for o in off}) == neighbours
    np.testing.assert_array_equal(off[neighbours // 2:], -off[:neighbours // 2])
    assert math.degrees(graph.largest_gap_rad(neighbours)) == pytest.approx(gap_deg, abs=1e-9)


def test_fan_refuses_other_sizes():
    with pytest.raises(ValueError, match='neighbours must be one of'):
        graph.fan(12)


# --- the kernel against brute force -----------------------------------------------------

@pytest.mark.parametrize('seed', range(12))
def test_static_kernel_matches_bellman_ford_and_enumeration(seed):
    rng = np.random.default_rng(seed)
    n = 7
    edges = [(u, v) for u in range(n) for v in range(n) if u != v and rng.random() < 0.4]
    delay = rng.uniform(0.1, 5.0, (1, len(edges)))
    delay[0, rng.random(len(edges)) < 0.1] = np.inf
    g = _small_graph(n, edges, delay, [3.0])
    arrival, parent = graph.shortest(g)
    want = _bellman_ford(n, edges, delay, np.array([3.0]), 3.0)
    best = _enumerate(n, edges, delay, np.array([3.0]), 3.0)
    assert best == pytest.approx(want[-1], rel=1e-12)
    np.testing.assert_allclose(arrival[-1], want[-1], rtol=1e-12)
    settled = np.isfinite(arrival) & (arrival <= arrival[-1])
    np.testing.assert_allclose(arrival[settled], want[settled], rtol=1e-12)
    if np.isfinite(want[-1]):
        # The parents trace a path whose edge delays sum to the arrival.
        v, total = n - 1, 0.0
        while v != 0:
            u = parent[v]
            total += min(delay[0, e] for e, p in enumerate(edges) if p == (u, v))
            v = u
        assert 3.0 + total == pytest.approx(arrival[-1], rel=1e-12)


@pytest.mark.parametrize('seed', range(12))
def test_time_dependent_kernel_matches_bellman_ford_and_enumeration(seed):
    rng = np.random.default_rng(100 + seed)
    n = 7
    edges = [(u, v) for u in range(n) for v in range(n) if u != v and rng.random() < 0.45]
    times = np.concatenate(([0.0], np.sort(rng.uniform(0.0, 12.0, 5))))
    raw = rng.uniform(0.2, 6.0, (times.size, len(edges)))
    raw[rng.random(raw.shape) < 0.15] = np.inf
    delay = graph._fifo(raw, times)
    # FIFO: the arrival at every sample is at most the next sample's (to round-off).
    arrivals = times[:, None] + delay
    assert np.all(arrivals[:-1] <= arrivals[1:] * (1.0 + 1e-15))
    g = _small_graph(n, edges, delay, times)
    arrival, _ = graph.shortest(g)
    want = _bellman_ford(n, edges, delay, times, 0.0)
    assert _enumerate(n, edges, delay, times, 0.0) == pytest.approx(want[-1], rel=1e-12)
    np.testing.assert_allclose(arrival[-1], want[-1], rtol=1e-12)


def test_fifo_lets_a_ship_wait_for_an_edge_that_opens_later():
    times = np.array([0.0, 10.0, 20.0])
    raw = np.array([[np.inf], [2.0], [1.0]])
    delay = graph._fifo(raw, times)
    # Leaving at 0 the edge is closed: wait for it to open at 10, arrive at 12.
    np.testing.assert_array_equal(delay[:, 0], [12.0, 2.0, 1.0])
    # A later departure that would arrive earlier is not allowed to: min with later ones.
    delay = graph._fifo(np.array([[30.0], [5.0], [9.0]]), times)
    np.testing.assert_array_equal(delay[:, 0], [15.0, 5.0, 9.0])


class _Wall:
    """
    A wall across the sea on 40.5 < x < 45.5 km before t_open.

    ``closed``: 'speed', waves of 6 m there (a 10 − H_ft kn ship cannot make way), or
    'data', no sea state there (NaN, as the hard limit marks too high a sea).
    """

    def __init__(self, t_open, closed):
        self.t_open, self.closed = t_open, closed
        self.t = np.arange(9) * 10800.0          # slabs every 3 h: the graph's time samples

    def sample(self, x, y, t=0.0):
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        wall = (x > 40.5e3) & (x < 45.5e3) & (t < self.t_open)
        hs = np.where(wall, 6.0 if self.closed == 'speed' else np.nan, 0.0)
        return WaveSample(hs, np.ones_like(hs), np.zeros_like(hs), None)


@pytest.mark.parametrize('closed', ['speed', 'data'])
@pytest.mark.parametrize('t_open_h', [0.0, 6.0, 9.0])
def test_the_built_graph_waits_for_a_wall_that_opens_and_arrives_exactly_then(t_open_h,
                                                                              closed):
    # 100 km east at 10 kn; a wall across the whole sea closes 40.5-45.5 km until t_open.
    # The ship reaches the last node before it (40 km) at 40/V, waits there, leaves at
    # t_open (a time sample) and arrives at t_open + 60 km / V; with t_open = 0, at D / V.
    # This is the compiled assembly's FIFO rule (_assemble_kernel), not _fifo's twin.
    # Water without data at the departure (a hard limit) that has data later is in the
    # graph too: its prices say when (it was left out for good).
    t_open, speed = t_open_h * 3600.0, 10.0 * 1852.0 / 3600.0
    ship = ContinuousWaveModel(10.0, 1.0, 0.0) if closed == 'speed' else ConstantSpeed(10.0)
    sea = Sea(ship, waves=_Wall(t_open, closed))
    route = graph.search(sea, (0.0, 0.0), (100e3, 0.0), spacing_m=2000.0, neighbours=16,
                         horizon_s=24 * 3600.0, box=(-10e3, 110e3, -24e3, 24e3))
    assert route.feasible
    np.testing.assert_allclose(route.xy[:, 1], 0.0, atol=1e-9)
    if t_open == 0.0:
        assert route.travel_time_s == pytest.approx(100e3 / speed, rel=1e-12)
        return
    assert route.travel_time_s == pytest.approx(t_open + 60e3 / speed, rel=1e-12)
    at = int(np.flatnonzero(np.isclose(route.xy[:, 0], 40e3))[0])
    assert route.eta_s[at] == pytest.approx(40e3 / speed, rel=1e-12)       # early there
    assert route.eta_s[at + 1] == pytest.approx(t_open + 2e3 / speed, rel=1e-12)


def test_later_slabs_only_where_missing_data_changes_in_time(monkeypatch):
    x, y, t = np.arange(4.0), np.arange(3.0), np.arange(40) * 3600.0
    hs = np.ones((t.size, y.size, x.size))
    hs[:, 0, 0] = np.nan                                 # a land cell of the model: static
    sea = Sea(ConstantSpeed(10.0),
              waves=WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs), t=t))
    assert graph._later_slabs(sea, 0.0).size == 0
    hs[:3, 1, 1] = np.nan                                # over the hard limit until 3 h
    sea = Sea(ConstantSpeed(10.0),
              waves=WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs), t=t))
    monkeypatch.setattr(graph, 'MAX_LATER_SLABS', 100)
    np.testing.assert_array_equal(graph._later_slabs(sea, 5400.0), t[2:])
    monkeypatch.setattr(graph, 'MAX_LATER_SLABS', 5)
    np.testing.assert_array_equal(graph._later_slabs(sea, 0.0), t[[1, 11, 20, 29, 39]])
    assert graph._later_slabs(Sea(ConstantSpeed(10.0)), 0.0).size == 0      # no waves
    assert graph._later_slabs(sea, t[-1]).size == 0                         # none after


def test_cancel_is_polled_inside_the_kernel_and_between_phases():
    calls = []

    def cancel():
        calls.append(1)
        return len(calls) >= 3

    g = graph.build(rp.uniform_medium(1.0), (0.0, 0.0), (50.0, 0.0), spacing_m=1.0)
    with pytest.raises(graph.SearchCancelled):
        graph.shortest(g, cancel, budget=10)
    assert len(calls) == 3
    with pytest.raises(graph.SearchCancelled):
        graph.search(rp.uniform_medium(1.0), (0.0, 0.0), (50.0, 0.0), cancel=lambda: True)


# --- uniform seas: the lattice's angular discretisation ---------------------------------

@pytest.mark.parametrize('neighbours, length', [
    (8, 28.0 + 12.0 * math.sqrt(2.0)),       # (1,0) x 28 + (1,1) x 12
    (16, 16.0 + 12.0 * math.sqrt(5.0)),      # (1,0) x 16 + (2,1) x 12
    (32, 4.0 + 12.0 * math.sqrt(10.0)),      # (1,0) x 4 + (3,1) x 12
])
def test_uniform_sea_lattice_time_is_the_fan_decomposition(neighbours, length):
    # Start and goal on nodes: the least lattice path decomposes (40, 12) on the two fan
    # directions around it (a unimodular pair), so its time is exact, within the bound.
    speed = 2.0
    t = _lattice_time(rp.uniform_medium(speed), (0.0, 0.0), (40.0, 12.0), (-8, 48, -8, 20),
                      neighbours)
    assert t == pytest.approx(length / speed, rel=1e-12)
    direct = math.hypot(40.0, 12.0) / speed
    assert direct <= t <= direct / math.cos(0.5 * graph.largest_gap_rad(neighbours))


def test_uniform_sea_search_is_exact_along_a_fan_direction_and_with_the_direct_edge():
    t16 = _lattice_time(rp.uniform_medium(1.0), (0.0, 0.0), (40.0, 20.0), (-8, 48, -8, 28), 16)
    assert t16 == pytest.approx(math.hypot(40.0, 20.0), rel=1e-12)
    t8 = _lattice_time(rp.uniform_medium(1.0), (0.0, 0.0), (40.0, 20.0), (-8, 48, -8, 28), 8)
    assert t8 == pytest.approx(20.0 + 20.0 * math.sqrt(2.0), rel=1e-12)
    # Off the lattice, the direct segment is in the graph: the exact d/V.
    route = graph.search(rp.uniform_medium(3.0), (0.3, 0.1), (37.7, 14.2))
    assert route.feasible
    assert route.travel_time_s == pytest.approx(math.hypot(37.4, 14.1) / 3.0, rel=1e-12)
    np.testing.assert_array_equal(route.xy[[0, -1]], [[0.3, 0.1], [37.7, 14.2]])
    assert route.eta_s[0] == 0.0


def test_default_spacing_box_and_node_budget():
    route = graph.search(rp.uniform_medium(1.0), (0.0, 0.0), (6000.0, 0.0))
    assert route.spacing_m == pytest.approx(100.0)           # chord / 60
    # Box: chord +- max(0.25 chord, 4 h) = 1500 m: (9000 / 100 + 1) x (3000 / 100 + 1).
    assert route.n_nodes == 91 * 31 + 2
    small = graph.search(rp.uniform_medium(1.0), (0.0, 0.0), (6000.0, 0.0), max_nodes=500)
    assert small.n_nodes - 2 <= 500 and small.spacing_m > 100.0
    assert small.n_nodes - 2 > 400                            # enlarged, but not by far


# --- land: an island, a wall, a pocket --------------------------------------------------

def _check_route(sea, route, step=100.0):
    assert route.feasible
    assert np.all(_route_navigable(sea, route.xy, step))
    assert np.all(np.diff(route.eta_s) >= 0.0)
    np.testing.assert_allclose(route.eta_s[-1], route.travel_time_s)


def test_island_on_the_chord_is_rounded_at_the_tangent_path_length():
    radius, centre = 15e3, 50e3
    sea = _land_sea(lambda x, y: np.hypot(x - centre, y) < radius)
    route = graph.search(sea, (0.0, 0.0), (100e3, 0.0))
    _check_route(sea, route)
    # Shortest way round a disc from two points at distance D from its centre.
    dist = centre
    shortest = 2.0 * math.sqrt(dist ** 2 - radius ** 2) + radius * (
        math.pi - 2.0 * math.acos(radius / dist))
    speed = sea.ship.calm_speed_ms
    gap = 0.5 * graph.largest_gap_rad(16)
    assert shortest / speed * 0.995 <= route.travel_time_s <= shortest / speed / math.cos(gap)
    assert np.max(np.abs(route.xy[:, 1])) > 0.95 * radius


def test_wall_with_one_open_end_is_passed_round_its_end():
    top = 10e3
    sea = _land_sea(lambda x, y: (np.abs(x - 50e3) < 1e3) & (y < top))
    route = graph.search(sea, (0.0, 0.0), (100e3, 0.0))
    _check_route(sea, route)
    assert np.max(route.xy[:, 1]) >= top              # at the open end (cells: y < top)
    corner = math.hypot(49e3, top)
    shortest = 2.0 * corner + 2e3
    speed = sea.ship.calm_speed_ms
    gap = 0.5 * graph.largest_gap_rad(16)
    assert shortest / speed * 0.995 <= route.travel_time_s <= shortest / speed / math.cos(gap)


def test_pocket_open_to_the_west_routes_back_past_the_start():
    def pocket(x, y):
        east = (x > 5e3) & (x < 7e3) & (np.abs(y) < 10e3)
        sides = (x > -10e3) & (x < 7e3) & (np.abs(y) > 8e3) & (np.abs(y) < 10e3)
        return east | sides

    sea = _land_sea(pocket)
    route = graph.search(sea, (0.0, 0.0), (60e3, 0.0))
    _check_route(sea, route)
    assert np.min(route.xy[:, 0]) < -10e3                 # out of the pocket's mouth first
    assert np.any(np.diff(route.xy[:, 0]) < 0.0)          # not monotone along the chord
    pulled = graph.pull_string(sea, route.xy)
    assert np.all(_route_navigable(sea, pulled, 100.0))
    assert len(pulled) < len(route.xy)
    assert np.min(pulled[:, 0]) < -10e3


def test_goal_walled_in_is_unreachable():
    sea = _land_sea(lambda x, y: np.abs(np.hypot(x - 60e3, y) - 5e3) < 1e3)
    route = graph.search(sea, (0.0, 0.0), (60e3, 0.0))
    assert not route.feasible and route.travel_time_s == math.inf
    np.testing.assert_array_equal(route.xy, [[0.0, 0.0], [60e3, 0.0]])
    assert 'unreachable' in route.message


# --- heading dependence and time ---------------------------------------------------------

def _tacking(x, y, heading):
    """Speed 0.5 within 30 degrees of +x, 1 elsewhere: upwind sailing, tacks pay."""
    return np.where(np.abs(np.angle(np.exp(1j * heading))) < math.radians(30.0), 0.5, 1.0)


@pytest.mark.parametrize('neighbours, per_x', [(16, math.sqrt(2.0)),
                                               (32, math.sqrt(13.0) / 3.0)])
def test_case_1_prices_the_chord_bearing_case_2_tacks(neighbours, per_x):
    sea = rp.HeadingSpeedMedium(_tacking)
    kwargs = {'spacing_m': 1.0, 'box': (-6.0, 66.0, -10.0, 10.0), 'neighbours': neighbours}
    one = graph.search(sea, (0.0, 0.0), (60.0, 0.0), case=1, **kwargs)
    two = graph.search(sea, (0.0, 0.0), (60.0, 0.0), case=2, **kwargs)
    # Case 1: every edge at the chord's speed 0.5, so the straight line: 2 d.
    assert one.travel_time_s == pytest.approx(120.0, rel=1e-12)
    np.testing.assert_allclose(one.xy[:, 1], 0.0, atol=1e-12)
    # Case 2: the best fan directions outside the slow cone, alternately up and down.
    assert two.travel_time_s == pytest.approx(60.0 * per_x, rel=1e-12)
    assert np.max(np.abs(two.xy[:, 1])) > 0.0


class _Blockade:
    """Speed 10 m/s; a no-go disc (infeasible) that exists only before ``until_s``."""

    def __init__(self, centre, radius, until_s, dependent=True):
        self.centre, self.radius, self.until_s = centre, radius, until_s
        self.time_dependent = dependent

    def navigable(self, x, y, t=0.0):
        return np.ones(np.broadcast_shapes(np.shape(x), np.shape(y), np.shape(t)), dtype=bool)

    def made_good(self, x, y, track, t=0.0):
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        ok = ~((np.hypot(x - self.centre[0], y - self.centre[1]) < self.radius)
               & (t < self.until_s))
        ground = np.where(ok, 10.0, 0.0)
        return SpeedMadeGood(ground_speed=ground, heading=track.copy(), water_speed=ground,
                             feasible=ok)


def test_an_obstacle_gone_before_the_ship_arrives_is_sailed_through():
    box = (-20e3, 120e3, -30e3, 30e3)
    kwargs = {'spacing_m': 2e3, 'box': box}
    # The ship reaches the disc (40..60 km) at 4000 s; the disc is gone at 2000 s.
    gone = _Blockade((50e3, 0.0), 10e3, 2000.0)
    route = graph.search(gone, (0.0, 0.0), (100e3, 0.0), **kwargs)
    assert route.travel_time_s == pytest.approx(10000.0, rel=1e-12)
    # The lattice alone finds it too (nodes on the chord, priced at the time they are left).
    lattice_only = _without_direct(graph.build(gone, (0.0, 0.0), (100e3, 0.0), **kwargs))
    arrival, _ = graph.shortest(lattice_only)
    assert arrival[lattice_only.target] == pytest.approx(10000.0, rel=1e-12)
    # Judged at the departure (a static sea) or permanent, the disc must be rounded.
    stays = graph.search(_Blockade((50e3, 0.0), 10e3, np.inf), (0.0, 0.0), (100e3, 0.0),
                         **kwargs)
    static = graph.search(_Blockade((50e3, 0.0), 10e3, 2000.0, dependent=False), (0.0, 0.0),
                          (100e3, 0.0), **kwargs)
    around = 2.0 * math.sqrt(50e3 ** 2 - 10e3 ** 2) + 10e3 * (math.pi - 2 * math.acos(0.2))
    for r in (stays, static):
        assert around / 10.0 * 0.99 <= r.travel_time_s <= around / 10.0 * 1.03
        assert np.max(np.abs(r.xy[:, 1])) > 9e3
    assert stays.travel_time_s == pytest.approx(static.travel_time_s, rel=1e-12)


def test_time_samples_follow_the_forecast_slabs_and_the_horizon():
    class _Field:
        t = np.array([0.0, 3600.0, 7200.0, 10800.0, 14400.0])

    class _Forecast:
        waves = _Field()
        currents = None

    times, asked = graph._sample_times(_Forecast(), 1000.0, 9000.0, budget=100)
    np.testing.assert_array_equal(times, [1000.0, 3600.0, 7200.0, 10000.0])
    np.testing.assert_array_equal(asked, times)
    times, asked = graph._sample_times(_Forecast(), 1000.0, 20000.0, budget=100)
    np.testing.assert_array_equal(times, [1000.0, 3600.0, 7200.0, 10800.0, 14400.0, 21000.0])
    assert asked[-1] == 14400.0                       # beyond the forecast the last slab holds
    times, _ = graph._sample_times(_Forecast(), 1000.0, 20000.0, budget=3)
    assert times.size == 3 and times[0] == 1000.0 and times[-1] == 21000.0


# --- input checks and the string pull ---------------------------------------------------

@pytest.mark.parametrize('kwargs, match', [
    ({'case': 3}, 'case must be 1 or 2'),
    ({'neighbours': 10}, 'neighbours must be one of'),
    ({'box': (0, -1, 0, 1)}, 'box must be'),
    ({'max_nodes': 2}, 'max_nodes must be'),
    ({'spacing_m': -1.0}, 'spacing_m must be > 0'),
    ({'horizon_s': 0.0}, 'horizon_s must be > 0'),
    ({'departure_time_s': np.nan}, 'departure_time_s must be finite'),
    ({'cancel': 3}, 'cancel must be callable'),
])
def test_bad_input_is_refused_by_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        graph.search(rp.uniform_medium(1.0), (0.0, 0.0), (10.0, 0.0), **kwargs)


def test_pull_string_straightens_open_water_and_keeps_a_corner():
    sea = rp.uniform_medium(1.0)
    zigzag = np.array([[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]], dtype=float)
    np.testing.assert_array_equal(graph.pull_string(sea, zigzag), [[0, 0], [4, 0]])
    top = 10e3
    land = _land_sea(lambda x, y: (np.abs(x - 50e3) < 1e3) & (y < top))
    route = graph.search(land, (0.0, 0.0), (100e3, 0.0))
    pulled = graph.pull_string(land, route.xy)
    assert 3 <= len(pulled) < len(route.xy)
    assert np.all(_route_navigable(land, pulled, 100.0))
    assert np.sum(np.hypot(*np.diff(pulled, axis=0).T)) <= np.sum(
        np.hypot(*np.diff(route.xy, axis=0).T))
    with pytest.raises(ValueError, match='xy must be'):
        graph.pull_string(sea, [[0.0, 0.0]])


@pytest.mark.parametrize('spacing', [300.0, 1700.0])
def test_raster_prefilter_keeps_exactly_the_edges_the_dense_check_keeps(monkeypatch, spacing):
    rng = np.random.default_rng(7)
    blobs = rng.uniform((-20e3, -15e3), (80e3, 15e3), (25, 2))
    sizes = rng.uniform(300.0, 3000.0, 25)

    def land(x, y):
        out = rng.random(np.shape(x)) < 0.003          # single cells, one resolution wide
        for (cx, cy), r in zip(blobs, sizes):
            out |= np.hypot(x - cx, y - cy) < r
        return out

    sea = _land_sea(land, cell=500.0)
    kwargs = {'spacing_m': spacing, 'box': (-20e3, 80e3, -15e3, 15e3), 'max_nodes': 20000}

    def edges():
        g = graph.build(sea, (-19e3, 0.0), (79e3, 0.0), **kwargs)
        tails = np.repeat(np.arange(g.indptr.size - 1), np.diff(g.indptr))
        return g, {(int(a), int(b)) for a, b in zip(tails, g.heads)}

    fast_graph, fast = edges()
    monkeypatch.setattr(graph, 'RASTER_PREFILTER', False)
    _, dense = edges()
    assert fast == dense
    # A kept edge may cut a land cell's corner only over less than one dense step: sampled
    # every 5 m, its longest run of land is shorter than DENSE_FRACTION x the 500 m cell.
    lat = fast_graph.lattice.n
    tails = np.repeat(np.arange(fast_graph.indptr.size - 1), np.diff(fast_graph.indptr))
    inner = (tails < lat) & (fast_graph.heads < lat)
    a, b = fast_graph.node_xy[tails[inner]], fast_graph.node_xy[fast_graph.heads[inner]]
    length = np.hypot(*(b - a).T)
    frac = np.linspace(0.0, 1.0, 1 + int(length.max() / 5.0))
    px = a[:, :1] + frac * (b - a)[:, :1]
    py = a[:, 1:] + frac * (b - a)[:, 1:]
    dry = ~legs.navigable_points(sea, px, py)
    longest = 0.0
    for k in np.flatnonzero(dry.any(axis=1)):
        edges_ = np.diff(np.concatenate(([0], dry[k].astype(int), [0])))
        runs = np.flatnonzero(edges_ < 0) - np.flatnonzero(edges_ > 0)
        longest = max(longest, float(runs.max() + 1) * frac[1] * length[k])
    assert longest < graph.DENSE_FRACTION * 500.0
    assert len(fast) < 0.97 * fast_graph.lattice.n * 16         # the blobs removed edges


def test_start_on_land_is_said_so():
    sea = _land_sea(lambda x, y: np.hypot(x, y) < 2e3)
    route = graph.search(sea, (0.0, 0.0), (60e3, 0.0))
    assert not route.feasible and 'start' in route.message


def test_forecast_current_changing_in_time_is_priced_at_each_departure():
    # A current uniform in space, +2, -2, +1 m/s at 0, 1 h, 2 h (held after): the graph's
    # straight row leaves each node at its own time, its price interpolated between slabs.
    times = np.array([0.0, 3600.0, 7200.0])
    drift = np.array([2.0, -2.0, 1.0])
    x = np.linspace(-10e3, 70e3, 9)
    y = np.linspace(-20e3, 20e3, 5)
    u = np.broadcast_to(drift[:, None, None], (3, y.size, x.size))
    sea = Sea(ConstantSpeed(10.0), currents=CurrentField(x, y, u, np.zeros_like(u), t=times))
    box = (-6e3, 66e3, -10e3, 10e3)
    route = graph.search(sea, (0.0, 0.0), (60e3, 0.0), spacing_m=1e3, box=box)
    speed = sea.ship.calm_speed_ms
    psi = 1.0 / (speed + drift)
    t = 0.0
    for _ in range(60):
        t += 1e3 * np.interp(t, times, psi)
    assert route.travel_time_s == pytest.approx(t, rel=1e-12)
    np.testing.assert_allclose(route.xy[:, 1], 0.0, atol=1e-9)
    g = graph.build(sea, (0.0, 0.0), (60e3, 0.0), spacing_m=1e3, box=box)
    np.testing.assert_array_equal(g.times, times)       # horizon capped at the forecast's end
    assert g.time_dependent and route.message.endswith('3 time samples)')


def test_default_horizon_is_the_chord_at_the_slowest_speed():
    sea = _Blockade((50e3, 0.0), 10e3, 2000.0)
    g = graph.build(sea, (0.0, 0.0), (100e3, 0.0), spacing_m=5e3)
    np.testing.assert_allclose(g.times, np.linspace(0.0, graph.HORIZON_FACTOR * 1e4,
                                                    graph.DEFAULT_TIME_SAMPLES))
    g = graph.build(sea, (0.0, 0.0), (100e3, 0.0), spacing_m=5e3, horizon_s=600.0,
                    departure_time_s=100.0)
    assert g.times[0] == 100.0 and g.times[-1] == 700.0


def test_default_box_is_the_fields_box_within_a_chord_of_the_route():
    axis = np.arange(-400e3, 400e3 + 1.0, 5e3)
    calm = np.zeros((axis.size, axis.size))
    sea = Sea(ConstantSpeed(10.0), waves=WaveField(axis, axis, calm, calm + 1.0, calm))
    route = graph.search(sea, (0.0, 0.0), (100e3, 0.0))
    # Spacing max(chord / 60, half the 5 km grid); box [-100, 200] x [-100, 100] km.
    assert route.spacing_m == pytest.approx(2.5e3)
    assert route.n_nodes == 121 * 81 + 2
    assert route.travel_time_s == pytest.approx(100e3 / sea.ship.calm_speed_ms, rel=1e-12)
    # Fields beside the route (the route outside them): the chord box, nothing navigable.
    far = graph.search(sea, (600e3, 0.0), (700e3, 0.0))
    assert not far.feasible and 'start is not navigable' in far.message


def test_chart_lengths_are_sailed_at_the_chart_speed():
    # A chart scale k = 2 everywhere: a chart metre is half a true metre, so T = d / (k V).
    axis = np.linspace(-50e3, 150e3, 5)
    scale = ScalarField(axis, axis, np.full((5, 5), 2.0), name='k')
    plain = Sea(ConstantSpeed(10.0))
    scaled = Sea(ConstantSpeed(10.0), chart_scale=scale)
    box = (-10e3, 110e3, -20e3, 20e3)
    t_plain = _lattice_time(plain, (0.0, 0.0), (100e3, 0.0), box, 16, spacing=2e3)
    t_scaled = _lattice_time(scaled, (0.0, 0.0), (100e3, 0.0), box, 16, spacing=2e3)
    assert t_plain == pytest.approx(100e3 / plain.ship.calm_speed_ms, rel=1e-12)
    assert t_scaled == pytest.approx(0.5 * t_plain, rel=1e-12)


def test_edges_are_priced_by_the_trapezoid_rule_on_node_values():
    # V = y (SPEC §4 problem 2): from (0, 1) up to (0, 5) the least time is the vertical
    # line; on the lattice its edges cost h (1/y_a + 1/y_b) / 2 each.
    sea = rp.linear_speed_medium(1.0)
    h = 0.25
    t = _lattice_time(sea, (0.0, 1.0), (0.0, 5.0), (-1.0, 1.0, 0.5, 6.0), 16, spacing=h)
    y = np.arange(1.0, 5.0 + h / 2, h)
    assert t == pytest.approx(np.sum(h * 0.5 * (1.0 / y[:-1] + 1.0 / y[1:])), rel=1e-12)
    assert t > math.log(5.0)                       # the exact time: the integral of 1/y


def test_pull_string_with_a_tolerance_keeps_the_shape_in_open_water():
    sea = rp.uniform_medium(1.0)
    # A detour north (a storm the graph went round): open water, all navigable.
    xy = np.array([[0, 0], [1, 1], [2, 2], [3, 2.5], [4, 2.6], [5, 2.5], [6, 2], [7, 1],
                   [8, 0]], dtype=float)
    np.testing.assert_array_equal(graph.pull_string(sea, xy), [[0, 0], [8, 0]])
    kept = graph.pull_string(sea, xy, tolerance_m=0.2)
    assert 3 <= len(kept) < len(xy)
    np.testing.assert_array_equal(kept[[0, -1]], [[0, 0], [8, 0]])
    # Every original vertex within the tolerance of the simplified polyline.
    for p in xy:
        d = min(_point_segment(p, a, b) for a, b in zip(kept[:-1], kept[1:]))
        assert d <= 0.2 + 1e-12
    assert np.max(kept[:, 1]) >= 2.4
    with pytest.raises(ValueError, match='tolerance_m must be > 0'):
        graph.pull_string(sea, xy, tolerance_m=0.0)


def _point_segment(p, a, b):
    f = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.hypot(*(p - a - f * (b - a))))


def test_a_channel_narrower_than_the_lattice_is_found_on_a_finer_one():
    # A 10 km barrier across the sea at x = 45..55 km, one channel 1.2 km wide (y 0.2..1.4 km):
    # no lattice row of the default 1667 m spacing lies in it, the 833 m one has one.
    def barrier(x, y):
        return (np.abs(x - 50e3) < 5e3) & ~((y > 200.0) & (y < 1400.0))

    sea = _land_sea(barrier, cell=200.0)
    coarse = graph.search(sea, (0.0, 0.0), (100e3, 0.0), spacing_m=100e3 / 60)
    assert not coarse.feasible and 'not navigable' not in coarse.message
    route = graph.search(sea, (0.0, 0.0), (100e3, 0.0))
    _check_route(sea, route, step=20.0)
    assert route.spacing_m == pytest.approx(0.5 * coarse.spacing_m)
    assert 'refined' in route.message
    inside = np.abs(route.xy[:, 0] - 50e3) < 5e3
    assert np.all((route.xy[inside, 1] > 200.0) & (route.xy[inside, 1] < 1400.0))


def test_raster_prefilter_matches_the_dense_check_on_missing_data_and_field_edges(monkeypatch):
    # No-data cells (NaN hs: a corner with weight makes a point unnavigable) and the field's
    # own box as the lattice box: the raster must clear exactly what the dense check clears.
    rng = np.random.default_rng(3)
    x = np.arange(0.0, 60e3 + 1.0, 1e3)
    y = np.arange(-20e3, 20e3 + 1.0, 1e3)
    hs = np.ones((y.size, x.size))
    hs[rng.random(hs.shape) < 0.04] = np.nan
    hs[:, 0] = hs[:, -1] = 1.0
    waves = WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs))
    sea = Sea(ConstantSpeed(10.0), waves=waves)

    def edges():
        g = graph.build(sea, (1e3, 0.0), (59e3, 0.0), spacing_m=700.0)
        tails = np.repeat(np.arange(g.indptr.size - 1), np.diff(g.indptr))
        return {(int(a), int(b)) for a, b in zip(tails, g.heads)}

    fast = edges()
    monkeypatch.setattr(graph, 'RASTER_PREFILTER', False)
    assert fast == edges()
    assert len(fast) > 1000


def test_dilate_is_a_square_max_filter():
    from scipy import ndimage
    rng = np.random.default_rng(1)
    mask = rng.random((9, 13)) < 0.08
    for reach in (0, 1, 2):
        want = ndimage.binary_dilation(mask, np.ones((2 * reach + 1,) * 2, dtype=bool)) \
            if reach else mask
        np.testing.assert_array_equal(graph._dilate(mask, reach), want)


# --- mutation survivors (issue #11) ------------------------------------------------------

class _Disc:
    """An analytic sea: navigable outside a disc (closed while ``t < open_at_s``)."""

    def __init__(self, centre, radius, open_at_s=np.inf, resolution=None):
        self.centre, self.radius, self.open_at_s = centre, radius, open_at_s
        if resolution is not None:
            self.resolution_m = lambda: resolution

    def navigable(self, x, y, t=0.0):
        outside = np.hypot(np.asarray(x) - self.centre[0], np.asarray(y) - self.centre[1]) \
            >= self.radius
        return outside | (np.asarray(t) >= self.open_at_s)

    def made_good(self, x, y, track, t=0.0):
        return rp.uniform_medium(1.0).made_good(x, y, track, t)


#: Around a disc on the chord: the cut 0 -> 3 crosses it, 0 -> 2 and 2 -> 3 do not.
_AROUND = np.array([[0.0, 0.0], [0.4, 0.4], [0.8, 0.4], [1.2, 0.0]])


def test_largest_offset_is_the_distance_to_the_segment_clipped_at_its_ends():
    """Per end vertex j: the largest distance of the skipped vertices from segment i -> j."""
    xy = np.array([[10.0, 5.0], [9.8, 5.1], [10.3, 5.25], [10.9, 4.9], [10.6, 5.0]])
    js = np.array([2, 3, 4])
    got = graph._largest_offset(xy, 0, js)
    want = [max(_point_segment(xy[k], xy[0], xy[j]) for k in range(1, j)) for j in js]
    assert got.shape == (3,)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    # Vertex 1 lies behind the start (distance to it), vertex 3 beyond the end of 0 -> 4.
    assert want[0] == pytest.approx(math.hypot(0.2, 0.1), rel=1e-12)
    assert want[2] == pytest.approx(math.hypot(0.3, 0.1), rel=1e-12)


def test_pull_string_samples_at_a_quarter_of_the_shortest_leg_without_a_resolution():
    """Samples 0.1 apart (a quarter of the 0.4 leg) see the disc a 1.0 or 0.15 spacing misses."""
    sea = _Disc((0.2, 0.0), 0.03)
    np.testing.assert_array_equal(graph.pull_string(sea, _AROUND), _AROUND[[0, 2, 3]])
    np.testing.assert_array_equal(graph.pull_string(sea, _AROUND, tolerance_m=10.0),
                                  _AROUND[[0, 2, 3]])
    # A coarser step asked for (samples at 0, 0.6, 1.2) misses the disc: the cut is kept.
    np.testing.assert_array_equal(graph.pull_string(sea, _AROUND, step_m=1.0), _AROUND[[0, 3]])
    with pytest.raises(ValueError, match='step_m must be > 0'):
        graph.pull_string(sea, _AROUND, step_m=0.0)
    # Judged at t (default 0): a disc gone at t = 0.5 is no obstacle at t = 1.
    later = _Disc((0.2, 0.0), 0.03, open_at_s=0.5)
    np.testing.assert_array_equal(graph.pull_string(later, _AROUND), _AROUND[[0, 2, 3]])
    np.testing.assert_array_equal(graph.pull_string(later, _AROUND, t=1.0), _AROUND[[0, 3]])


def test_pull_string_samples_at_the_dense_fraction_of_the_resolution():
    """Resolution 0.4: samples DENSE_FRACTION·0.4 = 0.05 apart, not the legs' 0.1."""
    sea = _Disc((0.35, 0.0), 0.02, resolution=0.4)
    np.testing.assert_array_equal(graph.pull_string(sea, _AROUND), _AROUND[[0, 2, 3]])
    coarse = _Disc((0.35, 0.0), 0.02)                      # no resolution: 0.1 apart
    np.testing.assert_array_equal(graph.pull_string(coarse, _AROUND), _AROUND[[0, 3]])


def test_pull_string_small_routes_chunks_and_input():
    """Two points stay; three in open water become two; 30 (two chunks) too; floats out."""
    sea = rp.uniform_medium(1.0)
    np.testing.assert_array_equal(graph.pull_string(sea, [[0.0, 0.0], [1.0, 2.0]]),
                                  [[0.0, 0.0], [1.0, 2.0]])
    out = graph.pull_string(sea, [[0, 0], [1, 1], [2, 0]])
    np.testing.assert_array_equal(out, [[0.0, 0.0], [2.0, 0.0]])
    assert out.dtype == np.float64
    long = np.column_stack((np.arange(30.0), 0.3 * (np.arange(30) % 2)))
    np.testing.assert_array_equal(graph.pull_string(sea, long), long[[0, -1]])
    # A repeated vertex (a zero leg) and a route of one point twice.
    np.testing.assert_array_equal(graph.pull_string(sea, [[0, 0], [0, 0], [1, 1]]),
                                  [[0.0, 0.0], [1.0, 1.0]])
    np.testing.assert_array_equal(graph.pull_string(sea, [[1, 1], [1, 1]]), [[1.0, 1.0]] * 2)
    with pytest.raises(ValueError, match='xy must be'):
        graph.pull_string(sea, np.zeros((3, 3)))


def test_fields_box_is_the_bounds_within_a_chord_of_the_route_ends():
    """Start (30, −20) km, goal (130, −20) km, a chord of 100 km: each side a chord out."""
    class _Bounded:
        def bounds(self):
            return (-400e3, 400e3, -400e3, 400e3)

    frame = trk.RouteFrame((30e3, -20e3), (130e3, -20e3))
    assert graph._fields_box(_Bounded(), frame) == pytest.approx(
        (-70e3, 230e3, -120e3, 80e3), rel=1e-12)


class _SlowingSea:
    """``V = (1 + 2e-6·x − 3e-6·y)·(1 + 0.2·sin φ)/(1 + t/2e4)`` m/s: place, heading, time."""

    @staticmethod
    def speed(x, y, track, t):
        return (1.0 + 2e-6 * x - 3e-6 * y) * (1.0 + 0.2 * np.sin(track)) / (1.0 + t / 2e4)

    def made_good(self, x, y, track, t=0.0):
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        v = self.speed(x, y, track, t)
        return SpeedMadeGood(ground_speed=v, heading=track.copy(), water_speed=v,
                             feasible=v > 0.0)


def test_marched_cost_prices_each_piece_when_the_ship_reaches_it():
    """
    The direct edge in a changing sea: pieces ≤ h, ψ at both piece ends at the reach time.

    ψ at the samples interpolated linearly in time (SPEC §3.1), the march
    written out here; Case 1 asks the chord bearing, which the direct edge has.
    """
    sea = _SlowingSea()
    a, b = np.array([1e3, 2e3]), np.array([31e3, 12e3])
    frame = trk.RouteFrame(a, b)
    times = np.array([100.0, 3700.0, 7300.0, 10900.0, 14500.0])
    length = math.hypot(*(b - a))
    pieces = math.ceil(length / 2.3e3)
    assert pieces == 14
    frac = np.arange(pieces + 1) / pieces
    px, py = a[0] + frac * (b[0] - a[0]), a[1] + frac * (b[1] - a[1])
    yaw = math.atan2(b[1] - a[1], b[0] - a[0])
    psi = 1.0 / sea.speed(px[None], py[None], yaw, times[:, None])
    t = times[0]
    for j in range(pieces):
        t += 0.5 * length / pieces * (np.interp(t, times, psi[:, j])
                                      + np.interp(t, times, psi[:, j + 1]))
    for case in (1, 2):
        got = graph._marched_cost(sea, case, frame, a, b, 2.3e3, times, times)
        assert got == pytest.approx(t - times[0], rel=1e-12)
    assert t - times[0] > 1.01 * length * psi[0].mean()       # the sea slows: time matters
    # Shorter than a spacing: one piece (the trapezoid of the two ends at departure).
    short = graph._marched_cost(sea, 2, frame, a, a + (b - a) / 20.0, 2.3e3, times, times)
    ends = 1.0 / sea.speed(np.array([a[0], a[0] + 1.5e3]), np.array([a[1], a[1] + 500.0]),
                           yaw, times[0])
    assert short == pytest.approx(0.5 * length / 20.0 * ends.sum(), rel=1e-12)
    # A piece in closed water at the time it is reached: the edge is not sailable.
    shut = _Blockade((16e3, 7e3), 1e3, np.inf)
    assert graph._marched_cost(shut, 2, frame, a, b, 2.3e3, times, times) == math.inf


def test_time_samples_of_two_slabs_a_small_budget_and_an_early_departure():
    """Two slab times are slabs; a budget of 2 (or less) keeps the ends; asked clipped up."""
    class _Field:
        t = np.array([0.0, 3600.0])

    class _Forecast:
        waves = _Field()
        currents = None

    times, asked = graph._sample_times(_Forecast(), 1000.0, 9000.0, budget=100)
    np.testing.assert_array_equal(times, [1000.0, 3600.0, 10000.0])
    np.testing.assert_array_equal(asked, [1000.0, 3600.0, 3600.0])
    for budget in (2, 1):
        times, _ = graph._sample_times(_Forecast(), 1000.0, 9000.0, budget=budget)
        np.testing.assert_array_equal(times, [1000.0, 10000.0])
    times, asked = graph._sample_times(_Forecast(), -1000.0, 3000.0, budget=100)
    np.testing.assert_array_equal(times, [-1000.0, 0.0, 2000.0])
    np.testing.assert_array_equal(asked, [0.0, 0.0, 2000.0])   # before the forecast: its first


def test_dilate_on_masks_of_two_rows_and_columns():
    """Axes of 2 cells grow too (the reach is cut at n − 1), against scipy."""
    from scipy import ndimage
    for shape, where in (((2, 5), (0, 2)), ((5, 2), (3, 1)), ((2, 2), (1, 0))):
        mask = np.zeros(shape, dtype=bool)
        mask[where] = True
        for reach in (1, 2, 3):
            want = ndimage.binary_dilation(mask, np.ones((2 * reach + 1,) * 2, dtype=bool))
            np.testing.assert_array_equal(graph._dilate(mask, reach), want)


def test_refinement_stops_when_the_node_budget_allows_no_finer_lattice():
    """
    The channel of the refinement test in a sea with a wave field (bounds): at 10 000 nodes.

    The fields' box (180 x 140 km) holds 9265 nodes at the default 1667 m but
    no lattice 5 % finer: the unreachable route is returned, not refined (the
    check uses the fields' box and the budget given, as the build does).
    """
    def barrier(x, y):
        return (np.abs(x - 50e3) < 5e3) & ~((y > 200.0) & (y < 1400.0))

    land = _land_sea(barrier, cell=200.0).land
    axis_x, axis_y = np.arange(-40e3, 140e3 + 1.0, 5e3), np.arange(-70e3, 70e3 + 1.0, 5e3)
    calm = np.zeros((axis_y.size, axis_x.size))
    sea = Sea(ConstantSpeed(10.0), waves=WaveField(axis_x, axis_y, calm, calm + 1.0, calm),
              land=land)
    route = graph.search(sea, (0.0, 0.0), (100e3, 0.0), max_nodes=10000)
    assert not route.feasible and 'refined' not in route.message
    assert route.spacing_m == pytest.approx(100e3 / 60)
    assert route.n_nodes == 109 * 85 + 2


def test_route_reports_the_graph_it_was_found_on():
    """``n_nodes``, ``n_edges``, the message, the phase timings and ETAs from the departure."""
    sea = rp.uniform_medium(3.0)
    kwargs = {'spacing_m': 2.0, 'box': (-4.0, 42.0, -4.0, 18.0)}
    g = graph.build(sea, (0.3, 0.1), (37.7, 14.2), **kwargs)
    route = graph.search(sea, (0.3, 0.1), (37.7, 14.2), departure_time_s=100.0, **kwargs)
    assert route.feasible is True
    assert (route.n_nodes, route.n_edges) == (g.node_xy.shape[0], g.heads.size)
    lat = g.lattice
    assert route.message == (f'least-time graph route ({lat.nx} x {lat.ny} lattice at '
                             f'{lat.spacing_m:.6g} m, {g.heads.size} edges)')
    assert route.eta_s[0] == 0.0
    assert route.travel_time_s == pytest.approx(math.hypot(37.4, 14.1) / 3.0, rel=1e-12)
    assert set(route.timings_ms) == {'lattice', 'navigability', 'pricing', 'assembly',
                                     'kernel'}
    assert all(isinstance(v, float) and 0.0 <= v < math.inf for v in route.timings_ms.values())


def test_unreachable_route_names_the_ends_on_land():
    """Both ends on land: no route, ``eta_s`` [0, inf], and both named in the message."""
    sea = _land_sea(lambda x, y: (np.hypot(x, y - 20e3) < 2e3)
                    | (np.hypot(x - 60e3, y - 20e3) < 2e3))
    kwargs = {'spacing_m': 4e3, 'box': (-10e3, 70e3, 0.0, 40e3)}
    g = graph.build(sea, (0.0, 20e3), (60e3, 20e3), **kwargs)
    route = graph.search(sea, (0.0, 20e3), (60e3, 20e3), **kwargs)
    assert route.feasible is False and route.travel_time_s == math.inf
    np.testing.assert_array_equal(route.eta_s, [0.0, np.inf])
    assert (route.n_nodes, route.n_edges) == (g.node_xy.shape[0], g.heads.size)
    lat = g.lattice
    assert route.message == (f'goal unreachable on the graph ({lat.nx} x {lat.ny} lattice at '
                             f'{lat.spacing_m:.6g} m, {g.heads.size} edges); the start is '
                             f'not navigable; the goal is not navigable')
    assert set(route.timings_ms) == {'lattice', 'navigability', 'pricing', 'assembly',
                                     'kernel'}


def _three_slab_current():
    """Return a 10 kn ship in a uniform east current of 2, -2, 1 m/s at 0, 1 and 2 h."""
    times = np.array([0.0, 3600.0, 7200.0])
    x = np.linspace(-10e3, 70e3, 9)
    y = np.linspace(-20e3, 20e3, 5)
    u = np.broadcast_to(np.array([2.0, -2.0, 1.0])[:, None, None], (3, y.size, x.size))
    return Sea(ConstantSpeed(10.0), currents=CurrentField(x, y, u, np.zeros_like(u), t=times))


def test_time_dependent_route_message_and_the_forecast_ending_before_departure():
    """'… lattice …, N time samples)'; a departure after the forecast's end is noted."""
    sea = _three_slab_current()
    kwargs = {'spacing_m': 4e3, 'box': (-6e3, 66e3, -10e3, 10e3)}
    g = graph.build(sea, (0.0, 0.0), (60e3, 0.0), **kwargs)
    route = graph.search(sea, (0.0, 0.0), (60e3, 0.0), **kwargs)
    lat = g.lattice
    assert route.message == (f'least-time graph route ({lat.nx} x {lat.ny} lattice at '
                             f'{lat.spacing_m:.6g} m, {g.heads.size} edges, 3 time samples)')
    late = graph.search(sea, (0.0, 0.0), (60e3, 0.0), departure_time_s=8000.0, **kwargs)
    assert late.message.endswith(' edges); forecast ends before the departure: its last '
                                 'slab holds')
    speed = sea.ship.calm_speed_ms + 1.0                  # the last slab's +1 m/s holds
    assert late.travel_time_s == pytest.approx(60e3 / speed, rel=1e-12)


def test_a_search_polls_cancel_inside_the_kernel():
    """The three phase checks pass, the fourth call (after 4096 pops) cancels the search."""
    calls = []

    def cancel():
        calls.append(1)
        return len(calls) >= 4

    with pytest.raises(graph.SearchCancelled, match='^search cancelled$'):
        graph.search(rp.uniform_medium(1.0), (0.0, 0.0), (99.0, 59.0), spacing_m=1.0,
                     box=(0.0, 99.0, 0.0, 59.0), cancel=cancel)
    assert len(calls) == 4


def test_shortest_leaves_unreached_nodes_without_a_parent_from_any_source():
    """``parent`` −1 where no path was found; the source need not be node 0."""
    g = _small_graph(4, [(0, 1), (1, 3)], [[2.0, 3.0]], [0.0])
    arrival, parent = graph.shortest(g)
    np.testing.assert_array_equal(parent, [-1, 0, -1, 1])
    np.testing.assert_array_equal(arrival, [0.0, 2.0, np.inf, 5.0])
    back = dataclasses.replace(_small_graph(4, [(3, 2), (2, 0)], [[1.5, 2.5]], [7.0]),
                               source=3, target=0)
    arrival, parent = graph.shortest(back)
    np.testing.assert_array_equal(parent, [2, -1, 3, -1])
    np.testing.assert_array_equal(arrival, [11.0, np.inf, 8.5, 7.0])


def test_polyline_cost_is_the_trapezoid_rule_on_pieces_of_at_most_a_spacing():
    """Each segment cut into ceil(ℓ/h) pieces, ψ at the piece ends, all at the asked times."""
    sea = _SlowingSea()
    frame = trk.RouteFrame((0.0, 0.0), (50e3, 0.0))                # chord bearing 0
    ax, ay = np.array([1e3, 20e3, 5e3]), np.array([2e3, -3e3, 7e3])
    bx, by = np.array([9e3, 21e3, 5e3]), np.array([8e3, -2e3, 1e3])
    asked = np.array([0.0, 5000.0])
    for case in (1, 2):
        got = graph._polyline_cost(sea, case, frame, ax, ay, bx, by, 2.5e3, asked)
        assert got.shape == (2, 3)
        for k in range(3):
            length = math.hypot(bx[k] - ax[k], by[k] - ay[k])
            pieces = max(1, math.ceil(length / 2.5e3))
            f = np.arange(pieces + 1) / pieces
            yaw = math.atan2(by[k] - ay[k], bx[k] - ax[k]) if case == 2 else 0.0
            psi = 1.0 / sea.speed(ax[k] + f * (bx[k] - ax[k]), ay[k] + f * (by[k] - ay[k]),
                                  yaw, asked[:, None])
            want = length / pieces * (psi.sum(axis=1) - 0.5 * (psi[:, 0] + psi[:, -1]))
            np.testing.assert_allclose(got[:, k], want, rtol=1e-12)
    assert graph._polyline_cost(sea, 2, frame, [], [], [], [], 2.5e3, asked).shape == (2, 0)


def test_psi_is_one_over_the_chart_speed_where_feasible_and_positive():
    """ψ = 1/G; +inf where infeasible (whatever speed is reported), G = 0 or not finite."""
    class _Reported:
        def made_good(self, x, y, track, t=0.0):
            return SpeedMadeGood(ground_speed=np.array([2.0, 3.0, 0.0, np.inf]),
                                 heading=np.zeros(4), water_speed=np.ones(4),
                                 feasible=np.array([True, False, True, True]))

    psi = graph._psi(_Reported(), np.zeros(4), np.zeros(4), 0.0, 0.0)
    np.testing.assert_array_equal(psi, [0.5, np.inf, np.inf, np.inf])


def test_a_sea_without_a_time_dependent_flag_changes_when_it_has_two_slabs():
    """No ``time_dependent`` attribute: time-dependent when its fields have slab times."""
    class _Field:
        def __init__(self, t):
            self.t = np.asarray(t, dtype=float)

    class _Forecast:
        def __init__(self, t):
            self.waves, self.currents = _Field(t), None

    assert graph._is_time_dependent(_Forecast([0.0, 3600.0]))
    assert not graph._is_time_dependent(_Forecast([0.0]))
    assert not graph._is_time_dependent(rp.uniform_medium(1.0))


def test_lattice_spacing_from_the_node_budget_margin_and_centring():
    """(W/h + 1)(H/h + 1) = max_nodes solved for h; the default margin; nodes centred."""
    frame = trk.RouteFrame((0.0, 0.0), (1900.0, 0.0))
    square = graph.make_lattice(frame, box=(0.0, 1900.0, 0.0, 1900.0), max_nodes=400)
    assert (square.nx, square.ny) == (20, 20)               # exactly 400: not enlarged
    assert square.spacing_m == pytest.approx(100.0, rel=1e-12)
    wide = graph.make_lattice(frame, box=(0.0, 1000.0, 0.0, 400.0), max_nodes=50)
    w, hgt, a = 1000.0, 400.0, 49.0
    want = ((w + hgt) + math.sqrt((w + hgt) ** 2 + 4.0 * a * w * hgt)) / (2.0 * a)
    assert wide.spacing_m == pytest.approx(want, rel=1e-12)
    assert wide.nx * wide.ny <= 50
    big = graph.make_lattice(frame, box=(0.0, 2e4, 0.0, 2e4))
    assert big.spacing_m == graph.make_lattice(frame, box=(0.0, 2e4, 0.0, 2e4),
                                               max_nodes=40000).spacing_m
    # Not a whole number of spacings: the nodes are centred in the box.
    lat = graph.make_lattice(frame, spacing_m=300.0, box=(0.0, 1000.0, 0.0, 500.0))
    assert (lat.nx, lat.ny, lat.x0, lat.y0) == (4, 2, 50.0, 100.0)
    # Default box: the chord's box grown by max(chord / 4, 4 h) on every side.
    off = trk.RouteFrame((10.0, 0.0), (110.0, 0.0))
    lat = graph.make_lattice(off, spacing_m=10.0)            # 4 h = 40 > 25
    assert (lat.nx, lat.ny) == (19, 9)
    assert (lat.x0, lat.y0) == pytest.approx((-30.0, -40.0), abs=1e-9)


@pytest.mark.parametrize('box', [('a', 'b', 'c', 'd'), (0.0, 1.0, 2.0), (0.0, 0.0, 0.0, 1.0),
                                 (0.0, 1.0, 1.0, 1.0)])
def test_box_refusals(box):
    """Not four numbers, three of them, or an empty extent: refused by name."""
    with pytest.raises(ValueError, match=r'box must be \(xmin, xmax, ymin, ymax\) in m'):
        graph.search(rp.uniform_medium(1.0), (0.0, 0.0), (10.0, 0.0), box=box)


def test_slab_times_and_time_range_of_fields_and_of_a_sea_that_says():
    """One-slab fields add no slab time; a medium's own ``time_range`` is used when it has one."""
    class _Field:
        def __init__(self, t):
            self.t = np.asarray(t, dtype=float)

    class _Forecast:
        def __init__(self, waves, currents):
            self.waves, self.currents = _Field(waves), _Field(currents)

    sea = _Forecast([500.0], [0.0, 3600.0])
    np.testing.assert_array_equal(graph._slab_times(sea), [0.0, 3600.0])
    assert graph._time_range(sea) == (0.0, 3600.0)

    class _Says:
        def time_range(self):
            return (5.0, 50.0)

    assert graph._time_range(_Says()) == (5.0, 50.0)
    assert graph._time_range(rp.uniform_medium(1.0)) is None


def test_start_and_goal_connectors_reach_one_and_a_half_spacings():
    """Every navigable node within 1.5 h (ends included) is joined, along a navigable line."""
    kwargs = {'spacing_m': 2.0, 'box': (0.0, 8.0, 0.0, 8.0)}
    g = graph.build(rp.uniform_medium(1.0), (3.0, 2.0), (7.0, 6.0), **kwargs)
    # Start (3, 2): 8 nodes within 3 m ((0, 2) and (6, 2) at exactly 3), and the direct edge.
    assert g.indptr[g.source + 1] - g.indptr[g.source] == 9
    # Goal (7, 6): (6, 6), (8, 6), (4, 6) at exactly 3, four at √5; and the direct edge.
    assert int(np.sum(g.heads == g.target)) == 8
    # h = 1: the connector from (1.5, 1) to (0, 1) crosses a disc of 0.1 m that samples
    # DENSE_FRACTION x h/2 apart see (9 per leg, or 0.25 m apart, would not).
    disc = _Disc((0.65, 1.0), 0.05)
    g = graph.build(disc, (1.5, 1.0), (3.5, 3.0), spacing_m=1.0, box=(0.0, 4.0, 0.0, 4.0))
    heads = g.heads[g.indptr[g.source]:g.indptr[g.source + 1]]
    assert len(heads) == 8                      # 8 nodes within 1.5, one blocked, direct
    np.testing.assert_array_equal(g.node_xy[heads[heads != g.target]].min(axis=0), [1.0, 0.0])


def test_navigability_is_judged_at_the_departure():
    """A disc closed until t = 0.5: at departure 1 the graph is the open sea's."""
    kwargs = {'spacing_m': 1.0, 'box': (0.0, 6.0, 0.0, 4.0), 'departure_time_s': 1.0}
    closed = graph.build(_Disc((3.0, 2.0), 1.2, open_at_s=0.5), (0.5, 2.0), (5.5, 2.0),
                         **kwargs)
    open_sea = graph.build(_Disc((3.0, 2.0), 0.0), (0.5, 2.0), (5.5, 2.0), **kwargs)
    np.testing.assert_array_equal(closed.indptr, open_sea.indptr)
    np.testing.assert_array_equal(closed.heads, open_sea.heads)
    shut = graph.build(_Disc((3.0, 2.0), 1.2, open_at_s=0.5), (0.5, 2.0), (5.5, 2.0),
                       **dict(kwargs, departure_time_s=0.0))
    assert shut.heads.size < open_sea.heads.size


def test_lattice_edges_of_a_king_graph():
    """3 x 3 nodes, 8 neighbours: 20 undirected lattice edges, both ways."""
    g = graph.build(rp.uniform_medium(1.0), (0.0, 0.0), (2.0, 2.0), spacing_m=1.0,
                    box=(0.0, 2.0, 0.0, 2.0), neighbours=8)
    tails = np.repeat(np.arange(g.indptr.size - 1), np.diff(g.indptr))
    inner = (tails < 9) & (g.heads < 9)
    pairs = {(int(a), int(b)) for a, b in zip(tails[inner], g.heads[inner])}
    want = {(a, b) for a in range(9) for b in range(9)
            if a != b and max(abs(a % 3 - b % 3), abs(a // 3 - b // 3)) == 1}
    assert pairs == want and len(want) == 40


def test_case_1_prices_the_chord_bearing_north_too():
    """The tacking sea with the chord to the north: Case 1 sails it at 1 m/s (not east's 0.5)."""
    sea = rp.HeadingSpeedMedium(_tacking)
    t = _lattice_time(sea, (0.0, 0.0), (0.0, 60.0), (-10.0, 10.0, -6.0, 66.0), 16, case=1)
    assert t == pytest.approx(60.0, rel=1e-12)                # the lattice alone, no direct edge


def test_time_dependent_connectors_and_horizon_from_a_later_departure():
    """Departing at 1000 s: the horizon ends at the forecast's end; connectors at departure."""
    sea = _three_slab_current()
    g = graph.build(sea, (500.0, 0.0), (60e3, 0.0), spacing_m=1e3,
                    box=(-6e3, 66e3, -10e3, 10e3), departure_time_s=1000.0)
    np.testing.assert_array_equal(g.times, [1000.0, 3600.0, 7200.0])
    edges = range(g.indptr[g.source], g.indptr[g.source + 1])
    to_next = [e for e in edges if tuple(g.node_xy[g.heads[e]]) == (1000.0, 0.0)]
    assert len(to_next) == 1
    drift = np.interp(1000.0, [0.0, 3600.0, 7200.0], [2.0, -2.0, 1.0])   # u at 1000 s
    assert g.delay[0, to_next[0]] == pytest.approx(500.0 / (sea.ship.calm_speed_ms + drift),
                                                   rel=1e-9)
    at_end = graph.build(sea, (500.0, 0.0), (60e3, 0.0), spacing_m=1e3,
                         box=(-6e3, 66e3, -10e3, 10e3), departure_time_s=7200.0)
    assert not at_end.time_dependent
    assert at_end.notes == ['forecast ends before the departure: its last slab holds']


def test_a_refined_route_names_the_spacings_tried():
    """The channel found on the second lattice: '; unreachable at spacing <first> m, refined'."""
    def barrier(x, y):
        return (np.abs(x - 50e3) < 5e3) & ~((y > 200.0) & (y < 1400.0))

    sea = _land_sea(barrier, cell=200.0)
    route = graph.search(sea, (0.0, 0.0), (100e3, 0.0))
    assert route.feasible
    assert route.message.endswith(f'; unreachable at spacing {100e3 / 60:.6g} m, refined')


def test_fifo_with_two_samples():
    """Two samples are made FIFO too: closed at 0, open at 10 with 2 s: leave at 10."""
    delay = graph._fifo(np.array([[np.inf, 7.0], [2.0, 1.0]]), np.array([0.0, 10.0]))
    np.testing.assert_array_equal(delay, [[12.0, 7.0], [2.0, 1.0]])


def test_two_time_samples_price_the_later_one_at_its_time():
    """Slabs at 0 and 1 h, departure 1000 s, horizon 2000 s: samples 1000 and 3000 s."""
    times = np.array([0.0, 3600.0])
    x = np.linspace(-10e3, 70e3, 9)
    y = np.linspace(-20e3, 20e3, 5)
    u = np.broadcast_to(np.array([2.0, -2.0])[:, None, None], (2, y.size, x.size))
    sea = Sea(ConstantSpeed(10.0), currents=CurrentField(x, y, u, np.zeros_like(u), t=times))
    g = graph.build(sea, (0.0, 0.0), (60e3, 0.0), spacing_m=1e3, box=(-6e3, 66e3, -10e3, 10e3),
                    departure_time_s=1000.0, horizon_s=2000.0)
    np.testing.assert_array_equal(g.times, [1000.0, 3000.0])
    tails = np.repeat(np.arange(g.indptr.size - 1), np.diff(g.indptr))
    east = np.flatnonzero((tails < g.lattice.n) & (g.heads == tails + 1))[0]
    drift = np.interp([1000.0, 3000.0], times, [2.0, -2.0])
    np.testing.assert_allclose(g.delay[:, east], 1e3 / (sea.ship.calm_speed_ms + drift),
                               rtol=1e-9)


def _changing_sea():
    """Hamilton's ship in waves that grow hour by hour over a current: the kernel's sea."""
    x, y = np.linspace(-20e3, 120e3, 15), np.linspace(-40e3, 40e3, 9)
    t = np.arange(6) * 3600.0
    gx, gy = np.meshgrid(x, y)
    hs = np.stack([1.0 + 0.5 * k + 2.0 * np.exp(-((gx - 50e3) ** 2 + gy ** 2) / 20e3 ** 2)
                   for k in range(t.size)])
    u = np.full_like(hs, 0.3)
    return Sea(ContinuousWaveModel(15.0, 0.3, 0.15),
               waves=WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs), t=t),
               currents=CurrentField(x, y, u, np.zeros_like(u), t=t))


def _graph_and_threads(monkeypatch, sea, threads):
    import threading
    names = set()
    psi = graph._psi

    def recorded(*args):
        names.add(threading.current_thread().name.split('_')[0].split('-')[0])
        return psi(*args)

    monkeypatch.setattr(graph, '_psi', recorded)
    monkeypatch.setenv(graph.PRICING_THREADS_ENV, str(threads))
    g = graph.build(sea, (0.0, 0.0), (100e3, 0.0), spacing_m=10e3, horizon_s=5 * 3600.0)
    monkeypatch.setattr(graph, '_psi', psi)
    return g, names


def test_time_samples_priced_in_threads_give_the_same_graph(monkeypatch):
    """
    Three pricing threads build the graph one thread builds, to the bit.

    The kernel's sea (made_good_concurrent) is priced in the pool's threads;
    the edges, heads and every delay at every sample are the same arrays.
    """
    sea = _changing_sea()
    one, names_one = _graph_and_threads(monkeypatch, sea, 1)
    three, names_three = _graph_and_threads(monkeypatch, _changing_sea(), 3)
    assert one.times.size == 6 and one.time_dependent
    assert names_one == {'MainThread'}
    assert 'ship' in names_three                   # ship_routing-pricing_0, ...
    for name in ('indptr', 'heads', 'delay', 'times', 'node_xy'):
        np.testing.assert_array_equal(getattr(one, name), getattr(three, name), err_msg=name)
    assert np.isfinite(one.delay).any() and np.ptp(one.delay[:, 0]) > 0.0   # it changes


def test_a_sea_that_cannot_be_asked_concurrently_is_priced_in_one_thread(monkeypatch):
    """A subclass with its own made_good, or a sea without the method: the caller's thread."""
    class Own(Sea):
        def made_good(self, x, y, track, t=0.0):
            return super().made_good(x, y, track, t)

    base = _changing_sea()
    own = Own(base.ship, waves=base.waves, currents=base.currents)
    assert not own.made_good_concurrent() and base.made_good_concurrent()
    g, names = _graph_and_threads(monkeypatch, own, 4)
    assert names == {'MainThread'} and g.time_dependent
    ref, _ = _graph_and_threads(monkeypatch, base, 4)
    np.testing.assert_array_equal(g.delay, ref.delay)


def test_pricing_threads_from_the_environment_or_the_cpus(monkeypatch):
    monkeypatch.delenv(graph.PRICING_THREADS_ENV, raising=False)
    cpus = len(os.sched_getaffinity(0))
    assert graph.pricing_threads() == max(1, min(graph.DEFAULT_PRICING_THREADS, cpus))
    for text, threads in (('1', 1), (' 3 ', 3), ('64', 64), ('', graph.pricing_threads())):
        monkeypatch.setenv(graph.PRICING_THREADS_ENV, text)
        assert graph.pricing_threads() == threads
    for text in ('0', '-2', '65', 'two', '1.5'):
        monkeypatch.setenv(graph.PRICING_THREADS_ENV, text)
        with pytest.raises(ValueError, match='SHIP_ROUTING_PRICING_THREADS must be an integer '
                                             f"from 1 to 64, got '{text}'"):
            graph.pricing_threads()


def test_the_made_good_kernel_releases_the_gil():
    """Without it the pricing threads would take turns (the same answers, no time saved)."""
    from ship_routing.sea import motion_kernel
    assert motion_kernel._made_good_kernel.targetoptions.get('nogil') is True

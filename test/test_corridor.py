# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The curved corridor frame and its stations on a polyline."""

import numpy as np
import pytest

from ship_routing.solve import track
from ship_routing.solve.corridor import corridor_stations, CurvedFrame

# A jagged route round a cape: up, over and down again (chart metres).
CAPE = np.array([[0.0, 0.0], [30e3, 10e3], [50e3, 40e3], [80e3, 45e3], [100e3, 10e3],
                 [130e3, 0.0]])


def _on_polyline(poly, xy):
    """Return the distance (m) of each point to the nearest polyline segment."""
    a, b = poly[:-1], poly[1:]
    d = b - a
    rel = xy[:, None, :] - a[None]
    u = np.clip(np.sum(rel * d, axis=-1) / np.sum(d * d, axis=-1), 0.0, 1.0)
    foot = a[None] + u[..., None] * d[None]
    return np.min(np.hypot(*np.moveaxis(xy[:, None, :] - foot, -1, 0)), axis=1)


def test_round_trip_on_a_curved_frame():
    frame = CurvedFrame(CAPE)
    assert not frame.straight and 0.0 < frame.half_width_m < np.inf
    rng = np.random.default_rng(1)
    s = rng.uniform(0.0, frame.length_m, 500)
    eta = rng.uniform(-0.95, 0.95, 500) * frame.half_width_m
    x, y = frame.to_chart(s, eta)
    s2, eta2 = frame.from_chart(x, y)
    assert np.max(np.abs(s2 - s)) < 1e-9 and np.max(np.abs(eta2 - eta)) < 1e-9
    # Also at the scale of metres.
    small = CurvedFrame(CAPE / 1e4)
    s = rng.uniform(0.0, small.length_m, 200)
    eta = rng.uniform(-0.9, 0.9, 200) * small.half_width_m
    s2, eta2 = small.from_chart(*small.to_chart(s, eta))
    assert np.max(np.abs(s2 - s)) < 1e-9 and np.max(np.abs(eta2 - eta)) < 1e-9


def test_curved_frame_geometry():
    frame = CurvedFrame(CAPE)
    # Ends are the polyline's; the normal is the tangent turned left, both unit.
    assert frame.point(0.0) == pytest.approx(CAPE[0], abs=1e-6)
    assert frame.point(frame.length_m) == pytest.approx(CAPE[-1], abs=1e-6)
    s = np.linspace(0.0, frame.length_m, 50)
    t, n = frame.tangent(s), frame.normal(s)
    assert np.hypot(*t.T) == pytest.approx(np.ones(50), abs=1e-12)
    assert np.sum(t * n, axis=1) == pytest.approx(np.zeros(50), abs=1e-12)
    assert np.all(t[:, 0] * n[:, 1] - t[:, 1] * n[:, 0] > 0.999)     # left: +90°
    # s is arc length: the length of the dense curve is S.
    dense = frame.point(np.linspace(0.0, frame.length_m, 20001))
    dense_length = np.sum(np.hypot(*np.diff(dense, axis=0).T))
    assert dense_length == pytest.approx(frame.length_m, rel=1e-6)
    # The bulge of the route is to the left of the chord eastward: +y.
    assert frame.point(0.5 * frame.length_m)[1] > 20e3


def test_a_hairpin_fits_its_corridor():
    # East, up 20 km, back west, up, east: square corners and legs 20 km apart.
    hair = np.array([[0.0, 0.0], [100e3, 0.0], [100e3, 20e3], [20e3, 20e3], [20e3, 40e3],
                     [120e3, 40e3]])
    frame = CurvedFrame(hair)
    assert frame.smoothing_m < 0.05 * 320e3             # the default had to shrink
    assert frame.half_width_m <= 10e3                   # legs 20 km apart: unique within
    s, eta = corridor_stations(frame, hair, spacing_m=5e3)
    xy = np.column_stack(frame.to_chart(s, eta))
    assert np.max(_on_polyline(hair, xy)) < 1e-6 and np.all(np.diff(s) > 0.0)
    s2, eta2 = frame.from_chart(xy[:, 0], xy[:, 1])
    assert np.max(np.abs(s2 - s)) < 1e-9 and np.max(np.abs(eta2 - eta)) < 1e-9


def test_straight_frame_equals_route_frame():
    start, goal = (1e3, -2e3), (51e3, 38e3)
    frame = CurvedFrame([start, (26e3, 18e3), goal])       # collinear middle vertex
    ref = track.RouteFrame(start, goal)
    assert frame.straight and frame.half_width_m == np.inf
    assert frame.length_m == ref.length_m
    xi = np.array([-5e3, 0.0, 12e3, 64e3, 70e3])
    eta = np.array([3e3, -1e3, 0.0, 7e3, -2e3])
    assert np.array_equal(np.stack(frame.to_chart(xi, eta)), np.stack(ref.to_chart(xi, eta)))
    x, y = ref.to_chart(xi, eta)
    assert np.array_equal(np.stack(frame.from_chart(x, y)), np.stack(ref.from_chart(x, y)))
    assert frame.normal(3.0) == pytest.approx(ref.left, abs=0.0)


def test_stations_lie_on_the_polyline_with_every_vertex():
    frame = CurvedFrame(CAPE)
    s, eta = corridor_stations(frame, CAPE, spacing_m=7e3)
    x, y = frame.to_chart(s, eta)
    xy = np.column_stack((x, y))
    assert np.max(_on_polyline(CAPE, xy)) < 1e-6
    for v in CAPE:
        assert np.min(np.hypot(*(xy - v).T)) < 1e-6
    assert np.all(np.diff(s) > 0.0) and s[0] == 0.0 and s[-1] == frame.length_m
    assert eta[0] == 0.0 and eta[-1] == 0.0
    assert np.max(np.hypot(*np.diff(xy, axis=0).T)) <= 7e3 + 1e-6


def test_stations_by_count_split_the_longest_legs():
    poly = np.array([[0.0, 0.0], [10.0, 0.0], [40.0, 0.0]])
    frame = CurvedFrame(poly)
    s, eta = corridor_stations(frame, poly, n_legs=4)
    assert s.tolist() == [0.0, 10.0, 20.0, 30.0, 40.0] and not eta.any()
    s, _ = corridor_stations(frame, poly, spacing_m=12.0)
    assert s.tolist() == [0.0, 10.0, 20.0, 30.0, 40.0]


def test_stations_on_a_straight_frame_of_a_detour():
    # The detour's stations on the chord's frame: η is the detour's offset.
    poly = np.array([[0.0, 0.0], [50.0, 20.0], [100.0, 0.0]])
    s, eta = corridor_stations(CurvedFrame([poly[0], poly[-1]]), poly, n_legs=4)
    assert s == pytest.approx([0.0, 25.0, 50.0, 75.0, 100.0])
    assert eta == pytest.approx([0.0, 10.0, 20.0, 10.0, 0.0])


@pytest.mark.parametrize('kwargs, name', [
    ({'n_legs': 1}, 'n_legs'), ({'spacing_m': -1.0}, 'spacing_m'),
    ({'n_legs': 4, 'spacing_m': 1.0}, 'n_legs'),
])
def test_bad_station_arguments_raise_naming_them(kwargs, name):
    frame = CurvedFrame(CAPE)
    with pytest.raises(ValueError, match=name):
        corridor_stations(frame, CAPE, **kwargs)


def test_bad_polylines_raise():
    with pytest.raises(ValueError, match='polyline_xy'):
        CurvedFrame([[0.0, 0.0]])
    with pytest.raises(ValueError, match='polyline_xy'):
        CurvedFrame([[0.0, 0.0], [1.0, np.nan]])
    with pytest.raises(ValueError, match='smoothing_m'):
        CurvedFrame(CAPE, smoothing_m=-1.0)
    # A polyline that runs backwards along the chord's frame.
    back = np.array([[0.0, 0.0], [60.0, 1.0], [40.0, 2.0], [100.0, 0.0]])
    with pytest.raises(ValueError, match='advance'):
        corridor_stations(CurvedFrame([back[0], back[-1]]), back, n_legs=6)


@pytest.mark.parametrize('wiggle', [0.0, 2e4, 2e5])
def test_gentle_routes_skip_the_pairwise_check_with_the_same_half_width(monkeypatch, wiggle):
    # Tangents within 50° of the chord: no far part of the curve can come back within two
    # half-widths, so the pairwise distances (forced below) do not change the half-width.
    from ship_routing.solve import corridor
    t = np.linspace(0.0, 1.0, 70)
    xy = np.column_stack((t * 8.9e6, 1e6 * np.sin(np.pi * t) + wiggle * np.sin(40 * t)))
    fast = CurvedFrame(xy)
    calls = []
    least = corridor._least_far_distance

    def spy(ss, pp, apart):
        calls.append(ss.size)
        return least(ss, pp, apart)
    monkeypatch.setattr(corridor, '_least_far_distance', spy)
    again = CurvedFrame(xy)
    assert again.half_width_m == fast.half_width_m
    d1 = fast._d1(np.linspace(0.0, fast.length_m, 2000))
    steep = np.min(d1[:, 0] / np.hypot(*d1.T)) < 2.0 / np.pi
    assert bool(calls) == steep             # the pairwise distances only when steep


def test_the_least_far_distance_is_the_least_of_the_distance_matrix():
    # Each pair once, compiled: the same number as the full matrix's least far entry.
    from ship_routing.solve import corridor
    rng = np.random.default_rng(5)
    ss = np.cumsum(rng.uniform(1.0, 3e3, 400))
    pp = rng.uniform(-5e4, 5e4, (400, 2))
    dist = np.hypot(pp[:, None, 0] - pp[None, :, 0], pp[:, None, 1] - pp[None, :, 1])
    for apart in (0.0, 1e5, 0.5 * ss[-1], 0.9 * ss[-1]):
        far = np.abs(ss[:, None] - ss[None, :]) > apart
        assert corridor._least_far_distance(ss, pp, apart) == dist[far].min()
    assert corridor._least_far_distance(ss, pp, ss[-1]) == np.inf      # none that far


def test_a_route_that_comes_back_is_held_by_its_own_gap():
    # Out 100 km, across 6 km, back: a far part of the curve 6 km away bounds the half-width
    # by half that gap (the check the gentle routes skip).
    xy = np.array([(0.0, 0.0), (100e3, 0.0), (100e3, 6e3), (20e3, 6e3), (20e3, 30e3),
                   (150e3, 30e3)])
    frame = CurvedFrame(xy, smoothing_m=500.0)
    assert frame.half_width_m <= 3.1e3


def test_nearest_sample_is_a_full_passes_answer_ties_included():
    """The boxed search gives np.argmin's index (the first among equal distances)."""
    from ship_routing.solve.corridor import _nearest
    rng = np.random.default_rng(7)
    for trial in range(60):
        n, m = int(rng.integers(1, 700)), int(rng.integers(1, 40))
        t = np.sort(rng.uniform(0.0, 10.0, n))
        q = np.column_stack((t * 1e4, 3e3 * np.sin(t) + rng.normal(0.0, 1.0, n)))
        p = np.column_stack((rng.uniform(-1e4, 1.1e5, m), rng.uniform(-5e3, 5e3, m)))
        if trial % 2:                                   # on a 100 m grid: many ties
            q, p = np.round(q / 100.0) * 100.0, np.round(p / 100.0) * 100.0
        full = np.argmin((p[:, None, 0] - q[None, :, 0]) ** 2
                         + (p[:, None, 1] - q[None, :, 1]) ** 2, axis=1)
        np.testing.assert_array_equal(_nearest(p, q), full)


def test_few_points_project_as_many_do(monkeypatch):
    """A few points (one pass over the samples) and many (the k-d tree): the same (s, η)."""
    import ship_routing.solve.corridor as cor
    xy = np.array([[0.0, 0.0], [200e3, 80e3], [400e3, -30e3], [600e3, 20e3]])
    frame = CurvedFrame(xy)
    pts = np.random.default_rng(3).uniform((0.0, -60e3), (600e3, 60e3), (40, 2))
    few = frame.from_chart(pts[:, 0], pts[:, 1])
    assert frame._tree is None
    monkeypatch.setattr(cor, 'BRUTE_PAIRS', 0)
    many = frame.from_chart(pts[:, 0], pts[:, 1])
    assert frame._tree is not None
    np.testing.assert_array_equal(few[0], many[0])
    np.testing.assert_array_equal(few[1], many[1])

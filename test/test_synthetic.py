# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Tests of the synthetic seas (storms, moving storms, land layouts) against closed forms."""

import collections
import math

import numpy as np
import pytest

from ship_routing.sea import synthetic as sy
from ship_routing.units import kn_to_ms, nm_to_m

NM = 1852.0
LAND_X = np.arange(-200.0, 4201.0, 5.0) * NM
LAND_Y = np.arange(-1200.0, 1201.0, 5.0) * NM
LENGTH = sy.GOAL_XY[0] - sy.START_XY[0]


def _bfs_connected(land, a, b):
    """Brute-force 4-connected flood fill from cell a to cell b (independent of scipy)."""
    if land[a] or land[b]:
        return False
    seen = np.zeros(land.shape, dtype=bool)
    seen[a] = True
    queue = collections.deque([a])
    ny, nx = land.shape
    while queue:
        i, j = queue.popleft()
        if (i, j) == b:
            return True
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            p, q = i + di, j + dj
            if 0 <= p < ny and 0 <= q < nx and not seen[p, q] and not land[p, q]:
                seen[p, q] = True
                queue.append((p, q))
    return False


def _cell(x, y):
    return int(np.argmin(np.abs(LAND_Y - y))), int(np.argmin(np.abs(LAND_X - x)))


def _chord_on_land(mask, step_m=NM):
    n = int(math.ceil(LENGTH / step_m)) + 1
    x = np.linspace(sy.START_XY[0], sy.GOAL_XY[0], n)
    return mask.is_land(x, np.zeros(n))


def test_default_grid_covers_the_route_at_20_nm():
    waves, _ = sy.storm_sea(0)
    assert waves.shape == (1, sy.NY, sy.NX) == (1, 121, 221)
    np.testing.assert_allclose(np.diff(waves.x), nm_to_m(20.0), rtol=1e-12)
    np.testing.assert_allclose(np.diff(waves.y), nm_to_m(20.0), rtol=1e-12)
    # 200 n mi beyond either end of the 4000 n mi chord, 1200 n mi to each side.
    assert waves.x[0] == pytest.approx(-200.0 * NM) and waves.x[-1] == pytest.approx(4200 * NM)
    assert waves.y[0] == pytest.approx(-1200.0 * NM) and waves.y[-1] == pytest.approx(1200 * NM)


def test_seeds_are_reproducible_and_differ():
    a, ca = sy.storm_sea(3)
    b, cb = sy.storm_sea(3)
    c, _ = sy.storm_sea(4)
    np.testing.assert_array_equal(a.hs, b.hs)
    np.testing.assert_array_equal(a.dir_x, b.dir_x)
    assert (ca is None) == (cb is None)
    if ca is not None:
        np.testing.assert_array_equal(ca.u, cb.u)
    assert not np.array_equal(a.hs, c.hs)
    m1, _ = sy.moving_storm_sea(5, nx=41, ny=21, spacing_m=nm_to_m(100.0))
    m2, _ = sy.moving_storm_sea(5, nx=41, ny=21, spacing_m=nm_to_m(100.0))
    np.testing.assert_array_equal(m1.hs, m2.hs)
    np.testing.assert_array_equal(m1.t, m2.t)


def test_storm_peak_height_and_gaussian_profile():
    x, y = sy.grid_axes()
    cx, cy = x[100], y[60]
    sigma = nm_to_m(200.0)                   # ten cells
    storm = sy.Storm(cx, cy, 9.0, sigma, 0.0, 0.0)
    waves, _ = sy.storm_sea(0, storms=[storm], swell_hs_m=0.0, swell_yaw=0.0, current=False)
    assert waves.hs[0, 60, 100] == pytest.approx(9.0, rel=1e-14)
    assert waves.hs.max() == pytest.approx(9.0, rel=1e-14)
    assert waves.hs[0, 60, 110] == pytest.approx(9.0 * math.exp(-0.5), rel=1e-12)
    assert waves.hs[0, 80, 100] == pytest.approx(9.0 * math.exp(-2.0), rel=1e-12)
    # Energies add: with a 2 m swell the centre has (81 + 4)^1/2.
    waves, _ = sy.storm_sea(0, storms=[storm], swell_hs_m=2.0, swell_yaw=0.0, current=False)
    assert waves.hs[0, 60, 100] == pytest.approx(math.sqrt(85.0), rel=1e-14)
    assert waves.hs[0, 0, 0] == pytest.approx(2.0, rel=1e-6)


def test_random_storms_reach_max_height_and_never_exceed_it():
    for seed in range(5):
        waves, _ = sy.storm_sea(seed, max_hs_m=10.0)
        assert 3 <= len(waves.storms) <= 8
        assert waves.hs.max() <= 10.0
        first = waves.storms[0]
        assert first.peak_hs_m == 10.0
        hs, _, _ = sy.storm_components(np.array(first.x), np.array(first.y), waves.storms,
                                       0.0, 0.0, 10.0)
        assert float(hs) == 10.0
        peaks = np.array([s.peak_hs_m for s in waves.storms])
        assert np.all((peaks >= 4.0 - 1e-12) & (peaks <= 10.0))


def test_cyclonic_direction_round_a_storm():
    storm = sy.Storm(0.0, 0.0, 6.0, nm_to_m(300.0), 0.0, 0.0)
    d = nm_to_m(100.0)
    px = np.array([d, 0.0, -d, 0.0])
    py = np.array([0.0, d, 0.0, -d])
    _, dx, dy = sy.storm_components(px, py, [storm], 0.0, 0.0, 12.0)
    # Counter-clockwise: east of the centre toward north, north toward west, ...
    np.testing.assert_allclose(dx, [0.0, -1.0, 0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(dy, [1.0, 0.0, -1.0, 0.0], atol=1e-15)
    # The swell dominates far away: it travels toward its yaw.
    _, dx, dy = sy.storm_components(np.array(50 * d), np.array(0.0), [storm], 1.0, 2.0, 12.0)
    assert float(dx) == pytest.approx(math.cos(2.0), abs=1e-12)
    assert float(dy) == pytest.approx(math.sin(2.0), abs=1e-12)


def test_current_band_profiles_and_frequency():
    w = nm_to_m(100.0)
    yaw = 0.3
    tri = sy.Band(0.0, 0.0, yaw, 2.0, w, 'triangular')
    gau = tri._replace(profile='gaussian')
    # Half the half width across the axis (to port).
    px, py = np.array(-0.5 * w * math.sin(yaw)), np.array(0.5 * w * math.cos(yaw))
    u, v = sy.band_current(px, py, tri)
    assert float(u) == pytest.approx(1.0 * math.cos(yaw), rel=1e-12)
    assert float(v) == pytest.approx(1.0 * math.sin(yaw), rel=1e-12)
    u, v = sy.band_current(px, py, gau)
    assert math.hypot(float(u), float(v)) == pytest.approx(2.0 * math.exp(-0.5), rel=1e-12)
    u, v = sy.band_current(np.array(0.0), np.array(1.01 * w), tri._replace(yaw=0.0))
    assert float(u) == 0.0 and float(v) == 0.0
    with_current = 0
    for seed in range(40):
        waves, cur = sy.storm_sea(seed, nx=23, ny=13, spacing_m=nm_to_m(200.0))
        if cur is not None:
            with_current += 1
            assert cur.u.shape == waves.hs.shape
            assert np.hypot(cur.u, cur.v).max() <= 2.0
    assert 10 <= with_current <= 30


def test_moving_storm_slabs_and_track():
    storm = sy.Storm(nm_to_m(2000.0), nm_to_m(-400.0), 8.0, nm_to_m(200.0), 0.0, kn_to_ms(5.0))
    waves, _ = sy.moving_storm_sea(1, storms=[storm], step_h=6.0, horizon_h=100.0,
                                   current=False)
    np.testing.assert_allclose(np.diff(waves.t), 6 * 3600.0)
    assert waves.t[0] == 0.0 and waves.t[-1] >= 100 * 3600.0
    for k in (0, 8, 16):
        j = np.unravel_index(np.argmax(waves.hs[k]), waves.hs[k].shape)
        expect_y = storm.y + storm.v * waves.t[k]
        assert abs(waves.y[j[0]] - expect_y) <= 0.5 * nm_to_m(20.0) + 1e-6
        assert waves.x[j[1]] == pytest.approx(storm.x, abs=0.5 * nm_to_m(20.0))
    random, _ = sy.moving_storm_sea(2, nx=41, ny=21, spacing_m=nm_to_m(100.0))
    assert np.diff(random.t)[0] / 3600.0 in (3.0, 6.0, 12.0)
    assert 1 <= len(random.storms) <= 3
    speeds = [math.hypot(s.u, s.v) for s in random.storms]
    assert all(kn_to_ms(3.0) - 1e-9 <= s <= kn_to_ms(8.0) + 1e-9 for s in speeds)


@pytest.mark.parametrize('name', sy.LAYOUTS)
def test_land_layouts_leave_a_path(name):
    mask = sy.land_layout(name, LAND_X, LAND_Y, seed=3)
    a = _cell(*sy.START_XY)
    b = _cell(*sy.GOAL_XY)
    assert not mask.is_land(*sy.START_XY) and not mask.is_land(*sy.GOAL_XY)
    assert _bfs_connected(mask.land, a, b)
    on_land = _chord_on_land(mask)
    if name == 'coast_at_ends':
        assert not on_land.any()
        assert mask.is_land(sy.START_XY[0] - 14 * NM, 0.0)
        assert mask.is_land(sy.START_XY[0] + 100 * NM, -19 * NM)
        assert mask.is_land(sy.GOAL_XY[0] + 14 * NM, 0.0)
        assert mask.is_land(sy.GOAL_XY[0] - 100 * NM, 19 * NM)
    else:
        assert on_land.any()


def test_strait_is_narrow_and_the_only_way_through():
    mask = sy.land_layout('strait', LAND_X, LAND_Y, strait_width_m=nm_to_m(25.0))
    j = int(np.argmin(np.abs(LAND_X - 0.5 * LENGTH)))
    water = LAND_Y[~mask.land[:, j]]
    assert water.size > 0
    assert water.max() - water.min() <= 25.0 * NM
    assert 0.04 * LENGTH - 12.5 * NM <= water.min() and water.max() <= 0.04 * LENGTH + 12.5 * NM
    # Fill the channel: start and goal are cut apart.
    closed = mask.land.copy()
    closed[:, j] = True
    assert not _bfs_connected(closed, _cell(*sy.START_XY), _cell(*sy.GOAL_XY))


def test_wall_is_open_to_port_only():
    mask = sy.land_layout('wall_one_open_end', LAND_X, LAND_Y)
    j = int(np.argmin(np.abs(LAND_X - 0.5 * LENGTH)))
    water = LAND_Y[~mask.land[:, j]]
    assert water.min() > 0.1 * LENGTH - 5 * NM
    assert mask.land[0, j]                              # reaches the starboard edge


def test_land_layout_refuses_bad_input():
    with pytest.raises(ValueError, match='name must be one of'):
        sy.land_layout('fjord', LAND_X, LAND_Y)
    coarse_x = np.arange(-200.0, 4201.0, 60.0) * NM
    coarse_y = np.arange(-1200.0, 1201.0, 60.0) * NM
    with pytest.raises(ValueError, match='no water path'):
        sy.land_layout('strait', coarse_x, coarse_y)
    with pytest.raises(ValueError, match='nx must be an integer'):
        sy.storm_sea(0, nx=1)
    with pytest.raises(ValueError, match='max_hs_m must be finite and > 0'):
        sy.storm_sea(0, max_hs_m=-1.0)

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The sea-over-land fill against answers worked by hand (issue #17 item 4)."""

import math

import numpy as np
import pytest
from scipy import ndimage
from ship_routing.sea import sea_over_land as sol
from ship_routing.sea.fields import CurrentField, WaveField

NAN = math.nan
#: Three columns of sea (values by hand), then three of missing cells.
EDGE = np.array([[1.0, 2.0, NAN, NAN, NAN],
                 [3.0, 4.0, NAN, NAN, NAN],
                 [5.0, 6.0, NAN, NAN, NAN]])


def test_each_pass_takes_the_mean_of_the_valid_neighbours_of_the_pass_before():
    """
    Column by column, worked by hand: the 8-neighbour mean of the cells valid before the pass.

    Pass 1 fills column 2 from column 1 alone: (2+4)/2, (2+4+6)/3, (4+6)/2.
    A scan that used a cell filled earlier in the same pass would give the
    middle cell (2+4+6+3)/4 = 3.75, not 4.  Pass 2 fills column 3 from
    column 2, pass 3 column 4 from column 3.
    """
    one = sol.fill(EDGE, 1)
    np.testing.assert_allclose(one[:, 2], [3.0, 4.0, 5.0], rtol=0, atol=1e-15)
    assert np.isnan(one[:, 3:]).all()
    two = sol.fill(EDGE, 2)
    np.testing.assert_allclose(two[:, 3], [3.5, 4.0, 4.5], rtol=0, atol=1e-15)
    assert np.isnan(two[:, 4]).all()
    three = sol.fill(EDGE, 3)
    np.testing.assert_allclose(three[:, 4], [3.75, 4.0, 4.25], rtol=0, atol=1e-15)
    # The sea itself never changes, and more passes than needed change nothing more.
    for out in (one, two, three):
        np.testing.assert_array_equal(out[:, :2], EDGE[:, :2])
    np.testing.assert_array_equal(sol.fill(EDGE, 10), three)


def test_a_hole_in_the_sea_takes_the_mean_of_its_eight_neighbours():
    values = np.arange(9.0).reshape(3, 3) ** 2
    values[1, 1] = NAN
    out = sol.fill(values, 1)
    assert out[1, 1] == pytest.approx((0 + 1 + 4 + 9 + 25 + 36 + 49 + 64) / 8.0, abs=1e-13)


def test_zero_cells_is_the_identity():
    out = sol.fill(EDGE, 0)
    np.testing.assert_array_equal(out, EDGE)
    field = WaveField(np.arange(5.0), np.arange(3.0), EDGE, np.ones(EDGE.shape),
                      np.zeros(EDGE.shape))
    assert sol.fill_waves(field, 0) is field
    current = CurrentField(np.arange(5.0), np.arange(3.0), np.ones(EDGE.shape),
                           np.zeros(EDGE.shape))
    same, still = sol.fill_currents(current, np.isnan(EDGE), 0)
    assert same is current
    np.testing.assert_array_equal(still[0], np.isnan(EDGE))


def _random_sea(seed, shape=(2, 23, 31), sea_fraction=0.35):
    """Return values with missing cells: random blobs of sea in a missing plane."""
    rng = np.random.default_rng(seed)
    values = rng.uniform(-5.0, 7.0, shape)
    smooth = ndimage.gaussian_filter(rng.normal(size=shape), (0, 2.0, 2.0))
    cut = np.quantile(smooth, 1.0 - sea_fraction)
    values[smooth < cut] = NAN
    return values


@pytest.mark.parametrize('cells', [1, 2, 4])
def test_the_fill_reaches_exactly_the_cells_within_n_cells_of_the_sea(cells):
    """Filled = missing cells at a chessboard distance <= N from a valid one; farther: NaN."""
    values = _random_sea(1)
    out = sol.fill(values, cells)
    for slab, got in zip(values, out):
        distance = ndimage.distance_transform_cdt(np.isnan(slab), metric='chessboard')
        np.testing.assert_array_equal(np.isfinite(got), distance <= cells)


@pytest.mark.parametrize('seed', range(4))
def test_a_filled_value_never_leaves_the_range_of_the_sea_within_its_reach(seed):
    """
    Each filled value is a convex combination of valid values within N cells.

    So it lies within their minimum and maximum (no extrapolation); a
    fill that weighted by counts wrongly, or extrapolated a gradient, would
    leave that window.
    """
    cells = 3
    values = _random_sea(seed)
    out = sol.fill(values, cells)
    size = (1, 2 * cells + 1, 2 * cells + 1)
    low = ndimage.minimum_filter(np.where(np.isnan(values), np.inf, values), size=size,
                                 mode='constant', cval=np.inf)
    high = ndimage.maximum_filter(np.where(np.isnan(values), -np.inf, values), size=size,
                                  mode='constant', cval=-np.inf)
    filled = np.isnan(values) & np.isfinite(out)
    assert filled.sum() > 100
    assert np.all(out[filled] >= low[filled] - 1e-12)
    assert np.all(out[filled] <= high[filled] + 1e-12)
    # The valid values are untouched.
    np.testing.assert_array_equal(out[~np.isnan(values)], values[~np.isnan(values)])


def test_time_slices_are_filled_independently():
    """A stack filled at once equals each slab filled alone, whatever the other slabs hold."""
    values = _random_sea(7, shape=(3, 17, 19))
    values[1] = NAN
    values[1, 8, 9] = 4.0                       # a lone valid cell in the middle slab
    out = sol.fill(values, 2)
    for k in range(3):
        np.testing.assert_array_equal(out[k], sol.fill(values[k], 2))
    # The lone cell spreads its own value over its 5 x 5 block in that slab, and no farther.
    assert np.all(out[1, 6:11, 7:12] == 4.0)
    assert np.isnan(out[1]).sum() == 17 * 19 - 25


def test_allowed_limits_the_cells_that_may_be_filled():
    allowed = np.ones(EDGE.shape, dtype=bool)
    allowed[0, 2] = False
    out = sol.fill(EDGE, 1, allowed=allowed)
    assert math.isnan(out[0, 2]) and out[1, 2] == pytest.approx(4.0)


def _waves(hs, toward_deg, tp=None):
    """Return a WaveField of height ``hs`` toward ``toward_deg`` (chart yaw, degrees)."""
    hs = np.asarray(hs, dtype=float)
    yaw = np.radians(np.nan_to_num(np.asarray(toward_deg, dtype=float)))
    ny, nx = hs.shape[-2:]
    t = None if hs.ndim == 2 else np.arange(hs.shape[0]) * 3600.0
    return WaveField(np.arange(nx) * 1e4, np.arange(ny) * 1e4, hs, np.cos(yaw), np.sin(yaw),
                     tp=tp, t=t)


def test_wave_direction_is_the_renormalised_mean_of_the_neighbours_unit_vectors():
    """
    Two neighbours toward 0° and 90° give 45° (unit); the heights and periods their means.

    The column beyond is filled from the first column's cells at 45°.
    """
    hs = np.array([[2.0, NAN, NAN], [4.0, NAN, NAN]])
    toward = np.array([[0.0, 0.0, 0.0], [90.0, 0.0, 0.0]])
    tp = np.array([[8.0, 0.0, 0.0], [12.0, 0.0, 0.0]])
    out = sol.fill_waves(_waves(hs, toward, tp), 2)
    np.testing.assert_allclose(out.hs[0], [[2.0, 3.0, 3.0], [4.0, 3.0, 3.0]], atol=1e-15)
    np.testing.assert_allclose(out.tp[0], [[8.0, 10.0, 10.0], [12.0, 10.0, 10.0]],
                               atol=1e-15)
    angle = np.degrees(np.arctan2(out.dir_y[0], out.dir_x[0]))
    np.testing.assert_allclose(angle[:, 1:], 45.0, atol=1e-12)
    np.testing.assert_allclose(np.hypot(out.dir_x, out.dir_y), 1.0, atol=1e-15)


def test_wave_directions_stay_unit_and_within_the_arc_of_their_neighbours():
    """Random seas within a 120° arc: every filled direction is unit and inside the arc."""
    hs = np.abs(_random_sea(3))
    rng = np.random.default_rng(3)
    toward = rng.uniform(10.0, 130.0, hs.shape)
    out = sol.fill_waves(_waves(hs, toward), 3)
    filled = np.isnan(hs) & np.isfinite(out.hs)
    assert filled.sum() > 100
    np.testing.assert_allclose(np.hypot(out.dir_x, out.dir_y)[filled], 1.0, atol=1e-14)
    angle = np.degrees(np.arctan2(out.dir_y, out.dir_x))[filled]
    assert angle.min() >= 10.0 - 1e-9 and angle.max() <= 130.0 + 1e-9


def test_a_cell_between_opposite_seas_has_no_direction_and_stays_missing():
    """
    Toward east on one side, west on the other: the mean vector is 0, the cell not filled.

    The row below fills east and west from them and cancels in the middle
    too, so no number of passes fills the middle column.
    """
    hs = np.array([[2.0, NAN, 3.0], [NAN, NAN, NAN]])
    out = sol.fill_waves(_waves(hs, [[0.0, 0.0, 180.0], [0.0, 0.0, 0.0]]), 3)
    assert np.isnan(out.hs[0, :, 1]).all() and np.isfinite(out.hs[0, 1, ::2]).all()
    assert out.dir_x[0, 1, 0] == pytest.approx(1.0) and out.dir_x[0, 1, 2] == pytest.approx(-1.0)
    # With a third neighbour the direction is defined again: its own, the others cancelling.
    hs = np.array([[2.0, NAN, 3.0], [NAN, 5.0, NAN]])
    out = sol.fill_waves(_waves(hs, [[0.0, 0.0, 180.0], [0.0, 90.0, 0.0]]), 1)
    assert out.hs[0, 0, 1] == pytest.approx(10.0 / 3.0)
    assert out.dir_x[0, 0, 1] == pytest.approx(0.0, abs=1e-15)
    assert out.dir_y[0, 0, 1] == pytest.approx(1.0)


def test_waves_out_of_reach_keep_nan_height_and_the_field_keeps_its_settings():
    hs = np.array([[[1.0, NAN, NAN, NAN]], [[2.0, 2.0, NAN, NAN]]])
    field = WaveField(np.arange(4.0), np.array([0.0, 1.0]), np.repeat(hs, 2, axis=1),
                      np.ones((2, 2, 4)), np.zeros((2, 2, 4)), t=[0.0, 3600.0],
                      interpolation='linear')
    out = sol.fill_waves(field, 1)
    assert out.interpolation == 'linear' and list(out.t) == [0.0, 3600.0]
    np.testing.assert_array_equal(np.isnan(out.hs[:, 0]),
                                  [[False, False, True, True], [False, False, False, True]])
    assert out.tp is None


def test_currents_are_averaged_as_vectors_and_out_of_reach_cells_keep_their_values():
    """
    u, v of the neighbours averaged as components: never faster than the fastest neighbour.

    A 1 m/s current east and one north beside a missing cell give
    (0.5, 0.5), 0.71 m/s; the cell beyond reach keeps its placeholder.
    """
    u = np.array([[1.0, 9.0, 9.0], [0.0, 9.0, 9.0]])
    v = np.array([[0.0, 9.0, 9.0], [1.0, 9.0, 9.0]])
    missing = np.array([[False, True, True], [False, True, True]])
    field = CurrentField(np.arange(3.0), np.arange(2.0), u, v)
    out, still = sol.fill_currents(field, missing, 1)
    np.testing.assert_allclose(out.u[0, :, 1], 0.5, atol=1e-15)
    np.testing.assert_allclose(out.v[0, :, 1], 0.5, atol=1e-15)
    np.testing.assert_array_equal(out.u[0, :, 2], 9.0)
    np.testing.assert_array_equal(still[0], [[False, False, True], [False, False, True]])


@pytest.mark.parametrize('bad', [-1, 2.5, True, '3', None, sol.MAX_CELLS + 1, math.nan])
def test_a_bad_number_of_cells_is_refused_by_name(bad):
    with pytest.raises(ValueError, match=r'sea_over_land_cells must .*got ' + repr(bad)[:3]):
        sol.check_cells(bad)
    with pytest.raises(ValueError, match='cells'):
        sol.fill(EDGE, bad)


def test_a_whole_float_is_taken_as_cells():
    assert sol.check_cells(3.0) == 3 and isinstance(sol.check_cells(3.0), int)
    assert sol.check_cells(np.int64(2)) == 2


def test_coast_guard_is_the_coastline_grown_by_a_cell_where_the_fill_opened_the_sea():
    """
    One land cell at the centre of a 5 x 5 coastline; the fill opened the columns x < 2.

    The guard is the ring round the land cell, only in the opened columns:
    cells (1..3, 1) — the land cell itself stays the coastline's.
    """
    from ship_routing.sea.fields import LandMask
    land = np.zeros((5, 5), dtype=bool)
    land[2, 2] = True
    coast = LandMask(np.arange(5.0), np.arange(5.0), land)
    opened = LandMask(np.arange(5.0), np.arange(5.0), np.arange(5.0)[None, :] * np.ones((5, 1))
                      < 1.5)
    guard = sol.coast_guard(coast, [opened])
    want = np.zeros((5, 5), dtype=bool)
    want[1:4, 1] = True
    np.testing.assert_array_equal(guard.land, want)
    # Opened everywhere: the whole ring; nothing opened, or no land: no guard.
    everywhere = LandMask(np.arange(5.0), np.arange(5.0), np.ones((5, 5), dtype=bool))
    assert sol.coast_guard(coast, [everywhere]).land.sum() == 8
    nothing = LandMask(np.arange(5.0), np.arange(5.0), np.zeros((5, 5), dtype=bool))
    assert sol.coast_guard(coast, [nothing]) is None and sol.coast_guard(coast, []) is None
    sea = LandMask(np.arange(5.0), np.arange(5.0), np.zeros((5, 5), dtype=bool))
    assert sol.coast_guard(sea, [everywhere]) is None


def _fill_by_loops(arrays, cells, allowed, unit):
    """Return the arrays filled cell by cell in Python (module doc), each pass from the last."""
    arrays = [np.array(a) for a in arrays]
    valid = ~np.isnan(arrays[0])
    nt, ny, nx = valid.shape
    for _ in range(cells):
        filled = []
        for t, j, i in np.ndindex(nt, ny, nx):
            if valid[t, j, i] or not allowed[j, i]:
                continue
            near = [(j + dj, i + di) for dj, di in sol.NEIGHBOURS
                    if 0 <= j + dj < ny and 0 <= i + di < nx and valid[t, j + dj, i + di]]
            if not near:
                continue
            means = []
            for a in arrays:
                total = 0.0
                for jj, ii in near:
                    total += a[t, jj, ii]
                means.append(total / float(len(near)))
            if unit:
                length = np.hypot(means[1], means[2])      # as the fill (not math.hypot)
                if length < sol.MIN_RESULTANT:
                    continue
                means[1], means[2] = means[1] / length, means[2] / length
            filled.append(((t, j, i), means))
        for cell, means in filled:
            for a, mean in zip(arrays, means):
                a[cell] = mean
            valid[cell] = True
    arrays[0][~valid] = NAN
    return arrays


@pytest.mark.parametrize('seed', [3, 4])
def test_the_compiled_fill_is_the_fill_cell_by_cell_bit_for_bit(seed):
    """Waves (direction renormalised) over a ragged coast: the same bits as a plain loop."""
    rng = np.random.default_rng(seed)
    shape = (2, 9, 12)
    land = ndimage.binary_dilation(rng.random(shape[1:]) < 0.12, iterations=1)
    hs = rng.uniform(0.5, 6.0, shape)
    hs[:, land] = NAN
    hs[1, 4, 5] = NAN                               # a slab's own gap
    angle = rng.uniform(0.0, 2.0 * math.pi, shape)
    dx, dy, tp = np.cos(angle), np.sin(angle), rng.uniform(4.0, 14.0, shape)
    allowed = np.ones(shape[1:], dtype=bool)
    allowed[:, -2:] = False                         # beyond the box: never filled
    arrays = [hs.copy(), dx.copy(), dy.copy(), tp.copy()]
    assert sol.fill_wave_arrays(*arrays, 3, allowed)
    expected = _fill_by_loops([hs, dx, dy, tp], 3, allowed, unit=True)
    for got, want in zip(arrays, expected):
        assert got.tobytes() == want.tobytes()
    assert np.isnan(arrays[0][:, :, -2:]).sum() == np.isnan(hs[:, :, -2:]).sum()
    plain = sol.fill(hs, 2, allowed)
    assert plain.tobytes() == _fill_by_loops([hs], 2, allowed, unit=False)[0].tobytes()


def test_currents_missing_in_one_mask_for_every_slab_fill_as_cell_by_cell():
    """A (ny, nx) mask of missing currents holds for each slab; u and v as the plain loop."""
    rng = np.random.default_rng(8)
    shape = (3, 7, 10)
    missing = np.zeros(shape[1:], dtype=bool)
    missing[:, 6:] = True
    missing[2, 2] = True
    u, v = rng.normal(size=shape), rng.normal(size=shape)
    field = CurrentField(np.arange(10.0), np.arange(7.0), u, v, t=[0.0, 1.0, 2.0])
    filled, still = sol.fill_currents(field, missing, 2)
    nan_u, nan_v = np.where(missing, NAN, u), np.where(missing, NAN, v)
    want_u, want_v = _fill_by_loops([nan_u, nan_v], 2, np.ones(shape[1:], dtype=bool),
                                    unit=False)
    np.testing.assert_array_equal(still, np.isnan(want_u))
    assert still.sum() == 3 * 7 * 2                 # the two columns out of reach
    reached = ~still
    assert filled.u[reached].tobytes() == want_u[reached].tobytes()
    assert np.where(reached, filled.v, 0.0).tobytes() == np.where(reached, want_v, 0.0).tobytes()

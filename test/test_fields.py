# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Sea fields on a grid: validation, bilinear sampling, gradients, land, analytic seas."""

import math

import numpy as np
import pytest
from ship_routing.sea import fields

X = np.array([0.0, 100.0, 250.0, 400.0, 1000.0])   # uneven on purpose
Y = np.array([-50.0, 0.0, 75.0, 300.0])
T = np.array([0.0, 3600.0, 10800.0])


def linear(x, y, t=0.0):
    """Return a field linear in x, y and t, which bilinear-in-space interpolation reproduces."""
    return 3.0 + 0.002 * x - 0.004 * y + 1e-4 * t


def make_waves(**overrides):
    gx, gy = np.meshgrid(X, Y)
    hs = np.stack([linear(gx, gy, tk) for tk in T])
    kwargs = {'x': X, 'y': Y, 'hs': hs, 'dir_x': np.ones_like(hs), 'dir_y': np.zeros_like(hs),
              'tp': hs + 5.0, 't': T}
    kwargs.update(overrides)
    return fields.WaveField(**kwargs)


def test_bilinear_reproduces_a_linear_field_exactly():
    """Bilinear in space and linear in time is exact for a field linear in x, y, t."""
    rng = np.random.default_rng(1)
    x = rng.uniform(X[0], X[-1], 500)
    y = rng.uniform(Y[0], Y[-1], 500)
    t = rng.uniform(T[0], T[-1], 500)
    s = make_waves().sample(x, y, t)
    np.testing.assert_allclose(s.hs, linear(x, y, t), rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.tp, linear(x, y, t) + 5.0, rtol=0, atol=1e-12)
    assert s.hs.shape == (500,)


def test_gradient_of_a_linear_field_is_exact():
    """The interpolant's gradient is the linear field's gradient, everywhere incl. the edges."""
    x = np.array([0.0, 33.0, 250.0, 999.0, 1000.0])
    y = np.array([-50.0, 10.0, 75.0, 299.0, 300.0])
    d_dx, d_dy = make_waves().gradient('hs', x, y, 5000.0)
    np.testing.assert_allclose(d_dx, 0.002, rtol=1e-12)
    np.testing.assert_allclose(d_dy, -0.004, rtol=1e-12)


def test_grid_points_and_broadcasting():
    """At grid nodes the sample is the node value; x, y, t broadcast against each other."""
    waves = make_waves()
    s = waves.sample(X[:, np.newaxis], Y[np.newaxis, :], T[1])
    assert s.hs.shape == (X.size, Y.size)
    np.testing.assert_allclose(s.hs, waves.hs[1].T, rtol=0, atol=1e-12)


def test_time_interpolation_between_slabs():
    """Half way between forecast times the value is the mean of the two slabs."""
    waves = make_waves()
    s = waves.sample(250.0, 75.0, 7200.0)
    assert float(s.hs) == pytest.approx(0.5 * (waves.hs[1, 2, 2] + waves.hs[2, 2, 2]), abs=1e-12)


def test_single_slab_holds_for_every_time():
    """With nt = 1 the field holds for every time (no time check)."""
    gx, gy = np.meshgrid(X, Y)
    cur = fields.CurrentField(X, Y, linear(gx, gy), -linear(gx, gy))
    assert cur.t.tolist() == [0.0]
    s = cur.sample(400.0, 0.0, 1e9)
    assert float(s.u) == pytest.approx(linear(400.0, 0.0), abs=1e-12)
    assert float(s.v) == pytest.approx(-linear(400.0, 0.0), abs=1e-12)


def test_direction_is_renormalised_and_undefined_when_it_cancels():
    """Interpolated direction vectors are unit length; opposite ones cancel to (0, 0)."""
    x, y = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    dir_x = np.array([[1.0, -1.0], [1.0, -1.0]])
    dir_y = np.array([[0.0, 0.0], [0.0, 0.0]])
    waves = fields.WaveField(x, y, np.ones((2, 2)), dir_x, dir_y)
    s = waves.sample(np.array([0.25, 0.5, 0.75]), 0.5)
    np.testing.assert_allclose(s.dir_x, [1.0, 0.0, -1.0], atol=1e-15)
    np.testing.assert_allclose(s.dir_y, [0.0, 0.0, 0.0], atol=1e-15)
    assert s.tp is None
    # A quarter turn interpolates to the diagonal, renormalised.
    waves = fields.WaveField(x, y, np.ones((2, 2)), [[1.0, 0.0], [1.0, 0.0]],
                             [[0.0, 1.0], [0.0, 1.0]])
    s = waves.sample(0.5, 0.0)
    assert (float(s.dir_x), float(s.dir_y)) == pytest.approx((math.sqrt(0.5),) * 2, abs=1e-15)


def test_nan_height_is_no_data_and_only_reaches_points_it_weighs_on():
    """Allow NaN hs (no data); it makes a sample NaN only where its weight is non-zero."""
    hs = np.ones((2, 3))
    hs[0, 2] = np.nan
    waves = fields.WaveField([0.0, 1.0, 2.0], [0.0, 1.0], hs, np.ones((2, 3)), np.zeros((2, 3)))
    s = waves.sample(np.array([0.5, 1.0, 1.5, 1.5]), np.array([0.5, 0.5, 0.5, 1.0]))
    assert np.isnan(s.hs).tolist() == [False, False, True, False]


def test_fields_are_read_only_copies():
    """Inputs are copied to float64 and stored read-only."""
    hs = np.ones((2, 2), dtype=np.float32)
    waves = fields.WaveField([0, 1], [0, 1], hs, hs, 0 * hs)
    hs[0, 0] = 7.0
    assert waves.hs[0, 0, 0] == 1.0 and waves.hs.dtype == np.float64
    for arr in (waves.x, waves.y, waves.t, waves.hs, waves.dir_x):
        with pytest.raises(ValueError):
            arr[0] = 1.0


def test_contains():
    """contains() is the cell-centre box."""
    waves = make_waves()
    inside = waves.contains(np.array([0.0, 1000.0, -0.1, 500.0, 500.0]),
                            np.array([-50.0, 300.0, 0.0, 300.1, 0.0]))
    assert inside.tolist() == [True, True, False, False, True]


@pytest.mark.parametrize('overrides, fragment', [
    ({'x': [0.0, 100.0, 100.0, 400.0, 1000.0]}, r'x must increase strictly.* 100\.0 m'),
    ({'y': [0.0, -1.0, 2.0, 3.0]}, r'y must increase strictly, got 0\.0 m then -1\.0'),
    ({'x': [0.0, np.nan, 250.0, 400.0, 1000.0]}, 'x must be finite, got nan'),
    ({'t': [0.0, 3600.0, 3600.0]}, r't must increase strictly'),
    ({'x': np.zeros((5, 1))}, 'x must be a 1-D array'),
    ({'hs': np.ones((3, 4, 4))}, r'hs must have shape .*\(3, 4, 5\).*got \(3, 4, 4\)'),
    ({'dir_y': np.ones((4, 5))}, r'dir_y must have shape'),
    ({'hs': np.full((3, 4, 5), np.inf)}, r'hs must be finite \(NaN = no data\), got inf'),
    ({'hs': np.full((3, 4, 5), -1.0)}, r'hs must be >= 0\.0, got -1\.0'),
    ({'dir_x': np.full((3, 4, 5), np.nan)}, 'dir_x must be finite, got nan'),
    ({'tp': np.full((3, 4, 5), np.inf)}, 'tp must be finite, got inf'),
])
def test_bad_wave_fields_are_refused(overrides, fragment):
    """Bad shapes, axes and values raise ValueError naming the parameter and the value."""
    with pytest.raises(ValueError, match=fragment):
        make_waves(**overrides)


def test_bad_current_field_is_refused():
    """A non-finite current is refused, naming u or v."""
    with pytest.raises(ValueError, match=r'v must be finite, got nan at index \(0, 1, 1\)'):
        v = np.zeros((2, 2))
        v[1, 1] = np.nan
        fields.CurrentField([0, 1], [0, 1], np.zeros((2, 2)), v)
    with pytest.raises(ValueError, match='x must be a 1-D array of at least 2 values'):
        fields.CurrentField([0.0], [0, 1], np.zeros((2, 1)), np.zeros((2, 1)))


@pytest.mark.parametrize('point, fragment', [
    ((1000.5, 0.0, 0.0), r'x = 1000\.5 m is outside the wave field x range \[0\.0, 1000\.0\]'),
    ((0.0, -51.0, 0.0), r'y = -51\.0 m is outside'),
    ((0.0, 0.0, -1.0), r't = -1\.0 s is outside the wave field t range \[0\.0, 10800\.0\]'),
    ((0.0, 0.0, 10801.0), r't = 10801\.0 s'),
    ((np.nan, 0.0, 0.0), 'x must be finite, got nan'),
    ((0.0, np.inf, 0.0), 'y must be finite, got inf'),
])
def test_samples_outside_the_grid_or_forecast_are_refused(point, fragment):
    """A point outside the grid or a time outside the forecast raises ValueError naming it."""
    with pytest.raises(ValueError, match=fragment):
        make_waves().sample(*point)


def test_gradient_name_is_checked():
    """gradient() of an unknown or absent value raises ValueError naming it."""
    with pytest.raises(ValueError, match="name must be one of .*'speed'"):
        make_waves().gradient('speed', 0.0, 0.0)
    with pytest.raises(ValueError, match="'tp' is not present"):
        make_waves(tp=None).gradient('tp', 0.0, 0.0)


def test_land_mask_nearest_cell():
    """is_land takes the nearest cell; outside the cells' box is not land."""
    land = np.array([[False, True, False], [False, False, True]])
    mask = fields.LandMask([0.0, 10.0, 20.0], [0.0, 10.0], land)
    x = np.array([10.0, 14.9, 15.1, 20.0, 24.9, 25.1, 10.0, 10.0])
    y = np.array([0.0, 0.0, 6.0, 10.0, 10.0, 10.0, -4.9, -5.1])
    assert mask.is_land(x, y).tolist() == [True, True, True, True, True, False, True, False]
    assert mask.contains(25.1, 10.0).tolist() is False
    assert fields.LandMask([5.0], [5.0], [[1]]).is_land([5.0, 5.1], 5.0).tolist() == [True, False]


@pytest.mark.parametrize('args, fragment', [
    (([0, 1], [0, 1], np.ones((2, 3), dtype=bool)), r'land must have shape \(ny, nx\) = \(2, 2\)'),
    (([0, 1], [0, 1], [[0, 2], [0, 0]]), r'land must be booleans \(or 0/1\), got 2'),
    (([1, 0], [0, 1], np.ones((2, 2), dtype=bool)), 'x must increase strictly'),
])
def test_bad_land_masks_are_refused(args, fragment):
    """Bad land masks raise ValueError naming the parameter."""
    with pytest.raises(ValueError, match=fragment):
        fields.LandMask(*args)


def test_analytic_currents():
    """Uniform, shear and band currents give their formulas and sample onto grids exactly."""
    s = fields.UniformCurrent(0.5, -0.25).sample(np.zeros((2, 3)), 1.0)
    assert s.u.shape == (2, 3) and np.all(s.u == 0.5) and np.all(s.v == -0.25)
    shear = fields.ShearCurrent(0.5, y0_m=2.0, u0_ms=1.0)
    s = shear.sample(7.0, np.array([2.0, 4.0, -2.0]))
    np.testing.assert_allclose(s.u, [1.0, 2.0, -1.0])
    np.testing.assert_allclose(s.v, 0.0)
    grid = shear.to_current_field(X, Y)
    assert isinstance(grid, fields.CurrentField)
    np.testing.assert_allclose(grid.sample(123.0, 45.6).u, 1.0 + 0.5 * (45.6 - 2.0), atol=1e-12)
    np.testing.assert_allclose(grid.gradient('u', 123.0, 45.6), (0.0, 0.5), atol=1e-12)


def test_band_current_profiles():
    """A triangular band is D on the axis, D/2 half way out, 0 at and beyond its edge."""
    band = fields.BandCurrent(2.0, 100.0, axis_xy=(10.0, 20.0), axis_yaw=math.pi / 2)
    across = np.array([0.0, 50.0, -50.0, 100.0, 150.0])   # distance from the axis x = 10
    s = band.sample(10.0 + across, 999.0)
    np.testing.assert_allclose(s.v, [2.0, 1.0, 1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(s.u, 0.0, atol=1e-15)
    foul = fields.BandCurrent(-1.0, 100.0, profile='uniform')
    np.testing.assert_allclose(foul.sample(5.0, np.array([0.0, 100.0, 101.0])).u,
                               [-1.0, -1.0, 0.0])
    with pytest.raises(ValueError, match=r'half_width_m must be > 0, got 0\.0'):
        fields.BandCurrent(1.0, 0.0)
    with pytest.raises(ValueError, match="profile must be .*'gaussian'"):
        fields.BandCurrent(1.0, 1.0, profile='gaussian')


def test_uniform_waves():
    """Uniform waves travel toward their yaw everywhere; the grid copy agrees."""
    waves = fields.UniformWaves(2.5, math.pi / 2, tp_s=9.0)
    s = waves.to_wave_field(X, Y).sample(300.0, 10.0)
    assert (float(s.hs), float(s.dir_x), float(s.dir_y), float(s.tp)) == pytest.approx(
        (2.5, 0.0, 1.0, 9.0), abs=1e-15)
    with pytest.raises(ValueError, match=r'hs_m must be >= 0, got -1'):
        fields.UniformWaves(-1, 0.0)

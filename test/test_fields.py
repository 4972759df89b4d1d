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
              'tp': hs + 5.0, 't': T, 'interpolation': 'linear'}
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


def test_a_read_only_owned_float64_array_is_shared_not_copied():
    """Nobody can write a read-only array owning its data: the field takes it as it is."""
    hs = np.full((2, 3, 4), 2.0)
    hs.setflags(write=False)
    view = np.full((2, 3, 4), 2.0)[:]
    view.setflags(write=False)              # read-only, but its base may be written
    waves = fields.WaveField(np.arange(4.0), np.arange(3.0), hs, view, 0 * hs, t=[0.0, 1.0])
    assert waves.hs is hs
    assert waves.dir_x is not view and not np.shares_memory(waves.dir_x, view)
    again = fields.WaveField(waves.x, waves.y, waves.hs, waves.dir_x, waves.dir_y, t=waves.t)
    assert again.hs is waves.hs and again.dir_x is waves.dir_x
    assert float(again.sample(1.5, 1.5, 0.5).hs) == pytest.approx(2.0, abs=1e-12)


def test_the_splines_are_fitted_at_the_first_sample_and_kept():
    """A field replaced before it is sampled never fits; the fit is the eager one's."""
    hs = np.add.outer(np.arange(3.0), np.arange(4.0) ** 2)
    waves = fields.WaveField(np.arange(4.0), np.arange(3.0), hs, np.ones((3, 4)),
                             np.zeros((3, 4)))
    assert waves._coef_fitted is None
    # A quadratic in the index is reproduced exactly by the cubic spline.
    assert float(waves.sample(1.5, 0.5).hs) == pytest.approx(0.5 + 1.5 ** 2, abs=1e-12)
    fitted = waves._coef
    assert fitted.shape == (3, 1, 5, 6) and waves._coef is fitted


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


@pytest.mark.parametrize('irregular', [False, True])
def test_land_mask_cells_against_brute_force(irregular):
    """Every point takes the cell of the nearest centre (ties upward), even or uneven axes."""
    rng = np.random.default_rng(4)
    x = np.cumsum(rng.uniform(1.0, 3.0, 12)) if irregular else np.arange(12) * 2.0
    y = np.cumsum(rng.uniform(1.0, 3.0, 9)) if irregular else np.arange(9) * 2.0 - 5.0
    land = rng.random((9, 12)) < 0.5
    mask = fields.LandMask(x, y, land)
    ex, ey = mask._x_edges, mask._y_edges
    px = np.concatenate((rng.uniform(ex[0] - 3.0, ex[-1] + 3.0, 400), ex))      # and edges
    py = np.concatenate((rng.uniform(ey[0] - 3.0, ey[-1] + 3.0, 400), ey[:1].repeat(ex.size)))
    got = mask.is_land(px, py)
    ix = np.searchsorted(ex, px, side='right') - 1
    iy = np.searchsorted(ey, py, side='right') - 1
    inside = (px >= ex[0]) & (px <= ex[-1]) & (py >= ey[0]) & (py <= ey[-1])
    want = inside & land[np.clip(iy, 0, 8), np.clip(ix, 0, 11)]
    assert got.tolist() == want.tolist()
    assert mask.is_land(px[:400].reshape(20, 20), py[:400].reshape(20, 20)).tolist() == \
        want[:400].reshape(20, 20).tolist()
    with pytest.raises(ValueError, match='y must be finite, got nan'):
        mask.is_land(1.0, np.nan)


@pytest.mark.parametrize('args, fragment', [
    (([0, 1], [0, 1], np.ones((2, 3), dtype=bool)), r'land must have shape \(ny, nx\) = \(2, 2\)'),
    (([0, 1], [0, 1], [[0, 2], [0, 0]]), r'land must be booleans \(or 0/1\), got 2'),
    (([1, 0], [0, 1], np.ones((2, 2), dtype=bool)), 'x must increase strictly'),
])
def test_bad_land_masks_are_refused(args, fragment):
    """Bad land masks raise ValueError naming the parameter."""
    with pytest.raises(ValueError, match=fragment):
        fields.LandMask(*args)


@pytest.mark.parametrize('kind, sample_type', [
    (fields.UniformCurrent, fields.CurrentSample), (fields.UniformWind, fields.WindSample)])
def test_a_uniform_current_and_wind_sample_their_vector_everywhere(kind, sample_type):
    """One body for both: the vector at every point, of the kind's own sample type."""
    s = kind(0.5, -0.25).sample(np.zeros((2, 3)), np.arange(3.0), 7200.0)
    assert type(s) is sample_type and s.u.shape == (2, 3) == s.v.shape
    assert np.all(s.u == 0.5) and np.all(s.v == -0.25)
    assert repr(kind(1.5, 2.0)) == f'{kind.__name__}(u=1.5, v=2.0)'
    with pytest.raises(ValueError, match='v must be finite, got nan'):
        kind(0.0, np.nan)
    with pytest.raises(ValueError, match='x must be finite'):
        kind(0.0, 0.0).sample(np.nan, 0.0)


def test_analytic_currents():
    """Uniform, shear and band currents give their formulas and sample onto grids exactly."""
    s = fields.UniformCurrent(0.5, -0.25).sample(np.zeros((2, 3)), 1.0)
    assert s.u.shape == (2, 3) and np.all(s.u == 0.5) and np.all(s.v == -0.25)
    shear = fields.ShearCurrent(0.5, y0_m=2.0, u0_ms=1.0)
    s = shear.sample(7.0, np.array([2.0, 4.0, -2.0]))
    np.testing.assert_allclose(s.u, [1.0, 2.0, -1.0])
    np.testing.assert_allclose(s.v, 0.0)
    grid = shear.to_current_field(X, Y, interpolation='linear')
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
    s = waves.to_wave_field(X, Y, interpolation='linear').sample(300.0, 10.0)
    assert (float(s.hs), float(s.dir_x), float(s.dir_y), float(s.tp)) == pytest.approx(
        (2.5, 0.0, 1.0, 9.0), abs=1e-15)
    s = waves.to_wave_field(X, Y).sample(300.0, 10.0)             # cubic: to round-off
    assert (float(s.hs), float(s.dir_x), float(s.dir_y), float(s.tp)) == pytest.approx(
        (2.5, 0.0, 1.0, 9.0), abs=1e-14)
    with pytest.raises(ValueError, match=r'hs_m must be >= 0, got -1'):
        fields.UniformWaves(-1, 0.0)


# --- cubic B-spline interpolation ---------------------------------------------------------

XU = np.linspace(-3.0, 5.0, 9)                     # evenly spaced axes
YU = np.linspace(10.0, 14.0, 6)


def bicubic(x, y):
    """Return a polynomial of degree 3 in x and in y (incl. x³y³), and its gradient."""
    value = (1.0 + x - 2.0 * y + 0.3 * x**3 - 0.2 * x * x * y + 0.1 * y**3
             + 0.05 * x**3 * y**3)
    d_dx = 1.0 + 0.9 * x**2 - 0.4 * x * y + 0.15 * x**2 * y**3
    d_dy = -2.0 - 0.2 * x**2 + 0.3 * y**2 + 0.15 * x**3 * y**2
    return value, d_dx, d_dy


def test_interpolation_is_validated_and_cubic_is_the_default():
    """Default to 'cubic' for waves and currents; anything else is refused by name."""
    assert make_waves(interpolation='cubic').interpolation == 'cubic'
    z = np.zeros((2, 2))
    assert fields.CurrentField([0, 1], [0, 1], z, z).interpolation == 'cubic'
    assert fields.WaveField([0, 1], [0, 1], z, z + 1, z).interpolation == 'cubic'
    assert fields.ScalarField([0, 1], [0, 1], z).interpolation == 'linear'
    with pytest.raises(ValueError, match="interpolation must be 'cubic' or 'linear', "
                                         "got 'nearest'"):
        fields.CurrentField([0, 1], [0, 1], z, z, interpolation='nearest')


def test_cubic_reproduces_a_bicubic_polynomial_and_its_gradient_up_to_the_edges():
    """Not-a-knot ends: a polynomial of degree 3 in x and y is reproduced exactly, edges too."""
    gx, gy = np.meshgrid(XU, YU)
    field = fields.CurrentField(XU, YU, bicubic(gx, gy)[0], -bicubic(gx, gy)[0])
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(XU[0], XU[-1], 500), XU[[0, 0, -1, -1]]])
    y = np.concatenate([rng.uniform(YU[0], YU[-1], 500), YU[[0, -1, 0, -1]]])
    value, d_dx, d_dy = bicubic(x, y)
    s = field.sample(x, y)
    scale = np.abs(value).max()                    # ~1.6e4: round-off of the solve
    np.testing.assert_allclose(s.u, value, rtol=0, atol=1e-14 * scale)
    np.testing.assert_allclose(s.v, -value, rtol=0, atol=1e-14 * scale)
    gu = field.gradient('u', x, y)
    np.testing.assert_allclose(gu[0], d_dx, rtol=0, atol=1e-14 * scale)
    np.testing.assert_allclose(gu[1], d_dy, rtol=0, atol=1e-14 * scale)
    # The bilinear interpolant of the same data is far off (the test can fail).
    lin = fields.CurrentField(XU, YU, bicubic(gx, gy)[0], 0 * gx, interpolation='linear')
    assert np.abs(lin.sample(x, y).u - value).max() > 1.0


def test_cubic_on_uneven_axes_is_the_spline_in_the_fractional_index():
    """Map a coordinate to its fractional index (np.interp): cubic in the indices is exact."""
    rng = np.random.default_rng(4)
    gi, gj = np.meshgrid(np.arange(X.size, dtype=float), np.arange(Y.size, dtype=float))
    # Y has 4 nodes (not-a-knot), X has 5: cubic in each index is reproduced.
    values = 2.0 + gi - 0.5 * gi**3 + 0.25 * gj**2 * gi - 0.1 * gj**3
    field = fields.WaveField(X, Y, values - values.min(), np.ones_like(values),
                             np.zeros_like(values), tp=values + 40.0)
    x = rng.uniform(X[0], X[-1], 400)
    y = rng.uniform(Y[0], Y[-1], 400)
    i = np.interp(x, X, np.arange(X.size))
    j = np.interp(y, Y, np.arange(Y.size))
    expected = 2.0 + i - 0.5 * i**3 + 0.25 * j**2 * i - 0.1 * j**3
    np.testing.assert_allclose(field.sample(x, y).tp, expected + 40.0, rtol=0, atol=1e-12)
    # d/dx of the index is 1 / (cell width): the chain rule, cell by cell.
    cell = np.clip(np.searchsorted(X, x, side='right') - 1, 0, X.size - 2)
    d_di = 1.0 - 1.5 * i**2 + 0.25 * j**2
    np.testing.assert_allclose(field.gradient('tp', x, y)[0], d_di / np.diff(X)[cell],
                               rtol=1e-10, atol=1e-13)


def _natural_or_not_a_knot_2d(ax_values, points_i, points_j):
    """Brute force: 1-D not-a-knot splines along x at each row, then along y, per point."""
    from scipy.interpolate import make_interp_spline
    ny, nx = ax_values.shape
    rows = make_interp_spline(np.arange(nx), ax_values, k=3, axis=1)(points_i)   # (ny, P)
    return np.array([make_interp_spline(np.arange(ny), rows[:, p], k=3)(points_j[p])
                     for p in range(points_i.size)])


def test_cubic_is_the_tensor_product_not_a_knot_spline():
    """Independent check: scipy's 1-D not-a-knot splines applied along x then y agree."""
    rng = np.random.default_rng(5)
    values = rng.normal(size=(7, 11))
    field = fields.CurrentField(np.arange(11.0) * 3.0, np.arange(7.0) * 2.0 - 5.0,
                                values, values, interpolation='cubic')
    i = rng.uniform(0, 10, 60)
    j = rng.uniform(0, 6, 60)
    expected = _natural_or_not_a_knot_2d(values, i, j)
    np.testing.assert_allclose(field.sample(3.0 * i, 2.0 * j - 5.0).u, expected,
                               rtol=0, atol=1e-13)


def test_cubic_kernel_agrees_with_ndimage_map_coordinates():
    """The compiled 4 x 4 evaluation equals map_coordinates(order=3) of the same coefficients."""
    from scipy import ndimage
    rng = np.random.default_rng(6)
    nt, ny, nx = 2, 8, 13
    u = rng.normal(size=(nt, ny, nx))
    field = fields.CurrentField(np.arange(nx) * 10.0, np.arange(ny) * 20.0, u, 2 * u,
                                t=[0.0, 100.0])
    i = rng.uniform(0, nx - 1, 200)
    j = rng.uniform(0, ny - 1, 200)
    coef = field._coef[0]                           # (nt, ny + 2, nx + 2), ghosts included
    ref = [ndimage.map_coordinates(coef[k], [j + 1.0, i + 1.0], order=3, prefilter=False,
                                   mode='nearest') for k in range(nt)]
    s = field.sample(10.0 * i, 20.0 * j, 25.0)
    np.testing.assert_allclose(s.u, 0.75 * ref[0] + 0.25 * ref[1], rtol=0, atol=1e-13)


def test_cubic_passes_through_every_node_of_every_slab():
    """Exact at grid nodes, uneven axes, each forecast time."""
    rng = np.random.default_rng(7)
    hs = rng.uniform(0.0, 5.0, (T.size, Y.size, X.size))
    waves = make_waves(hs=hs, tp=None, interpolation='cubic')
    for k, tk in enumerate(T):
        s = waves.sample(X[np.newaxis, :], Y[:, np.newaxis], tk)
        np.testing.assert_allclose(s.hs, hs[k], rtol=0, atol=1e-13)


def test_cubic_error_is_fourth_order_and_bilinear_second():
    """On a smooth field the max error falls as h⁴ (cubic) and h² (bilinear), edges included."""
    def f(x, y):
        return np.sin(1.3 * x + 0.4) * np.cos(0.9 * y - 0.2)

    q = np.linspace(0.0, 4.0, 301)
    qx, qy = np.meshgrid(q, q)
    errors = {'cubic': [], 'linear': []}
    for n in (21, 41, 81):
        ax = np.linspace(0.0, 4.0, n)
        gx, gy = np.meshgrid(ax, ax)
        for kind in errors:
            field = fields.CurrentField(ax, ax, f(gx, gy), 0 * gx, interpolation=kind)
            errors[kind].append(np.abs(field.sample(qx, qy).u - f(qx, qy)).max())
    cubic_order = np.log2(np.array(errors['cubic'][:-1]) / errors['cubic'][1:])
    linear_order = np.log2(np.array(errors['linear'][:-1]) / errors['linear'][1:])
    assert np.all((cubic_order > 3.7) & (cubic_order < 4.5)), cubic_order
    assert np.all((linear_order > 1.8) & (linear_order < 2.2)), linear_order
    assert errors['cubic'][-1] < 1e-6 < errors['linear'][-1]


def test_cubic_first_derivative_is_continuous_across_cell_edges():
    """Across a node the cubic's slope does not jump; the bilinear's jumps by Δ²f / h."""
    ax = np.linspace(0.0, 2.0, 11)
    h = ax[1] - ax[0]
    gx, gy = np.meshgrid(ax, ax)
    values = np.exp(gx) * (1.0 + 0.0 * gy)
    eps = 1e-9 * h
    for k in (1, 4, 9):
        x = np.array([ax[k] - eps, ax[k] + eps])
        cubic = fields.CurrentField(ax, ax, values, values).gradient('u', x, 0.7)[0]
        linear = fields.CurrentField(ax, ax, values, values,
                                     interpolation='linear').gradient('u', x, 0.7)[0]
        jump = (np.exp(ax[k + 1]) - 2 * np.exp(ax[k]) + np.exp(ax[k - 1])) / h
        assert abs(cubic[1] - cubic[0]) < 1e-6 * jump
        assert linear[1] - linear[0] == pytest.approx(jump, rel=1e-6)


def test_cubic_time_interpolation_and_held_times():
    """Linear in time between cubic slabs; hold_time takes the first/last slab outside."""
    rng = np.random.default_rng(8)
    hs = rng.uniform(1.0, 4.0, (T.size, Y.size, X.size))
    waves = make_waves(hs=hs, tp=None, interpolation='cubic')
    single = [make_waves(hs=hs[k], dir_x=np.ones((Y.size, X.size)),
                         dir_y=np.zeros((Y.size, X.size)), tp=None, t=None,
                         interpolation='cubic') for k in range(T.size)]
    x = rng.uniform(X[0], X[-1], 50)
    y = rng.uniform(Y[0], Y[-1], 50)
    a = single[1].sample(x, y).hs
    b = single[2].sample(x, y).hs
    np.testing.assert_allclose(waves.sample(x, y, 5400.0).hs, 0.75 * a + 0.25 * b,
                               rtol=0, atol=1e-13)
    np.testing.assert_allclose(waves.sample(x, y, -5.0, hold_time=True).hs,
                               single[0].sample(x, y).hs, rtol=0, atol=1e-13)
    np.testing.assert_allclose(waves.sample(x, y, 1e7, hold_time=True).hs, b,
                               rtol=0, atol=1e-13)
    with pytest.raises(ValueError, match=r't = 10801\.0 s is outside'):
        waves.sample(x, y, 10801.0)
    # hold_time on the bilinear path too, equal to the end slab exactly.
    lin = make_waves(hs=hs, tp=None)
    np.testing.assert_array_equal(lin.sample(x, y, 2e4, hold_time=True).hs,
                                  lin.sample(x, y, T[-1]).hs)


@pytest.mark.parametrize('point, fragment', [
    ((1000.5, 0.0, 0.0), r'x = 1000\.5 m is outside the wave field x range \[0\.0, 1000\.0\]'),
    ((0.0, -51.0, 0.0), r'y = -51\.0 m is outside'),
    ((0.0, 0.0, -1.0), r't = -1\.0 s is outside the wave field t range'),
    ((np.nan, 0.0, 0.0), 'x must be finite, got nan'),
    ((0.0, np.inf, 0.0), 'y must be finite, got inf'),
    ((0.0, 0.0, np.nan), 't must be finite, got nan'),
])
def test_cubic_samples_outside_are_refused_alike(point, fragment):
    """The cubic path raises the same ValueError, naming the coordinate."""
    with pytest.raises(ValueError, match=fragment):
        make_waves(interpolation='cubic').sample(*point)
    with pytest.raises(ValueError, match=fragment):
        make_waves(interpolation='cubic').gradient('hs', *point)


def test_cubic_nan_does_not_spread_and_follows_the_bilinear_rule():
    """Fill NaN cells from the nearest valid cell; a sample is NaN only where bilinear's is."""
    rng = np.random.default_rng(9)
    ax = np.arange(8) * 10.0
    hs = rng.uniform(1.0, 3.0, (6, 8))
    hs[:, 6:] = np.nan                             # no data in the two eastern columns
    nan_field = fields.WaveField(ax, ax[:6], hs, np.ones_like(hs), np.zeros_like(hs))
    filled = hs.copy()
    filled[:, 6:] = hs[:, 5:6]                     # nearest valid cell: the same row, column 5
    ref = fields.WaveField(ax, ax[:6], filled, np.ones_like(hs), np.zeros_like(hs))
    lin = fields.WaveField(ax, ax[:6], hs, np.ones_like(hs), np.zeros_like(hs),
                           interpolation='linear')
    gx, gy = np.meshgrid(np.linspace(0, 70, 141), np.linspace(0, 50, 101))
    got = nan_field.sample(gx, gy).hs
    nan_linear = np.isnan(lin.sample(gx, gy).hs)
    np.testing.assert_array_equal(np.isnan(got), nan_linear)
    assert nan_linear.any() and not nan_linear.all()
    np.testing.assert_allclose(got[~nan_linear], ref.sample(gx, gy).hs[~nan_linear],
                               rtol=0, atol=1e-14)
    np.testing.assert_array_equal(nan_field.has_data(gx, gy), ~nan_linear)
    # The existing 3 x 2 example: NaN only where its weight is non-zero.
    hs = np.ones((2, 3))
    hs[0, 2] = np.nan
    waves = fields.WaveField([0.0, 1.0, 2.0], [0.0, 1.0], hs, np.ones((2, 3)), np.zeros((2, 3)))
    s = waves.sample(np.array([0.5, 1.0, 1.5, 1.5]), np.array([0.5, 0.5, 0.5, 1.0]))
    assert np.isnan(s.hs).tolist() == [False, False, True, False]


def test_cubic_overshoot_is_floored_at_zero_for_hs_only():
    """Ringing below a step takes the spline below 0: hs is floored there, a current is not."""
    ax = np.arange(10) * 1.0
    step = np.where(ax >= 5, 4.0, 0.0) * np.ones((3, 1))
    waves = fields.WaveField(ax, [0.0, 1.0, 2.0], step, np.ones_like(step), np.zeros_like(step))
    current = fields.CurrentField(ax, [0.0, 1.0, 2.0], step, step)
    x = np.linspace(0.0, 9.0, 901)
    raw = current.sample(x, 1.0).u
    hs = waves.sample(x, 1.0).hs
    assert raw.min() < -0.05                       # the spline really overshoots
    np.testing.assert_array_equal(hs, np.maximum(raw, 0.0))


def test_cubic_direction_is_renormalised_or_undefined():
    """Cubic directions are unit vectors; where opposite ones cancel, (0, 0)."""
    ax = np.arange(4.0)
    dir_x = np.array([[1.0, 1.0, -1.0, -1.0]] * 4)
    waves = fields.WaveField(ax, ax, np.ones((4, 4)), dir_x, np.full((4, 4), 0.3))
    s = waves.sample(np.array([0.2, 1.2, 2.7]), 1.5)
    np.testing.assert_allclose(np.hypot(s.dir_x, s.dir_y), 1.0, rtol=1e-15)
    # Half way, dir_x cancels and dir_y (0.3 everywhere) is all that is left.
    s = waves.sample(1.5, 1.5)
    assert (float(s.dir_x), float(s.dir_y)) == pytest.approx((0.0, 1.0), abs=1e-14)
    cancel = fields.WaveField(ax, ax, np.ones((4, 4)), dir_x, np.zeros((4, 4)))
    s = cancel.sample(1.5, np.array([0.0, 2.5]))
    assert s.dir_x.tolist() == [0.0, 0.0] and s.dir_y.tolist() == [0.0, 0.0]


def test_has_data_never_raises():
    """has_data is False outside the box, for non-finite points and outside the forecast."""
    waves = make_waves()
    x = np.array([10.0, 1000.5, np.nan, 10.0, 10.0])
    t = np.array([0.0, 0.0, 0.0, 10801.0, np.inf])
    assert waves.has_data(x, 0.0, t).tolist() == [True, False, False, False, False]
    held = waves.has_data(x, 0.0, t, hold_time=True)
    assert held.tolist() == [True, False, False, True, False]


def test_cubic_broadcasting_shapes():
    """x, y, t broadcast against each other on the cubic path as on the bilinear one."""
    waves = make_waves(interpolation='cubic')
    s = waves.sample(X[:, np.newaxis], Y[np.newaxis, :], T[1])
    assert s.hs.shape == s.dir_x.shape == s.tp.shape == (X.size, Y.size)
    np.testing.assert_allclose(s.hs, waves.hs[1].T, rtol=0, atol=1e-12)
    assert waves.sample(1.0, 2.0, np.array([[0.0, 5.0]])).hs.shape == (1, 2)
    assert waves.sample(np.zeros((0,)), 2.0).hs.shape == (0,)


def test_land_mask_lookup_is_the_same_on_even_and_uneven_axes():
    """Evenly spaced centres take the arithmetic path; it must agree with searchsorted's."""
    rng = np.random.default_rng(3)
    x = np.arange(40) * 2500.0 - 3e4
    y = np.arange(30) * 2500.0 + 1e4
    land = rng.random((30, 40)) < 0.4
    even = fields.LandMask(x, y, land)
    uneven = fields.LandMask(x, y, land)
    uneven._x_step = uneven._y_step = None               # force the searchsorted path
    px = rng.uniform(x[0] - 5e3, x[-1] + 5e3, 20000)
    py = rng.uniform(y[0] - 5e3, y[-1] + 5e3, 20000)
    px[:39] = 0.5 * (x[:-1] + x[1:])                     # exactly on the cells' edges
    np.testing.assert_array_equal(even.is_land(px, py), uneven.is_land(px, py))


@pytest.mark.parametrize('uneven', [False, True])
def test_segments_hit_finds_every_land_cell_a_segment_crosses(uneven):
    """Against a brute force of 20000 samples per segment on a random mask."""
    rng = np.random.default_rng(4)
    x = np.arange(25) * 1000.0
    y = np.arange(20) * 1000.0
    if uneven:                          # cells of 500 m to 1.5 km (the edges' search)
        x, y = (np.concatenate(([0.0], np.cumsum(rng.uniform(500.0, 1500.0, v.size - 1))))
                for v in (x, y))
    mask = fields.LandMask(x, y, rng.random((20, 25)) < 0.08)
    a = rng.uniform((-2e3, -2e3), (26e3, 21e3), (300, 2))
    b = rng.uniform((-2e3, -2e3), (26e3, 21e3), (300, 2))
    u = np.linspace(0.0, 1.0, 20001)[:, None]
    brute = mask.is_land(a[:, 0] + u * (b[:, 0] - a[:, 0]),
                         a[:, 1] + u * (b[:, 1] - a[:, 1])).any(axis=0)
    hit = mask.segments_hit(a[:, 0], a[:, 1], b[:, 0], b[:, 1])
    # The samples are 1/20000 of a segment apart: a clip shorter than that is the only
    # way they may miss what the exact test finds, never the other way round.
    assert not (brute & ~hit).any()
    assert (hit & ~brute).sum() <= 2 and brute.sum() > 100
    assert not mask.segments_hit(-5e3, -5e3, -5e3, 30e3)[0]      # outside the mask


# --- known answers for the mutation run (issue #11) --------------------------------------

def bilinear_nan_by_hand(hs, xa, ya, ta, x, y, t, hold=False):
    """Return True where a corner of non-zero weight, in a slab of non-zero weight, is NaN."""
    def cell(axis, q):
        q = min(max(q, axis[0]), axis[-1])
        i = min(int(np.searchsorted(axis, q, side='right')) - 1, axis.size - 2)
        return i, (q - axis[i]) / (axis[i + 1] - axis[i])

    out = []
    for xq, yq, tq in zip(x, y, t):
        i, fx = cell(xa, xq)
        j, fy = cell(ya, yq)
        k, ft = cell(ta, tq)
        bad = False
        for kk, wt in ((k, 1.0 - ft), (k + 1, ft)):
            for jj, ii, w in ((j, i, (1 - fx) * (1 - fy)), (j, i + 1, fx * (1 - fy)),
                              (j + 1, i, (1 - fx) * fy), (j + 1, i + 1, fx * fy)):
                bad = bad or (wt != 0.0 and w != 0.0 and np.isnan(hs[kk, jj, ii]))
        out.append(bad)
    return np.array(out)


def test_has_data_is_the_bilinear_nan_rule_point_by_point():
    """has_data = inside, finite, in the forecast and no NaN corner of non-zero weight."""
    xa, ya, ta = np.array([10.0, 20.0, 40.0, 50.0]), np.array([-5.0, 5.0, 15.0]), \
        np.array([100.0, 200.0, 400.0])
    hs = np.ones((3, 3, 4))
    hs[0, 1, 1] = hs[1, 0, 3] = hs[2, 2, 0] = np.nan
    for interpolation in ('linear', 'cubic'):
        waves = fields.WaveField(xa, ya, hs, np.ones_like(hs), np.zeros_like(hs), t=ta,
                                 interpolation=interpolation)
        rng = np.random.default_rng(11)
        x = np.concatenate([rng.uniform(10.0, 50.0, 300), np.repeat(xa, 9)])
        y = np.concatenate([rng.uniform(-5.0, 15.0, 300), np.tile(np.repeat(ya, 3), 4)])
        t = np.concatenate([rng.uniform(100.0, 400.0, 300), np.tile(ta, 12)])
        want = ~bilinear_nan_by_hand(hs, xa, ya, ta, x, y, t)
        np.testing.assert_array_equal(waves.has_data(x, y, t), want)
        np.testing.assert_array_equal(np.isfinite(waves.sample(x, y, t).hs), want)
        # Held times take the end slabs; without hold they are not in the forecast.
        early = waves.has_data(x[:50], y[:50], 50.0, hold_time=True)
        np.testing.assert_array_equal(early, ~bilinear_nan_by_hand(hs, xa, ya, ta, x[:50],
                                                                   y[:50], np.full(50, 100.0)))
        assert not waves.has_data(x[:50], y[:50], 50.0).any()
        late = waves.has_data(x[:50], y[:50], 1e6, hold_time=True)
        np.testing.assert_array_equal(late, ~bilinear_nan_by_hand(hs, xa, ya, ta, x[:50],
                                                                  y[:50], np.full(50, 400.0)))
    # The forecast's ends, within 1e-9 of its span (300 s): 3e-7 s.
    waves = fields.WaveField(xa, ya, np.ones((3, 3, 4)), np.ones((3, 3, 4)), np.zeros((3, 3, 4)),
                             t=ta)
    t_edge = np.array([100.0 - 2e-7, 100.0 - 4e-7, 400.0 + 2e-7, 400.0 + 4e-7, 100.0, 400.0])
    assert waves.has_data(30.0, 0.0, t_edge).tolist() == [True, False, True, False, True, True]
    assert waves.has_data(30.0, 0.0).tolist() is False            # t = 0 by default
    single = fields.WaveField(xa, ya, np.ones((3, 4)), np.ones((3, 4)), np.zeros((3, 4)))
    assert single.has_data(30.0, 0.0, 1e9).tolist() is True       # one slab: every time
    two = fields.WaveField(xa, ya, np.ones((2, 3, 4)), np.ones((2, 3, 4)), np.zeros((2, 3, 4)),
                           t=[0.0, 10.0])
    assert two.has_data(30.0, 0.0, [5.0, 11.0]).tolist() == [True, False]


def test_contains_and_locate_edges_are_a_billionth_of_the_span():
    """Points within 1e-9 of an axis' span beyond its ends are on the edge, and clipped there."""
    xa, ya = np.array([100.0, 150.0, 300.0]), np.array([1000.0, 1200.0])
    z = np.zeros((2, 3))
    cur = fields.CurrentField(xa, ya, z + xa, z + ya[:, None], interpolation='linear')
    # Spans 200 m and 200 m: a tolerance of 2e-7 m.
    x = np.array([100.0 - 1e-7, 100.0 - 3e-7, 300.0 + 1e-7, 300.0 + 3e-7, 200.0, 200.0, 200.0,
                  200.0])
    y = np.array([1100.0, 1100.0, 1100.0, 1100.0, 1000.0 - 1e-7, 1000.0 - 3e-7, 1200.0 + 1e-7,
                  1200.0 + 3e-7])
    assert cur.contains(x, y).tolist() == [True, False, True, False, True, False, True, False]
    inside = cur.contains(x, y)
    s = cur.sample(x[inside], y[inside])
    np.testing.assert_array_equal(s.u, [100.0, 300.0, 200.0, 200.0])   # clipped to the ends
    np.testing.assert_array_equal(s.v, [1100.0, 1100.0, 1000.0, 1200.0])
    for xq, yq in zip(x[~inside], y[~inside]):
        with pytest.raises(ValueError, match='is outside the current field'):
            cur.sample(xq, yq)


def test_linear_gradient_on_a_node_is_the_cell_above():
    """On a cell edge the bilinear gradient is that of the cell above/right of it."""
    xa = np.array([0.0, 1.0, 3.0])
    u = np.array([[0.0, 2.0, 3.0], [0.0, 2.0, 3.0]])             # slopes 2, then 0.5
    cur = fields.CurrentField(xa, [0.0, 1.0], u, np.zeros((2, 3)), interpolation='linear')
    dx, dy = cur.gradient('u', np.array([0.5, 1.0, 3.0]), 0.5)
    assert dx.tolist() == [2.0, 0.5, 0.5] and dy.tolist() == [0.0, 0.0, 0.0]


def test_gradient_times_default_to_zero_and_hold_only_when_asked():
    """gradient() is asked at t = 0 by default; a time outside raises unless held."""
    gx, gy = np.meshgrid(X, Y)
    u = np.stack([linear(gx, gy, tk) * (1.0 + tk / 3600.0) for tk in T])
    cur = fields.CurrentField(X, Y, u, np.zeros_like(u), t=T, interpolation='linear')
    assert cur.gradient('u', 300.0, 10.0)[0] == pytest.approx(0.002, rel=1e-12)
    assert cur.gradient('u', 300.0, 10.0, 10800.0)[0] == pytest.approx(0.002 * 4.0, rel=1e-12)
    assert cur.gradient('u', 300.0, 10.0, 2e5, hold_time=True)[0] == pytest.approx(0.008,
                                                                                   rel=1e-12)
    with pytest.raises(ValueError, match='t = 200000.0 s is outside the current field t range'):
        cur.gradient('u', 300.0, 10.0, 2e5)


def test_cubic_gradient_of_a_direction_ignores_nan_heights():
    """The NaN mask belongs to hs: a direction's gradient is finite where hs has no data."""
    hs = np.ones((4, 5))
    hs[1, 2] = np.nan
    gx, gy = np.meshgrid(np.arange(5.0), np.arange(4.0))
    # Unit vectors (the field stores unit vectors): dir_y linear, so its spline is exact.
    dir_y = 0.1 * gx + 0.05 * gy - 0.3
    waves = fields.WaveField(np.arange(5.0), np.arange(4.0), hs, np.sqrt(1.0 - dir_y ** 2),
                             dir_y)
    dyx, dyy = waves.gradient('dir_y', 2.0, 1.0)
    assert (float(dyx), float(dyy)) == pytest.approx((0.1, 0.05), abs=1e-12)
    assert np.isnan(waves.gradient('hs', 2.0, 1.0)[0])
    # dir_x = sqrt(1 - dir_y²) is smooth: its spline's gradient is close to d/dx, d/dy of it.
    dxx, dxy = waves.gradient('dir_x', 2.2, 1.3)
    at = 0.1 * 2.2 + 0.05 * 1.3 - 0.3
    slope = -at / np.sqrt(1.0 - at * at)
    assert (float(dxx), float(dxy)) == pytest.approx((0.1 * slope, 0.05 * slope), abs=2e-5)


def test_linear_direction_of_any_length_is_renormalised():
    """Direction vectors (3, 4) sample as (0.6, 0.8); cancelling ones as (0, 0)."""
    z = np.zeros((2, 2))
    waves = fields.WaveField([0, 1], [0, 1], z + 1.0, z + 3.0, z + 4.0, interpolation='linear')
    s = waves.sample(0.3, 0.6)
    assert (float(s.dir_x), float(s.dir_y)) == pytest.approx((0.6, 0.8), abs=1e-15)
    cancel = fields.WaveField([0, 1], [0, 1], z + 1.0, [[3.0, -3.0], [3.0, -3.0]],
                              [[4.0, -4.0], [4.0, -4.0]], interpolation='linear')
    s = cancel.sample(0.5, 0.5)
    assert (float(s.dir_x), float(s.dir_y)) == (0.0, 0.0)
    # Just defined: unit vectors 2e-6 rad either side of ±x interpolate to a vector of
    # length 2e-6, still renormalised.
    a = 2e-6
    short = fields.WaveField([0, 1], [0, 1], z + 1.0, [[np.cos(a), -np.cos(a)]] * 2,
                             z + np.sin(a), interpolation='linear')
    assert float(short.sample(0.5, 0.5).dir_y) == pytest.approx(1.0, abs=1e-9)


def test_stored_directions_are_unit_vectors_in_every_slab():
    """Each slab's vectors stored as v/|v| (unit ones as given, (0, 0) kept), 1e300 too."""
    dx = np.array([[[3.0, 1.0]], [[0.6, 0.0]], [[1e300, 0.0]]]).repeat(2, axis=1)
    dy = np.array([[[4.0, 0.0]], [[0.8, 0.0]], [[1e300, -2.0]]]).repeat(2, axis=1)
    waves = fields.WaveField([0, 1], [0, 1], np.ones(dx.shape), dx, dy, t=[0.0, 1.0, 2.0],
                             interpolation='linear')
    half = np.sqrt(0.5)
    want_x = np.array([[[0.6, 1.0]], [[0.6, 0.0]], [[half, 0.0]]]).repeat(2, axis=1)
    want_y = np.array([[[0.8, 0.0]], [[0.8, 0.0]], [[half, -1.0]]]).repeat(2, axis=1)
    np.testing.assert_allclose(waves.dir_x, want_x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(waves.dir_y, want_y, rtol=0, atol=1e-15)
    # Nothing to renormalise: the given arrays themselves, no copy.
    ux, uy = np.array([[[1.0, 0.0]]] * 3), np.array([[[0.0, -1.0]]] * 3)
    assert fields._unit_directions(ux, uy, None) == (ux, uy)
    assert fields._unit_directions(ux, uy, None)[0] is ux


def test_linear_current_field_in_time():
    """A linear current field: both components, t = 0 by default, held times only when asked."""
    gx, gy = np.meshgrid(X, Y)
    u = np.stack([linear(gx, gy, tk) for tk in T])
    cur = fields.CurrentField(X, Y, u, -2.0 * u, t=T, interpolation='linear')
    s = cur.sample(300.0, 10.0)
    assert (float(s.u), float(s.v)) == pytest.approx((linear(300.0, 10.0),
                                                      -2.0 * linear(300.0, 10.0)), rel=1e-12)
    s = cur.sample(300.0, 10.0, -50.0, hold_time=True)
    assert float(s.u) == pytest.approx(linear(300.0, 10.0, 0.0), rel=1e-12)
    with pytest.raises(ValueError, match='t = -50.0 s is outside the current field t range'):
        cur.sample(300.0, 10.0, -50.0)
    cubic = fields.CurrentField(X, Y, u, -2.0 * u, t=T)
    with pytest.raises(ValueError, match='t = -50.0 s is outside the current field t range'):
        cubic.sample(300.0, 10.0, -50.0)
    # Held: the first slab's value (the cubic is in index space: not linear on uneven axes).
    assert cubic.sample(300.0, 10.0, -50.0, hold_time=True).u == cubic.sample(300.0, 10.0, 0.0).u
    waves = make_waves()
    assert float(waves.sample(300.0, 10.0).hs) == pytest.approx(linear(300.0, 10.0), rel=1e-12)


def test_cubic_on_three_nodes_is_the_natural_spline():
    """An axis of 3 nodes takes the natural cubic spline (zero second derivative at its ends)."""
    from scipy.interpolate import CubicSpline
    xa = np.array([0.0, 1.0, 2.0])
    row = np.array([1.0, 4.0, 2.0])
    u = np.vstack([row, row])
    cur = fields.CurrentField(xa, [0.0, 1.0], u, np.zeros((2, 3)))
    q = np.linspace(0.0, 2.0, 17)
    np.testing.assert_allclose(cur.sample(q, 0.5).u, CubicSpline(xa, row, bc_type='natural')(q),
                               rtol=0, atol=1e-13)
    # Two time slabs of 3 x 3 nodes, the second a different natural spline in y.
    col = np.array([0.0, -3.0, 5.0])
    v = np.stack([np.tile(row, (3, 1)), np.tile(col[:, None], (1, 3))])
    cur = fields.CurrentField(xa, xa, v, v, t=[0.0, 1.0])
    np.testing.assert_allclose(cur.sample(1.0, q, 1.0).v,
                               CubicSpline(xa, col, bc_type='natural')(q), rtol=0, atol=1e-13)


def test_a_slab_wholly_without_data():
    """A slab that is all NaN has no data anywhere; the other slab keeps its values."""
    hs = np.stack([np.full((4, 4), np.nan), np.full((4, 4), 2.0)])
    waves = fields.WaveField(np.arange(4.0), np.arange(4.0), hs, np.ones_like(hs),
                             np.zeros_like(hs), t=[0.0, 10.0])
    assert np.isnan(waves.sample(1.5, 1.5, 0.0).hs)
    assert float(waves.sample(1.5, 1.5, 10.0).hs) == pytest.approx(2.0, abs=1e-14)
    assert waves.has_data(1.5, 1.5, [0.0, 10.0]).tolist() == [False, True]


def test_inputs_are_copied_float_and_the_callers_arrays_left_writable():
    """Axes, values and land are float/bool copies; the caller's arrays stay theirs."""
    x, y = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    hs = np.ones((2, 2))
    waves = fields.WaveField(x, y, hs, hs, 0 * hs)
    x[0] = hs[0, 0] = -7.0                       # writable, and not the field's
    assert waves.x[0] == 0.0 and waves.hs[0, 0, 0] == 1.0
    ints = fields.CurrentField([0, 1], [0, 1], [[0, 1], [2, 3]], [[0, 0], [0, 0]])
    assert ints.x.dtype == ints.y.dtype == ints.u.dtype == np.float64
    land = np.zeros((2, 2), dtype=bool)
    mask = fields.LandMask([0.0, 1.0], [0.0, 1.0], land)
    land[0, 0] = True
    assert not mask.land[0, 0]
    with pytest.raises(ValueError):
        mask.land[0, 0] = True
    assert fields.LandMask([0.0, 1.0], [0.0, 1.0], [[0, 1], [1, 0]]).land.dtype == bool


@pytest.mark.parametrize('call, message', [
    (lambda: fields.WaveField([0.0, 0.5, 0.4], [0, 1], np.ones((2, 3)), np.ones((2, 3)),
                              np.zeros((2, 3))),
     'x must increase strictly, got 0.5 m then 0.4 m at index 2'),
    (lambda: fields.WaveField([0, 1], [0, 1], np.ones((2, 2)), np.ones((2, 2)),
                              np.zeros((2, 2)), t=[5.0, 1.0]),
     't must increase strictly, got 5.0 s then 1.0 s at index 1'),
    (lambda: fields.WaveField([0, 1], [0, 1], [[1.0, 0.0], [-2.0, 1.0]], np.ones((2, 2)),
                              np.zeros((2, 2))),
     'hs must be >= 0.0, got -2.0 at index (0, 1, 0)'),
    (lambda: fields.WaveField([0, 1], [0, 1], np.ones((2, 2)), np.ones((2, 2)),
                              np.zeros((2, 2)), tp=[[1.0, 1.0], [1.0, -0.5]]),
     'tp must be >= 0.0, got -0.5 at index (0, 1, 1)'),
    (lambda: fields.CurrentField([0, 1], [0, 1], [[0.0, np.inf], [0.0, 0.0]], np.zeros((2, 2))),
     'u must be finite, got inf at index (0, 0, 1)'),
    (lambda: fields.CurrentField({'a': 1}, [0, 1], np.zeros((2, 2)), np.zeros((2, 2))),
     "x must be a 1-D array of numbers, got {'a': 1}"),
    (lambda: fields.CurrentField([0, 1], [0, 1], 'calm', np.zeros((2, 2))),
     "u must be an array of numbers, got 'calm'"),
    (lambda: fields.UniformCurrent(0.0, 0.0).to_current_field([0.0], [0.0, 1.0]),
     'x must be a 1-D array of at least 2 values, got shape (1,)'),
    (lambda: fields.UniformCurrent(0.0, 0.0).to_current_field([0.0, 1.0], [2.0, 1.0]),
     'y must increase strictly, got 2.0 m then 1.0 m at index 1'),
    (lambda: fields.UniformCurrent(0.0, 0.0).to_current_field([1.0, 0.0], [0.0, 1.0]),
     'x must increase strictly, got 1.0 m then 0.0 m at index 1'),
    (lambda: fields.UniformWaves(1.0, 0.0).to_wave_field([0.0, 1.0], [np.nan, 1.0]),
     'y must be finite, got nan at index 0'),
    (lambda: fields.LandMask([0.0, 1.0], [1.0, 0.0], np.zeros((2, 2))),
     'y must increase strictly, got 1.0 m then 0.0 m at index 1'),
    (lambda: fields.LandMask([1.0, 0.0], [0.0, 1.0], np.zeros((2, 2))),
     'x must increase strictly, got 1.0 m then 0.0 m at index 1'),
    (lambda: fields.LandMask([0.0, 1.0], [0.0, 1.0], np.array([['a', 'b'], ['c', 'd']])),
     'land must be booleans, got dtype <U1'),
    (lambda: fields.UniformCurrent(np.nan, 0.0), 'u must be finite, got nan'),
    (lambda: fields.UniformCurrent(0.0, np.inf), 'v must be finite, got inf'),
    (lambda: fields.ShearCurrent(np.nan), 'shear_per_s must be finite, got nan'),
    (lambda: fields.ShearCurrent(0.1, y0_m=np.inf), 'y0_m must be finite, got inf'),
    (lambda: fields.ShearCurrent(0.1, u0_ms=np.nan), 'u0_ms must be finite, got nan'),
    (lambda: fields.BandCurrent(np.nan, 1.0), 'drift_ms must be finite, got nan'),
    (lambda: fields.BandCurrent(1.0, np.inf), 'half_width_m must be finite, got inf'),
    (lambda: fields.BandCurrent(1.0, 1.0, axis_xy=5.0),
     'axis_xy must be (x, y) in metres, got 5.0'),
    (lambda: fields.BandCurrent(1.0, 1.0, axis_xy=(np.nan, 0.0)),
     'axis_xy x must be finite, got nan'),
    (lambda: fields.BandCurrent(1.0, 1.0, axis_xy=(0.0, np.inf)),
     'axis_xy y must be finite, got inf'),
    (lambda: fields.BandCurrent(1.0, 1.0, axis_yaw=np.nan), 'axis_yaw must be finite, got nan'),
    (lambda: fields.UniformWaves(np.nan, 0.0), 'hs_m must be finite, got nan'),
    (lambda: fields.UniformWaves(1.0, np.inf), 'toward_yaw must be finite, got inf'),
    (lambda: fields.UniformWaves(1.0, 0.0, tp_s=np.nan), 'tp_s must be finite, got nan'),
    (lambda: fields.UniformWaves(1.0, 0.0, tp_s=-2.0), 'tp_s must be >= 0, got -2.0'),
    (lambda: fields.ScalarField([0.0, 1.0], [0.0, 1.0], [[1.0, np.nan], [1.0, 1.0]]),
     'values must be finite, got nan at index (0, 0, 1)'),
    (lambda: fields.ScalarField([0.0, 1.0], [0.0, 1.0], np.ones((2, 2)), 'k').sample(2.0, 0.5),
     'x = 2.0 m is outside the k field x range [0.0, 1.0] m'),
    (lambda: make_waves().sample(10.0, 400.0, 0.0),
     'y = 400.0 m is outside the wave field y range [-50.0, 300.0] m'),
])
def test_refusals_word_the_whole_message(call, message):
    """Each refusal names the parameter (and unit), the rule and the value, word for word."""
    with pytest.raises(ValueError) as err:
        call()
    assert str(err.value) == message


def test_smallest_legal_analytic_seas_and_their_defaults():
    """Heights and periods of 0 are legal; tp defaults to None; analytic grids to cubic."""
    calm = fields.UniformWaves(0.0, 0.0)
    assert calm.tp_s is None and calm.sample(0.0, 0.0).tp is None
    assert fields.UniformWaves(0.5, 0.0, tp_s=0.0).tp_s == 0.0
    assert fields.UniformWaves(0.5, 0.0, tp_s=0.5).sample(0.0, 0.0).tp == 0.5
    assert fields.WaveField([0, 1], [0, 1], np.ones((2, 2)), np.ones((2, 2)), np.zeros((2, 2)),
                            tp=np.full((2, 2), 0.5)).tp[0, 0, 0] == 0.5
    assert fields.ShearCurrent(0.5).sample(0.0, 3.0).u == pytest.approx(1.5, abs=1e-15)
    grid = fields.UniformCurrent(0.5, 0.0).to_current_field([0.0, 1.0], [0.0, 1.0])
    assert grid.interpolation == 'cubic' and float(grid.sample(0.5, 0.5).u) == 0.5


def test_band_current_off_the_origin_at_an_angle():
    """The distance across an axis through (10, 20) at 30°, and the drift's components."""
    yaw = math.radians(30.0)
    band = fields.BandCurrent(2.0, 100.0, axis_xy=(10.0, 20.0), axis_yaw=yaw)
    along, across = np.array([0.0, 40.0, -70.0]), np.array([25.0, -50.0, 80.0])
    x = 10.0 + along * math.cos(yaw) - across * math.sin(yaw)
    y = 20.0 + along * math.sin(yaw) + across * math.cos(yaw)
    drift = 2.0 * (1.0 - np.abs(across) / 100.0)
    np.testing.assert_allclose(band.drift(x, y), drift, rtol=1e-12)
    s = band.sample(x, y)
    np.testing.assert_allclose(s.u, drift * math.cos(yaw), rtol=1e-12)
    np.testing.assert_allclose(s.v, drift * math.sin(yaw), rtol=1e-12)


def test_scalar_field_is_bilinear_at_any_time():
    """A scalar field samples bilinearly, its time ignored."""
    k = fields.ScalarField([0.0, 2.0], [0.0, 1.0], [[1.0, 3.0], [2.0, 6.0]], name='k')
    np.testing.assert_allclose(k.sample(np.array([1.0, 0.0, 2.0]), np.array([0.5, 1.0, 0.0]),
                                        5e9), [3.0, 2.0, 3.0], rtol=1e-15)


def test_land_masks_on_strongly_uneven_axes_and_their_first_cell():
    """Uneven centres take their own edges; a point in the first half cell is in the mask."""
    xa = np.array([0.0, 1.0, 10.0, 11.0])           # edges -0.5, 0.5, 5.5, 10.5, 11.5
    land = np.array([[False, False, True, False]])
    mask = fields.LandMask(xa, [0.0], land)
    x = np.array([5.4, 5.6, 10.4, 10.6, -0.4, 11.4])
    assert mask.is_land(x, 0.0).tolist() == [False, True, True, False, False, False]
    first = fields.LandMask([0.0, 1.0, 2.0], [0.0, 1.0], [[True, False, False]] * 2)
    assert first.is_land([-0.4, -0.6], 0.5).tolist() == [True, False]
    assert first.contains([-0.4, -0.6], 0.5).tolist() == [True, False]


def test_segments_hit_of_read_only_points_is_the_same_compiled_kernel():
    """Read-only end points (a memory-mapped or broadcast array) add no compiled signature."""
    mask = fields.LandMask([0.0, 1.0, 2.0], [0.0], np.array([[False, True, False]]))
    ax, bx = np.array([0.2, 1.6]), np.array([1.8, 2.4])
    assert mask.segments_hit(ax, np.zeros(2), bx, np.zeros(2)).tolist() == [True, False]
    before = len(fields._segments_hit_kernel.signatures)
    frozen = [a.copy() for a in (ax, np.zeros(2), bx, np.zeros(2))]
    for a in frozen:
        a.flags.writeable = False
    assert mask.segments_hit(*frozen).tolist() == [True, False]
    assert len(fields._segments_hit_kernel.signatures) == before


def test_segments_touching_a_land_cell_only_at_an_edge_do_not_hit_it():
    """Exact on the cells: a segment from or to a land cell's edge, away from it, misses."""
    land = np.array([[False, True, False]])
    mask = fields.LandMask([0.0, 1.0, 2.0], [0.0], land)      # land for 0.5 <= x < 1.5
    # From the edge x = 0.5 away to the west; to the edge x = 0.5 from the west.
    hit = mask.segments_hit(np.array([0.5, -0.4, 0.2]), np.zeros(3),
                            np.array([-0.4, 0.5, 0.4]), np.zeros(3))
    assert hit.tolist() == [False, False, False]
    # From inside cell 0 east into cell 2 crosses the land cell; a segment wholly in cell 2,
    # next to it, does not.
    hit = mask.segments_hit(np.array([0.2, 1.6]), np.zeros(2), np.array([1.8, 2.4]), np.zeros(2))
    assert hit.tolist() == [True, False]
    empty = mask.segments_hit(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0))
    assert empty.shape == (0,) and empty.dtype == bool


def test_has_data_at_the_last_nodes_and_for_mixed_points():
    """On the last x or y node the lower cell's far corners have no weight; outside is False."""
    xa, ya = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 2.0])
    hs = np.ones((3, 3))
    hs[1, 1] = np.nan                                   # the centre node: no data
    waves = fields.WaveField(xa, ya, np.stack([hs, hs]), np.ones((2, 3, 3)), np.zeros((2, 3, 3)),
                             t=[0.5, 9.0], interpolation='linear')
    # (2, 0.5), (2, 1.5), (0.5, 2): the NaN node is a corner of their cell with zero weight.
    x = np.array([2.0, 2.0, 0.5, 2.0, 1.0, 5.0, 0.2])
    y = np.array([0.5, 1.5, 2.0, 1.0, 1.0, 0.2, 0.2])
    want = [True, True, True, True, False, False, False]
    assert waves.has_data(x, y, 3.0).tolist() == want
    assert waves.has_data(x, y, np.array([3.0] * 5 + [3.0, 20.0])).tolist() == want[:6] + [False]
    assert waves.has_data(2.0, 0.5).tolist() is False          # t = 0 by default, before 0.5
    assert waves.has_data(2.0, 0.5, 1.0).tolist() is True


def test_a_direction_shorter_than_the_threshold_is_undefined():
    """An interpolated direction shorter than 1e-6 (not zero) is returned as (0, 0)."""
    z = np.zeros((2, 2))
    a = 5e-7
    waves = fields.WaveField([0, 1], [0, 1], z + 1.0, [[np.cos(a), -np.cos(a)]] * 2,
                             z + np.sin(a), interpolation='linear')
    s = waves.sample(0.5, 0.5)
    assert (float(s.dir_x), float(s.dir_y)) == (0.0, 0.0)


def test_edges_are_a_billionth_of_the_whole_span_not_of_a_step():
    """The edge tolerance is 1e-9 of x[-1] − x[0] (and y), however the axis is spaced."""
    xa, ya = np.array([0.0, 900.0, 1000.0]), np.array([0.0, 900.0, 1000.0])
    waves = make_waves(x=xa, y=ya, hs=np.ones((3, 3)), dir_x=np.ones((3, 3)),
                       dir_y=np.zeros((3, 3)), tp=None, t=None)
    # Tolerance 1e-6 m; one of the first step (900 m) would be 9e-7 m.
    assert waves.contains([1000.0 + 9.5e-7, 500.0], [500.0, 1000.0 + 9.5e-7]).tolist() == \
        [True, True]


def test_a_segment_crossing_several_cells_is_looked_up_in_each():
    """One segment across four cells finds land in the last one only."""
    mask = fields.LandMask([0.0, 1.0, 2.0, 3.0], [0.0], [[False, False, False, True]])
    assert mask.segments_hit(0.6, 0.0, 3.4, 0.0).tolist() == [True]
    assert mask.segments_hit(0.6, 0.0, 2.4, 0.0).tolist() == [False]


def test_nearly_even_land_axes_are_not_taken_for_even_ones():
    """Steps 1, 1.5, 1 are uneven: each centre keeps its own cell."""
    mask = fields.LandMask([0.0, 1.0, 2.5, 3.5], [0.0], [[False, True, False, False]])
    # Edges -0.5, 0.5, 1.75, 3.0, 4.0: x = 1.7 is in cell 1 (land), x = 1.8 in cell 2.
    assert mask.is_land([1.7, 1.8, 0.4], 0.0).tolist() == [True, False, False]


def test_land_mask_refuses_non_finite_points_and_segments_naming_them():
    mask = fields.LandMask([0.0, 10.0, 20.0], [0.0, 10.0], [[False, True, False]] * 2)
    with pytest.raises(ValueError, match='x must be finite, got nan'):
        mask.is_land(np.nan, 1.0)
    with pytest.raises(ValueError, match='y must be finite, got inf'):
        mask.is_land(1.0, np.inf)
    good = (0.0, 1.0, 20.0, 9.0)
    for k, name in enumerate(('ax', 'ay', 'bx', 'by')):
        bad = list(good)
        bad[k] = np.nan
        with pytest.raises(ValueError, match=f'{name} must be finite, got nan'):
            mask.segments_hit(*bad)
    assert mask.segments_hit(*good).tolist() == [True]


def test_box_tests_include_their_edges_and_broadcast():
    """LandMask.contains: the cells' outer edges are inside; a grid's contains broadcasts."""
    mask = fields.LandMask([0.0, 10.0, 20.0], [0.0, 10.0], [[False] * 3] * 2)
    ex, ey = mask._x_edges, mask._y_edges                 # −5 … 25 and −5 … 15
    x = np.array([ex[0], ex[-1], ex[0] - 1e-9, ex[-1] + 1e-9, 10.0, 10.0, 10.0, 10.0])
    y = np.array([5.0, 5.0, 5.0, 5.0, ey[0], ey[-1], ey[0] - 1e-9, ey[-1] + 1e-9])
    assert mask.contains(x, y).tolist() == [True, True, False, False, True, True, False, False]
    waves = make_waves()
    ys = np.array([waves.y[0], waves.y[-1], waves.y[-1] + 1.0])
    assert waves.contains(waves.x[0], ys).tolist() == [True, True, False]
    assert waves.contains(ys * 0.0 + waves.x[-1] + 1.0, waves.y[0]).tolist() == [False] * 3


def test_lower_cell_is_searchsorted_on_even_and_uneven_axes():
    """The cell index of the kernels: searchsorted(axis, q, 'right') − 1, clipped to the cells."""
    rng = np.random.default_rng(4)
    for axis in (np.linspace(-3.0, 7.0, 11), np.cumsum(rng.uniform(0.01, 5.0, 40)),
                 np.array([0.0, 1.0]), np.array([0.0, 1.0, 100.0, 100.5, 1000.0])):
        q = np.concatenate((rng.uniform(axis[0], axis[-1], 500), axis, [axis[0], axis[-1]]))
        want = np.clip(np.searchsorted(axis, q, side='right') - 1, 0, axis.size - 2)
        got = [fields._lower(axis, v) for v in q]
        assert got == want.tolist()


def _wave_field_with_period(hs):
    """Return a cubic 3-slab wave field of ``hs`` (nt, 6, 7) with a period varying in space."""
    nt, ny, nx = hs.shape
    x, y = 1e3 * np.arange(nx), 2e3 * np.arange(ny)
    gy, gx = np.meshgrid(y, x, indexing='ij')
    ang = 0.3 + 1e-4 * gx[None] + 5e-5 * gy[None] + 0.1 * np.arange(nt)[:, None, None]
    tp = 8.0 + 1e-4 * gx[None] - 2e-4 * gy[None] + np.zeros((nt, 1, 1))
    return fields.WaveField(x, y, hs, np.cos(ang), np.sin(ang), tp=tp,
                            t=3600.0 * np.arange(nt))


def test_when_fitted_is_called_once_with_the_field_as_a_sample_fits_the_last_spline():
    """The forecast cache's hook: after the period's fit, once; never if nothing is fitted."""
    hs = 2.0 + 0.1 * np.arange(3 * 6 * 7, dtype=float).reshape(3, 6, 7) % 1.7
    field, calls = _wave_field_with_period(hs), []
    field.when_fitted(calls.append)
    x, y = np.array([500.0, 4321.0]), np.array([0.0, 7777.0])
    field.sample(x, y, 5000.0, period=False)
    assert calls == [] and field._coef_count == 3
    field.sample(x, y, 5000.0)
    assert calls == [field] and field._coef_count == 4
    field.sample(x, y, 5000.0)
    field.when_fitted(calls.append)                 # all fitted already: never called
    field.fit_splines()
    assert calls == [field]
    assert '_when_fitted' not in field.__getstate__()
    linear = fields.WaveField(field.x, field.y, field.hs, field.dir_x, field.dir_y, tp=field.tp,
                              t=field.t, interpolation='linear')
    linear.when_fitted(calls.append)
    linear.sample(x, y, 5000.0)
    assert calls == [field]


def test_a_sample_without_the_period_is_the_same_sample_and_fits_no_period_spline():
    hs = 2.0 + 0.1 * np.arange(3 * 6 * 7, dtype=float).reshape(3, 6, 7) % 1.7
    field = _wave_field_with_period(hs)
    x, y, t = np.array([500.0, 4321.0, 5999.0]), np.array([0.0, 7777.0, 9000.0]), 5000.0
    short = field.sample(x, y, t, period=False)
    assert short.tp is None
    assert field._coef_count == 3                   # the period's splines not fitted
    full = field.sample(x, y, t)
    assert field._coef_count == 4
    for name in ('hs', 'dir_x', 'dir_y'):           # bit for bit
        np.testing.assert_array_equal(getattr(short, name), getattr(full, name))
    # The period itself: tp at a node is the node's value (the spline interpolates).
    node = field.sample(3000.0, 4000.0, 3600.0)
    assert node.tp == pytest.approx(8.0 + 0.3 - 0.8, abs=1e-12)
    linear = fields.WaveField(field.x, field.y, field.hs, field.dir_x, field.dir_y, tp=field.tp,
                              t=field.t, interpolation='linear')
    assert linear.sample(x, y, t, period=False).tp is None
    np.testing.assert_array_equal(linear.sample(x, y, t, period=False).hs,
                                  linear.sample(x, y, t).hs)


def test_no_data_fixed_in_time_from_the_nan_mask():
    hs = np.full((3, 6, 7), 2.0)
    assert _wave_field_with_period(hs).no_data_fixed_in_time()            # no NaN at all
    hs[:, 1:3, 0] = np.nan
    assert _wave_field_with_period(hs).no_data_fixed_in_time()            # land: every slab
    hs[2, 4, 4] = np.nan
    assert not _wave_field_with_period(hs).no_data_fixed_in_time()        # a gap in one slab
    hs = np.full((1, 6, 7), 2.0)
    hs[0, 0, 0] = np.nan
    assert _wave_field_with_period(hs).no_data_fixed_in_time()            # one slab


@pytest.mark.parametrize('shape', [(2, 23, 31), (1, 4, 4), (1, 5, 9), (1, 9, 5), (1, 3, 8),
                                   (1, 8, 2)])
def test_a_slabs_splines_in_one_pass_are_the_rows_then_the_columns_bit_for_bit(shape):
    """The compiled slab pass takes each row's and column's operations in their order."""
    rng = np.random.default_rng(11)
    values = rng.normal(size=shape) * 10.0 ** rng.uniform(-3, 3, size=shape)
    values[:, 1:3, :2] = np.nan
    filled = np.stack([fields._fill_nan(slab) for slab in values])
    expected = np.ascontiguousarray(fields._prefilter(fields._prefilter(filled, 2), 1))
    got = fields._spline_coefficients(values)
    assert got.shape == (shape[0], shape[1] + 2, shape[2] + 2)
    assert got.tobytes() == expected.tobytes()
    # Independently: the spline through the coefficients passes through every (filled) node.
    for coef, nodes in zip(got, filled):
        np.testing.assert_allclose(_node_values(coef), nodes, rtol=0,
                                   atol=1e-12 * np.abs(nodes).max())


def _node_values(coef):
    """Return a padded tensor-product cubic B-spline's values at its nodes (weights 1, 4, 1)."""
    rows = (coef[:, :-2] + 4.0 * coef[:, 1:-1] + coef[:, 2:]) / 6.0
    return (rows[:-2] + 4.0 * rows[1:-1] + rows[2:]) / 6.0


def test_the_nearest_cells_are_reused_only_for_the_same_nan_cells():
    """A memo carries one mask's nearest cells to the next slab only when its NaNs are those."""
    base = np.arange(30.0).reshape(5, 6)
    first, same, other = base.copy(), base + 100.0, base + 200.0
    first[1, 1] = same[1, 1] = np.nan
    other[3, 4] = np.nan
    memo = {}
    out = [fields._fill_nan(slab, memo) for slab in (first, same, other)]
    for slab, got in zip((first, same, other), out):
        np.testing.assert_array_equal(got, fields._fill_nan(slab))
        assert not np.isnan(got).any()
    assert out[1][1, 1] == same[1, 0] or out[1][1, 1] in (same[0, 1], same[1, 2], same[2, 1])
    assert out[2][3, 4] in (other[2, 4], other[4, 4], other[3, 3], other[3, 5])
    assert out[2][1, 1] == other[1, 1]


def test_the_vectors_not_of_unit_length_are_those_hypot_says_even_at_the_tolerance():
    """The squared-length shortcut misses no vector whose length is off 1 by over UNIT_TOL."""
    rng = np.random.default_rng(21)
    angle = rng.uniform(0.0, 2.0 * math.pi, 200000)
    length = 1.0 + fields.UNIT_TOL * rng.uniform(-1.3, 1.3, angle.size)   # both sides of it
    length[:7] = [0.0, np.nan, np.inf, 1e-300, 1e300, 1.0, 1.0 + fields.UNIT_TOL]
    dx, dy = length * np.cos(angle), length * np.sin(angle)
    dx[1], dy[2] = np.nan, np.inf
    norm = np.hypot(dx, dy)
    expected = np.flatnonzero((np.abs(norm - 1.0) > fields.UNIT_TOL) & (norm != 0.0))
    got = fields._not_unit(dx.reshape(400, 500), dy.reshape(400, 500))
    np.testing.assert_array_equal(got, expected)
    assert 30000 < expected.size < 80000 and {2, 3, 4} <= set(expected.tolist())

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Forecast readers against files written in the publishers' layouts (SPEC §9)."""

import datetime
import math
import os

from forecast_files import write_grib_waves, write_netcdf_currents
import numpy as np
import pytest

from ship_routing.files import forecast as fc
from ship_routing.files.scenario import TrueUniformCurrent, TrueUniformWaves
from ship_routing.geo.chart import LambertChart

REF = datetime.datetime(2026, 1, 2, 6, tzinfo=datetime.timezone.utc)
#: A North Pacific crossing of the antimeridian.
ROUTE = (40.0, 165.0, 45.0, -160.0)
BOX = (160.0, 205.0, 35.0, 50.0)


def _chart():
    return LambertChart.for_route(*ROUTE)


def _node_positions(field, chart):
    gx, gy = np.meshgrid(field.x, field.y)
    return chart.to_geographic(gx, gy)


def _gamma(chart, lat, lon):
    """Return the meridian convergence on the sphere: n (lambda - lambda0), by hand."""
    dlon = np.mod(lon - chart.lon0_deg + 180.0, 360.0) - 180.0
    return chart.cone_constant * np.radians(dlon)


def _hs(lat, lon, step_h):
    """Return a height linear in latitude, longitude east of 150E (unwrapped) and step."""
    return 2.0 + 0.05 * (lat - 40.0) + 0.01 * np.mod(lon - 150.0, 360.0) + 0.1 * step_h


def _grid(lon0_360=True, descending=True, step=0.5):
    lat = np.arange(30.0, 55.0 + step / 2, step)
    lon = np.arange(0.0, 360.0, step) if lon0_360 else np.arange(-180.0, 180.0, step)
    return (lat[::-1] if descending else lat), lon


def _wave_file(tmp_path, name='waves.grib2', lon0_360=True, descending=True, centre='noaa',
               from_deg=250.0, steps=(0, 6, 12), land=None, variables=('hs', 'dir', 'tp')):
    lat, lon = _grid(lon0_360, descending)
    glon, glat = np.meshgrid(lon, lat)
    hs = np.stack([_hs(glat, glon, s) for s in steps])
    if land is not None:
        hs[:, land(glat, glon)] = np.nan
    values = {'hs': hs, 'dir': np.full(hs.shape, from_deg),
              'tp': np.stack([np.full(glat.shape, 8.0 + s) for s in steps])}
    path = tmp_path / name
    write_grib_waves(path, lat, lon, steps, {k: values[k] for k in variables}, REF,
                     centre=centre)
    return path


@pytest.mark.parametrize('lon0_360, descending', [(True, True), (False, True), (False, False)])
def test_waves_at_chart_nodes_are_the_hand_computed_values(tmp_path, lon0_360, descending):
    chart = _chart()
    path = _wave_file(tmp_path, lon0_360=lon0_360, descending=descending)
    out = fc.read_waves(path, chart, box_lonlat=BOX, margin_deg=2.0)
    field = out.field
    assert out.reference_utc == REF and out.source == os.fspath(path)
    assert out.variables == {'hs': 'swh', 'dir': 'dirpw', 'tp': 'perpw'}
    np.testing.assert_array_equal(field.t, [0.0, 6 * 3600.0, 12 * 3600.0])
    lat, lon = _node_positions(field, chart)
    # The grid spans the antimeridian.
    assert lon.min() < -170.0 and lon.max() > 170.0
    inside = np.isfinite(field.hs[0])
    assert inside.mean() > 0.5
    for k, step in enumerate((0, 6, 12)):
        np.testing.assert_allclose(field.hs[k][inside], _hs(lat, lon, step)[inside],
                                   rtol=0.0, atol=1e-5)
        np.testing.assert_allclose(field.tp[k][inside], 8.0 + step, atol=1e-5)
    # Waves from 250 true travel toward 070 true: (east, north) = (sin 70, cos 70),
    # rotated counter-clockwise by the convergence gamma into chart axes.
    g = _gamma(chart, lat, lon)
    e, n = math.sin(math.radians(70.0)), math.cos(math.radians(70.0))
    np.testing.assert_allclose(field.dir_x[0][inside], (e * np.cos(g) - n * np.sin(g))[inside],
                               atol=1e-6)
    np.testing.assert_allclose(field.dir_y[0][inside], (e * np.sin(g) + n * np.cos(g))[inside],
                               atol=1e-6)
    # Cells outside the cropped box have no data.
    assert not out.missing.land[inside].any() and out.missing.land[~inside].all()


def test_a_grid_point_is_read_exactly(tmp_path):
    # One distinct value at 45N 180E: the chart field at that position carries it.
    lat, lon = _grid()
    glon, glat = np.meshgrid(lon, lat)
    hs = np.full((1,) + glat.shape, 1.0)
    hs[0, (glat == 45.0) & (glon == 180.0)] = 3.0
    path = tmp_path / 'spike.grib2'
    write_grib_waves(path, lat, lon, [0], {'hs': hs, 'dir': np.zeros_like(hs)}, REF)
    chart = LambertChart(45.0, 180.0)
    out = fc.read_waves(path, chart, box_lonlat=(175.0, 185.0, 42.0, 48.0), margin_deg=0.0)
    assert float(out.field.sample(0.0, 0.0).hs) == pytest.approx(3.0, abs=1e-5)
    # Waves from north travel south: chart -y at the central meridian.
    s = out.field.sample(0.0, 0.0)
    assert (float(s.dir_x), float(s.dir_y)) == pytest.approx((0.0, -1.0), abs=1e-9)
    assert 'no wave period in the file' in out.notes


def test_time_axis_after_a_given_reference(tmp_path):
    path = _wave_file(tmp_path)
    out = fc.read_waves(path, _chart(), box_lonlat=BOX,
                        reference_utc=REF - datetime.timedelta(hours=1))
    np.testing.assert_array_equal(out.field.t, [3600.0, 7 * 3600.0, 13 * 3600.0])
    with pytest.raises(ValueError, match='reference_utc must be timezone-aware'):
        fc.read_waves(path, _chart(), box_lonlat=BOX, reference_utc=REF.replace(tzinfo=None))


def test_ecmwf_parameters_and_missing_land(tmp_path):
    def land(lat, lon):
        return (np.abs(lat - 42.0) <= 1.0) & (np.abs(np.mod(lon, 360.0) - 180.0) <= 1.0)
    chart = _chart()
    path = _wave_file(tmp_path, centre='ecmwf', land=land)
    out = fc.read_waves(path, chart, box_lonlat=BOX)
    assert out.variables == {'hs': 'swh', 'dir': 'mwd', 'tp': 'mwp'}
    assert any('mwp' in note for note in out.notes)
    lat, lon = _node_positions(out.field, chart)
    deep_land = (np.abs(lat - 42.0) < 0.9) & (np.abs(np.mod(lon, 360.0) - 180.0) < 0.9)
    clear = (np.abs(lat - 42.0) > 1.6) | (np.abs(np.mod(lon, 360.0) - 180.0) > 1.6)
    assert deep_land.sum() > 4
    assert np.isnan(out.field.hs[:, deep_land]).all()
    assert out.missing.land[deep_land].all()
    sea = clear & ~out.missing.land
    assert np.isfinite(out.field.hs[:, sea]).all() and sea.sum() > 100
    # Missing cells carry a finite placeholder direction and period.
    assert np.isfinite(out.field.dir_x).all() and np.isfinite(out.field.tp).all()


def _current_file(tmp_path, name='cur.nc', layout='copernicus', lon0_360=False, **kw):
    lat, lon = _grid(lon0_360, descending=False, step=0.25)
    glon, glat = np.meshgrid(lon, lat)
    times = [REF, REF + datetime.timedelta(hours=24)]
    u_surface = 0.3 + 0.01 * (glat - 40.0)
    v_surface = -0.2 + 0.002 * np.mod(glon - 150.0, 360.0)
    u = np.stack([np.stack([u_surface + 0.1 * k, np.full(glat.shape, 9.0)]) for k in range(2)])
    v = np.stack([np.stack([v_surface, np.full(glat.shape, 9.0)]) for k in range(2)])
    if kw.pop('land', False):
        hole = (np.abs(glat - 44.0) <= 0.5) & (np.abs(np.mod(glon, 360.0) - 190.0) <= 0.5)
        u[:, :, hole] = np.nan
        v[:, :, hole] = np.nan
    path = tmp_path / name
    write_netcdf_currents(path, lat, lon, times, u, v, layout=layout, depths=(0.494, 5.0),
                          **kw)
    return path


@pytest.mark.parametrize('layout, lon0_360', [('copernicus', False), ('hycom', True)])
def test_currents_surface_layer_cf_packing_and_rotation(tmp_path, layout, lon0_360):
    chart = _chart()
    path = _current_file(tmp_path, layout=layout, lon0_360=lon0_360, offset=0.1, land=True)
    out = fc.read_currents(path, chart, route=ROUTE, margin_deg=1.0)
    field = out.field
    assert out.reference_utc == REF
    np.testing.assert_array_equal(field.t, [0.0, 86400.0])
    names = ('uo', 'vo') if layout == 'copernicus' else ('water_u', 'water_v')
    assert out.variables == {'u': names[0], 'v': names[1]}
    lat, lon = _node_positions(field, chart)
    ok = ~out.missing.land
    g = _gamma(chart, lat, lon)
    for k in range(2):
        east = 0.3 + 0.01 * (lat - 40.0) + 0.1 * k
        north = -0.2 + 0.002 * np.mod(lon - 150.0, 360.0)
        # int16 packing at 0.001 m/s: within half a step.
        np.testing.assert_allclose(field.u[k][ok], (east * np.cos(g) - north * np.sin(g))[ok],
                                   atol=6e-4)
        np.testing.assert_allclose(field.v[k][ok], (east * np.sin(g) + north * np.cos(g))[ok],
                                   atol=6e-4)
    hole = (np.abs(lat - 44.0) < 0.4) & (np.abs(np.mod(lon, 360.0) - 190.0) < 0.4)
    assert hole.sum() > 2 and out.missing.land[hole].all()
    # Filled from the nearest valid cell (no spline ringing at the coast).
    assert np.isfinite(field.u).all()
    assert np.abs(field.u[:, hole] - field.u[:, hole].mean(axis=1, keepdims=True)).max() < 0.02
    assert any('shallowest' in note for note in out.notes)


def test_uniform_sea_and_current_sample_to_the_analytic_values(tmp_path):
    chart = _chart()
    lat, lon = _grid()
    shape = (2, lat.size, lon.size)
    path = tmp_path / 'uniform.grib2'
    write_grib_waves(path, lat, lon, [0, 3], {'hs': np.full(shape, 2.5),
                                              'dir': np.full(shape, 300.0),
                                              'tp': np.full(shape, 10.0)}, REF)
    clat, clon = _grid(False, descending=False, step=0.25)
    cshape = (1, 1, clat.size, clon.size)
    set_rad = math.radians(135.0)
    cur = tmp_path / 'uniform.nc'
    write_netcdf_currents(cur, clat, clon, [REF], np.full(cshape, 0.8 * math.sin(set_rad)),
                          np.full(cshape, 0.8 * math.cos(set_rad)), depths=(0.5,),
                          packed=False)
    waves = fc.read_waves(path, chart, route=ROUTE).field
    currents = fc.read_currents(cur, chart, route=ROUTE).field
    truth_w = TrueUniformWaves(chart, 2.5, 300.0)
    truth_c = TrueUniformCurrent(chart, 135.0, 0.8)
    rng = np.random.default_rng(7)
    s = rng.uniform(0.0, 1.0, 400)
    start = np.array(chart.to_chart(ROUTE[0], ROUTE[1]))
    goal = np.array(chart.to_chart(ROUTE[2], ROUTE[3]))
    x = start[0] + s * (goal[0] - start[0]) + rng.uniform(-2e5, 2e5, s.size)
    y = start[1] + s * (goal[1] - start[1]) + rng.uniform(-2e5, 2e5, s.size)
    got, want = waves.sample(x, y, 5400.0), truth_w.sample(x, y)
    np.testing.assert_allclose(got.hs, 2.5, atol=1e-6)
    np.testing.assert_allclose(got.tp, 10.0, atol=1e-6)
    # Direction varies with the convergence (~0.6 deg per 50 km cell here): interpolation error.
    np.testing.assert_allclose(got.dir_x, want.dir_x, atol=2e-5)
    np.testing.assert_allclose(got.dir_y, want.dir_y, atol=2e-5)
    got, want = currents.sample(x, y), truth_c.sample(x, y)
    np.testing.assert_allclose(got.u, want.u, atol=2e-5)
    np.testing.assert_allclose(got.v, want.v, atol=2e-5)
    # A wrong sign of the rotation would be off by 2 sin(gamma) ~ 0.5 here.
    assert np.abs(want.u - 0.8 * math.sin(set_rad)).max() > 0.05


def test_route_box_crosses_the_antimeridian():
    lon_min, lon_max, lat_min, lat_max = fc.route_box(ROUTE, margin_deg=5.0)
    assert lon_min == pytest.approx(160.0) and lon_max == pytest.approx(205.0)
    assert lat_min == pytest.approx(35.0) and lat_max > 50.0
    with pytest.raises(ValueError, match='exactly one'):
        fc.read_waves('x', _chart())


# --------------------------------------------------------------------------
# bad files


def test_truncated_grib_names_the_file(tmp_path):
    path = _wave_file(tmp_path)
    data = path.read_bytes()
    cut = tmp_path / 'cut.grib2'
    cut.write_bytes(data[:len(data) // 2 + 100])
    with pytest.raises(fc.ForecastError, match='cut.grib2.*(End of resource|truncated)'):
        fc.read_waves(cut, _chart(), box_lonlat=BOX)
    with pytest.raises(fc.ForecastError, match='cut.grib2'):
        fc.describe(cut)


def test_grib_cut_at_a_message_boundary(tmp_path):
    # 3 steps x 3 variables; keep 7 whole messages: the last step lacks variables
    # (cfgrib refuses the ragged steps, or a variable is empty at the last one).
    path = _wave_file(tmp_path)
    data = path.read_bytes()
    ends, k = [], 0
    while True:
        k = data.find(b'7777', k)
        if k < 0:
            break
        ends.append(k + 4)
        k += 4
    cut = tmp_path / 'short.grib2'
    cut.write_bytes(data[:ends[6]])
    pattern = r'short.grib2: (cannot be read as GRIB2|variable .* has no value)'
    with pytest.raises(fc.ForecastError, match=pattern):
        fc.read_waves(cut, _chart(), box_lonlat=BOX)


def test_truncated_netcdf_names_the_file(tmp_path):
    path = _current_file(tmp_path)
    data = path.read_bytes()
    cut = tmp_path / 'cut.nc'
    cut.write_bytes(data[:len(data) // 2])
    with pytest.raises(fc.ForecastError, match='cut.nc: cannot be read as NetCDF'):
        fc.read_currents(cut, _chart(), box_lonlat=BOX)


def test_missing_variable(tmp_path):
    path = _wave_file(tmp_path, variables=('hs', 'tp'))
    with pytest.raises(fc.ForecastError,
                       match=r'waves.grib2: no wave direction variable \(looked for mwd, dirpw\); '
                             r'found perpw, swh'):
        fc.read_waves(path, _chart(), box_lonlat=BOX)


def test_wrong_units(tmp_path):
    path = _current_file(tmp_path, units='knots')
    with pytest.raises(fc.ForecastError, match=r"cur.nc: variable 'uo' .* units 'knots'"):
        fc.read_currents(path, _chart(), box_lonlat=BOX)


def test_centimetres_per_second_are_converted(tmp_path):
    path = _current_file(tmp_path, units='cm s-1', packed=False)
    out = fc.read_currents(path, _chart(), box_lonlat=BOX)
    assert np.abs(out.field.u).max() < 0.01


def test_no_overlap(tmp_path):
    path = _wave_file(tmp_path)
    with pytest.raises(fc.ForecastError, match='waves.grib2: no overlap with the route box'):
        fc.read_waves(path, _chart(), box_lonlat=(-40.0, -20.0, -40.0, -20.0), margin_deg=1.0)
    cur = _current_file(tmp_path)
    with pytest.raises(fc.ForecastError, match='cur.nc: no overlap'):
        fc.read_currents(cur, _chart(), box_lonlat=(-40.0, -20.0, -40.0, -20.0))


def test_not_a_forecast_file(tmp_path):
    junk = tmp_path / 'junk.grib2'
    junk.write_bytes(b'hello world')
    with pytest.raises(fc.ForecastError, match='junk.grib2'):
        fc.read_waves(junk, _chart(), box_lonlat=BOX)
    with pytest.raises(fc.ForecastError, match='junk.grib2: neither GRIB nor NetCDF'):
        fc.describe(junk)
    with pytest.raises(fc.ForecastError, match='no such file'):
        fc.read_waves(tmp_path / 'absent.grib2', _chart(), box_lonlat=BOX)


# --------------------------------------------------------------------------
# describe


def test_describe_grib_and_netcdf(tmp_path):
    def land(lat, lon):
        return (lat == 45.0) & (lon == 180.0)
    info = fc.describe(_wave_file(tmp_path, land=land))
    assert info['format'] == 'GRIB2'
    assert info['reference_utc'] == REF.isoformat()
    assert info['valid_utc'] == [(REF + datetime.timedelta(hours=h)).isoformat()
                                 for h in (0, 6, 12)]
    assert info['grid'] == {'shape': [51, 720], 'lat': [55.0, 30.0, -0.5],
                            'lon': [0.0, 359.5, 0.5]}
    swh = info['variables']['swh']
    assert swh['units'] == 'm' and swh['missing'] == 3
    lat, lon = _grid()
    glon, glat = np.meshgrid(lon, lat)
    hs = _hs(glat, glon, 0.0)
    assert swh['min'] == pytest.approx(hs.min(), abs=1e-5)
    assert swh['max'] == pytest.approx(_hs(glat, glon, 12.0).max(), abs=1e-5)
    assert info['variables']['dirpw']['min'] == pytest.approx(250.0, abs=1e-5)
    info = fc.describe(_current_file(tmp_path, land=True))
    assert info['format'] == 'NetCDF' and len(info['valid_utc']) == 2
    assert info['variables']['uo']['units'] == 'm s-1'
    assert info['variables']['uo']['max'] == pytest.approx(9.0, abs=1e-3)
    assert info['variables']['uo']['missing'] > 0


def test_several_reference_times_are_refused(tmp_path):
    lat, lon = _grid()
    shape = (1, lat.size, lon.size)
    path = tmp_path / 'two_runs.grib2'
    values = {'hs': np.full(shape, 1.0), 'dir': np.zeros(shape)}
    write_grib_waves(path, lat, lon, [0], values, REF)
    write_grib_waves(path, lat, lon, [0], values, REF + datetime.timedelta(hours=6), mode='ab')
    with pytest.raises(fc.ForecastError, match="two_runs.grib2: variable 'swh' holds 2 "
                                               'reference times'):
        fc.read_waves(path, _chart(), box_lonlat=BOX)


def _bilinear_by_numpy(values, stencil, inside):
    """Return the bilinear resampling by numpy: each corner's value × weight, in order, from 0."""
    flat = values.reshape(values.shape[0], -1)
    out = 0.0
    for (jy, jx), w, zero in fc._corners(stencil):
        term = np.take(flat, (jy * values.shape[-1] + jx).ravel(), axis=1)
        term = term.reshape((-1,) + w.shape) * w
        np.copyto(term, 0.0, where=zero)                   # even at a missing corner
        out = out + term
    np.copyto(out, np.nan, where=~inside)
    return out


def test_the_compiled_bilinear_resampling_is_numpys_bit_for_bit():
    """Random weights, corners on a node (zero weights next to missing values), cells outside."""
    rng = np.random.default_rng(9)
    values = rng.normal(size=(3, 8, 11)) * 10.0 ** rng.uniform(-5, 5, size=(3, 8, 11))
    values[:, 2, 3] = np.nan
    values[1, 5, :] = -0.0
    shape = (13, 17)
    iy, ix = rng.integers(0, 7, shape), rng.integers(0, 10, shape)
    fy, fx = rng.uniform(size=shape), rng.uniform(size=shape)
    fy[::3] = 0.0
    fx[:, ::4] = 1.0
    iy[0, :], ix[0, :] = 2, 3                              # the missing node, weight 1 or 0
    inside = rng.uniform(size=shape) > 0.1
    got = fc._bilinear(values, (iy, ix, fy, fx), inside)
    want = _bilinear_by_numpy(values, (iy, ix, fy, fx), inside)
    assert got.shape == (3,) + shape and got.tobytes() == want.tobytes()
    clear = inside & ~(np.isin(iy, (1, 2)) & np.isin(ix, (2, 3)))     # no corner the NaN
    assert np.isnan(got[:, ~inside]).all() and np.isfinite(got[:, clear]).all()
    corner = (fy == 0.0) & (fx == 1.0) & inside                       # exactly node (iy, ix + 1)
    np.testing.assert_array_equal(got[:, corner], values[:, iy[corner], ix[corner] + 1])


def test_slabs_without_data_in_the_same_cells_take_the_same_nearest_cells():
    """The nearest-cell fill of each slab is its own transform's, however the masks repeat."""
    from scipy import ndimage
    rng = np.random.default_rng(2)
    values = rng.normal(size=(5, 6, 7))
    values[:2, 1:3, 2:4] = np.nan                           # two slabs alike
    values[2, 4, 5] = np.nan                                # another
    values[3] = np.nan                                      # none at all
    values[4, 1:3, 2:4] = np.nan                            # the first mask again
    got = fc._fill_nearest(values, -1.0)
    for slab, out in zip(values, got):
        nan = np.isnan(slab)
        if nan.all():
            assert (out == -1.0).all()
            continue
        index = ndimage.distance_transform_edt(nan, return_distances=False, return_indices=True)
        np.testing.assert_array_equal(out, slab[tuple(index)])

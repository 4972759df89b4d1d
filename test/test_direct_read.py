# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Forecast files read without xarray give what xarray gives (direct_read, issue 17)."""

import datetime
import json
import os
import subprocess
import sys

from conftest import PACKAGE_ROOT
from forecast_files import (grid_points, regular_grid, write_grib_fields, write_grib_waves,
                            write_netcdf_currents)
import numpy as np
import pytest

from ship_routing.files import direct_read, forecast as fc
from ship_routing.geo.chart import LambertChart

REF = datetime.datetime(2026, 1, 15, tzinfo=datetime.timezone.utc)
BOX = (-40.0, -20.0, 40.0, 50.0)
HEAVY = ('xarray', 'cfgrib', 'pandas', 'dask', 'distributed')


@pytest.fixture(autouse=True)
def _own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv('SHIP_ROUTING_CACHE_DIR', str(tmp_path / 'cache'))


def _chart():
    return LambertChart.for_route(45.0, -38.0, 44.0, -22.0, earth='sphere')


def _waves(tmp_path, name='waves.grib2'):
    """Write a WAVEWATCH III-style file: 0…360, latitudes descending, land missing, 3 steps."""
    lat, lon = np.arange(55.0, 34.9, -0.5), np.arange(300.0, 350.1, 0.5)
    glon, glat = np.meshgrid(lon, lat)
    steps = (0, 6, 12)
    hs = np.stack([1.0 + 0.1 * (glat - 40.0) + 0.013 * glon + 0.1 * s for s in steps])
    hs[:, (np.abs(glat - 45.0) < 1.2) & (np.abs(glon - 330.0) < 1.2)] = np.nan
    dirs = np.stack([np.mod(200.0 + glon - glat + s, 360.0) for s in steps])
    tp = np.stack([7.0 + 0.05 * glat + 0.1 * s for s in steps])
    path = tmp_path / name
    write_grib_waves(path, lat, lon, steps, {'hs': hs, 'dir': dirs, 'tp': tp}, REF)
    return path


def _currents(tmp_path, name='cur.nc'):
    """Write Copernicus Marine's layout: int16 packed, _FillValue on land, 2 depths, daily."""
    lat, lon = np.arange(35.0, 55.01, 0.25), np.arange(-45.0, -15.0, 0.25)
    glon, glat = np.meshgrid(lon, lat)
    u0 = 0.3 + 0.01 * (glat - 40.0)
    v0 = -0.2 + 0.002 * glon
    u = np.stack([np.stack([u0 + 0.1 * k, u0]) for k in range(3)])
    v = np.stack([np.stack([v0, v0]) for k in range(3)])
    hole = (np.abs(glat - 44.0) <= 0.6) & (np.abs(glon + 30.0) <= 0.6)
    u[:, :, hole] = np.nan
    v[:, :, hole] = np.nan
    path = tmp_path / name
    write_netcdf_currents(path, lat, lon, [REF + datetime.timedelta(days=k) for k in range(3)],
                          u, v, layout='copernicus', depths=(0.494, 5.0))
    return path


def _through_xarray(monkeypatch, read, *args, **kwargs):
    with monkeypatch.context() as m:
        m.setattr(direct_read, 'open_direct', lambda path: None)
        return read(*args, **kwargs)


def _assert_same(a, b):
    assert (a.reference_utc, a.variables, a.box_lonlat, a.notes) == \
        (b.reference_utc, b.variables, b.box_lonlat, b.notes)
    for left, right in ((a.field, b.field), (a.missing, b.missing)):
        arrays = {k: v for k, v in vars(left).items() if isinstance(v, np.ndarray)}
        assert arrays
        for key, value in arrays.items():
            other = getattr(right, key)
            assert value.dtype == other.dtype and value.shape == other.shape, key
            np.testing.assert_array_equal(value, other, err_msg=key)


def test_the_common_layouts_are_read_directly(tmp_path):
    """The example's kinds of file are not handed to xarray."""
    grib = direct_read.open_direct(_waves(tmp_path))
    nc = direct_read.open_direct(_currents(tmp_path))
    assert grib is not None and nc is not None
    assert sorted(grib.data_vars) == ['dirpw', 'perpw', 'swh']
    assert grib['swh'].dims == ('step', 'latitude', 'longitude')
    assert grib['swh'].attrs['GRIB_gridType'] == 'regular_ll'
    np.testing.assert_array_equal(grib['valid_time'].values - grib['time'].values,
                                  np.array([0, 6, 12], dtype='timedelta64[h]'))
    assert sorted(nc.data_vars) == ['uo', 'vo']
    assert set(nc.coords) == {'time', 'depth', 'latitude', 'longitude'}
    assert nc['uo'].attrs['units'] == 'm s-1' and 'scale_factor' not in nc['uo'].attrs
    grib.close()
    nc.close()


def test_values_and_attributes_are_xarrays(tmp_path):
    """Every variable: the same dims, dtype, values (NaN where xarray has NaN) and attrs used."""
    import xarray as xr
    grib = {'engine': 'cfgrib', 'backend_kwargs': {'indexpath': ''}}
    for path, kwargs in ((_waves(tmp_path), grib), (_currents(tmp_path), {'engine': 'netcdf4'})):
        mine = direct_read.open_direct(path)
        with xr.open_dataset(path, decode_timedelta=True, **kwargs) as theirs:
            assert set(mine.coords) == set(theirs.coords)
            assert set(mine.data_vars) == set(theirs.data_vars)
            for name, var in theirs.variables.items():
                assert mine[name].dims == var.dims, name
                assert mine[name].dtype == var.dtype, name
                np.testing.assert_array_equal(mine[name].values, var.values, err_msg=name)
                for key in ('units', 'standard_name', 'GRIB_gridType', 'long_name',
                            'GRIB_name', 'GRIB_paramId', 'GRIB_shortName', 'GRIB_cfVarName'):
                    assert mine[name].attrs.get(key) == var.attrs.get(key), (name, key)
            # A crop as the reader takes it: rows and columns out of order, a time fixed.
            name = next(iter(theirs.data_vars))
            dims = theirs[name].dims
            sel = {dims[-2]: [5, 2, 3], dims[-1]: [7, 1]}
            sel.update(dict.fromkeys(dims[:-2], 1))
            np.testing.assert_array_equal(mine[name].isel(sel).values,
                                          theirs[name].isel(sel).values)
        mine.close()


def test_read_waves_and_currents_are_the_same_as_through_xarray(tmp_path, monkeypatch):
    chart = _chart()
    for read, path in ((fc.read_waves, _waves(tmp_path)),
                       (fc.read_currents, _currents(tmp_path))):
        direct = read(path, chart, box_lonlat=BOX)
        assert not direct.missing.land.all() and direct.missing.land.any()
        _assert_same(direct, _through_xarray(monkeypatch, read, path, chart, box_lonlat=BOX))


def test_the_sea_over_land_fill_while_reading_is_fill_forecast(tmp_path):
    from ship_routing.files import scenario
    chart = _chart()
    path = _waves(tmp_path)
    plain = fc.read_waves(path, chart, box_lonlat=BOX)
    filled = fc.read_waves(path, chart, box_lonlat=BOX, sea_over_land_cells=2)
    _assert_same(filled, scenario.fill_forecast('waves', plain, chart, 2))
    np.testing.assert_array_equal(filled.unfilled.land, plain.missing.land)
    assert filled.missing.land.sum() < plain.missing.land.sum()
    assert plain.unfilled is None


def test_other_layouts_are_left_to_xarray(tmp_path):
    """An ensemble (several members) and a reduced Gaussian grid: None, read through xarray."""
    lat, lon = np.array([50.0, 45.0, 40.0]), np.array([330.0, 335.0, 340.0])
    ens = tmp_path / 'ens.grib2'
    write_grib_fields(ens, regular_grid(lat, lon), [0], {'hs': np.ones((2, 1, 9))}, REF,
                      numbers=[1, 2])
    assert direct_read.open_direct(ens) is None
    assert fc.members(ens) == (1, 2)
    reduced = tmp_path / 'reduced.grib2'
    points = grid_points(('reduced_gg', {}))[0].size
    write_grib_fields(reduced, ('reduced_gg', {}), [0], {'hs': np.ones((1, points))}, REF)
    assert direct_read.open_direct(reduced) is None
    assert fc.describe(reduced)['grid']['type'] == 'reduced_gg'


def test_reading_waves_never_asks_the_parameters_name(tmp_path, monkeypatch):
    """The table of names (a tenth of a second to load) is read only when long_name is asked."""
    path = _waves(tmp_path)
    asked = []
    named = direct_read._NamedAttrs._named
    monkeypatch.setattr(direct_read._NamedAttrs, '_named',
                        lambda self: asked.append(self) or named(self))
    fc.read_waves(path, _chart(), box_lonlat=BOX, sea_over_land_cells=3)
    assert not asked
    attrs = direct_read.open_direct(path)['swh'].attrs
    assert attrs['units'] == 'm' and 'GRIB_units' in attrs and not asked
    assert attrs['long_name'] == 'Significant height of combined wind waves and swell'
    assert 'GRIB_name' in attrs and len(asked) >= 1
    assert list(attrs)[-4:] == ['GRIB_missingValue', 'long_name', 'units', 'standard_name']


def test_a_grib_files_headers_are_scanned_once_and_again_when_it_changes(tmp_path,
                                                                         monkeypatch):
    path = _waves(tmp_path)
    scans = []
    scan = direct_read._grib_scan
    monkeypatch.setattr(direct_read, '_grib_scan', lambda p: scans.append(p) or scan(p))
    first = direct_read.open_direct(path)
    again = direct_read.open_direct(path)
    assert len(scans) == 1
    np.testing.assert_array_equal(first['swh'].values, again['swh'].values)
    cached = os.listdir(os.path.join(os.environ['SHIP_ROUTING_CACHE_DIR'], 'grib-headers'))
    assert len(cached) == 1 and cached[0].endswith('.json')
    stat = os.stat(path)
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    direct_read.open_direct(path)
    assert len(scans) == 2


def test_reading_the_common_layouts_imports_no_xarray(tmp_path):
    """In a fresh interpreter, read_waves and read_currents leave xarray, cfgrib... unloaded."""
    waves, currents = _waves(tmp_path), _currents(tmp_path)
    code = ('import json, sys\n'
            'from ship_routing.files import forecast as fc\n'
            'from ship_routing.geo.chart import LambertChart\n'
            'chart = LambertChart.for_route(45.0, -38.0, 44.0, -22.0, earth="sphere")\n'
            'fc.read_waves(%r, chart, box_lonlat=%r, sea_over_land_cells=3)\n'
            'fc.read_currents(%r, chart, box_lonlat=%r)\n'
            'print(json.dumps(sorted(sys.modules)))' % (str(waves), BOX, str(currents), BOX))
    env = dict(os.environ, PYTHONPATH=str(PACKAGE_ROOT))
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         timeout=120, check=True, cwd=str(PACKAGE_ROOT), env=env).stdout
    loaded = {name.split('.')[0] for name in json.loads(out)}
    assert {'eccodes', 'netCDF4'} <= loaded
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))

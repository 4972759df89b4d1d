# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The built-in coastline: streamed raster against its package, chart grids, harbours."""

import io
import zipfile

import numpy as np
import pytest

from ship_routing.geo import coastline
from ship_routing.geo.chart import LambertChart
from ship_routing.sea.fields import LandMask
from ship_routing.units import nm_to_m


@pytest.fixture(scope='module')
def globe():
    """Return global_land_mask's own module (it inflates the whole raster: ~0.9 GB)."""
    from global_land_mask import globe
    return globe


@pytest.mark.parametrize('box', [(-10.0, 0.0, 45.0, 50.0), (170.0, 190.0, 50.0, 56.0),
                                 (-180.0, 180.0, -89.0, -60.0)])
def test_read_land_is_the_package_raster(globe, box):
    lats, lons, land = coastline.read_land(*box)
    rng = np.random.default_rng(3)
    lat = rng.uniform(box[2], box[3], 20000)
    lon = rng.uniform(box[0], box[1], 20000)
    wrapped = (lon + 180.0) % 360.0 - 180.0
    rows = np.floor((90.0 - lat) * 120.0).astype(int) - int(round((90.0 - lats[0]) * 120.0))
    cols = np.mod(np.floor((wrapped + 180.0) * 120.0).astype(int)
                  - int(round((lons[0] + 180.0) * 120.0)), 43200)
    np.testing.assert_array_equal(land[rows, cols], globe.is_land(lat, wrapped))
    assert 0.0 < land.mean() < 1.0
    assert lats[0] >= box[3] and lats[-1] <= box[2]


def test_builtin_land_mask_matches_the_package_at_cell_centres(globe):
    # A chart across the antimeridian (Aleutians, Bering Sea): lon from 170E to 170W.
    chart = LambertChart(53.0, 180.0)
    x = np.linspace(-600e3, 600e3, 61)
    y = np.linspace(-300e3, 300e3, 31)
    mask = coastline.builtin_land_mask(chart, x, y)
    gx, gy = np.meshgrid(x, y)
    lat, lon = chart.to_geographic(gx, gy)
    assert lon.min() < -170.0 and lon.max() > 170.0
    np.testing.assert_array_equal(mask.land, globe.is_land(lat, lon))
    assert 0 < mask.land.sum() < mask.land.size


@pytest.mark.parametrize('name, lat, lon, land', [
    ('Ushant', 48.46, -5.09, True), ('west of Ushant', 48.46, -5.25, False),
    ('Fromveur', 48.44, -5.00, False), ('Brest', 48.39, -4.49, True),
])
def test_known_points_on_a_chart(name, lat, lon, land):
    chart = LambertChart(48.4, -5.0)
    mask = coastline.for_route(chart, (-5.5, -4.3, 48.2, 48.7), spacing_m=5000.0)
    assert bool(mask.is_land(*chart.to_chart(lat, lon))) is land, name


def test_for_route_cell_fit_for_spacing():
    assert coastline.cell_for_spacing(10 * 1852.0) == pytest.approx(1852.0)
    assert coastline.cell_for_spacing(2000.0) == coastline.MIN_CELL_M
    chart = LambertChart(48.4, -5.0)
    mask = coastline.for_route(chart, (-5.5, -4.3, 48.2, 48.7), spacing_m=50e3)
    np.testing.assert_allclose(np.diff(mask.x), 5000.0)
    np.testing.assert_allclose(np.diff(mask.y), 5000.0)
    # The grid covers the box's image.
    xs, ys = chart.to_chart(np.array([48.2, 48.2, 48.7, 48.7]), np.array([-5.5, -4.3, -5.5, -4.3]))
    assert mask.x[0] <= xs.min() and mask.x[-1] >= xs.max()
    assert mask.y[0] <= ys.min() and mask.y[-1] >= ys.max()


def test_for_route_widens_cells_beyond_max_cells(monkeypatch):
    monkeypatch.setattr(coastline, 'MAX_CELLS', 400)
    chart = LambertChart(48.4, -5.0)
    mask = coastline.for_route(chart, (-5.5, -4.3, 48.2, 48.7), spacing_m=10e3)
    assert mask.land.size <= 400
    assert np.diff(mask.x)[0] > 1000.0


def test_nearest_navigable_brute_force():
    x = np.arange(10) * 100.0
    y = np.arange(8) * 100.0
    land = np.zeros((8, 10), dtype=bool)
    land[2:6, 3:7] = True
    mask = LandMask(x, y, land)
    rng = np.random.default_rng(0)
    for _ in range(30):
        p = (rng.uniform(300.0, 600.0), rng.uniform(200.0, 500.0))
        xy, moved = coastline.nearest_navigable(mask, p, 1000.0)
        gx, gy = np.meshgrid(x, y)
        d = np.where(land, np.inf, np.hypot(gx - p[0], gy - p[1]))
        assert moved == pytest.approx(d.min(), rel=1e-12)
        assert not mask.is_land(*xy)
        assert np.hypot(xy[0] - p[0], xy[1] - p[1]) == pytest.approx(moved)
    assert coastline.nearest_navigable(mask, (50.0, 50.0), 10.0) == ((50.0, 50.0), 0.0)
    with pytest.raises(ValueError, match='max_m'):
        coastline.nearest_navigable(mask, (450.0, 350.0), 120.0)
    with pytest.raises(ValueError, match='max_m must be > 0'):
        coastline.nearest_navigable(mask, (450.0, 350.0), 0.0)


def test_harbour_start_moved_out(monkeypatch):
    # Yokohama's inner harbour lies in a land cell: moved a few km out to sea.
    chart = LambertChart(35.45, 139.7)
    mask = coastline.for_route(chart, (139.5, 140.0, 35.2, 35.7), spacing_m=10 * 1852.0)
    start = chart.to_chart(35.44, 139.65)
    assert mask.is_land(*start)
    xy, moved = coastline.nearest_navigable(mask, start, 20e3)
    assert 0.0 < moved < 5e3 and not mask.is_land(*xy)


def test_missing_package_says_install(monkeypatch):
    monkeypatch.setattr(coastline.importlib.util, 'find_spec', lambda name: None)
    with pytest.raises(coastline.CoastlineError, match='install global-land-mask'):
        coastline.read_land(-10.0, 0.0, 45.0, 50.0)


def test_truncated_raster_is_an_error(monkeypatch, tmp_path):
    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.zeros((21600, 43200), dtype=bool))
    path = tmp_path / 'globe_combined_mask_compressed.npz'
    with zipfile.ZipFile(path, 'w', compression=zipfile.ZIP_DEFLATED) as archive:
        archive.writestr('mask.npy', buf.getvalue()[:1_000_000])
    monkeypatch.setattr(coastline, '_mask_path', lambda: str(path))
    with pytest.raises(coastline.CoastlineError, match='truncated'):
        coastline.read_land(-10.0, 0.0, 45.0, 50.0)


def test_bad_boxes():
    with pytest.raises(ValueError, match='lat_min'):
        coastline.read_land(-10.0, 0.0, 50.0, 45.0)
    with pytest.raises(ValueError, match='box must be'):
        coastline.for_route(LambertChart(48.0, -5.0), (0.0, -10.0, 45.0, 50.0), 1e4)


def test_box_axes_cells_fit_the_spacing_and_stay_under_the_cap():
    """A tenth of the spacing (at least 1 km), widened only past MAX_CELLS cells."""
    x, y = coastline.box_axes(0.0, 100e3, -50e3, 50e3, nm_to_m(60.0))
    assert x[1] - x[0] == pytest.approx(nm_to_m(6.0)) and y[0] == -50e3
    assert x[-1] >= 100e3 - 1e-6 and x[-2] < 100e3 and y[-1] >= 50e3 - 1e-6
    x, y = coastline.box_axes(0.0, 3e7, 0.0, 3e7, nm_to_m(60.0))   # 2700² cells at 6 n mi
    assert x.size * y.size <= coastline.MAX_CELLS
    assert x[1] - x[0] > nm_to_m(6.0) and x[1] - x[0] == pytest.approx(y[1] - y[0])
    x, _ = coastline.box_axes(0.0, 5e3, 0.0, 5e3, 100.0)
    assert x[1] - x[0] == pytest.approx(coastline.MIN_CELL_M)

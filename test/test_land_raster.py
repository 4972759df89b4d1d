# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The packed land raster in the user's cache: built, reused, rebuilt, and the package's cells."""

import io
import os
import zipfile

import numpy as np
import pytest

from ship_routing.geo import coastline, land_raster
from ship_routing.geo.chart import LambertChart


def _fake_npz(path, ocean):
    """Write a package-like ``.npz`` whose ``mask.npy`` is ``ocean`` (True = sea)."""
    buf = io.BytesIO()
    np.lib.format.write_array(buf, ocean)
    with zipfile.ZipFile(path, 'w', compression=zipfile.ZIP_DEFLATED) as archive:
        archive.writestr('mask.npy', buf.getvalue())
    return str(path)


@pytest.fixture
def small(monkeypatch, tmp_path):
    """Return a 240 x 480 raster (two checksum bands) of a known pattern, and a cache dir."""
    monkeypatch.setattr(land_raster, 'NLAT', 240)
    monkeypatch.setattr(land_raster, 'NLON', 480)
    monkeypatch.setattr(land_raster, 'ROW_BYTES', 60)
    monkeypatch.setattr(land_raster, 'N_BANDS', 2)
    monkeypatch.setattr(land_raster, '_STREAM_ROWS', 100)   # bands split across reads
    monkeypatch.setattr(land_raster, '_opened', {})
    rng = np.random.default_rng(7)
    ocean = rng.random((240, 480)) < 0.6
    npz = _fake_npz(tmp_path / 'globe_combined_mask_compressed.npz', ocean)
    return npz, ocean, tmp_path / 'cache'


def _forget():
    land_raster._opened.clear()


def _everything(packed, shape):
    rows, cols = np.indices(shape)
    return packed.is_land(rows, cols)


def test_built_once_then_reused(small):
    npz, ocean, cache = small
    packed = land_raster.packed_land(npz, cache)
    path = cache / 'land' / land_raster.FILE_NAME
    assert path.stat().st_size == land_raster.HEADER_BYTES + 240 * 60
    np.testing.assert_array_equal(_everything(packed, ocean.shape), ~ocean)
    assert os.listdir(path.parent) == [land_raster.FILE_NAME]   # no temporary left
    stamp = path.stat().st_mtime_ns, path.stat().st_ino
    _forget()                                    # a new process: the file is opened, not built
    again = land_raster.packed_land(npz, cache)
    assert (path.stat().st_mtime_ns, path.stat().st_ino) == stamp
    np.testing.assert_array_equal(_everything(again, ocean.shape), ~ocean)
    assert land_raster.packed_land(npz, cache) is again      # one object per process


def test_a_damaged_header_is_rebuilt(small):
    npz, ocean, cache = small
    land_raster.packed_land(npz, cache)
    path = cache / 'land' / land_raster.FILE_NAME
    with open(path, 'r+b') as stream:
        stream.seek(20)
        stream.write(b'\xff\xff')
    inode = path.stat().st_ino
    _forget()
    packed = land_raster.packed_land(npz, cache)
    assert path.stat().st_ino != inode           # a new file renamed over the damaged one
    np.testing.assert_array_equal(_everything(packed, ocean.shape), ~ocean)


def test_a_truncated_file_is_rebuilt(small):
    npz, ocean, cache = small
    land_raster.packed_land(npz, cache)
    path = cache / 'land' / land_raster.FILE_NAME
    os.truncate(path, land_raster.HEADER_BYTES + 100)
    _forget()
    packed = land_raster.packed_land(npz, cache)
    assert path.stat().st_size == land_raster.HEADER_BYTES + 240 * 60
    np.testing.assert_array_equal(_everything(packed, ocean.shape), ~ocean)


def test_another_package_raster_makes_it_stale(small, tmp_path):
    npz, ocean, cache = small
    land_raster.packed_land(npz, cache)
    other = _fake_npz(tmp_path / 'other.npz', ~ocean)
    _forget()
    packed = land_raster.packed_land(other, cache)
    np.testing.assert_array_equal(_everything(packed, ocean.shape), ocean)


def test_a_damaged_band_is_caught_on_lookup(small):
    npz, ocean, cache = small
    land_raster.packed_land(npz, cache)
    path = cache / 'land' / land_raster.FILE_NAME
    with open(path, 'r+b') as stream:            # a bit flipped in the second band
        stream.seek(land_raster.HEADER_BYTES + 150 * 60 + 7)
        byte = stream.read(1)[0]
        stream.seek(-1, os.SEEK_CUR)
        stream.write(bytes([byte ^ 0x10]))
    _forget()
    packed = land_raster.packed_land(npz, cache)
    assert packed.is_land([10], [10])[0] == (not ocean[10, 10])   # the first band is sound
    with pytest.raises(land_raster.LandRasterError, match='rows 120-239 fail their checksum'):
        packed.is_land([150], [3])
    rebuilt = land_raster.packed_land(npz, cache, rebuild=True)
    np.testing.assert_array_equal(_everything(rebuilt, ocean.shape), ~ocean)


def _mapped(path):
    """Return True if this process maps ``path``."""
    with open('/proc/self/maps') as stream:
        return any(line.rstrip().endswith(str(path)) for line in stream)


def test_lookups_read_rows_without_mapping_the_file(small):
    npz, ocean, cache = small
    packed = land_raster.packed_land(npz, cache)
    path = cache / 'land' / land_raster.FILE_NAME
    rows = np.array([[0, 5], [239, 120]])
    cols = np.array([[0, 479], [7, 8]])
    np.testing.assert_array_equal(packed.is_land(rows, cols), ~ocean[rows, cols])
    # One row only, a single cell, and nothing: the shapes given.
    np.testing.assert_array_equal(packed.is_land(np.full(9, 130), np.arange(9) * 53),
                                  ~ocean[130, np.arange(9) * 53])
    assert packed.is_land(np.int64(3), np.int64(4)) == ~ocean[3, 4]
    assert packed.is_land(np.zeros((0, 2), int), np.zeros((0, 2), int)).shape == (0, 2)
    if os.path.exists('/proc/self/maps'):
        assert not _mapped(path)       # read into temporaries: none of its pages stay resident


def test_a_truncated_package_raster_leaves_nothing_behind(small, tmp_path):
    npz, ocean, cache = small
    buf = io.BytesIO()
    np.lib.format.write_array(buf, ocean)
    bad = tmp_path / 'bad.npz'
    with zipfile.ZipFile(bad, 'w') as archive:
        archive.writestr('mask.npy', buf.getvalue()[:5000])
    with pytest.raises(land_raster.LandRasterError, match='truncated'):
        land_raster.packed_land(str(bad), cache)
    assert os.listdir(cache / 'land') == []


def test_the_cache_directory_comes_from_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv(land_raster.CACHE_ENV, str(tmp_path))
    assert land_raster.cache_dir() == str(tmp_path)
    monkeypatch.delenv(land_raster.CACHE_ENV)
    monkeypatch.setenv('XDG_CACHE_HOME', str(tmp_path / 'xdg'))
    assert land_raster.cache_dir() == str(tmp_path / 'xdg' / 'ship_routing')


# --------------------------------------------------------------------------
# the real raster: the package's own cells


@pytest.fixture(scope='module')
def real_cache(tmp_path_factory):
    """Build the real packed raster once into a temporary cache (~3 s, 117 MB on disk)."""
    cache = tmp_path_factory.mktemp('cache')
    saved = os.environ.get(land_raster.CACHE_ENV)
    os.environ[land_raster.CACHE_ENV] = str(cache)
    try:
        yield land_raster.packed_land(coastline._mask_path(), str(cache))
    finally:
        land_raster._opened.pop(os.path.join(str(cache), 'land', land_raster.FILE_NAME), None)
        if saved is None:
            del os.environ[land_raster.CACHE_ENV]
        else:
            os.environ[land_raster.CACHE_ENV] = saved


@pytest.fixture(scope='module')
def globe():
    """Return global_land_mask's own module (it inflates the whole raster: ~0.9 GB)."""
    from global_land_mask import globe
    return globe


@pytest.mark.parametrize('box', [(-80.0, 0.0, 30.0, 55.0), (170.0, 190.0, 50.0, 66.0),
                                 (-180.0, 180.0, 80.0, 89.99), (-180.0, 180.0, -89.99, -60.0),
                                 (-180.0, 180.0, -60.0, 60.0)])
def test_packed_cells_are_the_package_cells(real_cache, globe, box):
    rng = np.random.default_rng(11)
    lat = rng.uniform(box[2], box[3], 200_000)
    lon = (rng.uniform(box[0], box[1], 200_000) + 180.0) % 360.0 - 180.0
    rows = np.clip(np.floor((90.0 - lat) * 120.0).astype(int), 0, 21599)
    cols = np.mod(np.floor((lon + 180.0) * 120.0).astype(int), 43200)
    expected = globe.is_land(lat, lon)
    np.testing.assert_array_equal(real_cache.is_land(rows, cols), expected)
    assert 0.0 < expected.mean() < 1.0


@pytest.mark.parametrize('lat0, lon0, half_x, half_y, n', [
    (44.0, -40.0, 3.0e6, 1.4e6, (401, 201)),     # Ushant to New York
    (53.0, 180.0, 1.2e6, 0.6e6, (241, 121)),     # across the antimeridian (Aleutians)
    (78.0, 15.0, 0.9e6, 0.5e6, (181, 101)),      # Svalbard, near the pole's edge
    (-62.0, -60.0, 1.0e6, 0.6e6, (201, 121)),    # the Antarctic Peninsula
])
def test_chart_cells_are_the_streamed_cells(real_cache, lat0, lon0, half_x, half_y, n):
    """The chart's land cells are those of the raster streamed from the package (the old way)."""
    sign = -1.0 if lat0 < 0.0 else 1.0
    chart = LambertChart(lat0, lon0, 30.0 * sign, 60.0 * sign)
    x = np.linspace(-half_x, half_x, n[0])
    y = np.linspace(-half_y, half_y, n[1])
    mask = coastline.builtin_land_mask(chart, x, y)
    np.testing.assert_array_equal(mask.land, coastline._streamed_cells(chart, x, y))
    assert 0 < mask.land.sum() < mask.land.size


def test_a_damaged_cache_file_is_rebuilt_by_the_coastline(real_cache):
    chart = LambertChart(48.4, -5.0)
    x = np.linspace(-100e3, 100e3, 81)
    y = np.linspace(-60e3, 60e3, 49)
    expected = coastline._streamed_cells(chart, x, y)
    with open(real_cache.path, 'r+b') as stream:      # every byte of Brittany's band
        row = int((90.0 - 48.4) * 120.0) // land_raster.BAND_ROWS * land_raster.BAND_ROWS
        stream.seek(land_raster.HEADER_BYTES + row * land_raster.ROW_BYTES)
        stream.write(b'\x00' * land_raster.BAND_ROWS * land_raster.ROW_BYTES)
    land_raster._opened.clear()
    mask = coastline.builtin_land_mask(chart, x, y)
    np.testing.assert_array_equal(mask.land, expected)
    assert expected.any()


def test_an_unwritable_cache_falls_back_to_streaming(monkeypatch, tmp_path):
    blocker = tmp_path / 'not_a_directory'
    blocker.write_text('')
    monkeypatch.setenv(land_raster.CACHE_ENV, str(blocker))
    monkeypatch.setattr(land_raster, '_opened', {})
    chart = LambertChart(48.4, -5.0)
    x = np.linspace(-50e3, 50e3, 41)
    y = np.linspace(-30e3, 30e3, 25)
    mask = coastline.builtin_land_mask(chart, x, y)
    np.testing.assert_array_equal(mask.land, coastline._streamed_cells(chart, x, y))
    assert mask.land.any() and not mask.land.all()

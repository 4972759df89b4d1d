# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The coastline's chart cells kept in the user's cache: the same cells, looked up once."""

import os

import numpy as np
import pytest

from ship_routing.geo import coast_cache, coastline, land_raster
from ship_routing.geo.chart import LambertChart


class _Raster:
    """A stand-in for the packed raster: land where (row + 3 col) % 7 < 2; counts lookups."""

    def __init__(self):
        self.lookups = 0

    def is_land(self, rows, cols):
        self.lookups += 1
        return (np.asarray(rows) + 3 * np.asarray(cols)) % 7 < 2


@pytest.fixture
def raster(monkeypatch, tmp_path):
    """Return the stand-in raster, the coastline using it, the cache on in a temporary dir."""
    fake = _Raster()
    monkeypatch.setattr(coastline, '_packed_land', lambda rebuild=False: fake)
    monkeypatch.setenv(land_raster.CACHE_ENV, str(tmp_path / 'cache'))
    monkeypatch.setenv(coast_cache.ENABLE_ENV, '1')
    return fake


CHART = LambertChart(44.0, -40.0)
X = np.linspace(-3.0e6, 3.0e6, 161)
Y = np.linspace(-1.4e6, 1.4e6, 81)


def _expected(chart, x, y):
    """Return the stand-in raster's cells at the grid's centres, as the coastline finds them."""
    rows, cols = coastline._raster_cells(chart, x, y)
    return (rows + 3 * cols) % 7 < 2


def _entries(tmp_path):
    folder = tmp_path / 'cache' / coast_cache.SUBDIR
    return sorted(p.name for p in folder.iterdir()) if folder.exists() else []


def test_a_grid_looked_up_again_comes_from_the_cache(raster, tmp_path):
    first = coastline.builtin_land_mask(CHART, X, Y)
    expected = _expected(CHART, X, Y)
    np.testing.assert_array_equal(first.land, expected)
    assert 0 < expected.sum() < expected.size
    looked_up = raster.lookups
    assert looked_up >= 1 and len(_entries(tmp_path)) == 1
    again = coastline.builtin_land_mask(CHART, X, Y)
    assert raster.lookups == looked_up                  # not looked up: read back
    np.testing.assert_array_equal(again.land, expected)
    assert again.land.dtype == bool and again.land.shape == (Y.size, X.size)
    np.testing.assert_array_equal(again.x, X)
    np.testing.assert_array_equal(again.y, Y)


@pytest.mark.parametrize('other', [
    lambda: (LambertChart(44.0, -40.0 + 1e-9), X, Y),          # another chart, barely
    lambda: (LambertChart(44.0, -40.0, earth='wgs84'), X, Y),  # another figure of the earth
    lambda: (CHART, X + 0.5, Y),                                 # the grid shifted half a metre
    lambda: (CHART, X, Y[:-1]),                                  # one row fewer
])
def test_another_chart_or_grid_is_another_entry(raster, tmp_path, other):
    coastline.builtin_land_mask(CHART, X, Y)
    chart, x, y = other()
    looked_up = raster.lookups
    mask = coastline.builtin_land_mask(chart, x, y)
    assert raster.lookups > looked_up
    np.testing.assert_array_equal(mask.land, _expected(chart, x, y))
    assert len(_entries(tmp_path)) == 2


@pytest.mark.parametrize('damage', ['truncate', 'magic', 'shape', 'empty'])
def test_a_damaged_entry_is_a_miss_and_rewritten(raster, tmp_path, damage):
    coastline.builtin_land_mask(CHART, X, Y)
    path = tmp_path / 'cache' / coast_cache.SUBDIR / _entries(tmp_path)[0]
    raw = path.read_bytes()
    path.write_bytes({'truncate': raw[:-1], 'magic': b'X' + raw[1:], 'empty': b'',
                      'shape': raw[:8] + (Y.size + 1).to_bytes(8, 'little') + raw[16:]}[damage])
    looked_up = raster.lookups
    mask = coastline.builtin_land_mask(CHART, X, Y)
    assert raster.lookups > looked_up
    np.testing.assert_array_equal(mask.land, _expected(CHART, X, Y))
    assert path.read_bytes() == raw                      # written again, whole


def test_an_unwritable_cache_leaves_the_lookup_as_it_was(raster, monkeypatch, tmp_path):
    blocker = tmp_path / 'not_a_directory'
    blocker.write_text('')
    monkeypatch.setenv(land_raster.CACHE_ENV, str(blocker))
    for _ in range(2):
        looked_up = raster.lookups
        mask = coastline.builtin_land_mask(CHART, X, Y)
        assert raster.lookups > looked_up
        np.testing.assert_array_equal(mask.land, _expected(CHART, X, Y))


def test_the_cache_can_be_turned_off(raster, monkeypatch, tmp_path):
    monkeypatch.setenv(coast_cache.ENABLE_ENV, '0')
    coastline.builtin_land_mask(CHART, X, Y)
    looked_up = raster.lookups
    coastline.builtin_land_mask(CHART, X, Y)
    assert raster.lookups > looked_up
    assert _entries(tmp_path) == []


def test_entries_are_pruned_least_recently_used_first(tmp_path):
    folder = tmp_path / 'coast'
    folder.mkdir()
    for i, name in enumerate(['old', 'mid', 'new']):
        path = folder / (name + '.bin')
        path.write_bytes(b'\0' * 1000)
        os.utime(path, ns=(10 ** 18 + i * 10 ** 9,) * 2)
    coast_cache.prune(str(folder), max_bytes=2500)
    assert sorted(p.name for p in folder.iterdir()) == ['mid.bin', 'new.bin']


def test_the_key_follows_the_package_raster(raster, tmp_path):
    """A reinstalled raster (another size or time) is another key: its cells looked up again."""
    raster_path = tmp_path / 'globe.npz'
    raster_path.write_bytes(b'one')
    first = coast_cache.entry_path(CHART, X, Y, str(raster_path))
    assert coast_cache.entry_path(CHART, X, Y, str(raster_path)) == first
    raster_path.write_bytes(b'three')
    assert coast_cache.entry_path(CHART, X, Y, str(raster_path)) != first

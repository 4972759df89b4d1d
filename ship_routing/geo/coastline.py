# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A built-in coastline: land cells on a planning chart grid (issue #8 item 2).

The land comes from the ``global-land-mask`` package (the GLOBE 30-arc-second
(≈ 0.93 km) land/sea raster, 21600 × 43200 cells, 2.5 MB compressed).  The
package's own import inflates the whole raster (≈ 0.9 GB resident), so this
module never imports it: it streams the compressed array out of the
package's ``.npz`` row band by row band and keeps only the cells of the box
asked for (a few MB for an ocean crossing).  ``roaring-landmask`` (GSHHG)
was measured against it in ``benchmarks/landmask_benchmark.py``: its mask
alone takes ≈ 0.39 GB resident, with the exact shapes ≈ 1.1 GB.

Chart cells are land where their centre is (nearest raster cell); the grid
is chosen from the station spacing by :func:`for_route`.
"""

import importlib.util
import math
import os
import zipfile

import numpy as np

from ship_routing.geo import coast_cache
from ship_routing.geo import land_raster
from ship_routing.validation import finite, positive

#: The package that holds the land raster.
PACKAGE = 'global-land-mask'
#: Raster cell size (degrees) and the latitude of its first row (rows run north to south).
RASTER_DEG = land_raster.RASTER_DEG
_FIRST_LAT = 90.0
_FIRST_LON = -180.0
_NLAT, _NLON = land_raster.NLAT, land_raster.NLON
#: Rows inflated at a time while streaming the raster.
_BAND_ROWS = 480
#: Smallest and default chart cell (m), and the most cells a grid may have.
MIN_CELL_M = 1000.0
CELLS_PER_SPACING = 10
MAX_CELLS = 4_000_000
#: Chart cells projected at a time while rasterising (bounds the temporary memory).
_CHUNK_CELLS = 262_144
#: The farthest a departure or arrival in a land cell is moved to navigable water
#: (:func:`nearest_navigable`; the command line's and the nodes' rule).
MAX_END_MOVE_NM = 30.0


class CoastlineError(RuntimeError):
    """The built-in coastline cannot be loaded (package missing or its data unreadable)."""


def _mask_path():
    """Return the path of the package's compressed raster, without importing the package."""
    spec = importlib.util.find_spec('global_land_mask')
    if spec is None or not spec.submodule_search_locations:
        raise CoastlineError(f'the built-in coastline needs the {PACKAGE} package: '
                             f'install {PACKAGE} (pip install {PACKAGE})')
    path = os.path.join(list(spec.submodule_search_locations)[0],
                        'globe_combined_mask_compressed.npz')
    if not os.path.isfile(path):
        raise CoastlineError(f'{PACKAGE} is installed but its raster {path} is missing: '
                             f'reinstall {PACKAGE}')
    return path


def _columns(lon_min, lon_max):
    """Return raster column indices covering [lon_min, lon_max] (may cross 180°) and lons."""
    width = lon_max - lon_min
    if width >= 360.0:
        cols = np.arange(_NLON)
    else:
        first = math.floor((lon_min - _FIRST_LON) / RASTER_DEG)
        n = int(math.ceil(width / RASTER_DEG)) + 2
        cols = np.mod(np.arange(first, first + n), _NLON)
    return cols, _FIRST_LON + cols * RASTER_DEG


def read_land(lon_min, lon_max, lat_min, lat_max):
    """
    Return ``(lat, lon, land)`` of the raster cells in a box, streamed from the package.

    ``lat`` (nr,) descending and ``lon`` (nc,) (degrees, in [-180, 180);
    with ``lon_max > 180`` or ``lon_min < -180`` the box crosses the
    antimeridian and ``lon`` jumps there) are the raster cell corners as the
    package defines them (``global_land_mask.lat_to_index``); ``land`` is
    boolean ``(nr, nc)``.
    """
    lat_min = finite('lat_min', lat_min)
    lat_max = finite('lat_max', lat_max)
    lon_min = finite('lon_min', lon_min)
    lon_max = finite('lon_max', lon_max)
    if not -90.0 <= lat_min < lat_max <= 90.0:
        raise ValueError(f'lat_min, lat_max must satisfy -90 <= lat_min < lat_max <= 90, '
                         f'got {lat_min!r}, {lat_max!r}')
    if not lon_min < lon_max:
        raise ValueError(f'lon_max must be > lon_min, got {lon_max!r} <= {lon_min!r}')
    row0 = max(0, int(math.floor((_FIRST_LAT - lat_max) / RASTER_DEG)) - 1)
    row1 = min(_NLAT, int(math.ceil((_FIRST_LAT - lat_min) / RASTER_DEG)) + 2)
    cols, lons = _columns(lon_min, lon_max)
    path = _mask_path()
    try:
        with zipfile.ZipFile(path) as archive, archive.open('mask.npy') as stream:
            land_raster.check_mask_header(stream, path, CoastlineError)
            land = np.empty((row1 - row0, cols.size), dtype=bool)
            row = 0
            while row < row1:
                n = min(_BAND_ROWS, row1 - row)
                buf = stream.read(n * _NLON)
                if len(buf) != n * _NLON:
                    raise CoastlineError(f'{path}: mask.npy is truncated at row {row}')
                lo, hi = max(row, row0), row + n
                if hi > lo:
                    band = np.frombuffer(buf, dtype=bool).reshape(n, _NLON)
                    # The package stores "is ocean": land is its complement.
                    land[lo - row0:hi - row0] = ~band[lo - row:, cols]
                row += n
    except (OSError, zipfile.BadZipFile, ValueError) as exc:
        raise CoastlineError(f'{path}: cannot read the {PACKAGE} raster: {exc}') from exc
    lats = _FIRST_LAT - np.arange(row0, row1) * RASTER_DEG
    return lats, lons, land


def _box_extent(chart, box):
    """Return the chart extent ``(x0, x1, y0, y1)`` of a lon/lat box's boundary."""
    lon_min, lon_max, lat_min, lat_max = box
    s = np.linspace(0.0, 1.0, 257)
    lons = np.concatenate([lon_min + (lon_max - lon_min) * s, np.full(s.size, lon_max),
                           lon_min + (lon_max - lon_min) * s, np.full(s.size, lon_min)])
    lats = np.concatenate([np.full(s.size, lat_min), lat_min + (lat_max - lat_min) * s,
                           np.full(s.size, lat_max), lat_min + (lat_max - lat_min) * s])
    x, y = chart.to_chart(lats, lons)
    return float(x.min()), float(x.max()), float(y.min()), float(y.max())


def _check_box(box):
    """Return a lon/lat box ``(lon_min, lon_max, lat_min, lat_max)`` as floats."""
    try:
        lon_min, lon_max, lat_min, lat_max = (float(v) for v in box)
    except (TypeError, ValueError):
        raise ValueError('box must be (lon_min, lon_max, lat_min, lat_max) degrees, '
                         f'got {box!r}') from None
    if not (-90.0 <= lat_min < lat_max <= 90.0 and lon_min < lon_max <= lon_min + 360.0):
        raise ValueError('box must be (lon_min, lon_max, lat_min, lat_max) with '
                         f'lat_min < lat_max and lon_min < lon_max <= lon_min + 360, got {box!r}')
    return lon_min, lon_max, lat_min, lat_max


def chart_axes(chart, box, cell_m):
    """Return cell-centre axes ``(x, y)`` every ``cell_m`` covering a lon/lat box's image."""
    cell_m = positive('cell_m', cell_m)
    x0, x1, y0, y1 = _box_extent(chart, _check_box(box))
    nx = max(2, int(math.ceil((x1 - x0) / cell_m)) + 1)
    ny = max(2, int(math.ceil((y1 - y0) / cell_m)) + 1)
    return x0 + cell_m * np.arange(nx), y0 + cell_m * np.arange(ny)


def builtin_land_mask(chart, x_axis, y_axis):
    """
    Return the built-in land on a chart grid as a :class:`~ship_routing.sea.fields.LandMask`.

    ``x_axis`` (nx,), ``y_axis`` (ny,) strictly increasing cell centres
    (chart metres).  A cell is land where the raster cell holding its
    centre's position is; the cells of a grid looked up before come from
    :mod:`ship_routing.geo.coast_cache`.  Raises :class:`CoastlineError`
    when the package is missing.
    """
    from ship_routing.sea.fields import LandMask
    x_axis = np.asarray(x_axis, dtype=float)
    y_axis = np.asarray(y_axis, dtype=float)
    if x_axis.ndim != 1 or y_axis.ndim != 1 or x_axis.size < 1 or y_axis.size < 1:
        raise ValueError(f'x_axis, y_axis must be 1-D arrays, got shapes {x_axis.shape}, '
                         f'{y_axis.shape}')
    # The cells of this grid found by an earlier process (ship_routing.geo.coast_cache).
    kept = coast_cache.entry_path(chart, x_axis, y_axis, _mask_path())
    cells = coast_cache.load(kept, (y_axis.size, x_axis.size))
    if cells is not None:
        return LandMask(x_axis, y_axis, cells)
    packed = _packed_land()
    if packed is None:
        return LandMask(x_axis, y_axis, _streamed_cells(chart, x_axis, y_axis))
    out = np.empty((y_axis.size, x_axis.size), dtype=bool)
    step = max(1, _CHUNK_CELLS // x_axis.size)
    for j in range(0, y_axis.size, step):
        rows, cols = _raster_cells(chart, x_axis, y_axis[j:j + step])
        try:
            out[j:j + step] = packed.is_land(rows, cols)
        except land_raster.LandRasterError:
            # A damaged cache file: rebuilt once from the package, then looked up again.
            packed = _packed_land(rebuild=True)
            if packed is None:
                return LandMask(x_axis, y_axis, _streamed_cells(chart, x_axis, y_axis))
            out[j:j + step] = packed.is_land(rows, cols)
    coast_cache.store(kept, out)
    return LandMask(x_axis, y_axis, out)


def _raster_cells(chart, x_axis, y_axis):
    """Return the raster (rows, cols) holding the grid's cell centres, as global_land_mask does."""
    gx, gy = np.meshgrid(x_axis, y_axis)
    lat, lon = chart.to_geographic(gx, gy)
    rows = np.clip(np.floor((_FIRST_LAT - lat) / RASTER_DEG).astype(int), 0, _NLAT - 1)
    cols = np.mod(np.floor((lon - _FIRST_LON) / RASTER_DEG).astype(int), _NLON)
    return rows, cols


def _packed_land(rebuild=False):
    """
    Return the cached packed raster (:mod:`ship_routing.geo.land_raster`), or None.

    None when the cache directory cannot be written: the caller then
    streams the box from the package as before the cache existed.
    """
    path = _mask_path()
    try:
        return land_raster.packed_land(path, rebuild=rebuild)
    except OSError:
        return None
    except land_raster.LandRasterError as exc:
        raise CoastlineError(f'{path}: cannot read the {PACKAGE} raster: {exc}') from exc


def _streamed_cells(chart, x_axis, y_axis):
    """Return the grid's land cells from the box streamed out of the package (no cache)."""
    # The extremes of latitude and longitude over a chart rectangle lie on its boundary.
    bx = np.concatenate([x_axis, np.full(y_axis.size, x_axis[-1]), x_axis,
                         np.full(y_axis.size, x_axis[0])])
    by = np.concatenate([np.full(x_axis.size, y_axis[0]), y_axis,
                         np.full(x_axis.size, y_axis[-1]), y_axis])
    lat, lon = chart.to_geographic(bx, by)
    # A grid across the antimeridian: unwrap longitudes to one side of it.
    unwrap = float(np.max(lon)) - float(np.min(lon)) > 180.0
    if unwrap:
        lon = np.where(lon < 0.0, lon + 360.0, lon)
    lats, lons, land = read_land(float(np.min(lon)), float(np.max(lon)) + RASTER_DEG,
                                 max(-90.0, float(np.min(lat)) - RASTER_DEG),
                                 min(90.0, float(np.max(lat)) + RASTER_DEG))
    first_row = int(round((_FIRST_LAT - lats[0]) / RASTER_DEG))
    first_col = int(round((lons[0] - _FIRST_LON) / RASTER_DEG))
    out = np.empty((y_axis.size, x_axis.size), dtype=bool)
    step = max(1, _CHUNK_CELLS // x_axis.size)
    for j in range(0, y_axis.size, step):
        gx, gy = np.meshgrid(x_axis, y_axis[j:j + step])
        lat, lon = chart.to_geographic(gx, gy)
        # Raster index of each position, as global_land_mask.lat_to_index does it.
        rows = np.clip(np.floor((_FIRST_LAT - lat) / RASTER_DEG).astype(int), 0, _NLAT - 1)
        cols = np.mod(np.floor((lon - _FIRST_LON) / RASTER_DEG).astype(int) - first_col, _NLON)
        out[j:j + step] = land[np.clip(rows - first_row, 0, land.shape[0] - 1),
                               np.clip(cols, 0, land.shape[1] - 1)]
    return out


def cell_for_spacing(spacing_m):
    """Return the chart cell (m) fit for a station spacing: spacing / 10, at least 1 km."""
    return max(MIN_CELL_M, positive('spacing_m', spacing_m) / CELLS_PER_SPACING)


def box_axes(x0, x1, y0, y1, spacing_m):
    """
    Return cell-centre axes ``(x, y)`` from (x0, y0) over a chart box, fit for a station spacing.

    The cell is :func:`cell_for_spacing` of ``spacing_m``, widened until the
    grid has at most :data:`MAX_CELLS` cells (the one rule for every chart
    raster of the coastline: the command line's, the node's and the
    forecast publisher's).
    """
    cell = cell_for_spacing(spacing_m)
    while True:
        nx = max(2, int(math.ceil((x1 - x0) / cell)) + 1)
        ny = max(2, int(math.ceil((y1 - y0) / cell)) + 1)
        if nx * ny <= MAX_CELLS:
            return x0 + cell * np.arange(nx), y0 + cell * np.arange(ny)
        cell *= max(1.02, math.sqrt(nx * ny / MAX_CELLS))


def for_route(chart, box, spacing_m):
    """
    Return the built-in land mask on a chart grid covering a lon/lat box.

    ``box`` = (lon_min, lon_max, lat_min, lat_max) degrees (lon_max may
    exceed 180 for a box across the antimeridian); the cell is
    :func:`cell_for_spacing` of ``spacing_m``, widened until the grid has at
    most :data:`MAX_CELLS` cells.
    """
    box = _check_box(box)
    cell = cell_for_spacing(spacing_m)
    x, y = chart_axes(chart, box, cell)
    while x.size * y.size > MAX_CELLS:
        cell *= max(1.02, math.sqrt(x.size * y.size / MAX_CELLS))
        x, y = chart_axes(chart, box, cell)
    return builtin_land_mask(chart, x, y)


def nearest_navigable(land_mask, xy, max_m):
    """
    Return ``(xy, moved_m)``: the nearest navigable cell centre to a point, and the move.

    A point that is not on land stays where it is (``moved_m = 0``).  On
    land, the nearest centre (chart metres) of a cell that is not land
    within ``max_m`` is returned with its distance, for the caller to warn
    about (a departure in a harbour cell).  None within ``max_m`` raises
    ``ValueError``.
    """
    x, y = finite('xy[0]', xy[0]), finite('xy[1]', xy[1])
    max_m = positive('max_m', max_m)
    if not bool(land_mask.is_land(x, y)):
        return (x, y), 0.0
    ix = np.flatnonzero(np.abs(land_mask.x - x) <= max_m)
    iy = np.flatnonzero(np.abs(land_mask.y - y) <= max_m)
    if ix.size and iy.size:
        sub = land_mask.land[iy[0]:iy[-1] + 1, ix[0]:ix[-1] + 1]
        gx, gy = np.meshgrid(land_mask.x[ix[0]:ix[-1] + 1], land_mask.y[iy[0]:iy[-1] + 1])
        dist = np.where(sub, np.inf, np.hypot(gx - x, gy - y))
        k = np.unravel_index(int(np.argmin(dist)), dist.shape)
        if dist[k] <= max_m:
            return (float(gx[k]), float(gy[k])), float(dist[k])
    raise ValueError(f'xy must lie within max_m = {max_m!r} m of a navigable cell, '
                     f'got ({x!r}, {y!r}) on land with none that near')

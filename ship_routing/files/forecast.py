# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Forecast files onto the planning chart: GRIB2 waves and NetCDF currents (SPEC §9).

* **Waves, GRIB2** through cfgrib/eccodes (xarray): NOAA WAVEWATCH III
  (``swh`` = HTSGW, ``dirpw``, ``perpw``) and ECMWF (``swh``, ``mwd``,
  ``mwp``, ``pp1d``).  Directions are degrees true the waves come *from*.
* **Currents, NetCDF** through xarray/netCDF4: Copernicus Marine (``uo``,
  ``vo``) and HYCOM (``water_u``, ``water_v``), the shallowest depth; CF
  ``scale_factor``, ``add_offset`` and ``_FillValue`` are honoured by
  xarray's decoding (a masked value is land).  Currents flow *toward*.

Each reader opens the file lazily, crops it to the route's box plus a margin
(longitudes 0…360 or −180…180, a box across 180° included) before loading
anything, turns valid times (reference + step) into seconds after a
reference, turns directions into toward-vectors in chart axes (rotation by
the meridian convergence γ at each chart cell, SPEC §6), and resamples onto
a regular chart grid (bilinear in latitude/longitude on the source grid;
NaN where any source corner is missing).  Problems with a file raise
:class:`ForecastError` naming the file, the variable and what was found.
"""

import dataclasses
import datetime
import math
import os

import numpy as np

from ship_routing.geo.sailings import great_circle_points
from ship_routing.sea.fields import CurrentField, LandMask, WaveField
from ship_routing.validation import at_least

#: Candidate variable names, in order of preference (lower-case).
WAVE_HEIGHT = ('swh', 'htsgw')
WAVE_DIRECTION = ('mwd', 'dirpw')
WAVE_PERIOD = ('pp1d', 'perpw', 'mwp')
CURRENT_U = ('uo', 'water_u', 'u', 'eastward_sea_water_velocity')
CURRENT_V = ('vo', 'water_v', 'v', 'northward_sea_water_velocity')
#: Accepted units (lower-case) and the factor to SI.
METRES = {'m': 1.0, 'metre': 1.0, 'metres': 1.0, 'meter': 1.0, 'meters': 1.0}
DEGREES = {'degree true': 1.0, 'degrees true': 1.0, 'degree_true': 1.0, 'deg': 1.0,
           'degree': 1.0, 'degrees': 1.0, 'degrees_true': 1.0, '°': 1.0}
SECONDS = {'s': 1.0, 'second': 1.0, 'seconds': 1.0, 'sec': 1.0}
SPEEDS = {'m s-1': 1.0, 'm/s': 1.0, 'm s**-1': 1.0, 'm.s-1': 1.0, 'meter/sec': 1.0,
          'meters/second': 1.0, 'metres/second': 1.0, 'm sec-1': 1.0, 'cm s-1': 0.01,
          'cm/s': 0.01}
#: The most chart cells per time slab the resampled grid may have.
MAX_CELLS = 250_000
#: The chart cell is the source spacing times this (bilinear on the source).
CELL_PER_SOURCE = 1.0


class ForecastError(ValueError):
    """A forecast file that cannot be used: names the file, the variable, what was found."""


@dataclasses.dataclass(frozen=True)
class Forecast:
    """
    A forecast read onto the chart.

    ``field`` a :class:`WaveField` or :class:`CurrentField` (``t`` = valid
    times in seconds after ``reference_utc``, an aware UTC datetime);
    ``source`` the path; ``variables`` maps the role ('hs', 'dir', 'tp',
    'u', 'v') to the file's variable name; ``box_lonlat`` the cropped box
    (lon_min, lon_max, lat_min, lat_max) degrees; ``missing`` a
    :class:`LandMask` of the chart cells lacking data at some time (land in
    the file, or outside it); ``notes`` human-readable remarks.
    """

    field: object
    reference_utc: datetime.datetime
    source: str
    variables: dict
    box_lonlat: tuple
    missing: LandMask
    notes: tuple = ()


# --------------------------------------------------------------------------
# opening and choosing variables


def _open(path, kind):
    """Open a file lazily with xarray, turning every failure into a ForecastError."""
    import xarray as xr
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise ForecastError(f'{path}: no such file')
    try:
        if kind == 'grib':
            return xr.open_dataset(path, engine='cfgrib', decode_timedelta=True,
                                   backend_kwargs={'indexpath': '', 'errors': 'raise'})
        return xr.open_dataset(path, mask_and_scale=True, decode_times=True)
    except Exception as exc:  # noqa: B902 -- any reader failure is the file's fault
        what = 'GRIB2' if kind == 'grib' else 'NetCDF'
        raise ForecastError(f'{path}: cannot be read as {what} '
                            f'({type(exc).__name__}: {exc})') from exc


def _find(ds, path, role, names, units_table):
    """Return (name, factor to SI) of the first variable of ``names`` in ``ds``."""
    lower = {str(k).lower(): k for k in ds.data_vars}
    by_standard = {str(ds[k].attrs.get('standard_name', '')).lower(): k for k in ds.data_vars}
    for name in names:
        key = lower.get(name, by_standard.get(name))
        if key is None:
            continue
        units = str(ds[key].attrs.get('units', '')).strip()
        factor = units_table.get(units.lower())
        if factor is None:
            raise ForecastError(f'{path}: variable {key!r} ({role}) has units {units!r}, '
                                f'expected one of {sorted(units_table)}')
        return key, factor
    return None, None


def _require(ds, path, role, names, units_table):
    key, factor = _find(ds, path, role, names, units_table)
    if key is None:
        found = ', '.join(sorted(str(k) for k in ds.data_vars)) or 'no variables'
        raise ForecastError(f'{path}: no {role} variable (looked for {", ".join(names)}); '
                            f'found {found}')
    return key, factor


def _coord(ds, path, names):
    for name in names:
        if name in ds.coords or name in ds.dims:
            return name
    raise ForecastError(f'{path}: no {names[0]} coordinate (looked for {", ".join(names)}); '
                        f'found {", ".join(sorted(str(c) for c in ds.coords))}')


# --------------------------------------------------------------------------
# the box and the crop


def route_box(route, margin_deg=5.0):
    """
    Return the box ``(lon_min, lon_max, lat_min, lat_max)`` of a route's great circle.

    ``route`` = (start_lat, start_lon, goal_lat, goal_lon) degrees; the box
    holds the great circle plus ``margin_deg`` on every side; longitudes
    are continuous from the start's (``lon_max`` may exceed 180).
    """
    lat1, lon1, lat2, lon2 = (float(v) for v in route)
    lats, lons = great_circle_points(lat1, lon1, lat2, lon2, 181)
    lons = lon1 + np.mod(lons - lon1 + 180.0, 360.0) - 180.0
    margin = at_least('margin_deg', margin_deg, 0.0)
    lon_min, lon_max = float(lons.min()) - margin, float(lons.max()) + margin
    if lon_min < -180.0 and lon_max < 180.0:
        lon_min, lon_max = lon_min + 360.0, lon_max + 360.0
    return (lon_min, lon_max, max(-90.0, float(lats.min()) - margin),
            min(90.0, float(lats.max()) + margin))


def _box(box_lonlat, route, margin_deg):
    if (box_lonlat is None) == (route is None):
        raise ValueError('give exactly one of box_lonlat and route, got '
                         f'box_lonlat={box_lonlat!r}, route={route!r}')
    if route is not None:
        return route_box(route, margin_deg)
    try:
        lon_min, lon_max, lat_min, lat_max = (float(v) for v in box_lonlat)
    except (TypeError, ValueError):
        raise ValueError('box_lonlat must be (lon_min, lon_max, lat_min, lat_max), '
                         f'got {box_lonlat!r}') from None
    if not (lat_min < lat_max and lon_min < lon_max <= lon_min + 360.0):
        raise ValueError('box_lonlat must have lat_min < lat_max and '
                         f'lon_min < lon_max <= lon_min + 360, got {box_lonlat!r}')
    margin = at_least('margin_deg', margin_deg, 0.0)
    return (lon_min - margin, lon_max + margin, max(-90.0, lat_min - margin),
            min(90.0, lat_max + margin))


def _crop_indices(path, lat, lon, box):
    """
    Return (lat rows ascending, lon columns, unwrapped lons, lats) of a box on a grid.

    Longitudes are taken cyclically (a global grid, 0…360 or −180…180, is
    joined across its seam); one extra source row/column on each side
    keeps the box's edge inside the bilinear stencil.
    """
    lon_min, lon_max, lat_min, lat_max = box
    dlat = np.min(np.abs(np.diff(lat))) if lat.size > 1 else 0.0
    rows = np.flatnonzero((lat >= lat_min - dlat * 1.0001) & (lat <= lat_max + dlat * 1.0001))
    rows = rows[np.argsort(lat[rows])]
    lon = np.asarray(lon, dtype=float)
    dlon = np.min(np.abs(np.diff(lon))) if lon.size > 1 else 0.0
    offset = np.mod(lon - (lon_min - dlon * 1.0001), 360.0)
    global_grid = lon.size > 1 and abs(lon.size * dlon - 360.0) < 1e-6 * 360.0
    width = lon_max - lon_min + 2.0002 * dlon
    cols = np.flatnonzero(offset <= width)
    cols = cols[np.argsort(offset[cols], kind='stable')]
    unwrapped = (lon_min - dlon * 1.0001) + offset[cols]
    if global_grid and width >= 360.0:
        cols = np.concatenate([cols, cols[:1]])
        unwrapped = np.concatenate([unwrapped, unwrapped[:1] + 360.0])
    if rows.size < 2 or cols.size < 2:
        raise ForecastError(
            f'{path}: no overlap with the route box lon [{lon_min:.3f}, {lon_max:.3f}], '
            f'lat [{lat_min:.3f}, {lat_max:.3f}]: the file covers lon '
            f'[{float(np.min(lon)):.3f}, {float(np.max(lon)):.3f}], '
            f'lat [{float(np.min(lat)):.3f}, {float(np.max(lat)):.3f}]')
    return rows, cols, unwrapped, lat[rows]


def _load(var, path, name, lat_dim, lon_dim, rows, cols, extra):
    """Load a variable's cropped block as float64 (time, lat, lon)."""
    sel = {lat_dim: rows, lon_dim: cols}
    sel.update(extra)
    try:
        block = var.isel(sel)
        dims = [d for d in block.dims if d not in (lat_dim, lon_dim)]
        block = block.transpose(*dims, lat_dim, lon_dim)
        values = np.asarray(block.values, dtype=float)
    except Exception as exc:  # noqa: B902 -- a truncated file fails here
        raise ForecastError(f'{path}: variable {name!r} cannot be loaded '
                            f'({type(exc).__name__}: {exc})') from exc
    return values.reshape((-1,) + values.shape[-2:])


# --------------------------------------------------------------------------
# times


def _utc(value):
    """Return a numpy datetime64 (or datetime) as an aware UTC datetime."""
    if isinstance(value, datetime.datetime):
        if value.tzinfo is None:
            raise ValueError(f'reference_utc must be timezone-aware, got {value!r}')
        return value.astimezone(datetime.timezone.utc)
    ns = int(np.datetime64(value, 'ns').astype('int64'))
    return (datetime.datetime(1970, 1, 1, tzinfo=datetime.timezone.utc)
            + datetime.timedelta(microseconds=ns // 1000))


def _seconds_after(valid, reference):
    """Return valid times (datetime64 array) in seconds after an aware datetime."""
    ref = np.datetime64(reference.astimezone(datetime.timezone.utc).replace(tzinfo=None), 'ns')
    return (np.asarray(valid, dtype='datetime64[ns]') - ref) / np.timedelta64(1, 's')


# --------------------------------------------------------------------------
# resampling


def _chart_grid(chart, lats, lons):
    """Return chart axes covering the image of a lat/lon block at about its spacing."""
    s = np.linspace(0.0, 1.0, 129)
    lo0, lo1, la0, la1 = lons[0], lons[-1], lats[0], lats[-1]
    bl = np.concatenate([lo0 + (lo1 - lo0) * s, np.full(s.size, lo1),
                         lo0 + (lo1 - lo0) * s, np.full(s.size, lo0)])
    bb = np.concatenate([np.full(s.size, la0), la0 + (la1 - la0) * s,
                         np.full(s.size, la1), la0 + (la1 - la0) * s])
    x, y = chart.to_chart(np.clip(bb, -89.9, 89.9), bl)
    # The grid covers the block's image; its cells outside the block have no data.
    x0, x1, y0, y1 = float(x.min()), float(x.max()), float(y.min()), float(y.max())
    mid = math.radians(0.5 * (la0 + la1))
    dlat = float(np.min(np.diff(lats)))
    dlon = float(np.min(np.diff(lons)))
    radius = 6371e3
    cell = CELL_PER_SOURCE * radius * math.radians(min(dlat, dlon * max(math.cos(mid), 0.1)))
    cell *= float(chart.scale_factor(0.5 * (la0 + la1), 0.5 * (lo0 + lo1)))
    # Nodes on multiples of the cell: the chart origin is a node.
    while True:
        i0, i1 = math.floor(x0 / cell), math.ceil(x1 / cell)
        j0, j1 = math.floor(y0 / cell), math.ceil(y1 / cell)
        nx, ny = max(2, i1 - i0 + 1), max(2, j1 - j0 + 1)
        if nx * ny <= MAX_CELLS:
            break
        cell *= max(1.02, math.sqrt(nx * ny / MAX_CELLS))
    return cell * (i0 + np.arange(nx)), cell * (j0 + np.arange(ny))


def _stencil(chart, x, y, lats, lons):
    """Return the chart cells' positions and bilinear stencil on the (ascending) block."""
    gx, gy = np.meshgrid(x, y)
    lat, lon = chart.to_geographic(gx, gy)
    lon = lons[0] + np.mod(lon - lons[0], 360.0)
    inside = ((lat >= lats[0]) & (lat <= lats[-1]) & (lon >= lons[0]) & (lon <= lons[-1]))
    iy = np.clip(np.searchsorted(lats, lat, side='right') - 1, 0, lats.size - 2)
    ix = np.clip(np.searchsorted(lons, lon, side='right') - 1, 0, lons.size - 2)
    fy = np.clip((lat - lats[iy]) / (lats[iy + 1] - lats[iy]), 0.0, 1.0)
    fx = np.clip((lon - lons[ix]) / (lons[ix + 1] - lons[ix]), 0.0, 1.0)
    return lat, lon, inside, (iy, ix, fy, fx)


def _no_empty_slab(path, valid, named):
    """Refuse a variable with no value at all in the box at some valid time."""
    for name, values in named:
        if values is None:
            continue
        empty = np.flatnonzero(np.isnan(values).all(axis=(1, 2)))
        if empty.size:
            when = _utc(valid[empty[0]]).isoformat()
            raise ForecastError(f'{path}: variable {name!r} has no value in the box at '
                                f'{when} (a truncated file, or a box all on land)')


def _fill_nearest(values, empty):
    """
    Return (nt, ny, nx) values with NaN cells taking the nearest valid cell's value.

    Cells without data then carry a placeholder that does not bend a spline
    through their neighbours; a slab with no valid cell takes ``empty``.
    """
    from scipy import ndimage
    out = np.array(values, dtype=float)
    for slab in out:
        nan = np.isnan(slab)
        if not nan.any():
            continue
        if nan.all():
            slab[:] = empty
            continue
        index = ndimage.distance_transform_edt(nan, return_distances=False, return_indices=True)
        slab[:] = slab[tuple(index)]
    return out


def _bilinear(values, stencil, inside):
    """Bilinear values (nt, ny, nx) on the chart cells; NaN outside or at a missing corner."""
    iy, ix, fy, fx = stencil
    out = 0.0
    for dy, dx, w in ((0, 0, (1.0 - fy) * (1.0 - fx)), (0, 1, (1.0 - fy) * fx),
                      (1, 0, fy * (1.0 - fx)), (1, 1, fy * fx)):
        # A corner of zero weight contributes nothing, even when it is missing.
        out = out + np.where(w == 0.0, 0.0, values[:, iy + dy, ix + dx] * w)
    out[:, ~inside] = np.nan
    return out


# --------------------------------------------------------------------------
# waves


def read_waves(path, chart, box_lonlat=None, route=None, margin_deg=5.0, reference_utc=None):
    """
    Read a GRIB2 wave forecast onto the chart (SPEC §9): a :class:`Forecast` of a WaveField.

    Give ``box_lonlat`` = (lon_min, lon_max, lat_min, lat_max) or ``route``
    = (start_lat, start_lon, goal_lat, goal_lon) degrees; the file is
    cropped to it plus ``margin_deg``.  ``t`` = valid times (reference +
    step) in seconds after ``reference_utc`` (default: the forecast's
    reference time).  Height in metres (NaN where missing), the unit
    vector the waves travel toward in chart axes (the opposite of the
    direction they come from, rotated by the meridian convergence), and
    the period where present (``pp1d`` before ``perpw`` before ``mwp``).
    """
    box = _box(box_lonlat, route, margin_deg)
    path = os.fspath(path)
    ds = _open(path, 'grib')
    try:
        hs_name, hs_k = _require(ds, path, 'significant wave height', WAVE_HEIGHT, METRES)
        dir_name, _ = _require(ds, path, 'wave direction', WAVE_DIRECTION, DEGREES)
        tp_name, tp_k = _find(ds, path, 'wave period', WAVE_PERIOD, SECONDS)
        lat_dim = _coord(ds, path, ('latitude', 'lat'))
        lon_dim = _coord(ds, path, ('longitude', 'lon'))
        lat = np.asarray(ds[lat_dim].values, dtype=float)
        lon = np.asarray(ds[lon_dim].values, dtype=float)
        rows, cols, lons, lats = _crop_indices(path, lat, lon, box)
        extra = {}
        if 'time' in ds[hs_name].dims:
            if ds.sizes['time'] != 1:
                raise ForecastError(f'{path}: variable {hs_name!r} holds '
                                    f'{ds.sizes["time"]} reference times; expected one')
            extra['time'] = 0
        for dim in ds[hs_name].dims:
            if dim not in (lat_dim, lon_dim, 'step', 'time'):
                extra[dim] = 0
        reference = _utc(ds['time'].values.ravel()[0]) if 'time' in ds.coords else None
        if 'valid_time' in ds.coords:
            valid = np.atleast_1d(ds['valid_time'].values).ravel()
        elif reference is not None and 'step' in ds.coords:
            valid = (np.datetime64(reference.replace(tzinfo=None), 'ns')
                     + np.atleast_1d(ds['step'].values).ravel())
        else:
            raise ForecastError(f'{path}: no valid_time or time + step coordinates')
        hs = _load(ds[hs_name], path, hs_name, lat_dim, lon_dim, rows, cols, extra) * hs_k
        from_deg = _load(ds[dir_name], path, dir_name, lat_dim, lon_dim, rows, cols, extra)
        tp = None
        if tp_name is not None:
            tp = _load(ds[tp_name], path, tp_name, lat_dim, lon_dim, rows, cols, extra) * tp_k
    finally:
        ds.close()
    if reference_utc is None:
        if reference is None:
            raise ForecastError(f'{path}: no forecast reference time; give reference_utc')
        reference_utc = reference
    reference_utc = _utc(reference_utc)
    t = _seconds_after(valid, reference_utc)
    if hs.shape[0] != t.size:
        raise ForecastError(f'{path}: variable {hs_name!r} has {hs.shape[0]} steps, '
                            f'valid_time {t.size}')
    order = np.argsort(t)
    t, hs, from_deg = t[order], hs[order], from_deg[order]
    tp = None if tp is None else tp[order]
    if np.any(np.diff(t) <= 0.0):
        raise ForecastError(f'{path}: repeated valid times in {hs_name!r}')
    _no_empty_slab(path, valid[order], ((hs_name, hs), (dir_name, from_deg), (tp_name, tp)))
    # The direction the waves travel toward, as (east, north) components: no wrap at 0/360.
    toward = np.radians(from_deg + 180.0)
    east, north = np.sin(toward), np.cos(toward)
    x, y = _chart_grid(chart, lats, lons)
    glat, glon, inside, stencil = _stencil(chart, x, y, lats, lons)
    hs_c = _bilinear(hs, stencil, inside)
    e_c = _bilinear(east, stencil, inside)
    n_c = _bilinear(north, stencil, inside)
    gamma = chart.convergence_rad(np.clip(glat, -89.999, 89.999), glon)
    cos_g, sin_g = np.cos(gamma), np.sin(gamma)
    dx, dy = e_c * cos_g - n_c * sin_g, e_c * sin_g + n_c * cos_g
    norm = np.hypot(dx, dy)
    missing = ~np.isfinite(hs_c) | ~np.isfinite(norm) | (norm < 1e-9)
    notes = []
    if tp is not None:
        tp_c = _bilinear(tp, stencil, inside)
        missing |= ~np.isfinite(tp_c)
        tp_c = _fill_nearest(np.where(missing, np.nan, np.maximum(tp_c, 0.0)), 0.0)
        if tp_name.lower() == 'mwp':
            notes.append('period: mean wave period mwp (no peak period in the file)')
    else:
        tp_c = None
        notes.append('no wave period in the file')
    hs_c = np.where(missing, np.nan, np.maximum(hs_c, 0.0))
    safe = np.where(missing, 1.0, norm)
    dx = _fill_nearest(np.where(missing, np.nan, dx / safe), 1.0)
    dy = _fill_nearest(np.where(missing, np.nan, dy / safe), 0.0)
    field = WaveField(x, y, hs_c, dx, dy, tp=tp_c, t=t)
    variables = {'hs': hs_name, 'dir': dir_name}
    if tp_name is not None:
        variables['tp'] = tp_name
    return Forecast(field, reference_utc, path, variables, (lons[0], lons[-1], lats[0], lats[-1]),
                    LandMask(x, y, missing.any(axis=0)), tuple(notes))


# --------------------------------------------------------------------------
# currents


def read_currents(path, chart, box_lonlat=None, route=None, margin_deg=5.0,
                  reference_utc=None):
    """
    Read a NetCDF current forecast onto the chart (SPEC §9): a :class:`Forecast` of a CurrentField.

    As :func:`read_waves`; the shallowest depth layer is taken; u, v (m/s)
    toward east and north are rotated into chart axes.  ``reference_utc``
    defaults to the first valid time.  CurrentField values must be finite:
    cells without data (masked = land, or outside the file) hold the
    nearest cell's current and are marked in ``Forecast.missing``.
    """
    box = _box(box_lonlat, route, margin_deg)
    path = os.fspath(path)
    ds = _open(path, 'netcdf')
    try:
        u_name, u_k = _require(ds, path, 'eastward current', CURRENT_U, SPEEDS)
        v_name, v_k = _require(ds, path, 'northward current', CURRENT_V, SPEEDS)
        lat_dim = _coord(ds, path, ('latitude', 'lat', 'y'))
        lon_dim = _coord(ds, path, ('longitude', 'lon', 'x'))
        lat = np.asarray(ds[lat_dim].values, dtype=float)
        lon = np.asarray(ds[lon_dim].values, dtype=float)
        rows, cols, lons, lats = _crop_indices(path, lat, lon, box)
        extra, notes = {}, []
        for dim in ds[u_name].dims:
            if dim in (lat_dim, lon_dim, 'time'):
                continue
            if dim in ds.coords and dim in ('depth', 'lev', 'level', 'z', 'deptht', 'elevation'):
                depth = np.abs(np.asarray(ds[dim].values, dtype=float))
                extra[dim] = int(np.argmin(depth))
                notes.append(f'depth: {dim} = {float(ds[dim].values[extra[dim]]):.6g} '
                             f'{ds[dim].attrs.get("units", "")} (the shallowest)'.rstrip())
            else:
                extra[dim] = 0
        if 'time' in ds[u_name].dims:
            valid = np.asarray(ds['time'].values).ravel()
            if not np.issubdtype(valid.dtype, np.datetime64):
                raise ForecastError(f'{path}: time coordinate is not CF-decodable '
                                    f'(units {ds["time"].attrs.get("units")!r})')
        else:
            valid = None
        u = _load(ds[u_name], path, u_name, lat_dim, lon_dim, rows, cols, extra) * u_k
        v = _load(ds[v_name], path, v_name, lat_dim, lon_dim, rows, cols, extra) * v_k
    finally:
        ds.close()
    if valid is None:
        if reference_utc is None:
            raise ForecastError(f'{path}: variable {u_name!r} has no time; give reference_utc')
        t = np.array([0.0])
        reference_utc = _utc(reference_utc)
    else:
        reference_utc = _utc(valid[0] if reference_utc is None else reference_utc)
        t = _seconds_after(valid, reference_utc)
    order = np.argsort(t)
    t, u, v = t[order], u[order], v[order]
    if np.any(np.diff(t) <= 0.0):
        raise ForecastError(f'{path}: repeated valid times in {u_name!r}')
    if valid is not None:
        _no_empty_slab(path, valid[order], ((u_name, u), (v_name, v)))
    x, y = _chart_grid(chart, lats, lons)
    glat, glon, inside, stencil = _stencil(chart, x, y, lats, lons)
    u_c = _bilinear(u, stencil, inside)
    v_c = _bilinear(v, stencil, inside)
    gamma = chart.convergence_rad(np.clip(glat, -89.999, 89.999), glon)
    cos_g, sin_g = np.cos(gamma), np.sin(gamma)
    ux, uy = u_c * cos_g - v_c * sin_g, u_c * sin_g + v_c * cos_g
    missing = ~(np.isfinite(ux) & np.isfinite(uy))
    field = CurrentField(x, y, _fill_nearest(np.where(missing, np.nan, ux), 0.0),
                         _fill_nearest(np.where(missing, np.nan, uy), 0.0), t=t)
    return Forecast(field, reference_utc, path, {'u': u_name, 'v': v_name},
                    (lons[0], lons[-1], lats[0], lats[-1]),
                    LandMask(x, y, missing.any(axis=0)), tuple(notes))


# --------------------------------------------------------------------------
# what a file holds


def _kind(path):
    with open(path, 'rb') as stream:
        head = stream.read(8)
    if head.startswith(b'GRIB'):
        return 'grib'
    if head.startswith((b'CDF', b'\x89HDF')):
        return 'netcdf'
    raise ForecastError(f'{path}: neither GRIB nor NetCDF (starts with {head!r})')


def describe(path):
    """
    Return a dict of what a forecast file holds (for ``ship-routing fields FILE``).

    Keys: ``path``, ``format`` ('GRIB2' or 'NetCDF'), ``reference_utc``
    (ISO string or None), ``valid_utc`` (ISO strings), ``grid``
    (``shape`` (nlat, nlon), ``lat`` and ``lon`` [first, last, step]
    degrees as stored), ``variables`` (name -> ``units``, ``long_name``,
    ``dims``, ``min``, ``max``, ``missing`` (count of NaN)).
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise ForecastError(f'{path}: no such file')
    kind = _kind(path)
    ds = _open(path, kind)
    try:
        lat_dim = _coord(ds, path, ('latitude', 'lat', 'y'))
        lon_dim = _coord(ds, path, ('longitude', 'lon', 'x'))
        lat = np.asarray(ds[lat_dim].values, dtype=float)
        lon = np.asarray(ds[lon_dim].values, dtype=float)

        def axis(a):
            step = float(a[1] - a[0]) if a.size > 1 else None
            return [float(a[0]), float(a[-1]), step]
        out = {'path': path, 'format': 'GRIB2' if kind == 'grib' else 'NetCDF',
               'reference_utc': None, 'valid_utc': [],
               'grid': {'shape': [int(lat.size), int(lon.size)], 'lat': axis(lat),
                        'lon': axis(lon)},
               'variables': {}}
        if kind == 'grib':
            if 'time' in ds.coords:
                out['reference_utc'] = _utc(ds['time'].values.ravel()[0]).isoformat()
            times = ds['valid_time'].values if 'valid_time' in ds.coords else []
        else:
            times = ds['time'].values if 'time' in ds.coords else []
        out['valid_utc'] = [_utc(v).isoformat() for v in np.atleast_1d(times).ravel()]
        for name in ds.data_vars:
            var = ds[name]
            lo, hi, nan = math.inf, -math.inf, 0
            lead = [d for d in var.dims if d not in (lat_dim, lon_dim)]
            for index in np.ndindex(*[var.sizes[d] for d in lead]):
                block = np.asarray(var.isel(dict(zip(lead, index))).values, dtype=float)
                finite = block[np.isfinite(block)]
                nan += int(block.size - finite.size)
                if finite.size:
                    lo, hi = min(lo, float(finite.min())), max(hi, float(finite.max()))
            out['variables'][str(name)] = {
                'units': var.attrs.get('units'), 'long_name': var.attrs.get('long_name'),
                'dims': [str(d) for d in var.dims],
                'min': None if lo == math.inf else lo, 'max': None if hi == -math.inf else hi,
                'missing': nan}
    except ForecastError:
        raise
    except Exception as exc:  # noqa: B902 -- a truncated file fails while loading
        raise ForecastError(f'{path}: cannot be described ({type(exc).__name__}: {exc})') \
            from exc
    finally:
        ds.close()
    return out

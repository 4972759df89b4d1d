# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Forecast files onto the planning chart: waves and currents, GRIB2 or NetCDF (SPEC §9).

The format is told by the file's content (:mod:`~ship_routing.files.forecast_format`:
a WMO bulletin header before ``GRIB`` is skipped, as eccodes skips it).

* **GRIB** through cfgrib/eccodes (xarray): waves from NOAA WAVEWATCH III
  (``swh`` = HTSGW, ``dirpw``, ``perpw``) and ECMWF (``swh``, ``mwd``,
  ``pp1d``, ``mwp``, ``mp2``); currents from ECMWF's ocean parameters
  (``sve``/``svn`` at the surface, ``uoe``/``von`` by depth).  A file that
  cfgrib cannot open as one dataset (a GFS file of many level types) is
  opened on the level type holding the wanted variables
  (``filter_by_keys``), or refused naming the level types and variables found.
* **NetCDF** through xarray/netCDF4: waves from Copernicus Marine
  (``VHM0``, ``VMDR``, ``VTPK``, ``VTM10``, ``VTM02``) and ERA5 (``swh``,
  ``mwd``, ``pp1d``, ``mwp``; ``valid_time`` or ``time``), or any variable
  by its CF ``standard_name``; currents from Copernicus Marine (``uo``,
  ``vo``) and HYCOM (``water_u``, ``water_v``), the shallowest depth.  CF
  ``scale_factor``, ``add_offset`` and ``_FillValue`` are honoured by
  xarray's decoding (a masked value is land); times are CF-decoded.

The common layouts of both (one regular latitude-longitude grid, one level
and member; CF-packed NetCDF) are read directly by eccodes and netCDF4
(:mod:`~ship_routing.files.direct_read`: the same names and values as
xarray gives, without importing xarray, cfgrib or pandas); every other file
through xarray as above, with the same results and refusals.

Wave directions are degrees true the waves come *from* (``mwd``,
``dirpw``, ``VMDR``: CF ``sea_surface_wave_from_direction``), unless the
variable's standard_name says *to* (``sea_surface_wave_to_direction``).
Currents flow *toward*.  The period taken is the peak period
(``pp1d``, ``perpw``, ``VTPK``), else the mean period from the −1
moment (``mwp``, ``VTM10``), else from the second (``VTM02``, ``mp2``).

An ensemble file (a ``number``, ``member`` or ``realization`` dimension
of several values) is read one member at a time (``member``); without one
it is refused.  Each reader opens the file lazily, crops it to the route's
box plus a margin (longitudes 0…360 or −180…180, a box across 180°
included) before loading anything, turns valid times into seconds after
a reference, turns directions into toward-vectors in chart axes (rotation
by the meridian convergence γ at each chart cell, SPEC §6), and resamples
onto a regular chart grid: bilinear in latitude/longitude on a regular
grid; linear on a triangulation of the points the file places
(:mod:`~ship_routing.files.forecast_points`) on any other (reduced
Gaussian, Lambert conformal, rotated pole, curvilinear); NaN where a
source corner is missing.  Problems with a file raise
:class:`ForecastError` naming the file, the variable and what was found.
"""

import dataclasses
import datetime
import math
import os

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.files import direct_read, forecast_format, forecast_points, grib_index
from ship_routing.geo.sailings import great_circle_points
from ship_routing.sea.fields import CurrentField, LandMask, WaveField
from ship_routing.validation import at_least

#: Candidate variable names (lower-case short names, then CF standard names), preferred first.
WAVE_HEIGHT = ('swh', 'htsgw')
WAVE_DIRECTION = ('mwd', 'dirpw')
WAVE_PERIOD = ('pp1d', 'perpw', 'mwp')
CURRENT_U = ('uo', 'water_u', 'u', 'eastward_sea_water_velocity')
CURRENT_V = ('vo', 'water_v', 'v', 'northward_sea_water_velocity')
#: The same roles in NetCDF files (Copernicus Marine, ERA5) and in CF standard names.
NETCDF_NAMES = {
    'hs': WAVE_HEIGHT + ('vhm0', 'sea_surface_wave_significant_height'),
    'dir': WAVE_DIRECTION + ('vmdr', 'sea_surface_wave_from_direction',
                             'sea_surface_wave_to_direction'),
    'tp': ('pp1d', 'perpw', 'vtpk',
           'sea_surface_wave_period_at_variance_spectral_density_maximum',
           'mwp', 'vtm10',
           'sea_surface_wave_mean_period_from_variance_spectral_density_inverse_frequency_moment',
           'vtm02', 'mp2',
           'sea_surface_wave_mean_period_from_variance_spectral_density_second_frequency_moment',
           'sea_surface_wave_mean_period'),
    'u': CURRENT_U, 'v': CURRENT_V}
#: GRIB short names (cfgrib): 'u'/'v' there are winds, never currents.
GRIB_NAMES = {'hs': WAVE_HEIGHT, 'dir': WAVE_DIRECTION, 'tp': WAVE_PERIOD + ('mp2',),
              'u': ('sve', 'uoe', 'ucurr'), 'v': ('svn', 'von', 'vcurr')}
#: Period names that are mean periods (a note says the peak period was not in the file).
MEAN_PERIODS = ('mwp', 'vtm10', 'vtm02', 'mp2')
#: Dimensions holding ensemble members.
MEMBER_DIMS = ('number', 'member', 'realization', 'ensemble_member', 'ensemble')
#: Dimensions holding depth (the shallowest is taken).
DEPTH_DIMS = ('depth', 'lev', 'level', 'z', 'deptht', 'elevation', 'depthbelowsea',
              'depthbelowsealayer', 'oceanmodellevel')
#: GRIB grid types (cfgrib's GRIB_gridType) in words, for refusals and ``fields``.
GRID_WORDS = {'regular_ll': 'regular latitude-longitude', 'regular_gg': 'regular Gaussian',
              'reduced_gg': 'reduced Gaussian', 'reduced_ll': 'reduced latitude-longitude',
              'lambert': 'Lambert conformal', 'rotated_ll': 'rotated pole latitude-longitude',
              'polar_stereographic': 'polar stereographic', 'mercator': 'Mercator',
              'curvilinear': 'curvilinear', 'sh': 'spherical harmonics',
              'space_view': 'space view', 'unstructured_grid': 'unstructured'}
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
#: The most points of a grid given point by point that are triangulated (in the box).
MAX_POINTS = 400_000
#: The longest reader message quoted in a refusal (cfgrib's can run to 2,000 characters).
QUOTE_CHARS = 300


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
    the file, or outside it); ``notes`` human-readable remarks; ``unfilled``
    the cells lacking data before a sea-over-land fill done while reading
    (None: none was).
    """

    field: object
    reference_utc: datetime.datetime
    source: str
    variables: dict
    box_lonlat: tuple
    missing: LandMask
    notes: tuple = ()
    unfilled: LandMask = None


# --------------------------------------------------------------------------
# opening and choosing variables


def _quote(exc):
    """Return an exception as one short line: its type and first line, cut to QUOTE_CHARS."""
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else ''
    if len(text) > QUOTE_CHARS:
        text = text[:QUOTE_CHARS - 3] + '...'
    return f'{type(exc).__name__}: {text}'


def file_kind(path):
    """Return 'grib' or 'netcdf' by a file's content; ForecastError names the file otherwise."""
    try:
        return forecast_format.file_kind(path)
    except forecast_format.FormatError as exc:
        raise ForecastError(str(exc)) from None


def _open(path, kind):
    """
    Open a file lazily with xarray, by its content, turning every failure into a ForecastError.

    ``kind`` the role the file is read for ('waves', 'currents' or
    'describe'): a GRIB file of several hypercubes is opened on the level
    type that holds the role's variables.
    """
    import xarray as xr
    path = os.fspath(path)
    fmt = file_kind(path)
    try:
        if fmt == 'netcdf':
            return xr.open_dataset(path, engine='netcdf4', mask_and_scale=True,
                                   decode_times=True, decode_timedelta=True)
        return _open_grib(path, kind)
    except ForecastError:
        raise
    except Exception as exc:  # noqa: B902 -- any reader failure is the file's fault
        what = 'GRIB2' if fmt == 'grib' else 'NetCDF'
        raise ForecastError(f'{path}: cannot be read as {what} ({_quote(exc)})') from exc


def _open_grib(path, kind, filter_by_keys=None):
    """Open a GRIB file with cfgrib (one hypercube: the role's level type when needed)."""
    import xarray as xr
    from cfgrib.dataset import DatasetBuildError
    kwargs = {'errors': 'raise'}
    if filter_by_keys:
        kwargs['filter_by_keys'] = filter_by_keys
    try:
        with grib_index.cached_index(path, filter_by_keys) as indexpath:
            return xr.open_dataset(path, engine='cfgrib', decode_timedelta=True,
                                   backend_kwargs=dict(kwargs, indexpath=indexpath))
    except DatasetBuildError as exc:
        merged = _control_and_perturbed(path, filter_by_keys)
        if merged is not None:
            return merged
        if filter_by_keys is not None:
            raise
        whole = exc
    inventory = forecast_format.grib_inventory(path)
    if len(inventory) < 2:
        raise whole
    wanted = [n for role in _roles(kind) for n in GRIB_NAMES[role]]
    keys = forecast_format.grib_filter(inventory, wanted)
    found = forecast_format.inventory_text(inventory)
    if keys is None:
        raise ForecastError(f'{path}: no {_ROLE_WORDS.get(kind, "forecast")} variable '
                            f'(looked for {", ".join(wanted)}) in a GRIB file of several '
                            f'level types: {found}')
    try:
        return _open_grib(path, kind, keys)
    except DatasetBuildError as exc:
        raise ForecastError(f'{path}: cannot be read as GRIB2 ({_quote(exc)}) even on '
                            f'typeOfLevel {keys["typeOfLevel"]}; the file holds {found}') \
            from None


def _control_and_perturbed(path, filter_by_keys):
    """
    Return an ECMWF ENS file's control (cf) and perturbed (pf) members as one dataset, or None.

    cfgrib opens each dataType apart; they are joined along ``number``
    lazily (dask, one chunk per member and step), so that only the member
    and box read are ever loaded.
    """
    import xarray as xr
    from cfgrib.dataset import DatasetBuildError
    if not {'cf', 'pf'} <= forecast_format.grib_data_types(path):
        return None
    parts = []
    try:
        for data_type in ('cf', 'pf'):
            keys = dict(filter_by_keys or {}, dataType=data_type)
            with grib_index.cached_index(path, keys) as indexpath:
                part = xr.open_dataset(path, engine='cfgrib', decode_timedelta=True,
                                       chunks={}, backend_kwargs={
                                           'indexpath': indexpath, 'errors': 'raise',
                                           'filter_by_keys': keys})
            if 'number' not in part.dims:
                part = part.expand_dims('number')
            parts.append(part)
        merged = xr.concat(parts, dim='number', coords='minimal', compat='override',
                           join='override', combine_attrs='override')
    except DatasetBuildError:
        for part in parts:
            part.close()
        return None
    merged = merged.chunk({d: 1 for d in ('number', 'step') if d in merged.dims})
    merged.set_close(lambda: [part.close() for part in parts])
    return merged


_ROLE_WORDS = {'waves': 'wave', 'currents': 'current'}


def _roles(kind):
    return {'waves': ('hs', 'dir', 'tp'), 'currents': ('u', 'v')}.get(
        kind, ('hs', 'dir', 'tp', 'u', 'v'))


def _is_grib(ds):
    """Return whether a dataset was opened from GRIB (cfgrib's global attributes)."""
    return 'GRIB_edition' in ds.attrs


def _names(ds, role):
    """Return the candidate names of a role for a dataset's format."""
    return (GRIB_NAMES if _is_grib(ds) else NETCDF_NAMES)[role]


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


#: CF's marks of latitude and longitude coordinates.
_AXES = {'latitude': ('degrees_north', 'degree_north', 'degree_n', 'degrees_n'),
         'longitude': ('degrees_east', 'degree_east', 'degree_e', 'degrees_e')}


def _coord(ds, path, names, var=None):
    """
    Return the name of a latitude or longitude coordinate (``names[0]`` says which).

    First a coordinate of ``names``; then any coordinate or variable that
    CF marks as one (standard_name, or units degrees_north/east); then a
    dimension of ``names``.
    """
    axis = 'latitude' if names[0].startswith('lat') else 'longitude'
    for name in names:
        if name in ds.coords:
            return name
    for name in list(ds.coords) + list(ds.data_vars):
        attrs = ds[name].attrs
        if (str(attrs.get('standard_name', '')).lower() == axis
                or str(attrs.get('units', '')).lower() in _AXES[axis]):
            return name
    for name in names:
        if name in ds.dims:
            return name
    grid = ''
    if var is not None:
        grid = _grid_words(ds, var)
        grid = f'; the variable {var!r} is on a {grid} grid' if grid else ''
    raise ForecastError(f'{path}: no {names[0]} coordinate (looked for {", ".join(names)}); '
                        f'found {", ".join(sorted(str(c) for c in ds.coords))}{grid}')


def _grid_type(ds, var):
    """Return a variable's grid type: GRIB_gridType, a CF grid_mapping_name, or None."""
    attrs = ds[var].attrs
    if attrs.get('GRIB_gridType'):
        return str(attrs['GRIB_gridType'])
    mapping = attrs.get('grid_mapping')
    if mapping and mapping in ds.variables:
        return str(ds[mapping].attrs.get('grid_mapping_name', mapping))
    return None


def _grid_words(ds, var):
    kind = _grid_type(ds, var)
    if kind is None:
        return ''
    words = GRID_WORDS.get(kind)
    return f'{words} ({kind})' if words else kind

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
    except direct_read.Unsupported:
        raise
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
    return _chart_axes(chart, (lats[0], lats[-1]), (lons[0], lons[-1]),
                       float(np.min(np.diff(lats))), float(np.min(np.diff(lons))))


def _chart_axes(chart, lat_range, lon_range, dlat, dlon):
    """Return chart axes covering the image of a lat/lon box at a source spacing (degrees)."""
    s = np.linspace(0.0, 1.0, 129)
    (la0, la1), (lo0, lo1) = lat_range, lon_range
    bl = np.concatenate([lo0 + (lo1 - lo0) * s, np.full(s.size, lo1),
                         lo0 + (lo1 - lo0) * s, np.full(s.size, lo0)])
    bb = np.concatenate([np.full(s.size, la0), la0 + (la1 - la0) * s,
                         np.full(s.size, la1), la0 + (la1 - la0) * s])
    x, y = chart.to_chart(np.clip(bb, -89.9, 89.9), bl)
    # The grid covers the block's image; its cells outside the block have no data.
    x0, x1, y0, y1 = float(x.min()), float(x.max()), float(y.min()), float(y.max())
    mid = math.radians(0.5 * (la0 + la1))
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
        empty = np.flatnonzero(np.isnan(values).all(axis=tuple(range(1, values.ndim))))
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
    out = np.array(values, dtype=float)
    last, nearest = None, None
    for slab in out:
        nan = np.isnan(slab)
        if not nan.any():
            continue
        if nan.all():
            slab[:] = empty
            continue
        if last is None or not np.array_equal(nan, last):
            last, nearest = nan, _nearest_cells(nan)    # the slabs that share a mask share it
        slab[:] = np.take(slab, nearest)
    return out


def _nearest_cells(gap):
    """
    Return how :func:`_fill_nearest` fills a slab whose NaN cells are ``gap`` (ny, nx).

    None (no gap), 'all' (every cell), or the flat index (ny, nx) of each
    cell's nearest cell outside the gap.
    """
    if not gap.any():
        return None
    if gap.all():
        return 'all'
    from scipy import ndimage
    rows, cols = ndimage.distance_transform_edt(gap, return_distances=False,
                                                return_indices=True)
    return rows * gap.shape[1] + cols


def _filled(slab, nearest, empty):
    """Return a slab's cells taken as :func:`_nearest_cells` says (``empty`` for 'all')."""
    if nearest is None:
        return slab
    if isinstance(nearest, str):
        return np.full_like(slab, empty)
    return np.take(slab, nearest)


def _bilinear(values, stencil, inside, corners=None):
    """
    Bilinear values (nt, ny, nx) on the chart cells; NaN outside or at a missing corner.

    ``corners`` = :func:`_packed_corners` of the stencil, when several values
    share it.  Each cell's value is its 4 corners' value × weight added in
    :func:`_corners`' order (the same weights) to 0.0, a corner of zero weight
    adding 0.0 (even when it is missing), in one compiled pass
    (:func:`_bilinear_kernel`).
    """
    values = np.asarray(values)
    if corners is None:
        corners = _packed_corners(stencil, inside)
    flat = np.ascontiguousarray(values, dtype=np.float64).reshape(values.shape[0], -1)
    if not flat.flags.writeable:
        flat = flat.copy()                      # one array type for the compiled pass
    out = np.empty((values.shape[0], corners[0].size))
    _bilinear_kernel(flat, values.shape[-1], *corners, out)
    return out.reshape(values.shape[:1] + np.shape(inside))


def _packed_corners(stencil, inside):
    """Return a stencil and ``inside`` as flat contiguous arrays for :func:`_bilinear_kernel`."""
    iy, ix, fy, fx = stencil
    return (np.ascontiguousarray(iy, dtype=np.int64).reshape(-1),
            np.ascontiguousarray(ix, dtype=np.int64).reshape(-1),
            np.ascontiguousarray(fy, dtype=np.float64).reshape(-1),
            np.ascontiguousarray(fx, dtype=np.float64).reshape(-1),
            np.ascontiguousarray(inside, dtype=np.bool_).reshape(-1))


@numba.njit(cache=True)
def _bilinear_kernel(flat, ncols, iy, ix, fy, fx, inside, out):
    """
    Write ``out`` (nt, M): each cell the sum over its corners of value × weight, in order.

    The corners (iy, ix), (iy, ix + 1), (iy + 1, ix), (iy + 1, ix + 1) of
    ``flat`` (nt, rows × ``ncols``) with :func:`_corners`' weights, from 0.0;
    a corner of zero weight adds 0.0; NaN where not ``inside``.
    """
    for t in range(flat.shape[0]):
        for m in range(iy.size):
            if not inside[m]:
                out[t, m] = np.nan
                continue
            gy, gx = 1.0 - fy[m], 1.0 - fx[m]
            at = iy[m] * ncols + ix[m]
            total = 0.0
            for c in range(4):
                if c == 0:
                    w, k = gy * gx, at
                elif c == 1:
                    w, k = gy * fx[m], at + 1
                elif c == 2:
                    w, k = fy[m] * gx, at + ncols
                else:
                    w, k = fy[m] * fx[m], at + ncols + 1
                term = flat[t, k] * w
                if w == 0.0:
                    term = 0.0
                total = total + term
            out[t, m] = total


def _corners(stencil):
    """Return the 4 bilinear corners of a stencil: ((rows, columns), weight, weight == 0)."""
    iy, ix, fy, fx = stencil
    out = []
    for dy, dx, w in ((0, 0, (1.0 - fy) * (1.0 - fx)), (0, 1, (1.0 - fy) * fx),
                      (1, 0, fy * (1.0 - fx)), (1, 1, fy * fx)):
        out.append(((iy + dy, ix + dx), w, w == 0.0))
    return out


# --------------------------------------------------------------------------
# grids: regular latitude-longitude, or points placed one by one


class _Regular:
    """A regular latitude-longitude grid: 1-D latitude and longitude on their own dimensions."""

    kind = 'regular_ll'

    def __init__(self, path, lat_dim, lon_dim, lat, lon, box):
        self.lat_dim, self.lon_dim = lat_dim, lon_dim
        self.rows, self.cols, self.lons, self.lats = _crop_indices(path, lat, lon, box)
        self.dims = (lat_dim, lon_dim)
        self.box_lonlat = (self.lons[0], self.lons[-1], self.lats[0], self.lats[-1])

    def load(self, var, path, name, extra):
        """Load a variable's cropped block as float64 (time, lat, lon)."""
        return _load(var, path, name, self.lat_dim, self.lon_dim, self.rows, self.cols, extra)

    def onto(self, chart):
        """Return (x, y, lat, lon of the nodes, resample) for the chart."""
        x, y = _chart_grid(chart, self.lats, self.lons)
        glat, glon, inside, stencil = _stencil(chart, x, y, self.lats, self.lons)
        # Flat source indices and weights, computed once for every slab resampled.
        corners = _packed_corners(stencil, inside)
        return x, y, glat, glon, lambda values: _bilinear(values, stencil, inside, corners)


class _Points:
    """A grid whose latitude and longitude the file gives per point: (y, x) or (values,)."""

    def __init__(self, path, kind, lat, lon, box):
        self.kind = kind
        self.dims = tuple(lat.dims)
        lat_v = np.asarray(lat.values, dtype=float)
        lon_v = np.asarray(lon.values, dtype=float)
        try:
            self.spacing = forecast_points.spacing_deg(lat_v, lon_v)
        except ValueError as exc:
            raise ForecastError(f'{path}: the {kind} grid: {exc}') from None
        mask, unwrapped = forecast_points.in_box(lat_v, lon_v, box, 2.0 * self.spacing)
        if mask.sum() < 3:
            lon_min, lon_max, lat_min, lat_max = box
            raise ForecastError(
                f'{path}: no overlap with the route box lon [{lon_min:.3f}, {lon_max:.3f}], '
                f'lat [{lat_min:.3f}, {lat_max:.3f}]: the file covers lon '
                f'[{float(np.nanmin(lon_v)):.3f}, {float(np.nanmax(lon_v)):.3f}], '
                f'lat [{float(np.nanmin(lat_v)):.3f}, {float(np.nanmax(lat_v)):.3f}]')
        n = int(mask.sum())
        self.stride = 1
        if lat_v.ndim == 2:
            rows = np.flatnonzero(mask.any(axis=1))
            cols = np.flatnonzero(mask.any(axis=0))
            # A grid finer than the chart can hold: every stride-th row and column.
            self.stride = max(1, math.ceil(math.sqrt(n / MAX_POINTS)))
            self.spacing *= self.stride
            r = slice(rows[0], rows[-1] + 1, self.stride)
            c = slice(cols[0], cols[-1] + 1, self.stride)
            self.select = {self.dims[0]: r, self.dims[1]: c}
            self.take = mask[r, c].ravel()
            self.lat, self.lon = lat_v[r, c].ravel()[self.take], unwrapped[r, c].ravel()[self.take]
        else:
            if n > MAX_POINTS:
                raise ForecastError(f'{path}: the {kind} grid has {n} points in the route box, '
                                    f'more than {MAX_POINTS}: crop or thin the file first')
            index = np.flatnonzero(mask)
            self.select = {self.dims[0]: index}
            self.take = np.ones(index.size, dtype=bool)
            self.lat, self.lon = lat_v[index], unwrapped[index]
        lon_min, lon_max, lat_min, lat_max = box
        self.box_lonlat = (max(lon_min, float(self.lon.min())),
                           min(lon_max, float(self.lon.max())),
                           max(lat_min, float(self.lat.min())),
                           min(lat_max, float(self.lat.max())))

    def load(self, var, path, name, extra):
        """Load a variable's points in the box as float64 (time, points)."""
        sel = dict(self.select)
        sel.update(extra)
        try:
            block = var.isel(sel)
            lead = [d for d in block.dims if d not in self.dims]
            block = block.transpose(*lead, *self.dims)
            values = np.asarray(block.values, dtype=float)
        except direct_read.Unsupported:
            raise
        except Exception as exc:  # noqa: B902 -- a truncated file fails here
            raise ForecastError(f'{path}: variable {name!r} cannot be loaded '
                                f'({_quote(exc)})') from exc
        values = values.reshape((-1, self.take.size))
        return values[:, self.take]

    def onto(self, chart):
        """Return (x, y, lat, lon of the nodes, resample) for the chart."""
        lon0, lon1, lat0, lat1 = self.box_lonlat
        mid = math.cos(math.radians(0.5 * (lat0 + lat1)))
        x, y = _chart_axes(chart, (lat0, lat1), (lon0, lon1), self.spacing,
                           self.spacing / max(mid, 0.1))
        tri = forecast_points.Triangulation(chart, self.lat, self.lon, x, y, self.spacing)
        gx, gy = np.meshgrid(x, y)
        glat, glon = chart.to_geographic(gx, gy)
        return x, y, glat, glon, tri.apply


def _grid(ds, path, name, box, lat_names, lon_names):
    """Return the grid of variable ``name``: a :class:`_Regular` or a :class:`_Points`."""
    kind = _grid_type(ds, name)
    if kind in ('sh', 'space_view'):
        raise ForecastError(f'{path}: variable {name!r} is on a {_grid_words(ds, name)} grid, '
                            'which gives no latitude and longitude per point: not supported')
    lat_name = _coord(ds, path, lat_names, name)
    lon_name = _coord(ds, path, lon_names, name)
    lat, lon = ds[lat_name], ds[lon_name]
    if lat.ndim == 1 and lon.ndim == 1 and lat.dims != lon.dims:
        if kind not in (None, 'regular_ll', 'regular_gg', 'latitude_longitude'):
            raise ForecastError(f'{path}: variable {name!r} is on a {_grid_words(ds, name)} '
                                f'grid but {lat_name!r} and {lon_name!r} are axes: the '
                                'latitude and longitude of each point are not given')
        return _Regular(path, lat.dims[0], lon.dims[0], np.asarray(lat.values, dtype=float),
                        np.asarray(lon.values, dtype=float), box)
    if lat.dims == lon.dims and lat.ndim in (1, 2) and all(d in ds[name].dims
                                                           for d in lat.dims):
        return _Points(path, kind or 'curvilinear', lat, lon, box)
    raise ForecastError(f'{path}: variable {name!r}: latitude {lat_name!r} {tuple(lat.dims)} '
                        f'and longitude {lon_name!r} {tuple(lon.dims)} make no grid of '
                        f'its dimensions {tuple(ds[name].dims)}')


# --------------------------------------------------------------------------
# members, depth, times: the dimensions that are not the grid's


def _member_dim(ds, name):
    """Return the name of a variable's ensemble-member dimension, or None."""
    for dim in ds[name].dims:
        if str(dim).lower() in MEMBER_DIMS:
            return dim
    return None


def _member_values(ds, dim):
    """Return the member labels along ``dim`` (the coordinate's values, else 0, 1, …)."""
    if dim in ds.coords:
        return [v.item() if hasattr(v, 'item') else v for v in np.asarray(ds[dim].values)]
    return list(range(ds.sizes[dim]))


def _choose_member(ds, path, name, member):
    """Return ({dim: index} selecting ``member``, note) for a variable."""
    dim = _member_dim(ds, name)
    if dim is None:
        if member is None:
            return {}, None
        scalar = next((c for c in ds.coords if str(c).lower() in MEMBER_DIMS
                       and ds[c].ndim == 0), None)
        if scalar is not None and ds[scalar].values.item() == member:
            return {}, None
        raise ForecastError(f'{path}: variable {name!r} holds no ensemble members '
                            f'({", ".join(MEMBER_DIMS)}); member {member!r} cannot be chosen')
    values = _member_values(ds, dim)
    if member is None:
        if len(values) == 1:
            return {dim: 0}, None
        raise ForecastError(f'{path}: variable {name!r} holds {len(values)} ensemble members '
                            f'({dim} = {values[0]} to {values[-1]}): choose one (member: N) '
                            f'or give the file to ship-routing ensemble --member')
    matches = [k for k, v in enumerate(values) if v == member]
    if not matches:
        raise ForecastError(f'{path}: variable {name!r} has no ensemble member {member!r} '
                            f'({dim} = {values[0]} to {values[-1]})')
    return {dim: matches[0]}, f'member: {dim} = {member}'


def members(path, role='waves'):
    """
    Return the ensemble members a file holds for ``role``: their labels, or () for none.

    The labels are the member coordinate's values (ECMWF's ``number``:
    0 the control, 1… the perturbed), else 0, 1, … along the dimension;
    a file of one member gives ().
    """
    path = os.fspath(path)
    ds = _open(path, role)
    try:
        names = [_find(ds, path, r, _names(ds, r), _ANY_UNITS)[0] for r in _roles(role)]
        names = [n for n in names if n is not None]
        if not names:
            return ()
        dim = _member_dim(ds, names[0])
        values = () if dim is None else tuple(_member_values(ds, dim))
        return values if len(values) > 1 else ()
    finally:
        ds.close()


class _AnyUnits(dict):
    """A units table that accepts every unit (for looking variables up by name)."""

    def get(self, key, default=None):
        return 1.0


_ANY_UNITS = _AnyUnits()


def _depth(ds, dim):
    """Return (index of the shallowest value, note) along a depth dimension."""
    depth = np.abs(np.asarray(ds[dim].values, dtype=float))
    k = int(np.argmin(depth))
    note = (f'depth: {dim} = {float(ds[dim].values[k]):.6g} '
            f'{ds[dim].attrs.get("units", "")} (the shallowest)').rstrip()
    return k, note


def _extra_dims(ds, path, name, grid_dims, time_dims, member, depth_ok):
    """
    Return ({dim: index}, notes) fixing every dimension of a variable but grid and time.

    Members by :func:`_choose_member`; a depth (``depth_ok``) at its
    shallowest; any other dimension of one value at it; a dimension of
    several values that is none of these is refused.
    """
    extra, notes = _choose_member(ds, path, name, member)
    notes = [] if notes is None else [notes]
    for dim in ds[name].dims:
        if dim in grid_dims or dim in time_dims or dim in extra:
            continue
        if depth_ok and dim in ds.coords and str(dim).lower() in DEPTH_DIMS:
            extra[dim], note = _depth(ds, dim)
            notes.append(note)
        elif ds.sizes[dim] == 1:
            extra[dim] = 0
        else:
            values = np.atleast_1d(ds[dim].values) if dim in ds.coords \
                else np.arange(ds.sizes[dim])
            raise ForecastError(f'{path}: variable {name!r} has a dimension {dim!r} of '
                                f'{values.size} values ({values[0]} to {values[-1]}) that is '
                                'neither time, depth nor ensemble member')
    return extra, notes


def _times(ds, path, name):
    """
    Return (time dimensions, valid times (datetime64) or None, file reference or None, extra).

    GRIB (cfgrib): ``time`` is the reference, ``step`` the lead, ``valid_time``
    their sum.  NetCDF: ``valid_time`` (ERA5) or ``time`` is the valid time;
    a scalar ``forecast_reference_time`` (or ``time`` beside
    ``valid_time``) the reference.
    """
    dims = ds[name].dims
    extra = {}
    if 'step' in dims or ('step' in ds.coords and 'valid_time' not in dims):
        if 'time' in dims:
            if ds.sizes['time'] != 1:
                raise ForecastError(f'{path}: variable {name!r} holds '
                                    f'{ds.sizes["time"]} reference times; expected one')
            extra['time'] = 0
        reference = _utc(ds['time'].values.ravel()[0]) if 'time' in ds.coords else None
        if 'valid_time' in ds.coords:
            valid = np.atleast_1d(ds['valid_time'].values).ravel()
        elif reference is not None and 'step' in ds.coords:
            valid = (np.datetime64(reference.replace(tzinfo=None), 'ns')
                     + np.atleast_1d(ds['step'].values).ravel())
        else:
            raise ForecastError(f'{path}: no valid_time or time + step coordinates')
        return ('step',), valid, reference, extra
    for dim in ('valid_time', 'time'):
        if dim in dims:
            valid = np.asarray(ds[dim].values).ravel()
            if not np.issubdtype(valid.dtype, np.datetime64):
                raise ForecastError(f'{path}: {dim} coordinate is not CF-decodable '
                                    f'(units {ds[dim].attrs.get("units")!r})')
            reference = None
            for ref in ('forecast_reference_time', 'time'):
                if ref != dim and ref in ds.coords and ds[ref].size == 1 \
                        and np.issubdtype(ds[ref].dtype, np.datetime64):
                    reference = _utc(ds[ref].values.ravel()[0])
                    break
            return (dim,), valid, reference, extra
    for dim in ('valid_time', 'time'):
        if dim in ds.coords and ds[dim].size == 1 and np.issubdtype(ds[dim].dtype,
                                                                    np.datetime64):
            return (), np.atleast_1d(ds[dim].values).ravel(), None, extra
    return (), None, None, extra


# --------------------------------------------------------------------------
# reading a file: the variables of a role on one grid, loaded for the box


def _read(path, kind, box, member, lat_names, lon_names):
    """
    Return the raw parts of a file for ``kind`` ('waves' or 'currents').

    A dict: ``names`` role -> variable (or None), ``values`` role -> array
    (time, ...) in SI, ``grid``, ``valid``, ``reference``, ``notes``,
    ``dir_to`` (the direction is toward), ``grib``.

    A file of a common layout is read directly (:mod:`~ship_routing.files.direct_read`,
    the same names and values as xarray gives, without importing it);
    any other, or one whose variables prove otherwise when loaded, through xarray.
    """
    ds = direct_read.open_direct(path) if member is None else None
    if ds is not None:
        try:
            return _read_dataset(ds, path, kind, box, member, lat_names, lon_names)
        except ForecastError:
            raise
        except Exception:  # noqa: B902 -- direct_read.Unsupported, or anything unforeseen
            pass
    return _read_dataset(_open(path, kind), path, kind, box, member, lat_names, lon_names)


def _read_dataset(ds, path, kind, box, member, lat_names, lon_names):
    """:func:`_read` of an opened dataset (xarray's or :mod:`direct_read`'s); closes it."""
    try:
        grib = _is_grib(ds)
        if kind == 'waves':
            wanted = (('hs', 'significant wave height', METRES, True),
                      ('dir', 'wave direction', DEGREES, True),
                      ('tp', 'wave period', SECONDS, False))
        else:
            wanted = (('u', 'eastward current', SPEEDS, True),
                      ('v', 'northward current', SPEEDS, True))
        names, factors = {}, {}
        for role, words, table, required in wanted:
            find = _require if required else _find
            names[role], factors[role] = find(ds, path, words, _names(ds, role), table)
        first = names[wanted[0][0]]
        grid = _grid(ds, path, first, box, lat_names, lon_names)
        time_dims, valid, reference, extra = _times(ds, path, first)
        stepped = time_dims == ('step',)
        more, notes = _extra_dims(ds, path, first, grid.dims, time_dims, member,
                                  depth_ok=kind == 'currents')
        extra.update(more)
        if kind == 'currents' and isinstance(grid, _Points):
            _earth_relative(ds, path, names['u'], grid)
        values = {}
        for role, name in names.items():
            if name is not None:
                values[role] = grid.load(ds[name], path, name, extra) * factors[role]
        dir_to = False
        if kind == 'waves':
            standard = str(ds[names['dir']].attrs.get('standard_name', '')).lower()
            dir_to = standard.endswith('_to_direction')
            if dir_to:
                notes.append(f'direction: {names["dir"]} is the direction the waves go '
                             f'toward (standard_name {standard})')
        if isinstance(grid, _Points):
            thinned = f', one row and column in {grid.stride}' if grid.stride > 1 else ''
            notes.append(f'grid: {_grid_words(ds, first) or grid.kind}, {grid.lat.size} '
                         f'points in the box{thinned}, linear on their triangulation')
    finally:
        ds.close()
    return {'names': names, 'values': values, 'grid': grid, 'valid': valid,
            'reference': reference, 'notes': notes, 'dir_to': dir_to, 'grib': grib,
            'stepped': stepped}


def _earth_relative(ds, path, name, grid):
    """Refuse current components on a non-regular grid unless they are eastward/northward."""
    attrs = ds[name].attrs
    if 'GRIB_uvRelativeToGrid' in attrs:
        if int(attrs['GRIB_uvRelativeToGrid']) == 0:
            return
        raise ForecastError(f'{path}: variable {name!r} on the {grid.kind} grid is relative to '
                            'the grid (uvRelativeToGrid = 1): only eastward/northward '
                            'components are supported')
    standard = str(attrs.get('standard_name', '')).lower()
    if standard.startswith('eastward_') or str(name).lower() in ('uo', 'water_u'):
        return
    raise ForecastError(f'{path}: variable {name!r} on the {grid.kind} grid does not say that '
                        'it is eastward (standard_name eastward_sea_water_velocity): '
                        'grid-relative components are not supported')


def _clock(path, raw, name, reference_utc):
    """
    Return (t seconds, reference_utc, order) of the raw valid times.

    Times given as reference + step need the reference (the file's, or
    ``reference_utc``); valid times alone default to the first.
    """
    valid = raw['valid']
    if valid is None:
        if reference_utc is None:
            raise ForecastError(f'{path}: variable {name!r} has no time; give reference_utc')
        return np.array([0.0]), _utc(reference_utc), np.array([0])
    if reference_utc is None:
        reference_utc = raw['reference']
        if reference_utc is None:
            if raw['stepped']:
                raise ForecastError(f'{path}: no forecast reference time; give reference_utc')
            reference_utc = valid[0]
    reference_utc = _utc(reference_utc)
    t = _seconds_after(valid, reference_utc)
    return t, reference_utc, np.argsort(t)


# --------------------------------------------------------------------------
# waves


def read_waves(path, chart, box_lonlat=None, route=None, margin_deg=5.0, reference_utc=None,
               member=None, sea_over_land_cells=0):
    """
    Read a wave forecast (GRIB or NetCDF) onto the chart (SPEC §9): a :class:`Forecast`.

    Give ``box_lonlat`` = (lon_min, lon_max, lat_min, lat_max) or ``route``
    = (start_lat, start_lon, goal_lat, goal_lon) degrees; the file is
    cropped to it plus ``margin_deg``.  ``t`` = valid times in seconds
    after ``reference_utc`` (default: the forecast's reference time, GRIB's
    ``time`` or NetCDF's ``forecast_reference_time``; without one, a NetCDF
    file's first valid time).  ``member`` chooses one member of an ensemble
    file (refused without it).  Height in metres (NaN where missing), the
    unit vector the waves travel toward in chart axes (rotated by the
    meridian convergence), and the period where present (peak before mean).

    ``sea_over_land_cells`` > 0: the forecast as
    :func:`ship_routing.files.scenario.fill_forecast` returns it, the fill
    done on the arrays before the one field is built (half the memory and
    one spline fit instead of two); ``unfilled`` then holds the cells
    without data before the fill.
    """
    box = _box(box_lonlat, route, margin_deg)
    path = os.fspath(path)
    raw = _read(path, 'waves', box, member, ('latitude', 'lat'), ('longitude', 'lon'))
    names, values, notes = raw['names'], raw['values'], raw['notes']
    hs_name, dir_name, tp_name = names['hs'], names['dir'], names['tp']
    hs, from_deg, tp = values['hs'], values['dir'], values.get('tp')
    valid = raw['valid']
    t, reference_utc, order = _clock(path, raw, hs_name, reference_utc)
    if hs.shape[0] != t.size:
        raise ForecastError(f'{path}: variable {hs_name!r} has {hs.shape[0]} steps, '
                            f'valid_time {t.size}')
    if np.any(order != np.arange(t.size)):
        t, hs, from_deg = t[order], hs[order], from_deg[order]
        tp = None if tp is None else tp[order]
    if np.any(np.diff(t) <= 0.0):
        raise ForecastError(f'{path}: repeated valid times in {hs_name!r}')
    if valid is not None:
        _no_empty_slab(path, valid[order], ((hs_name, hs), (dir_name, from_deg),
                                            (tp_name, tp)))
    x, y, glat, glon, resample = raw['grid'].onto(chart)
    gamma = chart.convergence_rad(np.clip(glat, -89.999, 89.999), glon)
    cos_g, sin_g = np.cos(gamma), np.sin(gamma)
    del glat, glon, gamma
    shape = (t.size, y.size, x.size)
    hs_c, dx, dy = np.empty(shape), np.empty(shape), np.empty(shape)
    tp_c = None if tp is None else np.empty(shape)
    missing = np.empty(shape, dtype=bool)
    last_gap = None
    # One valid time at a time: the chart's temporaries are one slab, not the forecast.
    for k in range(t.size):
        # The direction the waves travel toward, as (east, north) components: no wrap at 0/360.
        toward = np.radians(from_deg[k:k + 1] if raw['dir_to'] else from_deg[k:k + 1] + 180.0)
        e_c, n_c = resample(np.sin(toward)), resample(np.cos(toward))
        dx_k, dy_k = e_c * cos_g - n_c * sin_g, e_c * sin_g + n_c * cos_g
        hs_k = resample(hs[k:k + 1])
        norm = np.hypot(dx_k, dy_k)
        gap = ~np.isfinite(hs_k) | ~np.isfinite(norm) | (norm < 1e-9)
        if tp is not None:
            tp_k = resample(tp[k:k + 1])
            gap |= ~np.isfinite(tp_k)
        # One nearest-cell transform serves tp, dx and dy: they are NaN exactly at the gap,
        # and the previous slab's when the gap is the same (a land mask fixed in time).
        if last_gap is None or not np.array_equal(gap[0], last_gap):
            nearest, last_gap = _nearest_cells(gap[0]), gap[0]
        if tp is not None:
            tp_c[k] = _filled(np.maximum(tp_k, 0.0)[0], nearest, 0.0)
        hs_c[k] = np.where(gap, np.nan, np.maximum(hs_k, 0.0))[0]
        safe = np.where(gap, 1.0, norm)
        dx[k] = _filled((dx_k / safe)[0], nearest, 1.0)
        dy[k] = _filled((dy_k / safe)[0], nearest, 0.0)
        missing[k] = gap[0]
    if tp is not None:
        if tp_name.lower() in MEAN_PERIODS or 'mean_period' in tp_name.lower():
            notes.append(f'period: mean wave period {tp_name} (no peak period in the file)')
    else:
        notes.append('no wave period in the file')
    now = missing.any(axis=0)
    del missing
    unfilled = None
    if sea_over_land_cells and now.any():
        from ship_routing.sea import fields, sea_over_land
        # The unit vectors the field would hold, filled as fill_waves fills its arrays.
        dx, dy = (a if a.flags.writeable else np.array(a)
                  for a in fields._unit_directions(dx, dy, hs_c))
        inside = box_cells(chart, x, y, raw['grid'].box_lonlat)
        sea_over_land.fill_wave_arrays(hs_c, dx, dy, tp_c, sea_over_land_cells, inside)
        unfilled = LandMask(x, y, now)
        now = np.isnan(hs_c).any(axis=0)
        notes.append(sea_over_land_note(unfilled.land, now, sea_over_land_cells))
    for done in (hs_c, dx, dy, tp_c):
        if done is not None:
            done.setflags(write=False)          # handed to the field uncopied
    field = WaveField(x, y, hs_c, dx, dy, tp=tp_c, t=t)
    variables = {'hs': hs_name, 'dir': dir_name}
    if tp_name is not None:
        variables['tp'] = tp_name
    return Forecast(field, reference_utc, path, variables, raw['grid'].box_lonlat,
                    LandMask(x, y, now), tuple(notes), unfilled)


def box_cells(chart, x, y, box_lonlat):
    """Return the chart cells (ny, nx) inside a lon/lat box (longitudes cyclic from lon_min)."""
    gx, gy = np.meshgrid(x, y)
    lat, lon = chart.to_geographic(gx, gy)
    lon0, lon1, lat0, lat1 = box_lonlat
    lon = lon0 + np.mod(lon - lon0, 360.0)
    return (lat >= lat0) & (lat <= lat1) & (lon >= lon0) & (lon <= lon1)


def sea_over_land_note(before, still, cells):
    """Return the note of a sea-over-land fill: cells without data ``before`` and ``still``."""
    return ('sea over land: %d of %d cells without data filled from the sea within %d '
            'cells' % (int(before.sum() - still.sum()), int(before.sum()), cells))


# --------------------------------------------------------------------------
# currents


def read_currents(path, chart, box_lonlat=None, route=None, margin_deg=5.0,
                  reference_utc=None, member=None):
    """
    Read a current forecast (NetCDF or GRIB) onto the chart (SPEC §9): a :class:`Forecast`.

    As :func:`read_waves`; the shallowest depth layer is taken; u, v (m/s)
    toward east and north are rotated into chart axes.  ``reference_utc``
    defaults to the file's reference time, else its first valid time.
    CurrentField values must be finite: cells without data (masked = land,
    or outside the file) hold the nearest cell's current and are marked in
    ``Forecast.missing``.
    """
    box = _box(box_lonlat, route, margin_deg)
    path = os.fspath(path)
    raw = _read(path, 'currents', box, member, ('latitude', 'lat', 'y'),
                ('longitude', 'lon', 'x'))
    u_name, v_name = raw['names']['u'], raw['names']['v']
    u, v = raw['values']['u'], raw['values']['v']
    t, reference_utc, order = _clock(path, raw, u_name, reference_utc)
    if u.shape[0] != t.size:
        raise ForecastError(f'{path}: variable {u_name!r} has {u.shape[0]} steps, '
                            f'valid times {t.size}')
    t, u, v = t[order], u[order], v[order]
    if np.any(np.diff(t) <= 0.0):
        raise ForecastError(f'{path}: repeated valid times in {u_name!r}')
    if raw['valid'] is not None:
        _no_empty_slab(path, raw['valid'][order], ((u_name, u), (v_name, v)))
    x, y, glat, glon, resample = raw['grid'].onto(chart)
    u_c = resample(u)
    v_c = resample(v)
    gamma = chart.convergence_rad(np.clip(glat, -89.999, 89.999), glon)
    cos_g, sin_g = np.cos(gamma), np.sin(gamma)
    ux, uy = u_c * cos_g - v_c * sin_g, u_c * sin_g + v_c * cos_g
    missing = ~(np.isfinite(ux) & np.isfinite(uy))
    field = CurrentField(x, y, _fill_nearest(np.where(missing, np.nan, ux), 0.0),
                         _fill_nearest(np.where(missing, np.nan, uy), 0.0), t=t)
    return Forecast(field, reference_utc, path, {'u': u_name, 'v': v_name},
                    raw['grid'].box_lonlat, LandMask(x, y, missing.any(axis=0)),
                    tuple(raw['notes']))


# --------------------------------------------------------------------------
# what a file holds


def _open_all(path, kind):
    """Return the datasets of a file: one, or a GRIB file's hypercubes (cfgrib.open_datasets)."""
    if kind == 'netcdf':
        return [_open(path, 'describe')]
    from cfgrib.dataset import DatasetBuildError
    try:
        try:
            return [_open_grib(path, None, {})]
        except DatasetBuildError:
            pass
        out = []
        for level, names in sorted(forecast_format.grib_inventory(path).items()):
            try:
                out.append(_open_grib(path, None, {'typeOfLevel': level}))
            except DatasetBuildError:
                out.extend(_open_grib(path, None, {'typeOfLevel': level, 'shortName': name})
                           for name in sorted(names))
        return out
    except Exception as exc:  # noqa: B902 -- any reader failure is the file's fault
        raise ForecastError(f'{path}: cannot be read as GRIB2 ({_quote(exc)})') from exc


def _describe_grid(ds, path, name):
    """Return (grid dict, spatial dims) of a variable for :func:`describe`."""
    lat_name = _coord(ds, path, ('latitude', 'lat', 'y'), name)
    lon_name = _coord(ds, path, ('longitude', 'lon', 'x'), name)
    lat, lon = ds[lat_name], ds[lon_name]
    if lat.ndim == 1 and lon.ndim == 1 and lat.dims != lon.dims:
        lat_v = np.asarray(lat.values, dtype=float)
        lon_v = np.asarray(lon.values, dtype=float)

        def axis(a):
            step = float(a[1] - a[0]) if a.size > 1 else None
            return [float(a[0]), float(a[-1]), step]
        grid = {'shape': [int(lat_v.size), int(lon_v.size)], 'lat': axis(lat_v),
                'lon': axis(lon_v)}
        kind = _grid_type(ds, name) if name is not None else None
        if kind not in (None, 'regular_ll', 'latitude_longitude'):
            grid['type'] = kind
        return grid, (lat.dims[0], lon.dims[0])
    lat_v = np.asarray(lat.values, dtype=float)
    lon_v = np.asarray(lon.values, dtype=float)
    kind = (_grid_type(ds, name) if name is not None else None) or 'curvilinear'
    grid = {'type': kind, 'words': GRID_WORDS.get(kind, kind),
            'shape': [int(ds.sizes[d]) for d in lat.dims], 'dims': [str(d) for d in lat.dims],
            'points': int(lat_v.size),
            'lat': [float(np.nanmin(lat_v)), float(np.nanmax(lat_v)), None],
            'lon': [float(np.nanmin(lon_v)), float(np.nanmax(lon_v)), None]}
    return grid, tuple(lat.dims)


def describe(path):
    """
    Return a dict of what a forecast file holds (for ``ship-routing fields FILE``).

    Keys: ``path``, ``format`` ('GRIB2', 'GRIB1' or 'NetCDF', told by the
    content), ``reference_utc`` (ISO string or None), ``valid_utc`` (ISO
    strings), ``grid``, ``variables`` (name -> ``units``, ``long_name``,
    ``dims``, ``min``, ``max``, ``missing`` (count of NaN); GRIB variables
    also ``level``, the typeOfLevel, and a name held on several level
    types is keyed ``name (level)``).  ``grid`` of a regular
    latitude-longitude grid: ``shape`` (nlat, nlon), ``lat`` and ``lon``
    [first, last, step] degrees as stored; of any other grid also ``type``
    (GRIB gridType, CF grid_mapping_name or 'curvilinear'), ``words``,
    ``dims``, ``points``, and ``lat``, ``lon`` [min, max, None] over the
    points.  Only when they apply: ``members`` {``dim``, ``values``} of an
    ensemble file, ``header_bytes`` before the first GRIB message (a WMO
    bulletin header), ``level_types`` of a GRIB file of several hypercubes.
    """
    path = os.fspath(path)
    kind = file_kind(path)
    datasets = _open_all(path, kind)
    try:
        out = _describe(path, kind, datasets)
    except ForecastError:
        raise
    except Exception as exc:  # noqa: B902 -- a truncated file fails while loading
        raise ForecastError(f'{path}: cannot be described ({_quote(exc)})') from exc
    finally:
        for ds in datasets:
            ds.close()
    return out


def _describe(path, kind, datasets):
    first = next((ds for ds in datasets if ds.data_vars), datasets[0])
    name = next(iter(first.data_vars), None)
    grid, spatial = _describe_grid(first, path, name)
    fmt = 'NetCDF'
    if kind == 'grib':
        fmt = 'GRIB%d' % int(first.attrs.get('GRIB_edition', 2))
    out = {'path': path, 'format': fmt, 'reference_utc': None, 'valid_utc': [], 'grid': grid,
           'variables': {}}
    if kind == 'grib':
        if 'time' in first.coords:
            out['reference_utc'] = _utc(first['time'].values.ravel()[0]).isoformat()
        times = first['valid_time'].values if 'valid_time' in first.coords else []
        skipped = forecast_format.grib_offset(path)
        if skipped:
            out['header_bytes'] = skipped
    else:
        times = next((first[t].values for t in ('valid_time', 'time') if t in first.coords), [])
        if 'forecast_reference_time' in first.coords:
            out['reference_utc'] = _utc(
                first['forecast_reference_time'].values.ravel()[0]).isoformat()
    out['valid_utc'] = [_utc(v).isoformat() for v in np.atleast_1d(times).ravel()
                        if np.issubdtype(np.asarray(v).dtype, np.datetime64)]
    if name is not None:
        dim = _member_dim(first, name)
        if dim is not None and first.sizes[dim] > 1:
            out['members'] = {'dim': str(dim), 'values': _member_values(first, dim)}
    levels = []
    counts = {}
    for ds in datasets:
        for var_name in ds.data_vars:
            counts[str(var_name)] = counts.get(str(var_name), 0) + 1
    for ds in datasets:
        for var_name in ds.data_vars:
            var = ds[var_name]
            level = var.attrs.get('GRIB_typeOfLevel')
            if level is not None and level not in levels:
                levels.append(level)
            key = str(var_name)
            if counts[key] > 1 and level is not None:
                key = f'{key} ({level})'
            out['variables'][key] = _describe_variable(var, spatial)
            if level is not None:
                out['variables'][key]['level'] = str(level)
    if len(datasets) > 1:
        out['level_types'] = [str(v) for v in levels]
    return out


def _describe_variable(var, spatial):
    lo, hi, nan = math.inf, -math.inf, 0
    lead = [d for d in var.dims if d not in spatial]
    for index in np.ndindex(*[var.sizes[d] for d in lead]):
        block = np.asarray(var.isel(dict(zip(lead, index))).values, dtype=float)
        finite = block[np.isfinite(block)]
        nan += int(block.size - finite.size)
        if finite.size:
            lo, hi = min(lo, float(finite.min())), max(hi, float(finite.max()))
    return {'units': var.attrs.get('units'), 'long_name': var.attrs.get('long_name'),
            'dims': [str(d) for d in var.dims],
            'min': None if lo == math.inf else lo, 'max': None if hi == -math.inf else hi,
            'missing': nan}

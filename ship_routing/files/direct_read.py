# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Forecast files opened without xarray: GRIB by eccodes, NetCDF by netCDF4 (issue 17).

Importing xarray, cfgrib and pandas and building cfgrib's dataset cost about
two seconds of a plan's start.  :func:`open_direct` opens the common layouts
directly and returns a :class:`Dataset`: the part of an xarray Dataset that
:mod:`~ship_routing.files.forecast` reads (``attrs``, ``data_vars``,
``coords``, ``dims``, ``sizes``, ``variables``; a variable's ``dims``,
``attrs``, ``values``, ``isel``, ``transpose``), holding the same names,
attributes and values as xarray gives:

* **GRIB** as cfgrib's engine gives it, when every message is on one regular
  latitude-longitude grid (plain scanning), at one level, of one reference
  time, one member and one data type, instantaneous, each parameter once per
  step and all on the same steps.  Values are decoded one message at a time
  and cropped at once to the rows and columns asked, as cfgrib then
  presents them: float32, a missing point NaN.
* **NetCDF** as xarray's netcdf4 engine decodes it (``mask_and_scale``,
  CF times): numeric variables; ``_FillValue``/``missing_value`` masked and
  ``scale_factor``/``add_offset`` applied in xarray's float type and order;
  times ``UNITS since DATE`` in the standard, gregorian or proleptic
  Gregorian calendar.  A variable is read over the bounding box of the
  selection asked only.

Any other file gives None (open it with xarray); a variable that turns out
not to be of these kinds when it is loaded raises :class:`Unsupported`.

A GRIB file's headers are scanned once and kept as JSON; the scan reads from
every message only the keys that decide how it is read (:data:`GRIB_PER_MESSAGE`),
the variable's other attributes from one message per parameter, and the
parameter's ``name`` not at all until it is asked (each of eccodes' parameter
tables, paramId, shortName, units, name, is about 0.1 s to load, once per
process).  The scan is kept in ``<cache>/grib-headers/<key>.json``
(``<cache>`` = :func:`ship_routing.geo.land_raster.cache_dir`), the key a
SHA-256 of the file's absolute path, size, modification time (ns), eccodes'
version and :data:`SCAN_VERSION`: a file rewritten gets a new scan, never a
stale one.  Written under a temporary name and renamed (atomic); the oldest
beyond :data:`CACHE_FILES` removed; not written when the cache cannot be.
"""

import collections.abc
import contextlib
import datetime
import hashlib
import json
import os
import re
import tempfile

import numpy as np

#: cfgrib's missing-value indicator (cfgrib.messages.MISSING_VAUE_INDICATOR).
GRIB_MISSING = float(np.finfo(np.float32).max)
#: Seconds per GRIB stepUnits code (WMO code table 4.4; cfgrib's GRIB_STEP_UNITS_TO_SECONDS).
STEP_SECONDS = {0: 60, 1: 3600, 2: 86400, 10: 10800, 11: 21600, 12: 43200, 13: 1, 14: 900,
                15: 1800}
#: Sub-directory of the user's cache (:func:`ship_routing.geo.land_raster.cache_dir`) holding
#: GRIB files' headers, and the most files kept there.
CACHE_SUBDIR = 'grib-headers'
CACHE_FILES = 64
#: Changes when the headers kept change (older cache files are then not read).
SCAN_VERSION = 2
#: The keys whose values must agree over every message of a GRIB file read directly.
GRIB_SAME = ('edition', 'gridType', 'typeOfLevel', 'level', 'dataDate', 'dataTime',
             'dataType', 'stepType', 'Ni', 'Nj', 'iScansNegatively', 'jScansPositively',
             'jPointsAreConsecutive', 'alternativeRowScanning',
             'latitudeOfFirstGridPointInDegrees', 'longitudeOfFirstGridPointInDegrees',
             'latitudeOfLastGridPointInDegrees', 'longitudeOfLastGridPointInDegrees',
             'iDirectionIncrementInDegrees', 'jDirectionIncrementInDegrees')
#: The keys read from every message (what :data:`GRIB_SAME` compares, and which
#: parameter and step it holds).
GRIB_PER_MESSAGE = GRIB_SAME + ('number', 'offset', 'paramId', 'cfVarName')
#: Level types whose coordinate cfgrib describes in its own words (read through cfgrib).
GRIB_VERTICAL = ('depthBelowLand', 'depthBelowLandLayer', 'hybrid', 'heightAboveGround',
                 'isobaricInhPa', 'isobaricInPa', 'isobaricLayer')
#: cfgrib's data-variable attributes read from the first message (GRIB_ + key).
GRIB_ATTRS = ('paramId', 'dataType', 'numberOfPoints', 'typeOfLevel', 'stepUnits', 'stepType',
              'gridType', 'uvRelativeToGrid', 'shortName', 'units', 'name', 'cfName',
              'cfVarName')
#: The keys of :data:`GRIB_ATTRS` read from one message of each parameter (``name`` when asked).
GRIB_PER_PARAM = tuple(k for k in GRIB_ATTRS if k != 'name')
#: xarray's CF time units (xarray.coding.times) as numpy units.
TIME_UNITS = {'nanoseconds': 'ns', 'microseconds': 'us', 'milliseconds': 'ms',
              'seconds': 's', 'minutes': 'm', 'hours': 'h', 'days': 'D'}
NS_PER = {'ns': 1, 'us': 10**3, 'ms': 10**6, 's': 10**9, 'm': 60 * 10**9, 'h': 3600 * 10**9,
          'D': 86400 * 10**9}
CALENDARS = ('standard', 'gregorian', 'proleptic_gregorian')
_REF_DATE = re.compile(r'^(\d{4})-(\d{1,2})-(\d{1,2})'
                       r'(?:[ T](\d{1,2}):(\d{1,2})(?::(\d{1,2})(?:\.0*)?)?)?'
                       r'\s*(?:Z|UTC|GMT|[+-]00:?00)?$')


class Unsupported(Exception):
    """A file (or one of its variables) that needs xarray: read it that way instead."""


class Variable:
    """One variable: dims, attrs, and its values read for the selection asked (``isel``)."""

    def __init__(self, dims, shape, attrs, read, dtype, select=None, order=None):
        self._all_dims, self._shape = tuple(dims), tuple(shape)
        self.attrs, self._read, self.dtype = attrs, read, np.dtype(dtype)
        self._select = select or tuple(np.arange(n) for n in self._shape)
        kept = tuple(d for d, s in zip(self._all_dims, self._select) if not np.isscalar(s))
        self.dims = tuple(order) if order is not None else kept
        sizes = {d: np.size(s) for d, s in zip(self._all_dims, self._select)}
        self.sizes = {d: int(sizes[d]) for d in self.dims}
        self.shape = tuple(self.sizes[d] for d in self.dims)
        self.ndim, self.size = len(self.dims), int(np.prod(self.shape, dtype=np.int64))

    def isel(self, indexers):
        """Return the variable at integer positions (an int drops the dim), orthogonally."""
        if self.dims != self._kept():
            raise Unsupported('isel after transpose')
        select = list(self._select)
        for dim, where in indexers.items():
            if dim not in self.dims:
                raise Unsupported(f'no dimension {dim!r}')
            k = self._all_dims.index(dim)
            current = select[k]
            if isinstance(where, slice):
                select[k] = current[where]
            elif np.ndim(where) == 0:
                select[k] = int(current[int(where)])
            else:
                select[k] = current[np.asarray(where, dtype=np.int64)]
        return Variable(self._all_dims, self._shape, self.attrs, self._read, self.dtype,
                        tuple(select))

    def _kept(self):
        return tuple(d for d, s in zip(self._all_dims, self._select) if not np.isscalar(s))

    def transpose(self, *dims):
        """Return the variable with its dims in the order given."""
        if sorted(dims) != sorted(self.dims):
            raise Unsupported(f'transpose to {dims!r}')
        return Variable(self._all_dims, self._shape, self.attrs, self._read, self.dtype,
                        self._select, dims)

    @property
    def values(self):
        """Return the values of the selection (numpy), in ``dims`` order."""
        try:
            data = np.asarray(self._read(self._select))
        except Unsupported:
            raise
        except Exception as exc:  # noqa: B902 -- a damaged file: xarray says what is wrong
            raise Unsupported(f'{type(exc).__name__}: {exc}') from exc
        kept = self._kept()
        if self.dims != kept:
            data = np.transpose(data, [kept.index(d) for d in self.dims])
        return data

    def __getitem__(self, item):
        return self.values[item]


class Dataset:
    """The variables of one file, split into coordinates and data as xarray splits them."""

    def __init__(self, variables, coord_names, attrs, dims, close=None):
        self.variables = variables
        self.coords = {k: v for k, v in variables.items() if k in coord_names}
        self.data_vars = {k: v for k, v in variables.items() if k not in coord_names}
        self.attrs, self.dims, self.sizes = attrs, dims, dims
        self._close = close

    def __getitem__(self, name):
        return self.variables[name]

    def __contains__(self, name):
        return name in self.variables

    def close(self):
        """Close the file."""
        if self._close is not None:
            self._close()
            self._close = None


def open_direct(path):
    """Return a :class:`Dataset` of a GRIB or NetCDF file of a common layout, else None."""
    from ship_routing.files import forecast_format
    path = os.fspath(path)
    try:
        kind = forecast_format.file_kind(path)
        return _open_grib(path) if kind == 'grib' else _open_netcdf(path)
    except Exception:  # noqa: B902 -- anything unusual: xarray opens it, and says what is wrong
        return None


# --------------------------------------------------------------------------
# GRIB


def _grib_get(eccodes, gid, key):
    """Return a key's native value, or None when the message does not define it."""
    if not eccodes.codes_is_defined(gid, key):
        return None
    return eccodes.codes_get(gid, key)


def _grib_scan(path):
    """
    Return (message headers, the first's distinct latitudes and longitudes, file attrs, params).

    Every message's :data:`GRIB_PER_MESSAGE` keys; ``params`` the
    :data:`GRIB_PER_PARAM` keys of each paramId's message of the least
    ``endStep`` (the one whose attributes the variable takes), keyed by
    ``str(paramId)``.  ``name`` is not read: its parameter table alone is a
    tenth of a second to load (:class:`_NamedAttrs` reads it when asked).
    """
    import eccodes
    messages, first, file_attrs, params, least = [], None, None, {}, {}
    with open(path, 'rb') as stream:
        while True:
            gid = eccodes.codes_grib_new_from_file(stream, headers_only=True)
            if gid is None:
                break
            try:
                head = {k: _grib_get(eccodes, gid, k) for k in GRIB_PER_MESSAGE}
                head['endStep'] = eccodes.codes_get(gid, 'endStep', ktype=int)
                head['stepUnits'] = eccodes.codes_get(gid, 'stepUnits', ktype=int)
                head['offset'] = None if head['offset'] is None else int(head['offset'])
                param = str(head['paramId'])
                if param not in least or head['endStep'] < least[param]:
                    least[param] = head['endStep']
                    params[param] = _plain({k: (head[k] if k in head else
                                                _grib_get(eccodes, gid, k))
                                            for k in GRIB_PER_PARAM})
                if first is None:
                    first = [[float(v) for v in eccodes.codes_get_array(gid, k)]
                             for k in ('distinctLatitudes', 'distinctLongitudes')]
                    file_attrs = {'GRIB_' + k: _grib_get(eccodes, gid, k) for k in
                                  ('edition', 'centre', 'centreDescription', 'subCentre')}
            finally:
                eccodes.codes_release(gid)
            messages.append(_plain(head))
    return messages, first, file_attrs, params


def _plain(head):
    """Return a dict of key values as plain Python values (numpy scalars unwrapped)."""
    return {k: (v.item() if isinstance(v, np.generic) else v) for k, v in head.items()}


def _cache_path(path):
    """Return the cache file of a GRIB file's headers: keyed by path, size, mtime, eccodes."""
    import eccodes
    from ship_routing.geo.land_raster import cache_dir
    stat = os.stat(path)
    key = repr((os.path.abspath(path), stat.st_size, stat.st_mtime_ns,
                eccodes.codes_get_api_version(), SCAN_VERSION))
    name = hashlib.sha256(key.encode('utf-8')).hexdigest()[:32] + '.json'
    return os.path.join(cache_dir(), CACHE_SUBDIR, name)


def _cached_scan(path):
    """Return :func:`_grib_scan` of a file, from the user's cache once it has been scanned."""
    try:
        cache = _cache_path(path)
    except OSError:
        return _grib_scan(path)
    with contextlib.suppress(OSError, ValueError):
        with open(cache) as stream:
            return tuple(json.load(stream))
    scan = _grib_scan(path)
    with contextlib.suppress(OSError):
        os.makedirs(os.path.dirname(cache), exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix='.', suffix='.json', dir=os.path.dirname(cache))
        try:
            with os.fdopen(fd, 'w') as stream:
                json.dump(scan, stream)
            os.replace(tmp, cache)
        finally:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        _prune(os.path.dirname(cache))
    return scan


def _prune(directory, keep=CACHE_FILES):
    """Remove the least recently written header files beyond ``keep``."""
    entries = [e for e in os.scandir(directory)
               if e.name.endswith('.json') and not e.name.startswith('.')]
    if len(entries) > keep:
        entries.sort(key=lambda e: e.stat().st_mtime_ns)
        for entry in entries[:len(entries) - keep]:
            with contextlib.suppress(OSError):
                os.unlink(entry.path)


def _open_grib(path):
    messages, first, file_attrs, params = _cached_scan(path)
    if not messages:
        return None
    one = messages[0]
    if (one['gridType'] != 'regular_ll' or one['stepType'] != 'instant'
            or one['iScansNegatively'] or one['jPointsAreConsecutive']
            or one['alternativeRowScanning'] or one['offset'] is None):
        return None
    for head in messages:
        if any(head[k] != one[k] for k in GRIB_SAME + ('number', 'stepUnits')):
            return None
        if head['cfVarName'] in (None, 'unknown', 'undef') or head['paramId'] is None:
            return None
    if one['stepUnits'] not in STEP_SECONDS or one['typeOfLevel'] in GRIB_VERTICAL:
        return None
    by_param = {}
    for head in messages:
        by_param.setdefault(head['paramId'], []).append(head)
    names = {}
    steps = None
    for param, heads in sorted(by_param.items()):
        name = heads[0]['cfVarName']
        own = [h['endStep'] for h in heads]
        if name in names or len(set(own)) != len(own) \
                or any(h['cfVarName'] != name for h in heads):
            return None
        if steps is None:
            steps = sorted(own)
        elif sorted(own) != steps:
            return None
        names[name] = sorted(heads, key=lambda h: h['endStep'])
    lat = np.array(first[0], ndmin=1, dtype=float)
    lon = np.array(first[1], ndmin=1, dtype=float)
    if lat.size != one['Nj'] or lon.size != one['Ni']:
        return None
    date, hhmm = int(one['dataDate']), int(one['dataTime'])
    reference = np.datetime64(datetime.datetime(date // 10000, date // 100 % 100, date % 100,
                                                hhmm // 100, hhmm % 100), 'ns')
    step = np.array(steps, dtype=np.int64) * STEP_SECONDS[one['stepUnits']]
    step = step.astype('timedelta64[s]').astype('timedelta64[ns]')
    several = step.size > 1
    time_dims = ('step',) if several else ()

    def const(values, dims=()):
        values = np.asarray(values)
        return Variable(dims, values.shape, {}, lambda select: _take(values, select),
                        values.dtype)

    variables = {}
    if one['number'] is not None:
        variables['number'] = const(np.int64(one['number']))
        variables['number'].attrs.update(units='1', standard_name='realization',
                                         long_name='ensemble member numerical id')
    variables['time'] = const(reference)
    variables['time'].attrs.update(standard_name='forecast_reference_time',
                                   long_name='initial time of forecast')
    variables['step'] = const(step if several else step[0], time_dims)
    variables['step'].attrs.update(standard_name='forecast_period',
                                   long_name='time since forecast_reference_time')
    level = str(one['typeOfLevel'])
    variables[level] = const(np.float64(one['level']))
    variables[level].attrs.update(units='1', long_name='original GRIB coordinate for key: '
                                  'level(%s)' % level)
    variables['latitude'] = const(lat, ('latitude',))
    variables['latitude'].attrs.update(units='degrees_north', standard_name='latitude',
                                       long_name='latitude')
    if lat[0] > lat[-1]:
        variables['latitude'].attrs['stored_direction'] = 'decreasing'
    variables['longitude'] = const(lon, ('longitude',))
    variables['longitude'].attrs.update(units='degrees_east', standard_name='longitude',
                                        long_name='longitude')
    variables['valid_time'] = const(reference + step if several else reference + step[0],
                                    time_dims)
    variables['valid_time'].attrs.update(standard_name='time', long_name='time')
    coord_names = set(variables)
    shape = (step.size,) * several + (lat.size, lon.size)
    for name, heads in names.items():
        offsets = [int(h['offset']) for h in heads]
        attrs = _NamedAttrs(params[str(heads[0]['paramId'])], path, offsets[0])
        variables[name] = Variable(time_dims + ('latitude', 'longitude'), shape, attrs,
                                   _grib_reader(path, offsets, several, shape[-2:]),
                                   np.float32)
    dims = {'step': step.size} if several else {}
    dims.update(latitude=lat.size, longitude=lon.size)
    file_attrs = {k: v for k, v in file_attrs.items() if v is not None}
    return Dataset(variables, coord_names, file_attrs, dims)


class _NamedAttrs(collections.abc.Mapping):
    """
    A GRIB variable's attributes as cfgrib gives them; ``GRIB_name`` read from the file when asked.

    ``keys`` the message's :data:`GRIB_PER_PARAM` values.  ``GRIB_name`` and
    ``long_name`` (cfgrib's copy of it) need eccodes' table of parameter
    names, which the planner never asks for: the message at ``offset`` is
    read for them (and for a listing of every attribute) only then.
    """

    def __init__(self, keys, path, offset):
        self._keys, self._path, self._offset, self._all = keys, path, offset, None
        self._known = self._build(keys)
        del self._known['long_name']

    @staticmethod
    def _build(keys):
        attrs = {'GRIB_' + k: keys[k] for k in GRIB_ATTRS if keys.get(k) is not None}
        attrs['GRIB_missingValue'] = GRIB_MISSING
        attrs['long_name'] = attrs.get('GRIB_name', 'original GRIB paramId: %s'
                                       % attrs['GRIB_paramId'])
        attrs['units'] = attrs.get('GRIB_units', '1')
        if 'GRIB_cfName' in attrs:
            attrs['standard_name'] = attrs['GRIB_cfName']
        return attrs

    def _named(self):
        """Return every attribute, the name read from the file (once)."""
        if self._all is None:
            import eccodes
            with open(self._path, 'rb') as stream:
                stream.seek(self._offset)
                gid = eccodes.codes_grib_new_from_file(stream, headers_only=True)
                if gid is None:
                    raise Unsupported(f'{self._path}: no GRIB message at byte {self._offset}')
                try:
                    name = _plain({'name': _grib_get(eccodes, gid, 'name')})['name']
                finally:
                    eccodes.codes_release(gid)
            self._all = self._build(dict(self._keys, name=name))
        return self._all

    def __getitem__(self, key):
        return self._named()[key] if key in ('GRIB_name', 'long_name') else self._known[key]

    def __contains__(self, key):
        if key in ('GRIB_name', 'long_name'):
            return key in self._named()
        return key in self._known

    def __iter__(self):
        return iter(self._named())

    def __len__(self):
        return len(self._named())


def _grib_reader(path, offsets, several, grid_shape):
    """Return a reader of the selection of one parameter: message by message, cropped."""

    def read(select):
        import eccodes
        steps = select[0] if several else 0
        rows, cols = select[-2], select[-1]
        out = []
        with open(path, 'rb') as stream:
            for k in np.atleast_1d(steps):
                stream.seek(offsets[int(k)])
                gid = eccodes.codes_grib_new_from_file(stream)
                if gid is None:
                    raise Unsupported(f'{path}: no GRIB message at byte {offsets[int(k)]}')
                try:
                    eccodes.codes_set(gid, 'missingValue', GRIB_MISSING)
                    values = eccodes.codes_get_values(gid)
                finally:
                    eccodes.codes_release(gid)
                if values.size != grid_shape[0] * grid_shape[1]:
                    raise Unsupported(f'{path}: a message of {values.size} values')
                block = values.reshape(grid_shape)[np.ix_(np.atleast_1d(rows),
                                                          np.atleast_1d(cols))]
                block = block.astype(np.float32)
                block[block == GRIB_MISSING] = np.nan
                out.append(block)
        data = np.stack(out)
        if not several or np.ndim(steps) == 0:
            data = data[0]
        if np.ndim(rows) == 0:
            data = data[..., 0, :]
        if np.ndim(cols) == 0:
            data = data[..., 0]
        return data
    return read


# --------------------------------------------------------------------------
# NetCDF


def _open_netcdf(path):
    import netCDF4
    nc = netCDF4.Dataset(path, 'r')
    try:
        out = _netcdf_dataset(nc)
    except Exception:  # noqa: B902 -- closed, then xarray opens it
        nc.close()
        raise
    if out is None:
        nc.close()
    return out


def _netcdf_dataset(nc):
    if nc.groups and not nc.variables:
        return None
    dims = {name: len(dim) for name, dim in nc.dimensions.items()}
    coord_names = set()
    global_coords = nc.__dict__.get('coordinates')
    for name, var in nc.variables.items():
        if name in dims:
            if var.dimensions != (name,):
                return None
            coord_names.add(name)
        for text in (var.__dict__.get('coordinates'), global_coords):
            if isinstance(text, str):
                coord_names.update(c for c in text.split() if c in nc.variables)
    variables = {}
    for name, var in nc.variables.items():
        made = _netcdf_variable(var)
        if made is None:
            return None
        variables[name] = made
    attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
    return Dataset(variables, coord_names, attrs, dims, close=nc.close)


def _netcdf_variable(var):
    """Return a :class:`Variable` decoding ``var`` as xarray does, or None (xarray reads it)."""
    raw = {k: var.getncattr(k) for k in var.ncattrs()}
    attrs = dict(raw)
    for key in ('scale_factor', 'add_offset', '_FillValue', 'missing_value', 'coordinates'):
        attrs.pop(key, None)
    units = raw.get('units')
    dtype = var.dtype
    numeric = isinstance(dtype, np.dtype) and dtype.kind in 'iuf'
    if isinstance(units, str) and units in TIME_UNITS:
        return None                       # xarray decodes it as timedelta64
    time_unit = None
    if isinstance(units, str) and 'since' in units:
        time_unit = _time_units(units, raw.get('calendar'))
        if time_unit is None:
            return None
        attrs.pop('units', None)
        attrs.pop('calendar', None)
    if '_Unsigned' in raw or (time_unit is not None and ('scale_factor' in raw
                                                         or 'add_offset' in raw)):
        return None
    shape = tuple(int(n) for n in var.shape)
    if not numeric:
        return Variable(var.dimensions, shape, attrs, _refuse, object)
    fills = []
    has_fill = False
    for key in ('missing_value', '_FillValue'):
        if key in raw:
            values = [v for v in np.ravel(raw[key]) if not np.isnan(v)]
            if not values and dtype.kind in 'iu':
                return None               # xarray warns and drops it
            has_fill = True
            fills.extend(values)
    if len(set(fills)) > 1:
        return None                       # xarray warns
    scale, offset = raw.get('scale_factor'), raw.get('add_offset')
    packed = scale is not None or offset is not None
    if packed:
        scale = np.asarray(scale).item() if np.ndim(scale) > 0 else scale
        offset = np.asarray(offset).item() if np.ndim(offset) > 0 else offset
    mask_dtype = None
    if fills:
        if packed:
            mask_dtype = _float_dtype(dtype, raw.get('scale_factor'), raw.get('add_offset'))
        elif time_unit is not None and dtype.kind in 'iu':
            return None
        elif dtype.kind == 'f':
            mask_dtype = dtype
        else:
            mask_dtype = np.float32 if dtype.itemsize <= 2 else np.float64
    scale_dtype = None
    if packed and has_fill:
        scale_dtype = dtype if mask_dtype is None else mask_dtype
    elif packed:
        scale_dtype = _float_dtype(dtype, raw.get('scale_factor'), raw.get('add_offset'))
    final = scale_dtype or mask_dtype or dtype
    fill = set(fills)

    def decode(data):
        if mask_dtype is not None:
            data = np.array(data, dtype=mask_dtype, copy=True)
            condition = False
            for fv in fill:
                condition |= data == fv
            data[condition] = np.nan
        if scale_dtype is not None:
            data = data.astype(dtype=scale_dtype, copy=True)
            if scale is not None:
                data *= scale
            if offset is not None:
                data += offset
        if time_unit is not None:
            data = _to_datetime(data, *time_unit)
        return data

    def read(select):
        index, take = [], []
        for where in select:
            if np.isscalar(where):
                index.append(int(where))
            else:
                where = np.asarray(where, dtype=np.int64)
                if where.size == 0:
                    raise Unsupported('an empty selection')
                lo, hi = int(where.min()), int(where.max()) + 1
                index.append(slice(lo, hi))
                take.append(where - lo)
        var.set_auto_maskandscale(False)
        data = np.asarray(var[tuple(index)] if index else var[...])
        if take:
            data = data[np.ix_(*take)]
        return decode(data)
    out_dtype = 'datetime64[ns]' if time_unit is not None else final
    return Variable(var.dimensions, shape, attrs, read, out_dtype)


def _take(values, select):
    """Return ``values`` at one position or array of positions per axis (orthogonally)."""
    for axis in reversed(range(len(select))):
        values = np.take(values, select[axis], axis=axis)
    return values


def _refuse(select):
    raise Unsupported('a variable that is not numeric')


def _float_dtype(dtype, scale_factor, add_offset):
    """Return xarray's float type of packed data (xarray.coding.variables._choose_float_dtype)."""
    scale_type = np.dtype(type(scale_factor)) if scale_factor is not None else None
    offset_type = np.dtype(type(add_offset)) if add_offset is not None else None
    if (add_offset is not None and scale_factor is not None and offset_type == scale_type
            and scale_type in (np.float32, np.float64)):
        if dtype.itemsize == 4 and np.issubdtype(dtype, np.integer):
            return np.dtype(np.float64)
        return scale_type
    if add_offset is not None:
        return np.dtype(np.float64)
    return scale_type


def _time_units(units, calendar):
    """Return (numpy unit, reference datetime64[ns]) of CF ``UNITS since DATE``, or None."""
    if calendar is not None and str(calendar).lower() not in CALENDARS:
        return None
    match = re.match(r'(.+) since (.+)', units)
    if not match:
        return None
    unit, ref = (s.strip() for s in match.groups())
    unit = unit.lower()
    unit = unit if unit.endswith('s') else unit + 's'
    date = _REF_DATE.match(ref)
    if unit not in TIME_UNITS or not date:
        return None
    parts = [int(p) if p else 0 for p in date.groups()]
    if parts[0] < 1583:
        return None                       # Julian before the Gregorian reform in 'standard'
    try:
        when = datetime.datetime(*parts)
    except ValueError:
        return None
    return TIME_UNITS[unit], np.datetime64(when, 'ns')


def _to_datetime(values, unit, reference):
    """Return CF time numbers as datetime64[ns] (exact, or Unsupported)."""
    values = np.asarray(values)
    if values.dtype.kind == 'f':
        if not np.all(np.isfinite(values)):
            raise Unsupported('a missing time')
        ns = values.astype(np.float64) * NS_PER[unit]
        if not np.all(ns == np.round(ns)) or np.any(np.abs(ns) > 2.0**62):
            raise Unsupported('times between nanoseconds')
        ns = ns.astype(np.int64)
    elif values.dtype.kind in 'iu':
        ns = values.astype(np.int64) * NS_PER[unit]
    else:
        raise Unsupported('times that are not numbers')
    return reference + ns.astype('timedelta64[ns]')

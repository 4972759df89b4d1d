# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Write forecast files in their publishers' own layouts (tests, benchmarks, examples).

GRIB2 wave files are written by eccodes from its own ``regular_ll_sfc_grib2``
sample (offline): one message per variable and step, NOAA WAVEWATCH III
parameters (discipline 10, category 0: HTSGW 3, DIRPW 10, PERPW 11) or
ECMWF's (paramId 140229 swh, 140230 mwd, 140232 mwp), NaN written as a
bitmap of missing values.  NetCDF current files are written by netCDF4 as
Copernicus Marine (``uo``, ``vo``; time, depth, latitude, longitude) or
HYCOM (``water_u``, ``water_v``; time, depth, lat, lon) publish them, with
CF packing (int16 + scale_factor, add_offset, _FillValue).
"""

import datetime

import numpy as np

#: (discipline, category, number) of NOAA's wave parameters; ECMWF's paramIds.
NOAA_WAVES = {'hs': (10, 0, 3), 'dir': (10, 0, 10), 'tp': (10, 0, 11)}
ECMWF_WAVES = {'hs': 140229, 'dir': 140230, 'tp': 140232}
#: The bitmap's stand-in for NaN while encoding.
MISSING = 9999.0
EPOCH = datetime.datetime(1970, 1, 1, tzinfo=datetime.timezone.utc)


def write_grib_waves(path, lat, lon, steps_h, values, reference_utc, centre='noaa',
                     bits=24, mode='wb'):
    """
    Write a GRIB2 wave file: ``values`` maps 'hs', 'dir', 'tp' to arrays (nstep, nlat, nlon).

    ``lat`` (nlat,) in the file's order (first row first; descending is the
    publishers' habit), ``lon`` (nlon,) increasing, regular spacing; NaN is
    written as missing (bitmap).  ``centre`` 'noaa' (discipline 10 codes)
    or 'ecmwf' (paramIds).  Each variable may be omitted.
    """
    import eccodes
    lat = np.asarray(lat, dtype=float)
    lon = np.asarray(lon, dtype=float)
    with open(path, mode) as out:
        for k, step in enumerate(steps_h):
            for name, field in values.items():
                gid = eccodes.codes_grib_new_from_samples('regular_ll_sfc_grib2')
                try:
                    if centre == 'noaa':
                        eccodes.codes_set(gid, 'centre', 7)
                        d, c, n = NOAA_WAVES[name]
                        eccodes.codes_set(gid, 'discipline', d)
                        eccodes.codes_set(gid, 'parameterCategory', c)
                        eccodes.codes_set(gid, 'parameterNumber', n)
                    else:
                        eccodes.codes_set(gid, 'centre', 98)
                        eccodes.codes_set(gid, 'paramId', ECMWF_WAVES[name])
                    eccodes.codes_set(gid, 'dataDate', int(reference_utc.strftime('%Y%m%d')))
                    eccodes.codes_set(gid, 'dataTime', int(reference_utc.strftime('%H%M')))
                    eccodes.codes_set(gid, 'stepUnits', 1)
                    eccodes.codes_set(gid, 'forecastTime', int(step))
                    eccodes.codes_set(gid, 'Ni', lon.size)
                    eccodes.codes_set(gid, 'Nj', lat.size)
                    eccodes.codes_set(gid, 'latitudeOfFirstGridPointInDegrees', lat[0])
                    eccodes.codes_set(gid, 'latitudeOfLastGridPointInDegrees', lat[-1])
                    eccodes.codes_set(gid, 'longitudeOfFirstGridPointInDegrees', lon[0])
                    eccodes.codes_set(gid, 'longitudeOfLastGridPointInDegrees', lon[-1])
                    eccodes.codes_set(gid, 'iDirectionIncrementInDegrees',
                                      abs(lon[1] - lon[0]))
                    eccodes.codes_set(gid, 'jDirectionIncrementInDegrees',
                                      abs(lat[1] - lat[0]))
                    eccodes.codes_set(gid, 'jScansPositively', int(lat[1] > lat[0]))
                    eccodes.codes_set(gid, 'bitsPerValue', bits)
                    data = np.asarray(field[k], dtype=float).ravel()
                    if np.isnan(data).any():
                        eccodes.codes_set(gid, 'bitmapPresent', 1)
                        eccodes.codes_set(gid, 'missingValue', MISSING)
                        data = np.where(np.isnan(data), MISSING, data)
                    eccodes.codes_set_values(gid, data)
                    eccodes.codes_write(gid, out)
                finally:
                    eccodes.codes_release(gid)


def write_netcdf_currents(path, lat, lon, times_utc, u, v, layout='copernicus',
                          depths=(0.494, 1.54), packed=True, units='m s-1',
                          fill=-32767, scale=0.001, offset=0.0):
    """
    Write a NetCDF current file: ``u``, ``v`` (ntime, ndepth, nlat, nlon) toward east/north.

    ``layout`` 'copernicus' (uo/vo, latitude/longitude, depth in m, time in
    hours since 1950) or 'hycom' (water_u/water_v, lat/lon, time in hours
    since 2000).  NaN is written as ``_FillValue``; ``packed`` stores int16
    with ``scale_factor``/``add_offset`` (CF packing), else float32.
    """
    import netCDF4
    names = {'copernicus': ('uo', 'vo', 'latitude', 'longitude', 'hours since 1950-01-01'),
             'hycom': ('water_u', 'water_v', 'lat', 'lon', 'hours since 2000-01-01 00:00:00')}
    uname, vname, latname, lonname, time_units = names[layout]
    with netCDF4.Dataset(path, 'w') as ds:
        ds.Conventions = 'CF-1.6'
        ds.createDimension('time', len(times_utc))
        ds.createDimension('depth', len(depths))
        ds.createDimension(latname, len(lat))
        ds.createDimension(lonname, len(lon))
        tv = ds.createVariable('time', 'f8', ('time',))
        tv.units = time_units
        tv.standard_name = 'time'
        tv.calendar = 'standard'
        tv[:] = netCDF4.date2num([t.replace(tzinfo=None) for t in times_utc], time_units,
                                 calendar='standard')
        dv = ds.createVariable('depth', 'f4', ('depth',))
        dv.units = 'm'
        dv.positive = 'down'
        dv[:] = depths
        yv = ds.createVariable(latname, 'f4', (latname,))
        yv.units = 'degrees_north'
        yv[:] = lat
        xv = ds.createVariable(lonname, 'f4', (lonname,))
        xv.units = 'degrees_east'
        xv[:] = lon
        for name, data, std in ((uname, u, 'eastward_sea_water_velocity'),
                                (vname, v, 'northward_sea_water_velocity')):
            if packed:
                var = ds.createVariable(name, 'i2', ('time', 'depth', latname, lonname),
                                        fill_value=fill)
                var.scale_factor = scale
                var.add_offset = offset
            else:
                var = ds.createVariable(name, 'f4', ('time', 'depth', latname, lonname),
                                        fill_value=np.float32(fill))
            var.units = units
            var.standard_name = std
            var.set_auto_maskandscale(True)
            data = np.asarray(data, dtype=float)
            var[:] = np.ma.masked_array(np.nan_to_num(data), mask=np.isnan(data))

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Write a North Atlantic forecast for examples/ushant_new_york.yaml (nothing is downloaded).

* ``forecast/ww3_north_atlantic.grib2``: a wave forecast in NOAA WAVEWATCH
  III's GRIB2 layout (HTSGW, DIRPW, PERPW) on a regional grid as the
  multi_1 Atlantic products have it (10 arc-minutes, longitudes 0…360,
  latitudes descending, missing values over land), steps every 12 h to
  240 h from the reference time 2026-01-15T00:00Z.  A winter storm crosses the
  ocean from off Cape Hatteras to the Western Approaches: seas of up to
  about 10 m round its centre, the waves turning counter-clockwise about it,
  over a 2 m westerly swell.
* ``forecast/cmems_north_atlantic.nc``: surface currents in Copernicus
  Marine's NetCDF layout (``uo``, ``vo``; time, depth, latitude, longitude;
  int16 with scale_factor and _FillValue over land; daily at 12:00 from the
  day before the waves' reference).  A Gulf-Stream-like jet leaves Cape
  Hatteras to the north-east, meanders east along 40–42°N and becomes the
  North Atlantic Current toward 50°N 20°W, fastest (2 m/s) off Hatteras.

Run ``python examples/make_forecast_files.py`` (``--help`` for the grid and
steps), then ``ship-routing plan examples/ushant_new_york.yaml``.
"""

import argparse
import datetime
import math
import os

import numpy as np

from ship_routing.files.forecast_writer import write_grib_waves, write_netcdf_currents
from ship_routing.geo import coastline

REFERENCE_UTC = datetime.datetime(2026, 1, 15, tzinfo=datetime.timezone.utc)
#: The storm's centre (lat, lon) at its first and last hours, and its radius (km).
STORM_TRACK = ((38.0, -70.0, 0.0), (44.0, -45.0, 72.0), (52.0, -15.0, 168.0))
STORM_PEAK_M = 8.5
STORM_RADIUS_KM = 700.0
SWELL_M = 2.0
SWELL_FROM_DEG = 280.0
#: The jet's axis (lat, lon) from Cape Hatteras, its peak speed (m/s) along it, half width (km).
JET_AXIS = ((35.2, -75.0, 2.0), (37.5, -70.0, 1.8), (39.5, -65.0, 1.4), (40.5, -58.0, 1.1),
            (41.5, -50.0, 0.8), (44.0, -40.0, 0.6), (47.5, -30.0, 0.45), (50.0, -20.0, 0.3))
JET_WIDTH_KM = 60.0
EARTH_KM = 6371.0


def storm_centre(hours):
    """Return the storm centre (lat, lon) at ``hours`` after the reference (held outside)."""
    lat = np.interp(hours, [p[2] for p in STORM_TRACK], [p[0] for p in STORM_TRACK])
    lon = np.interp(hours, [p[2] for p in STORM_TRACK], [p[1] for p in STORM_TRACK])
    return float(lat), float(lon)


def _local_km(lat, lon, lat0, lon0):
    """Return (east, north) km of positions from (lat0, lon0), equirectangular."""
    east = np.radians(lon - lon0) * np.cos(np.radians(0.5 * (lat + lat0))) * EARTH_KM
    north = np.radians(lat - lat0) * EARTH_KM
    return east, north


def waves_at(lat, lon, hours):
    """
    Return (hs m, from_deg true, tp s) of the example sea at positions and one time.

    The storm's sea H = STORM_PEAK_M·exp(−r²/2R²) travels counter-clockwise
    round its centre (toward the tangent (−n, e)/r) and the swell toward
    SWELL_FROM_DEG + 180°; the direction is the height-weighted mean.
    """
    clat, clon = storm_centre(hours)
    east, north = _local_km(lat, lon, clat, clon)
    r = np.hypot(east, north)
    storm = STORM_PEAK_M * np.exp(-0.5 * (r / STORM_RADIUS_KM) ** 2)
    hs = np.hypot(SWELL_M, storm)
    toward = math.radians(SWELL_FROM_DEG + 180.0)
    safe = np.maximum(r, 1.0)
    ve = SWELL_M * math.sin(toward) - storm * north / safe
    vn = SWELL_M * math.cos(toward) + storm * east / safe
    from_deg = np.mod(np.degrees(np.arctan2(ve, vn)) + 180.0, 360.0)
    tp = 7.0 + 0.9 * hs
    return hs, from_deg, tp


def current_at(lat, lon):
    """Return (u, v) m/s toward east and north of the example jet at positions."""
    axis = np.asarray(JET_AXIS, dtype=float)
    s = np.linspace(0.0, axis.shape[0] - 1.0, 40 * axis.shape[0])
    k = np.minimum(s.astype(int), axis.shape[0] - 2)
    f = s - k
    pts = axis[k] * (1.0 - f)[:, None] + axis[k + 1] * f[:, None]
    u = np.zeros(np.shape(lat))
    v = np.zeros(np.shape(lat))
    best = np.full(np.shape(lat), np.inf)
    for i in range(pts.shape[0] - 1):
        e, n = _local_km(lat, lon, pts[i, 0], pts[i, 1])
        te, tn = _local_km(pts[i + 1, 0], pts[i + 1, 1], pts[i, 0], pts[i, 1])
        length = math.hypot(te, tn)
        along = np.clip((e * te + n * tn) / length ** 2, 0.0, 1.0)
        d = np.hypot(e - along * te, n - along * tn)
        closer = d < best
        speed = (pts[i, 2] + along * (pts[i + 1, 2] - pts[i, 2])) \
            * np.exp(-0.5 * (d / JET_WIDTH_KM) ** 2)
        best = np.where(closer, d, best)
        u = np.where(closer, speed * te / length, u)
        v = np.where(closer, speed * tn / length, v)
    return u, v


def land_at(lat, lon):
    """Return the shipped coastline's land at grid positions (nearest raster cell)."""
    lats, lons, land = coastline.read_land(float(np.min(lon)), float(np.max(lon)) + 0.01,
                                           max(-90.0, float(np.min(lat)) - 0.01),
                                           min(90.0, float(np.max(lat)) + 0.01))
    rows = np.clip(np.round((lats[0] - lat) / coastline.RASTER_DEG).astype(int), 0,
                   lats.size - 1)
    wrapped = (np.asarray(lon) + 180.0) % 360.0 - 180.0
    cols = np.clip(np.searchsorted(lons, wrapped) - 1, 0, lons.size - 1)
    return land[rows, cols]


def write_waves(path, step_deg=1.0 / 6.0, steps_h=range(0, 241, 12), lon_range=(278.0, 360.0),
                lat_range=(25.0, 65.0)):
    """
    Write the WW3-layout GRIB2 wave file (longitudes in 0…360, latitudes descending).

    Returns the path.  Land (the shipped coastline at the grid points) is
    missing, as in WW3's files.
    """
    lat = np.arange(lat_range[1], lat_range[0] - 0.5 * step_deg, -step_deg)
    lon = np.arange(lon_range[0], lon_range[1] - 0.5 * step_deg, step_deg)
    glon, glat = np.meshgrid(lon, lat)
    west = np.where(glon > 180.0, glon - 360.0, glon)
    land = land_at(glat, west)
    values = {'hs': [], 'dir': [], 'tp': []}
    for step in steps_h:
        hs, from_deg, tp = waves_at(glat, west, float(step))
        for key, data in (('hs', hs), ('dir', from_deg), ('tp', tp)):
            values[key].append(np.where(land, np.nan, data))
    values = {k: np.array(v) for k, v in values.items()}
    write_grib_waves(path, lat, lon, list(steps_h), values, REFERENCE_UTC, centre='noaa',
                     bits=16)
    return path


def write_currents(path, step_deg=0.25, days=12, lon_range=(-82.0, 2.0),
                   lat_range=(25.0, 62.0)):
    """Write the Copernicus-layout NetCDF current file (daily at 12:00); return the path."""
    lat = np.arange(lat_range[0], lat_range[1] + 0.5 * step_deg, step_deg)
    lon = np.arange(lon_range[0], lon_range[1] + 0.5 * step_deg, step_deg)
    glon, glat = np.meshgrid(lon, lat)
    u, v = current_at(glat, glon)
    land = land_at(glat, glon)
    u, v = np.where(land, np.nan, u), np.where(land, np.nan, v)
    times = [REFERENCE_UTC - datetime.timedelta(hours=12) + datetime.timedelta(days=d)
             for d in range(days)]
    # The surface layer and one below it (weaker), for every day.
    stack_u = np.array([[u, 0.8 * u] for _ in times])
    stack_v = np.array([[v, 0.8 * v] for _ in times])
    write_netcdf_currents(path, lat, lon, times, stack_u, stack_v, layout='copernicus')
    return path


def main(argv=None):
    """Write both files into ``--out`` (default examples/forecast/)."""
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--out', default=os.path.join(here, 'forecast'),
                        help='output folder (default examples/forecast/)')
    parser.add_argument('--wave-step-deg', type=float, default=1.0 / 6.0,
                        help='wave grid spacing, degrees (default 1/6: 10 arc-minutes)')
    parser.add_argument('--current-step-deg', type=float, default=0.25,
                        help='current grid spacing, degrees (default 0.25)')
    parser.add_argument('--members', action='store_true',
                        help='also write three wave ensemble members: the storm track moved '
                             '4 degrees north, 4 degrees south, and 24 h later '
                             '(member_north/south/late.grib2)')
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    waves = write_waves(os.path.join(args.out, 'ww3_north_atlantic.grib2'), args.wave_step_deg)
    currents = write_currents(os.path.join(args.out, 'cmems_north_atlantic.nc'),
                              args.current_step_deg)
    written = [waves, currents]
    if args.members:
        written += write_members(args.out, args.wave_step_deg)
    for path in written:
        print('wrote %s (%.1f MB)' % (path, os.path.getsize(path) / 1e6))
    return 0


#: Ensemble members: (name, latitude shift deg, delay h) of the storm's track.
MEMBERS = (('north', 4.0, 0.0), ('south', -4.0, 0.0), ('late', 0.0, 24.0))


def write_members(out, step_deg=1.0 / 6.0):
    """Write the :data:`MEMBERS` wave files into ``out``; return their paths."""
    global STORM_TRACK
    base = STORM_TRACK
    paths = []
    try:
        for name, dlat, delay_h in MEMBERS:
            STORM_TRACK = tuple((lat + dlat, lon, h + delay_h) for lat, lon, h in base)
            paths.append(write_waves(os.path.join(out, 'member_%s.grib2' % name), step_deg))
    finally:
        STORM_TRACK = base
    return paths


if __name__ == '__main__':
    raise SystemExit(main())

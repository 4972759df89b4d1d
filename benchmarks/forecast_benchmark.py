# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reading a global wave forecast for one route (issue #8 item 4): seconds and peak memory.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/forecast_benchmark.py [--steps N]

Writes a global 0.5° GRIB2 wave file as NOAA WAVEWATCH III publishes it
(720 x 361 points, latitudes descending, longitudes 0-360, 41 steps 3 h
apart, HTSGW/DIRPW/PERPW, land as a bitmap of missing values, 16-bit
packing) into a temporary directory, then reads and crops it to a North
Pacific route (Yokohama to Juan de Fuca, across 180°) onto the route's
Lambert chart with ``ship_routing.files.forecast.read_waves``, in a fresh
interpreter so that its peak resident memory (VmHWM) is the reader's
own.  Also a NetCDF current file of the same grid and steps (Copernicus
layout, int16 packing).  Prints one row per step with the ratio of the
read time to the GRIB read in the same run.  Targets: <= 10 s, <= 1 GB.
"""

import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'test'))

ROUTE = (35.0, 140.5, 48.3, -124.5)
REF = datetime.datetime(2026, 1, 2, 0, tzinfo=datetime.timezone.utc)


def _peak_mb():
    """Return this process' peak resident memory (VmHWM; ru_maxrss survives exec)."""
    with open('/proc/self/status') as status:
        return int(status.read().split('VmHWM:')[1].split()[0]) / 1024.0


def _fields(steps):
    lat = np.linspace(90.0, -90.0, 361)
    lon = np.arange(720) * 0.5
    glon, glat = np.meshgrid(np.radians(lon), np.radians(lat))
    # A crude 'land': a band of continents where a smooth pattern is positive.
    land = np.sin(3.0 * glon) * np.cos(2.0 * glat) > 0.6
    out = {'hs': [], 'dir': [], 'tp': []}
    for k in range(steps):
        phase = 0.1 * k
        hs = 2.0 + 1.5 * np.sin(2.0 * glon + phase) * np.cos(glat) ** 2
        hs[land] = np.nan
        out['hs'].append(hs)
        out['dir'].append(np.mod(np.degrees(glon + phase) * 2.0, 360.0))
        out['tp'].append(8.0 + 2.0 * np.cos(glon - phase))
    return lat, lon, {k: np.stack(v) for k, v in out.items()}


def write_files(folder, steps):
    """Write the GRIB2 wave and NetCDF current files; return their paths and write seconds."""
    from forecast_files import write_grib_waves, write_netcdf_currents
    lat, lon, values = _fields(steps)
    hours = [3 * k for k in range(steps)]
    grib = os.path.join(folder, 'multi_1.glo_30m.grib2')
    start = time.perf_counter()
    write_grib_waves(grib, lat, lon, hours, values, REF, bits=16)
    grib_s = time.perf_counter() - start
    nc = os.path.join(folder, 'cmems_cur.nc')
    u = np.where(np.isnan(values['hs']), np.nan, 0.2 * np.cos(np.radians(values['dir'])))
    v = np.where(np.isnan(values['hs']), np.nan, 0.1)
    times = [REF + datetime.timedelta(hours=h) for h in hours]
    start = time.perf_counter()
    write_netcdf_currents(nc, lat[::-1], lon - 180.0, times, u[:, None, ::-1],
                          v[:, None, ::-1], depths=(0.494,))
    nc_s = time.perf_counter() - start
    return grib, nc, grib_s, nc_s


def read_one(kind, path):
    """Read one file for the route (this process); return a row dict."""
    from ship_routing.files import forecast
    from ship_routing.geo.chart import LambertChart
    chart = LambertChart.for_route(*ROUTE)
    start = time.perf_counter()
    reader = forecast.read_waves if kind == 'waves' else forecast.read_currents
    out = reader(path, chart, route=ROUTE, margin_deg=5.0)
    seconds = time.perf_counter() - start
    field = out.field
    return {'kind': kind, 'seconds': seconds, 'peak_mb': _peak_mb(),
            'shape': list(field.shape), 'box': [float(v) for v in out.box_lonlat],
            'size_mb': os.path.getsize(path) / 1e6}


def main(argv=None):
    """Write the files, read each in a fresh interpreter, print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--steps', type=int, default=41, help='forecast steps (default 41)')
    parser.add_argument('--read', nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.read:
        print(json.dumps(read_one(*args.read)))
        return 0
    with tempfile.TemporaryDirectory() as folder:
        grib, nc, grib_s, nc_s = write_files(folder, args.steps)
        rows = []
        for kind, path in (('waves', grib), ('currents', nc)):
            cmd = [sys.executable, os.path.abspath(__file__), '--read', kind, path]
            out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
            rows.append(json.loads(out.strip().splitlines()[-1]))
    print(f'global 0.5 deg, {args.steps} steps; written in {grib_s:.1f} s (GRIB2), '
          f'{nc_s:.1f} s (NetCDF)')
    print('%-9s %8s %9s %7s %9s %6s  %-20s %s' % ('file', 'size MB', 'read s', 'ratio',
                                                  'peak MB', 'target', 'chart field',
                                                  'box (lon, lat)'))
    for row in rows:
        ok = row['seconds'] <= 10.0 and row['peak_mb'] <= 1024.0
        print('%-9s %8.1f %9.2f %7.2f %9.1f %6s  %-20s %s'
              % (row['kind'], row['size_mb'], row['seconds'], row['seconds'] / rows[0]['seconds'],
                 row['peak_mb'], 'ok' if ok else 'MISSED', 'x'.join(map(str, row['shape'])),
                 ', '.join('%.1f' % v for v in row['box'])))
    return 0


if __name__ == '__main__':
    sys.exit(main())

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Land-mask packages compared (issue #8 item 2): memory, start-up, look-ups, correctness.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/landmask_benchmark.py [--quick]

Each candidate runs in a fresh interpreter (so that resident memory is its
own): RSS delta after loading (VmRSS) and the peak (VmHWM), start-up
seconds, look-up seconds for 1e5 and 1e6 random points (ratio to the first
candidate measured in the same run), and the answers at known points.
Candidates: roaring-landmask's ``RoaringLandmask`` (raster + GSHHG shapes),
its ``RoaringMask`` alone, global-land-mask imported as its authors intend,
``ship_routing.geo.coastline.read_land`` (global-land-mask streamed, a
wide box) and ``coastline.for_route`` (a North Pacific chart grid, the
raster freed: the resident cost a node pays).
"""

import argparse
import json
import subprocess
import sys
import time

import numpy as np

#: (name, lat, lon, land?) -- land truth from charts.
POINTS = (
    ('Ushant (island)', 48.46, -5.09, True),
    ('W of Ushant', 48.46, -5.25, False),
    ('Fromveur passage', 48.44, -5.00, False),
    ('New York Upper Bay', 40.67, -74.05, False),
    ('Verrazzano Narrows', 40.606, -74.045, False),
    ('Manhattan', 40.78, -73.97, True),
    ('Yokohama harbour', 35.45, 139.70, False),
    ('Yokohama station', 35.466, 139.622, True),
    ('Juan de Fuca (mid)', 48.25, -123.50, False),
    ('Juan de Fuca (W)', 48.30, -124.00, False),
    ('Mid-Atlantic', 30.0, -40.0, False),
    ('Paris', 48.86, 2.35, True),
)

#: The North Pacific route of SPEC §2.3 (Yokohama to Juan de Fuca) and its box.
ROUTE = (35.0, 140.5, 48.3, -124.5)
ROUTE_BOX = (135.0, 240.0, 25.0, 60.0)


def _rss_mb():
    with open('/proc/self/status') as status:
        return int(status.read().split('VmRSS:')[1].split()[0]) / 1024.0


def _peak_mb():
    """Return this process' peak resident memory (VmHWM; ru_maxrss survives exec)."""
    with open('/proc/self/status') as status:
        return int(status.read().split('VmHWM:')[1].split()[0]) / 1024.0


def _lookup(name):
    """Load one candidate; return (look-up function of (lat, lon) arrays, note)."""
    if name == 'roaring':
        import roaring_landmask
        mask = roaring_landmask.RoaringLandmask.new()
        return (lambda lat, lon: np.asarray(mask.contains_many(lon, lat))), 'GSHHG full'
    if name == 'roaring-mask':
        import roaring_landmask
        mask = roaring_landmask.RoaringMask.new(roaring_landmask.LandmaskProvider.Gshhg)
        return (lambda lat, lon: np.asarray(mask.contains_many(lon, lat))), 'raster 15"'
    if name == 'global-land-mask':
        from global_land_mask import globe
        return (lambda lat, lon: globe.is_land(lat, lon)), 'GLOBE 30"'
    if name == 'coastline':
        from ship_routing.geo import coastline
        lats, lons, land = coastline.read_land(-130.0, 150.0, 25.0, 55.0)

        def look(lat, lon):
            rows = np.floor((90.0 - lat) / coastline.RASTER_DEG).astype(int)
            rows -= int(round((90.0 - lats[0]) / coastline.RASTER_DEG))
            cols = np.floor((lon + 180.0) / coastline.RASTER_DEG).astype(int)
            cols -= int(round((lons[0] + 180.0) / coastline.RASTER_DEG))
            return land[np.clip(rows, 0, land.shape[0] - 1), np.clip(cols, 0, land.shape[1] - 1)]
        return look, 'streamed box 130W-150E 25-55N'
    if name == 'for_route':
        from ship_routing.geo import coastline
        from ship_routing.geo.chart import LambertChart
        chart = LambertChart.for_route(*ROUTE)
        mask = coastline.for_route(chart, ROUTE_BOX, spacing_m=10 * 1852.0)

        def look(lat, lon):
            x, y = chart.to_chart(lat, lon)
            return mask.is_land(x, y)
        return look, f'Yokohama-Juan de Fuca chart grid {mask.land.shape}, 10 nm stations'
    raise ValueError(f'name must be a candidate, got {name!r}')


def measure(name, sizes):
    """Measure one candidate in this process; return a row dict."""
    import ship_routing.sea.fields  # noqa: F401  (the baseline: numpy, the package)
    before = _rss_mb()
    start = time.perf_counter()
    look, note = _lookup(name)
    load_s = time.perf_counter() - start
    loaded = _rss_mb() - before
    rng = np.random.default_rng(1)
    row = {'name': name, 'note': note, 'load_s': load_s, 'rss_mb': loaded}
    for n in sizes:
        lat = rng.uniform(25.0, 55.0, n)
        lon = rng.uniform(-130.0, 150.0, n)
        if name == 'for_route':
            lat = rng.uniform(35.0, 50.0, n)
            lon = rng.uniform(140.0, 235.0, n)
        start = time.perf_counter()
        look(lat, lon)
        row[f'lookup_{n}'] = time.perf_counter() - start
    lat = np.array([p[1] for p in POINTS])
    lon = np.array([p[2] for p in POINTS])
    row['answers'] = [bool(v) for v in look(lat, lon)]
    row['peak_mb'] = _peak_mb()
    row['total_rss_mb'] = _rss_mb()
    return row


def main(argv=None):
    """Run every candidate in its own interpreter and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--one', help=argparse.SUPPRESS)
    parser.add_argument('--quick', action='store_true', help='1e5 points only')
    args = parser.parse_args(argv)
    sizes = (100_000,) if args.quick else (100_000, 1_000_000)
    if args.one:
        print(json.dumps(measure(args.one, sizes)))
        return 0
    rows = []
    for name in ('roaring', 'roaring-mask', 'global-land-mask', 'coastline',
                 'for_route'):
        cmd = [sys.executable, __file__, '--one', name] + (['--quick'] if args.quick else [])
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        rows.append(json.loads(out.strip().splitlines()[-1]))
    base = rows[0]
    head = '%-17s %7s %8s %8s %8s' % ('candidate', 'load s', 'RSS MB', 'peak MB', 'total MB')
    head += ''.join(' %12s' % f'{n:.0e} pts s' for n in sizes) + '  correct  note'
    print(head)
    for row in rows:
        good = sum(a == p[3] for a, p in zip(row['answers'], POINTS))
        line = '%-17s %7.2f %8.1f %8.1f %8.1f' % (row['name'], row['load_s'], row['rss_mb'],
                                                  row['peak_mb'], row['total_rss_mb'])
        for n in sizes:
            line += ' %6.3f (%4.2f)' % (row[f'lookup_{n}'],
                                        row[f'lookup_{n}'] / base[f'lookup_{n}'])
        print(line + '  %2d/%-2d    %s' % (good, len(POINTS), row['note']))
    print('\nknown points (L = land, . = sea; truth first):')
    print('(for_route: points outside its grid count as sea)')
    print('%-22s %5s ' % ('point', 'truth') + ' '.join('%16s' % r['name'][:16] for r in rows))
    for k, (label, lat, lon, truth) in enumerate(POINTS):
        print('%-22s %5s ' % (label, 'L' if truth else '.')
              + ' '.join('%16s' % ('L' if r['answers'][k] else '.') for r in rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())

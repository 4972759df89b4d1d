# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
What the safety rules cost to plan (issue #21): zones, depth and surf-riding on and off.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/safety_benchmark.py [--repeat N]
        [--sea uniform|forecast]

One scenario (10°N 30°W to 10°N 20°W, 20 kn, 4 m 10 s following seas from
the west, built-in coastline off) is planned as it is and with each rule: a
keep-out zone on the chord (a 4° square of 400 densified vertices), a
GEBCO-style bathymetry (0.05°, 401 x 601 cells) with a bank under draught
+ UKC on the chord, each of IMO MSC.1/Circ.1228's four phenomena set to
``avoid`` alone (L = 100 m, T_R = 30 s) and all four, the three of zone,
depth and surf-riding ('all three'), and zone, depth and all four IMO rules
('everything'), and the zone as a penalty zone (0.05 h/n mi: dearer
to cross than to go round).  In this sea surf-riding (18 kn dead astern) and
synchronous rolling (T_E = 30 s at 20 kn dead astern) slow the ship;
successive high waves (Hs 4 m is not above 0.04·L) and parametric rolling
(T_E ≈ 15 s only below 12 kn) cost only their evaluation.  The cases are
planned in turn, ``--repeat`` rounds (one warm-up plan first); the table
gives the best wall time of building the scenario's hazard masks and of
the plan, the best CPU time of the plan (the process's: on a loaded
machine the steadier of the two), the ratios of both to the plan without
rules, and the travel time.  Timed is ``Scenario.plan()`` alone: the
global search, the corridor's frame, the optimiser, the sailed ETAs and the
dense checks of the legs (the report's route with and without each rule,
``--explain``, is not part of it).  ``--sea forecast`` gives the sea as a forecast file instead
(Copernicus-layout NetCDF, 0.25°, two times three days apart, Hs 4 m) and the
ship as Hamilton's model with c1 = c2 = 0 (the same 20 kn): the compiled
sea of :mod:`ship_routing.sea.motion_kernel`, the planner's usual case.
"""

import argparse
import json
import os
import tempfile
import time

import numpy as np

from ship_routing.files.scenario import scenario_from_dict

BANK = (9.5, 10.5, -25.5, -24.5)
IMO = ('surf_riding', 'high_wave_attack', 'synchronous_rolling', 'parametric_rolling')
ZONE = {'type': 'Feature', 'properties': {'name': 'range'},
        'geometry': {'type': 'Polygon', 'coordinates': [[[-23, 8], [-21, 8], [-21, 12],
                                                         [-23, 12], [-23, 8]]]}}


def _files(folder):
    import xarray as xr
    lat = np.arange(0.0, 20.0001, 0.05)
    lon = np.arange(-40.0, -9.9999, 0.05)
    elev = np.full((lat.size, lon.size), -100.0, dtype=np.float32)
    on = ((lat[:, None] >= BANK[0]) & (lat[:, None] <= BANK[1])
          & (lon[None, :] >= BANK[2]) & (lon[None, :] <= BANK[3]))
    elev[on] = -11.0
    nc = os.path.join(folder, 'bank.nc')
    xr.Dataset({'elevation': (('lat', 'lon'), elev, {'units': 'm'})},
               coords={'lat': lat, 'lon': lon}).to_netcdf(nc)
    zone = os.path.join(folder, 'zone.geojson')
    ring = ZONE['geometry']['coordinates'][0]
    dense = []
    for (x0, y0), (x1, y1) in zip(ring[:-1], ring[1:]):
        dense += [[x0 + (x1 - x0) * k / 100, y0 + (y1 - y0) * k / 100] for k in range(100)]
    feature = dict(ZONE, geometry={'type': 'Polygon', 'coordinates': [dense + [dense[0]]]})
    with open(zone, 'w', encoding='utf-8') as handle:
        json.dump(feature, handle)
    return nc, zone


def _forecast(folder):
    """Write the uniform sea as a Copernicus-layout NetCDF wave forecast; return its path."""
    import datetime as dt
    from ship_routing.files.forecast_writer import write_netcdf_waves
    lat = np.arange(0.0, 20.0001, 0.25)
    lon = np.arange(-40.0, -9.9999, 0.25)
    start = dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)
    times = [start, start + dt.timedelta(days=3)]
    ones = np.ones((len(times), lat.size, lon.size))
    path = os.path.join(folder, 'waves.nc')
    # 4 m: 0.04·L give or take the cubic spline's round-off, judged at 0.04·L (not above
    # it: adverse_weather.GATE_RTOL), as the uniform sea's 4 m is.
    write_netcdf_waves(path, lat, lon, times, {'hs': 4.0 * ones, 'dir': 270.0 * ones,
                                               'tp': 10.0 * ones})
    return path


def _scenario(nc, zone, rules, waves=None):
    data = {'departure': '2026-01-15T00:00:00Z', 'from': [10.0, -30.0], 'to': [10.0, -20.0],
            'land': 'none', 'sea': {'waves': {'type': 'uniform', 'hs_m': 4.0, 'from_deg': 270,
                                              'period_s': 10.0}},
            'ship': {'model': 'constant', 'speed_kn': 20.0, 'length_m': 100.0,
                     'draught_m': 10.0, 'roll_period_s': 30.0}}
    if waves is not None:
        data['sea'] = {'waves': {'type': 'netcdf', 'path': waves}}
        data['ship'] = dict(data['ship'], model='continuous', c0_kn=20.0, c1_kn_per_ft=0.0,
                            c2_kn_per_ft=0.0)
        del data['ship']['speed_kn']
    if 'zone' in rules:
        data['zones'] = [{'file': zone}]
    if 'penalty' in rules:
        data['zones'] = [{'file': zone, 'penalty_h_per_nm': 0.05}]
    if 'depth' in rules:
        data['bathymetry'] = {'file': nc}
        data['limits'] = {'min_ukc_m': 2.0}
    data['safety'] = {name: 'avoid' for name in IMO if name in rules or 'imo' in rules}
    return data


def main(argv=None):
    """Print the table (and JSON with --json)."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--repeat', type=int, default=3)
    parser.add_argument('--json', metavar='FILE')
    parser.add_argument('--sea', choices=('uniform', 'forecast'), default='uniform')
    args = parser.parse_args(argv)
    cases = (('none', ()), ('zone', ('zone',)), ('depth', ('depth',)),
             ('surf-riding', ('surf_riding',)), ('high waves', ('high_wave_attack',)),
             ('synchronous', ('synchronous_rolling',)), ('parametric', ('parametric_rolling',)),
             ('IMO all four', ('imo',)), ('all three', ('zone', 'depth', 'surf_riding')),
             ('everything', ('zone', 'depth', 'imo')), ('penalty zone', ('penalty',)))
    times = {label: ([], [], None) for label, _ in cases}
    with tempfile.TemporaryDirectory() as folder:
        nc, zone = _files(folder)
        waves = _forecast(folder) if args.sea == 'forecast' else None
        scenario_from_dict(_scenario(nc, zone, ('zone', 'depth', 'imo'), waves)).plan()  # warm
        for _ in range(args.repeat):
            for label, rules in cases:              # in turn: each round sees the same load
                build, solve, _ = times[label]
                began = time.perf_counter()
                sc = scenario_from_dict(_scenario(nc, zone, rules, waves))
                sc.land                                             # masks built here
                sc.waves                                            # (a forecast read here)
                build.append(time.perf_counter() - began)
                began, cpu = time.perf_counter(), time.process_time()
                hours = sc.plan().travel_time_s / 3600.0
                solve.append((time.perf_counter() - began, time.process_time() - cpu))
                times[label] = (build, solve, hours)
    rows = [{'rules': label, 'build_s': min(times[label][0]),
             'plan_s': min(w for w, _ in times[label][1]),
             'plan_cpu_s': min(c for _, c in times[label][1]),
             'travel_h': times[label][2]} for label, _ in cases]
    base, base_cpu = rows[0]['plan_s'], rows[0]['plan_cpu_s']
    print(f'{"rules":<13} {"masks s":>8} {"plan s":>8} {"plan / none":>11} {"cpu s":>7} '
          f'{"cpu / none":>10} {"travel h":>9}')
    for r in rows:
        r['ratio'] = r['plan_s'] / base
        r['cpu_ratio'] = r['plan_cpu_s'] / base_cpu
        print(f'{r["rules"]:<13} {r["build_s"]:8.3f} {r["plan_s"]:8.3f} {r["ratio"]:11.2f} '
              f'{r["plan_cpu_s"]:7.3f} {r["cpu_ratio"]:10.2f} {r["travel_h"]:9.2f}')
    if args.json:
        with open(args.json, 'w', encoding='utf-8') as handle:
            json.dump(rows, handle, indent=1)


if __name__ == '__main__':
    main()

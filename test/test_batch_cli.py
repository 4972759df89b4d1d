# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""``ship-routing sweep``, ``ensemble`` and ``fleet`` on small GRIB2 forecasts (issue #10)."""

import argparse
import csv
import datetime as dt
import io
import json
import pathlib

import numpy as np
import pytest
from ship_routing import batch_cli
from ship_routing.files.forecast_writer import write_grib_waves
from ship_routing.geo import sailings
from ship_routing.units import kn_to_ms, s_to_h

REF = dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)
START, GOAL = (40.0, -45.0), (40.0, -33.0)
#: The storm blows until 30 h and is gone at 36 h (linear between the 6-hourly steps).
CALM_FROM_H = 36.0


def run(argv):
    """Run a batch subcommand as ``ship-routing`` does; return (exit code, stdout, stderr)."""
    parser = argparse.ArgumentParser(prog='ship-routing')
    sub = parser.add_subparsers(dest='command', required=True)
    batch_cli.add_parsers(sub)
    args = parser.parse_args(argv)
    out = io.StringIO()
    try:
        return args.func(args, out), out.getvalue()
    except ValueError as exc:              # as ship_routing.cli.main: exit code 2, the message
        return 2, str(exc)


def _scenario(folder, name, waves_file, departure='2026-01-15T00:00:00Z', spacing_nm=60):
    path = folder / name
    path.write_text('\n'.join([
        'name: %s' % name,
        'departure: %s' % departure,
        'from: {lat: %r, lon: %r}' % START,
        'to: {lat: %r, lon: %r}' % GOAL,
        'ship: {model: eq13}',
        'sea:',
        '  waves: {type: grib, path: %s}' % waves_file,
        'land: none',
        'solver: {spacing_nm: %d}' % spacing_nm, '']), encoding='utf-8')
    return path


def _calm_time_h(start=START, goal=GOAL, speed_kn=18.0):
    """Hours to sail the great circle (navigator's sphere) at speed_kn."""
    return s_to_h(sailings.great_circle(*start, *goal).distance_m / kn_to_ms(speed_kn))


@pytest.fixture(scope='module')
def storm(tmp_path_factory):
    """8 m head seas (from 090°T) everywhere until 30 h, calm from 36 h: WW3 GRIB2 layout."""
    folder = tmp_path_factory.mktemp('storm')
    lat = np.arange(50.0, 29.9, -1.0)
    lon = np.arange(306.0, 336.5, 1.0)
    steps = list(range(0, 121, 6))
    shape = (len(steps), lat.size, lon.size)
    hs = np.where(np.array(steps) < CALM_FROM_H, 8.0, 0.0)[:, None, None] * np.ones(shape)
    write_grib_waves(folder / 'storm.grib2', lat, lon, steps,
                     {'hs': hs, 'dir': np.full(shape, 90.0), 'tp': np.full(shape, 10.0)}, REF)
    return _scenario(folder, 'storm.yaml', 'storm.grib2', departure='2026-01-16T00:00:00Z')


# --------------------------------------------------------------------------
# sweep


def test_sweep_finds_the_first_departure_after_the_storm(storm, tmp_path):
    """Departures 0…60 h every 6 h: leaving at 36 h sails calm water, the great circle at 18 kn."""
    plot = tmp_path / 'sweep.png'
    code, text = run(['sweep', str(storm), '--from', '2026-01-15T00:00:00Z', '--to',
                      '2026-01-17T12:00:00Z', '--every-h', '6', '--serial', '--json',
                      '--plot', str(plot)])
    assert code == 0, text
    got = json.loads(text)
    assert tuple(got) == batch_cli.SWEEP_KEYS
    assert all(tuple(r) == batch_cli.SWEEP_ROW_KEYS for r in got['departures'])
    rows = got['departures']
    assert got['n_departures'] == len(rows) == 11 and got['n_planned'] == 11
    assert got['clock_utc'] == '2026-01-15T00:00:00Z'        # the GRIB2 reference time
    assert [r['departure_utc'] for r in rows[:3]] == [
        '2026-01-15T00:00:00Z', '2026-01-15T06:00:00Z', '2026-01-15T12:00:00Z']
    assert got['best_index'] == 6 and got['best_departure_utc'] == '2026-01-16T12:00:00Z'
    assert [r['best'] for r in rows] == [k == 6 for k in range(11)]
    calm = _calm_time_h()
    best = rows[6]
    assert best['travel_time_h'] == pytest.approx(calm, rel=2e-3)
    assert best['time_saved_h'] == pytest.approx(0.0, abs=0.01 * calm)
    assert best['max_hs_m'] == pytest.approx(0.0, abs=1e-3)
    arrival = dt.datetime(2026, 1, 16, 12, tzinfo=dt.timezone.utc) + dt.timedelta(
        hours=best['travel_time_h'])
    assert abs((arrival - dt.datetime.fromisoformat(best['arrival_utc'][:-1] + '+00:00'))
               .total_seconds()) <= 1.0
    # Earlier departures meet the 8 m head sea (18 - 0.45 x 26.2 ft = 6.2 kn) for a while.
    for k in range(6):
        assert rows[k]['travel_time_h'] > 1.05 * calm, k
        assert rows[k]['max_hs_m'] == pytest.approx(8.0, abs=1e-3), k
    assert rows[0]['travel_time_h'] > 30.0                      # 6.2 kn until 30 h
    for k in range(7, 11):                                      # as calm: equal, not better
        assert rows[k]['travel_time_h'] == pytest.approx(calm, rel=2e-3)
        assert rows[k]['travel_time_h'] >= best['travel_time_h']
    assert got['plot'] == str(plot) and plot.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_sweep_table_marks_the_best_departure(storm):
    code, text = run(['sweep', str(storm), '--from', '2026-01-16T06:00:00Z', '--to',
                      '2026-01-16T12:00:00Z', '--every-h', '6', '--serial'])
    assert code == 0, text
    lines = text.splitlines()
    marked = [line for line in lines if line.startswith('*  ')]
    assert len(marked) == 1 and '2026-01-16T12:00:00Z' in marked[0]
    assert any(line.startswith('* best departure 2026-01-16T12:00:00Z') for line in lines)


@pytest.mark.parametrize('options, option', [
    (['--from', '2026-01-16T00:00:00Z', '--to', '2026-01-15T00:00:00Z', '--every-h', '6'],
     '--to must not be before --from'),
    (['--from', '2026-01-15T00:00:00Z', '--to', '2026-01-16T00:00:00Z', '--every-h', '0'],
     '--every-h must be'),
    (['--from', '2026-01-15T00:00:00Z', '--to', '2026-01-16T00:00:00Z', '--every-h', '-3'],
     '--every-h must be'),
    (['--from', '2026-01-15T00:00:00Z', '--to', '2026-03-15T00:00:00Z', '--every-h', '1'],
     'more than 1000'),
    (['--from', '2026-01-15', '--to', '2026-01-16T00:00:00Z', '--every-h', '6'],
     '--from must give a time zone'),
    (['--from', 'tomorrow', '--to', '2026-01-16T00:00:00Z', '--every-h', '6'],
     '--from must be an ISO 8601 time'),
    (['--from', '2026-01-15T00:00:00Z', '--to', '2026-01-16T00:00:00Z', '--every-h', '6',
      '--workers', '0'], '--workers must be >= 1'),
    (['--from', '2026-01-15T00:00:00Z', '--to', '2026-01-16T00:00:00Z', '--every-h', '6',
      '--plot', 'sweep.jpg'], '--plot must name a .png file'),
])
def test_sweep_refuses_bad_options_naming_them(storm, options, option):
    code, message = run(['sweep', str(storm), '--serial'] + options
                        if '--workers' not in options else ['sweep', str(storm)] + options)
    assert code == 2 and option in message, message


def test_departure_times_include_both_ends_when_a_step_lands_on_the_last():
    t0 = dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)
    got = batch_cli.departure_times(t0, t0 + dt.timedelta(hours=216), 3.0)
    assert len(got) == 73 and got[-1] == t0 + dt.timedelta(hours=216)
    assert batch_cli.departure_times(t0, t0 + dt.timedelta(hours=10), 3.0)[-1] == \
        t0 + dt.timedelta(hours=9)
    assert batch_cli.departure_times(t0, t0, 6.0) == [t0]
    assert len(batch_cli.departure_times(t0, t0 + dt.timedelta(hours=999), 1.0)) == 1000
    with pytest.raises(ValueError, match='1001 departures, more than 1000'):
        batch_cli.departure_times(t0, t0 + dt.timedelta(hours=1000), 1.0)


def test_sweep_on_a_real_localcluster_equals_the_serial_sweep_bitwise(storm):
    """Two worker processes on loopback, started and stopped by the command."""
    pytest.importorskip('dask.distributed')
    argv = ['sweep', str(storm), '--from', '2026-01-15T18:00:00Z', '--to',
            '2026-01-16T12:00:00Z', '--every-h', '6', '--json']
    code_s, serial = run(argv + ['--serial'])
    code_d, dask = run(argv + ['--workers', '2'])
    assert code_s == code_d == 0, dask
    serial, dask = json.loads(serial), json.loads(dask)
    for got in (serial, dask):
        for row in got['departures']:
            row.pop('solve_ms')
    assert dask == serial                    # floats printed in full: bitwise the same
    assert serial['best_departure_utc'] == '2026-01-16T12:00:00Z'


# --------------------------------------------------------------------------
# ensemble

LAT_E = np.arange(46.0, 33.9, -0.25)
LON_E = np.arange(309.0, 333.01, 0.25)
STORM_LON = -39.0


def _storm_hs(*centre_lats, peak_m=10.0, sigma_nm=45.0):
    """Round storms of peak_m at (lat, 39°W), sigma_nm wide (max where they overlap)."""
    glon, glat = np.meshgrid(LON_E - 360.0, LAT_E)
    out = np.zeros(glat.shape)
    for lat in centre_lats:
        dy = (glat - lat) * 60.0
        dx = (glon - STORM_LON) * 60.0 * np.cos(np.radians(lat))
        out = np.maximum(out, peak_m * np.exp(-0.5 * (dx * dx + dy * dy) / sigma_nm ** 2))
    return out


@pytest.fixture(scope='module')
def members(tmp_path_factory):
    """Three members, a storm north of, on and south of the route; the control holds all three."""
    folder = tmp_path_factory.mktemp('ensemble')
    on = 40.2                               # the great circle's latitude at 39°W
    paths = {}
    for name, lats in (('north', (on + 1.0,)), ('centre', (on,)), ('south', (on - 1.0,)),
                       ('control', (on + 1.0, on, on - 1.0))):
        hs = _storm_hs(*lats)[None]
        paths[name] = folder / ('%s.grib2' % name)
        write_grib_waves(paths[name], LAT_E, LON_E, [0], {'hs': hs, 'dir': np.full(
            hs.shape, 90.0), 'tp': np.full(hs.shape, 10.0)}, REF)
    scenario = _scenario(folder, 'ensemble.yaml', 'control.grib2')
    return scenario, paths


def test_ensemble_worst_recommends_the_route_that_avoids_every_storm(members, tmp_path):
    scenario, paths = members
    plot = tmp_path / 'ensemble.png'
    code, text = run(['ensemble', str(scenario), '--objective', 'worst', '--serial', '--json',
                      '--plot', str(plot)] + sum((['--member', str(paths[n])] for n in
                                                  ('north', 'centre', 'south')), []))
    assert code == 0, text
    got = json.loads(text)
    assert tuple(got) == batch_cli.ENSEMBLE_KEYS
    assert all(tuple(r) == batch_cli.ENSEMBLE_ROUTE_KEYS for r in got['routes'])
    assert [m['name'] for m in got['members']] == ['north', 'centre', 'south']
    routes = {r['name']: r for r in got['routes']}
    assert list(routes) == ['north', 'centre', 'south', 'deterministic']
    assert got['recommended'] == 'deterministic' and routes['deterministic']['recommended']
    assert sum(r['recommended'] for r in routes.values()) == 1
    worst = routes['deterministic']['worst_h']
    for name in ('north', 'centre', 'south'):
        assert routes[name]['worst_h'] > worst * 1.005, name
    calm = _calm_time_h()
    assert calm < worst < 1.25 * calm            # round all three, at most a quarter longer
    for r in routes.values():                     # the statistics are those of times_h
        times = list(r['times_h'].values())
        assert list(r['times_h']) == ['north', 'centre', 'south']
        assert r['worst_h'] == max(times)
        assert r['mean_h'] == pytest.approx(np.mean(times), rel=1e-12)
        assert r['p90_h'] == pytest.approx(np.percentile(times, 90.0), rel=1e-12)
    # A member's own route through its own storm-free side is its fastest there.
    for name in ('north', 'centre', 'south'):
        own = routes[name]['times_h'][name]
        assert own == pytest.approx(routes[name]['travel_time_h'], rel=2e-3)
        assert all(own <= r['times_h'][name] * 1.002 for r in routes.values()), name
    assert plot.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_ensemble_refuses_no_member_and_names_repeated_files(members):
    scenario, paths = members
    code, message = run(['ensemble', str(scenario), '--serial'])
    assert code == 2 and '--member must name at least one' in message
    assert batch_cli.member_names(['a/m.grib2', 'b/m.grib2', 'deterministic.grib2']) == [
        'm', 'm#2', 'deterministic#2']


# --------------------------------------------------------------------------
# fleet

VOYAGES = [
    {'name': 'east', 'from': [40.0, -45.0], 'to': [40.0, -33.0],
     'departure': '2026-01-17T00:00:00Z', 'ship': 'eq13'},
    {'name': 'north', 'from': {'lat': 37.0, 'lon': -40.0}, 'to': {'lat': 43.0, 'lon': -38.0},
     'departure': '2026-01-17T06:00:00+01:00', 'ship': {'model': 'constant', 'speed_kn': 12}},
]


def _voyages_csv(path):
    with open(path, 'w', encoding='utf-8', newline='') as handle:
        writer = csv.writer(handle)
        writer.writerow(batch_cli.VOYAGE_CSV_COLUMNS)
        writer.writerow(['east', 40.0, -45.0, 40.0, -33.0, '2026-01-17T00:00:00Z', 'eq13', ''])
        writer.writerow(['north', 37.0, -40.0, 43.0, -38.0, '2026-01-17T05:00:00Z',
                         'constant', 12])
    return path


def test_fleet_exports_one_geojson_and_one_csv_for_all_voyages(storm, tmp_path):
    """Calm water after the storm: each voyage sails its great circle at its ship's speed."""
    import yaml
    voyages = tmp_path / 'fleet.yaml'
    voyages.write_text(yaml.safe_dump({'voyages': VOYAGES}), encoding='utf-8')
    geo, table = tmp_path / 'fleet.geojson', tmp_path / 'fleet.csv'
    code, text = run(['fleet', str(voyages), '--scenario', str(storm), '--serial', '--json',
                      '--export-geojson', str(geo), '--export-csv', str(table)])
    assert code == 0, text
    got = json.loads(text)
    assert tuple(got) == batch_cli.FLEET_KEYS
    assert all(tuple(v) == batch_cli.FLEET_VOYAGE_KEYS for v in got['voyages'])
    assert got['n_voyages'] == got['n_planned'] == 2
    east, north = got['voyages']
    assert north['departure_utc'] == '2026-01-17T05:00:00Z'
    assert east['ship'] == 'eq13' and north['ship'] == {'model': 'constant', 'speed_kn': 12}
    expect = {'east': _calm_time_h((40.0, -45.0), (40.0, -33.0), 18.0),
              'north': _calm_time_h((37.0, -40.0), (43.0, -38.0), 12.0)}
    for v in got['voyages']:
        assert v['travel_time_h'] == pytest.approx(expect[v['name']], rel=2e-3), v['name']
    collection = json.loads(geo.read_text(encoding='utf-8'))
    assert collection['type'] == 'FeatureCollection'
    assert [f['properties']['name'] for f in collection['features']] == ['east', 'north']
    assert all(f['geometry']['type'] == 'LineString' for f in collection['features'])
    first = collection['features'][1]['geometry']['coordinates']
    assert first[0] == pytest.approx([-40.0, 37.0], abs=1e-9)
    assert first[-1] == pytest.approx([-38.0, 43.0], abs=1e-9)
    with open(table, encoding='utf-8', newline='') as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0]) == ['name', 'index', 'lat_deg', 'lon_deg', 'x_m', 'y_m', 'eta_utc',
                             'elapsed_h', 'heading_true_deg', 'course_true_deg', 'sog_kn',
                             'speed_kn', 'power_kw', 'fuel_t', 'safety']
    assert [r['name'] for r in rows] == (['east'] * east['n_waypoints'] +
                                         ['north'] * north['n_waypoints'])
    last = [r for r in rows if r['name'] == 'north'][-1]
    assert float(last['elapsed_h']) == pytest.approx(north['travel_time_h'], rel=1e-12)
    assert last['eta_utc'] == north['arrival_utc']
    # The same voyages in CSV plan the same routes.
    code, again = run(['fleet', str(_voyages_csv(tmp_path / 'fleet.csv.in.csv')),
                       '--scenario', str(storm), '--serial', '--json'])
    assert code == 0
    again = json.loads(again)['voyages']
    for a, b in zip(again, got['voyages']):
        assert a['travel_time_h'] == b['travel_time_h'] and a['arrival_utc'] == b['arrival_utc']


def test_fleet_refuses_bad_voyages_naming_them(storm, tmp_path):
    import yaml
    cases = [
        (VOYAGES + VOYAGES[:1], 'voyage names must be unique'),
        ([dict(VOYAGES[0], ship='tanker')], "voyage 'east': ship.model must be one of"),
        ([dict(VOYAGES[0], to=[10.0, -33.0])], "voyage 'east': to 10°00.0'N"),
        ([dict(VOYAGES[0], departure='soon')], "voyage 'east': departure must be an ISO"),
        ([{'name': 'x', 'from': [40, -30]}], 'voyages[0] must have the keys'),
    ]
    for voyages, message in cases:
        path = tmp_path / 'bad.yaml'
        path.write_text(yaml.safe_dump(voyages), encoding='utf-8')
        code, text = run(['fleet', str(path), '--scenario', str(storm), '--serial'])
        assert code == 2 and message in text, (message, text)
    code, text = run(['fleet', str(tmp_path / 'bad.yaml'), '--scenario', str(storm),
                      '--serial', '--export-geojson', 'out.gpx'])
    assert code == 2 and '--export-geojson must name a .geojson or .json file' in text
    code, text = run(['fleet', str(tmp_path / 'bad.txt'), '--scenario', str(storm),
                      '--serial'])
    assert code == 2 and 'voyages file' in text


def test_a_scenario_without_files_sweeps_on_its_departure_clock(tmp_path):
    """No forecast files: t = 0 is the scenario's departure; a steady sea, equal times."""
    path = tmp_path / 'uniform.yaml'
    path.write_text('\n'.join([
        'departure: 2026-02-01T12:00:00Z',
        'from: {lat: 40.0, lon: -45.0}', 'to: {lat: 40.0, lon: -40.0}',
        'ship: {model: constant, speed_kn: 15}', 'land: none', '']), encoding='utf-8')
    code, text = run(['sweep', str(path), '--from', '2026-02-01T00:00:00Z', '--to',
                      '2026-02-02T00:00:00Z', '--every-h', '12', '--serial', '--json'])
    assert code == 0, text
    got = json.loads(text)
    assert got['clock_utc'] == '2026-02-01T12:00:00Z' and got['n_planned'] == 3
    expect = _calm_time_h((40.0, -45.0), (40.0, -40.0), 15.0)
    times = [r['travel_time_h'] for r in got['departures']]
    assert times == pytest.approx([expect] * 3, rel=1e-6) and got['best_index'] == 0
    assert [r['max_hs_m'] for r in got['departures']] == [None] * 3      # no waves


def test_mean_wave_height_averages_members_and_times():
    from ship_routing import batch
    from ship_routing.files import batch_report
    from ship_routing.sea.fields import WaveField
    x, y = np.array([0.0, 1e5, 2e5]), np.array([0.0, 1e5])
    ones = np.ones((2, y.size, x.size))

    def member(hs_by_time):
        hs = np.asarray(hs_by_time, dtype=float)[:, None, None] * ones
        return batch.SeaFields(waves=WaveField(x, y, hs, ones, 0 * ones, t=[0.0, 3600.0]))
    members = {'a': member([1.0, 3.0]), 'b': member([5.0, 5.0])}
    got = batch_report.mean_wave_height(members, x, y[:1], [0.0, 3600.0, 7200.0])
    # a: 1, 3, 3 (held after its last time); b: 5, 5, 5 -> mean 22 / 6
    assert got.shape == (1, 3) and got == pytest.approx(np.full((1, 3), 22.0 / 6.0), rel=1e-12)


def test_sweep_warns_of_departures_outside_the_forecast(storm):
    code, text = run(['sweep', str(storm), '--from', '2026-01-19T18:00:00Z', '--to',
                      '2026-01-20T06:00:00Z', '--every-h', '6', '--serial', '--json'])
    assert code == 0, text
    assert json.loads(text)['warnings'] == [
        'waves: 1 of the 3 departures are outside the forecast (valid 2026-01-15T00:00:00Z '
        'to 2026-01-20T00:00:00Z): the nearest slab is held']


def test_ensemble_takes_every_member_of_one_ens_file_as_of_separate_files(members):
    """An ECMWF ENS GRIB2 holding the three storms (number 1, 2, 3) plans as the three files."""
    from ship_routing.files import forecast_writer as fw
    scenario, paths = members
    on = 40.2
    hs = np.stack([_storm_hs(lat)[None].reshape(1, -1) for lat in (on + 1.0, on, on - 1.0)])
    ens = scenario.parent / 'ens.grib2'
    fw.write_grib_fields(ens, fw.regular_grid(LAT_E, LON_E), [0],
                         {'hs': hs, 'dir': np.full(hs.shape, 90.0),
                          'tp': np.full(hs.shape, 10.0)}, REF, centre='noaa', numbers=(1, 2, 3),
                         bits=24)
    code, text = run(['ensemble', str(scenario), '--objective', 'worst', '--serial', '--json',
                      '--member', str(ens)])
    assert code == 0, text
    got = json.loads(text)
    assert [m['name'] for m in got['members']] == ['ens:1', 'ens:2', 'ens:3']
    assert all(m['file'] == str(ens) for m in got['members'])
    code, text = run(['ensemble', str(scenario), '--objective', 'worst', '--serial', '--json']
                     + sum((['--member', str(paths[n])] for n in ('north', 'centre', 'south')),
                           []))
    assert code == 0, text
    apart = {r['name']: r for r in json.loads(text)['routes']}
    together = {r['name']: r for r in got['routes']}
    assert got['recommended'] == 'deterministic'
    for one, other in (('ens:1', 'north'), ('ens:2', 'centre'), ('ens:3', 'south'),
                       ('deterministic', 'deterministic')):
        assert together[one]['travel_time_h'] == pytest.approx(apart[other]['travel_time_h'],
                                                               rel=1e-6), one
        assert together[one]['worst_h'] == pytest.approx(apart[other]['worst_h'], rel=1e-6)
    # The scenario itself cannot plan from the file of three members without member: N.
    plain = _scenario(scenario.parent, 'plain.yaml', 'ens.grib2')
    code, message = run(['ensemble', str(plain), '--serial', '--member', str(ens)])
    assert code == 2 and 'holds 3 ensemble members (number = 1 to 3)' in message


FLEET = pathlib.Path(__file__).resolve().parent.parent / 'examples' / 'fleet.yaml'


def test_sweep_ensemble_fleet_pass_sea_over_land_cells_to_the_scenario(monkeypatch):
    """--sea-over-land-cells N reaches load_scenario from every batch command."""
    from ship_routing.files import scenario as scn
    seen = []

    def load(path, **kwargs):
        seen.append(kwargs['sea_over_land_cells'])
        raise ValueError('stop here')
    monkeypatch.setattr(scn, 'load_scenario', load)
    sc = 'scenario.yaml'
    for argv in (['sweep', sc, '--from', '2026-01-15T00:00:00Z', '--to', '2026-01-16T00:00:00Z',
                  '--every-h', '6'],
                 ['ensemble', sc, '--member', 'm.grib2'],
                 ['fleet', str(FLEET), '--scenario', sc]):
        assert run(argv + ['--sea-over-land-cells', '1'])[0] == 2
    assert seen == [1, 1, 1]


def _safety_scenario(folder):
    """10°N 30°W -> 20°W at 20 kn, L = 100 m, 3 m following seas, surf-riding avoid, an ECA."""
    zone = folder / 'eca.geojson'
    zone.write_text(json.dumps({'type': 'Feature', 'properties': {'name': 'ECA'},
                                'geometry': {'type': 'Polygon', 'coordinates': [
                                    [[-26, 8], [-24, 8], [-24, 12], [-26, 12], [-26, 8]]]}}))
    path = folder / 'safety.yaml'
    path.write_text('\n'.join([
        'departure: 2026-01-15T00:00:00Z',
        'from: {lat: 10.0, lon: -30.0}', 'to: {lat: 10.0, lon: -20.0}',
        'ship: {model: constant, speed_kn: 20, length_m: 100}',
        'sea: {waves: {type: uniform, hs_m: 3, from_deg: 270, period_s: 10}}',
        'land: none', 'safety: {surf_riding: avoid}',
        'zones: [{file: eca.geojson, penalty_h_per_nm: 0.002}]', '']), encoding='utf-8')
    return path


def _check_safety(row, avoided):
    """
    Check a row's safety against its known answer.

    Every leg slowed from 20 kn to the surf-riding limit 1.8·√100/cos(180° − α) costs
    its time less its time at 20 kn: in all travel time − distance/20.  A ship not
    slowed crosses the ECA (2° of longitude at 10°N: about 118 n mi inside) at
    0.002 h/n mi (0.24 h, cheaper than any detour at 20 kn); the slowed one, which
    makes 18 kn good eastward on any heading within 25° of the stern, may go round
    or cross; either way it pays the rate times its n mi inside.
    """
    s = row['safety']
    if avoided:
        assert s['avoided'] >= 1 and s['warnings'] == 0
        assert s['avoided_cost_h'] == pytest.approx(
            row['travel_time_h'] - row['distance_nm'] / 20.0, rel=1e-4)
        head = 'avoided %d (+%.2f h), ECA ' % (s['avoided'], s['avoided_cost_h'])
        assert s['text'].startswith(head)
    else:
        assert s['avoided'] == 0 and s['avoided_cost_h'] == 0.0
    (zone,) = s['zones']
    assert zone['zone'] == 'ECA'
    if not avoided:
        assert zone['inside_nm'] == pytest.approx(118.2, abs=0.5)
    assert zone['paid_h'] == pytest.approx(0.002 * zone['inside_nm'], rel=1e-12)


def test_sweep_and_fleet_report_what_each_safety_rule_and_zone_cost(tmp_path):
    """The safety column and key: avoid events and their cost, each penalty zone's hours."""
    scenario = _safety_scenario(tmp_path)
    code, text = run(['sweep', str(scenario), '--from', '2026-01-15T00:00:00Z', '--to',
                      '2026-01-15T12:00:00Z', '--every-h', '12', '--serial', '--json'])
    assert code == 0, text
    rows = json.loads(text)['departures']
    assert len(rows) == 2
    for row in rows:
        _check_safety(row, avoided=True)
        # About 18 kn made good east (the limit dead astern) over 591 n mi, not 20 kn.
        assert row['travel_time_h'] == pytest.approx(590.9 / 18.0, rel=0.01)
    code, text = run(['sweep', str(scenario), '--from', '2026-01-15T00:00:00Z', '--to',
                      '2026-01-15T00:00:00Z', '--every-h', '1', '--serial'])
    assert 'safety' in text and 'avoided ' in text and 'ECA 0.' in text
    assert 'hours paid in each penalty zone' in text
    # A fleet: the scenario's ship (L = 100 m) is slowed; a 400 m ship (limit 36 kn) is not.
    voyages = tmp_path / 'voyages.yaml'
    ship = {'model': 'constant', 'speed_kn': 20}
    voyages.write_text(json.dumps([
        {'name': 'small', 'from': [10.0, -30.0], 'to': [10.0, -20.0],
         'departure': '2026-01-15T00:00:00Z', 'ship': ship},
        {'name': 'large', 'from': [10.0, -30.0], 'to': [10.0, -20.0],
         'departure': '2026-01-15T00:00:00Z', 'ship': dict(ship, length_m=400)}]))
    geojson, table = tmp_path / 'fleet.geojson', tmp_path / 'fleet.csv'
    code, text = run(['fleet', str(voyages), '--scenario', str(scenario), '--serial', '--json',
                      '--export-geojson', str(geojson), '--export-csv', str(table)])
    assert code == 0, text
    small, large = json.loads(text)['voyages']
    _check_safety(small, avoided=True)
    _check_safety(large, avoided=False)
    assert large['travel_time_h'] < small['travel_time_h']
    features = json.loads(geojson.read_text())['features']
    route = [f for f in features if f['geometry']['type'] == 'LineString']
    got = [f['properties']['safety']['avoided'] for f in route]
    assert got == [small['safety']['avoided'], 0]
    cells = list(csv.DictReader(io.StringIO(table.read_text())))
    noted = [r for r in cells if r['name'] == 'small' and r['safety']]
    assert len(noted) == small['safety']['avoided']
    assert all(r['safety'].startswith('avoided surf riding: slowed 20.0 -> ') for r in noted)
    assert not any(r['safety'] for r in cells if r['name'] == 'large')


def test_ensemble_routes_carry_their_safety_in_their_own_sea(tmp_path):
    """Each member route's safety, judged in the member it was planned in (as the sweep's)."""
    from ship_routing import batch
    from ship_routing.files.scenario import load_scenario
    sc = load_scenario(_safety_scenario(tmp_path))
    seas = {'a': batch_cli.fields_of(sc), 'b': batch_cli.fields_of(sc)}
    result = batch.ensemble(sc.ship, seas, sc.start_xy, sc.goal_xy, batch_cli.settings_of(sc),
                            departure_time_s=0.0, serial=True)
    summary = batch_cli.ensemble_summary(sc, sc, result, {'a': 'a', 'b': 'b'}, 0.0, seas)
    for row in summary['routes']:
        route = result.outcomes[row['name']].route
        _check_safety(dict(row, distance_nm=route.distance_m / 1852.0), avoided=True)
    text = batch_cli.ensemble_text(summary)
    assert 'safety' in text and 'Each route in its own forecast.' in text
    assert batch_cli.ensemble_summary(sc, sc, result, {'a': 'a', 'b': 'b'},
                                      0.0)['routes'][0]['safety'] is None


def test_fleet_and_plan_agree_on_the_same_scenario(storm, tmp_path):
    """The scenario's own voyage as a fleet of one: the same route and time as ``plan``."""
    import yaml
    from ship_routing import cli
    voyages = tmp_path / 'one.yaml'
    voyages.write_text(yaml.safe_dump({'voyages': [{
        'name': 'same', 'from': {'lat': START[0], 'lon': START[1]},
        'to': {'lat': GOAL[0], 'lon': GOAL[1]}, 'departure': '2026-01-16T00:00:00Z',
        'ship': 'eq13'}]}), encoding='utf-8')
    code, text = run(['fleet', str(voyages), '--scenario', str(storm), '--serial', '--json'])
    assert code == 0, text
    (fleet,) = json.loads(text)['voyages']
    out = io.StringIO()
    assert cli.main(['plan', str(storm), '--json'], out) == 0
    plan = json.loads(out.getvalue())
    assert fleet['travel_time_h'] == pytest.approx(plan['travel_time_h'], rel=1e-12)
    assert fleet['arrival_utc'] == plan['arrival_utc']
    assert fleet['distance_nm'] == pytest.approx(plan['distance_nm'], rel=1e-12)
    # The storm makes the route leave the great circle: a real plan, not a trivial one.
    assert abs(plan['max_displacement_nm']) > 1.0

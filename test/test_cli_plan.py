# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""``ship-routing plan`` and ``hamilton --export``: report, JSON and files (SPEC §7)."""

import csv
import datetime as dt
import io
import json
import math
import pathlib
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from ship_routing import cli, units
from ship_routing.files import export

EXAMPLE = str(pathlib.Path(__file__).resolve().parent.parent / 'examples'
              / 'north_pacific.yaml')
GPX = '{%s}' % export.GPX_NS
#: The documented keys of ``plan --json``: changing them breaks scripts.
STABLE_KEYS = ['scenario', 'source', 'from', 'to', 'departure_utc', 'arrival_utc',
               'travel_time_h', 'great_circle_time_h', 'time_saved_h', 'distance_nm',
               'earth_distance_nm', 'great_circle_nm', 'great_circle_course_true_deg',
               'max_displacement_nm', 'initial_heading_true_deg', 'case', 'method',
               'converged', 'feasible', 'message', 'solve_ms', 'n_waypoints', 'waypoints',
               'exports', 'plot', 'notes', 'warnings', 'objective', 'arrive_by_utc',
               'late_h', 'earliest_arrival_h', 'fuel_t', 'co2_t', 'mean_speed_kn',
               'mean_power_kw', 'eta_window_utc', 'wait_h', 'safety', 'explain']
STABLE_WAYPOINT_KEYS = ['index', 'lat_deg', 'lon_deg', 'x_m', 'y_m', 'elapsed_h', 'eta_utc',
                        'heading_true_deg', 'course_true_deg', 'sog_kn', 'speed_kn',
                        'power_kw', 'fuel_t', 'safety']


def run(argv):
    """Run the command in-process; return (exit code, stdout text)."""
    out = io.StringIO()
    code = cli.main(argv, out=out)
    return code, out.getvalue()


@pytest.fixture(scope='module')
def planned(tmp_path_factory):
    """Plan the example once with --json and every export format."""
    folder = tmp_path_factory.mktemp('plan')
    files = [folder / 'route.gpx', folder / 'route.geojson', folder / 'route.csv']
    argv = ['plan', EXAMPLE, '--json']
    for path in files:
        argv += ['--export', str(path)]
    code, text = run(argv)
    return code, json.loads(text), files


def test_plan_json_keys_are_stable(planned):
    """The keys, their order and the waypoint keys are the documented ones."""
    code, got, _ = planned
    assert code == 0
    assert list(got) == STABLE_KEYS == list(cli.PLAN_KEYS)
    assert list(got['waypoints'][0]) == STABLE_WAYPOINT_KEYS == list(cli.WAYPOINT_KEYS)
    assert len(got['waypoints']) == got['n_waypoints']


def test_plan_json_numbers_agree(planned):
    """SPEC §2.3 great circle; time saved = GC − route; arrival = departure + travel time."""
    _, got, _ = planned
    assert got['great_circle_nm'] == pytest.approx(4113.3, abs=0.05)
    assert got['great_circle_course_true_deg'] == pytest.approx(47.6, abs=0.05)
    assert got['converged'] and got['feasible'] and got['case'] == 2
    assert got['time_saved_h'] == pytest.approx(
        got['great_circle_time_h'] - got['travel_time_h'], abs=1e-9)
    # The headline numbers of the example (README): 230.40 h, 128.04 h saved, −382.1 n mi
    # (to starboard: south of the great circle, away from the storm's head seas).
    assert got['travel_time_h'] == pytest.approx(230.40, abs=0.05)
    assert got['time_saved_h'] == pytest.approx(128.04, abs=0.1)
    assert got['max_displacement_nm'] == pytest.approx(-382.1, abs=1.0)
    departure = dt.datetime.fromisoformat(got['departure_utc'].replace('Z', '+00:00'))
    arrival = dt.datetime.fromisoformat(got['arrival_utc'].replace('Z', '+00:00'))
    assert got['departure_utc'] == '2026-01-15T00:00:00Z'
    assert (arrival - departure).total_seconds() == pytest.approx(
        units.h_to_s(got['travel_time_h']), abs=0.5)
    first, last = got['waypoints'][0], got['waypoints'][-1]
    assert [first['lat_deg'], first['lon_deg']] == pytest.approx([35.0, 140.5], abs=1e-9)
    assert [last['lat_deg'], last['lon_deg']] == pytest.approx([46.333333, -124.5], abs=1e-9)
    assert last['eta_utc'] == got['arrival_utc'] and last['sog_kn'] is None
    assert got['initial_heading_true_deg'] == first['heading_true_deg']
    # Distances computed here on the navigator's sphere (1' = 1 n mi) by the haversine
    # formula: the great circle, and the sum of the great-circle legs between the waypoints.
    lat = np.radians([w['lat_deg'] for w in got['waypoints']])
    lon = np.radians([w['lon_deg'] for w in got['waypoints']])
    arc = 2.0 * np.arcsin(np.sqrt(np.sin(0.5 * np.diff(lat)) ** 2 + np.cos(lat[:-1])
                                  * np.cos(lat[1:]) * np.sin(0.5 * np.diff(lon)) ** 2))
    minutes = np.degrees(arc) * 60.0
    assert got['earth_distance_nm'] == pytest.approx(float(np.sum(minutes)), rel=1e-12)
    a1, a2 = np.radians([35.0, 46.333333])
    dlon = np.radians(-124.5 - 140.5)
    gc = 2.0 * math.asin(math.sqrt(math.sin(0.5 * (a2 - a1)) ** 2 + math.cos(a1)
                                   * math.cos(a2) * math.sin(0.5 * dlon) ** 2))
    assert got['great_circle_nm'] == pytest.approx(math.degrees(gc) * 60.0, rel=1e-12)
    course = math.atan2(math.sin(dlon) * math.cos(a2), math.cos(a1) * math.sin(a2)
                        - math.sin(a1) * math.cos(a2) * math.cos(dlon))
    assert got['great_circle_course_true_deg'] == pytest.approx(
        math.degrees(course) % 360.0, abs=1e-9)
    # The solver's length (chart lengths / scale) is the earth's to the discretisation of
    # 60 n mi legs (measured 1.3e-5); the detour south is 107 n mi longer than the circle.
    assert got['distance_nm'] == pytest.approx(got['earth_distance_nm'], rel=1e-4)
    assert got['earth_distance_nm'] - got['great_circle_nm'] == pytest.approx(107.06, abs=0.5)


def test_plan_exports_every_format(planned):
    """The GPX, GeoJSON and CSV written carry every waypoint of the JSON."""
    _, got, (gpx, geojson, csv_path) = planned
    assert got['exports'] == [str(gpx), str(geojson), str(csv_path)]
    wps = got['waypoints']
    pts = ET.parse(gpx).getroot().find(GPX + 'rte').findall(GPX + 'rtept')
    assert len(pts) == len(wps)
    np.testing.assert_allclose([float(p.get('lat')) for p in pts],
                               [w['lat_deg'] for w in wps], atol=1e-12)
    features = json.loads(geojson.read_text(encoding='utf-8'))['features']
    assert features[0]['properties']['time_saved_h'] == pytest.approx(got['time_saved_h'])
    assert [f['geometry']['coordinates'] for f in features[1:]] == \
        [[w['lon_deg'], w['lat_deg']] for w in wps]
    rows = list(csv.DictReader(io.StringIO(csv_path.read_text(encoding='utf-8'))))
    assert [r['eta_utc'] for r in rows] == [w['eta_utc'] for w in wps]


def test_plan_report_reads_like_a_navigators(tmp_path):
    """The text report: times, time saved, displacement, °T, UTC and a short table."""
    png = tmp_path / 'route.png'
    code, text = run(['plan', EXAMPLE, '--plot', str(png)])
    assert code == 0
    for phrase in ('minimum-time route', 'great circle', 'time saved', 'largest displacement',
                   'first course to steer', '°T', 'Departure 2026-01-15T00:00:00Z',
                   'steer °T', 'SOG kn', "46°20.0'N 124°30.0'W", 'Picture written'):
        assert phrase in text, phrase
    table = text.split('Waypoints')[1].splitlines()[3:]
    table = [line for line in table if line[:3].strip().isdigit()]
    assert 2 <= len(table) <= cli.PLAN_TABLE_ROWS + 1
    every, n = (int(v) for v in re.search(r'every (\d+) of (\d+)', text).groups())
    assert [int(line.split()[0]) for line in table[:-1]] == list(range(0, n - 1, every))
    assert table[-1].split()[0] == str(n - 1)  # the arrival is always printed
    assert png.stat().st_size > 10000


def test_plan_every_thins_the_table():
    """--every 20 prints waypoints 0, 20, 40, 60 and the arrival."""
    code, text = run(['plan', EXAMPLE, '--every', '20'])
    assert code == 0
    rows = [line.split()[0] for line in text.splitlines()
            if line[:3].strip().isdigit() and "'N" in line]
    assert rows[:4] == ['0', '20', '40', '60'] and len(rows) == 5


def test_plan_refuses_an_unknown_export_extension_before_solving(tmp_path, capsys):
    """Exit 2 and the path named; no solve, no file."""
    path = tmp_path / 'route.kml'
    code, text = run(['plan', EXAMPLE, '--export', str(path)])
    assert code == 2 and text == '' and not path.exists()
    assert 'route.kml' in capsys.readouterr().err


def test_plan_reports_a_bad_scenario_by_key(tmp_path, capsys):
    """A scenario error names the key path and value on stderr, exit 2."""
    bad = tmp_path / 'bad.yaml'
    bad.write_text('departure: 2026-01-15T00:00:00Z\nfrom: [35, 140.5]\nto: [46, -124]\n'
                   'ship: {model: eq13}\nsea: {waves: {type: uniform, hs_m: -1, '
                   'from_deg: 0}}\n', encoding='utf-8')
    code, _ = run(['plan', str(bad)])
    assert code == 2
    assert 'sea.waves.hs_m must be >= 0, got -1' in capsys.readouterr().err


def test_hamilton_refuses_gpx_without_an_origin(tmp_path, capsys):
    """The benchmark chart has no place on the earth until --origin gives one."""
    code, _ = run(['hamilton', '--hmax', '0', '--export', str(tmp_path / 'r.geojson')])
    assert code == 2 and '--origin' in capsys.readouterr().err
    assert not (tmp_path / 'r.geojson').exists()


def test_hamilton_exports_the_last_hmax_on_its_placed_chart(tmp_path):
    """--origin puts the departure there; ETAs from --departure; headings in °T on that chart."""
    gpx, table = tmp_path / 'r.gpx', tmp_path / 'r.csv'
    code, text = run(['hamilton', '--hmax', '5', '0', '--origin', '40', '-150',
                      '--departure', '2026-01-15T00:00:00Z', '--export', str(gpx),
                      '--export', str(table)])
    assert code == 0 and 'Route of Hmax 0 ft written to' in text
    rows = list(csv.DictReader(io.StringIO(table.read_text(encoding='utf-8'))))
    assert len(rows) == 81  # 4800 n mi in 60 n mi legs
    assert (float(rows[0]['lat_deg']), float(rows[0]['lon_deg'])) == \
        pytest.approx((40.0, -150.0), abs=1e-9)
    # Hmax 0 (the last one): calm water, the straight chart line y = 0 at 18 kn.
    chart = cli.hamilton_chart((40.0, -150.0))
    lat, lon = chart.to_geographic(units.nm_to_m(4800.0), 0.0)
    assert (float(rows[-1]['lat_deg']), float(rows[-1]['lon_deg'])) == \
        pytest.approx((lat, lon), abs=1e-9)
    assert float(rows[0]['heading_true_deg']) == pytest.approx(90.0, abs=1e-6)
    assert float(rows[40]['heading_true_deg']) == pytest.approx(
        chart.yaw_to_true_deg(0.0, float(rows[40]['lat_deg']), float(rows[40]['lon_deg'])),
        abs=1e-6)
    assert rows[-1]['eta_utc'] == '2026-01-26T02:40:00Z'  # 4800 / 18 = 266 h 40 min
    assert len(ET.parse(gpx).getroot().find(GPX + 'rte').findall(GPX + 'rtept')) == 81


def test_hamilton_csv_export_needs_no_origin(tmp_path):
    """CSV without --origin: chart metres and directions on the chart's axes."""
    path = tmp_path / 'r.csv'
    code, text = run(['hamilton', '--hmax', '0', '--json', '--export', str(path)])
    assert code == 0 and json.loads(text)[0]['hmax_ft'] == 0.0
    row = next(csv.DictReader(io.StringIO(path.read_text(encoding='utf-8'))))
    assert row['lat_deg'] == '' and row['eta_utc'] == ''
    assert float(row['heading_true_deg']) == pytest.approx(90.0, abs=1e-9)


def test_plan_without_a_navigable_route_exits_1_and_exports_nothing(tmp_path):
    """A current faster than the ship: exit 1, null times, no file for chart software."""
    sc = tmp_path / 'adverse.yaml'
    sc.write_text('departure: 2026-01-15T00:00:00Z\nfrom: [35, 140.5]\nto: [46.3, -124.5]\n'
                  'ship: {model: constant, speed_kn: 5}\nsolver: {spacing_nm: 800}\n'
                  'sea: {currents: {type: uniform, set_deg: 270, drift_kn: 8}}\n',
                  encoding='utf-8')
    gpx = tmp_path / 'r.gpx'
    code, text = run(['plan', str(sc), '--json', '--export', str(gpx)])
    got = json.loads(text)
    assert code == 1 and not got['feasible'] and not gpx.exists()
    assert got['travel_time_h'] is None and got['arrival_utc'] is None and got['exports'] == []


def test_plan_sea_over_land_cells_reaches_the_scenario_and_is_checked(monkeypatch, capsys):
    """--sea-over-land-cells N replaces sea.sea_over_land_cells; a bad N exits 2 by name."""
    from ship_routing.files import scenario as scn
    seen = {}

    def load(path, **kwargs):
        seen.update(kwargs)
        raise ValueError('stop here')
    monkeypatch.setattr(scn, 'load_scenario', load)
    code, _ = run(['plan', EXAMPLE, '--sea-over-land-cells', '0'])
    assert code == 2 and seen['sea_over_land_cells'] == 0
    code, _ = run(['plan', EXAMPLE])
    assert seen['sea_over_land_cells'] is None                     # the scenario's own
    for bad in ('-1', '51', 'x'):
        with pytest.raises(SystemExit) as stop:
            run(['plan', EXAMPLE, '--sea-over-land-cells', bad])
        assert stop.value.code == 2
        assert '--sea-over-land-cells must' in capsys.readouterr().err

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Route export: navigator waypoints, GPX 1.1, GeoJSON and CSV (SPEC §7)."""

import csv
import datetime as dt
import io
import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from ship_routing import units
from ship_routing.files import export
from ship_routing.files.scenario import scenario_from_dict
from ship_routing.geo import sailings
from ship_routing.solve.route import Route

GPX = '{%s}' % export.GPX_NS
EXT = '{%s}' % export.GPX_EXTENSIONS_NS
DEPARTURE = dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)


@pytest.fixture(scope='module')
def planned():
    """Plan a crossing (400 n mi legs) with a beam current, so that heading ≠ course."""
    sc = scenario_from_dict({
        'departure': '2026-01-15T00:00:00Z',
        'from': {'lat': 35.0, 'lon': 140.5}, 'to': {'lat': 46.333333, 'lon': -124.5},
        'ship': {'model': 'constant', 'speed_kn': 15.0},
        'sea': {'currents': {'type': 'uniform', 'set_deg': 180.0, 'drift_kn': 2.0}},
        'solver': {'spacing_nm': 400.0},
    })
    route = sc.plan()
    return sc, route, export.route_waypoints(route, sc.chart, sc.departure_utc)


def test_waypoints_are_the_chart_inverse_of_the_route(planned):
    """Positions are chart.to_geographic of route.xy; ETAs are departure + eta_s."""
    sc, route, wps = planned
    lat, lon = sc.chart.to_geographic(route.xy[:, 0], route.xy[:, 1])
    assert [w.index for w in wps] == list(range(len(route.xy)))
    np.testing.assert_allclose([w.lat_deg for w in wps], lat, rtol=0, atol=1e-12)
    np.testing.assert_allclose([w.lon_deg for w in wps], lon, rtol=0, atol=1e-12)
    assert wps[0].lat_deg == pytest.approx(35.0, abs=1e-9)
    assert wps[-1].lon_deg == pytest.approx(-124.5, abs=1e-9)
    for w, eta_s in zip(wps, route.eta_s):
        assert (w.eta_utc - DEPARTURE).total_seconds() == pytest.approx(eta_s, abs=1e-5)
        assert w.elapsed_h == pytest.approx(eta_s / 3600.0, rel=1e-12)
    assert wps[-1].eta_utc.tzinfo is dt.timezone.utc


def test_headings_are_degrees_true_with_meridian_convergence(planned):
    """°T = chart.yaw_to_true_deg at each waypoint, which is not the flat 90° − yaw."""
    sc, route, wps = planned
    lat = np.array([w.lat_deg for w in wps[:-1]])
    lon = np.array([w.lon_deg for w in wps[:-1]])
    want_heading = sc.chart.yaw_to_true_deg(route.heading[:-1], lat, lon)
    want_course = sc.chart.yaw_to_true_deg(route.course[:-1], lat, lon)
    np.testing.assert_allclose([w.heading_true_deg for w in wps[:-1]], want_heading, atol=1e-12)
    np.testing.assert_allclose([w.course_true_deg for w in wps[:-1]], want_course, atol=1e-12)
    # Independent check: the course made good is the leg's initial great-circle course
    # (a chart-straight 400 n mi leg of a conformal chart is within a fraction of a degree).
    leg = sailings.great_circle(lat, lon, [w.lat_deg for w in wps[1:]],
                                [w.lon_deg for w in wps[1:]])
    diff = (np.array(want_course) - leg.initial_course_deg + 180.0) % 360.0 - 180.0
    assert np.max(np.abs(diff)) < 0.5
    # The convergence is large at the ends of a trans-Pacific chart (~35°): it is applied.
    flat = units.yaw_to_true_deg(route.course[:-1])
    assert np.max(np.abs((flat - want_course + 180.0) % 360.0 - 180.0)) > 20.0
    # A current setting south: the ship steers into it, north of its eastbound course
    # made good, i.e. a smaller true heading.
    assert all(w.heading_true_deg < w.course_true_deg for w in wps[:-1])


def test_speeds_are_knots_on_the_leg_and_the_arrival_has_no_leg(planned):
    """sog_kn = ms_to_kn(ground_speed_ms) of the leg leaving; the last waypoint has None."""
    _, route, wps = planned
    np.testing.assert_allclose([w.sog_kn for w in wps[:-1]],
                               route.ground_speed_ms / units.KN_MS, rtol=1e-12)
    last = wps[-1]
    assert (last.heading_true_deg, last.course_true_deg, last.sog_kn) == (None, None, None)


def test_gpx_parses_with_one_rtept_per_waypoint(planned):
    """GPX 1.1: rtept lat/lon to 1e-9°, monotonic times, navigation values in extensions."""
    sc, route, wps = planned
    root = ET.fromstring(export.to_gpx(wps, 'Test crossing'))
    assert root.tag == GPX + 'gpx' and root.get('version') == '1.1'
    rte = root.find(GPX + 'rte')
    assert rte.find(GPX + 'name').text == 'Test crossing'
    pts = rte.findall(GPX + 'rtept')
    assert len(pts) == len(route.xy)
    lat, lon = sc.chart.to_geographic(route.xy[:, 0], route.xy[:, 1])
    np.testing.assert_allclose([float(p.get('lat')) for p in pts], lat, rtol=0, atol=1e-9)
    np.testing.assert_allclose([float(p.get('lon')) for p in pts], lon, rtol=0, atol=1e-9)
    times = [dt.datetime.fromisoformat(p.find(GPX + 'time').text.replace('Z', '+00:00'))
             for p in pts]
    assert all(b > a for a, b in zip(times, times[1:]))
    assert times[0] == DEPARTURE
    assert abs((times[-1] - DEPARTURE).total_seconds() - route.travel_time_s) <= 0.5
    # GPX 1.1 schema order inside rtept: time, name, desc, extensions.
    assert [c.tag for c in pts[0]] == [GPX + 'time', GPX + 'name', GPX + 'desc',
                                       GPX + 'extensions']
    heading = [float(p.find(GPX + 'extensions').find(EXT + 'heading_true_deg').text)
               for p in pts[:-1]]
    np.testing.assert_allclose(heading, [w.heading_true_deg for w in wps[:-1]], atol=1e-12)
    assert pts[-1].find(GPX + 'extensions').find(EXT + 'sog_kn') is None
    assert '°T' in pts[0].find(GPX + 'desc').text


def test_geojson_is_lon_lat_and_cut_at_the_antimeridian(planned):
    """RFC 7946: [lon, lat]; a Pacific crossing is a MultiLineString cut at ±180°."""
    _, route, wps = planned
    doc = json.loads(json.dumps(export.to_geojson(wps, 'x', {'case': 2})))
    assert doc['type'] == 'FeatureCollection'
    line, points = doc['features'][0], doc['features'][1:]
    assert line['properties']['case'] == 2 and line['properties']['kind'] == 'route'
    assert len(points) == len(wps)
    for feature, w in zip(points, wps):
        assert feature['geometry'] == {'type': 'Point', 'coordinates': [w.lon_deg, w.lat_deg]}
        assert feature['properties']['eta_utc'] == export.iso_utc(w.eta_utc)
    geom = line['geometry']
    assert geom['type'] == 'MultiLineString' and len(geom['coordinates']) == 2
    west, east = geom['coordinates']
    assert west[-1][0] == 180.0 and east[0][0] == -180.0
    assert west[-1][1] == east[0][1]
    # The cut latitude lies between the two waypoints either side of the antimeridian.
    assert min(west[-2][1], east[1][1]) <= west[-1][1] <= max(west[-2][1], east[1][1])
    assert len(west) + len(east) == len(wps) + 2


def test_geojson_linestring_without_crossing():
    """A route that stays on one side of ±180° is one LineString of [lon, lat]."""
    wps = [export.Waypoint(i, 40.0 + i, -10.0 + i, 0.0, 0.0, float(i), None, 45.0, 45.0, 10.0)
           for i in range(3)]
    geom = export.to_geojson(wps)['features'][0]['geometry']
    assert geom == {'type': 'LineString',
                    'coordinates': [[-10.0, 40.0], [-9.0, 41.0], [-8.0, 42.0]]}


def test_csv_round_trips_through_dictreader(planned):
    """Header = CSV_COLUMNS (units in the names); values back to full precision."""
    _, route, wps = planned
    rows = list(csv.DictReader(io.StringIO(export.to_csv(wps))))
    assert tuple(rows[0]) == export.CSV_COLUMNS
    assert len(rows) == len(wps)
    for row, w in zip(rows, wps):
        assert int(row['index']) == w.index
        assert float(row['lat_deg']) == w.lat_deg and float(row['lon_deg']) == w.lon_deg
        assert row['eta_utc'] == export.iso_utc(w.eta_utc)
    assert float(rows[0]['heading_true_deg']) == wps[0].heading_true_deg
    assert float(rows[1]['sog_kn']) == wps[1].sog_kn
    assert rows[-1]['heading_true_deg'] == '' and rows[-1]['sog_kn'] == ''


@pytest.mark.parametrize('name, fmt', [('r.gpx', 'gpx'), ('r.GPX', 'gpx'),
                                       ('r.geojson', 'geojson'), ('r.json', 'geojson'),
                                       ('r.csv', 'csv')])
def test_write_route_chooses_the_format_from_the_extension(planned, tmp_path, name, fmt):
    """The file written parses as the format its extension names."""
    _, _, wps = planned
    path = tmp_path / name
    assert export.write_route(path, wps, name='r') == fmt
    text = path.read_text(encoding='utf-8')
    if fmt == 'gpx':
        assert len(ET.fromstring(text).find(GPX + 'rte').findall(GPX + 'rtept')) == len(wps)
    elif fmt == 'geojson':
        assert len(json.loads(text)['features']) == len(wps) + 1
    else:
        assert len(list(csv.DictReader(io.StringIO(text)))) == len(wps)


def test_unknown_extension_is_refused_naming_the_path(planned, tmp_path):
    """Refuse it with a ValueError naming the file and the extension; write nothing."""
    _, _, wps = planned
    path = tmp_path / 'route.kml'
    with pytest.raises(ValueError, match=r'route\.kml.*\.kml'):
        export.write_route(path, wps)
    assert not path.exists()
    with pytest.raises(ValueError, match='fmt'):
        export.write_route(tmp_path / 'r.gpx', wps, fmt='kml')


def test_without_a_chart_only_csv_can_be_written(planned):
    """No chart: positions None, directions on the chart axes; GPX/GeoJSON refuse."""
    _, route, _ = planned
    wps = export.route_waypoints(route)
    assert wps[0].lat_deg is None and wps[0].eta_utc is None
    assert wps[0].heading_true_deg == pytest.approx(units.yaw_to_true_deg(route.heading[0]))
    with pytest.raises(ValueError, match='latitude'):
        export.to_gpx(wps)
    with pytest.raises(ValueError, match='latitude'):
        export.to_geojson(wps)
    row = next(csv.DictReader(io.StringIO(export.to_csv(wps))))
    assert row['lat_deg'] == '' and float(row['x_m']) == route.xy[0, 0]


def test_infinite_eta_has_no_utc_time():
    """An infeasible route (travel time inf) keeps eta None; JSON writes null, not inf."""
    xy = np.array([[0.0, 0.0], [1000.0, 0.0]])
    z = np.zeros(2)
    route = Route(xy=xy, along_m=xy[:, 0], offset_m=z, eta_s=np.array([0.0, math.inf]),
                  heading=z, course=z, ground_speed_ms=np.zeros(1), travel_time_s=math.inf,
                  great_circle_time_s=math.inf, max_displacement_m=0.0, distance_m=1000.0,
                  sweeps=0, converged=False, feasible=False, success=False, message='',
                  residuals=np.zeros(0), case=2, method='fast')
    wps = export.route_waypoints(route, None, DEPARTURE)
    assert wps[1].eta_utc is None and wps[1].elapsed_h == math.inf
    assert 'null' in json.dumps(wps[1].to_dict()).replace('Infinity', 'null')


@pytest.mark.parametrize('text, want', [
    ('2026-01-15T00:00:00Z', DEPARTURE),
    ('2026-01-15T09:00:00+09:00', DEPARTURE),
    (dt.datetime(2026, 1, 14, 19, tzinfo=dt.timezone(dt.timedelta(hours=-5))), DEPARTURE),
])
def test_parse_utc_converts_to_utc(text, want):
    """Any explicit zone is converted to UTC."""
    got = export.parse_utc(text)
    assert got == want and got.utcoffset() == dt.timedelta(0)


@pytest.mark.parametrize('bad', ['2026-01-15T00:00:00', 'next tuesday',
                                 dt.datetime(2026, 1, 15), dt.date(2026, 1, 15), 5])
def test_parse_utc_refuses_times_without_a_zone(bad):
    """A naive or unparseable time is refused, naming the parameter and the value."""
    with pytest.raises(ValueError, match='departure_utc'):
        export.parse_utc(bad)


def test_a_path_known_by_its_poses_gives_the_routes_waypoints(planned):
    """
    path_waypoints (what a nav_msgs/Path carries) agrees with route_waypoints.

    Positions, ETAs, headings and courses are the same; the speed made good
    comes from the legs' great-circle lengths instead of chart length / k,
    which differ only by the scale factor's variation along a 400 n mi leg.
    """
    sc, route, wps = planned
    from_path = export.path_waypoints(route.xy, route.eta_s, route.heading, sc.chart,
                                      sc.departure_utc)
    assert [(w.lat_deg, w.lon_deg, w.eta_utc) for w in from_path] == \
        [(w.lat_deg, w.lon_deg, w.eta_utc) for w in wps]
    for a, b in zip(from_path[:-1], wps[:-1]):
        assert a.heading_true_deg == pytest.approx(b.heading_true_deg, abs=1e-9)
        assert a.course_true_deg == pytest.approx(b.course_true_deg, abs=1e-9)
        assert a.sog_kn == pytest.approx(b.sog_kn, rel=1e-3)
    assert from_path[-1].sog_kn is None and from_path[-1].heading_true_deg is None

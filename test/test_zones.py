# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Keep-out zones: GeoJSON read exactly, rasterised as land, routed round (issue #21)."""

import json

import numpy as np
import pytest
import shapely
from ship_routing.files.scenario import scenario_from_dict
from ship_routing.geo import zones as zm
from ship_routing.geo.chart import LambertChart

BOX = {'type': 'Polygon', 'coordinates': [[[-26, 8], [-24, 8], [-24, 12], [-26, 12], [-26, 8]]]}
#: The same 4° x 4° box about the antimeridian, split there as RFC 7946 asks.
SPLIT = {'type': 'MultiPolygon', 'coordinates': [
    [[[178, -2], [180, -2], [180, 2], [178, 2], [178, -2]]],
    [[[-180, -2], [-178, -2], [-178, 2], [-180, 2], [-180, -2]]]]}
#: ... and written with longitudes past 180°.
PAST_180 = {'type': 'Polygon', 'coordinates': [[[178, -2], [182, -2], [182, 2], [178, 2],
                                                [178, -2]]]}


def _feature_file(tmp_path, geometry, name='keep out'):
    path = tmp_path / 'zone.geojson'
    path.write_text(json.dumps({'type': 'FeatureCollection', 'features': [
        {'type': 'Feature', 'properties': {'name': name}, 'geometry': geometry}]}))
    return path


def _scenario(tmp_path, start, goal, geometry, **extra):
    path = _feature_file(tmp_path, geometry)
    data = {'departure': '2026-01-15T00:00:00Z', 'from': list(start), 'to': list(goal),
            'ship': {'model': 'constant', 'speed_kn': 15.0}, 'land': 'none',
            'zones': [{'file': str(path)}]}
    data.update(extra)
    return scenario_from_dict(data)


def _legs_inside(route_xy, chart, geometry, per_leg=500):
    """Return how many of ``per_leg`` points on every leg lie in the lon/lat geometry."""
    xy = np.asarray(route_xy)
    f = np.linspace(0.0, 1.0, per_leg)[None, :, None]
    pts = (xy[:-1, None, :] * (1.0 - f) + xy[1:, None, :] * f).reshape(-1, 2)
    lat, lon = chart.to_geographic(pts[:, 0], pts[:, 1])
    lon = np.asarray(lon)
    inside = np.zeros(lon.shape, dtype=bool)
    for turn in (-360.0, 0.0, 360.0):           # the geometry's own longitude convention
        inside |= shapely.intersects_xy(geometry, lon + turn, lat)
    return int(inside.sum())


@pytest.mark.parametrize('start, goal, geometry', [
    ((10.0, -30.0), (10.0, -20.0), BOX),
    ((0.0, 175.0), (0.0, -175.0), SPLIT),
    ((0.0, 175.0), (0.0, -175.0), PAST_180),
], ids=['atlantic', 'antimeridian-split', 'antimeridian-past-180'])
def test_a_keep_out_polygon_on_the_chord_is_routed_round(tmp_path, start, goal, geometry):
    """No point of any leg in the polygon (dense shapely check); without it the chord crosses."""
    sc = _scenario(tmp_path, start, goal, geometry)
    route = sc.plan()
    assert route.feasible
    shape = shapely.geometry.shape(geometry)
    assert _legs_inside(route.xy, sc.chart, shape) == 0
    # The route goes round: 2° of latitude (120 n mi) at least off the chord.
    assert np.max(np.abs(route.offset_m)) > 120 * 1852.0
    free = scenario_from_dict({'departure': '2026-01-15T00:00:00Z', 'from': list(start),
                               'to': list(goal), 'land': 'none',
                               'ship': {'model': 'constant', 'speed_kn': 15.0}}).plan()
    assert _legs_inside(free.xy, sc.chart, shape) > 0            # the check can fail
    assert route.travel_time_s > free.travel_time_s


def test_an_arrival_inside_a_zone_is_refused_with_its_name(tmp_path):
    """The arrival at 10°N 25°W lies in 'keep out': refused, named; so is a departure."""
    sc = _scenario(tmp_path, (10.0, -30.0), (10.0, -25.0), BOX)
    with pytest.raises(ValueError, match="to 10.*is inside keep-out zone 'keep out'"):
        sc.plan()
    sc = _scenario(tmp_path, (0.0, 179.5), (0.0, -170.0), SPLIT)
    with pytest.raises(ValueError, match="from .*is inside keep-out zone 'keep out'"):
        sc.plan()


def test_zone_contains_is_exact_in_any_longitude_convention():
    """Both antimeridian forms hold 179.9°E and 179.9°W, not 177.9°E; edges are inside."""
    for geometry in (SPLIT, PAST_180):
        (zone,) = zm.read_zones(geometry)
        np.testing.assert_array_equal(zone.contains([0.0, 0.0, 0.0, 0.0, 2.0],
                                                    [179.9, -179.9, 177.9, 181.9, -179.0]),
                                      [True, True, False, True, True])


def test_zone_mask_blocks_exactly_the_cells_that_meet_the_zone():
    """Cells of 0.5° about the equator: a cell whose box the zone's edge touches is blocked."""
    chart = LambertChart(0.0, -25.0, 10.0, 20.0)
    (zone,) = zm.read_zones(BOX)
    x = np.linspace(-400e3, 400e3, 81)
    y = np.linspace(800e3, 1400e3, 61)
    mask = zm.zones_mask([zone], chart, x, y)
    shape = zone.on_chart(chart)
    gx, gy = np.meshgrid(x, y)
    # Centres inside the zone are blocked; centres more than a cell's diagonal out are not.
    inside = shapely.contains_xy(shape, gx, gy)
    far = shapely.distance(shape, shapely.points(gx, gy)) > 10e3 * np.sqrt(2)
    assert inside.any() and mask.land[inside].all()
    assert not mask.land[far].any()
    # Blocked cells: exactly those whose box intersects (recomputed cell by cell).
    xe = np.concatenate([[x[0] - 5e3], 0.5 * (x[1:] + x[:-1]), [x[-1] + 5e3]])
    ye = np.concatenate([[y[0] - 5e3], 0.5 * (y[1:] + y[:-1]), [y[-1] + 5e3]])
    j, i = 30, np.flatnonzero(mask.land[30])[0]
    assert shape.intersects(shapely.box(xe[i], ye[j], xe[i + 1], ye[j + 1]))
    assert not shape.intersects(shapely.box(xe[i - 1], ye[j], xe[i], ye[j + 1]))
    assert mask.zones_at(*chart.to_chart(10.0, -25.0)) == ['zone#0']
    assert mask.zones_at(*chart.to_chart(10.0, -20.0)) == []


def test_bad_geojson_is_refused_naming_the_member(tmp_path):
    """Not a polygon, a self-crossing ring, a ring round a pole, a missing file."""
    with pytest.raises(ValueError, match='type must be Polygon or MultiPolygon'):
        zm.read_zones({'type': 'Point', 'coordinates': [0, 0]})
    bow = {'type': 'Polygon', 'coordinates': [[[0, 0], [1, 1], [1, 0], [0, 1], [0, 0]]]}
    with pytest.raises(ValueError, match='not a valid polygon: Self-intersection'):
        zm.read_zones(bow)
    pole = {'type': 'Polygon', 'coordinates': [[[0, 80], [120, 80], [240, 80], [0, 80]]]}
    with pytest.raises(ValueError, match='goes round a pole'):
        zm.read_zones(pole)
    with pytest.raises(ValueError, match='cannot be read'):
        zm.read_zones(tmp_path / 'none.geojson')
    with pytest.raises(ValueError, match=r'zones\[0\].penalty_h_per_nm goes with rule: penalty'):
        scenario_from_dict({'departure': '2026-01-15T00:00:00Z', 'from': [0, 0],
                            'to': [0, 5], 'ship': {'model': 'constant', 'speed_kn': 10},
                            'zones': [{'file': 'x.geojson', 'rule': 'avoid',
                                       'penalty_h_per_nm': 0.1}]})


def test_each_feature_s_properties_give_its_rule_unless_the_caller_does(tmp_path):
    """A feature's rule / penalty_h_per_nm properties decide; a contradiction is refused."""
    path = tmp_path / 'mixed.geojson'
    path.write_text(json.dumps({'type': 'FeatureCollection', 'features': [
        {'type': 'Feature', 'properties': {'name': 'TSS lane'}, 'geometry': BOX},
        {'type': 'Feature', 'properties': {'name': 'ECA', 'penalty_h_per_nm': 0.02},
         'geometry': PAST_180},
        {'type': 'Feature', 'properties': {'name': 'HRA', 'rule': 'penalty',
                                           'penalty_h_per_nm': 0.5}, 'geometry': SPLIT}]}))
    got = [(z.name, z.rule, z.penalty_h_per_nm) for z in zm.read_zones(path)]
    assert got == [('TSS lane', 'avoid', None), ('ECA', 'penalty', 0.02),
                   ('HRA', 'penalty', 0.5)]
    # A scenario entry without rule or price leaves them to the file, as the node does.
    sc = scenario_from_dict({'departure': '2026-01-15T00:00:00Z', 'from': [10, -30],
                             'to': [10, -20], 'ship': {'model': 'constant', 'speed_kn': 15},
                             'land': 'none', 'zones': [{'file': str(path)}]})
    assert [z.rule for z in sc.zones] == ['avoid', 'penalty', 'penalty']
    assert sc.penalty.names == ['ECA', 'HRA']
    with pytest.raises(ValueError, match=r"features\[1\].properties say rule 'penalty', "
                                         r'penalty_h_per_nm 0.02, but the zone is given rule '
                                         r"'avoid'"):
        zm.read_zones(path, rule='avoid')
    bad = {'type': 'Feature', 'properties': {'rule': 'toll'}, 'geometry': BOX}
    with pytest.raises(ValueError, match=r"properties.rule must be one of \['avoid', "
                                         r"'penalty'\], got 'toll'"):
        zm.read_zones(bad)
    for price in (0, True, 'cheap', float('nan')):
        bad = {'type': 'Feature', 'properties': {'penalty_h_per_nm': price}, 'geometry': BOX}
        with pytest.raises(ValueError, match='penalty_h_per_nm must be a finite number > 0'):
            zm.read_zones(bad)

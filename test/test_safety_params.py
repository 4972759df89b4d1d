# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route planner's IMO and zone parameters (issue #21): checked, estimated, honoured.

The node tests run one RoutePlanner in this process (its own ROS domain,
ship_routing.ros.launcher's id) and call its planning directly.
"""

import json
import math
import re

import numpy as np
from planner_in_process import active_planner, give_waves
import pytest
from ship_routing.geo.chart import LambertChart
from ship_routing.geo.sailings import great_circle
from ship_routing.ros import safety_params as sp
from ship_routing.sea import fields
from ship_routing.units import NM_M, nm_to_m

rclpy = pytest.importorskip('rclpy')
rp = pytest.importorskip('ship_routing.ros.route_planner')

STAMP_NS = 1768435200 * 10 ** 9                   # 2026-01-15T00:00:00Z
#: config/route_planner.yaml's chart (the node's defaults).
CHART = LambertChart(45.0, -35.0, 30.0, 60.0)
BOX = (-36.0, 39.0, -34.0, 41.0)                  # lon0, lat0, lon1, lat1 on the chord
START, GOAL = (40.0, -40.0), (40.0, -30.0)


def _defaults(**given):
    p = {spec.name: spec.default for spec in rp.PARAMETERS}
    p.update(given)
    return p


def test_the_roll_period_is_the_is_codes_estimate_from_gm_and_beam():
    """
    IS Code 2008 Part A §2.3.4: T_R = 2·C·B/√GM, C = 0.373 + 0.023·B/d − 0.043·L_wl/100.

    B = 32.26 m, d = 10.8 m, L_wl = 230 m: C = 0.373 + 0.068702 − 0.0989 =
    0.342802; GM = 2 m: T_R = 2 × 0.342802 × 32.26 / √2 = 15.6394 s.  L_wl
    defaults to ship.length_m; a measured period is used as given; the
    ship file's beam and draught stand in for parameters left at 0.
    """
    p = _defaults(**{'ship.length_m': 230.0, 'ship.gm_m': 2.0, 'ship.beam_m': 32.26,
                     'ship.draught_m': 10.8})
    c = 0.373 + 0.023 * 32.26 / 10.8 - 0.043 * 2.30
    assert c == pytest.approx(0.342802, abs=1e-6)
    assert sp.roll_period_s(p) == pytest.approx(15.6394, abs=1e-4)
    assert sp.roll_period_s(dict(p, **{'ship.waterline_length_m': 200.0})) == pytest.approx(
        2.0 * (c + 0.043 * 0.30) * 32.26 / math.sqrt(2.0), rel=1e-12)
    assert sp.roll_period_s(_defaults(**{'ship.roll_period_s': 12.5})) == 12.5
    assert sp.roll_period_s(_defaults()) == 0.0
    filed = {'length_m': 230.0, 'beam_m': 32.26, 'draught_m': 10.8}
    estimate = sp.roll_period_s(_defaults(**{'ship.gm_m': 2.0}), filed)
    assert estimate == pytest.approx(15.6394, abs=1e-4)
    rules = sp.rules(dict(p, **{'safety.parametric_rolling': 'warn'}))
    assert rules.ship.length_m == 230.0
    assert rules.ship.roll_period_s == pytest.approx(15.6394, abs=1e-4)


def test_bad_safety_parameters_are_refused_by_name():
    """Each refusal is one line naming the parameter and the value."""
    rolling = {'safety.synchronous_rolling': 'avoid', 'ship.length_m': 100.0}
    cases = [
        ({'safety.surf_riding': 'warn'}, 'ship.length_m must be > 0 with safety.surf_riding'),
        (rolling, 'ship.roll_period_s must be > 0 with safety.synchronous_rolling: avoid'),
        ({**rolling, 'ship.gm_m': 1.0}, 'ship.beam_m must be > 0 to estimate the roll period '
         'from ship.gm_m 1.0, got 0.0'),
        ({**rolling, 'ship.gm_m': 1.0, 'ship.beam_m': 20.0},
         'ship.draught_m must be > 0 to estimate'),
        ({'ship.roll_period_s': 10.0, 'ship.gm_m': 1.0},
         'ship.roll_period_s 10.0 and ship.gm_m 1.0 are both given'),
        ({'safety.high_wave_band': [3.0, 1.8]},
         'safety.high_wave_band must be 0 < low < high, got (3.0, 1.8)'),
        ({'safety.high_wave_band': [1.8]}, 'safety.high_wave_band must be [low, high]'),
        # B/d tiny and L_wl long: the IS Code's C is not positive.
        ({**rolling, 'ship.length_m': 900.0, 'ship.gm_m': 1.0, 'ship.beam_m': 1.0,
          'ship.draught_m': 40.0}, 'ship.gm_m: the IS Code roll coefficient C must be > 0'),
    ]
    for given, reason in cases:
        got = rp.check_parameters(_defaults(**given))
        assert got.startswith(reason), (given, got)
        assert '\n' not in got
    assert "contradicts the ship file's length_m 230.0" in sp.check(
        _defaults(**{'ship.length_m': 200.0, 'safety.surf_riding': 'warn'}),
        {'length_m': 230.0})
    assert rp.check_parameters(_defaults(**{'safety.surf_riding': 'avoid',
                                            'ship.length_m': 100.0,
                                            'safety.synchronous': 0.2})) == ''


def _zone_text(**properties):
    lon0, lat0, lon1, lat1 = BOX
    return json.dumps({'type': 'Feature', 'properties': {'name': 'range', **properties},
                       'geometry': {'type': 'Polygon', 'coordinates': [[
                           [lon0, lat0], [lon1, lat0], [lon1, lat1], [lon0, lat1],
                           [lon0, lat0]]]}})


def test_penalty_zones_with_another_method_are_refused_naming_both():
    """solver.method relaxation does not price a penalty zone: refused when either is set."""
    priced = _zone_text(penalty_h_per_nm=0.05)
    reason = rp.check_parameters(_defaults(zones=priced, **{'solver.method': 'relaxation'}))
    assert reason == ("solver.method relaxation does not price penalty zones (zone 'range': "
                      'penalty_h_per_nm 0.05): use solver.method fast, or rule avoid')
    assert rp.check_parameters(_defaults(zones=priced)) == ''
    assert rp.check_parameters(_defaults(zones=_zone_text(), **{
        'solver.method': 'relaxation'})) == ''
    reason = rp.check_parameters(_defaults(zones=_zone_text(rule='penalty')))
    assert reason.startswith("zones: zone 'range': penalty_h_per_nm goes with rule penalty")
    reason = rp.check_parameters(_defaults(zones=_zone_text(penalty_h_per_nm=-1)))
    assert 'properties.penalty_h_per_nm must be a finite number > 0, got -1' in reason


# --------------------------------------------------------------------------
# the node


def _xy(lat_lon):
    return tuple(float(v) for v in CHART.to_chart(*lat_lon))


def _field(hs, toward=(1.0, 0.0), tp=None):
    """Return a uniform sea over the route's box (chart metres), waves toward ``toward``."""
    (x0, y0), (x1, y1) = _xy(START), _xy(GOAL)
    x = np.linspace(min(x0, x1) - 6e5, max(x0, x1) + 6e5, 41)
    y = np.linspace(min(y0, y1) - 6e5, max(y0, y1) + 6e5, 41)
    ones = np.ones((y.size, x.size))
    return fields.WaveField(x, y, hs * ones, toward[0] * ones, toward[1] * ones,
                            tp=None if tp is None else tp * ones)


@pytest.fixture
def node(request):
    """Return an active RoutePlanner in this process with a constant 15 kn ship."""
    projection = getattr(request, 'param', 'lambert')
    with active_planner(36, {'chart.projection': projection, 'startup_wait_s': 0.0,
                             'land.builtin': False, 'sea_over_land_cells': 0,
                             'ship.model': 'constant', 'ship.calm_speed_kn': 15.0,
                             'solver.station_spacing_nm': 20.0}) as planner:
        yield planner


def _give_waves(node, field):
    """Put a field in the node as _on_field does: with the chart's scale (true lengths)."""
    scale = None if node._chart is None else rp.planning.chart_scale_for(node._chart, field)
    give_waves(node, field, STAMP_NS, scale)


def _set(node, **values):
    from rclpy.parameter import Parameter
    results = node.set_parameters([Parameter(k, value=v) for k, v in values.items()])
    return [r.reason for r in results if not r.successful]


def _plan(node, start=START, goal=GOAL):
    path = node.plan_now('plan_route', _xy(start), _xy(goal))
    assert path is not None, node._error
    xy = np.array([[q.pose.position.x, q.pose.position.y] for q in path.poses])
    return xy, dict(node._values)


def _inside_nm(xy, per_leg=2000):
    """Return the true n mi of the chart polyline inside BOX (dense points, great circles)."""
    total = 0.0
    for a, b in zip(xy[:-1], xy[1:]):
        f = np.linspace(0.0, 1.0, per_leg + 1)
        lat, lon = CHART.to_geographic(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]))
        lat, lon = np.asarray(lat), np.asarray(lon)
        mlat, mlon = 0.5 * (lat[1:] + lat[:-1]), 0.5 * (lon[1:] + lon[:-1])
        k = np.flatnonzero((mlon > BOX[0]) & (mlon < BOX[2]) & (mlat > BOX[1])
                           & (mlat < BOX[3]))
        if k.size:
            total += float(np.sum(great_circle(lat[k], lon[k], lat[k + 1],
                                               lon[k + 1]).distance_m)) / NM_M
    return total


@pytest.mark.ros
def test_the_node_crosses_a_penalty_zone_only_where_the_time_saved_exceeds_the_penalty(node):
    """
    The 2° x 2° box on the chord, given in the zones parameter with penalty_h_per_nm.

    The known answer from the node's own plans: the free route sails L_in n mi
    inside (by a dense geodesic check) in T_free; going round along the edge
    takes T_round (the plan at a prohibitive 1 h/n mi, which hugs the edge; the
    keep-out zone's plan, blocked on whole cells, goes round a little wider).
    So the break-even is p* = (T_round − T_free)/L_in: at p*/2 the route
    crosses, pays p × its true n mi inside (/diagnostics zone_penalty_h) and
    sails in T_free; at 3p*/2 it goes round in T_round and pays nothing;
    either way its objective is the cheaper of the two answers.
    """
    _give_waves(node, _field(0.0))
    free_xy, free = _plan(node)
    l_in = _inside_nm(free_xy)
    assert 85.0 < l_in < 100.0                   # 2° of longitude at 40°N: about 92 n mi
    assert 'zone_penalty_h' not in free
    assert _set(node, zones=_zone_text()) == []
    kept_xy, kept = _plan(node)
    assert _inside_nm(kept_xy) < 1e-6
    assert _set(node, zones=_zone_text(penalty_h_per_nm=1.0)) == []
    round_xy, avoid = _plan(node)
    assert _inside_nm(round_xy) < 0.01
    assert free['travel_time_h'] < avoid['travel_time_h'] <= kept['travel_time_h'] * (1 + 1e-9)
    detour_h = avoid['travel_time_h'] - free['travel_time_h']
    assert detour_h > 0.5
    p_star = detour_h / l_in
    for factor in (0.5, 1.5):
        p = factor * p_star
        assert _set(node, zones=_zone_text(penalty_h_per_nm=p)) == []
        xy, values = _plan(node)
        inside = _inside_nm(xy)
        paid = values['zone_penalty_h']
        assert paid == pytest.approx(p * inside, rel=2e-3, abs=1e-6)
        assert values['zone_penalties'].startswith('range: %.1f n mi inside' % inside)
        if factor < 1.0:
            assert inside == pytest.approx(l_in, rel=0.02)
            assert values['travel_time_h'] == pytest.approx(free['travel_time_h'], rel=1e-3)
        else:
            assert inside < 0.5 and paid < 0.5 * p
            assert values['travel_time_h'] == pytest.approx(avoid['travel_time_h'], rel=2e-3)
        best = min(free['travel_time_h'] + p * l_in, avoid['travel_time_h'])
        assert values['travel_time_h'] + paid == pytest.approx(best, rel=2e-3)
    # A start inside a penalty zone is not refused (it is not kept out of).
    xy, values = _plan(node, start=(40.0, -35.0))
    assert len(xy) > 2 and values['zone_penalty_h'] > 0.0
    # relaxation would not price it: the method is refused, the zone and the plan stay.
    refused = _set(node, **{'solver.method': 'relaxation'})
    assert refused and refused[0].startswith('solver.method relaxation does not price')
    assert node.get_parameter('solver.method').value == 'fast'


@pytest.mark.ros
@pytest.mark.parametrize('node', ['flat'], indirect=True)
def test_the_node_estimates_the_roll_period_and_avoids_synchronous_rolling(node):
    """
    safety.synchronous_rolling avoid with T_R from GM: the ship slows to the margin's edge.

    B = 20 m, d = 8 m, L_wl = L = 100 m: C = 0.3875 and T_R = 15.5/√GM = 20 s at
    GM = 0.600625 m.  600 n mi east on a flat chart in following seas (waves
    toward +x), T_W = 10 s: T_E = 300/(30 − V); with safety.synchronous 0.2
    the band is 16–24 s, entered at V = 30 − 300/16 = 11.25 kn, so the 15 kn
    ship makes 11.25 kn good along the chord (turning θ off the stern to make
    15·cos θ < 11.25 good is no faster): 53.33 h, and every waypoint on
    /diagnostics says synchronous rolling was avoided.
    """
    assert _set(node, **{'ship.length_m': 100.0, 'ship.beam_m': 20.0, 'ship.draught_m': 8.0,
                         'ship.gm_m': 0.600625, 'safety.synchronous': 0.2,
                         'safety.synchronous_rolling': 'avoid'}) == []
    x = np.linspace(-nm_to_m(100.0), nm_to_m(700.0), 41)
    y = np.linspace(-nm_to_m(200.0), nm_to_m(200.0), 21)
    ones = np.ones((y.size, x.size))
    _give_waves(node, fields.WaveField(x, y, 2.0 * ones, ones, 0.0 * ones, tp=10.0 * ones))
    start, goal = (0.0, 0.0), (nm_to_m(600.0), 0.0)
    path = node.plan_now('plan_route', start, goal)
    assert path is not None, node._error
    values = dict(node._values)
    assert values['safety_roll_period_s'] == pytest.approx(20.0, rel=1e-9)
    assert values['travel_time_h'] == pytest.approx(600.0 / 11.25, rel=1e-6)
    n = len(path.poses) - 1
    assert values['safety_events'] == n
    # Each leg sails 11.25/cos θ kn, θ its angle off the stern (the route may zigzag
    # within the cone: every such leg makes 11.25 kn good east), printed to a tenth.
    xy = np.array([[q.pose.position.x, q.pose.position.y] for q in path.poses])
    cos = np.diff(xy[:, 0]) / np.hypot(*np.diff(xy, axis=0).T)
    for k in range(n):
        got = re.match(r'avoided synchronous rolling: slowed 15\.0 -> (\d+\.\d) kn',
                       values['safety_wp%03d' % k])
        assert got, values['safety_wp%03d' % k]
        assert float(got.group(1)) * cos[k] == pytest.approx(11.25, abs=0.0501)
    # Each leg's time less its time at 15 kn: 600/11.25 − d/15 for the route's length d
    # (11.25 kn made good east whatever a leg's small angle off the stern).
    assert values['safety_avoided_cost_h'] == pytest.approx(
        600.0 / 11.25 - values['distance_nm'] / 15.0, rel=1e-6)
    # The margin is what was asked: at 0.1 the band starts at 18 s, 13.33 kn.
    assert _set(node, **{'safety.synchronous': 0.1}) == []
    node.plan_now('plan_route', start, goal)
    assert node._values['travel_time_h'] == pytest.approx(600.0 / (30.0 - 300.0 / 18.0),
                                                          rel=1e-6)

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route_planner node's ``wind_field`` (issue #20), in this process, on its own ROS domain.

A ship file with only a wind model at 20 MW on a flat chart, eastbound in
calm water: a ``wind_field`` message of 20 m/s from the east slows every leg
to the resistance balance's V (Blendermann at γ = 0), so the path's ETA at
the goal becomes d/V; a malformed or implausible message is refused (257,
logged, on the diagnostics) and the last plan stays; a ship that takes no
wind refuses to plan in it rather than ignore it.
"""

import numpy as np
from planner_in_process import active_planner, give_waves
import pytest
from rclpy.parameter import Parameter
from scipy.optimize import brentq
from ship_routing.ros import conversions as cv
from ship_routing.ros.errors import MessageError
from ship_routing.sea import fields
from ship_routing.sea.wind_resistance import RHO_AIR
from ship_routing.units import kn_to_ms, nm_to_m
from wind_ship import MCR, SHIP_FILE
import yaml

rclpy = pytest.importorskip('rclpy')
rp = pytest.importorskip('ship_routing.ros.route_planner')
pytestmark = pytest.mark.ros

STAMP_NS = cv.parse_utc('2026-01-15T00:00:00Z')
X = nm_to_m(np.linspace(0.0, 400.0, 21))
Y = nm_to_m(np.linspace(-100.0, 100.0, 11))
START, GOAL = (float(X[2]), 0.0), (float(X[-3]), 0.0)
D = GOAL[0] - START[0]
POWER = 20000.0
C_KW = MCR / kn_to_ms(25.0) ** 3


def _balance_speed(u_along):
    def excess(v):
        r_aa = 0.5 * RHO_AIR * 740.0 * 0.55 * ((u_along + v) ** 2 - v * v)
        return C_KW * v ** 3 + r_aa * v / 700.0 - POWER
    return brentq(excess, 4.0, 13.0, xtol=1e-13)


@pytest.fixture
def node(tmp_path):
    """Return an active RoutePlanner on a flat chart with the wind ship file at 20 MW."""
    ship = tmp_path / 'wind_ship.yaml'
    ship.write_text(yaml.safe_dump(SHIP_FILE))
    with active_planner(37, {'startup_wait_s': 0.0, 'land.builtin': False,
                             'sea_over_land_cells': 0, 'chart.projection': 'flat',
                             'solver.timeout_s': 60.0, 'ship.file': str(ship),
                             'ship.power_kw': POWER, 'replan_on_field': False}) as planner:
        yield planner


def _calm():
    zeros = np.zeros((Y.size, X.size))
    return fields.WaveField(X, Y, zeros, zeros + 1.0, zeros)


def _wind(u, v=0.0, slabs=1):
    shape = (slabs, Y.size, X.size)
    return fields.WindField(X, Y, np.full(shape, u), np.full(shape, v),
                            t=np.arange(slabs) * 3600.0)


def _arrival_s(path):
    return (cv.stamp_to_ns(path.poses[-1].header.stamp) - STAMP_NS) * 1e-9


def _refusal(node):
    with node._lock:
        return node._error


def test_a_wind_field_changes_the_plan_and_a_bad_one_is_refused(node):
    give_waves(node, _calm(), STAMP_NS)
    calm = node.plan_now('plan_route', START, GOAL)
    assert calm is not None, node._error
    v_calm = kn_to_ms(25.0) * (POWER / MCR) ** (1.0 / 3.0)
    assert _arrival_s(calm) == pytest.approx(D / v_calm, rel=1e-6)

    # 20 m/s from the east, through the subscription's callback (decode, door, clock).
    node._on_wind_field(cv.wind_field_to_cloud(_wind(-20.0), 'map', STAMP_NS))
    assert _refusal(node)[0] == 0 and node._wind is not None
    windy = node.plan_now('plan_route', START, GOAL)
    assert windy is not None, node._error
    assert _arrival_s(windy) == pytest.approx(D / _balance_speed(20.0), rel=1e-6)
    np.testing.assert_allclose(node._shown[3].data, _balance_speed(20.0), rtol=1e-7)
    status = {kv.key: kv.value for kv in node.diagnostic_status().values}
    assert status['has_wind_field'] == 'true'

    held = node._wind
    # Malformed: no v field.
    good = cv.wind_field_to_cloud(_wind(-20.0), 'map', STAMP_NS)
    bad = cv.pack_cloud(X, Y, np.array([0.0]), {'u': np.full((1, Y.size, X.size), -20.0)},
                        'map', STAMP_NS)
    node._on_wind_field(bad)
    code, reason, source = _refusal(node)
    assert (code, source) == (257, 'wind_field') and "missing field(s) ['v']" in reason
    assert node._wind is held and node._plan is windy
    diag = node.diagnostic_status()
    assert diag.level == diag.ERROR and 'wind_field' in diag.message
    # Another frame, and a wind above limits.max_wind_speed_kn (200 kn).
    good.header.frame_id = 'odom'
    node._on_wind_field(good)
    assert _refusal(node)[0] == 254
    node._on_wind_field(cv.wind_field_to_cloud(_wind(-150.0), 'map', STAMP_NS))
    code, reason, _ = _refusal(node)
    assert code == 257 and 'limits.max_wind_speed_kn' in reason
    assert node._wind is held and node._plan is windy


def test_a_ship_without_wind_refuses_to_plan_in_it(node, tmp_path):
    give_waves(node, _calm(), STAMP_NS)
    node._on_wind_field(cv.wind_field_to_cloud(_wind(-20.0), 'map', STAMP_NS))
    first = node.plan_now('plan_route', START, GOAL)
    assert first is not None, node._error
    assert node.set_parameters([Parameter('ship.file', value='')])[0].successful
    assert node.plan_now('plan_route', START, GOAL) is None
    code, reason, _ = _refusal(node)
    assert code == 257 and reason == (
        "wind_field: ship.model 'continuous' takes no wind (Hamilton's or a constant speed); "
        'give ship.file a ship file with a wind: model, or stop publishing wind_field')
    assert node._plan is first
    no_wind = tmp_path / 'no_wind.yaml'
    no_wind.write_text(yaml.safe_dump(dict(SHIP_FILE, wind='none')))
    assert node.set_parameters([Parameter('ship.file', value=str(no_wind))])[0].successful
    assert node.plan_now('plan_route', START, GOAL) is None
    code, reason, _ = _refusal(node)
    assert code == 257 and "ship.file's ship has no wind model" in reason
    assert node._plan is first


def test_the_underway_replans_refuse_a_held_wind(node):
    """Issue #19's underway replans plan in waves and currents only: a held wind is refused."""
    give_waves(node, _calm(), STAMP_NS)
    with node._lock:
        node._goal_xy = GOAL
    node._on_wind_field(cv.wind_field_to_cloud(_wind(-20.0), 'map', STAMP_NS))
    with pytest.raises(MessageError, match='underway: a wind_field is held') as err:
        node._underway._inputs()
    assert err.value.code == 257

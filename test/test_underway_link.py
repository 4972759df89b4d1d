# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
route_planner's underway glue without DDS: conversions by hand, and the link on a stand-in node.

A straight route east along y = 0 in calm water at 18 kn (the constant
ship): at (x, y) the cross-track error is -y (+ starboard), the distance to
go the goal's x minus x, the time to go the remaining route's length / V.
"""

import math
import threading

from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from nav_msgs.msg import Path
import numpy as np
import pytest
from ship_routing.geo.chart import LambertChart
from ship_routing.ros import conversions as cv
from ship_routing.ros import planning
from ship_routing.ros import underway_link as ul
from ship_routing.ros.errors import ErrorCode
from ship_routing.sea import fields
from ship_routing.sea.motion import Sea
from ship_routing.solve import steering
from ship_routing.units import kn_to_ms, nm_to_m
from std_msgs.msg import Bool
from std_msgs.msg import Float64

V = kn_to_ms(18.0)
SHIP = planning.make_ship('constant', calm_speed_kn=18.0)
STRAIGHT = np.array([[0.0, 0.0], [nm_to_m(60.0), 0.0], [nm_to_m(120.0), 0.0]])
EPOCH_NS = cv.parse_utc('2026-01-15T00:00:00Z')
DEFAULTS = {'underway.replan_period_h': 6.0, 'underway.max_cross_track_nm': 10.0,
            'underway.max_eta_drift_min': 60.0, 'underway.min_gain_min': 15.0,
            'underway.min_interval_min': 60.0}


def _calm_waves():
    x, y = nm_to_m(np.linspace(-30.0, 400.0, 6)), nm_to_m(np.linspace(-60.0, 60.0, 5))
    zero = np.zeros((1, y.size, x.size))
    return fields.WaveField(x, y, zero, np.ones_like(zero), zero, t=np.array([0.0]))


def test_settings_from_the_parameters_are_si():
    s = ul.settings_from(dict(DEFAULTS, **{'underway.max_cross_track_nm': 2.0}))
    assert s.replan_period_s == 6 * 3600.0 and s.max_cross_track_m == pytest.approx(3704.0)
    assert s.max_eta_drift_s == 3600.0 and s.min_gain_s == 900.0 and s.min_interval_s == 3600.0
    assert {spec.name for spec in ul.PARAMETERS} == set(DEFAULTS)
    assert {spec.name: spec.default for spec in ul.PARAMETERS} == DEFAULTS


def test_odom_in_the_planning_frame_only_and_finite():
    msg = Odometry()
    msg.header.frame_id = 'map'
    msg.pose.pose.position.x, msg.pose.pose.position.y = 1000.0, -250.0
    assert ul.odom_xy(msg, 'map') == (1000.0, -250.0)
    with pytest.raises(cv.MessageError, match="odom: header.frame_id must be 'map', got 'odom'"):
        msg.header.frame_id = 'odom'
        ul.odom_xy(msg, 'map')
    msg.header.frame_id = 'map'
    msg.pose.pose.position.y = math.nan
    with pytest.raises(cv.MessageError, match='odom: position must be finite') as err:
        ul.odom_xy(msg, 'map')
    assert err.value.code == ErrorCode.INVALID_POSE


def test_fix_time_is_seconds_after_the_epoch():
    assert ul.fix_time_s(EPOCH_NS + 5_400_000_000_000, EPOCH_NS) == 5400.0


def test_remaining_path_and_next_waypoint_are_stamped_from_the_fix():
    """A ship 1 n mi north of leg 0, 20 n mi along, 2 h after the epoch: stamps by hand."""
    sea = Sea(SHIP, waves=_calm_waves())
    xy, t = np.array([nm_to_m(20.0), nm_to_m(1.0)]), 7200.0
    st = steering.steer(sea, STRAIGHT, xy, t)
    stamp = EPOCH_NS + cv.seconds_to_ns(t)
    path = ul.remaining_path(st, t, stamp, 'map')
    pxy, eta, heading, dep = cv.path_to_arrays(path)
    assert dep == stamp and path.header.frame_id == 'map'
    first = math.hypot(nm_to_m(40.0), nm_to_m(1.0))
    assert pxy.tolist() == [xy.tolist(), STRAIGHT[1].tolist(), STRAIGHT[2].tolist()]
    assert eta == pytest.approx([0.0, first / V, first / V + nm_to_m(60.0) / V], rel=1e-9)
    assert heading[0] == pytest.approx(math.atan2(-1.0, 40.0), abs=1e-9)
    pose = ul.next_waypoint_pose(st, t, stamp, 'map')
    assert (pose.pose.position.x, pose.pose.position.y) == tuple(STRAIGHT[1])
    assert cv.stamp_to_ns(pose.header.stamp) == stamp + cv.seconds_to_ns(first / V)
    v = ul.steering_values(st, t, EPOCH_NS, None)
    assert v['cross_track_error_nm'] == pytest.approx(-1.0, abs=1e-9)
    assert v['distance_to_go_nm'] == pytest.approx(100.0, abs=1e-9)
    assert v['time_to_go_h'] == pytest.approx((first + nm_to_m(60.0)) / V / 3600.0, rel=1e-9)
    eta_goal = EPOCH_NS + cv.seconds_to_ns(t + (first + nm_to_m(60.0)) / V)
    assert v['eta_goal'] == cv.ns_to_utc(eta_goal).isoformat()
    assert v['last_replan_reason'] == '' and v['replan_switched'] is False


class _Publisher:
    def __init__(self):
        self.sent = []

    def publish(self, msg):
        self.sent.append(msg)


class _Param:
    def __init__(self, value):
        self.value = value


class _Logger:
    def __init__(self):
        self.lines = []

    def info(self, text):
        self.lines.append(text)

    error = warning = info


class _Node:
    """What the link uses of RoutePlanner: held inputs, settings, reports, publishers."""

    def __init__(self, goal_xy):
        self._frame, self._chart = 'map', None
        self._lock, self._pub_lock = threading.Lock(), threading.Lock()
        self._wake, self._stop = threading.Event(), threading.Event()
        self._configured = True
        self.context = type('Context', (), {'ok': staticmethod(lambda: True)})()
        self._waves = (_calm_waves(), EPOCH_NS, 0.0, None)
        self._currents = self._land = None
        self._goal_xy = goal_xy
        self._path_pub = _Publisher()
        self.params = dict(DEFAULTS)
        self.refused, self.codes, self.logger, self.diagnostics = [], [], _Logger(), 0

    def get_parameter(self, name):
        return _Param(self.params[name])

    def get_logger(self):
        return self.logger

    def _settings(self):
        p = dict({'solver.timeout_s': 30.0}, **self.params)
        p.update({'land.builtin': False, 'ship.model': 'constant'})
        return SHIP, planning.Settings(spacing_m=nm_to_m(60.0)), p

    def held_prepared(self, wave_field):
        return None                   # the waves are calm and complete: nothing was filled

    def guarded(self, land_mask, prepared):
        return land_mask

    def _refuse(self, err, source):
        self.refused.append((source, str(err)))
        self.codes.append(getattr(err, 'code', None))

    def _accept(self, source):
        pass

    def publish_diagnostics(self):
        self.diagnostics += 1


def _link(goal_xy=(nm_to_m(120.0), 0.0)):
    node = _Node(goal_xy)
    link = ul.UnderwayLink(node)
    link._float64, link._bool = Float64, Bool
    link._heading_pub, link._waypoint_pub = _Publisher(), _Publisher()
    link._arrived_pub = _Publisher()
    return node, link


def test_until_the_first_fix_the_node_plans_as_before():
    node, link = _link()
    assert link.step() is False and not node._wake.is_set()


def test_the_first_fix_is_planned_from_on_the_planning_thread_then_every_fix_is_steered():
    node, link = _link()
    link.fix((0.0, 0.0), EPOCH_NS + cv.seconds_to_ns(3600.0), 'odom')
    assert node._wake.is_set() and not link._heading_pub.sent   # no plan yet: no heading
    assert link.step() is True and not node.refused
    assert link._heading_pub.sent[-1].data == pytest.approx(0.0, abs=1e-9)
    # A fix 1 n mi north of the track, 30 min later: the heading closes on waypoint 1.
    xy = (nm_to_m(9.0), nm_to_m(1.0))
    link.fix(xy, EPOCH_NS + cv.seconds_to_ns(5400.0), 'fix')
    heading = link._heading_pub.sent[-1].data
    assert heading == pytest.approx(math.atan2(-nm_to_m(1.0), STRAIGHT[1, 0] - xy[0]), abs=1e-9)
    assert isinstance(link._waypoint_pub.sent[-1], PoseStamped)
    path = node._path_pub.sent[-1]
    assert isinstance(path, Path) and cv.stamp_to_ns(path.header.stamp) == \
        EPOCH_NS + cv.seconds_to_ns(5400.0)
    v = link.values()
    assert v['cross_track_error_nm'] == pytest.approx(-1.0, abs=1e-6)
    assert v['distance_to_go_nm'] == pytest.approx(111.0, abs=1e-6)
    assert v['fix_source'] == 'fix' and v['replans'] == 0


def test_a_fix_older_than_the_last_is_refused_and_the_voyage_stays():
    node, link = _link()
    link.fix((0.0, 0.0), EPOCH_NS + cv.seconds_to_ns(3600.0), 'odom')
    link.step()
    sent = len(link._heading_pub.sent)
    link.fix((nm_to_m(1.0), 0.0), EPOCH_NS + cv.seconds_to_ns(1800.0), 'odom')
    assert node.refused and node.refused[-1][0] == 'odom'
    assert 'before the last fix' in node.refused[-1][1]
    assert len(link._heading_pub.sent) == sent and link._voyage is not None


def test_the_same_fix_on_the_other_topic_is_steered_once():
    node, link = _link()
    stamp = EPOCH_NS + cv.seconds_to_ns(3600.0)
    link.fix((0.0, 0.0), stamp, 'odom')
    link.step()
    sent = len(link._heading_pub.sent)
    link.fix((0.0, 0.0), stamp, 'fix')
    assert len(link._heading_pub.sent) == sent


def test_the_period_replans_on_the_planning_thread_and_keeps_the_route():
    """6 h after the plan, on the track: a replan for the period that gains nothing."""
    node, link = _link(goal_xy=(nm_to_m(240.0), 0.0))
    link.fix((0.0, 0.0), EPOCH_NS, 'odom')
    link.step()
    node._wake.clear()
    t = 6 * 3600.0
    link.fix((V * t, 0.0), EPOCH_NS + cv.seconds_to_ns(t), 'odom')
    assert node._wake.is_set() and link._pending == ('period',)
    assert link.step() is True and not node.refused
    v = link.values()
    assert v['last_replan_reason'] == 'period' and v['replan_switched'] is False
    assert v['replans'] == 1 and link._pending == ()


def test_a_new_goal_starts_a_fresh_voyage_from_the_latest_fix():
    node, link = _link()
    link.fix((0.0, 0.0), EPOCH_NS, 'odom')
    link.step()
    node._goal_xy = (0.0, nm_to_m(50.0))
    link.step()
    assert link._voyage[1].route_xy[-1] == pytest.approx([0.0, nm_to_m(50.0)])
    assert link._heading_pub.sent[-1].data == pytest.approx(math.pi / 2, abs=1e-9)


def test_a_failed_plan_is_refused_and_the_node_keeps_running():
    node, link = _link(goal_xy=(nm_to_m(500.0), 0.0))   # beyond the wave field (400 n mi)
    link.fix((0.0, 0.0), EPOCH_NS, 'odom')
    assert link.step() is True
    assert node.refused and node.refused[-1][0] == 'underway' and link._voyage is None


def test_a_first_plan_past_solver_timeout_s_is_refused_207_and_the_node_keeps_running():
    """solver.timeout_s 1 ns: the plan from the fix stops (207 TIMEOUT), no voyage, no crash."""
    node, link = _link()
    node.params['solver.timeout_s'] = 1e-9
    link.fix((0.0, 0.0), EPOCH_NS, 'odom')
    assert link.step() is True and link._voyage is None
    assert node.refused[-1][0] == 'underway' and 'solver.timeout_s' in node.refused[-1][1]
    assert node.codes[-1] == ErrorCode.TIMEOUT == 207
    node.params['solver.timeout_s'] = 30.0         # the next step plans
    assert link.step() is True and link._voyage is not None


def test_the_configs_name_only_declared_parameters_with_their_defaults():
    """config/route_planner.yaml's underway block and config/ship_simulator.yaml load as files."""
    import yaml
    from conftest import PACKAGE_ROOT
    from ship_routing.ros import ship_simulator as ss

    def flat(tree, prefix=''):
        for key, value in tree.items():
            if isinstance(value, dict):
                yield from flat(value, prefix + key + '.')
            else:
                yield prefix + key, value
    for node, module in (('route_planner', ul), ('ship_simulator', ss)):
        text = (PACKAGE_ROOT / 'config' / f'{node}.yaml').read_text()
        given = dict(flat(yaml.safe_load(text)['/**']['ros__parameters']))
        declared = {spec.name: spec.default for spec in module.PARAMETERS}
        if node == 'route_planner':
            given = {k: v for k, v in given.items() if k.startswith('underway.')}
            assert set(given) == set(declared)
        assert set(given) <= set(declared)
        for name, value in given.items():
            assert value == declared[name], name


def test_bringup_has_sim_true_for_the_ship_simulator_on_sim_time():
    """launch/bringup.launch.py read as source: the sim argument starts ship_simulator."""
    from conftest import PACKAGE_ROOT
    text = (PACKAGE_ROOT / 'launch' / 'bringup.launch.py').read_text()
    assert "DeclareLaunchArgument('sim', default_value='false'" in text
    assert "executable='ship_simulator'" in text
    assert "condition=IfCondition(LaunchConfiguration('sim'))" in text
    assert "'use_sim_time': LaunchConfiguration('sim')" in text
    setup = (PACKAGE_ROOT / 'setup.py').read_text()
    assert "'ship_simulator = ship_routing.ros.ship_simulator:main'" in setup


def test_past_the_goal_arrived_turns_true_before_the_heading_and_it_holds_the_course():
    """A fix 1 n mi past the goal, 0.5 n mi north: 'arrived' True once, steer east, no replan."""
    node, link = _link()
    link.fix((0.0, 0.0), EPOCH_NS, 'odom')
    link.step()
    assert [m.data for m in link._arrived_pub.sent] == [False]
    t = nm_to_m(121.0) / V
    link.fix((nm_to_m(121.0), nm_to_m(0.5)), EPOCH_NS + cv.seconds_to_ns(t), 'odom')
    assert [m.data for m in link._arrived_pub.sent] == [False, True]
    assert link._heading_pub.sent[-1].data == pytest.approx(0.0, abs=1e-12)   # not back west
    v = link.values()
    assert v['arrived'] is True and v['time_to_go_h'] == 0.0
    assert v['distance_to_go_nm'] == pytest.approx(-1.0, abs=1e-9) and link._pending == ()
    link.fix((nm_to_m(121.5), nm_to_m(0.5)), EPOCH_NS + cv.seconds_to_ns(t + 100.0), 'odom')
    assert len(link._arrived_pub.sent) == 2 and link._pending == ()


def test_the_true_heading_adds_the_meridian_convergence_by_hand():
    """
    Lambert 30°/60° on the sphere: n = ln(cos 30°/cos 60°) / ln(tan 75°/tan 60°) = 0.715567.

    10° of longitude east of the origin's meridian γ = n·10° = 7.1557°: grid north (yaw
    π/2) is 007.2°T there, and true north is the yaw π/2 + γ; on the flat chart 000°T.
    """
    chart = LambertChart(45.0, -35.0, 30.0, 60.0)
    n = math.log(math.cos(math.radians(30.0)) / math.cos(math.radians(60.0))) / math.log(
        math.tan(math.radians(75.0)) / math.tan(math.radians(60.0)))
    gamma = n * 10.0
    xy = chart.to_chart(50.0, -25.0)
    assert ul.true_heading_deg(math.pi / 2.0, xy, chart) == pytest.approx(gamma, abs=1e-9)
    assert ul.true_heading_deg(math.pi / 2.0 + math.radians(gamma), xy, chart) % 360.0 == \
        pytest.approx(0.0, abs=1e-9)
    west = chart.to_chart(50.0, -45.0)
    assert ul.true_heading_deg(0.0, west, chart) == pytest.approx(90.0 - gamma, abs=1e-9)
    assert ul.true_heading_deg(math.pi / 2.0, xy, None) == 0.0
    assert ul.true_heading_deg(0.0, xy, None) == 90.0


def test_the_heading_true_and_the_speeds_over_ground_are_in_the_diagnostics():
    """Calm water east at 18 kn: 090°T, planned 18 kn; odom's twist (3, 4) m/s: 5 m/s observed."""
    node, link = _link()
    link.fix((0.0, 0.0), EPOCH_NS, 'odom')
    link.step()
    msg = Odometry()
    msg.header.frame_id = 'map'
    msg.header.stamp = cv.ns_to_stamp(EPOCH_NS + cv.seconds_to_ns(600.0))
    msg.pose.pose.position.x = V * 600.0
    msg.twist.twist.linear.x, msg.twist.twist.linear.y = 3.0, 4.0
    link.on_odom(msg)
    v = link.values()
    assert v['heading_to_steer_true_deg'] == pytest.approx(90.0, abs=1e-9)
    assert v['planned_sog_kn'] == pytest.approx(18.0, rel=1e-12)
    assert v['observed_sog_kn'] == pytest.approx(5.0 * 3600.0 / 1852.0, rel=1e-12)
    assert not node.refused

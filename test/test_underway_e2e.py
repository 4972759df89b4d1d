# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A short voyage underway over DDS on sim time (issue #19 items 1, 3, 4).

synthetic_sea publishes the planner's forecast: calm water, no current.
The test publishes the truth the ship_simulator sails: calm water and a
uniform current of 1 kn toward +y, which the forecast does not know.  On
the flat chart the route from (0, 0) to (150, 0) n mi is the straight line
y = 0, so by hand, at a ship at (x, y): cross-track error -y (+ starboard,
the ship heading +x), distance to go 150 n mi - x, and (no current in the
forecast, calm water) the heading to steer the bearing to the next
waypoint and the time to go the remaining route's length at 18 kn.
"""

import math
import os
import signal
import time

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from nav_msgs.msg import Path
import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import NavSatFix
from sensor_msgs.msg import PointCloud2
from ship_routing.ros import conversions as cv
from ship_routing.ros import launcher as h
from ship_routing.ros import route_planner as rp
from ship_routing.sea import fields
from ship_routing.units import kn_to_ms, nm_to_m
from std_msgs.msg import Bool
from std_msgs.msg import Float64

pytestmark = pytest.mark.ros

#: Deep queues on the test's side: no message is overwritten before the test takes it.
DEEP = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                  durability=DurabilityPolicy.VOLATILE)
DEEP_LATCHED = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)

VALID_TIME = '2026-01-15T00:00:00Z'
GOAL_NM = (150.0, 0.0)
SPEED_MS = kn_to_ms(18.0)
TIMEOUT = 60.0
X_NM = np.linspace(-30.0, 240.0, 10)
Y_NM = np.linspace(-60.0, 60.0, 5)


def _truth():
    x, y = nm_to_m(X_NM), nm_to_m(Y_NM)
    zero = np.zeros((1, y.size, x.size))
    waves = fields.WaveField(x, y, zero, np.ones_like(zero), zero, t=np.array([0.0]))
    currents = fields.CurrentField(x, y, zero, zero + kn_to_ms(1.0), t=np.array([0.0]))
    return waves, currents


def _values(status):
    return {kv.key: kv.value for kv in status.values}


def _sail(tmp_path_factory, projection, offset):
    """Sail the voyage on a chart; return what the test client received and the logs."""
    domain = h.domain_id(offset)
    log_dir = tmp_path_factory.mktemp(f'ros_{domain}')
    sea = {'valid_time': VALID_TIME, 'sea.hmax_ft': 0.0, 'grid.x_min_nm': X_NM[0],
           'grid.x_max_nm': X_NM[-1], 'grid.nx': X_NM.size, 'grid.y_min_nm': Y_NM[0],
           'grid.y_max_nm': Y_NM[-1], 'grid.ny': Y_NM.size}
    planner = {'use_sim_time': 'true', 'chart.projection': projection, 'land.builtin': 'false',
               'standing_goal.enabled': 'true',
               'standing_goal.xy_m': f'[{nm_to_m(GOAL_NM[0])}, {nm_to_m(GOAL_NM[1])}]',
               'ship.model': 'constant', 'ship.calm_speed_kn': 18.0}
    ship = {'chart.projection': projection, 'ship.model': 'constant', 'ship.calm_speed_kn': 18.0,
            'time_warp': 3600.0, 'fix_period_s': 600.0}
    truth = {'wave_field': 'truth/wave_field', 'current_field': 'truth/current_field'}
    client = h.Client(domain)
    try:
        waves, currents = _truth()
        stamp = cv.parse_utc(VALID_TIME)
        pubs = [client.node.create_publisher(PointCloud2, 'truth/wave_field', rp.LATCHED_QOS),
                client.node.create_publisher(PointCloud2, 'truth/current_field',
                                             rp.LATCHED_QOS)]
        pubs[0].publish(cv.wave_field_to_cloud(waves, 'map', stamp))
        pubs[1].publish(cv.current_field_to_cloud(currents, 'map', stamp))
        keys = {'odom': client.subscribe(Odometry, 'odom', DEEP),
                'fix': client.subscribe(NavSatFix, 'fix', DEEP),
                'heading': client.subscribe(Float64, 'heading_to_steer', DEEP),
                'path': client.subscribe(Path, 'planned_path', DEEP_LATCHED),
                'diag': client.subscribe(DiagnosticArray, '/diagnostics', 1000),
                'arrived': client.subscribe(Bool, 'arrived', DEEP_LATCHED)}

        def ship_once_the_planner_is_seen():
            # The voyage starts once this client has discovered the planner's outputs: a
            # path published before then would not reach it (only the last is latched).
            h.wait_until(lambda: all(client.node.count_publishers(topic) >= 1
                                     for topic in ('planned_path', 'heading_to_steer')),
                         TIMEOUT)
            return h.NodeProcess(h.SHIP_SIMULATOR, domain, log_dir, ship, remaps=truth)
        with h.running(lambda: h.NodeProcess(h.SYNTHETIC_SEA, domain, log_dir, sea),
                       lambda: h.NodeProcess(h.ROUTE_PLANNER, domain, log_dir, planner),
                       ship_once_the_planner_is_seen) as procs:
            def past_goal():
                return any(m.data for m in client.messages(keys['arrived']))
            h.wait_until(past_goal, 2 * TIMEOUT)
            time.sleep(1.0)   # a few fixes after the arrival (3600x: 6 fixes a second)
            logs = {p.name: p.log() for p in procs}
            if os.environ.get('UNDERWAY_E2E_LOGS'):
                for name, text in logs.items():
                    print(f'--- {projection} {name}\n{text}')
            alive = {p.name: p.alive() for p in procs}
        yield {name: client.messages(key) for name, key in keys.items()}, logs, alive
    finally:
        client.close()


@pytest.fixture(scope='module')
def voyage(tmp_path_factory):
    """Sail the voyage on the flat chart (frame metres are true metres): odom only."""
    yield from _sail(tmp_path_factory, 'flat', 19)


@pytest.fixture(scope='module')
def voyage_on_earth(tmp_path_factory):
    """Sail the voyage on route_planner's Lambert chart: NavSatFix and odom."""
    yield from _sail(tmp_path_factory, 'lambert', 21)


BOTH = pytest.mark.parametrize('which', ['voyage', 'voyage_on_earth'])


def _sailing(got):
    """Return the odometry once the ship sails (the first fix is repeated until it does)."""
    odom = got['odom']
    stamps = [cv.stamp_to_ns(m.header.stamp) for m in odom]
    first = stamps.index(stamps[0])
    return [m for m, s in zip(odom, stamps) if s > stamps[first]]


@BOTH
def test_the_nodes_run_and_the_ship_sails(which, request):
    got, logs, alive = request.getfixturevalue(which)
    assert all(alive.values()), logs
    assert 'Traceback' not in ''.join(logs.values()), logs
    assert len(_sailing(got)) > 20, logs


@BOTH
def test_every_fix_is_steered(which, request):
    got, logs, _ = request.getfixturevalue(which)
    paths = {cv.stamp_to_ns(p.header.stamp) for p in got['path']}
    fixes = [cv.stamp_to_ns(m.header.stamp) for m in _sailing(got)]
    # Every fix up to the arrival has its remaining route (published with its heading).
    arrival = [m.pose.pose.position.x < nm_to_m(GOAL_NM[0]) for m in _sailing(got)]
    sailed = [s for s, before in zip(fixes, arrival) if before]
    assert len(sailed) > 20
    missing = [s for s in sailed if s not in paths]
    assert not missing, (missing, logs['route_planner'])
    assert len(got['heading']) >= len(sailed)


@BOTH
def test_the_ship_reaches_the_goal_within_2_nm(which, request):
    got, logs, _ = request.getfixturevalue(which)
    xy = np.array([[m.pose.pose.position.x, m.pose.pose.position.y] for m in got['odom']])
    goal = nm_to_m(np.array(GOAL_NM))
    best = math.inf
    for p0, p1 in zip(xy[:-1], xy[1:]):
        d = p1 - p0
        s = 0.0 if not d.any() else min(max(float((goal - p0) @ d / (d @ d)), 0.0), 1.0)
        best = min(best, float(np.hypot(*(p0 + s * d - goal))))
    assert best <= nm_to_m(2.0), (best, logs['route_planner'])


@BOTH
def test_after_the_arrival_the_ship_holds_instead_of_circling(which, request):
    """'arrived' True once past the goal; from then on every fix is at the same place."""
    got, logs, _ = request.getfixturevalue(which)
    assert [m.data for m in got['arrived']][-1] is True, logs['route_planner']
    xy = np.array([[m.pose.pose.position.x, m.pose.pose.position.y] for m in got['odom']])
    past = np.flatnonzero(xy[:, 0] >= nm_to_m(GOAL_NM[0]))
    assert past.size >= 3, logs['ship_simulator']
    # It stops at its first fix past the goal (a fix, 600 s at ~18 kn, at most beyond), or
    # the next if the heading that answered that fix came in before 'arrived'.
    assert xy[past[1], 0] - nm_to_m(GOAL_NM[0]) <= 2 * 600.0 * kn_to_ms(19.0)
    assert np.all(np.hypot(*(xy[past[1]:] - xy[past[1]]).T) == 0.0), xy[past[0]:]


def test_cross_track_and_distance_to_go_by_hand_on_the_straight_route(voyage):
    got, logs, _ = voyage
    where = {cv.stamp_to_ns(m.header.stamp): (m.pose.pose.position.x, m.pose.pose.position.y)
             for m in got['odom']}
    checked, off = 0, 0.0
    for msg in got['diag']:
        for status in msg.status:
            v = _values(status)
            stamp = int(v.get('fix_stamp_ns', '0'))
            if stamp not in where or v.get('cross_track_error_nm') in (None, 'nan'):
                continue
            x, y = where[stamp]
            if x > nm_to_m(GOAL_NM[0] - 10.0) or v.get('replans') not in ('0', None):
                continue
            assert float(v['cross_track_error_nm']) == pytest.approx(-y / 1852.0, abs=1e-3)
            assert float(v['distance_to_go_nm']) == pytest.approx(
                GOAL_NM[0] - x / 1852.0, abs=1e-3)  # 6 digits
            checked += 1
            off = max(off, abs(y) / 1852.0)
    assert checked >= 10, logs['route_planner']
    assert off > 0.05   # the truth's current set the ship off the track: the sign is tested


def test_the_remaining_route_starts_at_the_ship_and_is_timed_by_hand(voyage):
    got, _, _ = voyage
    where = {cv.stamp_to_ns(m.header.stamp): (m.pose.pose.position.x, m.pose.pose.position.y)
             for m in got['odom']}
    checked = arrived = 0
    for path in got['path']:
        stamp = cv.stamp_to_ns(path.header.stamp)
        if stamp not in where or len(path.poses) < 2:
            continue
        xy, eta, heading, _ = cv.path_to_arrays(path)
        assert xy[0] == pytest.approx(where[stamp], abs=1e-6)
        assert eta[0] == pytest.approx(0.0, abs=1e-6)
        if where[stamp][0] > nm_to_m(GOAL_NM[0]):     # arrived: nothing left to sail
            assert xy.tolist() == [list(where[stamp])] * 2 and eta[-1] == 0.0
            arrived += 1
            continue
        length = float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))
        assert eta[-1] == pytest.approx(length / SPEED_MS, rel=1e-6)
        first = xy[1] - xy[0]
        assert heading[0] == pytest.approx(math.atan2(first[1], first[0]), abs=1e-6)
        assert xy[-1] == pytest.approx(nm_to_m(np.array(GOAL_NM)), abs=1.0)
        checked += 1
    assert checked >= 10 and arrived >= 1


def test_ship_simulator_exits_0_on_two_sigints_50_ms_apart(tmp_path):
    """The clock running, two SIGINTs: exit status 0 and no traceback."""
    from rosgraph_msgs.msg import Clock
    domain = h.domain_id(23)
    client = h.Client(domain)
    try:
        waves, _ = _truth()
        pub = client.node.create_publisher(PointCloud2, 'wave_field', rp.LATCHED_QOS)
        pub.publish(cv.wave_field_to_cloud(waves, 'map', cv.parse_utc(VALID_TIME)))
        clock = client.subscribe(Clock, '/clock', DEEP)
        with h.running(lambda: h.NodeProcess(h.SHIP_SIMULATOR, domain, tmp_path,
                                             {'chart.projection': 'flat',
                                              'wait_for_command': 'false'})) as (proc,):
            assert client.wait_for_message(clock, timeout=TIMEOUT) is not None, proc.log()
            proc.process.send_signal(signal.SIGINT)
            time.sleep(0.05)
            proc.process.send_signal(signal.SIGINT)
            rc = proc.process.wait(timeout=10.0)
            log = proc.log()
        assert rc == 0 and 'Traceback' not in log, log
    finally:
        client.close()


def test_on_the_earth_the_fixes_are_navsatfix_and_steered_from_them(voyage_on_earth):
    """The Lambert chart: one NavSatFix per odometry, and the planner steered from 'fix'."""
    got, logs, _ = voyage_on_earth
    fixes = {cv.stamp_to_ns(m.header.stamp) for m in got['fix']}
    assert fixes and fixes == {cv.stamp_to_ns(m.header.stamp) for m in got['odom']}
    sources = {_values(s).get('fix_source') for m in got['diag'] for s in m.status}
    assert 'fix' in sources, logs['route_planner']

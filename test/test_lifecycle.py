# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
route_planner as a Nav2 user meets it (issue #9), over real DDS in domains of its own.

Clean exits on SIGINT and SIGTERM with a goal present, the lifecycle
transitions, plan_route during start-up, an empty start, a standing and a
latched goal, and a plan_route that answers within ``solver.timeout_s``
while a slow solve runs.  Nodes run as subprocesses (ship_routing.ros.launcher).
"""

import signal
import time

from conftest import PACKAGE_ROOT
from diagnostic_msgs.msg import DiagnosticArray
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState
from lifecycle_msgs.srv import GetState
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
import pytest
from ship_routing.ros import conversions as cv
from ship_routing.ros import launcher as h
from ship_routing.ros import route_planner as rp
from ship_routing.ros.errors import ErrorCode
from ship_routing.units import nm_to_m

pytestmark = pytest.mark.ros

SEA = {'valid_time': '2026-01-15T00:00:00Z', 'grid.nx': 41, 'grid.ny': 21}
CONFIG = PACKAGE_ROOT / 'config' / 'route_planner.yaml'
GOAL_XY = (nm_to_m(4800.0), 0.0)
STATUS = '/route_planner: route'
TIMEOUT = 60.0


def _value(status, key):
    return next((kv.value for kv in status.values if kv.key == key), None)


class Trial:
    """Nodes of one test in a domain of their own, and a client there."""

    def __init__(self, offset, tmp_path):
        self.domain = h.domain_id(offset)
        self.log_dir = tmp_path
        self.procs = []
        self.client = h.Client(self.domain)
        self.diag = self.client.subscribe(DiagnosticArray, '/diagnostics', 50)
        self.paths = self.client.subscribe(Path, 'planned_path', rp.LATCHED_QOS)
        self._pubs = {}

    def start(self, module, params=None, config=None, name=None):
        """Start a node; return its NodeProcess."""
        proc = h.NodeProcess(module, self.domain, self.log_dir, params, config, name)
        self.procs.append(proc)
        return proc

    def planner(self, params=None, name='route_planner'):
        """Start route_planner with config/route_planner.yaml and ``params`` (no coastline)."""
        # Hamilton's sea is not on the earth: the shipped coastline would cover its goal.
        return self.start(h.ROUTE_PLANNER, {'land.builtin': 'false', **(params or {})}, CONFIG,
                          name)

    def close(self):
        """Stop every node and the client."""
        for proc in reversed(self.procs):
            proc.stop()
        self.client.close()

    def status(self, predicate, timeout=TIMEOUT):
        """Return the newest route status satisfying ``predicate`` or None."""
        def mine(msg):
            return any(s.name == STATUS and predicate(s) for s in msg.status)
        msg = self.client.wait_for_message(self.diag, mine, timeout)
        return None if msg is None else next(s for s in msg.status
                                             if s.name == STATUS and predicate(s))

    def code_seen(self, code, timeout=TIMEOUT):
        """Return the newest status with error ``code``, or None."""
        return self.status(lambda s: _value(s, 'error_code') == str(int(code)), timeout)

    def publish(self, topic, msg, qos, wait=True):
        """Publish from the client (once a subscriber has matched, if ``wait``)."""
        if topic not in self._pubs:
            self._pubs[topic] = self.client.node.create_publisher(type(msg), topic, qos)
        pub = self._pubs[topic]
        assert not wait or h.wait_until(lambda: pub.get_subscription_count() > 0, TIMEOUT)
        pub.publish(msg)

    def plan(self, start_xy=(0.0, 0.0), goal_xy=GOAL_XY, start_frame='map', timeout=TIMEOUT):
        """Call plan_route; return (path, seconds from the request sent to the answer)."""
        request = GetPlan.Request()
        request.start.header.frame_id = start_frame
        request.goal.header.frame_id = 'map'
        request.start.pose.position.x, request.start.pose.position.y = map(float, start_xy)
        request.goal.pose.position.x, request.goal.pose.position.y = map(float, goal_xy)
        response, took = self.client.timed_call(GetPlan, 'plan_route', request, timeout)
        return response.plan, took

    def state(self):
        """Return the planner's lifecycle state label."""
        return self.client.call(GetState, 'route_planner/get_state', GetState.Request(),
                                TIMEOUT).current_state.label

    def transition(self, transition_id):
        """Ask the planner for a lifecycle transition; return success."""
        request = ChangeState.Request()
        request.transition.id = transition_id
        return self.client.call(ChangeState, 'route_planner/change_state', request,
                                TIMEOUT).success


@pytest.fixture
def trials(tmp_path):
    """Yield ``make(offset)`` -> a Trial in domain ``h.domain_id(offset)``; all are closed."""
    made = []

    def make(offset):
        made.append(Trial(offset, tmp_path))
        return made[-1]
    try:
        yield make
    finally:
        for t in made:
            t.close()


def goal_pose(xy=GOAL_XY, stamp_ns=0):
    """Return a goal PoseStamped in 'map'."""
    return cv.xy_to_pose(xy, 'map', stamp_ns)


# --- (1) clean shutdown -------------------------------------------------------------

@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_signal_with_a_goal_present_exits_zero_without_a_traceback(trials, sig):
    trial = trials(10)
    trial.start(h.SYNTHETIC_SEA, SEA)
    planner = trial.planner()
    trial.publish('goal_pose', goal_pose(), rp.POSE_QOS)
    assert trial.client.wait_for_message(trial.paths, timeout=TIMEOUT) is not None, \
        planner.log()
    # A new goal starts a replan; the signal arrives while it runs (or right after).
    trial.publish('goal_pose', goal_pose((nm_to_m(4700.0), nm_to_m(100.0)), 1), rp.POSE_QOS)
    time.sleep(0.05)
    planner.process.send_signal(sig)
    assert planner.process.wait(timeout=20.0) == 0, planner.log()
    log = planner.log()
    assert 'Traceback' not in log and 'RCLError' not in log, log


# --- (2) lifecycle ---------------------------------------------------------------------

def test_lifecycle_transitions_gate_planning(trials):
    trial = trials(11)
    trial.start(h.SYNTHETIC_SEA, SEA)
    planner = trial.planner({'autostart': 'false'})
    assert trial.state() == 'unconfigured'
    probe = trial.client.node.create_client(GetPlan, 'plan_route')
    assert not probe.wait_for_service(timeout_sec=1.0)  # no service before configure
    assert trial.transition(Transition.TRANSITION_CONFIGURE)
    assert trial.state() == 'inactive'
    path, _ = trial.plan()
    assert path.poses == []
    status = trial.code_seen(rp.NOT_ACTIVE)
    assert status is not None and 'inactive, not active' in status.message
    assert trial.client.messages(trial.paths) == []  # an inactive node publishes no plan
    assert trial.transition(Transition.TRANSITION_ACTIVATE)
    assert trial.state() == 'active'
    path, _ = trial.plan()
    assert len(path.poses) > 2, planner.log()
    assert trial.transition(Transition.TRANSITION_DEACTIVATE)
    assert trial.plan()[0].poses == []
    assert trial.transition(Transition.TRANSITION_CLEANUP)
    assert trial.state() == 'unconfigured'
    # Configured again, the latched wave field comes back and the node plans again.
    assert trial.transition(Transition.TRANSITION_CONFIGURE)
    assert trial.transition(Transition.TRANSITION_ACTIVATE)
    again, _ = trial.plan()
    assert [p.pose for p in again.poses] == [p.pose for p in path.poses]
    assert trial.transition(Transition.TRANSITION_ACTIVE_SHUTDOWN)
    assert trial.state() == 'finalized'
    assert planner.alive()


def test_a_call_during_start_up_waits_for_the_latched_field(trials):
    trial = trials(12)
    trial.start(h.SYNTHETIC_SEA, SEA)
    time.sleep(0.5)
    planner = trial.planner()
    # Called the moment the service appears: it must wait for the latched wave field.
    path, _ = trial.plan()
    assert len(path.poses) > 2, planner.log()
    assert 'refused (250' not in planner.log()


def test_without_a_sea_the_call_answers_250_after_startup_wait(trials):
    trial = trials(13)
    planner = trial.planner({'startup_wait_s': 1.0})
    path, took = trial.plan()
    # Timed from the request (the planner's start-up on a busy machine left out): it waits
    # the 1 s for the wave field, never the solver.timeout_s of 30 s, or for ever.
    assert path.poses == [] and 1.0 <= took < 10.0
    status = trial.code_seen(ErrorCode.NO_WAVE_FIELD)
    assert status is not None and 'within startup_wait_s 1 s' in status.message
    # The field arrives: the 250 clears (the cause went away).
    trial.start(h.SYNTHETIC_SEA, SEA)
    assert trial.status(lambda s: _value(s, 'has_wave_field') == 'true'
                        and _value(s, 'error_code') == '0') is not None, planner.log()


# --- (5) start and goal ----------------------------------------------------------------

def test_empty_start_plans_from_the_current_start(trials):
    trial = trials(14)
    trial.start(h.SYNTHETIC_SEA, SEA)
    start = (nm_to_m(120.0), nm_to_m(-60.0))
    trial.planner({'default_start_xy_m': f'[{start[0]}, {start[1]}]'})
    path, _ = trial.plan(start_xy=(0.0, 0.0), start_frame='')
    first = path.poses[0].pose.position
    assert (first.x, first.y) == pytest.approx(start, abs=1e-6)
    # A start_pose becomes the current start.
    moved = goal_pose((nm_to_m(240.0), 0.0))
    trial.publish('start_pose', moved, rp.POSE_QOS)
    time.sleep(0.5)
    path, _ = trial.plan(start_frame='')
    first = path.poses[0].pose.position
    assert (first.x, first.y) == pytest.approx((nm_to_m(240.0), 0.0), abs=1e-6)


def test_standing_goal_and_latched_goal_survive_a_restart(trials):
    trial = trials(15)
    trial.start(h.SYNTHETIC_SEA, SEA)
    standing = (nm_to_m(3000.0), nm_to_m(60.0))
    trial.planner({'standing_goal.enabled': 'true',
                   'standing_goal.xy_m': f'[{standing[0]}, {standing[1]}]'})
    msg = trial.client.wait_for_message(trial.paths, timeout=TIMEOUT)
    assert msg is not None
    last = msg.poses[-1].pose.position
    assert (last.x, last.y) == pytest.approx(standing, abs=1e-6)
    trial.procs.pop().stop()
    # A latched goal: a planner started after it was published still receives it.
    latched = (nm_to_m(4200.0), nm_to_m(-120.0))
    trial.publish('goal_pose', goal_pose(latched, 5), rp.LATCHED_QOS, wait=False)
    trial.client.clear(trial.paths)
    planner = trial.planner(name='route_planner_2')

    def reaches_latched(m):
        p = m.poses[-1].pose.position if m.poses else None
        return p is not None and abs(p.x - latched[0]) < 1e-6 and abs(p.y - latched[1]) < 1e-6
    assert trial.client.wait_for_message(trial.paths, reaches_latched, TIMEOUT) is not None, \
        planner.log()


# --- (3) time limits -------------------------------------------------------------------

SLOW = {'solver.method': 'relaxation', 'solver.station_spacing_nm': 2.0,
        'solver.tolerance_nm': 1e-6, 'solver.max_sweeps': 1000000, 'solver.timeout_s': 2.0}


def test_plan_route_during_a_slow_solve_answers_within_the_timeout(trials):
    trial = trials(16)
    trial.start(h.SYNTHETIC_SEA, SEA)
    planner = trial.planner(SLOW)
    assert trial.status(lambda s: _value(s, 'has_wave_field') == 'true') is not None
    trial.publish('goal_pose', goal_pose(), rp.POSE_QOS)   # starts a slow replan
    time.sleep(0.5)
    path, took = trial.plan()
    assert path.poses == [] and took < 2.0 + 2.0, planner.log()
    status = trial.code_seen(ErrorCode.TIMEOUT)
    assert status is not None and 'solver.timeout_s 2 s' in status.message
    assert planner.alive()
    planner.process.send_signal(signal.SIGINT)
    assert planner.process.wait(timeout=20.0) == 0, planner.log()
    log = planner.log()
    assert 'Traceback' not in log, log[log.find('Traceback') - 300:]


#: Seconds from the first 'planning' status to the SIGINT, one planner each: the executor's
#: wait set and rclpy's shutdown of the context race, so the signal lands at several points.
SIGINT_DELAYS_S = (0.0, 0.3, 1.0)


def test_sigint_during_a_slow_solve_exits_zero_without_a_traceback(trials):
    """SIGINT mid-solve, at several delays: exit 0, no RCLError (a CI run saw one: exit 1)."""
    trial = trials(17)
    trial.start(h.SYNTHETIC_SEA, SEA)
    # A latched goal: each planner started below receives it and starts a slow solve.
    trial.publish('goal_pose', goal_pose(), rp.LATCHED_QOS, wait=False)
    for k, delay_s in enumerate(SIGINT_DELAYS_S):
        trial.client.clear(trial.diag)
        planner = trial.planner({**SLOW, 'solver.timeout_s': 120.0}, name=f'route_planner_{k}')
        planning = trial.status(lambda s: s.message == 'planning'
                                and _value(s, 'has_wave_field') == 'true')
        assert planning is not None, planner.log()
        time.sleep(delay_s)
        # Still solving (no plan yet) when the signal arrives.
        assert trial.client.messages(trial.paths) == [], planner.log()
        planner.process.send_signal(signal.SIGINT)
        assert planner.process.wait(timeout=20.0) == 0, planner.log()
        log = planner.log()
        assert 'Traceback' not in log and 'RCLError' not in log, log

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route_planner node in this process (no DDS traffic): bounds and messages of issue 18.

A replan never runs past ``solver.timeout_s`` + 1 s in a slow sea; GetPlan's
``tolerance`` moves a goal to the nearest navigable one as Nav2 does;
refusals 203-208 name the input that caused them; ``field_to_path_ms``
counts from the input that triggered the replan; no great circle is shown
with ETAs the diagnostics contradict; an inactive node shows no plan.
"""

import math
import threading
import time

from geometry_msgs.msg import PoseStamped
from nav_msgs.srv import GetPlan
import numpy as np
from planner_in_process import active_planner, give_waves
import pytest
from rclpy.parameter import Parameter
from ship_routing.ros import conversions as cv
from ship_routing.ros import warm_plan
from ship_routing.ros.errors import ErrorCode
from ship_routing.sea import fields
from ship_routing.sea import hamilton_sea
from ship_routing.units import nm_to_m

rclpy = pytest.importorskip('rclpy')
rp = pytest.importorskip('ship_routing.ros.route_planner')

STAMP_NS = cv.parse_utc('2026-01-15T00:00:00Z')
X = nm_to_m(np.linspace(0.0, 1200.0, 41))
Y = nm_to_m(np.linspace(-300.0, 300.0, 21))

#: How long a test waits for an answer that must come (a loaded 2-core machine): generous,
#: as it is no bound of the node's; the bounds are measured from the job's own deadline.
WAIT_S = 60.0
#: The node's bound: no solve answers more than this after its solver.timeout_s deadline.
OVERRUN_S = 1.0


class _SlowWaves(fields.WaveField):
    """A wave field whose every sample takes DELAY_S longer."""

    DELAY_S = 0.05

    def sample(self, *args, **kwargs):
        time.sleep(self.DELAY_S)
        return super().sample(*args, **kwargs)


def _waves(cls=fields.WaveField, hs=None):
    w = hamilton_sea.HamiltonSea(20.0, w1_nm=300.0, w2_nm=900.0).to_wave_field(X, Y)
    return cls(X, Y, w.hs if hs is None else hs, w.dir_x, w.dir_y)


@pytest.fixture
def node():
    """
    Return an active RoutePlanner in this process (called directly, no executor).

    Its solver.timeout_s is generous (a loaded machine's plans finish); the
    timeout tests set 1 s themselves.
    """
    with active_planner(31, {'startup_wait_s': 0.0, 'land.builtin': False,
                             'solver.timeout_s': WAIT_S,
                             # Missing data stands for closed water here: no sea-over-land fill.
                             'sea_over_land_cells': 0}) as planner:
        yield planner


def _give_waves(node, field):
    give_waves(node, field, STAMP_NS)


def test_configure_plans_the_miniature_sea_in_a_thread_that_ends(node):
    """warm_plan's plan (the first plan's kernels) runs beside configure and ends by itself."""
    assert node._warm is not None and node._warm.name == 'warm_plan'
    node._warm.join(WAIT_S)
    assert not node._warm.is_alive()


def test_the_miniature_plan_gives_way_to_the_first_wave_field(monkeypatch):
    """A wave_field stops it at its next check, so that it never competes with the plan."""
    began, stopped = threading.Event(), threading.Event()

    def run(ship, settings, cells, stop):
        began.set()
        while not stop():
            time.sleep(0.002)
        stopped.set()
        raise warm_plan.Stopped()
    monkeypatch.setattr(warm_plan, 'run', run)
    with active_planner(35, {'startup_wait_s': 0.0, 'land.builtin': False,
                             'solver.timeout_s': WAIT_S, 'sea_over_land_cells': 0}) as planner:
        assert began.wait(WAIT_S)
        time.sleep(0.05)
        assert not stopped.is_set()          # waiting for the fields, it goes on
        planner._on_wave_field(cv.wave_field_to_cloud(_waves(), 'map', STAMP_NS))
        assert stopped.wait(WAIT_S)
        planner._warm.join(WAIT_S)
        assert not planner._warm.is_alive()


def _pose(xy):
    pose = PoseStamped()
    pose.header.frame_id = 'map'
    pose.pose.position.x, pose.pose.position.y = (float(v) for v in xy)
    return pose


def _error(node):
    with node._lock:
        return node._error


def _wait(predicate, timeout_s):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.01)
    return predicate()


def _watch(node, monkeypatch):
    """
    Return ``(jobs, refused, event)``: the node's Jobs as made, its refusals and their times.

    ``refused`` is a list of ``(monotonic time, code)``; ``event`` is set at
    each, so a test waits on the refusal itself rather than polling.
    """
    jobs, refused = [], []
    refused_event = threading.Event()

    class Recorded(rp.Job):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            jobs.append(self)

    monkeypatch.setattr(rp, 'Job', Recorded)
    refuse = node._refuse

    def recorded(err, source):
        refused.append((time.monotonic(), getattr(err, 'code', None)))
        refuse(err, source)
        refused_event.set()
    monkeypatch.setattr(node, '_refuse', recorded)
    return jobs, refused, refused_event


def _warm():
    """
    Plan once in this process in a fast sea, on a node of its own (no goal left in the tested one).

    A process's first solve builds numba ufunc wrappers (heading's still-water
    speed: numba's compiler, 0.3-1 s on a loaded machine) where no cancel is
    checked; the bound tested is the solve's own, in a process that has planned.
    """
    with active_planner(39, {'startup_wait_s': 0.0, 'land.builtin': False,
                             'solver.timeout_s': WAIT_S, 'sea_over_land_cells': 0}) as other:
        _give_waves(other, _waves())
        assert other.plan_now('plan_route', (X[2], 0.0), (X[-3], 0.0)) is not None, \
            _error(other)


def test_a_replan_in_a_slow_sea_ends_within_a_second_of_the_timeout(node, monkeypatch):
    """
    solver.timeout_s = 1 s: the replan answers 207 within 1 s of its deadline, and is over.

    Measured from the replan's own Job (its deadline is set when the replan
    starts), so the replan thread's wake-up and a busy machine before the
    solve do not count; the solve's overrun past the deadline does.
    """
    _warm()
    node.set_parameters([Parameter('solver.timeout_s', value=1.0)])
    jobs, refused, answered = _watch(node, monkeypatch)
    _give_waves(node, _waves(_SlowWaves))
    node._on_goal(_pose((X[-3], 0.0)))
    assert answered.wait(WAIT_S), _error(node)
    at, code = refused[0]
    assert code == ErrorCode.TIMEOUT, _error(node)
    job, = jobs
    assert job.kind == 'replan' and job.timeout_s == 1.0
    assert 0.0 < at - job.deadline <= OVERRUN_S
    assert 'solver.timeout_s 1 s' in _error(node)[1]
    # The refusal is the replan's last act (the solve raised it): the thread is free next.
    assert _wait(lambda: node._replan_job is None, WAIT_S)


def test_plan_route_in_a_slow_sea_answers_within_a_second_of_the_timeout(node, monkeypatch):
    """solver.timeout_s = 1 s: plan_route answers 207 within 1 s of its deadline."""
    _warm()
    node.set_parameters([Parameter('solver.timeout_s', value=1.0)])
    jobs, refused, _ = _watch(node, monkeypatch)
    _give_waves(node, _waves(_SlowWaves))
    assert node._serve((X[2], 0.0), (X[-3], 0.0)) is None
    returned = time.monotonic()
    job, = jobs
    assert job.kind == 'plan_route' and job.timeout_s == 1.0
    assert 0.0 < returned - job.deadline <= OVERRUN_S
    assert [code for _, code in refused] == [ErrorCode.TIMEOUT]
    assert _error(node)[0] == ErrorCode.TIMEOUT


def _request(start, goal, tolerance):
    request = GetPlan.Request()
    request.start, request.goal = _pose(start), _pose(goal)
    request.tolerance = float(tolerance)
    return request


def test_plan_route_honours_the_tolerance_as_nav2_does(node):
    """A goal 10 km beyond the field: 204 without tolerance, a plan with 50 km."""
    _give_waves(node, _waves())
    goal = (X[-1] + 1.0e4, 0.0)
    response = node._on_plan_route(_request((X[2], 0.0), goal, 0.0), GetPlan.Response())
    assert response.plan.poses == []
    code, reason, _ = _error(node)
    assert code == ErrorCode.GOAL_OUTSIDE_MAP
    assert reason.endswith('(goal from the plan_route request)'), reason
    response = node._on_plan_route(_request((X[2], 0.0), goal, 5.0e4), GetPlan.Response())
    assert len(response.plan.poses) > 2, _error(node)
    end = response.plan.poses[-1].pose.position
    # The nearest navigable goal: on the field's edge, 10 km from the one asked for.
    assert (end.x, end.y) == pytest.approx((X[-1], 0.0), abs=1e-6)
    with node._lock:
        assert node._goal_xy == pytest.approx((X[-1], 0.0))
    # 5 km is not enough: refused, and the reason says the tolerance was tried.
    node._on_plan_route(_request((X[2], 0.0), goal, 5.0e3), GetPlan.Response())
    code, reason, _ = _error(node)
    assert code == ErrorCode.GOAL_OUTSIDE_MAP and 'no navigable goal within the tolerance' \
        in reason
    node._on_plan_route(_request((X[2], 0.0), goal, math.nan), GetPlan.Response())
    assert _error(node)[0] == ErrorCode.INVALID_POSE


def test_replan_refusals_name_the_input_behind_them(node):
    _give_waves(node, _waves())
    with node._lock:
        node._start_xy, node._start_src = (X[-1] + 5.0e4, 0.0), 'start_pose'
    node._on_goal(_pose((X[-3], 0.0)))
    assert _wait(lambda: _error(node)[0] == ErrorCode.START_OUTSIDE_MAP, WAIT_S), _error(node)
    assert _error(node)[1].endswith('(start from start_pose)')
    with node._lock:
        node._start_xy, node._start_src = (X[2], 0.0), 'start_pose'
    node._on_goal(_pose((X[-1] + 5.0e4, 0.0)))
    assert _wait(lambda: _error(node)[0] == ErrorCode.GOAL_OUTSIDE_MAP, WAIT_S), _error(node)
    assert _error(node)[1].endswith('(goal from goal_pose)')
    # No route at all (a wall of missing data): every input is named.
    hs = np.array(_waves().hs)
    hs[0, :, 20] = np.nan
    _give_waves(node, _waves(hs=hs))
    node._on_goal(_pose((X[-3], 1.0)))
    assert _wait(lambda: _error(node)[0] == ErrorCode.NO_VALID_PATH, WAIT_S), _error(node)
    reason = _error(node)[1]
    assert reason.count('no navigable route') == 1
    assert reason.endswith('(start from start_pose, goal from goal_pose, wave_field of '
                           '2026-01-15T00:00Z)'), reason


def test_field_to_path_ms_counts_from_the_goal_that_asked_for_the_replan(node):
    _give_waves(node, _waves())
    time.sleep(1.5)                       # the field is old news when the goal arrives
    asked = time.monotonic()
    node._on_goal(_pose((X[-3], 0.0)))
    assert _wait(lambda: math.isfinite(node._values.get('field_to_path_ms', math.nan)), WAIT_S), \
        _error(node)
    took_ms = (time.monotonic() - asked) * 1e3
    assert 0.0 < node._values['field_to_path_ms'] <= took_ms


def test_no_great_circle_is_shown_when_it_cannot_be_sailed(node):
    """A patch of missing data on the chord: the great circle has no finite time to show."""
    hs = np.array(_waves().hs)
    hs[0, 9:12, 19:22] = np.nan
    _give_waves(node, _waves(hs=hs))
    path = node.plan_now('plan_route', (X[2], 0.0), (X[-3], 0.0))
    assert path is not None and len(path.poses) > 2, _error(node)
    values = node._values
    assert values['great_circle_time_h'] == math.inf
    assert values['great_circle_note'].startswith('the great circle is not navigable')
    assert node._shown[1].poses == []
    # A navigable chord: its path and its finite time agree.
    _give_waves(node, _waves())
    node.plan_now('plan_route', (X[2], 0.0), (X[-3], 0.0))
    assert math.isfinite(node._values['great_circle_time_h'])
    assert len(node._shown[1].poses) > 2 and node._values['great_circle_note'] == ''


def test_an_inactive_node_shows_no_plan_and_shows_it_again_when_active(node):
    _give_waves(node, _waves())
    path = node.plan_now('plan_route', (X[2], 0.0), (X[-3], 0.0))
    assert path is not None
    shown = []
    node._path_pub.publish = shown.append
    node.trigger_deactivate()
    assert shown and shown[-1].poses == []
    status = node.diagnostic_status()
    assert status.message == 'inactive: planned_path is empty until activated ' \
        '(the last plan is kept)'
    node.trigger_activate()
    assert shown[-1] is path


def test_a_route_whose_etas_are_less_than_a_microsecond_apart_is_refused(node, monkeypatch):
    """Legs sailed in under 1 us: refused 208, not published with (nearly) equal stamps."""
    from types import SimpleNamespace
    from ship_routing.ros import route_planner as rp
    _give_waves(node, _waves())
    route = SimpleNamespace(eta_s=np.array([0.0, 3.0e-7, 3600.0]), message='stub',
                            xy=np.array([[X[2], 0.0], [X[2] + 1e-9, 0.0], [X[-3], 0.0]]),
                            heading=np.zeros(3))
    monkeypatch.setattr(rp.planning, 'plan',
                        lambda *args, **kwargs: SimpleNamespace(route=route, solve_s=0.0))
    assert node.plan_now('plan_route', (X[2], 0.0), (X[-3], 0.0)) is None
    code, reason, _ = _error(node)
    assert code == ErrorCode.NO_VALID_PATH
    assert 'waypoints 0 and 1 are less than 1000 ns apart in time (3e-07 s)' in reason, reason


def test_diagnostics_list_every_waypoint_where_surf_riding_was_avoided():
    """
    safety.surf_riding avoid, L = 100 m, 20 kn, 4 m 10 s following seas (waves toward +x).

    The ship slows to 1.8·√100 = 18 kn (no leg is in the surf-riding region) and
    the status lists every waypoint's avoidance and what slowing cost; a rule
    on without ship.length_m is refused, naming it.
    """
    with active_planner(32, {'startup_wait_s': 0.0, 'land.builtin': False,
                             'sea_over_land_cells': 0, 'ship.model': 'constant',
                             'ship.calm_speed_kn': 20.0, 'ship.length_m': 100.0,
                             'safety.surf_riding': 'avoid'}) as planner:
        ones = np.ones((Y.size, X.size))
        _give_waves(planner, fields.WaveField(X, Y, 4.0 * ones, ones, 0.0 * ones,
                                              tp=10.0 * ones))
        path = planner.plan_now('plan_route', (X[2], 0.0), (X[-3], 0.0))
        assert path is not None, _error(planner)
        values = dict(planner._values)
        n = len(path.poses) - 1
        assert values['safety_rules'] == 'surf_riding avoid'
        assert values['safety_events'] == n
        assert all('avoided surf riding: slowed 20.0 -> ' in values['safety_wp%03d' % k]
                   for k in range(n))
        hours = values['travel_time_h']
        assert 0.0 < values['safety_avoided_cost_h'] < hours
        status = {kv.key: kv.value for kv in planner.diagnostic_status().values}
        assert status['safety_events'] == str(n) and 'safety_wp000' in status
        assert rp.check_parameters({**{s.name: s.default for s in rp.PARAMETERS},
                                    'safety.parametric_rolling': 'warn',
                                    'ship.length_m': 100.0}).startswith(
            'ship.roll_period_s must be > 0 with safety.parametric_rolling: warn')


def test_a_wave_field_is_filled_and_fitted_when_it_arrives_and_a_bad_one_refused_there():
    """
    A wave field missing its coastal columns is filled 3 cells at receipt, before any plan.

    No goal is given, so nothing plans: the held field is already the
    filled one (columns 30..32 of 41 opened, 33.. still missing), its
    splines fitted, and the opened cells kept for the coast guard; the
    received field is not held.  A field with hs above
    limits.max_field_wave_height_m is then refused at receipt with its
    value, and the filled field stays; a plan then uses it, refilling nothing.
    """
    with active_planner(38, {'startup_wait_s': 0.0, 'land.builtin': False,
                             'sea_over_land_cells': 3}) as planner:
        ones = np.ones((Y.size, X.size))
        hs = 2.0 * ones
        hs[:, 30:] = np.nan
        given = fields.WaveField(X, Y, hs, ones, 0.0 * ones)
        planner._on_wave_field(cv.wave_field_to_cloud(given, 'map', STAMP_NS))
        with planner._lock:
            held, prepared = planner._waves[0], planner._prepared
        assert _error(planner)[0] == ErrorCode.NONE
        assert held is prepared.field and prepared.cells == 3
        assert np.isfinite(held.hs[:, :, :33]).all() and np.isnan(held.hs[:, :, 33:]).all()
        np.testing.assert_array_equal(held.hs[:, :, 30:33], 2.0)
        assert held._coef_count == 3                   # fitted before the first sample
        expected = np.zeros((Y.size, X.size), dtype=bool)
        expected[:, 30:33] = True
        np.testing.assert_array_equal(prepared.opened.land, expected)
        bad = fields.WaveField(X, Y, 40.0 * ones, ones, 0.0 * ones)
        planner._on_wave_field(cv.wave_field_to_cloud(bad, 'map', STAMP_NS))
        code, reason, source = _error(planner)
        assert code == ErrorCode.INVALID_WAVE_FIELD and source == 'wave_field'
        assert '40' in reason and 'hs' in reason, reason
        with planner._lock:
            assert planner._waves[0] is held and planner._prepared is prepared
        path = planner.plan_now('plan_route', (X[2], 0.0), (X[28], 0.0))
        assert path is not None, _error(planner)
        assert planner.prepared_waves(held, prepared, 3) is prepared   # nothing refilled


def test_a_field_message_released_at_receipt_is_not_needed_to_replan():
    """
    The subscription's messages are emptied once decoded; every later plan is the same.

    The same wave field (coastal columns missing: filled at receipt) and
    current go to two nodes, one releasing the messages' data as its
    subscriptions do, one keeping them.  The released clouds are empty,
    and both nodes plan the same routes bit for bit (paths and ETAs
    equal) to a goal, to a new goal, and back to the first: nothing is
    decoded again from a message, and the filled field held is reused.
    """
    ones = np.ones((Y.size, X.size))
    hs = 2.0 * ones
    hs[:, 33:] = np.nan
    given = fields.WaveField(X, Y, hs, ones, 0.0 * ones)
    current = fields.CurrentField(X, Y, 0.3 * ones, -0.2 * ones)
    start, goals = (X[2], 0.0), [(X[28], 0.0), (X[25], Y[15]), (X[28], 0.0)]
    routes = {}
    for release in (False, True):
        with active_planner(34 + release, {'startup_wait_s': 0.0, 'land.builtin': False,
                                           'sea_over_land_cells': 3}) as planner:
            waves = cv.wave_field_to_cloud(given, 'map', STAMP_NS)
            currents = cv.current_field_to_cloud(current, 'map', STAMP_NS)
            planner._on_wave_field(waves, release=release)
            planner._on_current_field(currents, release=release)
            assert _error(planner)[0] == ErrorCode.NONE, _error(planner)
            assert (len(waves.data) == 0) is release and (len(currents.data) == 0) is release
            routes[release] = []
            for goal in goals:
                path = planner.plan_now('plan_route', start, goal)
                assert path is not None, _error(planner)
                xy, eta, _, _ = cv.path_to_arrays(path)
                routes[release].append((xy, eta))
    for (xy, eta), (kept_xy, kept_eta) in zip(routes[True], routes[False]):
        np.testing.assert_array_equal(xy, kept_xy)
        np.testing.assert_array_equal(eta, kept_eta)
    first, second, again = routes[True]
    assert not np.array_equal(first[0][-1], second[0][-1])     # a new goal: a new route
    np.testing.assert_array_equal(again[0], first[0])
    np.testing.assert_array_equal(again[1], first[1])


def test_the_first_plan_after_configure_builds_no_numba_ufunc(monkeypatch):
    """
    Configuring builds heading's still-water ufunc; the first plan then builds none.

    The ufunc's wrapper needs numba's compiler (0.3-1 s) where the solve's
    deadline does not see it: it must be made before the first solve.
    """
    from ship_routing.sea import heading
    heading._still_water_speed.cache_clear()
    with active_planner(38, {'startup_wait_s': 0.0, 'land.builtin': False,
                             'solver.timeout_s': WAIT_S, 'sea_over_land_cells': 0}) as planner:
        assert heading._still_water_speed.cache_info().currsize == 1
        hits = heading._still_water_speed.cache_info().hits

        def no_build(*args, **kwargs):
            raise AssertionError('a ufunc built during a plan')

        monkeypatch.setattr(heading.numba, 'vectorize', no_build)
        _give_waves(planner, _waves())
        assert planner.plan_now('plan_route', (X[2], 0.0), (X[-3], 0.0)) is not None, \
            _error(planner)
        info = heading._still_water_speed.cache_info()
        # Built once, at configure; this plan's prices come from the compiled passes, which
        # need no ufunc (a ship or a sea they do not take uses it, and counts a hit).
        assert info.misses == 1 and info.hits >= hits

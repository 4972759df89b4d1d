# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route_planner node's ship file and objective (issue #20), in this process.

In calm water with P ∝ V³ the least fuel for distance d and time T is the
constant speed d/T (SPEC §11): the node's plan must be it, publish it per
pose on ``route_speed_through_water`` and report fuel, CO₂, mean speed and
power on the diagnostics; bad values are refused naming the parameter and
the value, and the last good plan stays.
"""

import math
import pathlib

import numpy as np
from planner_in_process import active_planner, give_waves
import pytest
from rclpy.parameter import Parameter
from ship_routing.ros import conversions as cv
from ship_routing.sea import fields
from ship_routing.units import kn_to_ms, ms_to_kn, nm_to_m
import yaml

rclpy = pytest.importorskip('rclpy')
rp = pytest.importorskip('ship_routing.ros.route_planner')
pytestmark = pytest.mark.ros

STAMP_NS = cv.parse_utc('2026-01-15T00:00:00Z')
X = nm_to_m(np.linspace(0.0, 1200.0, 41))
Y = nm_to_m(np.linspace(-300.0, 300.0, 21))
START, GOAL = (float(X[2]), 0.0), (float(X[-3]), 0.0)
D = GOAL[0] - START[0]
MCR, SFOC = 30000.0, 170.0
C_KW = MCR / kn_to_ms(25.0) ** 3


def _ship_file(path, waves='none'):
    data = {'length_m': 230.0, 'beam_m': 32.2, 'draught_m': 10.8, 'block_coefficient': 0.651,
            'calm_power_kw': [[float(v), float(MCR * (v / 25.0) ** 3)]
                              for v in np.arange(10.0, 25.001, 0.05)],
            'mcr_kw': MCR, 'sfoc_g_per_kwh': SFOC, 'fuel': 'HFO',
            'propulsive_efficiency': 0.7, 'waves': waves}
    path.write_text(yaml.safe_dump(data))
    return str(path)


def _iso(seconds):
    return cv.ns_to_utc(STAMP_NS + int(round(seconds * 1e9))).strftime('%Y-%m-%dT%H:%M:%S.%fZ')


@pytest.fixture
def node(tmp_path):
    """Return an active RoutePlanner on a flat chart with the cube-law ship file."""
    with active_planner(33, {'startup_wait_s': 0.0, 'land.builtin': False,
                             'sea_over_land_cells': 0, 'chart.projection': 'flat',
                             'solver.timeout_s': 60.0,
                             'ship.file': _ship_file(tmp_path / 'cube.yaml')}) as planner:
        yield planner


def _give_waves(node, field):
    give_waves(node, field, STAMP_NS)


def _calm(tp=None):
    zeros = np.zeros((Y.size, X.size))
    return fields.WaveField(X, Y, zeros, zeros + 1.0, zeros,
                            tp=None if tp is None else zeros + tp)


def _set(node, **values):
    params = [Parameter(name.replace('__', '.'), value=v) for name, v in values.items()]
    return node.set_parameters_atomically(params)


def test_fuel_by_an_rta_sails_d_over_t_and_reports_it(node):
    """Objective fuel, arrive_by = departure + d/15 kn: V = d/T on every leg, SFOC·c·d³/T²."""
    t = D / kn_to_ms(15.0)
    assert _set(node, objective='fuel', arrive_by=_iso(t)).successful
    _give_waves(node, _calm())
    path = node.plan_now('plan_route', START, GOAL)
    assert path is not None, node._error
    eta = np.array([cv.stamp_to_ns(p.header.stamp) for p in path.poses]) - STAMP_NS
    assert eta[-1] * 1e-9 == pytest.approx(t, rel=1e-6) and eta[-1] * 1e-9 <= t + 1e-3
    speeds = node._shown[3]
    assert speeds.layout.dim[0].label == 'pose' and len(speeds.data) == len(path.poses)
    np.testing.assert_allclose(speeds.data, D / t, rtol=1e-7)
    values = dict(node._values)
    fuel_t = SFOC / 3.6e6 * C_KW * (D / t) ** 3 * t / 1000.0
    assert values['objective'] == 'fuel'
    assert values['fuel_t'] == pytest.approx(fuel_t, rel=1e-4)
    assert values['co2_t'] == pytest.approx(3.114 * values['fuel_t'], rel=1e-12)
    assert values['mean_speed_kn'] == pytest.approx(ms_to_kn(D / t), rel=1e-7)
    assert values['mean_power_kw'] == pytest.approx(C_KW * (D / t) ** 3, rel=1e-5)
    assert values['late_h'] == 0.0 and values['arrive_by_utc'] == _iso(t)[:19] + 'Z'
    status = {kv.key: kv.value for kv in node.diagnostic_status().values}
    for key in ('fuel_t', 'co2_t', 'mean_speed_kn', 'mean_power_kw', 'late_h'):
        assert key in status


def test_an_eta_window_slows_a_time_plan_to_the_earliest(node):
    """The objective time in a window [d/16 kn, d/12 kn]: the constant speed d/E, no wait."""
    earliest, latest = D / kn_to_ms(16.0), D / kn_to_ms(12.0)
    assert _set(node, eta_window=[_iso(earliest), _iso(latest)]).successful
    _give_waves(node, _calm())
    assert node.plan_now('plan_route', START, GOAL) is not None, node._error
    np.testing.assert_allclose(node._shown[3].data, D / earliest, rtol=1e-6)
    values = dict(node._values)
    assert values['wait_h'] == 0.0 and values['late_h'] == 0.0
    assert values['eta_window_utc'].split() == [_iso(earliest)[:19] + 'Z', _iso(latest)[:19] + 'Z']


@pytest.mark.parametrize('values, words', [
    ({'objective': 'fuel'}, 'objective fuel needs arrive_by or eta_window'),
    ({'arrive_by': 'tomorrow'}, "'tomorrow'"),
    ({'objective': 'cost'}, 'objective cost needs cost.charter_usd_per_day > 0, got 0.0'),
    ({'ship__file': '/nonexistent/ship.yaml'}, '/nonexistent/ship.yaml'),
    ({'ship__power_kw': 40000.0}, "ship.power_kw must be <= the ship file's mcr_kw 30000, "
                                  'got 40000.0'),
    ({'eta_window': ['2026-01-20T00:00:00Z', '']}, 'eta_window must give both'),
])
def test_a_bad_value_is_refused_and_the_plan_kept(node, values, words):
    _give_waves(node, _calm())
    path = node.plan_now('plan_route', START, GOAL)
    assert path is not None, node._error
    result = _set(node, **values)
    assert not result.successful
    reason = result.reason
    assert words in reason
    assert node._plan is path and node._param_refusal == reason
    status = {kv.key: kv.value for kv in node.diagnostic_status().values}
    assert words in status['parameter_refused']


def test_without_a_ship_file_an_objective_is_refused():
    p = {s.name: s.default for s in rp.PARAMETERS}
    assert rp.check_parameters(dict(p, objective='fuel')) == (
        "objective needs ship.file (a ship with its power and fuel), got objective 'fuel' and "
        'ship.file empty')
    assert rp.check_parameters(p) == ''


def test_the_wave_period_comes_from_the_wave_field(node, tmp_path):
    """ship.wave_period_s 0 with STAWAVE-2: the field's tp (uniform 9 s) is the voyage's."""
    assert _set(
        node, ship__file=_ship_file(tmp_path / 'waves.yaml', waves='stawave2')).successful
    _give_waves(node, _calm(tp=9.0))
    assert node.plan_now('plan_route', START, GOAL) is not None, node._error
    assert node._values['wave_period_s'] == pytest.approx(9.0, rel=1e-6)
    assert math.isfinite(node._values['fuel_t'])


def test_a_ship_file_voyage_keeps_to_the_surf_riding_cap_down_sea(node, tmp_path):
    """
    safety.surf_riding avoid with a ship file: the 25 kn ship sails at most 18 kn made good.

    IMO MSC.1/Circ.1228 §4.2.1: L = 100 m surf-rides above 1.8·√L = 18 kn
    dead astern, 18/cos θ at θ off the stern.  Waves toward +x (following
    seas on the chord), a flat chart: every leg's speed through the water
    (published per pose on ``route_speed_through_water``) times cos θ is at
    most 18 kn, so the time is d/18 kn (turning makes no more good east), and
    /diagnostics names the rule at every waypoint.  Without the rule: d/25 kn.
    """
    small = tmp_path / 'small.yaml'
    data = yaml.safe_load(pathlib.Path(_ship_file(small)).read_text(encoding='utf-8'))
    small.write_text(yaml.safe_dump(dict(data, length_m=100.0)))
    assert _set(node, ship__file=str(small)).successful
    ones = np.ones((Y.size, X.size))
    _give_waves(node, fields.WaveField(X, Y, 2.0 * ones, ones, 0.0 * ones))
    free = node.plan_now('plan_route', START, GOAL)
    assert free is not None, node._error
    assert node._values['travel_time_h'] == pytest.approx(ms_to_kn(D) / 25.0 / 3600.0,
                                                          rel=1e-6)
    assert _set(node, safety__surf_riding='avoid', ship__length_m=100.0).successful
    path = node.plan_now('plan_route', START, GOAL)
    assert path is not None, node._error
    values = dict(node._values)
    assert values['travel_time_h'] == pytest.approx(ms_to_kn(D) / 18.0 / 3600.0, rel=1e-6)
    xy = np.array([[q.pose.position.x, q.pose.position.y] for q in path.poses])
    cos = np.diff(xy[:, 0]) / np.hypot(*np.diff(xy, axis=0).T)
    stw_kn = ms_to_kn(np.asarray(node._shown[3].data[:-1], dtype=float))
    assert np.all(stw_kn * cos <= 18.0 * (1.0 + 1e-6))
    assert np.all(stw_kn > 17.0)
    n = len(path.poses) - 1
    assert values['safety_events'] == n
    assert all('avoided surf riding' in values['safety_wp%03d' % k] for k in range(n))

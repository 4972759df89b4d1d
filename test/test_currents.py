# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Fales' join/cross optimiser (SPEC §2.2) and the refraction identity (SPEC §4 problem 5)."""

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from ship_routing.sea.currents import fales_course, join_time_s, refraction_join
from ship_routing.units import kn_to_ms, nm_to_m


def _hand_case(**kwargs):
    """V = 10 kn, PB = 20 n mi, BA = 100 n mi, fair drift 4 kn at the axis."""
    return fales_course(kn_to_ms(10.0), nm_to_m(20.0), nm_to_m(100.0), kn_to_ms(4.0), **kwargs)


def test_fales_hand_computed_case():
    """SPEC §2.2 worked by hand in knots and miles: V1 = 12, V2 = 14, then the sin θ rework."""
    v, a, y, d = 10.0, 20.0, 100.0, 4.0
    mean = d / 2.0                                  # one band from 0 to D: D/2
    v1 = v + mean                                   # 12 kn
    v2 = v + d                                      # 14 kn
    x0 = a * v1 / math.sqrt(v2 ** 2 - v1 ** 2)      # 240/√52 = 33.282 n mi
    theta0 = math.atan(x0 / a)
    v1 = v + mean * math.sin(theta0)                # 11.714 kn
    x1 = a * v1 / math.sqrt(v2 ** 2 - v1 ** 2)
    theta1 = math.atan(x1 / a)
    t = math.hypot(a, x1) / v1 + (y - x1) / v2
    direct = math.hypot(a, y) / (v + mean * math.sin(math.atan(y / a)))

    sol = _hand_case()
    out = sol.to_nautical()
    assert sol.joins_axis
    assert out['v1_kn'] == pytest.approx(v1, rel=1e-12)
    assert out['v1_kn'] == pytest.approx(11.7143, abs=1e-4)
    assert out['v2_kn'] == pytest.approx(14.0, rel=1e-12)
    assert out['join_distance_nm'] == pytest.approx(x1, rel=1e-12)
    assert out['join_distance_nm'] == pytest.approx(30.5596, abs=1e-4)
    assert out['theta_deg'] == pytest.approx(math.degrees(theta1), rel=1e-12)
    assert out['course_offset_deg'] == pytest.approx(90.0 - math.degrees(theta1), rel=1e-12)
    assert out['time_h'] == pytest.approx(t, rel=1e-12)
    assert out['time_h'] == pytest.approx(8.0778, abs=1e-4)
    assert out['direct_time_h'] == pytest.approx(direct, rel=1e-12)
    assert out['direct_time_h'] == pytest.approx(8.5260, abs=1e-4)
    assert out['joins_axis'] is True
    assert out['mean_drift_kn'] == pytest.approx(2.0, rel=1e-12)
    # The iteration record: first banded estimate, then the sin θ correction.
    first, second = sol.iterations
    assert first.v1_ms == pytest.approx(kn_to_ms(12.0), rel=1e-12)
    assert first.join_distance_m == pytest.approx(nm_to_m(x0), rel=1e-12)
    assert first.theta_rad == pytest.approx(theta0, rel=1e-12)
    assert second.join_distance_m == sol.join_distance_m


def test_final_join_point_minimises_the_spec_time():
    """With Fales' final V1 and V2, x minimises T(x) = (a² + x²)^½/V1 + (y − x)/V2."""
    sol = _hand_case()
    a, y = nm_to_m(20.0), nm_to_m(100.0)
    best = minimize_scalar(lambda x: join_time_s(a, y, x, sol.v1_ms, sol.v2_ms),
                           bounds=(0.0, y), method='bounded', options={'xatol': 1e-6})
    assert sol.join_distance_m == pytest.approx(best.x, abs=0.1)
    assert sol.time_s == pytest.approx(best.fun, rel=1e-12)


def test_refraction_identity():
    """SPEC §4 problem 5: x = a·V1/(V2² − V1²)^½ exactly, sin θ = V1/V2, and x is optimal."""
    a = np.array([1000.0, 37040.0, 5.0])
    v1 = np.array([3.0, 6.0, 0.5])
    v2 = np.array([5.0, 7.2, 0.51])
    x, theta = refraction_join(a, v1, v2)
    np.testing.assert_allclose(np.sin(theta), v1 / v2, rtol=1e-14)
    np.testing.assert_allclose(np.tan(theta), x / a, rtol=1e-14)
    assert refraction_join(3.0, 3.0, 5.0) == pytest.approx((2.25, math.atan(0.75)), rel=1e-15)
    for ai, v1i, v2i, xi in zip(a, v1, v2, x):
        best = minimize_scalar(lambda s: join_time_s(ai, 100.0 * ai, s, v1i, v2i),
                               bounds=(0.0, 100.0 * ai), method='bounded',
                               options={'xatol': 1e-9 * ai})
        assert xi == pytest.approx(best.x, rel=1e-6)


def test_refraction_refuses_slower_axis():
    """No refraction onto water that is not faster."""
    with pytest.raises(ValueError, match='v2_ms'):
        refraction_join(100.0, 5.0, 5.0)
    with pytest.raises(ValueError, match='perpendicular_m'):
        refraction_join(0.0, 5.0, 6.0)


def test_no_gain_when_the_axis_is_not_faster():
    """V2 ≤ V1: the direct course to A, joins_axis False, and a message saying so."""
    a, y = nm_to_m(20.0), nm_to_m(100.0)
    sol = fales_course(kn_to_ms(10.0), a, y, kn_to_ms(1.0),
                       bands=[(kn_to_ms(3.0), a)])               # mean 1.5 kn > axis 1 kn
    assert not sol.joins_axis
    assert 'no gain' in sol.message and 'direct course' in sol.message
    assert sol.join_distance_m == y
    assert sol.theta_rad == pytest.approx(math.atan2(y, a), rel=1e-15)
    assert sol.course_offset_rad == pytest.approx(math.atan2(a, y), rel=1e-12)
    assert sol.time_s == sol.direct_time_s and sol.time_saved_s == 0.0
    direct_v1 = kn_to_ms(10.0) + kn_to_ms(1.5) * math.sin(math.atan2(y, a))
    assert sol.v1_ms == pytest.approx(direct_v1, rel=1e-12)
    assert sol.direct_time_s == pytest.approx(math.hypot(a, y) / direct_v1, rel=1e-12)
    assert sol.iterations[0].join_distance_m is None
    assert sol.to_nautical()['joins_axis'] is False


def test_no_gain_when_the_join_point_is_beyond_a():
    """No gain when x ≥ y: A is nearer than the best joining point, so steer for A."""
    sol = fales_course(kn_to_ms(10.0), nm_to_m(20.0), nm_to_m(25.0), kn_to_ms(4.0))
    assert sol.iterations[-1].join_distance_m > nm_to_m(25.0)
    assert not sol.joins_axis and 'x >= y' in sol.message
    assert sol.join_distance_m == nm_to_m(25.0)
    assert sol.time_s == sol.direct_time_s


def test_no_gain_when_joining_is_slower_than_the_direct_course():
    """A slow ship in a strong stream: the direct course's larger sin θ beats joining."""
    sol = fales_course(2.0, 20.0, 30.0, 4.0)
    last = sol.iterations[-1]
    assert last.join_distance_m < 30.0
    assert join_time_s(20.0, 30.0, last.join_distance_m, last.v1_ms,
                       sol.v2_ms) > sol.direct_time_s
    assert not sol.joins_axis and 'no less time' in sol.message


def test_banded_first_estimate():
    """V1 = V + Σ Dn·Wn/(2a): a still band, a foul band and a fair band."""
    a = 20.0
    bands = [(0.0, 5.0), (-1.0, 5.0), (3.0, 10.0)]
    sol = fales_course(6.0, a, 200.0, 3.0, bands=bands)
    mean = (0.0 * 5.0 + -1.0 * 5.0 + 3.0 * 10.0) / (2.0 * a)
    assert sol.mean_drift_ms == pytest.approx(mean, rel=1e-15)
    assert sol.iterations[0].v1_ms == pytest.approx(6.0 + mean, rel=1e-15)
    assert sol.iterations[1].v1_ms == pytest.approx(
        6.0 + mean * math.sin(sol.iterations[0].theta_rad), rel=1e-15)


@pytest.mark.parametrize('foul, drift, counter', [(False, 2.0, 0.0), (True, -2.0, 0.5)])
def test_heading_to_steer_holds_the_track(foul, drift, counter):
    """Water velocity at the steer offset plus the mean set lies along the track."""
    sol = fales_course(6.0, 1000.0, 10000.0, drift, foul=foul, counter_drift_ms=counter)
    # Axis along +ξ toward A, P on the +η side: the track runs down toward the axis.
    track = np.array([math.cos(sol.course_offset_rad), -math.sin(sol.course_offset_rad)])
    water = 6.0 * np.array([math.cos(sol.steer_offset_rad), -math.sin(sol.steer_offset_rad)])
    ground = water + np.array([sol.mean_drift_ms, 0.0])
    assert ground[0] * track[1] - ground[1] * track[0] == pytest.approx(0.0, abs=1e-12)
    assert ground @ track > 0.0
    assert np.sign(sol.crab_rad) == np.sign(drift)
    assert sol.steer_offset_rad == pytest.approx(sol.course_offset_rad + sol.crab_rad)


def test_foul_current_crossed_to_a_counter_current_or_still_water():
    """Foul: V2 = V + counter drift on the far side, or V in still water; V1 below V."""
    v, a, y = kn_to_ms(10.0), nm_to_m(20.0), nm_to_m(100.0)
    counter = fales_course(v, a, y, kn_to_ms(-3.0), foul=True, counter_drift_ms=kn_to_ms(1.0))
    still = fales_course(v, a, y, kn_to_ms(-3.0), foul=True)
    assert counter.v2_ms == pytest.approx(kn_to_ms(11.0), rel=1e-15)
    assert still.v2_ms == v
    for sol in (counter, still):
        assert sol.mean_drift_ms == pytest.approx(kn_to_ms(-1.5), rel=1e-12)
        assert sol.v1_ms < v
        assert sol.joins_axis
        assert sol.time_s < sol.direct_time_s
        first = sol.iterations[0]
        assert first.v1_ms == pytest.approx(v + kn_to_ms(-1.5), rel=1e-12)
    # Still water beyond: V1 = V − 1.5·sin θ0 kn, V2 = V, and x from SPEC's formula.
    theta0 = still.iterations[0].theta_rad
    v1 = v - kn_to_ms(1.5) * math.sin(theta0)
    assert still.v1_ms == pytest.approx(v1, rel=1e-12)
    assert still.join_distance_m == pytest.approx(a * v1 / math.sqrt(v ** 2 - v1 ** 2),
                                                  rel=1e-12)


@pytest.mark.parametrize('kwargs, name', [
    ({'axis_drift_ms': -5.0, 'foul': True}, 'axis_drift_ms'),      # foul = ship's speed
    ({'axis_drift_ms': -6.0, 'foul': True}, 'axis_drift_ms'),      # foul above it
    ({'axis_drift_ms': -1.0, 'bands': [(-5.0, 100.0)], 'foul': True}, r'bands\[0\]'),
    ({'axis_drift_ms': 1.0, 'foul': True}, 'axis_drift_ms'),       # foul must be negative
    ({'axis_drift_ms': -1.0}, 'axis_drift_ms'),                    # fair must be >= 0
    ({'counter_drift_ms': 1.0}, 'counter_drift_ms'),               # only when foul
    ({'axis_drift_ms': -1.0, 'foul': True, 'counter_drift_ms': -1.0}, 'counter_drift_ms'),
    ({'speed_ms': 0.0}, 'speed_ms'),
    ({'speed_ms': -3.0}, 'speed_ms'),
    ({'perpendicular_m': 0.0, 'bands': None}, 'perpendicular_m'),
    ({'along_m': -1.0}, 'along_m'),
    ({'axis_drift_ms': float('nan')}, 'axis_drift_ms'),
    ({'bands': [(1.0, 60.0), (2.0, 30.0)]}, 'bands'),               # widths sum to 90, not 100
    ({'bands': [(1.0, 100.0), (2.0, 0.0)]}, r'bands\[1\] width_m'),
    ({'bands': []}, 'bands'),
    ({'bands': [(1.0,)]}, r'bands\[0\]'),
    ({'foul': 'yes'}, 'foul'),
])
def test_bad_input_names_the_parameter(kwargs, name):
    """Bad input raises ValueError naming the parameter and the value."""
    args = {'speed_ms': 5.0, 'perpendicular_m': 100.0, 'along_m': 1000.0,
            'axis_drift_ms': 2.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        fales_course(**args)


def test_json_keys_for_the_command_line():
    """to_nautical carries every key the CLI's --json promises, in n mi, kn, deg and h."""
    out = _hand_case().to_nautical()
    for key in ('join_distance_nm', 'theta_deg', 'v1_kn', 'v2_kn', 'course_offset_deg',
                'time_h', 'direct_time_h', 'joins_axis'):
        assert key in out
    assert all(isinstance(v, (bool, float, str)) for v in out.values())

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


ARGS = {'speed_ms': 5.0, 'perpendicular_m': 100.0, 'along_m': 1000.0, 'axis_drift_ms': 2.0}
STEER_DIRECT = 'steer the direct course to A'


@pytest.mark.parametrize('kwargs, message', [
    ({'speed_ms': 0.0}, 'speed_ms must be > 0, got 0.0'),
    ({'perpendicular_m': -1.0}, 'perpendicular_m must be > 0, got -1.0'),
    ({'along_m': 0.0}, 'along_m must be > 0, got 0.0'),
    ({'axis_drift_ms': float('inf')}, 'axis_drift_ms must be finite, got inf'),
    ({'counter_drift_ms': float('nan')}, 'counter_drift_ms must be finite, got nan'),
    ({'axis_drift_ms': 0.0, 'foul': True},
     'axis_drift_ms must be negative (foul drifts are negative) when foul=True, got 0.0'),
    ({'axis_drift_ms': 0.5, 'foul': True},
     'axis_drift_ms must be negative (foul drifts are negative) when foul=True, got 0.5'),
    ({'axis_drift_ms': -6.0, 'foul': True},
     'axis_drift_ms: a foul current of 6.0 m/s is at or above the ship speed 5.0 m/s, '
     'got -6.0'),
    ({'axis_drift_ms': -0.5},
     'axis_drift_ms must be >= 0 for a fair current (use foul=True for a foul one), '
     'got -0.5'),
    ({'bands': [(float('nan'), 100.0)]}, 'bands[0] max_drift_ms must be finite, got nan'),
    ({'bands': [(1.0, 50.0), (-7.0, 50.0)]},
     'bands[1] max_drift_ms: a foul current of 7.0 m/s is at or above the ship speed '
     '5.0 m/s, got -7.0'),
    ({'bands': 5}, 'bands must be a sequence of (max_drift_ms, width_m) pairs, got 5'),
])
def test_refusals_word_the_whole_message(kwargs, message):
    """Every refusal names its own parameter and the value given, in full."""
    with pytest.raises(ValueError) as info:
        fales_course(**dict(ARGS, **kwargs))
    assert str(info.value) == message


def test_the_set_across_the_track_must_stay_below_the_ship_speed():
    """Mean drift 15 m/s on a 1 m/s ship: 15·cos θA ≈ 1.49 m/s across PA cannot be held."""
    with pytest.raises(ValueError, match=r'^bands: the set across the track, 1\.49\d* m/s '
                                         r'\(mean drift 15\.0 m/s\), is at or above the ship '
                                         r'speed 1\.0 m/s$'):
        fales_course(1.0, 100.0, 1000.0, 0.0, bands=[(30.0, 100.0)])


@pytest.mark.parametrize('args, message', [
    ((0.0, 1.0, 2.0), 'perpendicular_m must be finite and > 0, got 0.0'),
    ((1.0, -1.0, 2.0), 'v1_ms must be finite and > 0, got -1.0'),
    ((1.0, 1.0, float('nan')), 'v2_ms must be finite, got nan'),
    ((1.0, 3.0, 2.0),
     'v2_ms must exceed v1_ms (no refraction onto slower water), got v2_ms=2.0 with v1_ms=3.0'),
])
def test_refraction_refusals_word_the_whole_message(args, message):
    """refraction_join names a, V1 or V2 and the value given."""
    with pytest.raises(ValueError) as info:
        refraction_join(*args)
    assert str(info.value) == message


def test_band_widths_sum_to_the_perpendicular_within_a_micrometre():
    """The sum of widths may miss a = PB by rounding (1e-6 m or 1e-9 a), not by half a metre."""
    near = fales_course(5.0, 100.0, 1000.0, 2.0, bands=[(2.0, 60.0), (2.0, 40.0 + 5e-7)])
    assert near.mean_drift_ms == pytest.approx(1.0, rel=1e-8)
    with pytest.raises(ValueError, match=r'^bands: the widths must sum to perpendicular_m=100\.0'
                                         r', got 100\.5$'):
        fales_course(5.0, 100.0, 1000.0, 2.0, bands=[(2.0, 60.0), (2.0, 40.5)])


def test_answer_words_and_track_lengths():
    """The three answers' messages in full, |PX| or |PA|, θA and V + D̄·sin θA (SPEC §2.2)."""
    joined = _hand_case()
    a, y = nm_to_m(20.0), nm_to_m(100.0)
    assert joined.message == ('join the axis: steer 90° − θ off the axis to meet it at X, '
                              'then follow it to A')
    assert joined.track_distance_m == pytest.approx(math.hypot(a, joined.join_distance_m),
                                                    rel=1e-15)
    theta_a = math.atan(y / a)
    assert joined.direct_theta_rad == pytest.approx(theta_a, rel=1e-15)
    assert joined.direct_v1_ms == pytest.approx(kn_to_ms(10.0 + 2.0 * math.sin(theta_a)),
                                                rel=1e-14)
    beyond = fales_course(kn_to_ms(10.0), a, nm_to_m(25.0), kn_to_ms(4.0))
    assert beyond.message == ('no gain: the best joining point lies at or beyond A (x >= y); '
                              + STEER_DIRECT)
    assert beyond.track_distance_m == pytest.approx(math.hypot(a, nm_to_m(25.0)), rel=1e-15)
    slower = fales_course(2.0, 20.0, 30.0, 4.0)
    assert slower.message == ('no gain: joining the axis takes no less time than the direct '
                              'course; ' + STEER_DIRECT)


def test_still_water_everywhere_is_the_direct_course():
    """Fair drift 0: V1 = V2 = V, no refraction, the straight course at V (T = |PA|/V)."""
    sol = fales_course(5.0, 300.0, 400.0, 0.0)
    assert not sol.joins_axis
    assert sol.message == ('no gain: the axis (V2) is no faster than the water on the way (V1); '
                           + STEER_DIRECT)
    assert sol.time_s == pytest.approx(500.0 / 5.0, rel=1e-15)
    assert sol.v1_ms == 5.0 and sol.v2_ms == 5.0 and sol.crab_rad == 0.0
    assert sol.iterations[0].v1_ms == 5.0
    assert sol.track_distance_m == pytest.approx(500.0, rel=1e-15)


def test_scalars_give_floats_and_arrays_give_arrays():
    """join_time_s and refraction_join return floats for scalars, arrays when any input is one."""
    t = join_time_s(3.0, 10.0, 4.0, 5.0, 2.0)
    assert type(t) is float and t == pytest.approx(5.0 / 5.0 + 6.0 / 2.0, rel=1e-15)
    t = join_time_s(np.array([3.0, 6.0]), 10.0, 4.0, 5.0, 2.0)
    np.testing.assert_allclose(t, [1.0 + 3.0, math.hypot(6.0, 4.0) / 5.0 + 3.0], rtol=1e-15)
    # float32 places are computed in double: the hypotenuse of 3 and 4·(1 + 2^-20).
    x = np.float32(4.0 + 2.0 ** -20 * 4.0)
    t = join_time_s(np.float32(3.0), np.float32(10.0), x, 5.0, 2.0)
    assert t == pytest.approx(math.hypot(3.0, float(x)) / 5.0 + (10.0 - float(x)) / 2.0,
                              rel=1e-15)
    x, theta = refraction_join(3.0, 3.0, 5.0)
    assert type(x) is float and type(theta) is float
    for args in ((np.array([3.0, 6.0]), 3.0, 5.0), (3.0, np.array([3.0, 4.0]), 5.0),
                 (3.0, 3.0, np.array([5.0, 6.0]))):
        x, theta = refraction_join(*args)
        a, v1, v2 = np.broadcast_arrays(*args)
        np.testing.assert_allclose(x, a * v1 / np.sqrt(v2 ** 2 - v1 ** 2), rtol=1e-15)
        assert x.shape == theta.shape == (2,)


def test_to_nautical_keys_are_stable():
    """The JSON keys of to_nautical, in order (the CLI's --json promises them)."""
    sol = _hand_case()
    out = sol.to_nautical()
    assert list(out) == ['join_distance_nm', 'theta_deg', 'v1_kn', 'v2_kn', 'course_offset_deg',
                         'time_h', 'direct_time_h', 'joins_axis', 'crab_deg', 'steer_offset_deg',
                         'mean_drift_kn', 'time_saved_h', 'message']
    assert out['crab_deg'] == pytest.approx(math.degrees(sol.crab_rad), rel=1e-15)
    assert out['steer_offset_deg'] == pytest.approx(math.degrees(sol.steer_offset_rad),
                                                    rel=1e-15)
    assert out['time_saved_h'] == pytest.approx(8.5260 - 8.0778, abs=2e-4)
    assert out['message'] == sol.message

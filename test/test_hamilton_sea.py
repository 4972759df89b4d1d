# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The Hamilton benchmark sea of SPEC §5: heights, the circulation and its grid."""

import math

import numpy as np
import pytest
from ship_routing.sea import hamilton_sea
from ship_routing.sea.fields import WaveField
from ship_routing.sea.motion import Sea
from ship_routing.sea.speed_models import ContinuousWaveModel
from ship_routing.units import ft_to_m, kn_to_ms, m_to_ft, ms_to_kn, nm_to_m

EQ13 = ContinuousWaveModel.named('eq13')


def sample_nm(sea, x_nm, y_nm):
    """Sample a sea at chart positions given in nautical miles."""
    return sea.sample(nm_to_m(np.asarray(x_nm, float)), nm_to_m(np.asarray(y_nm, float)))


def eastbound_kn(sea, x_nm, y_nm):
    """Speed made good (kn) of an eastbound eq. 13 ship."""
    x_nm, y_nm = np.broadcast_arrays(np.asarray(x_nm, float), np.asarray(y_nm, float))
    return ms_to_kn(Sea(EQ13, waves=sea).made_good(nm_to_m(x_nm), nm_to_m(y_nm), 0.0)
                    .ground_speed)


def test_route_constants():
    """The route runs 4800 n mi east from the origin, stations 60 n mi apart."""
    assert hamilton_sea.START_XY == (0.0, 0.0)
    assert hamilton_sea.GOAL_XY == (4800 * 1852.0, 0.0)
    assert hamilton_sea.SPACING_M == 60 * 1852.0


def test_calm_benchmark_is_18_knots_everywhere():
    """With Hmax = 0 every speed is 18 kn with eq. 13, whatever the heading."""
    sea = hamilton_sea.HamiltonSea(0.0)
    gx, gy = np.meshgrid(np.linspace(0, 4800, 41), np.linspace(-1200, 1200, 33))
    for track in (0.0, 1.0, -2.5):
        out = Sea(EQ13, waves=sea).made_good(nm_to_m(gx), nm_to_m(gy), track)
        np.testing.assert_allclose(ms_to_kn(out.ground_speed), 18.0, rtol=0, atol=1e-12)
        assert out.feasible.all()


@pytest.mark.parametrize('x_nm, y_nm, h_ft', [
    (2400.0, 0.0, 20.0 - 0.06 * 1.0),             # central region, on the great circle
    (2400.0, -3.0, 20.0 - 0.06 * 2.0),
    (1200.0, 200.0, 20.0 - 0.06 * 201.0),
    (4000.0, -1.0, 20.0 - 0.03 * 400.0),           # east of W2, on y = W3
    (800.0, -101.0, 20.0 - 0.03 * 400.0 - 0.06 * 100.0),
    (0.0, 0.0, 0.0),                               # 20 − 36 − 0.06 < 0
    (2400.0, 1200.0, 0.0),
])
def test_wave_height(x_nm, y_nm, h_ft):
    """H = max(0, Hmax − 0.03·d_x − 0.06·|y − W3|) feet, returned in metres."""
    hs = sample_nm(hamilton_sea.HamiltonSea(20.0), x_nm, y_nm).hs
    assert m_to_ft(float(hs)) == pytest.approx(h_ft, abs=1e-12)


def test_head_following_and_beam_pattern():
    """Eastbound: head seas above the segment, following below, beam seas at its two ends."""
    sea = hamilton_sea.HamiltonSea(20.0)
    x = np.array([2400.0, 2400.0, 4000.0, 800.0, 1500.0])
    y = np.array([0.0, -3.0, -1.0, -1.0, 300.0])
    s = sample_nm(sea, x, y)
    np.testing.assert_allclose(s.dir_x, [-1.0, 1.0, 0.0, 0.0, -1.0], atol=1e-15)
    np.testing.assert_allclose(s.dir_y, [0.0, 0.0, 1.0, -1.0, 0.0], atol=1e-15)
    h = m_to_ft(s.hs)
    expected = [18.0 - 0.45 * h[0], 18.0 - 0.15 * h[1], 18.0 - 0.30 * h[2], 18.0 - 0.30 * h[3],
                18.0 - 0.45 * h[4]]
    np.testing.assert_allclose(eastbound_kn(sea, x, y), expected, rtol=0, atol=1e-12)


def test_circulation_is_cyclonic_everywhere():
    """Outside the band the waves travel along (−r_y, r_x)/|r| round the segment."""
    rng = np.random.default_rng(7)
    x = rng.uniform(0, 4800, 400)
    y = rng.uniform(-1200, 1200, 400)
    y = np.where(np.abs(y + 1.0) < 1.0, y + 5.0, y)
    r_x = x - np.clip(x, 1200.0, 3600.0)
    r_y = y + 1.0
    norm = np.hypot(r_x, r_y)
    s = sample_nm(hamilton_sea.HamiltonSea(10.0), x, y)
    np.testing.assert_allclose(s.dir_x, -r_y / norm, atol=1e-12)
    np.testing.assert_allclose(s.dir_y, r_x / norm, atol=1e-12)


def test_transition_band_turns_continuously_through_beam_seas():
    """Across the band the travel angle turns linearly, so the speed changes continuously."""
    sea = hamilton_sea.HamiltonSea(20.0)
    y = np.linspace(-2.0, 0.0, 2001)        # the band, W3 ∓ 1 n mi
    s = sample_nm(sea, 2400.0, y)
    angle = np.unwrap(np.arctan2(s.dir_y, s.dir_x))
    np.testing.assert_allclose(angle, np.pi * (y + 2.0) / 2.0, atol=1e-12)
    mid = sample_nm(sea, 2400.0, -1.0)
    assert (float(mid.dir_x), float(mid.dir_y)) == pytest.approx((0.0, 1.0), abs=1e-15)
    speed = eastbound_kn(sea, 2400.0, np.linspace(-3.0, 1.0, 4001))
    assert np.abs(np.diff(speed)).max() < 0.01
    assert speed[0] > speed[-1] + 5.0       # following seas below, head seas above


def test_sharp_transition():
    """transition_nm = 0: head seas a hair above W3, following a hair below, (0, 0) on it."""
    sea = hamilton_sea.HamiltonSea(20.0, transition_nm=0.0)
    s = sample_nm(sea, 2400.0, np.array([-1.0 + 1e-9, -1.0 - 1e-9, -1.0]))
    np.testing.assert_allclose(s.dir_x, [-1.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(s.dir_y, [0.0, 0.0, 0.0], atol=1e-15)


def test_every_parameter_is_used():
    """W1, W2, W3, decay rates and the band width all change the sea as the formula says."""
    sea = hamilton_sea.HamiltonSea(30.0, w1_nm=1000.0, w2_nm=2000.0, w3_nm=50.0,
                                   decay_x_ft_per_nm=0.01, decay_y_ft_per_nm=0.1,
                                   transition_nm=10.0)
    h = m_to_ft(sample_nm(sea, [500.0, 1500.0, 2600.0], [50.0, 0.0, 80.0]).hs)
    np.testing.assert_allclose(h, [30.0 - 5.0, 30.0 - 5.0, 30.0 - 6.0 - 3.0], atol=1e-12)
    s = sample_nm(sea, 1500.0, [47.5, 50.0, 52.5])   # quarter, half, three quarters of the band
    np.testing.assert_allclose(np.arctan2(s.dir_y, s.dir_x), [np.pi / 4, np.pi / 2,
                                                              3 * np.pi / 4], atol=1e-12)


def test_rotation_turns_the_whole_pattern_about_the_origin():
    """A rotated sea at the rotated point equals the unrotated sea, its direction rotated."""
    theta = math.radians(35.0)
    c, s = math.cos(theta), math.sin(theta)
    base = hamilton_sea.HamiltonSea(20.0)
    turned = hamilton_sea.HamiltonSea(20.0, rotation_deg=35.0)
    rng = np.random.default_rng(3)
    x = nm_to_m(rng.uniform(0, 4800, 200))
    y = nm_to_m(rng.uniform(-1200, 1200, 200))
    a = base.sample(x, y)
    b = turned.sample(c * x - s * y, s * x + c * y)
    np.testing.assert_allclose(b.hs, a.hs, atol=1e-9)
    np.testing.assert_allclose(b.dir_x, c * a.dir_x - s * a.dir_y, atol=1e-9)
    np.testing.assert_allclose(b.dir_y, s * a.dir_x + c * a.dir_y, atol=1e-9)
    gx, gy = turned.goal_xy
    assert (gx, gy) == pytest.approx((c * 4800 * 1852.0, s * 4800 * 1852.0), rel=1e-12)
    assert turned.route_yaw == pytest.approx(theta)


def test_default_grid_and_wave_field():
    """The default grid covers x ∈ [0, 4800], y ∈ [−1200, 1200] n mi and holds exact samples."""
    sea = hamilton_sea.HamiltonSea(20.0)
    field = sea.to_wave_field()
    assert isinstance(field, WaveField)
    assert field.x[0] == 0.0 and field.x[-1] == nm_to_m(4800.0)
    assert field.y[0] == nm_to_m(-1200.0) and field.y[-1] == nm_to_m(1200.0)
    gx, gy = np.meshgrid(field.x, field.y)
    exact = sea.sample(gx, gy)
    np.testing.assert_allclose(field.hs[0], exact.hs, rtol=0, atol=1e-12)
    np.testing.assert_allclose(field.dir_x[0], exact.dir_x, rtol=0, atol=1e-12)
    x, y = sea.default_axes(spacing_nm=60.0)
    assert x.size == 81 and y.size == 41
    # Rotated, the grid grows to hold the turned region.
    x, y = hamilton_sea.HamiltonSea(5.0, rotation_deg=90.0).default_axes(60.0)
    assert (x[0], x[-1], y[0], y[-1]) == pytest.approx(
        tuple(nm_to_m(v) for v in (-1200.0, 1200.0, 0.0, 4800.0)), abs=1e-6)


@pytest.mark.parametrize('kwargs, fragment', [
    ({'hmax_ft': -1.0}, r'hmax_ft must be >= 0\.0, got -1\.0'),
    ({'hmax_ft': float('nan')}, 'hmax_ft must be finite, got nan'),
    ({'hmax_ft': 10.0, 'w1_nm': 3000.0, 'w2_nm': 2000.0}, r'w2_nm must be >= w1_nm'),
    ({'hmax_ft': 10.0, 'decay_y_ft_per_nm': -0.06}, r'decay_y_ft_per_nm .*-0\.06'),
    ({'hmax_ft': 10.0, 'transition_nm': float('inf')}, 'transition_nm must be finite'),
    ({'hmax_ft': 10.0, 'rotation_deg': 'east'}, "rotation_deg must be a number, got 'east'"),
])
def test_bad_parameters_are_refused(kwargs, fragment):
    """Nonsense parameters raise ValueError naming the parameter and value."""
    with pytest.raises(ValueError, match=fragment):
        hamilton_sea.HamiltonSea(**kwargs)


def test_bad_sample_points_are_refused():
    """Non-finite sample coordinates and grid spacings raise ValueError naming them."""
    sea = hamilton_sea.HamiltonSea(10.0)
    with pytest.raises(ValueError, match='y must be finite, got nan'):
        sea.sample(0.0, np.nan)
    with pytest.raises(ValueError, match=r'spacing_nm must be > 0, got 0\.0'):
        sea.default_axes(0.0)


@pytest.mark.parametrize('rotation, width', [(0.0, 2.0), (0.0, 0.0), (37.0, 2.0), (-120.0, 4.0)])
def test_sample_is_height_ft_and_travel_angle(rotation, width):
    """The vector form of sample() gives height_ft and travel_angle's direction, turned."""
    sea = hamilton_sea.HamiltonSea(20.0, rotation_deg=rotation, transition_nm=width)
    rng = np.random.default_rng(11)
    px = np.concatenate((rng.uniform(-300, 5100, 300), [800.0, 2400.0, 4000.0]))
    py = np.concatenate((rng.uniform(-1300, 1300, 150), rng.uniform(-3.5, 1.5, 150),
                         [-1.0, -1.0, -1.0]))               # band, and its edges' ends
    c, s = math.cos(math.radians(rotation)), math.sin(math.radians(rotation))
    got = sea.sample(nm_to_m(c * px - s * py), nm_to_m(s * px + c * py))
    np.testing.assert_allclose(m_to_ft(got.hs), sea.height_ft(px, py), rtol=0, atol=1e-12)
    angle, defined = sea.travel_angle(px, py)
    angle = angle + math.radians(rotation)
    np.testing.assert_allclose(got.dir_x, np.where(defined, np.cos(angle), 0.0), atol=1e-13)
    np.testing.assert_allclose(got.dir_y, np.where(defined, np.sin(angle), 0.0), atol=1e-13)
    assert np.count_nonzero(np.abs(py + 1.0) < 0.5 * width) > 10 or width == 0.0


def test_benchmark_ship_is_the_one_spec_5_prescribes():
    """Case 1: James' sectors smoothed over 5°; Case 2: eq. 13; anything else refused."""
    from ship_routing.sea import hamilton_sea
    from ship_routing.sea import speed_models
    james = hamilton_sea.benchmark_ship(1)
    assert isinstance(james, speed_models.JamesSectors)
    # Head seas of 10 ft: 18.29 − 0.529·10 kn, exactly James' head sector.
    assert james.speed(ft_to_m(10.0), 0.0) == pytest.approx(kn_to_ms(18.29 - 5.29), rel=1e-12)
    eq13 = hamilton_sea.benchmark_ship(2)
    assert eq13.speed(ft_to_m(10.0), 0.0) == pytest.approx(kn_to_ms(13.5), rel=1e-12)
    with pytest.raises(ValueError, match='case must be 1 or 2, got 3'):
        hamilton_sea.benchmark_ship(3)

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Speed made good and heading to steer with waves and currents (SPEC §3)."""

import math

import numpy as np
import pytest
from ship_routing.sea import fields
from ship_routing.sea import motion
from ship_routing.sea.hamilton_sea import HamiltonSea
from ship_routing.sea.motion import Sea, SpeedMadeGood
from ship_routing.sea.speed_models import ConstantSpeed, ContinuousWaveModel, JamesSectors
from ship_routing.units import ft_to_m, kn_to_ms, nm_to_m

V = kn_to_ms(10.0)
EQ13 = ContinuousWaveModel.named('eq13')
TRACKS = np.linspace(-math.pi, math.pi, 37)


def residual(model, waves, out, x, y, track, current):
    """Return |V(α)·sin(α − φ) + c⊥| for an answer, the waves sampled independently."""
    s = waves.sample(x, y)
    rel = np.arctan2(-s.dir_y, -s.dir_x) - out.heading
    c_perp = -current[0] * np.sin(track) + current[1] * np.cos(track)
    return np.abs(model.speed(s.hs, rel) * np.sin(out.heading - track) + c_perp)


def test_no_current_heading_is_the_track_exactly():
    """With no current α = φ exactly and G = V(φ) (Hamilton's Case 2)."""
    waves = fields.UniformWaves(ft_to_m(10.0), math.pi)     # from the east
    out = Sea(EQ13, waves=waves).made_good(0.0, 0.0, TRACKS)
    np.testing.assert_array_equal(out.heading, TRACKS)
    expected = EQ13.speed(ft_to_m(10.0), 0.0 - TRACKS)
    np.testing.assert_allclose(out.ground_speed, expected, rtol=1e-15)
    np.testing.assert_allclose(out.ground_speed[18], kn_to_ms(18.0 - 0.45 * 10.0), rtol=1e-14)
    assert out.feasible.all()


def test_uniform_cross_current_crab_angle_and_ground_speed():
    """Zermelo: α = φ + arcsin(−c⊥/V), G = sqrt(V² − c⊥²) + c∥."""
    u, v = 1.2, -2.1
    out = Sea(ConstantSpeed(10.0), currents=fields.UniformCurrent(u, v)).made_good(
        5.0, 7.0, TRACKS)
    c_par = u * np.cos(TRACKS) + v * np.sin(TRACKS)
    c_perp = -u * np.sin(TRACKS) + v * np.cos(TRACKS)
    np.testing.assert_allclose(out.heading, TRACKS + np.arcsin(-c_perp / V), atol=1e-15)
    np.testing.assert_allclose(out.ground_speed, np.sqrt(V**2 - c_perp**2) + c_par, rtol=1e-14)
    np.testing.assert_allclose(out.water_speed, V, rtol=1e-15)
    assert out.feasible.all()


def test_uniform_current_solves_spec_problem_3():
    """(V² − |w|²)T² + 2(d·w)T − |d|² = 0 with T = |d|/G along a straight track."""
    w = np.array([1.5, 0.8])
    d = np.array([30e3, -12e3])
    track = math.atan2(d[1], d[0])
    out = Sea(ConstantSpeed(10.0), currents=fields.UniformCurrent(*w)).made_good(0, 0, track)
    t = np.hypot(*d) / float(out.ground_speed)
    a2, a1, a0 = V**2 - w @ w, 2 * (d @ w), -(d @ d)
    assert t == pytest.approx((-a1 + math.sqrt(a1**2 - 4 * a2 * a0)) / (2 * a2), rel=1e-13)
    assert t == pytest.approx(5320.33, abs=0.01)


def test_current_as_fast_as_the_ship_across_the_track_is_infeasible():
    """|c⊥| >= V, or a foul current G <= 0, is not feasible; outputs stay finite."""
    sea = Sea(ConstantSpeed(10.0), currents=fields.UniformCurrent(0.0, V))
    out = sea.made_good(0.0, 0.0, np.array([0.0, math.pi, 0.5, math.pi / 2]))
    assert out.feasible.tolist() == [False, False, True, True]
    assert out.ground_speed[:2].tolist() == [0.0, 0.0]
    assert out.heading[:2].tolist() == [0.0, math.pi]
    foul = Sea(ConstantSpeed(10.0), currents=fields.UniformCurrent(-V - 0.1, 0.0))
    out = foul.made_good(0.0, 0.0, 0.0)
    assert not out.feasible and out.ground_speed == 0.0
    for arr in (out.ground_speed, out.heading, out.water_speed):
        assert np.isfinite(arr).all()


def test_waves_and_current_fixed_point_to_1e_12():
    """With waves and current together V(α)·sin(α − φ) = −c⊥ holds to 1e-12 m/s."""
    waves = HamiltonSea(25.0)
    current = (0.8, -1.7)
    rng = np.random.default_rng(11)
    x = nm_to_m(rng.uniform(0, 4800, 3000))
    y = nm_to_m(rng.uniform(-60, 60, 3000))
    track = rng.uniform(-math.pi, math.pi, 3000)
    out = Sea(EQ13, waves=waves, currents=fields.UniformCurrent(*current)).made_good(
        x, y, track)
    assert out.feasible.mean() > 0.9
    res = residual(EQ13, waves, out, x, y, track, current)[out.feasible]
    assert res.max() <= 1e-12
    s = waves.sample(x, y)
    v_alpha = EQ13.speed(s.hs, np.arctan2(-s.dir_y, -s.dir_x) - out.heading)
    c_par = current[0] * np.cos(track) + current[1] * np.sin(track)
    np.testing.assert_allclose(out.water_speed[out.feasible], v_alpha[out.feasible], rtol=1e-14)
    np.testing.assert_allclose(out.ground_speed[out.feasible],
                               (v_alpha * np.cos(out.heading - track) + c_par)[out.feasible],
                               rtol=1e-13)


def test_strong_heading_dependence_falls_back_to_bisection():
    """Where the fixed point cannot settle, bisection still finds the heading that holds."""
    model = ContinuousWaveModel(18.0, 0.25, 0.25)
    waves = fields.UniformWaves(ft_to_m(30.0), -math.pi / 2)   # from the north
    current = (0.0, -1.0)
    calls = []
    original = motion._bisect

    def spy(*args):
        calls.append(int(args[4].sum()))
        return original(*args)

    motion._bisect = spy
    try:
        out = Sea(model, waves=waves, currents=fields.UniformCurrent(*current)).made_good(
            0.0, 0.0, TRACKS)
    finally:
        motion._bisect = original
    assert calls and calls[0] > 0
    assert out.feasible.all()
    assert residual(model, waves, out, 0.0, 0.0, TRACKS, current).max() <= 1e-12


def test_sharp_james_sectors_may_have_no_heading_that_holds():
    """A heading landing on a jump of James' sharp sectors is flagged, not fudged."""
    waves = fields.UniformWaves(ft_to_m(20.0), math.pi)      # from the east
    # Tracks just inside the head sector; the current sets the ship to starboard, so it must
    # head up into the beam sector, where it is faster and the crab angle holding the track
    # is smaller: for 32.7° < φ < 37.4° neither sector has a heading that holds.
    tracks = np.radians(np.linspace(30.0, 44.0, 57))
    current = fields.UniformCurrent(0.6, -0.6)
    a = Sea(JamesSectors(), waves=waves, currents=current).made_good(0.0, 0.0, tracks)
    b = Sea(JamesSectors(transition_deg=4.0), waves=waves, currents=current).made_good(
        0.0, 0.0, tracks)
    assert b.feasible.all()
    gap = (tracks > np.radians(32.8)) & (tracks < np.radians(37.3))
    assert not a.feasible[gap].any()
    assert a.feasible[tracks < np.radians(32.6)].all()
    assert a.feasible[tracks > np.radians(37.5)].all()
    for arr in (a.ground_speed, a.heading, a.water_speed):
        assert np.isfinite(arr).all()


def test_no_data_land_and_steerage_floor_are_infeasible():
    """No data (NaN hs), land and V <= min_speed_ms are infeasible, G = 0 and α = φ."""
    hs = np.full((2, 3), 1.0)
    hs[:, 2] = np.nan
    waves = fields.WaveField([0.0, 10.0, 20.0], [0.0, 10.0], hs, np.ones((2, 3)),
                             np.zeros((2, 3)))
    land = fields.LandMask([0.0, 10.0, 20.0], [0.0, 10.0], [[True, False, False]] * 2)
    current = fields.UniformCurrent(0.0, 1.0)
    out = Sea(EQ13, waves=waves, currents=current, land=land).made_good(
        np.array([1.0, 9.0, 19.0]), 5.0, 0.3)
    assert out.feasible.tolist() == [False, True, False]
    assert out.ground_speed[[0, 2]].tolist() == [0.0, 0.0]
    assert out.heading[[0, 2]].tolist() == [0.3, 0.3]
    high = fields.UniformWaves(ft_to_m(30.0), math.pi)          # head: 18 − 13.5 = 4.5 kn
    floor = Sea(EQ13, waves=high, min_speed_ms=kn_to_ms(5.0))
    floor = floor.made_good(0.0, 0.0, [0.0, math.pi])
    assert floor.feasible.tolist() == [False, True]
    over = Sea(EQ13, waves=fields.UniformWaves(ft_to_m(50.0), math.pi)).made_good(0.0, 0.0, 0.0)
    assert not over.feasible and over.ground_speed == 0.0


def test_calm_water_and_broadcasting():
    """waves=None is calm water; x, y, track, t broadcast to one shape."""
    sea = Sea(EQ13, currents=fields.ShearCurrent(1e-4))
    x = np.zeros((4, 1))
    track = np.array([0.0, 1.0, 2.0])
    out = sea.made_good(x, np.array([[0.0], [100.0], [200.0], [300.0]]), track, 0.0)
    assert isinstance(out, SpeedMadeGood)
    for arr in (out.ground_speed, out.heading, out.water_speed, out.feasible):
        assert arr.shape == (4, 3)
    np.testing.assert_allclose(out.water_speed, kn_to_ms(18.0), rtol=1e-15)
    u = 1e-4 * np.array([0.0, 100.0, 200.0, 300.0])[:, np.newaxis]
    c_perp = -u * np.sin(track)
    np.testing.assert_allclose(out.ground_speed,
                               np.sqrt(kn_to_ms(18.0)**2 - c_perp**2) + u * np.cos(track),
                               rtol=1e-14)


def test_fixed_heading_makes_speed_depend_on_position_only():
    """fixed_heading judges the sea for one heading (SPEC §5 Case 1, James at α = 0)."""
    sea = Sea(JamesSectors(), waves=HamiltonSea(20.0), fixed_heading=0.0)
    out = sea.made_good(nm_to_m(2400.0), 0.0, TRACKS)
    np.testing.assert_allclose(out.ground_speed, kn_to_ms(18.29 - 0.529 * 19.94), rtol=1e-14)


def test_outside_points_raise_or_are_infeasible():
    """Fields raise outside their grid unless outside='infeasible' is asked for."""
    waves = fields.UniformWaves(1.0, 0.0).to_wave_field([0.0, 10.0], [0.0, 10.0])
    with pytest.raises(ValueError, match=r'x = 11\.0 m is outside'):
        Sea(EQ13, waves=waves).made_good(np.array([5.0, 11.0]), 5.0, 0.0)
    out = Sea(EQ13, waves=waves, outside='infeasible').made_good(np.array([5.0, 11.0]), 5.0, 0.0)
    assert out.feasible.tolist() == [True, False]


@pytest.mark.parametrize('kwargs, fragment', [
    ({'min_speed_ms': -1.0}, r'min_speed_ms must be finite and >= 0, got -1\.0'),
    ({'min_speed_ms': float('nan')}, 'min_speed_ms .* nan'),
    ({'outside': 'clip'}, "outside must be .*'clip'"),
    ({'fixed_heading': float('inf')}, 'fixed_heading must be finite, got inf'),
])
def test_bad_options_are_refused(kwargs, fragment):
    """Bad Sea options raise ValueError naming the parameter and value."""
    with pytest.raises(ValueError, match=fragment):
        Sea(EQ13, **kwargs)
    with pytest.raises(ValueError, match='ship must be a speed model'):
        Sea(None)


def test_fields_are_sampled_once_per_position_for_several_tracks():
    """A track array with more dimensions than x, y, t shares one field sample per point."""
    waves = HamiltonSea(20.0)
    shapes = []

    class Counting:
        def sample(self, x, y, t=0.0):
            shapes.append(np.shape(x))
            return waves.sample(x, y, t)

    sea = Sea(EQ13, waves=Counting(), currents=fields.ShearCurrent(1e-4))
    x = nm_to_m(np.array([100.0, 1500.0, 2000.0, 4000.0]))
    y = nm_to_m(np.array([-300.0, -2.0, 0.5, 40.0]))
    tracks = np.array([[-0.2], [0.0], [0.3]]) + np.zeros(4)
    out = sea.made_good(x, y, tracks, 0.0)
    assert shapes == [(4,)]
    flat = Sea(EQ13, waves=waves, currents=fields.ShearCurrent(1e-4)).made_good(
        np.tile(x, 3), np.tile(y, 3), tracks.ravel(), 0.0)
    assert out.ground_speed.shape == (3, 4)
    np.testing.assert_array_equal(out.ground_speed.ravel(), flat.ground_speed)
    np.testing.assert_array_equal(out.heading.ravel(), flat.heading)
    np.testing.assert_array_equal(out.feasible.ravel(), flat.feasible)


class _ConstantScale:
    """A chart whose scale factor is k everywhere."""

    def __init__(self, k):
        self.k = k

    def sample(self, x, y, t=0.0):
        return np.full(np.broadcast(np.asarray(x), np.asarray(y)).shape, self.k)


def test_chart_scale_multiplies_the_chart_speed_only():
    """With scale k the speed over the chart is k·G; G, heading and water speed stay true."""
    ship = ConstantSpeed(15.0)
    plain = motion.Sea(ship).made_good(0.0, 0.0, 0.3)
    scaled = motion.Sea(ship, chart_scale=_ConstantScale(1.25)).made_good(0.0, 0.0, 0.3)
    assert plain.chart_scale is None and plain.chart_speed == plain.ground_speed
    assert scaled.ground_speed == pytest.approx(plain.ground_speed, rel=1e-15)
    assert scaled.chart_speed == pytest.approx(1.25 * plain.ground_speed, rel=1e-15)
    assert scaled.heading == plain.heading


def test_chart_scale_must_be_a_field():
    """A chart scale without sample() is refused, naming the parameter."""
    with pytest.raises(ValueError, match='chart_scale'):
        motion.Sea(ConstantSpeed(15.0), chart_scale=1.1)


def test_all_feasible_answers_are_fresh_arrays():
    """Every point feasible: heading and ground speed are copies, not the caller's arrays."""
    sea = Sea(EQ13, waves=HamiltonSea(20.0))
    x = nm_to_m(np.array([100.0, 1500.0, 4000.0]))
    y = nm_to_m(np.array([-300.0, 0.5, 40.0]))
    track = np.array([0.1, -0.2, 0.3])
    out = sea.made_good(x, y, track)
    assert out.feasible.all()
    np.testing.assert_array_equal(out.heading, track)
    assert not np.shares_memory(out.heading, track)
    assert not np.shares_memory(out.ground_speed, out.water_speed)
    out.heading[0] = 5.0
    out.ground_speed[0] = -1.0
    assert track[0] == 0.1 and out.water_speed[0] > 0.0
    # The same answer as a sea that checks every point against the field's box.
    boxed = HamiltonSea(20.0).to_wave_field()
    inside = Sea(EQ13, waves=boxed, outside='infeasible').made_good(x, y, track)
    plain = Sea(EQ13, waves=boxed).made_good(x, y, track)
    for name in ('ground_speed', 'heading', 'water_speed', 'feasible'):
        np.testing.assert_array_equal(getattr(inside, name), getattr(plain, name))


def test_undefined_direction_threshold_is_hypots():
    """Shorter than UNDEFINED_DIRECTION is head seas, longer is not, right at the margin."""
    u = fields.UNDEFINED_DIRECTION
    lengths = np.array([0.0, u * (1 - 1e-12), u, u * (1 + 1e-12), u * (1 + 1e-6), 1.0])
    angle = 2.0                                          # travelling toward: from −1.14 rad

    class Given:
        def __init__(self, scale):
            self.scale = scale

        def sample(self, x, y, t=0.0):
            n = np.shape(x)
            return fields.WaveSample(np.full(n, 2.0), self.scale * np.cos(angle) * np.ones(n),
                                     self.scale * np.sin(angle) * np.ones(n), None)

    track = np.array([0.3, -1.0, 2.5])
    for length in lengths:
        out = Sea(EQ13, waves=Given(length)).made_good(np.zeros(3), np.zeros(3), track)
        dx, dy = length * np.cos(angle), length * np.sin(angle)
        defined = np.hypot(dx, dy) >= u
        rel = np.arctan2(-dy, -dx) - track if defined else np.zeros(3)
        np.testing.assert_array_equal(out.water_speed, EQ13.speed(2.0, rel))
    # Both sides of the threshold really differ (head seas are the slowest).
    assert Sea(EQ13, waves=Given(0.5 * u)).made_good(0.0, 0.0, 2.5).water_speed < \
        Sea(EQ13, waves=Given(2.0 * u)).made_good(0.0, 0.0, 2.5).water_speed

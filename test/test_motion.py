# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Speed made good and heading to steer with waves and currents (SPEC §3)."""

import math

import numpy as np
import pytest
from ship_routing.sea import fields
from ship_routing.sea import motion
from ship_routing.sea.fields import CurrentField, WaveField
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


class _NoSlope:
    """A speed model with ``speed`` only (no ``speed_slope``): the fixed point solves."""

    def __init__(self, model):
        self.model = model
        self.calm_speed_ms = model.calm_speed_ms

    def speed(self, hs_m, rel):
        return self.model.speed(hs_m, rel)


def test_strong_heading_dependence_falls_back_to_bisection(bisections):
    """Where the fixed point cannot settle, bisection still finds the heading that holds."""
    model = _NoSlope(ContinuousWaveModel(18.0, 0.25, 0.25))
    waves = fields.UniformWaves(ft_to_m(30.0), -math.pi / 2)   # from the north
    current = (0.0, -1.0)
    calls = bisections
    out = Sea(model, waves=waves, currents=fields.UniformCurrent(*current)).made_good(
        0.0, 0.0, TRACKS)
    assert calls and calls[0] > 0
    assert out.feasible.all()
    assert residual(model, waves, out, 0.0, 0.0, TRACKS, current).max() <= 1e-12


def test_newton_with_the_models_slope_settles_where_the_fixed_point_cannot(bisections):
    """ContinuousWaveModel.speed_slope: Newton's steps hold the track without bisection."""
    model = ContinuousWaveModel(18.0, 0.25, 0.25)
    waves = fields.UniformWaves(ft_to_m(30.0), -math.pi / 2)   # from the north
    current = (0.0, -1.0)
    calls = bisections
    out = Sea(model, waves=waves, currents=fields.UniformCurrent(*current)).made_good(
        0.0, 0.0, TRACKS)
    newton_calls = list(calls)
    slow = Sea(_NoSlope(model), waves=waves,
               currents=fields.UniformCurrent(*current)).made_good(0.0, 0.0, TRACKS)
    assert newton_calls == [] and len(calls) == 1 and calls[0] > 0   # only the fixed point's
    assert out.feasible.all()
    assert residual(model, waves, out, 0.0, 0.0, TRACKS, current).max() <= 1e-12
    # The same root as the fixed point with bisection (the one of most way).
    np.testing.assert_allclose(out.heading, slow.heading, atol=1e-9)
    np.testing.assert_allclose(out.ground_speed, slow.ground_speed, rtol=1e-12)


def test_newton_and_fixed_point_agree_in_a_random_sea():
    rng = np.random.default_rng(3)
    x = np.arange(-100e3, 100e3 + 1.0, 10e3)
    hs = rng.uniform(0.5, 9.0, (x.size, x.size))
    dx, dy = rng.normal(size=(2, x.size, x.size))
    waves = fields.WaveField(x, x, hs, dx, dy)
    u, v = rng.uniform(-1.5, 1.5, (2, x.size, x.size))
    cur = fields.CurrentField(x, x, u, v)
    px, py = rng.uniform(-95e3, 95e3, (2, 4000))
    track = rng.uniform(-math.pi, math.pi, 4000)
    fast = Sea(EQ13, waves=waves, currents=cur).made_good(px, py, track)
    slow = Sea(_NoSlope(EQ13), waves=waves, currents=cur).made_good(px, py, track)
    np.testing.assert_array_equal(fast.feasible, slow.feasible)
    assert fast.feasible.mean() > 0.8
    f = fast.feasible
    np.testing.assert_allclose(fast.heading[f], slow.heading[f], atol=1e-11)
    np.testing.assert_allclose(fast.ground_speed[f], slow.ground_speed[f], rtol=1e-12)


def test_continuous_model_slope_is_the_derivative_of_its_speed():
    rel = np.linspace(-3.0, 3.0, 61)
    hs = np.full(rel.shape, 4.0)
    v, dv = EQ13.speed_slope(hs, rel)
    np.testing.assert_array_equal(v, EQ13.speed(hs, rel))
    h = 1e-6
    numeric = (EQ13.speed(hs, rel + h) - EQ13.speed(hs, rel - h)) / (2 * h)
    np.testing.assert_allclose(dv, numeric, atol=1e-8)
    # c2·sin(rel)·H in knots: 0.15 kn/ft x 4 m in ft at rel = π/2 is 1.9685 kn = 1.0127 m/s.
    assert EQ13.speed_slope(4.0, math.pi / 2)[1] == pytest.approx(
        0.15 * 4.0 / 0.3048 * 1852.0 / 3600.0, rel=1e-12)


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
    """Outside the grid is infeasible by default; outside='raise' lets the field raise."""
    waves = fields.UniformWaves(1.0, 0.0).to_wave_field([0.0, 10.0], [0.0, 10.0])
    with pytest.raises(ValueError, match=r'x = 11\.0 m is outside'):
        Sea(EQ13, waves=waves, outside='raise').made_good(np.array([5.0, 11.0]), 5.0, 0.0)
    out = Sea(EQ13, waves=waves).made_good(np.array([5.0, 11.0]), 5.0, 0.0)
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


# --- a medium that never raises (issue #7 item 4) ----------------------------------------

def _box_sea():
    """
    Return a sea of boxes built by hand.

    Waves on [0, 100] x [0, 50] m (t 0..3600 s, a NaN cell), currents on
    [10, 120] x [-5, 40] m (t 1800..7200 s), a land cell, a chart scale on
    [0, 90] x [0, 60] m.
    """
    wx, wy = np.arange(0.0, 101.0, 10.0), np.arange(0.0, 51.0, 10.0)
    hs = np.ones((2, wy.size, wx.size))
    hs[:, 3, 5] = np.nan                                     # at (50, 30): no data
    waves = fields.WaveField(wx, wy, hs, np.ones_like(hs), np.zeros_like(hs), t=[0.0, 3600.0])
    cx, cy = np.linspace(10.0, 120.0, 12), np.linspace(-5.0, 40.0, 4)
    u = np.full((2, cy.size, cx.size), 0.1)
    currents = fields.CurrentField(cx, cy, u, 0 * u, t=[1800.0, 7200.0])
    land = fields.LandMask([20.0, 22.5, 25.0], [20.0, 22.5], [[False, True, False]] * 2)
    scale = fields.ScalarField([0.0, 90.0], [0.0, 60.0], np.ones((2, 2)), name='k')
    return Sea(ConstantSpeed(10.0), waves=waves, currents=currents, land=land,
               chart_scale=scale)


def test_navigable_is_box_land_and_data():
    """Navigable: inside every field's box, not land, wave height not NaN; times held."""
    sea = _box_sea()
    points = [((15.0, 10.0), True), ((5.0, 10.0), False),       # west of the currents
              ((95.0, 10.0), False),                           # east of the chart scale
              ((15.0, 45.0), False),                           # north of the currents
              ((22.5, 22.0), False),                           # land
              ((50.0, 30.0), False), ((45.0, 25.0), False),    # NaN hs weighs on both
              ((39.0, 20.0), True), ((np.nan, 10.0), False)]
    x = np.array([p[0][0] for p in points])
    y = np.array([p[0][1] for p in points])
    expected = [p[1] for p in points]
    assert sea.navigable(x, y).tolist() == expected
    assert sea.navigable(x, y, 1e6).tolist() == expected      # held, not raised
    assert sea.navigable(x[:, np.newaxis], y[:, np.newaxis], [0.0, 5e3]).shape == (9, 2)
    # The same through an analytic wave field (no has_data): NaN where hs is NaN.

    class Given:
        def sample(self, x, y, t=0.0):
            hs = np.where(np.asarray(x) > 30.0, np.nan, 1.0)
            return fields.WaveSample(hs, np.ones_like(hs), np.zeros_like(hs), None)
    analytic = Sea(ConstantSpeed(10.0), waves=Given())
    assert analytic.navigable([10.0, 40.0], 0.0).tolist() == [True, False]


def test_bounds_resolution_and_times_by_hand():
    """bounds() intersects the gridded boxes (not land); resolution and times as built."""
    sea = _box_sea()
    assert sea.bounds() == (10.0, 90.0, 0.0, 40.0)
    assert sea.resolution_m() == pytest.approx(2.5)                # the land mask's spacing
    assert Sea(ConstantSpeed(10.0), waves=sea.waves).resolution_m() == 10.0
    assert sea.time_dependent
    assert sea.time_range() == (0.0, 7200.0)
    assert not sea.held_outside([1800.0, 3000.0, 3600.0])
    assert sea.held_outside([1000.0])                             # before the currents
    assert sea.held_outside(np.array([2000.0, 7300.0]))           # after both
    static = Sea(ConstantSpeed(10.0), waves=HamiltonSea(10.0),
                 currents=fields.UniformCurrent(0.1, 0.0))
    assert static.bounds() is None and static.resolution_m() is None
    assert static.time_range() is None and not static.time_dependent
    assert not static.held_outside([-1e9, 1e9])
    one_slab = Sea(ConstantSpeed(10.0), waves=HamiltonSea(10.0).to_wave_field())
    assert one_slab.time_range() is None and one_slab.bounds() is not None


def test_made_good_outside_the_box_or_forecast_never_raises():
    """Outside a box: not feasible; past the last slab: the last slab's answer, held."""
    sea = _box_sea()
    x = np.array([15.0, 5.0, 60.0])
    y = np.array([10.0, 10.0, 20.0])
    out = sea.made_good(x, y, 0.3, 1e6)
    assert out.feasible.tolist() == [True, False, True]
    last = sea.made_good(x, y, 0.3, 7200.0)
    np.testing.assert_array_equal(out.ground_speed, last.ground_speed)
    early = sea.made_good(x, y, 0.3, -50.0)
    np.testing.assert_array_equal(early.ground_speed, sea.made_good(x, y, 0.3, 0.0).ground_speed)
    # outside='raise' still raises for the box, but holds times.
    strict = Sea(ConstantSpeed(10.0), waves=sea.waves, currents=sea.currents, outside='raise')
    np.testing.assert_array_equal(strict.made_good(x[[0, 2]], y[[0, 2]], 0.3, 1e6).ground_speed,
                                  last.ground_speed[[0, 2]])
    with pytest.raises(ValueError, match=r'x = 5\.0 m is outside the current field'):
        strict.made_good(x, y, 0.3, 1e6)


def _held_speed(u0, t, t_star):
    """Return the current of the closed-form sea: u0·(1 − t/t*), held outside [0, 2t*]."""
    return u0 * (1.0 - np.clip(t, 0.0, 2.0 * t_star) / t_star)


def test_time_varying_current_and_waves_through_sea_closed_form():
    """
    Issue #11: a current that reverses at t* and waves that switch on after t*.

    The current is c(t) = c0·(1 − t/t*) (two slabs, c0 at 0 and −c0 at 2t*), the wave
    height 0 until t* then ramping to H at 2t* (travelling toward −x: from the east).
    At each (x, y, t) the test solves V(α)·sin(α − φ) = −c⊥ by brentq with
    V(α) = EQ13(H(t), from − α) and compares G = V cos(α − φ) + c∥ (SPEC §3).
    """
    from scipy.optimize import brentq
    t_star = 3600.0
    c0 = np.array([1.2, -0.9])
    h_max = ft_to_m(20.0)
    ax, ay = np.linspace(0.0, 5e4, 6), np.linspace(-2e4, 2e4, 5)
    ones = np.ones((ay.size, ax.size))
    currents = fields.CurrentField(ax, ay, np.stack([c0[0] * ones, -c0[0] * ones]),
                                   np.stack([c0[1] * ones, -c0[1] * ones]),
                                   t=[0.0, 2 * t_star])
    waves = fields.WaveField(ax, ay, np.stack([0 * ones, 0 * ones, h_max * ones]),
                             -np.ones((3,) + ones.shape), np.zeros((3,) + ones.shape),
                             t=[0.0, t_star, 2 * t_star])
    sea = Sea(EQ13, waves=waves, currents=currents)
    rng = np.random.default_rng(12)
    times = np.array([0.0, 900.0, 3000.0, 3600.0, 4500.0, 6000.0, 7200.0, 9e4])
    x = rng.uniform(0.0, 5e4, times.size)
    y = rng.uniform(-2e4, 2e4, times.size)
    track = rng.uniform(-math.pi, math.pi, times.size)
    out = sea.made_good(x, y, track, times)
    assert out.feasible.all()
    for k, (t, phi) in enumerate(zip(times, track)):
        c = _held_speed(c0, t, t_star)
        hs = h_max * np.clip(t / t_star - 1.0, 0.0, 1.0)
        c_par = c[0] * math.cos(phi) + c[1] * math.sin(phi)
        c_perp = -c[0] * math.sin(phi) + c[1] * math.cos(phi)

        def speed(alpha, hs=hs):
            return float(EQ13.speed(hs, 0.0 - alpha))            # waves from the east: 0

        delta = brentq(lambda d: speed(phi + d) * math.sin(d) + c_perp,
                       -0.5 * math.pi, 0.5 * math.pi, xtol=1e-15)
        ground = speed(phi + delta) * math.cos(delta) + c_par
        assert float(out.ground_speed[k]) == pytest.approx(ground, rel=1e-11, abs=1e-12), t
        assert float(out.heading[k]) == pytest.approx(phi + delta, abs=1e-10), t
    # A sea that sampled everything at t = 0 would differ by far more than the tolerance.
    frozen = sea.made_good(x, y, track, 0.0)
    assert np.abs(frozen.ground_speed - out.ground_speed)[2:].min() > 0.05


# --- known answers that mutation testing found missing (issue #11, doc/mutation-testing.md) ---

class _TimedCurrent:
    """An analytic current with forecast times [0, 100, 200] s: u = t / 100 m/s, v = y / 1000."""

    t = np.array([0.0, 100.0, 200.0])

    def sample(self, x, y, t=0.0):
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        return fields.CurrentSample(t / 100.0, y / 1000.0)


class _LateStorm:
    """Analytic waves: 1 m for t <= 0.5 s, then no data (NaN); no data above y = 50 m."""

    def sample(self, x, y, t=0.0):
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        hs = np.where((t <= 0.5) & (y <= 50.0), 1.0, np.nan)
        return fields.WaveSample(hs, np.ones_like(hs), np.zeros_like(hs), None)


def test_analytic_timed_field_is_held_at_its_first_and_last_times():
    """A non-grid field with times: t clipped to [t0, t_last] before sampling (u = t/100)."""
    sea = Sea(ConstantSpeed(10.0), currents=_TimedCurrent())
    assert sea.time_range() == (0.0, 200.0)
    assert not sea.held_outside([0.0, 150.0, 200.0])
    assert sea.held_outside([250.0]) and sea.held_outside([-1.0])
    t = np.array([-50.0, 0.0, 150.0, 200.0, 500.0])
    out = sea.made_good(np.zeros(5), np.zeros(5), 0.0, t)
    # Along the track (yaw 0) with v = 0 at y = 0: G = V + u(clip(t)).
    np.testing.assert_allclose(out.ground_speed, V + np.array([0.0, 0.0, 1.5, 2.0, 2.0]),
                               rtol=1e-15)
    # y is sampled too: v = 0.2 m/s across the track at y = 200 m needs a crab angle.
    cross = sea.made_good(0.0, 200.0, 0.0, 100.0)
    assert float(cross.heading) == pytest.approx(math.asin(-0.2 / V), abs=1e-12)


def test_time_range_and_held_outside_use_the_last_of_three_slabs():
    x, y = np.array([0.0, 10.0]), np.array([0.0, 10.0])
    u = np.zeros((3, 2, 2))
    sea = Sea(ConstantSpeed(10.0), currents=fields.CurrentField(x, y, u, u, t=[0.0, 50.0, 80.0]))
    assert sea.time_range() == (0.0, 80.0)
    assert not sea.held_outside([60.0, 80.0])
    assert sea.held_outside([80.5])


def test_defaults_sample_at_t0_and_floor_at_zero_speed():
    """made_good and navigable default to t = 0; min_speed_ms defaults to 0 (any speed > 0)."""
    sea = Sea(ConstantSpeed(10.0), waves=_LateStorm())
    assert sea.navigable(0.0, 0.0).tolist() is True
    assert sea.navigable(0.0, 0.0, 1.0).tolist() is False
    assert bool(sea.made_good(0.0, 0.0, 0.0).feasible)
    timed = Sea(ConstantSpeed(10.0), currents=_TimedCurrent())
    assert float(timed.made_good(0.0, 0.0, 0.0).ground_speed) == V
    slow = Sea(ConstantSpeed(0.5))                       # 0.257 m/s: slow, but navigable
    out = slow.made_good(0.0, 0.0, 0.0)
    assert bool(out.feasible) and float(out.ground_speed) == kn_to_ms(0.5)


def test_a_ship_needs_both_speed_and_calm_speed():
    class SpeedOnly:
        def speed(self, hs, rel):
            return np.full(np.shape(hs), 5.0)
    with pytest.raises(ValueError, match=r'^ship must be a speed model with speed\(\) and '):
        Sea(SpeedOnly())


def test_navigable_without_waves_with_nan_coordinates_and_analytic_waves():
    """Each of x, y, t non-finite makes a point not navigable; the others keep their answer."""
    calm = Sea(ConstantSpeed(10.0))
    assert calm.navigable([0.0, 1.0], [0.0, 2.0]).tolist() == [True, True]
    x = np.array([np.nan, 0.0, 0.0, 0.0, 0.0])
    y = np.array([0.0, np.nan, 0.0, 0.0, 60.0])
    t = np.array([0.0, 0.0, np.nan, 0.0, 0.0])
    assert calm.navigable(x, y, t).tolist() == [False, False, False, True, True]
    # Analytic waves: one finite point among non-finite ones (its own y and t are sampled).
    stormy = Sea(ConstantSpeed(10.0), waves=_LateStorm())
    assert stormy.navigable(x, y, t).tolist() == [False, False, False, True, False]
    assert stormy.navigable([np.nan, 0.0], [0.0, 0.0]).tolist() == [False, True]
    assert stormy.navigable([np.nan, 0.0], [0.0, 0.0], 1.0).tolist() == [False, False]


def test_navigable_samples_a_wave_grid_at_its_own_time():
    """A WaveField whose second slab has no data at a cell: navigable at t = 0, not at t = 3600."""
    wx, wy = np.arange(0.0, 31.0, 10.0), np.arange(0.0, 31.0, 10.0)
    hs = np.ones((2, wy.size, wx.size))
    hs[1] = np.nan
    sea = Sea(ConstantSpeed(10.0), waves=fields.WaveField(wx, wy, hs, np.ones_like(hs),
                                                          np.zeros_like(hs), t=[0.0, 3600.0]))
    assert sea.navigable([5.0, np.nan], [5.0, 5.0], 0.0).tolist() == [True, False]
    assert sea.navigable([5.0, np.nan], [5.0, 5.0], 3600.0).tolist() == [False, False]


def test_resolution_reads_both_axes_including_two_point_ones():
    x2, y3 = np.array([0.0, 1.0]), np.array([0.0, 10.0, 20.0])
    z = np.zeros((y3.size, x2.size))
    fine_x = Sea(ConstantSpeed(10.0), currents=fields.CurrentField(x2, y3, z, z))
    assert fine_x.resolution_m() == 1.0
    zt = z.T
    fine_y = Sea(ConstantSpeed(10.0), currents=fields.CurrentField(y3, x2, zt, zt))
    assert fine_y.resolution_m() == 1.0


def test_exact_feasibility_boundaries():
    """G = 0 and V = min_speed_ms are not navigable (SPEC §3: G <= 0); G = 0.5 m/s is."""
    head_on = Sea(ConstantSpeed(10.0), currents=fields.UniformCurrent(-V, 0.0))
    out = head_on.made_good(0.0, 0.0, 0.0)
    assert float(out.ground_speed) == 0.0 and not bool(out.feasible)
    slow = Sea(ConstantSpeed(10.0), currents=fields.UniformCurrent(0.5 - V, 0.0))
    out = slow.made_good(0.0, 0.0, 0.0)
    assert bool(out.feasible) and float(out.ground_speed) == pytest.approx(0.5, rel=1e-12)
    at_floor = Sea(ConstantSpeed(10.0), min_speed_ms=V)
    assert not bool(at_floor.made_good(0.0, 0.0, 0.0).feasible)
    at_floor_current = Sea(ConstantSpeed(10.0), currents=fields.UniformCurrent(0.1, 0.0),
                           min_speed_ms=V)
    assert not bool(at_floor_current.made_good(0.0, 0.0, 0.0).feasible)


def test_headings_of_feasible_points_survive_an_infeasible_neighbour():
    """One NaN track among feasible ones: the others keep their crab angle (SPEC §3)."""
    sea = Sea(ConstantSpeed(10.0), currents=fields.UniformCurrent(0.0, 1.0))
    track = np.array([0.0, np.nan, 0.5])
    out = sea.made_good(np.zeros(3), np.zeros(3), track)
    assert out.feasible.tolist() == [True, False, True]
    c_perp = np.cos(track[[0, 2]])                          # (0, 1) across each track
    np.testing.assert_allclose(out.heading[[0, 2]], track[[0, 2]] + np.arcsin(-c_perp / V),
                               atol=1e-12)
    np.testing.assert_allclose(out.ground_speed[[0, 2]],
                               V * np.sqrt(1.0 - (c_perp / V) ** 2) + np.sin(track[[0, 2]]),
                               rtol=1e-12)
    assert out.ground_speed[1] == 0.0


def test_chart_scale_outside_its_box_is_infeasible():
    """A chart scale on [0, 10]²: inside, its value; outside, not feasible (never raises)."""
    scale = fields.ScalarField([0.0, 10.0], [0.0, 10.0], np.full((2, 2), 0.5), name='k')
    sea = Sea(ConstantSpeed(10.0), chart_scale=scale)
    out = sea.made_good(np.array([5.0, 20.0]), np.array([5.0, 5.0]), 0.0)
    assert out.feasible.tolist() == [True, False]
    assert out.chart_scale.tolist() == [0.5, 1.0]
    none_inside = sea.made_good(np.array([20.0, 30.0]), np.array([5.0, 5.0]), 0.0)
    assert none_inside.feasible.tolist() == [False, False]
    assert none_inside.chart_scale.tolist() == [1.0, 1.0]


def test_a_trial_at_a_non_finite_place_or_time_is_infeasible_not_an_exception():
    """An ETA past an infeasible leg is +inf; asking the sea there must not raise (issue #7)."""
    x = np.linspace(0.0, 1.0e5, 5)
    waves = fields.WaveField(x, x, np.ones((5, 5)), np.ones((5, 5)), np.zeros((5, 5)),
                             interpolation='linear')
    currents = fields.CurrentField(x, x, np.zeros((5, 5)), np.full((5, 5), 0.5))
    sea = Sea(ContinuousWaveModel.named('eq13'), waves=waves, currents=currents)
    out = sea.made_good([5e4, 5e4, np.nan, 5e4], [5e4, 5e4, 5e4, np.inf], 0.0,
                        [0.0, np.inf, 0.0, 0.0])
    np.testing.assert_array_equal(out.feasible, [True, False, False, False])
    assert np.all(out.ground_speed[1:] == 0.0) and out.ground_speed[0] > 0.0
    with pytest.raises(ValueError):
        waves.sample(5e4, 5e4, np.inf)                  # the field alone still refuses


def test_undefined_and_defined_directions_in_one_call():
    """A batch mixing (0, 0) and real wave directions: each point its own rel (SPEC §3)."""
    angle = 2.0
    scale = np.array([0.0, 1.0, 0.0, 1.0])

    class Mixed:
        def sample(self, x, y, t=0.0):
            n = np.shape(x)
            return fields.WaveSample(np.full(n, 2.0), scale * np.cos(angle),
                                     scale * np.sin(angle), None)

    track = np.array([0.3, -1.0, 2.5, 0.7])
    out = Sea(EQ13, waves=Mixed()).made_good(np.zeros(4), np.zeros(4), track)
    rel = np.where(scale > 0.0, np.arctan2(-np.sin(angle), -np.cos(angle)) - track, 0.0)
    # (Eq. 11 with no current is compiled, cos(rel) from the unit vector: to round-off.)
    np.testing.assert_allclose(out.water_speed, EQ13.speed(2.0, rel), rtol=1e-15, atol=0)
    # Nearly head seas (from 0.3 rad off the bow) and 7.9 m/s across the track, more than
    # V(φ) = 7.76 m/s: the defined point needs the bisection, each with its own rel.
    near_head = np.pi - 0.3

    class MixedHead:
        def sample(self, x, y, t=0.0):
            n = np.shape(x)
            return fields.WaveSample(np.full(n, 2.0), scale * np.cos(near_head),
                                     scale * np.sin(near_head), None)

    current = fields.UniformCurrent(0.0, 7.9)
    out = Sea(EQ13, waves=MixedHead(), currents=current).made_good(np.zeros(4), np.zeros(4),
                                                                   np.zeros(4))
    alone = Sea(EQ13, waves=fields.UniformWaves(2.0, near_head), currents=current)
    ref = alone.made_good(0.0, 0.0, 0.0)
    assert float(EQ13.speed(2.0, -0.3)) < 7.9 and bool(ref.feasible)
    assert out.feasible.tolist() == [False, True, False, True]    # head seas: V < 7.9
    np.testing.assert_allclose(out.heading[[1, 3]], float(ref.heading), atol=1e-9)
    np.testing.assert_allclose(out.ground_speed[[1, 3]], float(ref.ground_speed), atol=1e-9)


def test_shapes_broadcast_from_any_argument():
    """The answer takes the broadcast shape of x, y, track and t, whichever is largest."""
    sea = Sea(EQ13, waves=HamiltonSea(10.0), currents=fields.UniformCurrent(0.3, 0.1))
    ys = np.array([0.0, 1e5, 2e5])
    by_y = sea.made_good(0.0, ys, 0.2)
    assert by_y.ground_speed.shape == (3,)
    for k, yk in enumerate(ys):
        assert by_y.ground_speed[k] == float(sea.made_good(0.0, yk, 0.2).ground_speed)
    timed = Sea(ConstantSpeed(10.0), currents=_TimedCurrent())
    by_t = timed.made_good(0.0, 0.0, 0.0, np.array([0.0, 100.0, 200.0]))
    np.testing.assert_allclose(by_t.ground_speed, V + np.array([0.0, 1.0, 2.0]), rtol=1e-15)
    assert sea.made_good(np.zeros(0), np.zeros(0), 0.0).ground_speed.shape == (0,)
    waves = HamiltonSea(10.0).to_wave_field()
    empty = Sea(EQ13, waves=waves).made_good(np.zeros(0), np.zeros(0), 0.0)
    assert empty.ground_speed.shape == (0,) and empty.feasible.shape == (0,)


def test_directions_times_positions_price_as_each_direction_alone():
    """The graph's outer product (eq. 11 by the angle-sum identity) gives the per-call speeds."""
    sea = Sea(EQ13, waves=HamiltonSea(20.0, transition_nm=0.0))
    rng = np.random.default_rng(5)
    x = rng.uniform(0.0, nm_to_m(4800.0), (1, 40))
    y = rng.uniform(-nm_to_m(300.0), nm_to_m(300.0), (1, 40))
    yaw = np.linspace(-math.pi, math.pi, 16, endpoint=False)[:, None]
    both = sea.made_good(x, y, yaw)
    assert both.ground_speed.shape == (16, 40)
    for k in range(16):
        alone = sea.made_good(x[0], y[0], float(yaw[k, 0]))
        np.testing.assert_allclose(both.ground_speed[k], alone.ground_speed, rtol=1e-14)
        assert both.feasible[k].tolist() == alone.feasible.tolist()
    # A point on the central segment (undefined direction: head seas) takes the other path.
    x[0, 0], y[0, 0] = nm_to_m(2400.0), nm_to_m(-1.0)
    both = sea.made_good(x, y, yaw)
    alone = sea.made_good(x[0, 0], y[0, 0], yaw[:, 0])
    np.testing.assert_array_equal(both.ground_speed[:, 0], alone.ground_speed)
    assert np.ptp(alone.ground_speed) == 0.0


def test_every_point_outside_the_fields_is_infeasible_without_raising():
    wx = np.array([0.0, 10.0])
    ones = np.ones((2, 2))
    waves = fields.WaveField(wx, wx, ones, ones, 0 * ones)
    currents = fields.CurrentField(wx, wx, ones, ones)
    x, y = np.array([50.0, 60.0]), np.array([5.0, 5.0])
    for sea in (Sea(EQ13, waves=waves), Sea(EQ13, currents=currents),
                Sea(EQ13, waves=waves, currents=currents)):
        out = sea.made_good(x, y, 0.4)
        assert out.feasible.tolist() == [False, False]
        assert out.ground_speed.tolist() == [0.0, 0.0]
        assert out.heading.tolist() == [0.4, 0.4]


def test_a_model_speed_that_is_not_finite_is_zero_and_infeasible():
    """SpeedMadeGood: water_speed is 0 where undefined (here the model answers NaN)."""
    class Undefined:
        calm_speed_ms = 5.0

        def speed(self, hs, rel):
            return np.where(np.asarray(hs) > 5.0, np.nan, 5.0) + 0.0 * np.asarray(rel)
    sea = Sea(Undefined(), waves=fields.UniformWaves(6.0, 0.0))
    out = sea.made_good(np.zeros(3), np.zeros(3), np.array([0.0, 1.0, 2.0]))
    assert out.water_speed.tolist() == [0.0, 0.0, 0.0]
    assert out.feasible.tolist() == [False, False, False]


def test_bounds_only_from_fields_with_both_axes_and_contains():
    class OnlyContains:
        def contains(self, x, y):
            return np.ones(np.shape(x), dtype=bool)

        def sample(self, x, y, t=0.0):
            return fields.CurrentSample(np.zeros(np.shape(x)), np.zeros(np.shape(x)))

    class OnlyX(OnlyContains):
        x = np.array([0.0, 1.0])
    for field in (OnlyContains(), OnlyX()):
        sea = Sea(ConstantSpeed(10.0), currents=field)
        assert sea.bounds() is None and sea.resolution_m() is None


def test_inside_points_keep_their_own_samples_beside_outside_and_non_finite_ones():
    """Scale 1 + x/100 + y/1000 on [0, 10]²: inside points their own k; NaN/inf t masked."""
    gx = np.array([0.0, 10.0])
    values = 1.0 + gx[np.newaxis, :] / 100.0 + gx[:, np.newaxis] / 1000.0
    sea = Sea(ConstantSpeed(10.0), chart_scale=fields.ScalarField(gx, gx, values, name='k'))
    out = sea.made_good(np.array([20.0, 2.0, 8.0]), np.array([5.0, 3.0, 9.0]), 0.0)
    assert out.feasible.tolist() == [False, True, True]
    np.testing.assert_allclose(out.chart_scale, [1.0, 1.023, 1.089], rtol=1e-15)
    timed = Sea(ConstantSpeed(10.0), currents=_TimedCurrent())
    out = timed.made_good(np.zeros(3), np.zeros(3), 0.0, np.array([0.0, np.inf, 150.0]))
    assert out.feasible.tolist() == [True, False, True]
    np.testing.assert_allclose(out.ground_speed, [V, 0.0, V + 1.5], rtol=1e-15)


def test_the_answer_never_shares_memory_with_the_callers_track():
    """The heading (α = φ with no current) is a fresh array, track broadcast or not."""
    sea = Sea(EQ13, waves=HamiltonSea(20.0))
    x = np.linspace(0.0, nm_to_m(4800.0), 6)
    for track in (np.linspace(-1.0, 1.0, 6), np.array([0.3]), np.linspace(-1.0, 1.0, 4)[:, None]):
        out = sea.made_good(x, 0.0 * x, track)
        assert not np.may_share_memory(out.heading, track)
        assert not np.may_share_memory(out.ground_speed, out.water_speed)
        np.testing.assert_array_equal(out.heading, np.broadcast_to(track, out.heading.shape))


def test_made_good_may_be_asked_concurrently_on_the_kernels_sea_with_its_splines_fitted():
    """
    The kernel's sea says yes and has fitted what either path reads; other seas say no.

    Yes: Hamilton's ship in cubic waves and currents (the waves' three sea-state
    splines and the currents' two fitted, the period's not); no: a constant
    speed (the numpy path), linear waves, a subclass with its own made_good.
    """
    x, y, t = np.arange(5.0) * 1e3, np.arange(4.0) * 1e3, np.arange(3) * 3600.0
    hs = np.ones((t.size, y.size, x.size))
    model = ContinuousWaveModel(15.0, 0.3, 0.15)

    def waves(**kw):
        return WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs), 8.0 + hs, t=t, **kw)

    currents = CurrentField(x, y, 0.2 * hs, 0.0 * hs, t=t)
    sea = Sea(model, waves=waves(), currents=currents)
    assert sea.waves._coef_fitted is None
    assert sea.made_good_concurrent()
    assert sea.waves._coef_count == WaveField.SEA_STATE_SPLINES == 3
    assert currents._coef_count == 2

    class Own(Sea):
        def made_good(self, x, y, track, t=0.0):
            return super().made_good(x, y, track, t)

    assert not Sea(ConstantSpeed(7.0), waves=waves()).made_good_concurrent()
    assert not Sea(model, waves=waves(interpolation='linear')).made_good_concurrent()
    assert not Own(model, waves=waves()).made_good_concurrent()

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The heading to steer when several hold the track (SPEC §3, motion._bisect; issue #11).

A ship whose speed depends on the relative wave direction, in head seas and a
cross current larger than its head-sea speed: the fixed-point iteration
cannot start (|c⊥| > V(φ)), so Sea falls back to bisection, and
``V(φ + δ)·sin δ = −c⊥`` has three roots.  The heading must be the one that
makes the most way along the track (largest ``V·cos δ``); the roots and
their way are found here by a dense scan and brentq.
"""

from heading_answers import eq11_ms, most_way_root
import numpy as np
import pytest
from scipy.optimize import brentq

from ship_routing.sea import fields
from ship_routing.sea import motion

#: |rel| (rad) and the speed there (m/s), linear between: slow straight into the sea.
NODES_RAD = np.array([0.0, 0.2, 0.3, 0.6, 0.8, np.pi])
NODES_MS = np.array([1.5, 1.5, 5.0, 5.0, 2.2, 2.2])
CROSS_MS = 2.0
ALONG_MS = 0.5


class PolarShip:
    """A speed model (SPEC §2.1 contract) given by NODES: V(|rel|) in m/s, even in rel."""

    calm_speed_ms = 5.0

    def speed(self, hs_m, rel):
        """Return V at the relative wave direction ``rel`` (the height is ignored)."""
        rel = np.abs(np.asarray(rel, dtype=float))
        return np.broadcast_to(np.interp(rel, NODES_RAD, NODES_MS),
                               np.broadcast_shapes(np.shape(hs_m), rel.shape)).copy()


def roots_by_hand(c_perp):
    """Return every δ in [−π/2, π/2] with V(|δ|)·sin δ + c⊥ = 0 (scan, then brentq)."""
    def f(d):
        return np.interp(abs(d), NODES_RAD, NODES_MS) * np.sin(d) + c_perp

    grid = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 20001)
    values = np.interp(np.abs(grid), NODES_RAD, NODES_MS) * np.sin(grid) + c_perp
    return [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in
            zip(grid[:-1], grid[1:], values[:-1], values[1:]) if fa * fb < 0.0]


@pytest.mark.parametrize('track', [0.0, 0.9, -2.4])
@pytest.mark.parametrize('side', [1.0, -1.0])
def test_the_heading_chosen_makes_the_most_way(track, side):
    # Waves come from the track direction (head seas): rel = −δ.  Current: ALONG_MS along
    # the track and side·CROSS_MS to its left, so c⊥ = side·CROSS_MS.
    c_perp = side * CROSS_MS
    u = ALONG_MS * np.cos(track) - c_perp * np.sin(track)
    v = ALONG_MS * np.sin(track) + c_perp * np.cos(track)
    sea = motion.Sea(PolarShip(), waves=fields.UniformWaves(1.0, track + np.pi),
                     currents=fields.UniformCurrent(u, v))
    assert NODES_MS[0] < CROSS_MS                  # no fixed point from α = φ: bisection
    roots = roots_by_hand(c_perp)
    assert len(roots) == 3
    way = [np.interp(abs(d), NODES_RAD, NODES_MS) * np.cos(d) for d in roots]
    best = roots[int(np.argmax(way))]
    assert abs(best) == pytest.approx(np.arcsin(CROSS_MS / 5.0), abs=1e-12)
    assert max(way) > 1.5 * sorted(way)[-2]        # the wrong bracket would be far off
    mg = sea.made_good(0.0, 0.0, track)
    assert bool(mg.feasible)
    delta = np.angle(np.exp(1j * (float(mg.heading) - track)))
    assert delta == pytest.approx(best, abs=1e-9)
    assert float(mg.water_speed) == pytest.approx(5.0, abs=1e-9)
    assert float(mg.ground_speed) == pytest.approx(max(way) + ALONG_MS, abs=1e-9)


#: A second polar: the same fast band, and a third root near δ = 1.35 rad where V·cos δ is
#: small but V / cos δ is the largest (a score of V / cos δ would pick it).
NODES2_RAD = np.array([0.0, 0.2, 0.3, 0.6, 0.8, 1.3, 1.4, np.pi])
NODES2_MS = np.array([1.5, 1.5, 5.0, 5.0, 1.9, 1.9, 2.3, 2.3])


class PolarShip2(PolarShip):
    """PolarShip with NODES2."""

    def speed(self, hs_m, rel):
        """Return V at the relative wave direction ``rel`` (the height is ignored)."""
        rel = np.abs(np.asarray(rel, dtype=float))
        return np.broadcast_to(np.interp(rel, NODES2_RAD, NODES2_MS),
                               np.broadcast_shapes(np.shape(hs_m), rel.shape)).copy()


def _sea(ship, track, c_perp, c_par=ALONG_MS):
    u = c_par * np.cos(track) - c_perp * np.sin(track)
    v = c_par * np.sin(track) + c_perp * np.cos(track)
    return motion.Sea(ship, waves=fields.UniformWaves(1.0, track + np.pi),
                      currents=fields.UniformCurrent(u, v))


@pytest.mark.parametrize('side', [1.0, -1.0])
def test_the_way_is_v_cos_delta_not_v_over_cos_delta(side):
    c_perp = side * CROSS_MS

    def f(d):
        return np.interp(abs(d), NODES2_RAD, NODES2_MS) * np.sin(d) + c_perp
    grid = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 20001)
    values = f(grid)
    roots = [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in
             zip(grid[:-1], grid[1:], values[:-1], values[1:]) if fa * fb < 0.0]
    assert len(roots) == 3
    speeds = [np.interp(abs(d), NODES2_RAD, NODES2_MS) for d in roots]
    way = [s * np.cos(d) for s, d in zip(speeds, roots)]
    over = [s / np.cos(d) for s, d in zip(speeds, roots)]
    assert np.argmax(way) != np.argmax(over)
    best = roots[int(np.argmax(way))]
    mg = _sea(PolarShip2(), 0.3, c_perp).made_good(0.0, 0.0, 0.3)
    assert bool(mg.feasible)
    assert float(mg.heading) - 0.3 == pytest.approx(best, abs=1e-9)
    assert float(mg.ground_speed) == pytest.approx(max(way) + ALONG_MS, abs=1e-9)


def test_batched_headings_equal_one_by_one():
    """Many tracks in one call (some by fixed point, some by bisection) = each alone."""
    sea = _sea(PolarShip(), 0.0, CROSS_MS)
    tracks = np.linspace(-np.pi, np.pi, 73)
    batch = sea.made_good(np.zeros(tracks.size), np.zeros(tracks.size), tracks)
    alone = [sea.made_good(0.0, 0.0, tr) for tr in tracks]
    assert batch.feasible.tolist() == [bool(a.feasible) for a in alone]
    # Track 0 needs the bisection (|c⊥| > V(φ)), most others a few fixed-point steps.
    assert bool(alone[36].feasible) and float(alone[36].water_speed) == pytest.approx(5.0)
    np.testing.assert_allclose(batch.heading, [float(a.heading) for a in alone], atol=1e-12)
    np.testing.assert_allclose(batch.ground_speed, [float(a.ground_speed) for a in alone],
                               atol=1e-12)


# --- Newton's method on the heading (motion._newton_heading), for models with speed_slope ---

class SlopedShip:
    """Hamilton's eq. 11 model with its slope, not a ContinuousWaveModel (no compiled path)."""

    def __init__(self, c0, c1, c2):
        from ship_routing.sea.speed_models import ContinuousWaveModel
        self.model = ContinuousWaveModel(c0, c1, c2)
        self.c = (c0, c1, c2)
        self.calm_speed_ms = self.model.calm_speed_ms

    def speed(self, hs_m, rel):
        """Return eq. 11's V (m/s)."""
        return self.model.speed(hs_m, rel)

    def speed_slope(self, hs_m, rel):
        """Return (V, dV/drel) (m/s, m/s per rad)."""
        return self.model.speed_slope(hs_m, rel)


@pytest.mark.parametrize('compiled', [False, True])
@pytest.mark.parametrize('c, hs_ft, current', [
    ((18.0, 0.30, 0.15), 20.0, (0.8, -1.7)),      # eq. 13, a gentle slope
    ((18.0, 0.25, 0.25), 30.0, (0.0, -1.0)),      # strong heading dependence
    ((18.0, 0.25, 0.25), 30.0, (0.0, -2.5)),      # |c⊥| > V(φ) into the sea: bisection
    ((12.0, 0.30, -0.25), 15.0, (2.5, 1.5)),      # c2 < 0, a current near V across
])
def test_newton_heading_is_the_root_of_most_way(c, hs_ft, current, compiled):
    """Newton's steps (numpy, or compiled for the model itself): the most-way root, to 1e-9."""
    ship = SlopedShip(*c).model if compiled else SlopedShip(*c)
    from_angle = -0.4                                 # waves come from yaw −0.4
    waves = fields.UniformWaves(hs_ft * 0.3048, from_angle + np.pi)
    sea = motion.Sea(ship, waves=waves, currents=fields.UniformCurrent(*current))
    tracks = np.linspace(-np.pi, np.pi, 25)[:-1]
    mg = sea.made_good(np.zeros(tracks.size), np.zeros(tracks.size), tracks)
    u, v = current
    for k, track in enumerate(tracks):
        c_perp = -u * np.sin(track) + v * np.cos(track)
        c_par = u * np.cos(track) + v * np.sin(track)
        best = most_way_root(c, hs_ft * 0.3048, from_angle, track, c_perp)
        speed = None if best is None else eq11_ms(c, hs_ft * 0.3048, from_angle - track - best)
        if best is None or speed * np.cos(best) + c_par <= 0.0:
            assert not mg.feasible[k], track
            continue
        assert mg.feasible[k], track
        delta = np.angle(np.exp(1j * (mg.heading[k] - track)))
        assert delta == pytest.approx(best, abs=1e-9), track
        assert mg.water_speed[k] == pytest.approx(speed, rel=1e-9)
        assert mg.ground_speed[k] == pytest.approx(speed * np.cos(best) + c_par, rel=1e-9)


@pytest.mark.parametrize('compiled', [False, True])
def test_newton_heading_where_the_wave_direction_is_undefined_or_missing(compiled):
    """Cancelled directions judge the head-sea speed (rel = 0, no slope); NaN hs is infeasible."""
    c = (18.0, 0.30, 0.15)
    ship = SlopedShip(*c).model if compiled else SlopedShip(*c)
    x = np.array([0.0, 1.0, 2.0, 3.0])
    gx, _ = np.meshgrid(x, x)
    dir_x = np.where(gx < 1.5, 1.0, -1.0)            # cancels half way, x = 1.5
    hs = np.full((4, 4), 6.0)
    hs[3, 3] = np.nan
    waves = fields.WaveField(x, x, hs, dir_x, np.zeros((4, 4)), interpolation='linear')
    current = (0.3, 2.0)
    sea = motion.Sea(ship, waves=waves, currents=fields.UniformCurrent(*current))
    tracks = np.array([0.1, 0.7, -2.5])
    mg = sea.made_good(1.5, 1.0, tracks)
    v_head = eq11_ms(c, 6.0, 0.0)
    c_perp = -current[0] * np.sin(tracks) + current[1] * np.cos(tracks)
    c_par = current[0] * np.cos(tracks) + current[1] * np.sin(tracks)
    assert mg.feasible.all()
    np.testing.assert_allclose(mg.heading, tracks + np.arcsin(-c_perp / v_head), atol=1e-12)
    np.testing.assert_allclose(mg.water_speed, v_head, rtol=1e-13)
    np.testing.assert_allclose(mg.ground_speed, np.sqrt(v_head ** 2 - c_perp ** 2) + c_par,
                               rtol=1e-12)
    assert not sea.made_good(2.9, 2.9, 0.1).feasible


def test_newton_and_the_fixed_point_agree_point_by_point_in_a_random_sea():
    """A model with speed_slope (Newton) and without (fixed point) give the same answer."""
    c = (18.0, 0.30, 0.15)
    rng = np.random.default_rng(5)
    x = np.arange(0.0, 50e3 + 1.0, 10e3)
    hs = rng.uniform(0.0, 8.0, (6, 6))
    ang = rng.uniform(-np.pi, np.pi, (6, 6))
    waves = fields.WaveField(x, x, hs, np.cos(ang), np.sin(ang))
    current = fields.UniformCurrent(1.1, -0.9)
    px, py = rng.uniform(0.0, 50e3, 400), rng.uniform(0.0, 50e3, 400)
    tracks = rng.uniform(-np.pi, np.pi, 400)

    class NoSlope:
        calm_speed_ms = SlopedShip(*c).calm_speed_ms

        def speed(self, hs_m, rel):
            return eq11_ms(c, np.asarray(hs_m, dtype=float), rel)

    newton = motion.Sea(SlopedShip(*c), waves=waves, currents=current).made_good(px, py, tracks)
    fixed = motion.Sea(NoSlope(), waves=waves, currents=current).made_good(px, py, tracks)
    np.testing.assert_array_equal(newton.feasible, fixed.feasible)
    ok = newton.feasible
    assert ok.mean() > 0.9
    np.testing.assert_allclose(newton.heading[ok], fixed.heading[ok], atol=1e-10)
    np.testing.assert_allclose(newton.ground_speed[ok], fixed.ground_speed[ok], rtol=1e-11)


@pytest.mark.parametrize('c, hs_ft, current', [
    ((18.0, 0.30, 0.15), 20.0, (0.8, -1.7)),
    ((18.0, 0.25, 0.25), 30.0, (0.0, -1.0)),
])
def test_newton_settles_without_the_bisection_where_a_fixed_point_exists(c, hs_ft, current):
    """Where |c⊥| < V(φ) Newton's steps settle on their own: no point goes to _bisect."""
    calls = []
    original = motion._bisect

    def spy(*args):
        calls.append(int(args[4].sum()))
        return original(*args)

    tracks = np.linspace(-np.pi, np.pi, 25)[:-1]
    waves = fields.UniformWaves(hs_ft * 0.3048, -0.4 + np.pi)
    sea = motion.Sea(SlopedShip(*c), waves=waves, currents=fields.UniformCurrent(*current))
    u, v = current
    c_perp = -u * np.sin(tracks) + v * np.cos(tracks)
    start = eq11_ms(c, hs_ft * 0.3048, -0.4 - tracks)
    assert np.all(np.abs(c_perp) < start)              # Newton can start everywhere
    motion._bisect = spy
    try:
        mg = sea.made_good(np.zeros(tracks.size), np.zeros(tracks.size), tracks)
    finally:
        motion._bisect = original
    assert calls == []
    assert mg.feasible.all()
    rel = -0.4 - mg.heading
    res = np.abs(eq11_ms(c, hs_ft * 0.3048, rel) * np.sin(mg.heading - tracks) + c_perp)
    assert res.max() <= 1e-12

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Known answers for motion.Sea's heading paths the mutation run found untested (issue #11).

* A ``fixed_heading`` with currents: the speed is V judged for the fixed heading
  α₀, a constant V₀ = V(from − α₀) at each point, so the heading steered solves
  ``V₀·sin(α − φ) = −c⊥`` in closed form, ``α = φ + arcsin(−c⊥ / V₀)``, and
  ``G = V₀·cos(α − φ) + c∥ = √(V₀² − c⊥²) + c∥`` (SPEC §3).  Hamilton's model
  itself must not take the compiled path, which judges the actual heading.
* One call mixing points whose wave direction is defined and undefined (cancelled
  by interpolation): the undefined ones are head seas (rel = 0, V the head-sea
  speed, the closed form above), the defined ones the most-way root (brentq),
  and every point the same as asked alone, on Newton's path (a model with
  ``speed_slope``) and on the compiled path (the model itself).
"""

from heading_answers import eq11_ms, most_way_root
import numpy as np
import pytest

from ship_routing.sea import fields
from ship_routing.sea import motion
from ship_routing.sea.speed_models import ContinuousWaveModel

C = (18.0, 0.30, 0.15)                 # Hamilton's eq. 13 coefficients (knots, feet)


class SlopedShip:
    """Eq. 11 with its slope but not a ContinuousWaveModel: Newton's numpy path."""

    def __init__(self, c0, c1, c2):
        self.model = ContinuousWaveModel(c0, c1, c2)
        self.calm_speed_ms = self.model.calm_speed_ms

    def speed(self, hs_m, rel):
        """Return eq. 11's V (m/s)."""
        return self.model.speed(hs_m, rel)

    def speed_slope(self, hs_m, rel):
        """Return (V, dV/drel) (m/s, m/s per rad)."""
        return self.model.speed_slope(hs_m, rel)


def _ship(kind):
    return ContinuousWaveModel(*C) if kind == 'model' else SlopedShip(*C)


@pytest.mark.parametrize('kind', ['model', 'sloped'])
def test_fixed_heading_with_a_current_steers_the_closed_form(kind):
    """V is judged at α₀ only: α = φ + arcsin(−c⊥/V₀), G = √(V₀² − c⊥²) + c∥."""
    h_m, from_angle, fixed = 20.0 * 0.3048, -0.4, 0.9
    u, v = 0.8, -1.7
    sea = motion.Sea(_ship(kind), waves=fields.UniformWaves(h_m, from_angle + np.pi),
                     currents=fields.UniformCurrent(u, v), fixed_heading=fixed)
    tracks = np.linspace(-np.pi, np.pi, 25)[:-1]
    mg = sea.made_good(np.zeros(tracks.size), np.zeros(tracks.size), tracks)
    v0 = eq11_ms(C, h_m, from_angle - fixed)         # 5.76 m/s, the same for every track
    c_perp = -u * np.sin(tracks) + v * np.cos(tracks)
    c_par = u * np.cos(tracks) + v * np.sin(tracks)
    assert mg.feasible.all()
    np.testing.assert_allclose(mg.water_speed, v0, rtol=1e-13)
    np.testing.assert_allclose(np.angle(np.exp(1j * (mg.heading - tracks))),
                               np.arcsin(-c_perp / v0), atol=1e-12)
    np.testing.assert_allclose(mg.ground_speed, np.sqrt(v0 ** 2 - c_perp ** 2) + c_par,
                               rtol=1e-12)
    # The actual heading's V differs from V₀ by far more than the tolerances above.
    assert np.abs(eq11_ms(C, h_m, from_angle - mg.heading) - v0).max() > 0.1


@pytest.mark.parametrize('kind', ['model', 'sloped'])
def test_fixed_heading_where_the_cross_current_beats_v0(kind):
    """|c⊥| >= V₀ is infeasible though the actual heading's V (up to 7.7 m/s) would beat it."""
    h_m, from_angle, fixed = 20.0 * 0.3048, -0.4, 0.9
    v0 = eq11_ms(C, h_m, from_angle - fixed)
    drift = 7.0                                       # V₀ < 7 < V in following seas
    sea = motion.Sea(_ship(kind), waves=fields.UniformWaves(h_m, from_angle + np.pi),
                     currents=fields.UniformCurrent(0.0, drift), fixed_heading=fixed)
    tracks = np.linspace(-np.pi, np.pi, 73)[:-1]
    mg = sea.made_good(np.zeros(tracks.size), np.zeros(tracks.size), tracks)
    c_perp, c_par = drift * np.cos(tracks), drift * np.sin(tracks)
    expected = (np.abs(c_perp) < v0) & (np.sqrt(np.maximum(v0 ** 2 - c_perp ** 2, 0.0))
                                        + c_par > 0.0)
    assert 0 < expected.sum() < tracks.size
    np.testing.assert_array_equal(mg.feasible, expected)
    np.testing.assert_array_equal(mg.ground_speed[~expected], 0.0)
    np.testing.assert_allclose(mg.ground_speed[expected],
                               np.sqrt(v0 ** 2 - c_perp[expected] ** 2) + c_par[expected],
                               rtol=1e-12)


FROM_WEST = np.arctan2(-0.5, -1.0)
FROM_EAST = np.arctan2(0.5, 1.0)


def _mixed_sea(kind, current):
    # Directions toward (1, 0.5) for x < 1.5 and (−1, −0.5) beyond: linear interpolation
    # cancels them at x = 1.5 (undefined); they come from FROM_WEST at x = 0.5, FROM_EAST at
    # x = 2.5 (not 0 or π, so the sign of rel matters to eq. 11).
    x = np.array([0.0, 1.0, 2.0, 3.0])
    gx, gy = np.meshgrid(x, x)
    sign = np.where(gx < 1.5, 1.0, -1.0)
    hs = 4.0 + 0.5 * gx + 0.25 * gy                  # 4.75 .. 5.75 m at y = 1
    waves = fields.WaveField(x, x, hs, sign, 0.5 * sign, interpolation='linear')
    return motion.Sea(_ship(kind), waves=waves, currents=fields.UniformCurrent(*current))


@pytest.mark.parametrize('kind', ['model', 'sloped'])
def test_defined_and_undefined_directions_in_one_call(kind):
    """Head seas where the direction cancels, the most-way root elsewhere, as asked alone."""
    current = (0.3, 2.0)
    sea = _mixed_sea(kind, current)
    px = np.array([0.5, 1.5, 2.5, 1.5, 0.5, 2.5, 1.5, 0.5])
    tracks = np.array([0.1, 0.1, 0.1, 0.7, 0.7, -2.5, -2.5, 2.0])
    from_of = {0.5: FROM_WEST, 1.5: None, 2.5: FROM_EAST}
    mg = sea.made_good(px, np.ones(px.size), tracks)
    u, v = current
    for k, (x, track) in enumerate(zip(px, tracks)):
        h_m = 4.0 + 0.5 * x + 0.25
        c_perp = -u * np.sin(track) + v * np.cos(track)
        c_par = u * np.cos(track) + v * np.sin(track)
        if from_of[x] is None:
            speed = eq11_ms(C, h_m, 0.0)               # head seas, whatever the heading
            delta = np.arcsin(-c_perp / speed)
        else:
            delta = most_way_root(C, h_m, from_of[x], track, c_perp)
            speed = eq11_ms(C, h_m, from_of[x] - track - delta)
        assert mg.feasible[k], k
        assert np.angle(np.exp(1j * (mg.heading[k] - track))) == pytest.approx(delta, abs=1e-9)
        assert mg.water_speed[k] == pytest.approx(speed, rel=1e-9)
        assert mg.ground_speed[k] == pytest.approx(speed * np.cos(delta) + c_par, rel=1e-9)
        alone = sea.made_good(x, 1.0, track)
        assert float(alone.heading) == pytest.approx(mg.heading[k], abs=1e-12)
        assert float(alone.ground_speed) == pytest.approx(mg.ground_speed[k], rel=1e-12)


@pytest.mark.parametrize('kind', ['model', 'sloped'])
def test_undefined_direction_judges_head_seas_for_every_heading(kind):
    """With the direction undefined V is the head-sea speed: the heading does not change it."""
    sea = _mixed_sea(kind, (0.0, 0.0))
    tracks = np.linspace(-np.pi, np.pi, 9)
    mg = sea.made_good(np.array([[1.5], [2.5]]), 1.0, tracks)
    head = eq11_ms(C, 4.0 + 0.75 + 0.25, 0.0)
    np.testing.assert_allclose(mg.ground_speed[0], head, rtol=1e-13)
    np.testing.assert_allclose(mg.ground_speed[1], eq11_ms(C, 5.5, FROM_EAST - tracks),
                               rtol=1e-13)


@pytest.mark.parametrize('kind', ['model', 'sloped'])
def test_a_track_along_the_current_keeps_its_heading_beside_newtons_points(kind):
    """c⊥ = 0 exactly: α = φ and G = V(φ) + c∥, while other tracks of the call need Newton."""
    h_m, from_angle, drift = 20.0 * 0.3048, -0.4, 1.3
    sea = motion.Sea(_ship(kind), waves=fields.UniformWaves(h_m, from_angle + np.pi),
                     currents=fields.UniformCurrent(drift, 0.0))
    tracks = np.array([0.0, 0.5, 0.0, -1.0])          # cos 0 = 1, sin 0 = 0: c⊥ = 0 exactly
    mg = sea.made_good(np.zeros(4), np.zeros(4), tracks)
    assert mg.feasible.all()
    np.testing.assert_array_equal(mg.heading[[0, 2]], 0.0)
    np.testing.assert_allclose(mg.ground_speed[[0, 2]], eq11_ms(C, h_m, from_angle) + drift,
                               rtol=1e-13)
    c_perp = -drift * np.sin(tracks[[1, 3]])
    delta = [most_way_root(C, h_m, from_angle, tr, cp) for tr, cp in zip(tracks[[1, 3]], c_perp)]
    np.testing.assert_allclose(mg.heading[[1, 3]] - tracks[[1, 3]], delta, atol=1e-9)


@pytest.mark.parametrize('outside', ['infeasible', 'raise'])
def test_no_wave_data_at_some_points_of_one_call(outside):
    """Points whose height is NaN are infeasible; the others keep eq. 11's V for their sea."""
    x = np.array([0.0, 1.0, 2.0, 3.0])
    gx, gy = np.meshgrid(x, x)
    hs = 3.0 + 0.5 * gx + gy
    hs[3, 3] = np.nan                                 # no data near (3, 3)
    waves = fields.WaveField(x, x, hs, np.full((4, 4), 0.6), np.full((4, 4), 0.8),
                             interpolation='linear')
    sea = motion.Sea(ContinuousWaveModel(*C), waves=waves, outside=outside)
    px, py = np.array([0.5, 2.9, 1.0, 2.0]), np.array([0.5, 2.9, 2.0, 1.0])
    track = np.array([0.3, 0.3, -2.0, 1.5])
    mg = sea.made_good(px, py, track)
    np.testing.assert_array_equal(mg.feasible, [True, False, True, True])
    good = mg.feasible
    speed = eq11_ms(C, 3.0 + 0.5 * px[good] + py[good], np.arctan2(-0.8, -0.6) - track[good])
    np.testing.assert_allclose(mg.ground_speed[good], speed, rtol=1e-12)
    np.testing.assert_allclose(mg.water_speed[good], speed, rtol=1e-12)
    assert mg.ground_speed[1] == 0.0


def test_positions_times_and_tracks_broadcast_against_each_other():
    """A scalar x with y and t arrays, and tracks × times: each answer as asked alone."""
    sea = _mixed_sea('model', (0.3, 2.0))
    ys, ts = np.array([0.5, 1.0, 2.5]), np.array([0.0, 60.0, 120.0])
    mg = sea.made_good(0.5, ys, 0.7, t=ts)
    assert mg.ground_speed.shape == (3,)
    for k in range(3):
        alone = sea.made_good(0.5, ys[k], 0.7, t=ts[k])
        assert mg.ground_speed[k] == pytest.approx(float(alone.ground_speed), rel=1e-12)
    tracks = np.array([[0.1], [0.7], [-2.5]])
    grid = sea.made_good(2.5, 1.0, tracks, t=np.array([0.0, 30.0]))
    assert grid.ground_speed.shape == grid.heading.shape == (3, 2)
    for k in range(3):
        alone = sea.made_good(2.5, 1.0, float(tracks[k, 0]))
        np.testing.assert_allclose(grid.heading[k], float(alone.heading), atol=1e-12)
        np.testing.assert_allclose(grid.ground_speed[k], float(alone.ground_speed), rtol=1e-12)


# --- eq. 11 with no current, compiled (heading.still_water_speed) ------------------------

class _Sampled:
    """Waves given point by point: heights and travel-direction vectors of any length."""

    def __init__(self, hs, dir_x, dir_y):
        self.hs, self.dir_x, self.dir_y = (np.asarray(a, dtype=float) for a in (hs, dir_x, dir_y))

    def sample(self, x, y, t=0.0):
        return fields.WaveSample(self.hs + 0.0 * np.asarray(x), self.dir_x + 0.0 * np.asarray(x),
                                 self.dir_y + 0.0 * np.asarray(x), None)


def test_the_compiled_still_water_speed_normalises_each_direction_and_spares_undefined():
    # Direction vectors of lengths 0.5, 0 (undefined: head seas) and 2 in one call: the
    # compiled path takes cos(rel) from each unit vector, eq. 11 by hand gives V.
    model = ContinuousWaveModel.named('eq13')
    toward = np.array([0.4, 1.0, -2.0, 2.9])
    length = np.array([0.5, 0.0, 2.0, 1.0])
    hs = np.array([3.0, 2.0, 5.0, 1.0])
    sea = motion.Sea(model, waves=_Sampled(hs, length * np.cos(toward), length * np.sin(toward)))
    track = np.array([0.1, -0.7, 1.2, 3.0])
    out = sea.made_good(np.zeros(4), np.zeros(4), track)
    rel = np.where(length > 0.0, toward + np.pi - track, 0.0)
    want = np.array([eq11_ms((18.0, 0.30, 0.15), h, r) for h, r in zip(hs, rel)])
    np.testing.assert_allclose(out.ground_speed, want, rtol=1e-13)
    np.testing.assert_allclose(out.water_speed, want, rtol=1e-13)
    assert out.feasible.all() and np.array_equal(out.heading, track)


def test_the_compiled_path_refuses_a_negative_height_and_survives_a_nan_track():
    model = ContinuousWaveModel.named('eq13')
    with pytest.raises(ValueError, match=r'hs_m must be >= 0.*-1\.0'):
        motion.Sea(model, waves=_Sampled([1.0, -1.0], [1.0, 1.0], [0.0, 0.0])).made_good(
            np.zeros(2), np.zeros(2), 0.3)
    sea = motion.Sea(model, waves=_Sampled([2.0, 2.0, 2.0], [1.0, 0.0, -1.0], [0.0, 1.0, 0.0]))
    track = np.array([0.3, np.nan, -0.4])
    out = sea.made_good(np.zeros(3), np.zeros(3), track)
    assert out.feasible.tolist() == [True, False, True]
    assert out.ground_speed[1] == 0.0 and np.isnan(out.heading[1])
    alone = sea.made_good(np.zeros(3), np.zeros(3), np.array([0.3, 0.0, -0.4]))
    np.testing.assert_array_equal(out.ground_speed[[0, 2]], alone.ground_speed[[0, 2]])


class _Numpy(ContinuousWaveModel):
    """The same model; a subclass takes motion's numpy path, not the compiled one."""


@pytest.mark.parametrize('model_cls', [ContinuousWaveModel, _Numpy])
def test_a_point_with_no_wave_direction_data_is_not_navigable(model_cls):
    # A NaN direction with a finite height is missing data, not "no direction" (head
    # seas): infeasible there, on the compiled path and numpy's; the others keep eq. 11.
    model = model_cls(*C)
    hs = np.array([2.0, 3.0, 2.5, 1.0])
    dx = np.array([0.6, np.nan, -0.6, 0.0])
    dy = np.array([0.8, 0.8, 0.8, 0.0])                 # the last: no direction (0, 0)
    sea = motion.Sea(model, waves=_Sampled(hs, dx, dy))
    track = np.array([0.3, 0.3, -1.0, 2.0])
    mg = sea.made_good(np.zeros(4), np.zeros(4), track)
    assert mg.feasible.tolist() == [True, False, True, True]
    rel = np.array([np.arctan2(-0.8, -0.6) - 0.3, 0.0, np.arctan2(-0.8, 0.6) + 1.0, 0.0])
    ok = mg.feasible
    np.testing.assert_allclose(mg.ground_speed[ok], eq11_ms(C, hs[ok], rel[ok]), rtol=1e-12)
    assert mg.ground_speed[1] == 0.0

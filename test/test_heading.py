# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The compiled heading solve and still-water speed (sea/heading.py) against numpy and SPEC §3."""

import math

import numpy as np
import pytest

from ship_routing.sea import fields
from ship_routing.sea import heading
from ship_routing.sea.motion import Sea
from ship_routing.sea.speed_models import ContinuousWaveModel
from ship_routing.units import ft_to_m, kn_to_ms


class _NumpyNewton(ContinuousWaveModel):
    """The same model; a subclass takes motion's numpy Newton path, not the kernel."""


def _random_sea(model, seed=3, defined_everywhere=True):
    rng = np.random.default_rng(seed)
    x = np.arange(-100e3, 100e3 + 1.0, 10e3)
    hs = rng.uniform(0.5, 9.0, (x.size, x.size))
    dx, dy = rng.normal(size=(2, x.size, x.size))
    if not defined_everywhere:
        dx[5:8, 5:8] = dy[5:8, 5:8] = 0.0            # no wave direction there
    waves = fields.WaveField(x, x, hs, dx, dy)
    u, v = rng.uniform(-4.0, 4.0, (2, x.size, x.size))
    return Sea(model, waves=waves, currents=fields.CurrentField(x, x, u, v))


@pytest.mark.parametrize('defined_everywhere', [True, False])
def test_kernel_matches_numpys_newton(defined_everywhere):
    rng = np.random.default_rng(11)
    px, py = rng.uniform(-95e3, 95e3, (2, 5000))
    track = rng.uniform(-math.pi, math.pi, 5000)
    c = ContinuousWaveModel.named('eq13').__dict__
    fast = _random_sea(ContinuousWaveModel(c['c0_kn'], c['c1_kn_per_ft'], c['c2_kn_per_ft']),
                       defined_everywhere=defined_everywhere).made_good(px, py, track)
    slow = _random_sea(_NumpyNewton(c['c0_kn'], c['c1_kn_per_ft'], c['c2_kn_per_ft']),
                       defined_everywhere=defined_everywhere).made_good(px, py, track)
    np.testing.assert_array_equal(fast.feasible, slow.feasible)
    assert 0.6 < fast.feasible.mean() < 1.0           # some points too slow for the current
    f = fast.feasible
    np.testing.assert_allclose(fast.heading[f], slow.heading[f], atol=1e-12)
    np.testing.assert_allclose(fast.ground_speed[f], slow.ground_speed[f], rtol=1e-13)
    np.testing.assert_allclose(fast.water_speed[f], slow.water_speed[f], rtol=1e-13)


def test_kernel_holds_the_track_spec_3():
    # V(α)·sin(α − φ) = −c⊥ with V from eq. 13 at the heading found, to 1e-12 m/s.
    model = ContinuousWaveModel.named('eq13')
    sea = _random_sea(model, seed=5)
    rng = np.random.default_rng(2)
    px, py = rng.uniform(-95e3, 95e3, (2, 3000))
    track = rng.uniform(-math.pi, math.pi, 3000)
    out = sea.made_good(px, py, track)
    w = sea.waves.sample(px, py)
    cur = sea.currents.sample(px, py)
    c_perp = -cur.u * np.sin(track) + cur.v * np.cos(track)
    v = model.speed(w.hs, np.arctan2(-w.dir_y, -w.dir_x) - out.heading)
    f = out.feasible
    assert f.mean() > 0.6
    assert np.max(np.abs(v * np.sin(out.heading - track) + c_perp)[f]) < 1e-12
    c_par = cur.u * np.cos(track) + cur.v * np.sin(track)
    np.testing.assert_allclose(out.ground_speed[f], (v * np.cos(out.heading - track)
                                                     + c_par)[f], rtol=1e-13)


def test_points_the_kernel_cannot_settle_go_to_the_bisection(bisections):
    # 30 ft seas from the north and a 2.5 m/s current: where V(φ) <= |c⊥| Newton cannot
    # start (as numpy's Newton), the bisection solves those tracks.
    model = ContinuousWaveModel(18.0, 0.25, 0.25)
    waves = fields.UniformWaves(30.0 * 0.3048, -math.pi / 2)
    calls = bisections
    tracks = np.linspace(-math.pi, math.pi, 721)
    out = Sea(model, waves=waves, currents=fields.UniformCurrent(2.5, 1.0)).made_good(
        0.0, 0.0, tracks)
    slow = Sea(_NumpyNewton(18.0, 0.25, 0.25), waves=waves,
               currents=fields.UniformCurrent(2.5, 1.0)).made_good(0.0, 0.0, tracks)
    np.testing.assert_array_equal(out.feasible, slow.feasible)
    np.testing.assert_allclose(out.heading[out.feasible], slow.heading[out.feasible],
                               atol=1e-12)
    assert len(calls) == 2 and calls[0] == calls[1] > 100    # the same points both ways
    assert out.feasible.all()


def test_still_water_speed_is_eq11_of_the_relative_direction():
    """With no current V(φ) = eq. 11 at rel = from − φ; a NaN direction is head seas."""
    model = ContinuousWaveModel.named('eq13')
    rng = np.random.default_rng(9)
    hs = rng.uniform(0.0, 9.0, (1, 60))
    came_from = rng.uniform(-math.pi, math.pi, (1, 60))
    fx, fy = np.cos(came_from), np.sin(came_from)
    fx[0, ::7] = fy[0, ::7] = np.nan                                  # no direction there
    track = np.linspace(-math.pi, math.pi, 9)[:, None]
    got = heading.still_water_speed(model, hs, fx, fy, track)
    assert got.shape == (9, 60)
    rel = np.where(np.isnan(fx), 0.0, came_from - track)
    np.testing.assert_allclose(got, model.speed(hs, rel), rtol=1e-14, atol=0)
    # Eq. 13 at 10 ft by hand: head seas 18 − 0.45·10 kn, beam 18 − 0.30·10, following
    # 18 − 0.15·10 (the waves come from +x, yaw 0).
    h = ft_to_m(10.0)
    for yaw, kn in ((0.0, 13.5), (math.pi / 2, 15.0), (math.pi, 16.5)):
        assert heading.still_water_speed(model, h, 1.0, 0.0, yaw) == pytest.approx(
            kn_to_ms(kn), rel=1e-14)
    assert heading.still_water_speed(model, h, np.nan, np.nan, math.pi) == pytest.approx(
        kn_to_ms(13.5), rel=1e-14)                                  # undefined: head seas


def test_sea_refuses_a_negative_height_on_the_compiled_path():
    """Sea.made_good with eq. 11 and no current still refuses a negative hs (the model's error)."""
    class Negative:
        def sample(self, x, y, t=0.0):
            n = np.shape(x)
            return fields.WaveSample(np.full(n, -1.0), np.ones(n), np.zeros(n), None)
    with pytest.raises(ValueError, match=r'hs_m must be >= 0.*-1\.0'):
        Sea(ContinuousWaveModel.named('eq13'), waves=Negative()).made_good(0.0, 0.0, 0.3)

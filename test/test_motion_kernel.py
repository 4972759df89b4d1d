# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The compiled made_good and navigable of a forecast's sea give the numpy path's answers."""

import math

import numpy as np
import pytest
from ship_routing.sea import fields
from ship_routing.sea import motion
from ship_routing.sea import motion_kernel
from ship_routing.sea.hazards import HazardMask
from ship_routing.sea.motion import Sea
from ship_routing.sea.speed_models import ContinuousWaveModel, JamesSectors
from ship_routing.units import kn_to_ms

SHIP = ContinuousWaveModel.named('eq13')


def _forecast(strong_current=False):
    """Return waves (a hole without data), currents, land (two parts) and a chart scale."""
    x = np.linspace(0.0, 200e3, 41)
    y = np.linspace(-50e3, 50e3, 21)
    t = np.array([0.0, 3600.0, 7200.0, 14400.0])
    tt, yy, xx = np.meshgrid(t, y, x, indexing='ij')
    hs = 2.0 + 1.5 * np.sin(xx / 3e4 + tt / 5e3) * np.cos(yy / 2e4)
    hs[:, 8:11, 10:13] = np.nan                          # no sea-state data
    ang = 0.3 + xx / 5e4 - yy / 7e4 + tt / 9e3
    dir_x, dir_y = np.cos(ang), np.sin(ang)
    dir_x[:, 15, 30], dir_y[:, 15, 30] = -dir_x[:, 15, 31], -dir_y[:, 15, 31]   # cancelling
    waves = fields.WaveField(x, y, hs, dir_x, dir_y, tp=8.0 + np.nan_to_num(hs), t=t)
    cx = np.linspace(-10e3, 210e3, 23)
    cy = np.linspace(-60e3, 60e3, 13)
    ct = np.array([0.0, 7200.0, 21600.0])
    ctt, cyy, cxx = np.meshgrid(ct, cy, cx, indexing='ij')
    u = 0.8 * np.sin(cxx / 4e4 + ctt / 8e3)
    v = 1.2 * np.cos(cyy / 3e4 - cxx / 9e4)
    if strong_current:
        v[:, :, 12:14] = 12.0                            # faster than the ship: bisection
    currents = fields.CurrentField(cx, cy, u, v, t=ct)
    land_a = np.zeros((21, 41), dtype=bool)
    land_a[2:4, 5:9] = True
    lx = np.concatenate((np.linspace(0.0, 100e3, 11), np.linspace(110e3, 200e3, 4)))
    land_b = np.zeros((5, lx.size), dtype=bool)
    land_b[3, 12] = True
    land = HazardMask([fields.LandMask(x, y, land_a),
                       fields.LandMask(lx, np.linspace(-50e3, 50e3, 5), land_b)])
    sx = np.concatenate((np.linspace(-20e3, 100e3, 7), np.linspace(130e3, 220e3, 5)))
    sy = np.linspace(-70e3, 70e3, 8)
    scale = fields.ScalarField(sx, sy, 1.0 + 0.01 * np.sin(sx[None, :] / 5e4 + sy[:, None] / 4e4),
                               'chart_scale')
    return waves, currents, land, scale


def _points(n=3000, seed=7):
    """Return random (x, y, track, t), some outside the fields and forecast, some not finite."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-15e3, 215e3, n)
    y = rng.uniform(-60e3, 60e3, n)
    track = rng.uniform(-math.pi, math.pi, n)
    t = rng.uniform(-2000.0, 30000.0, n)
    x[::97] = np.nan
    t[5::101] = np.inf
    track[7::89] = np.nan
    x[:40] = np.linspace(0.0, 200e3, 40)                 # on the nodes and the edges
    y[:40] = 0.0
    return x, y, track, t


def _numpy_path(monkeypatch, call):
    with monkeypatch.context() as m:
        m.setattr(motion_kernel, 'packed', lambda sea: None)
        return call()


def _same(a, b):
    for name in ('ground_speed', 'heading', 'water_speed', 'feasible', 'chart_scale'):
        got, want = getattr(a, name), getattr(b, name)
        if want is None:
            assert got is None, name
            continue
        assert got.shape == want.shape and got.dtype == want.dtype, name
        if want.dtype == bool:
            assert np.array_equal(got, want), name
            continue
        # The same operations in the same order: bit for bit where numpy's sin, cos and
        # arctan2 are libm's (as here); within round-off where numpy has its own SIMD ones
        # (AVX-512 builds), so the test holds on any x86-64.
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12, equal_nan=True,
                                   err_msg=name)


@pytest.mark.parametrize('with_currents', [True, False])
def test_the_kernel_gives_the_numpy_answers(monkeypatch, with_currents):
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents if with_currents else None, land=land,
              min_speed_ms=1.0, chart_scale=scale)
    x, y, track, t = _points()
    assert motion_kernel.made_good(sea, x, y, track, t, (30, 1e-12, 1e-13)) is not None
    fast = sea.made_good(x, y, track, t)
    _same(fast, _numpy_path(monkeypatch, lambda: sea.made_good(x, y, track, t)))
    ok = fast.feasible
    assert 0.3 < ok.mean() < 0.95                      # both kinds of point were asked
    # Legs (K, 3) with one course each, as the optimiser asks.
    xx, yy, tt = (a[:2400].reshape(800, 3) for a in (x, y, t))
    yaw = track[:2400:3, None]
    _same(sea.made_good(xx, yy, yaw, tt),
          _numpy_path(monkeypatch, lambda: sea.made_good(xx, yy, yaw, tt)))


def test_a_point_that_needs_the_bisection_sends_the_call_to_numpy(monkeypatch):
    waves, currents, land, scale = _forecast(strong_current=True)
    sea = Sea(SHIP, waves=waves, currents=currents, land=land, chart_scale=scale)
    x, y, track, t = _points(seed=11)
    assert motion_kernel.made_good(sea, x, y, track, t, (30, 1e-12, 1e-13)) is None
    _same(sea.made_good(x, y, track, t),
          _numpy_path(monkeypatch, lambda: sea.made_good(x, y, track, t)))


def test_navigable_is_the_numpy_mask(monkeypatch):
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents, land=land, chart_scale=scale)
    x, y, _, t = _points(seed=5)
    fast = sea.navigable(x, y, t)
    assert motion_kernel.navigable(sea, x, y, t) is not None
    want = _numpy_path(monkeypatch, lambda: sea.navigable(x, y, t))
    assert fast.dtype == bool and np.array_equal(fast, want)
    assert 0.3 < fast.mean() < 0.95


def test_cross_current_in_calm_water_closed_form():
    """Zermelo: V sin(α − φ) = −c⊥, G = √(V² − c⊥²) + c∥ (SPEC §3), V the calm speed."""
    x, y = np.linspace(0.0, 1e5, 6), np.linspace(0.0, 1e5, 6)
    zero = np.zeros((6, 6))
    waves = fields.WaveField(x, y, zero, zero + 1.0, zero)
    currents = fields.CurrentField(x, y, zero + 0.6, zero + 2.0)
    sea = Sea(SHIP, waves=waves, currents=currents)
    assert motion_kernel.packed(sea) is not None
    phi = np.array([0.0, 0.5, -1.2, 2.8])
    got = sea.made_good(np.full(4, 5e4), np.full(4, 5e4), phi, 0.0)
    speed = kn_to_ms(18.0)
    c_par = 0.6 * np.cos(phi) + 2.0 * np.sin(phi)
    c_perp = -0.6 * np.sin(phi) + 2.0 * np.cos(phi)
    assert got.feasible.all()
    np.testing.assert_allclose(got.heading, phi + np.arcsin(-c_perp / speed), rtol=0,
                               atol=1e-12)
    np.testing.assert_allclose(got.ground_speed, np.sqrt(speed ** 2 - c_perp ** 2) + c_par,
                               rtol=1e-13)
    np.testing.assert_allclose(got.water_speed, speed, rtol=1e-14)


def test_other_seas_are_left_to_the_numpy_path():
    waves, currents, land, scale = _forecast()
    assert motion_kernel.packed(Sea(JamesSectors(), waves=waves)) is None
    assert motion_kernel.packed(Sea(SHIP, waves=waves, outside='raise')) is None
    assert motion_kernel.packed(Sea(SHIP, waves=waves, fixed_heading=0.0)) is None
    linear = fields.WaveField(waves.x, waves.y, waves.hs, waves.dir_x, waves.dir_y, t=waves.t,
                              interpolation='linear')
    assert motion_kernel.packed(Sea(SHIP, waves=linear)) is None
    assert motion_kernel.packed(Sea(SHIP, waves=waves, land=land, currents=currents,
                                    chart_scale=scale)) is not None


def test_a_field_replaced_on_the_sea_is_packed_again(monkeypatch):
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents)
    x, y, track, t = _points(seed=3)
    sea.made_good(x, y, track, t)
    calm = fields.WaveField(waves.x, waves.y, np.zeros(waves.shape[1:]),
                            np.ones(waves.shape[1:]), np.zeros(waves.shape[1:]))
    sea.waves = calm
    _same(sea.made_good(x, y, track, t),
          _numpy_path(monkeypatch, lambda: sea.made_good(x, y, track, t)))


def test_motion_tolerances_are_the_kernels():
    assert motion._DEFINED_SQUARED == motion_kernel.DEFINED_SQUARED

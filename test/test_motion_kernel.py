# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The compiled made_good and navigable of a forecast's sea give the numpy path's answers."""

import math

import numpy as np
import pytest
from ship_routing.sea import adverse_weather as aw
from ship_routing.sea import fields
from ship_routing.sea import imo_avoidance as imo
from ship_routing.sea import motion
from ship_routing.sea import motion_kernel
from ship_routing.sea.hazards import HazardMask
from ship_routing.sea.motion import Sea
from ship_routing.sea.speed_models import ConstantSpeed, ContinuousWaveModel, JamesSectors
from ship_routing.units import kn_to_ms, ms_to_kn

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


def _avoiding(model, avoid=aw.PHENOMENA):
    # T_R = 10 s: the forecast's T_W = 8 + Hs (8.5–11.5 s) rolls it synchronously in beam seas.
    ship = aw.ShipParticulars(length_m=100.0, roll_period_s=10.0)
    return imo.Avoidance(model, ship, avoid)


@pytest.mark.parametrize('model', [ContinuousWaveModel(24.0, 0.30, 0.15), ConstantSpeed(22.0)],
                         ids=['hamilton', 'constant'])
@pytest.mark.parametrize('period', [True, False], ids=['period', 'no period'])
def test_the_kernel_gives_the_avoidance_wrappers_answers(monkeypatch, model, period):
    """Every rule of the circular on random points and headings: the numpy path's numbers."""
    waves, _, land, scale = _forecast()
    if not period:
        waves = fields.WaveField(waves.x, waves.y, waves.hs, waves.dir_x, waves.dir_y,
                                 t=waves.t)
    sea = Sea(_avoiding(model), waves=waves, land=land, min_speed_ms=1.0, chart_scale=scale)
    x, y, track, t = _points()
    assert motion_kernel.made_good(sea, x, y, track, t, (30, 1e-12, 1e-13)) is not None
    fast = sea.made_good(x, y, track, t)
    _same(fast, _numpy_path(monkeypatch, lambda: sea.made_good(x, y, track, t)))
    # The cap was in play: points slowed below the model's own speed, some to a stop.
    bare = Sea(model, waves=waves, land=land, min_speed_ms=1.0, chart_scale=scale)
    free = _numpy_path(monkeypatch, lambda: bare.made_good(x, y, track, t)).water_speed
    slowed = fast.water_speed < free - 1e-6
    assert slowed.sum() > 100
    assert (fast.water_speed[slowed] == 0.0).any() == period      # (synchronous in beam seas)
    xx, yy, tt = (a[:2400].reshape(800, 3) for a in (x, y, t))
    yaw = track[:2400:3, None]
    _same(sea.made_good(xx, yy, yaw, tt),
          _numpy_path(monkeypatch, lambda: sea.made_good(xx, yy, yaw, tt)))


def test_avoidance_in_a_current_is_left_to_the_numpy_path(monkeypatch):
    """The heading in a current under the cap is numpy's: no kernel answer; navigable is."""
    waves, currents, land, scale = _forecast()
    sea = Sea(_avoiding(SHIP), waves=waves, currents=currents, land=land, chart_scale=scale)
    x, y, track, t = _points(n=300)
    assert motion_kernel.made_good(sea, x, y, track, t, (30, 1e-12, 1e-13)) is None
    assert motion_kernel.navigable(sea, x, y, t) is not None
    assert np.array_equal(sea.navigable(x, y, t),
                          _numpy_path(monkeypatch, lambda: sea.navigable(x, y, t)))


def test_the_kernels_cap_is_the_circulars_worked_values():
    """
    Figure 2 (§4.2.1) and the synchronous band (§4.2.3.1) through the kernel.

    L = 100 m, 25 kn, waves toward +x: 18 kn dead astern (track 0), 18/cos 30°
    at 30° off the stern, 25 kn in beam and head seas.  L = 150 m, T_R = 20 s,
    T_W = 10 s, 15 kn dead astern: T_E = 300/(30 − V) reaches 0.9·T_R at
    13.33 kn.
    """
    x = np.linspace(0.0, 200e3, 41)
    y = np.linspace(-50e3, 50e3, 21)
    ones = np.ones((y.size, x.size))
    waves = fields.WaveField(x, y, 4.0 * ones, ones, 0.0 * ones, tp=10.0 * ones)
    surf = imo.Avoidance(ConstantSpeed(25.0), aw.ShipParticulars(100.0), ['surf_riding'])
    sea = Sea(surf, waves=waves)
    track = np.radians([0.0, 30.0, -30.0, 90.0, 180.0])
    pts = np.full(5, 100e3), np.zeros(5), track, np.zeros(5)
    assert motion_kernel.made_good(sea, *pts, (30, 1e-12, 1e-13)) is not None
    got = ms_to_kn(sea.made_good(*pts).water_speed)
    np.testing.assert_allclose(got, [18.0, 18.0 / math.cos(math.radians(30.0)),
                                     18.0 / math.cos(math.radians(30.0)), 25.0, 25.0],
                               rtol=1e-8)
    sync = imo.Avoidance(ConstantSpeed(15.0), aw.ShipParticulars(150.0, 20.0),
                         ['synchronous_rolling'])
    mg = Sea(sync, waves=fields.WaveField(x, y, 2.0 * ones, ones, 0.0 * ones,
                                          tp=10.0 * ones)).made_good(*pts)
    np.testing.assert_allclose(ms_to_kn(mg.water_speed[0]), 40.0 / 3.0, rtol=1e-8)
    assert mg.feasible.all()


def test_the_compiled_chart_scale_of_the_numpy_path_is_the_fields_own(monkeypatch):
    """
    Waves without a grid take the numpy path: its chart scale, compiled, is bit for bit numpy's.

    Inside the scale's box the bilinear sample, outside 1 and not feasible.
    """
    _, _, land, scale = _forecast()
    sea = Sea(SHIP, waves=fields.UniformWaves(2.5, 0.4, 9.0), land=land, chart_scale=scale)
    x, y, track, t = _points()
    x, y = 1.3 * x - 30e3, 1.3 * y                      # a fifth outside the scale's box
    assert motion_kernel.packed(sea) is None and motion_kernel.chart_scale(
        sea, np.zeros(3), np.zeros(3)) is not None
    fast = sea.made_good(x, y, track, t)
    with monkeypatch.context() as m:
        m.setattr(motion_kernel, 'chart_scale', lambda sea, x, y: None)
        slow = sea.made_good(x, y, track, t)
    for name in ('ground_speed', 'heading', 'water_speed', 'feasible', 'chart_scale'):
        assert np.array_equal(getattr(fast, name), getattr(slow, name), equal_nan=True), name
    finite = np.isfinite(x + t)                         # (others are asked at (0, 0))
    inside = scale.contains(np.nan_to_num(x), y)
    assert 0.1 < 1.0 - inside.mean() < 0.4
    np.testing.assert_array_equal(fast.chart_scale[~inside], 1.0)
    assert not fast.feasible[~inside].any()
    np.testing.assert_array_equal(fast.chart_scale[inside & finite],
                                  scale.sample(x[inside & finite], y[inside & finite]))
    # 'raise' keeps the field's own error outside its box: the compiled sample is not used.
    assert motion_kernel.chart_scale(Sea(SHIP, chart_scale=scale, outside='raise'),
                                     np.zeros(3), np.zeros(3)) is None


@pytest.mark.parametrize('with_currents', [True, False])
def test_point_prices_are_made_good_then_psi_bit_for_bit(with_currents):
    """Sea.point_prices: ψ = 1/(k·G) and the mask of made_good + psi_from, rows at a time."""
    from ship_routing.solve import track as trk
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents if with_currents else None, land=land,
              min_speed_ms=1.0, chart_scale=scale)
    x, y, track, t = _points()
    xx, yy, tt = (a[:2400].reshape(800, 3) for a in (x, y, t))
    yaw = np.nan_to_num(track[:2400:3, None])
    prices = sea.point_prices(xx, yy, yaw)
    for rows in (None, np.arange(0, 800, 7), np.array([5])):
        want_psi, want_ok = trk.psi_from(
            sea.made_good(*(a if rows is None else a[rows] for a in (xx, yy, yaw, tt))),
            xx.shape if rows is None else (rows.size, 3))
        got_psi, got_ok = prices(rows, tt if rows is None else tt[rows])
        assert np.array_equal(got_ok, want_ok)
        assert np.array_equal(got_psi, want_psi)          # bit for bit (inf where not ok)
    ok = prices(None, tt)[1]
    assert 0.3 < ok.mean() < 0.95                         # both kinds of point were asked


def test_point_prices_leave_other_seas_and_the_bisection_to_made_good():
    waves, currents, land, scale = _forecast(strong_current=True)
    sea = Sea(SHIP, waves=waves, currents=currents, land=land, chart_scale=scale)
    x, y, track, t = _points(seed=11)
    xx, yy, tt = (a[:2400].reshape(800, 3) for a in (x, y, t))
    yaw = np.nan_to_num(track[:2400:3, None])
    assert sea.point_prices(xx, yy, yaw)(None, tt) is None          # a point bisects

    class Slower(Sea):
        def made_good(self, x, y, track, t=0.0):
            return super().made_good(x, y, track, t)
    assert Slower(SHIP, waves=waves).point_prices(xx, yy, yaw) is None
    assert Sea(ConstantSpeed(10.0), waves=waves).point_prices(xx, yy, yaw) is None


def test_point_prices_of_a_cancellable_sea_ask_cancel_first():
    from ship_routing.solve import pipeline, planner
    waves, currents, land, scale = _forecast()
    stop = {'now': False}
    sea = pipeline.CancellableSea(SHIP, waves=waves, currents=currents,
                                  cancel=lambda: stop['now'])
    xx = np.full((2, 3), 150e3)
    prices = sea.point_prices(xx, np.full((2, 3), 20e3), 0.0)
    assert prices(None, np.zeros((2, 3)))[1].all()
    stop['now'] = True
    with pytest.raises(planner.PlanCancelled):
        prices(None, np.zeros((2, 3)))


def _uncached_prices(sea, xx, yy, yaw, rows, tt):
    """Return made_good + psi_from of the rows ``rows`` (all: None) at ``tt``: the old answer."""
    from ship_routing.solve import track as trk
    pick = (lambda a: a) if rows is None else (lambda a: a[rows])
    return trk.psi_from(sea.made_good(pick(xx), pick(yy), pick(yaw), tt),
                        pick(xx).shape)


@pytest.mark.parametrize('with_currents', [True, False])
def test_point_prices_asked_again_at_other_times_keep_the_answers(with_currents):
    """The cached spline sums: pass after pass, places repeated, slabs crossed, same bits."""
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents if with_currents else None, land=land,
              min_speed_ms=1.0, chart_scale=scale)
    x, y, track, t = _points(seed=3)
    xx, yy = (a[:1200].reshape(400, 3) for a in (x, y))
    xx[200:], yy[200:] = xx[:200], yy[:200]            # every place asked twice a call
    yaw = np.nan_to_num(track[:1200:3, None])
    yaw[300:] = yaw[100:200] + 0.5                      # some along another track there
    prices = sea.point_prices(xx, yy, yaw)
    base = np.nan_to_num(t[:1200].reshape(400, 3), posinf=5e3)
    base[7, 1] = np.inf                                 # a non-finite time stays one
    # Times settling as a fixed point does (tiny moves), then jumps across the slabs
    # (0, 1, 2, 4 h) and back, outside the forecast, and rows at a time.
    for shift, rows in ((0.0, None), (1e-9, None), (3e-7, np.arange(0, 400, 3)),
                        (1800.0, None), (3600.0, None), (-3600.0, np.array([7, 250])),
                        (0.0, None), (9000.0, None), (-50000.0, None), (1e-3, None)):
        tt = base + shift if rows is None else base[rows] + shift
        want_psi, want_ok = _uncached_prices(sea, xx, yy, yaw, rows, tt)
        got_psi, got_ok = prices(rows, tt)
        assert np.array_equal(got_ok, want_ok)
        assert np.array_equal(got_psi, want_psi)
    ok = prices(None, base)[1]
    assert 0.3 < ok.mean() < 0.95
    assert prices._cache.wave_k.size - 1 == 600         # the repeated places share a slot


def test_spline_cache_slots_tell_places_apart_bit_for_bit():
    """One slot per distinct (x, y) bit pattern: -0.0 and 0.0, NaN and a repeated place."""
    x = np.array([0.0, -0.0, 1.0, 0.0, np.nan, np.nan, 1.0, 5e-324])
    y = np.array([2.0, 2.0, 2.0, 2.0, 3.0, 3.0, 2.0, 2.0])
    slot, count = motion_kernel._slots(x, y)
    assert count == 5
    assert slot[0] == slot[3] and slot[2] == slot[6] and slot[4] == slot[5]
    assert len({slot[0], slot[1], slot[2], slot[4], slot[7]}) == 5


def test_segments_on_land_in_one_pass_are_every_parts_answer():
    """Sea.segments_on_land: the union of the parts' exact segments_hit (uneven axes too)."""
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents, land=land, chart_scale=scale)
    rng = np.random.default_rng(5)
    ax = rng.uniform(-20e3, 220e3, 4000)
    ay = rng.uniform(-60e3, 60e3, 4000)
    bx = ax + rng.normal(0.0, 30e3, 4000)
    by = ay + rng.normal(0.0, 30e3, 4000)
    bx[:50], by[:50] = ax[:50], ay[:50]                  # points
    by[50:100] = ay[50:100]                              # along a row of cells
    ax[100:110] = land.masks[1].x[10]                    # on a cell centre's line
    bx[100:110] = ax[100:110]
    got = sea.segments_on_land(ax, ay, bx, by)
    want = land.segments_hit(ax, ay, bx, by)
    assert np.array_equal(got, want)
    assert 0.05 < want.mean() < 0.95
    # Cutting a land cell's corner counts (part a's cells 2-3 x 5-8: x 25-40 km, y -40..-35 km).
    corner = sea.segments_on_land(np.array([22e3]), np.array([-37e3]), np.array([28e3]),
                                  np.array([-31e3]))
    assert corner.tolist() == [True]
    assert sea.segments_on_land(np.array([np.nan]), np.zeros(1), np.zeros(1),
                                np.zeros(1)) is None
    assert Sea(SHIP, waves=waves).segments_on_land(ax, ay, bx, by) is None


def test_segments_on_land_in_one_pass_are_the_planners_check():
    """legs.segments_on_land asks the compiled pass where the sea has one, as before else."""
    from ship_routing.solve import legs
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents, land=land, chart_scale=scale)
    ax, ay = np.array([0.0, 22e3, 150e3]), np.array([0.0, -37e3, -20e3])
    bx, by = np.array([10e3, 28e3, 160e3]), np.array([0.0, -31e3, -20e3])
    assert legs.segments_on_land(sea, ax, ay, bx, by).tolist() == \
        land.segments_hit(ax, ay, bx, by).tolist() == [False, True, False]


@pytest.mark.parametrize('with_currents', [True, False])
def test_several_courses_per_position_are_each_courses_own_answer(monkeypatch, with_currents):
    """The graph's (directions, nodes): fields once per position, the point kernel's numbers."""
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents if with_currents else None, land=land,
              min_speed_ms=1.0, chart_scale=scale)
    x, y, _, t = _points(n=1200, seed=9)
    yaw = np.linspace(-math.pi, math.pi, 16, endpoint=False)[:, None]
    limits = (30, 1e-12, 1e-13)
    assert motion_kernel.made_good(sea, x[None], y[None], yaw, t[None], limits) is not None
    fanned = sea.made_good(x[None], y[None], yaw, t[None])
    each = sea.made_good(*np.broadcast_arrays(x[None], y[None], yaw, t[None]))
    for name in ('ground_speed', 'heading', 'water_speed', 'feasible', 'chart_scale'):
        np.testing.assert_array_equal(getattr(fanned, name), getattr(each, name), err_msg=name)
    _same(fanned, _numpy_path(monkeypatch,
                              lambda: sea.made_good(x[None], y[None], yaw, t[None])))
    assert 0.3 < fanned.feasible.mean() < 0.95
    # One time for all, positions (1, N) against courses (16, 1): the same.
    one = sea.made_good(x, y, yaw, 3600.0)
    np.testing.assert_array_equal(
        one.ground_speed, sea.made_good(*np.broadcast_arrays(x, y, yaw), 3600.0).ground_speed)


@pytest.mark.parametrize('with_currents', [True, False])
def test_the_waves_angle_once_per_position_is_each_points_own(with_currents):
    """The fanned kernel's angle per position: the per-point steer's heading and ψ, bit for bit."""
    from ship_routing.solve import track as trk
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents if with_currents else None, land=land,
              min_speed_ms=1.0, chart_scale=scale)
    x, y, _, t = _points(n=1200, seed=11)
    yaw = np.linspace(-math.pi, math.pi, 16, endpoint=False)[:, None]
    fanned = sea.made_good(x[None], y[None], yaw, t[None])
    xx, yy, tt = np.broadcast_arrays(x[None], y[None], t[None] + 0.0 * yaw)
    # Point prices take atan2 at every point (_steer): the numbers of the former path.
    psi, ok = sea.point_prices(xx, yy, yaw)(None, tt)
    want_psi, want_ok = trk.psi_from(fanned, xx.shape)
    assert np.array_equal(ok, want_ok)
    assert np.array_equal(psi, want_psi)
    assert 0.3 < ok.mean() < 0.95
    # The heading itself, point by point through _steer with its own atan2.
    hs, dx, dy = 2.5, -0.6, 0.8
    for trk_rad in yaw[:, 0]:
        c, s_ = math.cos(trk_rad), math.sin(trk_rad)
        one = motion_kernel._steer(True, hs, dx, dy, trk_rad, c, s_, 0.4, -0.7, True,
                                   SHIP.c0_kn, SHIP.c1_kn_per_ft, SHIP.c2_kn_per_ft, 1.0, 30,
                                   1e-12, 1e-13)
        two = motion_kernel._steer_from(True, hs, dx, dy, math.atan2(-dy, -dx), trk_rad, c,
                                        s_, 0.4, -0.7, True, SHIP.c0_kn, SHIP.c1_kn_per_ft,
                                        SHIP.c2_kn_per_ft, 1.0, 30, 1e-12, 1e-13)
        assert one == two and one[0] and one[3] != trk_rad     # a heading off the track


def test_positions_varying_before_a_course_dimension_are_left_to_numpy():
    waves, currents, land, scale = _forecast()
    sea = Sea(SHIP, waves=waves, currents=currents, land=land, chart_scale=scale)
    x, y, track, t = (a[40:70] for a in _points())
    limits = (30, 1e-12, 1e-13)
    # Positions (30, 1) with courses (1, 4): a position's points are not a trailing block.
    assert motion_kernel.made_good(sea, x[:, None], y[:, None], track[None, :4], 0.0,
                                   limits) is None
    assert motion_kernel._places((30, 1), (30, 4)) is None
    assert motion_kernel._places((1, 30), (16, 30)) == (30,)
    assert motion_kernel._places((30,), (2, 3, 30)) == (30,)
    assert motion_kernel._places((5, 30), (5, 30)) == (5, 30)


def test_navigable_on_a_raster_is_the_mask_of_its_points():
    waves, currents, land, scale = _forecast()
    for sea in (Sea(SHIP, waves=waves, currents=currents, land=land, chart_scale=scale),
                Sea(SHIP, waves=waves, land=None)):
        xs = np.concatenate((np.linspace(-12e3, 212e3, 181), [np.nan, 100e3]))
        ys = np.linspace(-58e3, 58e3, 97)
        for t in (0.0, 5000.0, 1e9, np.nan):
            grid = sea.navigable_grid(xs, ys, t)
            gx, gy = np.meshgrid(xs, ys)
            want = sea.navigable(gx, gy, t)
            assert grid.dtype == bool and grid.shape == (ys.size, xs.size)
            np.testing.assert_array_equal(grid, want)
        assert 0.2 < sea.navigable_grid(xs, ys, 0.0).mean() < 0.95

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The dense check of legs in one compiled pass gives the numpy path's verdicts (issue 17)."""

import math

import numpy as np
import pytest
from ship_routing.sea import fields
from ship_routing.sea import legs_kernel
from ship_routing.sea import motion_kernel
from ship_routing.sea.motion import Sea
from ship_routing.sea.speed_models import ContinuousWaveModel
from ship_routing.solve import legs
from ship_routing.solve import pipeline
from ship_routing.solve import planner
from test_motion_kernel import _forecast, SHIP


def _numpy(monkeypatch, call):
    """Return ``call()`` with the sea's compiled dense check declined (the numpy path)."""
    with monkeypatch.context() as m:
        m.setattr(Sea, 'segments_sailable', lambda self, *args, **kwargs: None)
        return call()


def _legs(n=1500, seed=3):
    """Return random legs (ax, ay, bx, by, t) over the forecast, some leaving its boxes."""
    rng = np.random.default_rng(seed)
    ax = rng.uniform(-5e3, 205e3, n)
    ay = rng.uniform(-55e3, 55e3, n)
    length = rng.uniform(0.0, 40e3, n)
    course = rng.uniform(-math.pi, math.pi, n)
    bx, by = ax + length * np.cos(course), ay + length * np.sin(course)
    t = rng.uniform(-2000.0, 30000.0, n)
    t[::53] = np.nan
    return ax, ay, bx, by, t


def _sea(currents=True, strong=False, min_speed_ms=1.0):
    waves, current, land, scale = _forecast(strong_current=strong)
    return Sea(SHIP, waves=waves, currents=current if currents else None, land=land,
               min_speed_ms=min_speed_ms, chart_scale=scale)


@pytest.mark.parametrize('currents', [True, False])
@pytest.mark.parametrize('floor_kn', [2.0, 15.0])
def test_the_compiled_dense_check_gives_the_numpy_verdicts(monkeypatch, currents, floor_kn):
    # At 2 kn the bound vouches for most legs (their samples ask navigable only); at 15 kn
    # for few, and eq. 13 falls below the floor in the higher seas, by heading.
    sea = _sea(currents, min_speed_ms=floor_kn * 1852.0 / 3600.0)
    ax, ay, bx, by, t = _legs()
    counts = legs.sample_count(np.hypot(bx - ax, by - ay), legs.default_step(sea))
    yaw = np.arctan2(by - ay, bx - ax)
    assert sea.segments_sailable(ax, ay, bx, by, t, counts, yaw) is not None
    for step in (None, 800.0):
        fast = legs.segments_sailable(sea, ax, ay, bx, by, t, step)
        want = _numpy(monkeypatch, lambda: legs.segments_sailable(sea, ax, ay, bx, by, t, step))
        assert fast.dtype == bool and fast.shape == (ax.size,)
        np.testing.assert_array_equal(fast, want)
        assert 0.2 < fast.mean() < 0.9                  # both verdicts were asked
        nav = legs.segments_navigable(sea, ax, ay, bx, by, t, step)
        np.testing.assert_array_equal(
            nav, _numpy(monkeypatch, lambda: legs.segments_navigable(sea, ax, ay, bx, by, t,
                                                                     step)))
        assert np.all(nav[fast]) and np.all(fast[nav]) == (floor_kn < 10.0)
    # Along a given track (Case 1's chord), one scalar time.
    track = np.full(ax.size, 0.3)
    np.testing.assert_array_equal(
        legs.segments_sailable(sea, ax, ay, bx, by, 900.0, track=track),
        _numpy(monkeypatch, lambda: legs.segments_sailable(sea, ax, ay, bx, by, 900.0,
                                                           track=track)))


def test_a_leg_whose_heading_needs_the_bisection_is_judged_by_the_numpy_path(monkeypatch):
    sea = _sea(strong=True)
    ax, ay, bx, by, t = _legs(seed=8)
    counts = legs.sample_count(np.hypot(bx - ax, by - ay), legs.default_step(sea))
    assert sea.segments_sailable(ax, ay, bx, by, t, counts, np.arctan2(by - ay, bx - ax)) \
        is None
    np.testing.assert_array_equal(
        legs.segments_sailable(sea, ax, ay, bx, by, t),
        _numpy(monkeypatch, lambda: legs.segments_sailable(sea, ax, ay, bx, by, t)))


def _island_sea():
    """Return a 2 m sea over 100 x 40 km with one land cell: x 49.5-50.5 km, y -0.5-0.5 km."""
    x = np.arange(0.0, 100e3 + 1.0, 5e3)
    y = np.arange(-20e3, 20e3 + 1.0, 5e3)
    hs = np.full((y.size, x.size), 2.0)
    waves = fields.WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs))
    lx = np.arange(0.0, 100e3 + 1.0, 1e3)
    ly = np.arange(-20e3, 20e3 + 1.0, 1e3)
    land = np.zeros((ly.size, lx.size), dtype=bool)
    land[20, 50] = True                                  # the cell at (50 km, 0)
    return Sea(SHIP, waves=waves, land=fields.LandMask(lx, ly, land))


def test_a_leg_across_the_island_is_refused_and_one_along_its_coast_accepted():
    sea = _island_sea()
    assert motion_kernel.packed(sea) is not None
    # Across the island; along its northern coast (y = 0.6 km: the next cell's water);
    # a leg whose samples 4 km apart miss the cell but whose line clips its corner.
    ax, ay = [10e3, 10e3, 40e3], [0.0, 600.0, -3e3]
    bx, by = [90e3, 90e3, 60e3], [0.0, 600.0, 3e3]
    assert legs.segments_sailable(sea, ax, ay, bx, by).tolist() == [False, True, False]
    assert legs.segments_navigable(sea, ax, ay, bx, by).tolist() == [False, True, False]
    assert legs.segments_sailable(sea, ax, ay, bx, by, step_m=4e3).tolist() == \
        [False, True, False]
    # On the cell itself, and a leg that ends there.
    assert legs.segments_sailable(sea, [50e3, 30e3], [0.0, 0.0], [50e3, 50e3],
                                  [0.0, 0.0]).tolist() == [False, False]


def test_a_storm_the_ship_cannot_make_way_in_is_navigable_but_not_sailable():
    """Eq. 13 at 18 kn in 11 m head seas: V = 18 − (0.3 + 0.15)·36.1 ft = 1.8 kn < 3 kn."""
    x = np.arange(0.0, 100e3 + 1.0, 5e3)
    y = np.arange(-20e3, 20e3 + 1.0, 5e3)
    hs = np.where(x[None, :] > 60e3, 11.0, 2.0) * np.ones((y.size, 1))
    waves = fields.WaveField(x, y, hs, -np.ones_like(hs), np.zeros_like(hs))   # from the east
    sea = Sea(SHIP, waves=waves, min_speed_ms=3.0 * 1852.0 / 3600.0)
    ax, ay, bx, by = [5e3, 5e3], [0.0, 0.0], [95e3, 40e3], [0.0, 0.0]
    assert legs.segments_navigable(sea, ax, ay, bx, by).tolist() == [True, True]
    assert legs.segments_sailable(sea, ax, ay, bx, by).tolist() == [False, True]
    pack = motion_kernel.packed(sea)
    held = [legs_kernel._surely_held(x0, x1, 0.0, 0.0, 0.0, pack.waves, False, pack.currents,
                                     18.0, 0.3, 0.15, sea.min_speed_ms)
            for x0, x1 in ((5e3, 40e3), (5e3, 95e3))]
    assert held == [True, False]                  # the bound does not vouch for the storm


def test_where_the_bound_vouches_for_a_box_every_point_in_it_is_feasible():
    """_surely_held True ⇒ made_good feasible at every navigable point of the box (any course)."""
    sea = _sea(min_speed_ms=3.0)
    pack = motion_kernel.packed(sea)
    rng = np.random.default_rng(5)
    vouched = 0
    for _ in range(300):
        x0, y0 = rng.uniform(0.0, 190e3), rng.uniform(-50e3, 40e3)
        x1, y1 = x0 + rng.uniform(0.0, 10e3), y0 + rng.uniform(0.0, 10e3)
        t = rng.uniform(0.0, 14400.0)
        if not legs_kernel._surely_held(x0, x1, y0, y1, t, pack.waves, True, pack.currents,
                                        SHIP.c0_kn, SHIP.c1_kn_per_ft, SHIP.c2_kn_per_ft,
                                        sea.min_speed_ms):
            continue
        vouched += 1
        px, py = rng.uniform(x0, x1, 40), rng.uniform(y0, y1, 40)
        course = rng.uniform(-math.pi, math.pi, 40)
        nav = sea.navigable(px, py, t)
        assert np.all(sea.made_good(px, py, course, t).feasible[nav])
    assert 30 < vouched < 300                    # both answers were given


def test_a_cancelled_plan_stops_the_compiled_checks():
    waves, currents, land, scale = _forecast()
    calls = []
    sea = pipeline.build_sea(SHIP, waves, currents, land, chart_scale=scale,
                             cancel=lambda: calls.append(1) or len(calls) > 2)
    ax, ay, bx, by, t = _legs(n=10)
    legs.segments_sailable(sea, ax, ay, bx, by, t)
    assert calls == [1]                           # asked once, before the compiled pass
    assert sea.navigable_grid(np.linspace(0.0, 1e5, 5), np.zeros(3), 0.0).shape == (3, 5)
    with pytest.raises(planner.PlanCancelled):
        legs.segments_navigable(sea, ax, ay, bx, by, t)


def test_other_seas_are_left_to_the_numpy_path():
    waves, currents, land, scale = _forecast()
    james = Sea(ContinuousWaveModel.named('eq13'), waves=waves, land=land, fixed_heading=0.0)
    counts = np.full(3, 5)
    z = np.zeros(3)
    assert james.segments_sailable(z, z, z + 1e3, z, z, counts, z) is None
    assert james.navigable_grid(z, z) is None

    class Own(Sea):
        def navigable(self, x, y, t=0.0):
            return super().navigable(x, y, t)
    own = Own(SHIP, waves=waves, land=land)
    assert own.segments_sailable(z, z, z + 1e3, z, z, counts, None) is None
    assert own.navigable_grid(z, z) is None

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

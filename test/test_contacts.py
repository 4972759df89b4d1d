# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Legs held against a coast (solve/contacts.py): the constrained step and routes round walls."""

import numpy as np
import pytest

from ship_routing.sea import motion, speed_models
from ship_routing.sea.fields import CurrentSample, LandMask, UniformCurrent
from ship_routing.solve import contacts, legs, polish
from ship_routing.solve.corridor import corridor_stations, CurvedFrame

KN = 1852.0 / 3600.0


# --- held_step: the quadratic programme, against its solution by hand -----------------

def _identity(n):
    """Return (diag, off, fixed) of H = I on n+1 stations with the ends fixed."""
    fixed = np.zeros(n + 1, dtype=bool)
    fixed[[0, -1]] = True
    return np.ones(n + 1), np.zeros(n), fixed


def test_a_step_that_keeps_its_clearance_is_newtons_own():
    diag, off, fixed = _identity(3)
    g = np.array([0.0, 2.0, 2.0, 0.0])                 # Newton's step: (−2, −2)
    c = contacts.contact(1, 1.0, 1.0, 0.0, 0.0)        # η1 + η2 ≤ 0 (|c| = 1)
    d, shift, active = contacts.held_step(g, diag, off, fixed, [c], np.zeros(4), 0.1)
    assert shift == 0.0 and active == []
    np.testing.assert_allclose(d, [0.0, -2.0, -2.0, 0.0], rtol=1e-15)


def test_a_step_that_breaks_a_contact_is_projected_onto_it():
    # min ½|d|² + gᵀd with (d1 + d2)/√2 ≤ 1 − margin: the projection of (2, 2) onto it.
    diag, off, fixed = _identity(3)
    g = np.array([0.0, -2.0, -2.0, 0.0])
    c = contacts.contact(1, 1.0, 1.0, np.sqrt(0.5), np.sqrt(0.5))      # clearance 1 at 0
    assert c.clearance(np.zeros(4)) == pytest.approx(1.0, rel=1e-15)
    d, _, active = contacts.held_step(g, diag, off, fixed, [c], np.zeros(4), 0.1)
    assert active == [c]
    np.testing.assert_allclose(d[1:3], np.full(2, 0.9 * np.sqrt(0.5)), rtol=1e-13)
    assert c.clearance(d) == pytest.approx(0.1, rel=1e-12)


def _by_enumeration(g, h, rows, want):
    """Return the QP's answer min gᵀd + ½dᵀHd, A d ≤ want, over every set of equalities."""
    best, best_f = None, np.inf
    m = len(rows)
    for mask in range(1 << m):
        w = [j for j in range(m) if mask >> j & 1]
        if w:
            a = rows[w]
            kkt = np.block([[h, a.T], [a, np.zeros((len(w), len(w)))]])
            try:
                sol = np.linalg.solve(kkt, np.concatenate((-g, want[w])))
            except np.linalg.LinAlgError:
                continue
            d = sol[:h.shape[0]]
        else:
            d = np.linalg.solve(h, -g)
        if np.all(rows @ d <= want + 1e-9):
            f = g @ d + 0.5 * d @ h @ d
            if f < best_f - 1e-12:
                best, best_f = d, f
    return best


def test_the_held_step_is_the_quadratic_programmes_answer():
    # Random tridiagonal H (positive definite), gradients and three to five contacts on
    # random legs: the active set (contacts added while broken, released while their
    # multiplier is negative) ends at the answer found by trying every set of equalities.
    rng = np.random.default_rng(7)
    n, released = 6, 0
    for _ in range(60):
        diag = rng.uniform(2.0, 4.0, n + 1)
        off = rng.uniform(-0.8, 0.8, n)
        fixed = np.zeros(n + 1, dtype=bool)
        fixed[[0, -1]] = True
        g = rng.normal(0.0, 3.0, n + 1)
        eta = rng.normal(0.0, 0.2, n + 1)
        held = []
        for _ in range(rng.integers(3, 6)):
            k = int(rng.integers(1, n - 1))
            held.append(contacts.contact(k, rng.normal(), rng.normal(),
                                         eta[k] + rng.uniform(0.0, 0.5),
                                         eta[k + 1] + rng.uniform(0.0, 0.5)))
        d, shift, active = contacts.held_step(g, diag, off, fixed, held, eta, 0.0)
        free = np.arange(1, n)
        h = np.diag(diag[free]) + np.diag(off[1:n - 1], 1) + np.diag(off[1:n - 1], -1)
        rows = np.zeros((len(held), free.size))
        for j, c in enumerate(held):
            rows[j, c.leg - 1] = c.ca
            if c.leg + 1 < n:
                rows[j, c.leg] = c.cb
        want = np.array([max(c.clearance(eta), 0.0) for c in held])
        exact = _by_enumeration(g[free], h, rows, want)
        assert shift == 0.0 and d[0] == 0.0 and d[-1] == 0.0
        np.testing.assert_allclose(d[free], exact, rtol=1e-9, atol=1e-9)
        broken = rows @ np.linalg.solve(h, -g[free]) > want
        released += int(np.sum(broken)) - len(active)
    assert released > 0          # some contacts the free step broke were not held at the end


def test_contacts_alike_to_the_margin_are_one():
    a = contacts.contact(3, 1.0, 2.0, 1.0, 1.0)
    same = contacts.contact(3, 1.0 + 1e-9, 2.0, 1.0, 1.0)
    other_leg = contacts.contact(4, 1.0, 2.0, 1.0, 1.0)
    assert contacts.merged([a], [same, other_leg], 1e-3) == [a, other_leg]
    assert contacts.contact(1, 0.0, 0.0, 1.0, 1.0) is None


# --- routes round a wall: tangent lines through its corners ---------------------------

def _wall_sea(current=None, top_m=10e3, x0=40e3, x1=60e3):
    """Return a 10 kn ship's sea, land x0..x1 by −30 km..top on 1 km cells (edges on km)."""
    x = np.arange(-4.5e3, 104.5e3 + 1.0, 1e3)
    y = np.arange(-40.5e3, 40.5e3 + 1.0, 1e3)
    gx, gy = np.meshgrid(x, y)
    land = (gx > x0) & (gx < x1) & (gy < top_m) & (gy > -30e3)
    extra = {} if current is None else {'currents': current}
    return motion.Sea(speed_models.ConstantSpeed(10.0), land=LandMask(x, y, land), **extra)


def _polyline_time(points, current):
    """Return the time along straight legs at 10 kn in a uniform current (SPEC §4 problem 3)."""
    speed, w = 10.0 * KN, np.array(current)
    total = 0.0
    for a, b in zip(points[:-1], points[1:]):
        length = float(np.hypot(*(b - a)))
        along = (b - a) / length
        cross = along[0] * w[1] - along[1] * w[0]
        total += length / (float(w @ along) + np.sqrt(speed * speed - cross * cross))
    return total


@pytest.mark.parametrize('current', [(0.0, 0.0), (0.0, -1.0), (1.0, 0.5)])
def test_a_route_over_a_wall_hugs_it_between_its_corners(current):
    """
    100 km east over a wall 20 km wide whose top is 10 km above the chord.

    The fastest way in a uniform current (straight legs are time-optimal there) is the
    tangent line to the wall's first corner, its top edge, and the line from the second
    corner: stations every 5 km put one on each corner, so the discrete optimum is that
    polyline exactly.  Frozen stations could not slide along the top (0.06-0.07 % slow);
    held by their contacts the route reaches it within the contacts' clearance
    (a tenth of tol_m) without the iteration limit.
    """
    sea = _wall_sea(None if current == (0.0, 0.0) else UniformCurrent(*current))
    start, goal = (0.0, 0.0), (100e3, 0.0)
    frame = CurvedFrame([start, goal])
    s, eta = corridor_stations(frame, np.array([start, (35e3, 20e3), (65e3, 20e3), goal]),
                               n_legs=20)
    out = polish.optimise(sea, frame, s, eta, tol_m=1.0, smooth_rel=0.1)
    exact = _polyline_time(np.array([start, (40e3, 10e3), (60e3, 10e3), goal]), current)
    assert out.converged and out.message != 'iteration limit reached'
    assert out.iterations < 30                              # a bound on the work
    assert 0.0 <= out.travel_time_s - exact < 2e-6 * exact
    p = out.xy
    assert legs.segments_navigable(sea, p[:-1, 0], p[:-1, 1], p[1:, 0], p[1:, 1],
                                   step_m=50.0).all()
    assert not sea.land.segments_hit(p[:-1, 0], p[:-1, 1], p[1:, 0], p[1:, 1]).any()
    # The stations at the corners sit on them, within tol_m (those between, on the flat
    # top, move T by their offset squared only).
    assert np.all(np.abs(p[[8, 12], 1] - 10e3) < 1.0)
    assert np.all(np.abs(p[9:12, 1] - 10e3) < 20.0)


def test_frozen_stations_alone_stop_short_of_the_corners(monkeypatch):
    # The same calm problem without the contacts: what the held legs are needed for.
    monkeypatch.setattr(polish, 'ACTIVE_SET', False)
    sea = _wall_sea()
    start, goal = (0.0, 0.0), (100e3, 0.0)
    frame = CurvedFrame([start, goal])
    s, eta = corridor_stations(frame, np.array([start, (35e3, 20e3), (65e3, 20e3), goal]),
                               n_legs=20)
    out = polish.optimise(sea, frame, s, eta, tol_m=1.0, smooth_rel=0.1)
    exact = _polyline_time(np.array([start, (40e3, 10e3), (60e3, 10e3), goal]), (0.0, 0.0))
    assert out.travel_time_s - exact > 1e-4 * exact


class _Jet:
    """An eastward jet ``u·exp(−((y − y0)/w)²)`` (m/s)."""

    def __init__(self, y0, width, u):
        self.y0, self.width, self.u = y0, width, u

    def sample(self, x, y, t=0.0):
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        return CurrentSample(self.u * np.exp(-((y - self.y0) / self.width) ** 2),
                             np.zeros_like(x))


def test_a_contact_the_optimum_leaves_is_released(monkeypatch):
    """
    A route pulled onto a wall's top on its way to a jet that runs 3 km above it.

    From a first estimate 25 km north, Newton's steps aim at the chord, which the wall
    blocks: legs are held on its top, then the jet pulls them off it.  Released, the
    route is the optimum of the same sea without the wall (which it then clears), to
    round-off.
    """
    held = []
    step = contacts.held_step

    def spy(*args):
        out = step(*args)
        held.append(len(out[2]))
        return out
    monkeypatch.setattr(contacts, 'held_step', spy)
    jet = _Jet(5e3, 1.5e3, 2.0)
    start, goal = (0.0, 0.0), (100e3, 0.0)
    frame = CurvedFrame([start, goal])
    s, eta = corridor_stations(frame, np.array([start, (50e3, 25e3), goal]), n_legs=20)
    walled = _wall_sea(jet, top_m=2e3, x0=30e3, x1=70e3)
    out = polish.optimise(walled, frame, s, eta, tol_m=1.0, smooth_rel=0.1)
    assert max(held) > 0 and held[-1] == 0                 # held on the way, not at the end
    x = walled.land.x
    open_sea = motion.Sea(walled.ship, currents=jet,
                          land=LandMask(x, walled.land.y, np.zeros((walled.land.y.size,
                                                                    x.size), dtype=bool)))
    free = polish.optimise(open_sea, frame, s, eta, tol_m=1.0, smooth_rel=0.1)
    assert out.converged and free.converged
    assert not walled.land.segments_hit(free.xy[:-1, 0], free.xy[:-1, 1], free.xy[1:, 0],
                                        free.xy[1:, 1]).any()
    assert out.travel_time_s == pytest.approx(free.travel_time_s, rel=1e-12)
    assert not out.frozen[1:-1].any()
    # The jet is worth riding: the straight chord (were it open) is slower.
    assert free.travel_time_s < 100e3 / (10.0 * KN)

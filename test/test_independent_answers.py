# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The planner's headline numbers against answers computed here, independently (issue #11).

* A current uniform in space but changing in time (SPEC §3.1): the ship's
  water track is straight at constant heading, so the least time T solves
  ``|d − C(T)| = V·T`` with ``C(T) = ∫₀ᵀ c(t) dt``, exact for a
  piecewise-linear c(t) (brentq here).  Sampling the current at t = 0 instead
  of the ETA misses it by 14 %.
* The Hamilton sea at Hmax = 20 ft, Case 2 (SPEC §5): a dynamic programme
  over lateral offsets on the same stations, written here, every leg priced
  along its own course at its midpoint as SPEC §3.1 prices it.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from ship_routing import units
from ship_routing.sea import fields
from ship_routing.sea import hamilton_sea
from ship_routing.sea import motion
from ship_routing.sea import speed_models
from ship_routing.solve import planner

SHIP_KN = 12.0
D_M = np.array([400e3, 0.0])
#: Slabs of the current (s) and its components (m/s), linear between them, held after.
SLAB_T = np.array([0.0, 8e3, 16e3, 24e3, 32e3, 40e3, 300e3])
SLAB_U = np.array([0.0, 1.5, 2.5, 0.5, -1.0, 1.0, 1.0])
SLAB_V = np.array([0.0, 0.8, -0.5, -1.0, 0.3, 0.0, 0.0])


def drift(t0, t1, c):
    """Return ∫ c dt from t0 to t1 for the piecewise-linear c at SLAB_T (exact trapezoids)."""
    tt = np.concatenate(([t0], SLAB_T[(SLAB_T > t0) & (SLAB_T < t1)], [t1]))
    cc = np.interp(tt, SLAB_T, c)
    return float(np.sum(0.5 * (cc[1:] + cc[:-1]) * np.diff(tt)))


def least_time(v_component, departure_s=0.0):
    """Return the root T of |d − C(T)| = V·T (s) for a departure at departure_s."""
    speed = units.kn_to_ms(SHIP_KN)

    def gap(t):
        return np.hypot(D_M[0] - drift(departure_s, departure_s + t, SLAB_U),
                        D_M[1] - drift(departure_s, departure_s + t, v_component)) - speed * t

    return brentq(gap, 1.0, 2e5, xtol=1e-9, rtol=1e-14)


def current_sea(v_component):
    x = np.array([-100e3, 600e3])
    y = np.array([-300e3, 300e3])
    shape = (SLAB_T.size, 2, 2)
    u = np.broadcast_to(SLAB_U[:, None, None], shape)
    v = np.broadcast_to(v_component[:, None, None], shape)
    return motion.Sea(speed_models.ConstantSpeed(SHIP_KN),
                      currents=fields.CurrentField(x, y, u, v, t=SLAB_T))


@pytest.mark.parametrize('departure_s', [0.0, 6e3])
def test_current_changing_in_time_along_the_track(departure_s):
    """Current along d only: the track is straight, T from the root within 80 legs' error."""
    v_zero = np.zeros_like(SLAB_V)
    exact = least_time(v_zero, departure_s)
    # The sea frozen at departure, or at t = 0, misses by 3 % or 14 %: the answer needs ETAs.
    for frozen_at in (departure_s, 0.0):
        frozen = D_M[0] / (units.kn_to_ms(SHIP_KN) + np.interp(frozen_at, SLAB_T, SLAB_U))
        assert abs(frozen - exact) > 0.02 * exact
    route = planner.plan_route(current_sea(v_zero), (0.0, 0.0), tuple(D_M), n_legs=80,
                               departure_time_s=departure_s)
    # Midpoint legs of ~1.6 h over slab kinks: 80 legs are within 2e-5 (measured 1.5e-6).
    assert route.travel_time_s == pytest.approx(exact, rel=5e-5)
    assert np.max(np.abs(route.offset_m)) < 1.0


def test_current_changing_in_time_across_the_track():
    exact = least_time(SLAB_V)
    route = planner.plan_route(current_sea(SLAB_V), (0.0, 0.0), tuple(D_M), n_legs=80)
    assert route.travel_time_s >= exact * (1.0 - 1e-6)
    assert route.travel_time_s == pytest.approx(exact, rel=2e-4)


def dynamic_programme(sea, step_nm, low_nm=-420.0, high_nm=60.0, max_jump_nm=50.0):
    """
    Return ``(T s, η m)``: the least midpoint time over offsets every step_nm at 60 n mi stations.

    Bellman over the 80 stages of SPEC §5's route; a leg from η0 to η1 is
    priced at its midpoint along its own course (Case 2), |η1 − η0| <= max_jump_nm.
    """
    spacing = hamilton_sea.SPACING_M
    n_legs = 80
    off = units.nm_to_m(np.arange(low_nm, high_nm + 1e-9, step_nm))
    jumps = np.arange(-int(max_jump_nm / step_nm), int(max_jump_nm / step_nm) + 1)
    origin = int(np.argmin(np.abs(off)))
    cost = np.full(off.size, np.inf)
    cost[origin] = 0.0
    parent = np.zeros((n_legs, off.size), dtype=int)
    rows = np.arange(off.size)
    for i in range(n_legs):
        source = rows[:, None] + jumps[None, :]
        valid = (source >= 0) & (source < off.size)
        source = np.clip(source, 0, off.size - 1)
        e0, e1 = off[source], off[rows][:, None]
        mg = sea.made_good(np.full(source.shape, (i + 0.5) * spacing), 0.5 * (e0 + e1),
                           np.arctan2(e1 - e0, spacing))
        ok = mg.feasible & valid
        leg = np.where(ok, np.hypot(spacing, e1 - e0) / np.where(ok, mg.ground_speed, 1.0),
                       np.inf)
        total = cost[source] + leg
        k = np.argmin(total, axis=1)
        parent[i] = source[rows, k]
        cost = total[rows, k]
    path = [origin]
    for i in range(n_legs - 1, -1, -1):
        path.append(parent[i, path[-1]])
    return float(cost[origin]), off[np.array(path[::-1])]


@pytest.fixture(scope='module')
def hamilton20():
    sea = motion.Sea(hamilton_sea.benchmark_ship(2), waves=hamilton_sea.HamiltonSea(20.0))
    fine = dynamic_programme(sea, 2.0)
    coarse = dynamic_programme(sea, 4.0)
    return sea, fine, coarse


@pytest.mark.parametrize('method', planner.METHODS)
def test_hamilton_20ft_case2_against_a_dynamic_programme(hamilton20, method):
    sea, (t_dp, eta_dp), (t_coarse, _) = hamilton20
    # The programme's own resolution: halving the offset step changed T by this much;
    # a second-order error leaves about a third of it at the fine step.
    resolution = abs(t_coarse - t_dp)
    assert resolution < 2e-3 * t_dp
    route = planner.plan_route(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2,
                               spacing_m=hamilton_sea.SPACING_M, method=method)
    # Not worse than the grid's best; not better by more than the grid can miss.
    assert route.travel_time_s <= t_dp * (1.0 + 1e-9)
    assert route.travel_time_s >= t_dp - resolution
    # 271.39 h against 415.2-415.4 h on the great circle.
    assert units.s_to_h(t_dp) == pytest.approx(271.39, abs=0.01)
    # The great circle y = 0 timed in the test by a dense quadrature of 1/V(x): the fast
    # planner sails its legs (to 1e-6), the chord solvers take the 80-leg midpoint rule.
    x = np.linspace(0.0, hamilton_sea.GOAL_XY[0], 480001)
    psi = 1.0 / sea.made_good(x, np.zeros_like(x), 0.0).ground_speed
    exact = float(np.sum(0.5 * (psi[1:] + psi[:-1]) * np.diff(x)))
    assert units.s_to_h(exact) == pytest.approx(415.38, abs=0.01)
    if method == 'fast':
        assert route.great_circle_time_s == pytest.approx(exact, rel=2e-6)
    else:
        assert units.s_to_h(route.great_circle_time_s) == pytest.approx(415.23, abs=0.01)
    # South (following seas), as far as the programme goes, within a few grid steps:
    # the time is flat to O(δη²) around the answer.
    dp_max = eta_dp[np.argmax(np.abs(eta_dp))]
    assert dp_max < units.nm_to_m(-300.0)
    assert route.max_displacement_m == pytest.approx(dp_max, abs=units.nm_to_m(8.0))
    # (the fast planner's stations need not be the programme's: compare at its stations)
    xi_dp = np.linspace(0.0, hamilton_sea.GOAL_XY[0], eta_dp.size)
    track = np.interp(xi_dp, route.along_m, route.offset_m)
    assert np.max(np.abs(track - eta_dp)) < units.nm_to_m(12.0)

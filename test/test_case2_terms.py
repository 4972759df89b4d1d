# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every term of Hamilton's eq. 10 (SPEC §2.1 Case 2) changes the answer (issue #11).

The medium's speed depends on position and heading,
``G = V0·[1 + a·x̂ + b·ŷ + (c1 + c2·x̂ + c3·ŷ)·sin φ + e·sin² φ]`` (x̂ = x/L,
ŷ = y/L), so that ψ_x, ψ_y, ψ_p, ψ_px, ψ_py and ψ_pp are all far from zero
along the answer.  The reference is independent of eq. 10: the discrete
midpoint travel time (SPEC §3.1, priced by evaluate_track) minimised by BFGS.
Both discretise the same integral on the same stations; their tracks differ by
O(D²) (0.14 m here, against a largest displacement of 3.8 km), while dropping
any one term of eq. 10 moves the track by tens of metres or more.
"""

import numpy as np
import pytest
from scipy.optimize import minimize

from ship_routing.sea import reference_problems as rp
from ship_routing.solve import newton
from ship_routing.solve import planner
from ship_routing.solve import relaxation as rlx
from ship_routing.solve import track as trk
from ship_routing.solve import voyage

L_M = 100e3
V0_MS = 5.0
N_LEGS = 40
#: |η − η_min| allowed (m): 14 times the 0.14 m the discretisations differ by.
TRACK_TOL_M = 2.0


def speed(x, y, heading):
    """Return G(x, y, φ) (m/s) of the module doc."""
    xs, ys, s = x / L_M, y / L_M, np.sin(heading)
    return V0_MS * (1.0 + 0.3 * xs + 0.4 * ys + (0.15 + 0.2 * xs - 0.3 * ys) * s + 0.1 * s * s)


MEDIUM = rp.HeadingSpeedMedium(speed)
STATIONS = trk.make_stations((0.0, 0.0), (L_M, 0.0), n_legs=N_LEGS)


@pytest.fixture(scope='module')
def reference():
    """Return the track (N+1,) of least midpoint travel time, by BFGS in kilometres."""
    def travel(eta_km):
        eta = np.concatenate(([0.0], 1e3 * eta_km, [0.0]))
        return trk.evaluate_track(MEDIUM, STATIONS, eta, 2).travel_time_s

    res = minimize(travel, np.zeros(N_LEGS - 1), method='BFGS', options={'gtol': 1e-10})
    eta = np.concatenate(([0.0], 1e3 * res.x, [0.0]))
    # A true minimum: no station can be moved by ±1 m without costing time.
    base = travel(res.x)
    for i in range(0, N_LEGS - 1, 7):
        for step in (-1e-3, 1e-3):
            moved = res.x.copy()
            moved[i] += step
            assert travel(moved) >= base - 1e-9
    return eta, base


def test_every_term_of_eq10_is_large_along_the_answer(reference):
    """Each term of eq. 10's numerator and denominator is a sizeable share of it."""
    eta, _ = reference
    idx = np.arange(1, N_LEGS)
    p = (eta[idx + 1] - eta[idx - 1]) / (2.0 * STATIONS.spacing_m)
    der = trk.psi_derivatives(MEDIUM, STATIONS.frame, STATIONS.xi[idx], eta[idx], p, 0.0, 2,
                              trk.FiniteDifferenceSteps.for_spacing(STATIONS.spacing_m))
    q = 1.0 + p * p
    num = [der.psi_x * p, der.psi_y, der.psi_px * q, der.psi_py * p * q]
    den = [der.psi / q, 2.0 * der.psi_p * p, der.psi_pp * q]
    num_scale = np.sum(np.abs(num), axis=0)
    den_scale = np.sum(np.abs(den), axis=0)
    for name, term in zip(('psi_x p', 'psi_y', 'psi_px', 'psi_py p'), num):
        assert np.max(np.abs(term) / num_scale) > 0.05, name
    for name, term in zip(('psi/q', '2 psi_p p', 'psi_pp q'), den):
        assert np.max(np.abs(term) / den_scale) > 0.01, name


def test_the_answer_bends_and_saves_time(reference):
    eta, best = reference
    straight = trk.evaluate_track(MEDIUM, STATIONS, np.zeros(N_LEGS + 1), 2).travel_time_s
    assert 3000.0 < np.max(np.abs(eta)) < 5000.0
    assert best < straight - 50.0


def test_relaxation_meets_the_independent_minimum(reference):
    eta, best = reference
    route = rlx.relax(MEDIUM, (0.0, 0.0), (L_M, 0.0), case=2, n_legs=N_LEGS, tol_m=1e-4)
    assert route.converged
    np.testing.assert_allclose(route.offset_m, eta, rtol=0, atol=TRACK_TOL_M)
    assert route.travel_time_s == pytest.approx(best, rel=1e-9)


def test_chord_newton_meets_the_independent_minimum(reference):
    eta, best = reference
    result = newton.solve(MEDIUM, STATIONS, np.zeros(N_LEGS + 1), case=2, tol_m=1e-4)
    assert result.converged
    np.testing.assert_allclose(result.eta, eta, rtol=0, atol=TRACK_TOL_M)


@pytest.mark.parametrize('method', planner.METHODS)
def test_planner_meets_the_independent_minimum(reference, method):
    eta, best = reference
    route = planner.plan_route(MEDIUM, (0.0, 0.0), (L_M, 0.0), case=2, n_legs=N_LEGS,
                               tol_m=1e-4, method=method)
    np.testing.assert_allclose(route.offset_m, eta, rtol=0, atol=TRACK_TOL_M)
    if method != 'fast':
        assert route.travel_time_s == pytest.approx(best, rel=1e-9)
        return
    # The fast planner reports its legs as sailed (SPEC §3.1), not the midpoint price the
    # reference minimises: the reference's own legs sailed the same way take no less.
    xy = np.column_stack(STATIONS.frame.to_chart(STATIONS.xi, eta))
    sailed = voyage.sail(MEDIUM, xy, case=2).travel_time_s
    assert route.travel_time_s <= sailed * (1.0 + 1e-9)
    assert route.travel_time_s == pytest.approx(best, rel=1e-5)   # O(D²) apart

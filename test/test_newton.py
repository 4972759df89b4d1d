# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Newton's method solves the relaxation's discrete equations (issue #4)."""

import numpy as np
import pytest

from ship_routing.sea import hamilton_sea
from ship_routing.sea import motion
from ship_routing.sea import reference_problems as rp
from ship_routing.sea import speed_models
from ship_routing.solve import lattice
from ship_routing.solve import newton
from ship_routing.solve import relaxation as rlx
from ship_routing.solve import track as trk


def _hamilton(case, hmax_ft):
    ship = speed_models.JamesSectors() if case == 1 else \
        speed_models.ContinuousWaveModel.named('eq13')
    return motion.Sea(ship, waves=hamilton_sea.HamiltonSea(hmax_ft))


def test_batched_residual_is_the_relaxations_residual():
    sea = _hamilton(2, 20.0)
    st = trk.make_stations(hamilton_sea.START_XY, hamilton_sea.GOAL_XY, n_legs=40)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    eta = -3e5 * np.sin(np.pi * st.xi / st.frame.length_m)
    expected, ok = rlx.residual(sea, st, eta, 2, steps)
    got, ok_b = newton.batched_residual(sea, st, np.stack((eta, 0.5 * eta)), 2, steps,
                                        np.zeros(41))
    np.testing.assert_array_equal(got[0], expected)
    np.testing.assert_array_equal(ok_b[0], ok)
    np.testing.assert_array_equal(got[1], rlx.residual(sea, st, 0.5 * eta, 2, steps)[0])


@pytest.mark.parametrize('case', [1, 2])
def test_banded_jacobian_matches_dense_differences(case):
    pr = rp.problem(2 if case == 1 else 4)
    st = trk.make_stations(pr.start_xy, pr.goal_xy, n_legs=12)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    eta = 0.3 * np.sin(np.pi * st.xi / st.frame.length_m) + 0.05 * np.sin(3 * st.xi)
    eta[0] = eta[-1] = 0.0
    r0, ok, ab = newton.residual_and_jacobian(pr.medium, st, eta, case, steps, np.zeros(13))
    assert ok.all()
    h = 1e-6
    dense = np.zeros((11, 11))
    for j in range(11):
        e = eta.copy()
        e[j + 1] += h
        dense[:, j] = (rlx.residual(pr.medium, st, e, case, steps)[0] - r0) / h
    banded = np.diag(ab[1]) + np.diag(ab[0, 1:], 1) + np.diag(ab[2, :-1], -1)
    np.testing.assert_allclose(banded, dense, atol=1e-4)
    # Tridiagonal: nothing outside the band.
    assert np.max(np.abs(np.triu(dense, 2))) == 0.0
    assert np.max(np.abs(ab[1])) > 0.5     # the −1 of r = target − η (a lost term shows)


@pytest.mark.parametrize('number', [1, 2, 3, 4])
def test_newton_and_relaxation_agree_on_reference_problems(number):
    pr = rp.problem(number)
    st = trk.make_stations(pr.start_xy, pr.goal_xy, n_legs=24)
    relaxed = rlx.relax(pr.medium, pr.start_xy, pr.goal_xy, case=pr.case, n_legs=24,
                        tol_m=1e-10, restarts=False)
    assert relaxed.converged
    result = newton.solve(pr.medium, st, np.zeros(25), case=pr.case, tol_m=1e-9)
    assert result.converged, result.message
    np.testing.assert_allclose(result.eta, relaxed.offset_m, atol=1e-7)
    t_newton = trk.evaluate_track(pr.medium, st, result.eta, pr.case).travel_time_s
    assert abs(t_newton / relaxed.travel_time_s - 1.0) < 1e-9
    # Both near the exact answer of SPEC §4 (discretisation error at 24 legs).
    assert abs(t_newton / pr.exact_time_s - 1.0) < 2e-3
    residual, _ = rlx.residual(pr.medium, st, result.eta, pr.case)
    assert np.max(np.abs(residual)) < 1e-9


@pytest.mark.parametrize('case, hmax', [(1, 10.0), (2, 10.0), (2, 20.0)])
def test_newton_and_relaxation_agree_on_the_hamilton_sea(case, hmax):
    sea = _hamilton(case, hmax)
    relaxed = rlx.relax(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=case,
                        n_legs=40, restarts=False, tol_m=1e-3)
    assert relaxed.converged
    st = trk.make_stations(hamilton_sea.START_XY, hamilton_sea.GOAL_XY, n_legs=40)
    # From a first estimate near the answer (the planner brings one: the lattice).
    result = newton.solve(sea, st, 0.9 * relaxed.offset_m, case=case)
    assert result.converged, result.message
    t_newton = trk.evaluate_track(sea, st, result.eta, case).travel_time_s
    assert abs(t_newton / relaxed.travel_time_s - 1.0) < 1e-6
    assert np.max(np.abs(result.eta - relaxed.offset_m)) < rlx.DEFAULT_TOL_M
    assert result.iterations < 15


def test_line_search_never_raises_the_travel_time_far_from_the_answer():
    pr = rp.problem(2)
    st = trk.make_stations(pr.start_xy, pr.goal_xy, n_legs=32)
    start = 0.5 * np.sin(np.pi * st.xi / 4.0)
    t0 = trk.evaluate_track(pr.medium, st, start, 1).travel_time_s
    result = newton.solve(pr.medium, st, start, case=1, tol_m=1e-9)
    assert result.converged
    assert result.travel_time_s < t0


def test_levels_and_interpolation():
    assert newton.level_legs(4800) == [23, 134, 800, 4800]    # ceil(134 / 8) > 12
    assert newton.level_legs(80) == [10, 80]
    assert newton.level_legs(1000) == [12, 28, 167, 1000]     # 28 > 2 * COARSEST_LEGS
    assert newton.level_legs(50) == [12, 50]
    assert newton.level_legs(20) == [20]
    a = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=8)
    b = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=40)
    eta = a.xi * (4.0 - a.xi)
    np.testing.assert_allclose(newton.interpolate(a, eta, b), b.xi * (4.0 - b.xi), atol=1e-12)


def test_definite_shift_is_zero_for_a_minimum_and_shifts_a_saddle():
    n = 10
    lap = np.zeros((3, n - 1))                 # r = (η_{i+1} + η_{i−1})/2 − η_i: −J > 0
    lap[0, 1:], lap[1], lap[2, :-1] = 0.5, -1.0, 0.5
    assert newton._definite_shift(lap, n) == 0.0
    # −J with smallest eigenvalue −0.3 (a saddle): shifted to the Laplacian's 1 − cos(π/N).
    saddle = lap.copy()
    saddle[1] -= -1.0 + np.cos(np.pi / n) - 0.3   # −J_sym eigenvalues 1 − cos(kπ/N) − (that)
    low = np.min(np.linalg.eigvalsh(-(np.diag(saddle[1]) + np.diag(saddle[0, 1:], 1)
                                      + np.diag(saddle[2, :-1], -1))))
    assert low == pytest.approx(-0.3, abs=1e-12)
    assert newton._definite_shift(saddle, n) == pytest.approx(0.3 + 1 - np.cos(np.pi / n))


def _storm(x, y):
    return 1.0 - 0.6 * np.exp(-((x - 2.0) ** 2 + (y - 0.15) ** 2) / 0.5 ** 2)


def test_newton_from_a_saddle_goes_where_the_relaxation_goes():
    # The great circle lies near the storm's saddle; a root finder alone would stay there.
    medium = rp.ZermeloMedium(_storm)
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=40)
    relaxed = rlx.relax(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=40, restarts=False,
                        tol_m=1e-9)
    result = newton.solve(medium, st, np.zeros(41), case=1, tol_m=1e-9)
    assert result.converged and relaxed.max_displacement_m < -0.4
    np.testing.assert_allclose(result.eta, relaxed.offset_m, atol=1e-7)


def test_result_prices_the_track_it_returns():
    # The last step (below tol_m) is taken without a new stencil: its legs are priced.
    pr = rp.problem(4)
    st = trk.make_stations(pr.start_xy, pr.goal_xy, n_legs=24)
    result = newton.solve(pr.medium, st, np.zeros(25), case=pr.case, tol_m=1e-6,
                          departure_time_s=100.0)
    assert result.converged and result.steps[-1] < 1e-6
    ev = trk.evaluate_track(pr.medium, st, result.eta, pr.case, departure_time_s=100.0)
    assert result.travel_time_s == pytest.approx(ev.travel_time_s, rel=1e-12)
    np.testing.assert_allclose(result.station_times_s, 100.0 + ev.eta_s, rtol=1e-12)
    # A finer level started at those times reaches the same answer.
    fine = trk.make_stations(pr.start_xy, pr.goal_xy, n_legs=48)
    again = newton.solve(pr.medium, fine, newton.interpolate(st, result.eta, fine),
                         case=pr.case, tol_m=1e-6, departure_time_s=100.0,
                         station_times_s=np.interp(fine.xi, st.xi, result.station_times_s))
    plain = newton.solve(pr.medium, fine, newton.interpolate(st, result.eta, fine),
                         case=pr.case, tol_m=1e-6, departure_time_s=100.0)
    assert again.converged and plain.converged
    np.testing.assert_allclose(again.eta, plain.eta, atol=1e-6)


def test_damped_step_solves_the_shifted_tridiagonal_system():
    rng = np.random.default_rng(3)
    for n in (1, 2, 7):
        ab = rng.normal(size=(3, n))
        ab[1] -= 3.0
        r = rng.normal(size=n)
        before = ab.copy()
        delta = newton._damped_step(ab, r, 0.25)
        dense = np.diag(ab[1] - 0.25) + np.diag(ab[0, 1:], 1) + np.diag(ab[2, :-1], -1)
        np.testing.assert_allclose(dense @ delta, -r, atol=1e-12)
        np.testing.assert_array_equal(ab, before)        # the Jacobian is not overwritten
    singular = np.zeros((3, 3))
    np.testing.assert_allclose(newton._damped_step(singular, np.ones(3), 0.0), 1.0)


def test_definite_shift_ignores_the_sign_of_the_couplings():
    """The similar symmetric matrix's definiteness and eigenvalues need b·c only."""
    rng = np.random.default_rng(4)
    for _ in range(20):
        n = 12
        ab = np.zeros((3, n - 1))
        ab[1] = -rng.uniform(0.2, 1.5, n - 1)
        mag = rng.uniform(0.1, 0.6, n - 2)
        sign = rng.choice([-1.0, 1.0], n - 2)
        ab[0, 1:], ab[2, :-1] = sign * mag, sign * rng.uniform(0.1, 0.6, n - 2)
        e = np.sqrt(ab[0, 1:] * ab[2, :-1])
        low = np.min(np.linalg.eigvalsh(np.diag(-ab[1]) + np.diag(e, 1) + np.diag(e, -1)))
        want = 0.0 if low > 0 else 1.0 - np.cos(np.pi / n) - low
        assert newton._definite_shift(ab, n) == pytest.approx(want, abs=1e-12)


def test_a_coarse_level_without_a_root_stalls_and_the_last_level_ends_the_same():
    """
    Case 1 with James' sharp sectors: on 80 legs a station straddles a sector edge.

    Its residual jumps across the edge (no root), so the level stalls; as a coarse
    level it stops early and the finer level still ends on the same answer.
    """
    sea = _hamilton(1, 20.0)
    st = trk.make_stations(hamilton_sea.START_XY, hamilton_sea.GOAL_XY, n_legs=480)
    path = lattice.search(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=1)
    # The levels pinned: a 14-leg first level leaves the 80-leg one where it stalls.
    levels = [14, 80, 480]
    quick, quick_log = newton.solve_levels(sea, st, path.at, case=1, levels=levels)
    slow, slow_log = newton.solve_levels(sea, st, path.at, case=1, stall_iter=None,
                                         levels=levels)
    assert [n for n, _, _ in quick_log] == levels
    assert slow_log[1] == (80, newton.DEFAULT_MAX_ITER, False)
    assert quick_log[1][1] < 20 and not quick_log[1][2]
    assert quick.converged and slow.converged
    assert quick.travel_time_s == pytest.approx(slow.travel_time_s, rel=1e-9)
    np.testing.assert_allclose(quick.eta, slow.eta, atol=1e-3)
    # The 80-leg level alone: stops with a message, not converged.
    st80 = trk.make_stations(hamilton_sea.START_XY, hamilton_sea.GOAL_XY, n_legs=80)
    res = newton.solve(sea, st80, path.at(st80), case=1, stall_iter=5)
    assert not res.converged and res.message.startswith('stalled: 5 Newton iterations')
    assert res.iterations < newton.DEFAULT_MAX_ITER
    assert res.message == ('stalled: 5 Newton iterations lowered |r|2 by less than 1 %% '
                           '(largest residual %.3g m)' % res.residuals[-1])
    assert res.iterations == len(res.steps) == len(res.residuals) - 1


# --- mutation survivors (issue #11) -------------------------------------------------

def _sinus_sea(b=0.2, c=0.3):
    """Return ``V = 1 + b·y + c·(1 + 2y)·sin φ`` (m/s): Case 1 (chord bearing) differs from 2."""
    return rp.HeadingSpeedMedium(lambda x, y, h: 1.0 + b * y + c * (1.0 + 2.0 * y) * np.sin(h))


class _TimeShear:
    """``V = 1 + 0.1·y·(1 + t/4)`` (m/s), no current: a cross gradient growing in time."""

    def made_good(self, x, y, track, t=0.0):
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        medium = rp.ZermeloMedium(lambda xx, yy: 1.0 + 0.1 * yy * (1.0 + t / 4.0))
        return medium.made_good(x, y, track)


def test_case1_residual_and_jacobian_on_an_anisotropic_sea():
    """Case 1 judges the chord bearing: batched rows and the Jacobian follow the case asked."""
    sea = _sinus_sea()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=10)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    eta = 0.3 * np.sin(np.pi * st.xi / 4.0) + 0.05 * np.sin(3.0 * st.xi)
    eta[0] = eta[-1] = 0.0
    t = np.zeros(11)
    for case in (1, 2):
        expected, _ = rlx.residual(sea, st, eta, case, steps)
        got, _ = newton.batched_residual(sea, st, np.stack((eta, eta)), case, steps, t)
        np.testing.assert_array_equal(got[1], expected)
        # Forward differences of the same step h in each station: the diagonal and the
        # super-diagonal are exactly the dense ones (r_i sees η_i through its centre,
        # η_i+1 through avg and p̂ + h/2D); the sub-diagonal is 1 − the row's super.
        for h in (None, 0.2):
            step = newton.JACOBIAN_STEP * st.spacing_m if h is None else h
            r0, ok, ab = newton.residual_and_jacobian(sea, st, eta, case, steps, t, h=h)
            np.testing.assert_array_equal(r0, expected)
            dense = np.zeros((9, 9))
            for j in range(9):
                e = eta.copy()
                e[j + 1] += step
                dense[:, j] = (rlx.residual(sea, st, e, case, steps)[0] - r0) / step
            upper = np.diag(ab[1]) + np.diag(ab[0, 1:], 1)
            np.testing.assert_allclose(upper, np.triu(dense), rtol=0, atol=1e-7 / step)
            np.testing.assert_allclose(ab[2, :-2], 1.0 - ab[0, 2:], rtol=0, atol=1e-12)
            if h is None:
                np.testing.assert_allclose(ab[2, :-1], np.diag(dense, -1), atol=1e-4)
    one, _ = rlx.residual(sea, st, eta, 1, steps)
    two, _ = rlx.residual(sea, st, eta, 2, steps)
    assert np.max(np.abs(one - two)) > 1e-3


def test_infeasible_stations_have_zero_residual_rows():
    """A station in closed water: r = 0 and an identity row (−1 on the diagonal, no couplings)."""
    st = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    eta = np.array([0.0, 0.1, -2.0, 0.1, 0.0])
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    medium = rp.linear_speed_medium(1.0)
    r, ok = newton.batched_residual(medium, st, eta, 1, steps, np.zeros(5))
    assert list(ok[0]) == [True, False, True] and r[0, 1] == 0.0
    r0, ok, ab = newton.residual_and_jacobian(medium, st, eta, 1, steps, np.zeros(5))
    assert list(ok) == [True, False, True] and r0[1] == 0.0
    assert ab[1, 1] == -1.0 and ab[0, 2] == 0.0 and ab[2, 0] == 0.0   # its own couplings


def test_level_legs_at_the_boundaries():
    """Each rule's edge: 2·coarsest stays one level, FIRST_RATIO exactly reaching coarsest."""
    assert newton.level_legs(24) == [24]             # not above 2·12
    assert newton.level_legs(25) == [12, 25]
    assert newton.level_legs(144) == [24, 144]       # ceil(144/8) = 18 > 12: kept
    assert newton.level_legs(96) == [12, 96]         # ceil(96/6) = 16 -> ceil(96/8) = 12
    assert newton.level_legs(480) == [10, 80, 480]   # the last of three levels replaced


def test_interpolate_from_few_legs():
    """Three legs: the cubic spline (not-a-knot) is exact on a quadratic; two legs: linear."""
    fine = trk.make_stations((0.0, 0.0), (6.0, 0.0), n_legs=12)
    three = trk.make_stations((0.0, 0.0), (6.0, 0.0), n_legs=3)
    out = newton.interpolate(three, three.xi * (6.0 - three.xi), fine)
    np.testing.assert_allclose(out, fine.xi * (6.0 - fine.xi), atol=1e-12)
    two = trk.make_stations((0.0, 0.0), (6.0, 0.0), n_legs=2)
    out = newton.interpolate(two, [0.0, 3.0, 0.0], fine)
    np.testing.assert_allclose(out, 3.0 - np.abs(fine.xi - 3.0), atol=1e-12)


def test_newton_converges_quadratically():
    """
    Each step below a tenth of a spacing is at most ~ step² / D of the one before.

    (Above the floor of the forward-difference Jacobian, ≈ 1e-9 m here; a
    Jacobian with a wrong coupling converges linearly, b/a² ~ 1/a.)
    """
    for number, case in ((4, 2), (2, 1)):
        pr = rp.problem(number)
        st = trk.make_stations(pr.start_xy, pr.goal_xy, n_legs=24)
        result = newton.solve(pr.medium, st, np.zeros(25), case=case, tol_m=1e-10)
        assert result.converged
        pairs = [(a, b) for a, b in zip(result.steps, result.steps[1:])
                 if a < 0.1 * st.spacing_m and b > 1e-9]
        assert pairs
        for a, b in pairs:
            assert b < 10.0 * a * a / st.spacing_m, (number, a, b)


def test_case1_newton_prices_its_legs_along_the_chord():
    sea = _sinus_sea()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=10)
    result = newton.solve(sea, st, np.zeros(11), case=1, tol_m=1e-9)
    assert result.converged
    r, _ = rlx.residual(sea, st, result.eta, 1)
    assert np.max(np.abs(r)) < 1e-8
    ev = trk.evaluate_track(sea, st, result.eta, 1)
    assert result.travel_time_s == pytest.approx(ev.travel_time_s, rel=1e-12)


def test_solve_levels_passes_its_options_to_every_level():
    """Defaults (Case 2, departure 0), the final tolerance, max_iter, steps and departure."""
    sea = _sinus_sea()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=30)

    def zero(s):
        return np.zeros(s.n_legs + 1)

    default, log = newton.solve_levels(sea, st, zero, tol_m=1e-6)
    explicit, _ = newton.solve_levels(sea, st, zero, case=2, departure_time_s=0.0, tol_m=1e-6)
    np.testing.assert_array_equal(default.eta, explicit.eta)
    assert [legs for legs, _, _ in log] == [12, 30] and default.converged
    assert default.message.endswith('< tol_m 1e-06 m)')
    r2, _ = rlx.residual(sea, st, default.eta, 2)
    assert np.max(np.abs(r2)) < 1e-6
    single, log = newton.solve_levels(sea, st, zero, tol_m=1e-6, coarse_to_fine=False)
    assert [legs for legs, _, _ in log] == [30] and single.converged
    np.testing.assert_allclose(single.eta, default.eta, atol=1e-5)
    short, _ = newton.solve_levels(sea, st, zero, tol_m=1e-9, max_iter=1)
    assert not short.converged
    assert short.message == 'did not converge in max_iter=1 Newton iterations'
    coarse, _ = newton.solve_levels(sea, st, zero, tol_m=1e-10, fd_step=0.3, fd_slope_step=0.5)
    own = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m, 0.3, 0.5)
    r, _ = rlx.residual(sea, st, coarse.eta, 2, own)
    assert np.max(np.abs(r)) < 1e-9
    assert np.max(np.abs(rlx.residual(sea, st, coarse.eta, 2)[0])) > 1e-6
    # A sea changing in time: the answer's legs are priced from the departure asked for.
    sea = _TimeShear()
    moving, _ = newton.solve_levels(sea, st, zero, tol_m=1e-9, departure_time_s=3.0)
    assert moving.converged
    ev = trk.evaluate_track(sea, st, moving.eta, 2, 3.0, time_tol_s=1e-13)
    assert moving.travel_time_s == pytest.approx(ev.travel_time_s, rel=1e-9)
    np.testing.assert_allclose(moving.station_times_s, 3.0 + ev.eta_s, rtol=1e-9)
    r, _ = rlx.residual(sea, st, moving.eta, 2, t=3.0 + ev.eta_s)
    assert np.max(np.abs(r)) < 1e-8


def test_result_counts_iterations_steps_and_residuals():
    """Iterations = steps taken; residuals[0] = the first estimate's largest |r|; the message."""
    sea = _sinus_sea()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=10)
    eta0 = 0.1 * np.sin(np.pi * st.xi / 4.0)
    eta0[-1] = 0.0
    for case in (1, 2):
        result = newton.solve(sea, st, eta0, case=case, tol_m=1e-8)
        assert result.converged and result.iterations == len(result.steps) >= 2
        r0, _ = rlx.residual(sea, st, eta0, case)
        assert result.residuals[0] == pytest.approx(np.max(np.abs(r0)), rel=1e-9)
        assert all(isinstance(r, float) for r in result.residuals)
        assert result.frozen.size == 0
        assert result.message == (
            'converged in %d Newton iterations (largest step %.3g m, largest residual '
            '%.3g m < tol_m %.3g m)' % (result.iterations, result.steps[-1],
                                        result.residuals[-1], 1e-8))
    none = newton.solve(sea, st, eta0, case=2, max_iter=0)
    assert none.iterations == 0 and not none.converged and none.steps == []
    assert none.message == 'did not converge in max_iter=0 Newton iterations'
    np.testing.assert_array_equal(none.eta, eta0)


def test_frozen_stations_are_reported():
    """V = y with every stencil reaching below y = 0: all stations frozen, nothing moves."""
    st = trk.make_stations((0.0, 0.1), (4.0, 0.1), n_legs=4)
    result = newton.solve(rp.linear_speed_medium(1.0), st, np.zeros(5), case=1, max_iter=3)
    assert not result.converged and result.iterations == 3
    assert list(result.frozen) == [1, 2, 3]
    assert result.message == 'did not converge in max_iter=3 Newton iterations'
    np.testing.assert_array_equal(result.eta, np.zeros(5))


def test_given_station_times_price_the_first_estimate():
    """``station_times_s``: the legs of η0 are sailed at the given times' midpoints."""
    sea = _TimeShear()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=8)
    eta0 = 0.2 * np.sin(np.pi * st.xi / 4.0)
    given = np.linspace(5.0, 12.0, 9)
    result = newton.solve(sea, st, eta0, case=2, max_iter=0, station_times_s=given,
                          departure_time_s=5.0)
    legs, ok = trk.leg_times(sea, st, eta0, 0.5 * (given[1:] + given[:-1]), 2)
    assert np.all(ok)
    assert result.travel_time_s == pytest.approx(float(np.sum(legs)), rel=1e-12)
    np.testing.assert_allclose(result.station_times_s,
                               5.0 + np.concatenate(([0.0], np.cumsum(legs))), rtol=1e-12)
    # Times of the wrong shape or not finite are ignored: priced at departure, then at the
    # first estimate's own ETAs (SPEC §3.1, one pass after the departure's).
    first, _ = trk.leg_times(sea, st, eta0, np.full(8, 5.0), 2)
    t1 = 5.0 + np.concatenate(([0.0], np.cumsum(first)))
    second, _ = trk.leg_times(sea, st, eta0, 0.5 * (t1[1:] + t1[:-1]), 2)
    for bad in (given[:-1], np.append(given, 13.0), np.where(given > 9, np.nan, given), None):
        result = newton.solve(sea, st, eta0, case=2, max_iter=0, station_times_s=bad,
                              departure_time_s=5.0)
        assert result.travel_time_s == pytest.approx(float(np.sum(second)), rel=1e-12)


def test_steps_are_capped_at_max_step_m():
    """The largest station move of a step: ``max_step_m``, by default a tenth of the chord."""
    pr = rp.problem(2)
    st = trk.make_stations(pr.start_xy, pr.goal_xy, n_legs=8)
    full = newton.solve(pr.medium, st, np.zeros(9), case=1, max_iter=1, tol_m=1e-6)
    assert full.steps == [pytest.approx(0.4, rel=1e-12)]          # 0.1 × chord of 4
    assert np.max(np.abs(full.eta)) == pytest.approx(0.4, rel=1e-12)
    short = newton.solve(pr.medium, st, np.zeros(9), case=1, max_iter=1, max_step_m=0.01,
                         tol_m=1e-6)
    assert short.steps == [pytest.approx(0.01, rel=1e-12)]
    np.testing.assert_allclose(short.eta, full.eta * 0.01 / 0.4, rtol=1e-9, atol=1e-15)


def test_definite_shift_of_one_station_and_a_frozen_neighbour_row():
    """One station: −J is the number −ab[1, 0]; a frozen row leaves its neighbours' rows be."""
    assert newton._definite_shift(np.array([[0.0], [-0.5], [0.0]]), 2) == 0.0
    assert newton._definite_shift(np.array([[0.0], [0.3], [0.0]]), 2) == pytest.approx(
        0.3 + 1.0 - np.cos(np.pi / 2), rel=1e-14)
    st = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    eta = np.array([0.0, 0.1, -2.0, 0.1, 0.0])
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    medium = rp.linear_speed_medium(1.0)
    r0, ok, ab = newton.residual_and_jacobian(medium, st, eta, 1, steps, np.zeros(5))
    h = newton.JACOBIAN_STEP * st.spacing_m
    moved = eta.copy()
    moved[2] += h                      # row 2 (station 3) seen from the frozen station 2
    column = (rlx.residual(medium, st, moved, 1, steps)[0] - r0) / h
    assert ab[2, 1] == pytest.approx(column[2], abs=1e-4)


def test_damped_step_falls_back_to_the_relaxation_direction_r_over_one_plus_mu():
    """A singular ``J − μI`` (here J = μI, no couplings): δ = r/(1 + μ), for 1 and 3 stations."""
    mu = 0.25
    for n in (1, 3):
        ab = np.zeros((3, n))
        ab[1] = mu                                  # J − μI = 0: gtsv fails, −r/0 is not finite
        r = np.arange(1.0, n + 1.0)
        np.testing.assert_allclose(newton._damped_step(ab, r, mu), r / 1.25, rtol=1e-15)


def test_jacobian_freezes_rows_whose_stencil_or_either_perturbation_is_infeasible():
    """
    ``ok = ok0 & ok_η & ok_p`` station by station, every combination; frozen rows identity.

    The perturbed corrections are handed in (``perturbed``), so the band is the
    module doc's formula on known numbers: ∂r/∂η = −1 + (c_η − c0)/h,
    ∂r_i/∂η_{i±1} = ½ ± (c_p − c0)/(h/2D)/2D.
    """
    st = trk.make_stations((0.0, 0.0), (9.0, 0.0), n_legs=9)        # D = 1, 8 stations
    combos = np.array(list(np.ndindex(2, 2, 2)), dtype=bool)         # (ok0, ok_eta, ok_p)
    ok0, ok_eta, ok_p = combos.T
    corr0 = np.linspace(0.1, 0.8, 8)
    c_eta = corr0 + 0.01 * np.arange(1.0, 9.0)
    c_p = corr0 - 0.002 * np.arange(1.0, 9.0)
    h = 0.5
    ab, ok = newton._jacobian(None, st, np.zeros(10), corr0, ok0, 2, None, None, h,
                              perturbed=(np.stack((c_eta, c_p)), np.stack((ok_eta, ok_p))))
    np.testing.assert_array_equal(ok, ok0 & ok_eta & ok_p)
    assert list(ok) == [False] * 7 + [True]
    d_eta = 0.01 * np.arange(1.0, 9.0) / h
    d_p = -0.002 * np.arange(1.0, 9.0) / (h / 2.0) / 2.0
    diag = np.where(ok, -1.0 + d_eta, -1.0)
    np.testing.assert_allclose(ab[1], diag, rtol=1e-12)
    # Only the last station is live: its row's sub-diagonal (ab[2, 6]: d r_8 / d η_7) stays,
    # every coupling of a frozen row is 0.
    np.testing.assert_allclose(ab[2, 6], 0.5 - d_p[7], rtol=1e-12)
    assert np.count_nonzero(ab[0]) == 0 and np.count_nonzero(ab[2, :6]) == 0


def test_iterate_residual_is_zero_at_frozen_stations_and_the_relaxations_elsewhere():
    """``_Iterate.r`` (and its norms) = ``relaxation.residual``: 0 where the stencil is closed."""
    st = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    eta = np.array([0.0, 0.1, -2.0, 0.1, 0.0])
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    medium = rp.linear_speed_medium(1.0)
    expected, ok = rlx.residual(medium, st, eta, 1, steps)
    assert list(ok) == [True, False, True] and np.all(expected[[0, 2]] != 0.0)
    cur = newton._Iterate(medium, st, eta, 1, steps, 0.0, np.zeros(5))
    np.testing.assert_allclose(cur.r, expected, rtol=1e-12, atol=0.0)
    assert cur.r[1] == 0.0
    assert cur.r_max == pytest.approx(np.max(np.abs(expected)), rel=1e-12)
    assert cur.r_norm == pytest.approx(np.linalg.norm(expected), rel=1e-12)
    legs, legs_ok = trk.leg_times(medium, st, eta, 0.0, 1)        # leg midpoints at y > 0
    assert cur.feasible and np.all(legs_ok)
    assert cur.travel_time_s == pytest.approx(float(np.sum(legs)), rel=1e-12)


def test_priced_legs_of_the_final_step_at_the_current_etas_or_the_current_track():
    """
    ``_priced_legs``: the final track's legs at the midpoints of ``cur``'s ETAs.

    If a leg of the final track is closed, ``cur``'s own track, time and ETAs
    are returned (no ETAs when ``cur`` is not feasible either).
    """
    sea = _TimeShear()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=8)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    eta_cur = 0.2 * np.sin(np.pi * st.xi / 4.0)
    cur = newton._Iterate(sea, st, eta_cur, 2, steps, 5.0, np.linspace(5.0, 12.0, 9))
    t_cur = cur.next_times(5.0)
    eta_end = 0.25 * np.sin(np.pi * st.xi / 4.0)
    legs, ok = trk.leg_times(sea, st, eta_end, 0.5 * (t_cur[1:] + t_cur[:-1]), 2)
    assert np.all(ok)
    eta, travel, times = newton._priced_legs(sea, st, eta_end, 2, cur, 5.0)
    np.testing.assert_array_equal(eta, eta_end)
    assert travel == pytest.approx(float(np.sum(legs)), rel=1e-13)
    np.testing.assert_allclose(times, 5.0 + np.concatenate(([0.0], np.cumsum(legs))),
                               rtol=1e-13)
    # The legs at t = 0 are slower (the gradient grows in time): the ETAs' times matter.
    at_zero, _ = trk.leg_times(sea, st, eta_end, 0.0, 2)
    assert abs(float(np.sum(at_zero)) / travel - 1.0) > 1e-4
    # A final track through closed water (V = y below y = 0 is not navigable).
    medium = rp.linear_speed_medium(1.0)
    line = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    good = newton._Iterate(medium, line, np.zeros(5), 1, steps, 2.0, np.full(5, 2.0))
    assert good.feasible
    closed = np.array([0.0, 0.1, -2.5, 0.1, 0.0])
    eta, travel, times = newton._priced_legs(medium, line, closed, 1, good, 2.0)
    np.testing.assert_array_equal(eta, np.zeros(5))
    assert travel == pytest.approx(4.0, rel=1e-12)                 # 4 m at V = 1 m/s
    np.testing.assert_allclose(times, 2.0 + np.arange(5.0), rtol=1e-12)
    bad = newton._Iterate(medium, line, closed, 1, steps, 2.0, np.full(5, 2.0))
    assert not bad.feasible
    eta, travel, times = newton._priced_legs(medium, line, closed, 1, bad, 2.0)
    assert travel == np.inf and times is None
    np.testing.assert_array_equal(eta, closed)


def test_defaults_depart_at_zero():
    """``solve`` and ``solve_levels`` default to departure 0: the returned ETAs start at 0."""
    sea = _sinus_sea()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=10)
    result = newton.solve(sea, st, np.zeros(11), tol_m=1e-6)
    levels, _ = newton.solve_levels(sea, st, lambda s: np.zeros(s.n_legs + 1), tol_m=1e-6,
                                    levels=[5, 10])
    for res in (result, levels):
        assert res.converged and res.station_times_s[0] == 0.0
        ev = trk.evaluate_track(sea, st, res.eta, 2)
        np.testing.assert_allclose(res.station_times_s, ev.eta_s, rtol=1e-12)


class _TimeSinus:
    """``V = (1 + 0.1·y·(1 + t/4))·(1 + 0.3·sin φ)`` (m/s): heading and time both matter."""

    def made_good(self, x, y, track, t=0.0):
        x, y, track, t = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                               for a in (x, y, track, t)))
        medium = rp.HeadingSpeedMedium(
            lambda xx, yy, hh: (1.0 + 0.1 * yy * (1.0 + t / 4.0)) * (1.0 + 0.3 * np.sin(hh)))
        return medium.made_good(x, y, track)


class _ClosesAfter:
    """A medium that answers as ``medium`` for ``calls`` calls, then is closed everywhere."""

    def __init__(self, medium, calls):
        self.medium, self.left = medium, calls

    def made_good(self, x, y, track, t=0.0):
        mg = self.medium.made_good(x, y, track, t)
        self.left -= 1
        if self.left >= 0:
            return mg
        return motion.SpeedMadeGood(ground_speed=np.zeros_like(mg.ground_speed),
                                    heading=mg.heading, water_speed=mg.water_speed,
                                    feasible=np.zeros(np.shape(mg.feasible), dtype=bool))


def test_definite_shift_first_pivot_two_stations_and_a_zero_eigenvalue():
    """Against numpy's eigenvalues: a first pivot ≤ 0, N = 3 legs, and −J = 0 (not definite)."""
    def want(ab, n):
        e = np.sqrt(ab[0, 1:] * ab[2, :-1])
        low = np.min(np.linalg.eigvalsh(np.diag(-ab[1]) + np.diag(e, 1) + np.diag(e, -1)))
        return 0.0 if low > 0.0 else 1.0 - np.cos(np.pi / n) - low

    first = np.array([[0.0, 0.2, 0.2], [0.5, -1.0, -1.0], [0.2, 0.2, 0.0]])   # −J: −0.5, 1, 1
    assert newton._definite_shift(first, 4) == pytest.approx(want(first, 4), abs=1e-12)
    assert want(first, 4) > 0.5
    two = np.array([[0.0, 0.9], [-1.0, 0.5], [0.9, 0.0]])     # −J: 1, −0.5, e = 0.9
    low = 0.25 - np.sqrt(0.75 ** 2 + 0.81)                     # (1 − 0.5)/2 − √(0.75² + e²)
    assert newton._definite_shift(two, 3) == pytest.approx(1.0 - np.cos(np.pi / 3) - low,
                                                           abs=1e-12)
    pd = np.array([[0.0, 0.3], [-1.0, -0.5], [0.3, 0.0]])     # −J: 1, 0.5, e = 0.3: definite
    assert newton._definite_shift(pd, 3) == 0.0
    zero = np.zeros((3, 1))                                   # −J = 0: shifted to 1 − cos(π/2)
    assert newton._definite_shift(zero, 2) == pytest.approx(1.0 - np.cos(np.pi / 2), rel=1e-15)


def test_damped_step_on_a_zero_residual_of_a_singular_station():
    """0/0 at one station (no RuntimeWarning): the fall-back, δ = 0."""
    np.testing.assert_array_equal(newton._damped_step(np.array([[0.0], [0.25], [0.0]]),
                                                      np.array([0.0]), 0.25), [0.0])


def test_level_legs_with_a_small_ratio():
    """``ratio`` 2: 24 legs are not above 2·12, one level; 25 are (13 > 12: ceil(25/8))."""
    assert newton.level_legs(24, ratio=2) == [24]
    assert newton.level_legs(25, ratio=2) == [4, 25]


def test_default_jacobian_step_and_band_shape():
    """``h`` defaults to ``JACOBIAN_STEP·D`` (the same band bit for bit); ``ab`` is (3, N−1)."""
    st = trk.make_stations((0.0, 0.0), (4000.0, 0.0), n_legs=10)     # D = 400 m, not 1
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    eta = 30.0 * np.sin(np.pi * st.xi / 4000.0)
    sea = rp.HeadingSpeedMedium(lambda x, y, h: 1.0 + 1e-4 * y + 0.3 * np.sin(h)
                                + 1e-8 * (x - 2000.0) * y)
    _, _, default = newton.residual_and_jacobian(sea, st, eta, 2, steps, np.zeros(11))
    _, _, explicit = newton.residual_and_jacobian(sea, st, eta, 2, steps, np.zeros(11),
                                                  h=newton.JACOBIAN_STEP * 400.0)
    _, _, other = newton.residual_and_jacobian(sea, st, eta, 2, steps, np.zeros(11),
                                               h=newton.JACOBIAN_STEP / 400.0)
    assert default.shape == (3, 9)
    np.testing.assert_array_equal(default, explicit)
    assert np.max(np.abs(other - default)) > 0.0


def test_integer_first_estimates_and_reported_frozen_indices():
    """
    A list of ints as η0 solves as the floats do; ``frozen`` indexes η (ints, empty).

    Also after ``max_iter`` = 0 and 1, and a first estimate through closed water
    has no ETAs (+inf travel time).
    """
    sea = _sinus_sea()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=10)
    ints = newton.solve(sea, st, [0] * 11, tol_m=1e-8)
    floats = newton.solve(sea, st, np.zeros(11), tol_m=1e-8)
    assert ints.converged
    np.testing.assert_array_equal(ints.eta, floats.eta)
    for max_iter in (0, 1, 40):
        res = newton.solve(sea, st, np.zeros(11), max_iter=max_iter, tol_m=1e-8)
        assert res.frozen.size == 0 and res.eta[res.frozen].size == 0
    medium = rp.linear_speed_medium(1.0)
    line = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    closed = newton.solve(medium, line, [0.0, 0.1, -2.5, 0.1, 0.0], case=1, max_iter=0)
    assert closed.travel_time_s == np.inf and closed.station_times_s is None


def test_solve_levels_hands_the_coarsest_stations_to_the_first_estimate():
    """``eta0_fn`` is called once, with the coarsest level's stations (12 legs of 30)."""
    sea = _sinus_sea()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=30)
    seen = []

    def zero(s):
        seen.append((s.n_legs, s.spacing_m))
        return np.zeros(s.n_legs + 1)

    result, _ = newton.solve_levels(sea, st, zero, tol_m=1e-6)
    assert result.converged and seen == [(12, pytest.approx(4.0 / 12, rel=1e-14))]


def test_case1_first_estimate_is_priced_at_departure_then_at_its_case1_etas():
    """A Case-1 first estimate: legs along the chord at departure, then at those ETAs."""
    sea = _TimeSinus()
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=8)
    eta0 = 0.3 * np.sin(np.pi * st.xi / 4.0)
    result = newton.solve(sea, st, eta0, case=1, max_iter=0, departure_time_s=2.0)
    first, _ = trk.leg_times(sea, st, eta0, 2.0, 1)
    t1 = 2.0 + trk.station_etas(first)
    second, _ = trk.leg_times(sea, st, eta0, 0.5 * (t1[1:] + t1[:-1]), 1)
    assert result.travel_time_s == pytest.approx(float(np.sum(second)), rel=1e-13)
    along, _ = trk.leg_times(sea, st, eta0, 2.0, 2)          # Case 2's ETAs differ
    assert abs(float(np.sum(along)) / float(np.sum(first)) - 1.0) > 1e-3


def test_a_step_that_fails_every_trial_ends_with_the_message():
    """Every trial in closed water: 30 trials, one iteration, no move, step 0 reported."""
    sea = _ClosesAfter(_sinus_sea(), 2)         # the first estimate at departure and its ETAs
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=10)
    result = newton.solve(sea, st, np.zeros(11), tol_m=1e-8)
    assert not result.converged and result.iterations == 1
    assert result.message == ('the damped step failed 30 times (no step lowers the residual '
                              'or the travel time)')
    assert result.steps == [0.0] and len(result.residuals) == 1
    np.testing.assert_array_equal(result.eta, np.zeros(11))


def test_convergence_on_a_step_below_tol_whose_residual_was_not():
    """
    A stiff station: the step below ``tol_m`` leaves |r| above it; the next check stops.

    The storm sea on 4 legs, Case 1, tol 2.5e-4 m: the 4th step is 1.7e-4 m from
    a residual of 2.9e-4 m; the 5th check finds 6e-8 m and ends (the residual
    recorded, the iteration not counted).  The answer is the relaxation's.
    """
    medium = rp.ZermeloMedium(_storm)
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=4)
    tol = 2.5e-4
    result = newton.solve(medium, st, np.zeros(5), case=1, tol_m=tol)
    assert result.converged and result.iterations == len(result.steps) == 4
    assert len(result.residuals) == 5
    assert result.steps[-1] < tol <= result.residuals[-2] and result.residuals[-1] < 1e-6
    assert result.frozen.size == 0 and result.eta[result.frozen].size == 0
    assert result.message == (
        'converged in 4 Newton iterations (largest step %.3g m, largest residual %.3g m < '
        'tol_m %.3g m)' % (result.steps[-1], result.residuals[-1], tol))
    relaxed = rlx.relax(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=4, restarts=False,
                        tol_m=1e-12)
    np.testing.assert_allclose(result.eta, relaxed.offset_m, atol=1e-6)


def test_a_newton_step_with_a_frozen_station_solves_the_reduced_system():
    """One iteration: δ = −J⁻¹ r with the frozen station's identity row and r = 0 there."""
    medium = rp.linear_speed_medium(1.0)
    st = trk.make_stations((0.0, 1.0), (4.0, 1.0), n_legs=4)
    eta0 = np.array([0.0, 0.1, -1.0, 0.1, 0.0])             # station 2 on y = 0: closed
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    r0, ok, ab = newton.residual_and_jacobian(medium, st, eta0, 1, steps, np.zeros(5))
    assert list(ok) == [True, False, True] and np.all(r0[[0, 2]] != 0.0)
    dense = np.diag(ab[1]) + np.diag(ab[0, 1:], 1) + np.diag(ab[2, :-1], -1)
    delta = np.linalg.solve(dense, -r0)
    assert delta[1] == 0.0
    result = newton.solve(medium, st, eta0, case=1, max_iter=1, max_step_m=10.0)
    assert list(result.frozen) == [2]
    np.testing.assert_allclose(result.eta[1:4], eta0[1:4] + delta, rtol=0, atol=1e-12)


def _disc_where_the_full_step_lands():
    """
    Return (open speed, stations, steps, η0, r0, Jacobian band, full step, disc).

    A heading-dependent sea on a 10-leg chord; the disc (radius D/10) is centred on the
    midpoint of the leg that moves most under the full Newton step from η0 = 0.
    """
    def speed(x, y, h):
        return 1.0 + 0.2 * y + 0.3 * (1.0 + 2.0 * y) * np.sin(h)

    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=10)
    steps = trk.FiniteDifferenceSteps.for_spacing(st.spacing_m)
    eta0 = np.zeros(11)
    r0, ok, ab = newton.residual_and_jacobian(rp.HeadingSpeedMedium(speed), st, eta0, 2,
                                              steps, np.zeros(11))
    assert ok.all()
    dense = np.diag(ab[1]) + np.diag(ab[0, 1:], 1) + np.diag(ab[2, :-1], -1)
    full = eta0.copy()
    full[1:10] += np.linalg.solve(dense, -r0)
    mid = 0.5 * (full[1:] + full[:-1])
    k = int(np.argmax(np.abs(mid)))
    centre = (0.5 * (st.xi[k] + st.xi[k + 1]), mid[k])
    radius = 0.1 * st.spacing_m
    assert radius < 0.5 * abs(mid[k])

    def closed(x, y, h):
        return np.where(np.hypot(x - centre[0], y - centre[1]) < radius, 0.0, speed(x, y, h))
    return st, steps, eta0, r0, ab, full, rp.HeadingSpeedMedium(closed)


def test_a_trial_step_into_closed_water_is_halved():
    """
    The full Newton step puts a leg into a closed disc: the step is halved, not taken.

    The disc (radius D/10) is centred on that leg's midpoint
    after the full step; the first estimate's stencils and the half step's
    legs are clear of it, so the iteration takes exactly δ/2.
    """
    st, steps, eta0, r0, ab, full, sea = _disc_where_the_full_step_lands()
    assert newton._definite_shift(ab, 10) == 0.0
    np.testing.assert_array_equal(newton.residual_and_jacobian(sea, st, eta0, 2, steps,
                                                               np.zeros(11))[0], r0)
    result = newton.solve(sea, st, eta0, case=2, max_iter=1, max_step_m=10.0, tol_m=1e-9)
    np.testing.assert_allclose(result.eta, 0.5 * full, rtol=0, atol=1e-12)
    assert np.isfinite(result.travel_time_s)
    assert result.steps == [pytest.approx(0.5 * np.max(np.abs(full)), rel=1e-9)]


def test_a_final_step_into_closed_water_is_reported_as_not_taken():
    """The finishing step (below tol_m) would enter the disc: η stays, its step is 0."""
    st, _, eta0, _, _, _, sea = _disc_where_the_full_step_lands()
    result = newton.solve(sea, st, eta0, case=2, max_iter=5)
    assert result.converged and np.array_equal(result.eta, eta0)
    assert result.steps == [0.0]
    assert 'largest step 0 m' in result.message

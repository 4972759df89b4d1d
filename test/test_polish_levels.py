# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The levels of polish.optimise_levels: which leg counts, which smoothing (issue #7 speed)."""

import numpy as np
from polish_seas import calm_crossing, gridded_sea, KINK_FRAMES, kink_problem
import pytest

from ship_routing.sea import reference_problems as rp
from ship_routing.solve import corridor, polish


@pytest.mark.parametrize('n, factors, min_legs, want', [
    (68, (16, 4, 1), 8, [17, 68]),          # 68 / 16 = 4 legs: too coarse, dropped
    (68, (16, 4, 1), 2, [4, 17, 68]),
    (80, (16, 4, 1), 8, [20, 80]),
    (4000, (16, 4, 1), 8, [250, 1000, 4000]),
    (10, (16, 4, 1), 8, [10]),              # 10 / 4 = 2 legs: the fine level alone
    (128, (16, 4, 1), 8, [8, 32, 128]),     # exactly min_legs is kept
])
def test_level_counts(n, factors, min_legs, want):
    assert polish._level_counts(n, factors, min_legs) == want


def test_default_drops_levels_below_eight_legs():
    assert polish.MIN_LEVEL_LEGS == 8
    assert polish._level_counts(68, (16, 4, 1)) == [4, 17, 68]   # the helper's own default


def _problem(n_legs=40):
    # SPEC §4 problem 2 (V = y): the optimum is a circular arc, T = 2.88727.
    prob = rp.problem(2)
    xy = np.array([prob.start_xy, prob.goal_xy], dtype=float)
    frame = corridor.CurvedFrame(xy)
    s, eta = corridor.corridor_stations(frame, xy, n_legs=n_legs)
    return prob, frame, s, eta


@pytest.mark.parametrize('smooth_levels, smoothed', [('all', [True, True]),
                                                     ('first', [True, False])])
def test_levels_reach_the_closed_form(monkeypatch, smooth_levels, smoothed):
    prob, frame, s, eta = _problem()
    seen = []
    optimise = polish.optimise

    def spy(*args, **kwargs):
        seen.append((args[2].size - 1, kwargs.get('smooth_rel') is not None))
        return optimise(*args, **kwargs)
    monkeypatch.setattr(polish, 'optimise', spy)
    out = polish.optimise_levels(prob.medium, frame, s, eta, case=1, tol_m=1e-7,
                                 smooth_rel=0.1, smooth_levels=smooth_levels, min_legs=8)
    # Levels of 10 and 40 legs: the first call of each level is optimise_levels' own (a
    # smoothed level then calls optimise twice more itself, without smooth_rel).
    outer = [seen[0]] + [seen[k] for k in range(1, len(seen)) if seen[k][0] != seen[k - 1][0]]
    assert [n for n, _ in outer] == [10, 40]
    assert [sm for _, sm in outer] == smoothed
    assert out.converged and out.s.size == 41
    # 40 legs: the polyline's excess over the arc is O(N^-2), about 1e-4 here.
    assert out.travel_time_s == pytest.approx(prob.exact_time_s, rel=5e-4)
    assert out.travel_time_s >= prob.exact_time_s * (1.0 - 1e-9)


@pytest.mark.parametrize('bad, match', [({'smooth_levels': 'some'}, 'smooth_levels'),
                                        ({'min_legs': 1}, 'min_legs'),
                                        ({'min_legs': 2.5}, 'min_legs')])
def test_bad_level_options_are_named(bad, match):
    prob, frame, s, eta = _problem()
    with pytest.raises(ValueError, match=match):
        polish.optimise_levels(prob.medium, frame, s, eta, case=1, **bad)


def test_smoothing_is_skipped_where_its_step_is_below_the_grid_scale():
    sea = gridded_sea(1000.0)
    assert polish.SMOOTH_MIN_RESOLUTION == 0.05
    assert polish._smoothing_sees_the_sea(sea, 50.0)           # 5 % of a 1 km cell
    assert not polish._smoothing_sees_the_sea(sea, 49.0)
    assert polish._smoothing_sees_the_sea(rp.problem(2).medium, 1e-9)   # analytic


@pytest.mark.parametrize('n_legs, smoothed', [(20, True), (400, False)])
def test_fine_legs_on_a_grid_skip_the_smoothing_phase(monkeypatch, n_legs, smoothed):
    # 100 km on 1 km cells: 20 legs of 5 km smooth with 0.1 x 5 km = 500 m steps (half a
    # cell), 400 legs of 250 m would use 25 m steps (2.5 % of a cell): skipped.
    sea, frame, s, eta = calm_crossing(n_legs)
    calls = []
    optimise = polish.optimise

    def spy(*args, **kwargs):
        calls.append(kwargs.get('fd_rel'))
        return optimise(*args, **kwargs)
    monkeypatch.setattr(polish, 'optimise', spy)
    out = polish.optimise(sea, frame, s, eta, smooth_rel=0.1, max_iter=3)
    assert (0.1 in calls) == smoothed
    assert out.converged
    # Calm uniform sea: the straight line at 10 kn.
    assert out.travel_time_s == pytest.approx(100e3 / (10.0 * 1852.0 / 3600.0), rel=1e-12)


def test_gain_rtol_ends_the_iteration():
    prob, frame, s, eta = _problem(20)
    full = polish.optimise(prob.medium, frame, s, eta, case=1, tol_m=1e-9)
    one = polish.optimise(prob.medium, frame, s, eta, case=1, tol_m=1e-9, gain_rtol=1.0)
    assert one.iterations == 1 and one.converged
    assert one.message == 'converged in time: a step lowered T by < gain_rtol'
    assert full.iterations > 1
    assert one.travel_time_s > full.travel_time_s


def _hessian_steps(monkeypatch):
    """Record each iteration's Hessian step ``hh`` and whether its line search cut the step."""
    events = []
    derivatives, line_search = polish._Problem.derivatives, polish._line_search

    def spy_derivatives(self, *args):
        events.append(('hh', self.hh))
        return derivatives(self, *args)

    def spy_line_search(*args):
        found = line_search(*args)
        events.append(('full', None if found is None else found[7]))
        return found
    monkeypatch.setattr(polish._Problem, 'derivatives', spy_derivatives)
    monkeypatch.setattr(polish, '_line_search', spy_line_search)
    return events


def _exact_cuts(events):
    """Return (hh after, wide hh) for every cut step taken with the exact Hessian."""
    wide = events[0][1]
    found, out, hh = [], [], wide
    for kind, value in events:
        if kind == 'hh':
            if found and found[-1] is False and hh < wide:
                out.append(value)
            hh, found = value, []
        else:
            found.append(value)
    return out, wide


@pytest.mark.parametrize('back', [True, False])
def test_a_cut_step_with_the_exact_hessian_backs_off_to_the_wide_one(monkeypatch, back):
    # The exact curvature at a kink is that of the legs' lengths only: Newton with it
    # overshoots across the kink and its step is cut; the next step takes the wide
    # Hessian, which sees the kink.  Which iterations are cut depends on round-off (a
    # chaotic path), so the rule is checked at every cut of twelve frames, and the ends
    # reached are bounds, not one path's digits.
    monkeypatch.setattr(polish, 'HESS_BACKOFF', back)
    events = _hessian_steps(monkeypatch)
    after, errors = [], []
    for peak, n_legs in KINK_FRAMES:
        medium, frame, s, eta = kink_problem(peak, n_legs)
        events.clear()
        out = polish.optimise(medium, frame, s, eta, case=1, tol_m=1e-6, max_iter=50)
        cuts, wide = _exact_cuts(events)
        after += [hh == wide for hh in cuts]
        errors.append(out.travel_time_s - 4.0)
    assert len(after) >= 5                      # the frames do cut exact steps
    assert all(after) if back else not any(after)
    # Without the smoothing phase Newton ends near the kink, never below the optimum.
    assert -1e-12 < min(errors) and max(errors) < 2e-2


def test_smoothing_then_exact_phase_converges_on_the_kink():
    medium, frame, s, eta = kink_problem()
    out = polish.optimise(medium, frame, s, eta, case=1, tol_m=1e-6, smooth_rel=0.1)
    assert out.converged
    assert 0.0 <= out.travel_time_s - 4.0 < 1e-5
    assert np.max(np.abs(out.xy[:, 1] - 0.3)) < 1e-5


def test_linear_stop_ends_a_phase_whose_steps_shrink_slowly():
    medium, frame, s, eta = kink_problem()
    out = polish.optimise(medium, frame, s, eta, case=1, tol_m=1e-6, linear_stop=0.0)
    assert out.message == 'stopped: the steps shrink only linearly'
    assert out.iterations == polish.LINEAR_STEPS + 1
    assert polish.SMOOTH_LINEAR_RATIO == 0.6 and polish.LINEAR_STEPS == 4


def _spy_quadratures(monkeypatch):
    seen = []
    optimise = polish.optimise

    def spy(*args, **kwargs):
        seen.append(kwargs.get('quadrature', 3))
        return optimise(*args, **kwargs)
    monkeypatch.setattr(polish, 'optimise', spy)
    return seen


@pytest.mark.parametrize('n_legs, final', [(10, True), (200, False)])
def test_final_quadrature_where_legs_span_cells(monkeypatch, n_legs, final):
    # 100 km on 1 km cells: 10 legs of 10 km cross ten cells each (polished again with 6
    # points), 200 legs of 500 m lie within one (not).
    sea, frame, s, eta = calm_crossing(n_legs)
    seen = _spy_quadratures(monkeypatch)
    out = polish.optimise_levels(sea, frame, s, eta, final_quadrature=6, min_legs=4)
    assert (6 in seen) == final and seen.count(6) <= 1
    assert out.travel_time_s == pytest.approx(100e3 / (10.0 * 1852.0 / 3600.0), rel=1e-12)


def test_no_final_quadrature_on_an_analytic_sea(monkeypatch):
    prob, frame, s, eta = _problem(20)
    seen = _spy_quadratures(monkeypatch)
    polish.optimise_levels(prob.medium, frame, s, eta, case=1, final_quadrature=6)
    assert 6 not in seen


def test_final_quadrature_prices_a_storm_sea_closer_to_sailed():
    # A random storm sea on a 20 n mi grid, 60 n mi legs: legs near a storm's eye see the
    # wave direction turn fast, and Gauss-Legendre converges slowly there (3 points: 8e-5
    # of T off the legs sailed to 1e-6; 8 points: 1e-5).  The final 8-point polish is
    # priced within 2e-5 of the legs as sailed.
    from ship_routing.sea import motion, speed_models, synthetic
    from ship_routing.solve import voyage
    waves, currents = synthetic.storm_sea(3)
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'), waves, currents)
    xy = np.array([synthetic.START_XY, synthetic.GOAL_XY], dtype=float)
    frame = corridor.CurvedFrame(xy)
    s, eta = corridor.corridor_stations(frame, xy, spacing_m=60 * 1852.0)
    out = polish.optimise_levels(sea, frame, s, eta, smooth_rel=0.1, final_quadrature=8)
    sailed = voyage.sail(sea, out.xy).travel_time_s
    q3 = polish.travel_time(sea, frame, out.s, out.eta, quadrature=3)[0]
    assert abs(out.travel_time_s / sailed - 1.0) < 2e-5
    assert abs(q3 / sailed - 1.0) > 5e-5


def test_coarse_levels_run_only_the_smoothing_phase(monkeypatch):
    # A coarse level is a first estimate: its smoothing phase alone (exact=False), the
    # finest level both phases; the answer still reaches problem 2's closed form.
    prob, frame, s, eta = _problem(40)
    seen = []
    optimise = polish.optimise

    def spy(*args, **kwargs):
        seen.append((args[2].size - 1, kwargs.get('fd_rel'), kwargs.get('exact', True)))
        return optimise(*args, **kwargs)
    monkeypatch.setattr(polish, 'optimise', spy)
    out = polish.optimise_levels(prob.medium, frame, s, eta, case=1, tol_m=1e-7,
                                 smooth_rel=0.1, min_legs=8)
    assert polish.COARSE_EXACT is False
    assert [(n, fd) for n, fd, _ in seen] == [(10, None), (10, 0.1), (40, None), (40, 0.1),
                                              (40, polish.FD_REL)]
    assert seen[0][2] is False and seen[2][2] is True
    assert out.travel_time_s == pytest.approx(prob.exact_time_s, rel=5e-4)


def test_gain_rtol_reaches_the_exact_phase():
    # With smooth_rel the exact phase after the smoothing one stops on gain_rtol too (the
    # planner's EXACT_GAIN_RTOL): gain_rtol = 1 lets it take exactly one step.
    medium, frame, s, eta = kink_problem()
    rough = polish.optimise(medium, frame, s, eta, case=1, tol_m=1e-6, smooth_rel=0.1,
                            exact=False)
    out = polish.optimise(medium, frame, s, eta, case=1, tol_m=1e-6, smooth_rel=0.1,
                          gain_rtol=1.0)
    assert out.message == 'converged in time: a step lowered T by < gain_rtol'
    assert out.iterations == rough.iterations + 1
    assert 0.0 < out.travel_time_s - 4.0 < rough.travel_time_s - 4.0


def test_a_start_already_priced_is_not_priced_again(monkeypatch):
    """optimise(first=(T, τ, ETAs)) takes the start's price as given: one price fewer."""
    medium, frame, s, eta = kink_problem()
    priced = []
    evaluate = polish._Problem.evaluate

    def counted(self, *args, **kwargs):
        priced.append(self.n)
        return evaluate(self, *args, **kwargs)
    monkeypatch.setattr(polish._Problem, 'evaluate', counted)
    plain = polish.optimise(medium, frame, s, eta, case=1, max_iter=4)
    n_plain = len(priced)
    known = polish.travel_time(medium, frame, s, eta, case=1)
    priced.clear()
    given = polish.optimise(medium, frame, s, eta, case=1, max_iter=4, first=known)
    assert len(priced) == n_plain - 1
    np.testing.assert_array_equal(given.eta, plain.eta)
    assert given.travel_time_s == plain.travel_time_s


def test_final_quadrature_skipped_only_where_its_price_agrees(monkeypatch):
    # With final_agree_rtol the 6-point polish runs only where the 6-point price of the
    # 3-point answer differs from its T by more than that: on the calm grid both rules
    # price a leg exactly (one pricing of the answer, no polish; the same route and T as
    # without the last polish); with a negative tolerance (never agreeing) it runs as ever.
    sea, frame, s, eta = calm_crossing(10)
    seen = _spy_quadratures(monkeypatch)
    out = polish.optimise_levels(sea, frame, s, eta, final_quadrature=6, min_legs=4,
                                 final_agree_rtol=polish.FINAL_AGREE_RTOL)
    assert 6 not in seen
    plain = polish.optimise_levels(sea, frame, s, eta, min_legs=4)
    np.testing.assert_array_equal(out.eta, plain.eta)
    assert out.travel_time_s == plain.travel_time_s
    assert out.travel_time_s == pytest.approx(100e3 / (10.0 * 1852.0 / 3600.0), rel=1e-12)
    seen.clear()
    polish.optimise_levels(sea, frame, s, eta, final_quadrature=6, min_legs=4,
                           final_agree_rtol=-1.0)
    assert seen.count(6) == 1


def test_final_quadrature_kept_where_the_storm_makes_the_prices_differ():
    # The storm sea of the test above: the 3-point price is 5e-5 of T off the sailed one,
    # so the 8-point polish runs under final_agree_rtol too (priced within 2e-5 of sailed).
    from ship_routing.sea import motion, speed_models, synthetic
    from ship_routing.solve import voyage
    waves, currents = synthetic.storm_sea(3)
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'), waves, currents)
    xy = np.array([synthetic.START_XY, synthetic.GOAL_XY], dtype=float)
    frame = corridor.CurvedFrame(xy)
    s, eta = corridor.corridor_stations(frame, xy, spacing_m=60 * 1852.0)
    out = polish.optimise_levels(sea, frame, s, eta, smooth_rel=0.1, final_quadrature=8,
                                 final_agree_rtol=polish.FINAL_AGREE_RTOL)
    sailed = voyage.sail(sea, out.xy).travel_time_s
    assert abs(out.travel_time_s / sailed - 1.0) < 2e-5

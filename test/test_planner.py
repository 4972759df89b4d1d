# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The planner returns the best of every start, fast and coarse to fine (issues #4, #7)."""

import functools

import numpy as np
import pytest

from ship_routing.sea import hamilton_sea
from ship_routing.sea import motion
from ship_routing.sea import reference_problems as rp
from ship_routing.sea import speed_models
from ship_routing.solve import planner
from ship_routing.solve import relaxation as rlx
from ship_routing.solve import track as trk
from ship_routing.solve.route import Route

#: Issue #4's planner on the chord frame (method='newton'), the subject of these tests.
plan_newton = functools.partial(planner.plan_route, method='newton')


def _storm(x, y):
    """Speed 1 with a slow hump centred just north of the chord (0, 0) -> (4, 0)."""
    return 1.0 - 0.6 * np.exp(-((x - 2.0) ** 2 + (y - 0.15) ** 2) / 0.5 ** 2)


def test_two_minima_the_planner_returns_the_better_side():
    medium = rp.ZermeloMedium(_storm)
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=40)
    north = 0.8 * np.sin(np.pi * st.xi / 4.0)
    # The thesis' relaxation from the north-side estimate stays north ...
    relaxed = rlx.relax(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=40, initial=north,
                        restarts=False, tol_m=1e-6)
    assert relaxed.converged and relaxed.max_displacement_m > 0.5
    south = rlx.relax(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=40, initial=-north,
                      restarts=False, tol_m=1e-6)
    assert south.max_displacement_m < -0.4
    # ... a few per cent slower than the south side.
    assert 1.03 < relaxed.travel_time_s / south.travel_time_s < 1.08
    route = plan_newton(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=40,
                        initial=north, tol_m=1e-6)
    assert isinstance(route, Route) and route.converged
    assert route.max_displacement_m < -0.4
    assert route.travel_time_s == pytest.approx(south.travel_time_s, rel=1e-7)
    assert route.starts['initial'] == pytest.approx(relaxed.travel_time_s, rel=1e-7)
    assert route.travel_time_s == min(route.starts.values())
    # The great circle start goes south, as the relaxation from it does (repelled from
    # the storm's saddle); the north start stays north.
    gc = rlx.relax(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=40, restarts=False,
                   tol_m=1e-6)
    assert route.starts['great_circle'] == pytest.approx(gc.travel_time_s, rel=1e-7)
    assert route.options['best_start'] != 'initial' and route.best_start != 'initial'
    assert set(route.starts) == {'great_circle', 'initial', 'lattice', 'port', 'starboard'}
    assert 'initial +' in route.message and route.method == 'newton'


def test_without_global_search_or_restarts_only_the_first_estimates_are_solved():
    medium = rp.ZermeloMedium(_storm)
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=40)
    north = 0.8 * np.sin(np.pi * st.xi / 4.0)
    route = plan_newton(medium, (0.0, 0.0), (4.0, 0.0), case=1, n_legs=40,
                        initial=north[1:-1], restarts=False, global_search=False,
                        coarse_to_fine=False, tol_m=1e-6)
    assert set(route.starts) == {'great_circle', 'initial'}
    assert route.starts['initial'] > 1.03 * route.starts['great_circle']   # north: local
    assert route.options['best_start'] == 'great_circle'


@pytest.mark.parametrize('number', [2, 4])
def test_fast_and_relaxation_methods_agree(number):
    pr = rp.problem(number)
    kwargs = {'case': pr.case, 'n_legs': 32, 'tol_m': 1e-9, 'restarts': False,
              'global_search': False}
    fast = plan_newton(pr.medium, pr.start_xy, pr.goal_xy, **kwargs)
    slow = plan_newton(pr.medium, pr.start_xy, pr.goal_xy, method='relaxation',
                       **kwargs)
    assert fast.converged and slow.converged
    assert slow.method.startswith('relaxation')
    assert abs(fast.travel_time_s / slow.travel_time_s - 1.0) < 1e-6
    np.testing.assert_allclose(fast.offset_m, slow.offset_m, atol=1e-7)
    assert fast.sweeps < slow.sweeps / 5


def test_refinement_converges_at_second_order_on_problem_2():
    pr = rp.problem(2)
    errors = []
    for legs in (16, 32, 64):
        route = plan_newton(pr.medium, pr.start_xy, pr.goal_xy, case=1, n_legs=legs,
                            tol_m=1e-10, restarts=False, global_search=False)
        assert route.converged
        errors.append(abs(route.travel_time_s - pr.exact_time_s))
    order = np.log(errors[0] / errors[2]) / np.log(4.0)
    assert 1.8 < order < 2.2
    assert errors[-1] < 5e-4


def test_fine_spacing_coarse_to_fine_matches_a_direct_solve():
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'),
                     waves=hamilton_sea.HamiltonSea(10.0))
    kwargs = {'case': 2, 'n_legs': 480, 'restarts': False}
    c2f = plan_newton(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, **kwargs)
    assert c2f.converged and 'lattice' in c2f.starts and c2f.n_legs == 480
    relaxed = rlx.relax(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2, n_legs=80,
                        restarts=False)
    # Same answer as the 80-station relaxation within its discretisation error.
    assert abs(c2f.travel_time_s / relaxed.travel_time_s - 1.0) < 1e-4
    assert c2f.max_displacement_m == pytest.approx(relaxed.max_displacement_m, rel=0.05)


def test_route_is_a_drop_in_for_relax():
    pr = rp.problem(1)
    route = plan_newton(pr.medium, pr.start_xy, pr.goal_xy, case=1, n_legs=10)
    ref = rlx.relax(pr.medium, pr.start_xy, pr.goal_xy, case=1, n_legs=10)
    assert route.keys() == ref.keys()
    assert route.travel_time_s == pytest.approx(5.0, rel=1e-12)
    assert route.xy.shape == (11, 2) and route.eta_s[-1] == route.travel_time_s
    assert route.time_saved_s == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize('kwargs, name', [({'method': 'gradient'}, 'method'),
                                          ({'case': 0}, 'case'),
                                          ({'tol_m': 0.0}, 'tol_m'),
                                          ({'max_iter': 0}, 'max_iter'),
                                          ({'initial': np.ones(7)}, 'initial'),
                                          ({'fd_step': 2.0}, 'fd_step'),
                                          ({'lattice_options': {'n_offsets': 4}},
                                           'n_offsets')])
def test_bad_input_is_named(kwargs, name):
    with pytest.raises(ValueError, match=name):
        plan_newton(rp.uniform_medium(1.0), (0.0, 0.0), (1.0, 0.0), n_legs=4, **kwargs)


def test_a_winner_that_did_not_converge_is_polished():
    pr = rp.problem(2)
    kwargs = {'case': 1, 'n_legs': 32, 'tol_m': 1e-9, 'restarts': False,
              'global_search': False, 'coarse_to_fine': False}
    # Three Newton iterations from the great circle do not converge; six more do.
    route = plan_newton(pr.medium, pr.start_xy, pr.goal_xy, max_iter=3, **kwargs)
    assert route.converged and route.success and 'polished: converged' in route.message
    assert route.best_start == route.options['best_start'] == 'great_circle'
    assert route.start_sweeps['great_circle'] > 3
    reference = plan_newton(pr.medium, pr.start_xy, pr.goal_xy, **kwargs)
    assert reference.converged and 'polished' not in reference.message
    assert route.travel_time_s == pytest.approx(reference.travel_time_s, rel=1e-12)


def test_n_legs_keeps_the_global_search_start():
    # Hamilton's sea at 20 ft, Case 2, 80 legs: the graph route is longer than the chord, so
    # resampled at the chord's spacing it had more than 80 pieces and was dropped; in N
    # pieces of its own length it is polished (and wins: the great circle's first estimate
    # runs through the storm).
    sea = motion.Sea(hamilton_sea.benchmark_ship(2), hamilton_sea.HamiltonSea(hmax_ft=20.0))
    route = planner.plan_route(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2,
                               n_legs=80)
    assert 'graph' in route.starts and 'graph start skipped' not in route.message
    assert route.best_start == 'graph' and route.n_legs == 80 and route.success
    # No slower than the chord solver of issue #4 on the same 80 legs (271.381 h), and
    # within its discretisation of it (the sailed ETAs, not a model's).
    chord = planner.plan_route(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2,
                               n_legs=80, method='newton')
    assert route.travel_time_s <= chord.travel_time_s * (1.0 + 1e-6)
    assert route.travel_time_s == pytest.approx(chord.travel_time_s, rel=1e-4)


def test_great_circle_time_is_the_chord_sailed_whatever_the_legs():
    # The great circle is one chart line at one course: its reported time is that line
    # sailed (voyage.sail integrates it to 1e-6), the same as sailing it in the N legs.
    from ship_routing.solve import voyage
    sea = motion.Sea(hamilton_sea.benchmark_ship(2), hamilton_sea.HamiltonSea(hmax_ft=20.0))
    start, goal = np.array(hamilton_sea.START_XY), np.array(hamilton_sea.GOAL_XY)
    route = planner.plan_route(sea, start, goal, case=2, n_legs=40)
    legs40 = np.column_stack([np.linspace(start[k], goal[k], 41) for k in (0, 1)])
    sailed = voyage.sail(sea, legs40, case=2).travel_time_s
    assert route.great_circle_time_s == pytest.approx(sailed, rel=3e-6)
    assert route.great_circle_time_s > route.travel_time_s * 1.4     # through the storm


def test_the_polish_stops_on_a_tiny_gain_and_a_static_sea_is_sailed_without_probe(spy):
    # The planner's polish stops when a step gains < 1e-7 of T (polish.EXACT_GAIN_RTOL) and
    # a sea that provably does not change is sailed with static=True (no time probe).
    from ship_routing.solve import polish, voyage
    levels = spy(polish, 'optimise_levels')
    sailed = spy(voyage, 'sail')
    sea = motion.Sea(hamilton_sea.benchmark_ship(2), hamilton_sea.HamiltonSea(hmax_ft=20.0))
    route = planner.plan_route(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2,
                               n_legs=20)
    assert polish.EXACT_GAIN_RTOL == 1e-7
    assert levels and all(c.kwargs.get('gain_rtol') == 1e-7 for c in levels)
    assert [c.kwargs.get('static') for c in sailed] == [True, True] and route.success
    # A medium that says it changes with time is left to the integrator to judge.
    sailed.clear()
    prob = rp.problem(2)

    class Changing:
        time_dependent = True

        def made_good(self, *args):
            return prob.medium.made_good(*args)
    route = planner.plan_route(Changing(), prob.start_xy, prob.goal_xy, case=1, n_legs=10)
    assert [c.kwargs.get('static') for c in sailed] == [None, None] and route.success


def test_a_great_circle_far_slower_is_not_given_a_corridor(spy):
    # Hamilton's sea at 20 ft: the great circle runs through the storm, 52 % slower than
    # the graph's first estimate; its sailed time says so, and its corridor (frame,
    # stations, first price) is never built: one CurvedFrame, the graph start's.
    from ship_routing.solve import corridor
    frames = spy(corridor, 'CurvedFrame')
    sea = motion.Sea(hamilton_sea.benchmark_ship(2), hamilton_sea.HamiltonSea(hmax_ft=20.0))
    route = planner.plan_route(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2,
                               n_legs=80)
    assert len(frames) == 1 and list(route.starts) == ['graph']
    assert 'great_circle start not polished: first estimate +52.' in route.message
    assert route.great_circle_time_s / route.travel_time_s == pytest.approx(1.5306, abs=1e-3)


def test_a_published_leg_that_cannot_be_sailed_closes_the_route_from_there(monkeypatch, spy):
    # The winner is sailed without the integrator's dense check (dense_check=False) because
    # segments_sailable checks every leg right after; a leg it refuses makes the route
    # infeasible and every ETA after that leg +inf, as the integrator would mark them.
    from ship_routing.solve import legs, voyage
    sailed = spy(voyage, 'sail')
    sea = motion.Sea(hamilton_sea.benchmark_ship(2), hamilton_sea.HamiltonSea(hmax_ft=20.0))
    good = planner.plan_route(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2,
                              n_legs=20)
    assert [c.kwargs.get('dense_check', True) for c in sailed] == [True, False]
    assert good.feasible and np.isfinite(good.eta_s).all()

    def refuse_leg_7(sea_, ax, *args, **kwargs):
        ok = legs.segments_sailable(sea_, ax, *args, **kwargs)
        if np.ndim(args[3]) == 1:               # the winner's check (at each leg's ETA)
            ok = ok.copy()
            ok[7] = False
        return ok
    # Only the planner's own check refuses (the optimiser's checks stay as they are).
    from types import SimpleNamespace
    proxy = {name: getattr(legs, name) for name in dir(legs) if not name.startswith('__')}
    proxy['segments_sailable'] = refuse_leg_7
    monkeypatch.setattr(planner, 'legs', SimpleNamespace(**proxy))
    bad = planner.plan_route(sea, hamilton_sea.START_XY, hamilton_sea.GOAL_XY, case=2,
                             n_legs=20)
    assert not bad.feasible and not bad.success and bad.travel_time_s == float('inf')
    np.testing.assert_array_equal(bad.eta_s[:8], good.eta_s[:8])
    assert np.isinf(bad.eta_s[8:]).all()

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The corridor optimiser: adjoint gradient, closed forms, land as a hard constraint."""

import numpy as np
from polish_seas import chord, island_sea, RampCurrent, SmoothCurrent, SmoothWaves
import pytest
from scipy.optimize import brentq, fsolve

from ship_routing.sea import motion
from ship_routing.sea import reference_problems as rp
from ship_routing.sea import speed_models
from ship_routing.sea.fields import LandMask, WaveSample
from ship_routing.solve import legs, polish
from ship_routing.solve.corridor import corridor_stations, CurvedFrame


def _travel_time_by_legs(sea, frame, s, eta, departure, quadrature, case=2):
    """Brute force: sail the legs one after the other, each τ by bisection."""
    u, w = np.polynomial.legendre.leggauss(quadrature)
    u, w = 0.5 * (u + 1.0), 0.5 * w
    x, y = frame.to_chart(s, eta)
    t = departure
    for i in range(len(s) - 1):
        a, b = np.array([x[i], y[i]]), np.array([x[i + 1], y[i + 1]])
        d = b - a
        length, phi = np.hypot(*d), np.arctan2(d[1], d[0])
        q = a + np.outer(u, d)

        def residual(tau):
            mg = sea.made_good(q[:, 0], q[:, 1], phi, t + u * tau)
            return tau - length * np.sum(w / mg.ground_speed)
        t0 = length * np.sum(w / sea.made_good(q[:, 0], q[:, 1], phi, t).ground_speed)
        t += brentq(residual, 0.5 * t0, 2.0 * t0, xtol=1e-12, rtol=1e-15)
    return t - departure


def test_travel_time_is_the_legs_sailed_one_after_another():
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'), waves=SmoothWaves(),
                     currents=SmoothCurrent())
    frame, s, _ = chord((0.0, 0.0), (200e3, 50e3), 12)
    eta = 15e3 * np.sin(np.pi * s / frame.length_m)
    total, tau, etas = polish.travel_time(sea, frame, s, eta, departure_time_s=4e3)
    assert total == pytest.approx(_travel_time_by_legs(sea, frame, s, eta, 4e3, 3),
                                  rel=1e-11)
    assert etas[-1] == total and np.sum(tau) == pytest.approx(total, rel=1e-14)
    # The sea does change: departing later changes the answer.
    later, _, _ = polish.travel_time(sea, frame, s, eta, departure_time_s=9e3)
    assert abs(later - total) > 1.0


@pytest.mark.parametrize('case', [1, 2])
def test_adjoint_gradient_matches_finite_differences_in_a_changing_sea(case):
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'), waves=SmoothWaves(),
                     currents=SmoothCurrent())
    frame = CurvedFrame([(0.0, 0.0), (60e3, 40e3), (200e3, 50e3)])
    s = np.linspace(0.0, frame.length_m, 17)
    eta = 4e3 * np.sin(3.0 * np.pi * s / frame.length_m)
    total, grad = polish.travel_time_gradient(sea, frame, s, eta, case=case,
                                              departure_time_s=2e3)
    h = 1.0
    fd = np.zeros_like(eta)
    for k in range(1, len(s) - 1):
        e = eta.copy()
        e[k] += h
        up = polish.travel_time(sea, frame, s, e, case=case, departure_time_s=2e3)[0]
        e[k] -= 2.0 * h
        down = polish.travel_time(sea, frame, s, e, case=case, departure_time_s=2e3)[0]
        fd[k] = (up - down) / (2.0 * h)
    scale = np.max(np.abs(fd))
    assert np.max(np.abs(grad[1:-1] - fd[1:-1])) < 1e-6 * scale
    # Without the backward pass (μ = 1, ETAs frozen) the gradient is measurably wrong.
    frozen = polish.travel_time_gradient(sea, frame, s, eta, case=case, departure_time_s=2e3,
                                         time_dependent=False)[1]
    assert np.max(np.abs(frozen[1:-1] - fd[1:-1])) > 1e-3 * scale


def _orders(errors):
    errors = np.asarray(errors)
    return np.log2(errors[:-1] / errors[1:])


@pytest.mark.parametrize('number', [2, 4])
def test_reference_problems_converge_at_second_order(number):
    prob = rp.problem(number)
    errors = []
    for n in (10, 20, 40):
        frame, s, eta0 = chord(prob.start_xy, prob.goal_xy, n)
        res = polish.optimise(prob.medium, frame, s, eta0, case=prob.case, tol_m=1e-10)
        assert res.converged and res.feasible and res.iterations < 15
        errors.append(abs(res.travel_time_s - prob.exact_time_s))
    assert np.all((1.8 < _orders(errors)) & (_orders(errors) < 2.2)), errors
    assert errors[-1] < 1e-3


def test_static_newton_converges_quadratically():
    prob = rp.problem(4)
    frame, s, eta0 = chord(prob.start_xy, prob.goal_xy, 40)
    res = polish.optimise(prob.medium, frame, s, eta0, tol_m=1e-11)
    steps = np.asarray(res.steps_m)
    assert res.converged and steps.size <= 8
    # The last full steps: each about the square of the one before (relative to O(1)).
    tail = steps[-4:]
    assert np.all(tail[1:] < 100.0 * tail[:-1] ** 2 + 1e-12), steps
    assert tail[-1] < 1e-9 and tail[-2] < 1e-4


def _zermelo_exact(speed, shear, goal):
    """Shoot SPEC §4 problem 4's closed form to ``goal``: return (tan θ0, T)."""
    def end(q):
        tau0, total = q
        tau = tau0 - shear * total
        area = (lambda r: 0.5 * (r * np.hypot(1.0, r) + np.arcsinh(r)))
        sec0 = np.hypot(1.0, tau0)
        # y = (V/s)(sec θ0 − sec θ) (V sec θ + s y constant); x = ∫ (V cos θ + s y) dt.
        x = speed / shear * (np.arcsinh(tau0) - np.arcsinh(tau) + area(tau) - area(tau0)) \
            + speed * sec0 * total
        y = speed / shear * (sec0 - np.hypot(1.0, tau))
        return [x - goal[0], y - goal[1]]
    sol = fsolve(end, (0.5, np.hypot(*goal) / speed), xtol=1e-14)
    assert np.max(np.abs(end(sol))) < 1e-12
    return sol


def test_zermelo_shear_to_an_off_axis_goal():
    # u = 0.8·y, V = 1, (0, 0) -> (3, -1): the route climbs into the fair current.
    medium = rp.shear_current_medium(1.0, 0.8)
    goal = (3.0, -1.0)
    tau0, exact = _zermelo_exact(1.0, 0.8, goal)
    assert exact < 3.66 and tau0 > 0.9
    errors = []
    for n in (60, 120):
        frame, s, eta0 = chord((0.0, 0.0), goal, n)
        res = polish.optimise(medium, frame, s, eta0, case=2, tol_m=1e-9)
        assert res.converged and res.feasible
        assert exact < res.travel_time_s < exact + 0.02
        # Near the goal the optimum sails back against the foul current (dx/dt < 0):
        # not a graph over the chord, so re-frame on the route's own corridor.
        own = CurvedFrame(res.xy)
        s_own, eta_own = own.from_chart(res.xy[:, 0], res.xy[:, 1])
        s2 = np.linspace(0.0, own.length_m, n + 1)
        res2 = polish.optimise(medium, own, s2, np.interp(s2, s_own, eta_own), case=2,
                               tol_m=1e-9)
        assert res2.converged and res2.travel_time_s < res.travel_time_s
        errors.append(res2.travel_time_s - exact)
    assert np.all(np.asarray(errors) > 0.0)
    assert 1.8 < _orders(errors)[0] < 2.2
    assert errors[0] < 2.0 / 60 ** 2


def test_a_current_that_reverses_in_time():
    # V = 5 m/s east across 100 km; a uniform cross current v = c (t − t*)/τ.
    ramp = RampCurrent(c=1.5, t_star=1.4e4, tau=1.0e4)
    sea = motion.Sea(speed_models.ConstantSpeed(5.0 / 0.514444), currents=ramp)
    speed, dep, dist = sea.ship.calm_speed_ms, 3e3, 100e3

    def gap(total):   # constant heading is optimal: |d − ∫w| = V T
        return np.hypot(dist, -ramp.drift(dep, dep + total)) - speed * total
    exact = brentq(gap, 1e3, 4e4, xtol=1e-12)
    straight = _travel_time_by_legs(sea, *chord((0.0, 0.0), (dist, 0.0), 64), dep, 3)
    assert straight > exact + 20.0          # a real saving to find
    errors = []
    for n in (16, 32, 64):
        frame, s, eta0 = chord((0.0, 0.0), (dist, 0.0), n)
        res = polish.optimise(sea, frame, s, eta0, departure_time_s=dep, tol_m=1e-3)
        assert res.converged and res.feasible
        errors.append(res.travel_time_s - exact)
    assert np.all(np.asarray(errors) > 0.0) and errors[-1] < 0.1
    assert np.all((1.8 < _orders(errors)) & (_orders(errors) < 2.2)), errors


@pytest.mark.parametrize('curved', [False, True])
def test_an_island_on_the_chord_stays_a_hard_constraint(curved):
    sea = island_sea()
    start, goal = (0.0, 0.0), (200e3, 0.0)
    detour = np.array([start, (60e3, -30e3), (140e3, -30e3), goal])
    frame = CurvedFrame(detour if curved else [start, goal])
    s, eta0 = corridor_stations(frame, detour, spacing_m=5e3)
    first, _, _ = polish.travel_time(sea, frame, s, eta0)
    res = polish.optimise(sea, frame, s, eta0, tol_m=1.0, step_m=100.0)
    assert res.feasible
    assert np.all(legs.segments_navigable(sea, res.xy[:-1, 0], res.xy[:-1, 1], res.xy[1:, 0],
                                          res.xy[1:, 1], step_m=50.0))
    assert res.travel_time_s < first - 60.0
    # The straight chord through the island is not navigable.
    assert not legs.segments_navigable(sea, 0.0, 0.0, 200e3, 0.0, step_m=100.0)[0]
    # Pressed against the coast: some stations were held, the rest converged close to
    # the shortest way round the disc (tangents and the arc), at 12 kn.
    a = np.hypot(100e3, 5e3)
    shortest = 2.0 * (np.sqrt(a * a - 25e3 ** 2)
                      + 25e3 * (np.pi / 2 - np.arccos(25e3 / a) - np.arctan2(5e3, 100e3)))
    assert res.travel_time_s == pytest.approx(shortest / sea.ship.calm_speed_ms, rel=5e-3)


def test_levels_round_an_island_stay_navigable():
    # Coarse levels whose chords would cut the island keep the fine stations there.
    sea = island_sea()
    start, goal = (0.0, 0.0), (200e3, 0.0)
    detour = np.array([start, (60e3, -30e3), (140e3, -30e3), goal])
    frame = CurvedFrame([start, goal])
    s, eta0 = corridor_stations(frame, detour, spacing_m=1e3)
    res = polish.optimise_levels(sea, frame, s, eta0, tol_m=1.0, step_m=100.0)
    assert res.feasible and res.s.size == s.size
    assert np.all(legs.segments_navigable(sea, res.xy[:-1, 0], res.xy[:-1, 1], res.xy[1:, 0],
                                          res.xy[1:, 1], step_m=50.0))
    a = np.hypot(100e3, 5e3)
    shortest = 2.0 * (np.sqrt(a * a - 25e3 ** 2)
                      + 25e3 * (np.pi / 2 - np.arccos(25e3 / a) - np.arctan2(5e3, 100e3)))
    assert res.travel_time_s == pytest.approx(shortest / sea.ship.calm_speed_ms, rel=2e-3)


def test_first_estimate_across_land_is_refused():
    sea = island_sea()
    frame, s, eta0 = chord((0.0, 0.0), (200e3, 0.0), 20)
    res = polish.optimise(sea, frame, s, eta0, step_m=100.0)
    assert not res.feasible and not res.converged and 'not navigable' in res.message


class _ClearingStorm:
    """No sea state (a sea over the hard limit) within 25 km of (50, 0) km until 1 h."""

    t = np.arange(9) * 3600.0

    def sample(self, x, y, t=0.0):
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        hs = np.where((np.hypot(x - 50e3, y) < 25e3) & (t < 3600.0), np.nan, 1.0)
        return WaveSample(hs, np.ones_like(hs), np.zeros_like(hs), None)


def test_water_closed_at_the_departure_but_open_on_arrival_is_sailed():
    # 100 km east at 10 kn: the chord enters the storm's disc (25 km) at 1.35 h, after it
    # cleared (1 h). Priced all at the departure the first estimate was refused; sailed
    # leg after leg it is the chord at full speed, T = D / V.
    sea = motion.Sea(speed_models.ConstantSpeed(10.0), waves=_ClearingStorm())
    frame, s, eta = chord((0.0, 0.0), (100e3, 0.0), 40)
    out = polish.optimise(sea, frame, s, eta, case=2, tol_m=1.0)
    assert out.travel_time_s == pytest.approx(100e3 / (10.0 * 1852.0 / 3600.0), rel=1e-9)
    assert out.message != '' and 'not navigable' not in out.message
    # Leaving at the departure into a storm still there: refused, naming the legs.
    late = polish.optimise(sea, frame, s, eta, case=2, tol_m=1.0, departure_time_s=-4000.0)
    assert 'first estimate not navigable' in late.message


def test_cancel_raises():
    prob = rp.problem(4)
    frame, s, eta0 = chord(prob.start_xy, prob.goal_xy, 10)
    with pytest.raises(polish.PolishCancelled):
        polish.optimise(prob.medium, frame, s, eta0, cancel=lambda: True)


def test_levels_reach_the_single_level_answer():
    prob = rp.problem(2)
    frame, s, eta0 = chord(prob.start_xy, prob.goal_xy, 64)
    one = polish.optimise(prob.medium, frame, s, eta0, case=1, tol_m=1e-9)
    lev = polish.optimise_levels(prob.medium, frame, s, eta0, case=1, tol_m=1e-9)
    assert lev.converged and lev.s.size == 65
    assert lev.travel_time_s == pytest.approx(one.travel_time_s, rel=1e-12)
    assert np.max(np.abs(lev.eta - one.eta)) < 1e-6


def test_result_fields_in_si():
    prob = rp.problem(4)
    frame, s, eta0 = chord(prob.start_xy, prob.goal_xy, 20)
    res = polish.optimise(prob.medium, frame, s, eta0, tol_m=1e-9)
    n = 20
    assert res.xy.shape == (n + 1, 2) and res.leg_time_s.shape == (n,)
    assert res.eta_s[0] == 0.0 and res.eta_s[-1] == res.travel_time_s
    d = np.diff(res.xy, axis=0)
    assert res.course == pytest.approx(np.arctan2(d[:, 1], d[:, 0]))
    assert res.ground_speed_ms == pytest.approx(np.hypot(*d.T) / res.leg_time_s)
    # The heading holds the course against u = 0.5 y: V sin(α − φ) = −c⊥ at the midpoint.
    mid_y = 0.5 * (res.xy[1:, 1] + res.xy[:-1, 1])
    c_perp = -0.5 * mid_y * np.sin(res.course)
    assert np.sin(res.heading - res.course) == pytest.approx(-c_perp, abs=1e-12)


@pytest.mark.parametrize('kwargs, name', [
    ({'tol_m': 0.0}, 'tol_m'), ({'max_iter': -1}, 'max_iter'), ({'quadrature': 0}, 'quadrature'),
    ({'case': 3}, 'case'), ({'max_step_m': -1.0}, 'max_step_m'),
])
def test_bad_arguments_raise_naming_them(kwargs, name):
    prob = rp.problem(4)
    frame, s, eta0 = chord(prob.start_xy, prob.goal_xy, 10)
    with pytest.raises(ValueError, match=name):
        polish.optimise(prob.medium, frame, s, eta0, **kwargs)
    with pytest.raises(ValueError, match='eta0'):
        polish.optimise(prob.medium, frame, s, eta0[:-1])


def test_levels_never_end_slower_than_their_first_estimate():
    """
    A coarse level's long legs cut across a current band the fine legs ride (storm sea 8).

    Starting the fine level from the coarse answer ended 4 % slower than the
    first estimate itself; a level now starts from the coarse answer only where
    that is no slower than the first estimate.
    """
    from ship_routing.sea import synthetic
    from ship_routing.solve import graph, planner
    from ship_routing.units import nm_to_m
    waves, currents = synthetic.storm_sea(8)
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'), waves=waves,
                     currents=currents)
    found = graph.search(sea, synthetic.START_XY, synthetic.GOAL_XY, case=2)
    xy = planner.resample_route(sea, found.xy, nm_to_m(60.0))
    frame = CurvedFrame(xy)
    s, eta = corridor_stations(frame, xy, spacing_m=nm_to_m(60.0))
    first = polish.travel_time(sea, frame, s, eta)[0]
    out = polish.optimise_levels(sea, frame, s, eta, smooth_rel=0.1)
    assert out.feasible and out.travel_time_s <= first


def test_a_route_through_a_gap_straightens_along_its_edge():
    """
    A wall 40 km thick with a 10 km gap; the chord runs 1 km inside its southern edge.

    The first estimate bulges through the middle of the gap; the optimum in calm water
    is the chord itself, d / V.  Stations pressed against the gap's edges must still
    move (one-sided differences, shorter steps before freezing).
    """
    cell = 500.0
    x = np.arange(-2e3, 102e3 + 1.0, cell)
    y = np.arange(-30e3, 30e3 + 1.0, cell)
    gx, gy = np.meshgrid(x, y)
    land = (np.abs(gx - 50e3) <= 20e3) & ~((gy >= -1e3) & (gy <= 9e3))
    sea = motion.Sea(speed_models.ConstantSpeed(10.0), land=LandMask(x, y, land))
    xy = np.array([[0.0, 0.0], [29e3, 6e3], [50e3, 7e3], [71e3, 6e3], [100e3, 0.0]])
    frame = CurvedFrame(xy)
    s, eta = corridor_stations(frame, xy, n_legs=12)
    first = polish.travel_time(sea, frame, s, eta)[0]
    out = polish.optimise(sea, frame, s, eta, tol_m=1.0, smooth_rel=0.1)
    exact = 100e3 / (10.0 * 1852.0 / 3600.0)
    assert out.feasible and first > exact * 1.005
    assert out.travel_time_s == pytest.approx(exact, rel=2e-5)
    p = out.xy
    assert legs.segments_navigable(sea, p[:-1, 0], p[:-1, 1], p[1:, 0], p[1:, 1]).all()


class _Counting:
    """A medium that counts the points it is asked about."""

    def __init__(self, sea):
        self.sea, self.points = sea, 0

    def made_good(self, x, y, track, t):
        self.points += np.broadcast(x, y, track, t).size
        return self.sea.made_good(x, y, track, t)


def test_leg_prices_ask_only_the_legs_whose_times_changed():
    sea = motion.Sea(speed_models.ContinuousWaveModel.named('eq13'), waves=SmoothWaves(),
                     currents=SmoothCurrent())
    frame, s, _ = chord((0.0, 0.0), (200e3, 50e3), 12)
    eta = 15e3 * np.sin(np.pi * s / frame.length_m)
    counting = _Counting(sea)
    prob = polish._Problem(counting, frame, s, 2, 4e3, 3, False, polish.FD_REL, None)
    p = prob.points(eta)
    dx, dy = p[1:, 0] - p[:-1, 0], p[1:, 1] - p[:-1, 1]
    prices = prob._prices(p[:-1, 0], p[:-1, 1], dx, dy)
    times = 4e3 + np.linspace(0.0, 5e4, 12)[:, None] + 900.0 * prob.u
    first = prices(times)
    assert counting.points == 36
    later = times.copy()
    later[[2, 7]] += 30.0                                   # two legs later
    again = prices(later)
    assert counting.points == 36 + 6
    fresh = prob._prices(p[:-1, 0], p[:-1, 1], dx, dy)(later)
    assert np.array_equal(again, fresh)                     # bit for bit: the same sums
    assert np.array_equal(again[[0, 1, 3]], first[[0, 1, 3]]) and again[2] != first[2]
    assert np.array_equal(prices(later), fresh) and counting.points == 36 + 6 + 36


def test_a_cut_told_by_the_suspect_legs_is_the_cut_the_whole_check_makes(monkeypatch):
    """
    A trial some leg of which the last failed dense check still finds on land is cut.

    Round the island the line search's first trials put legs on the coast; asking those
    legs first (a few samples) instead of every leg must give the same route, bit for
    bit, with fewer dense samples: the cut does not depend on which legs fail.  (The
    rule of the stations frozen on land, the fallback of the contacts: ACTIVE_SET off.)
    """
    monkeypatch.setattr(polish, 'ACTIVE_SET', False)
    sea = island_sea()
    start, goal = (0.0, 0.0), (200e3, 0.0)
    detour = np.array([start, (60e3, -30e3), (140e3, -30e3), goal])
    frame = CurvedFrame([start, goal])
    s, eta0 = corridor_stations(frame, detour, spacing_m=5e3)
    counted = {'samples': 0, 'told': 0}
    sailable = legs.segments_sailable

    def counting(sea, ax, ay, bx, by, t=0.0, step_m=None, track=None):
        counted['samples'] += int(legs.sample_count(np.hypot(np.subtract(bx, ax),
                                                             np.subtract(by, ay)),
                                                    step_m).sum())
        return sailable(sea, ax, ay, bx, by, t, step_m, track)
    monkeypatch.setattr(legs, 'segments_sailable', counting)
    told = polish._Problem.fails_a_suspect

    def telling(self, eta, etas):
        out = told(self, eta, etas)
        if out:
            counted['told'] += 1
            assert not self.navigable(eta, etas).all()   # then some leg fails indeed
        return out
    monkeypatch.setattr(polish._Problem, 'fails_a_suspect', telling)
    fast = polish.optimise(sea, frame, s, eta0, tol_m=1.0, step_m=100.0, smooth_rel=0.1)
    assert counted['told'] > 0
    counted['samples'] = 0
    monkeypatch.setattr(polish._Problem, 'fails_a_suspect', lambda self, eta, etas: False)
    whole = polish.optimise(sea, frame, s, eta0, tol_m=1.0, step_m=100.0, smooth_rel=0.1)
    whole_samples = counted['samples']
    counted['samples'] = 0
    monkeypatch.setattr(polish._Problem, 'fails_a_suspect', told)
    again = polish.optimise(sea, frame, s, eta0, tol_m=1.0, step_m=100.0, smooth_rel=0.1)
    assert counted['samples'] < whole_samples
    for out in (fast, again):
        assert np.array_equal(out.eta, whole.eta) and out.travel_time_s == whole.travel_time_s
        assert out.iterations == whole.iterations and out.message == whole.message


def test_has_rules_names_the_seas_with_safety_rules():
    """Zones or shallow water among the land, penalty zones, IMO phenomena avoided: rules."""
    from ship_routing.geo import zones as zm
    from ship_routing.geo.chart import LambertChart
    from ship_routing.sea import adverse_weather as aw
    from ship_routing.sea import depth, hazards, imo_avoidance, zone_penalty
    import shapely
    ship = speed_models.ConstantSpeed(20.0)
    x, y = np.arange(-50e3, 50001.0, 10e3), np.arange(-50e3, 50001.0, 10e3)
    coast = LandMask(x, y, np.zeros((y.size, x.size), dtype=bool))
    chart = LambertChart(10.0, -25.0)
    feature = {'type': 'Feature', 'properties': {'name': 'range'},
               'geometry': {'type': 'Polygon', 'coordinates': [[[-25.1, 9.9], [-24.9, 9.9],
                                                                [-24.9, 10.1], [-25.1, 10.1],
                                                                [-25.1, 9.9]]]}}
    zone = zm.zones_mask(zm.read_zones(feature), chart, x, y)
    shallow = depth.ShallowMask(x, y, np.zeros((y.size, x.size), dtype=bool), 12.0, 'bank')
    assert not polish.has_rules(motion.Sea(ship))
    assert not polish.has_rules(motion.Sea(ship, land=coast))
    assert polish.has_rules(motion.Sea(ship, land=zone))
    assert polish.has_rules(motion.Sea(ship, land=hazards.HazardMask([coast, shallow])))
    assert not polish.has_rules(motion.Sea(ship, land=hazards.HazardMask([coast])))
    avoid = imo_avoidance.Avoidance(ship, aw.ShipParticulars(100.0), ['surf_riding'])
    assert polish.has_rules(motion.Sea(avoid))
    assert not polish.has_rules(motion.Sea(avoid.without('surf_riding')))
    penalty = zone_penalty.ZonePenalty([('toll', shapely.box(-10e3, -10e3, 10e3, 10e3),
                                         0.05 * 3600.0 / 1852.0)])
    assert polish.has_rules(motion.Sea(ship, penalty=penalty))
    assert not polish.has_rules(rp.uniform_medium(10.0))

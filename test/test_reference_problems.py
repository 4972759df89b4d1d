# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The SPEC §4 reference problems: closed forms and media."""

import numpy as np
import pytest

from ship_routing import units
from ship_routing.sea import currents
from ship_routing.sea import fields
from ship_routing.sea import hamilton_sea
from ship_routing.sea import motion
from ship_routing.sea import reference_problems as rp
from ship_routing.sea import speed_models
from ship_routing.solve import planner

#: Heavy seas for problem 6: 20 ft (m).
HEAVY_M = units.ft_to_m(20.0)


def test_closed_forms_reproduce_the_spec_numbers():
    assert rp.linear_speed_time(1.0, (0.0, 1.0), (4.0, 1.0)) == pytest.approx(2.88727, abs=5e-6)
    assert rp.shear_current_time(1.0, 0.5, 4.0) == pytest.approx(3.57067, abs=5e-6)
    assert rp.problem(1).exact_time_s == 5.0


def test_linear_speed_arc_is_centred_on_the_line_through_both_ends():
    xc, radius = rp.linear_speed_arc((0.0, 1.0), (4.0, 1.0))
    assert (xc, radius) == pytest.approx((2.0, np.sqrt(5.0)))
    xc, radius = rp.linear_speed_arc((0.0, 1.0), (3.0, 2.0))
    assert np.hypot(0.0 - xc, 1.0) == pytest.approx(np.hypot(3.0 - xc, 2.0))


def test_uniform_current_time_solves_the_quadratic_and_the_geometry():
    w, d = np.array([0.3, 0.4]), np.array([4.0, 0.0])
    t = rp.uniform_current_time(1.0, w, d)
    assert (1.0 - w @ w) * t * t + 2.0 * (d @ w) * t - d @ d == pytest.approx(0.0, abs=1e-12)
    # The water track d − w·T is covered at the still-water speed.
    assert np.linalg.norm(d - w * t) == pytest.approx(1.0 * t)


def test_shear_time_satisfies_the_zermelo_length_condition():
    t = rp.shear_current_time(1.0, 0.5, 4.0)
    tau = 0.5 * t * 0.5
    assert (np.arcsinh(tau) + tau * np.hypot(1.0, tau)) / 0.5 == pytest.approx(4.0)


def test_refraction_join_agrees_with_fales():
    x = rp.refraction_join(1.0, 1.0, 2.0)
    assert x == pytest.approx(1.0 / np.sqrt(3.0))
    assert x == pytest.approx(currents.refraction_join(1.0, 1.0, 2.0)[0])
    # x is where the time through the join point is least.
    xs = np.linspace(0.3, 0.9, 601)
    times = np.hypot(1.0, xs) / 1.0 + (3.0 - xs) / 2.0
    assert xs[np.argmin(times)] == pytest.approx(x, abs=1e-3)
    assert rp.refraction_time(1.0, 3.0, 1.0, 2.0) == pytest.approx(times.min(), abs=1e-6)


def test_uniform_current_medium_speed_made_good():
    medium = rp.uniform_current_medium(1.0, (0.3, 0.4))
    mg = medium.made_good(np.array([0.0, 1.0]), np.array([0.0, 2.0]), np.array([0.0, np.pi]))
    # Eastbound: cross current 0.4 north, so steer south of east and keep 0.3 along.
    assert mg.ground_speed[0] == pytest.approx(np.sqrt(1.0 - 0.16) + 0.3)
    assert mg.heading[0] == pytest.approx(np.arcsin(-0.4))
    assert mg.ground_speed[1] == pytest.approx(np.sqrt(1.0 - 0.16) - 0.3)
    assert np.all(mg.feasible)
    ground_velocity = (np.array([np.cos(mg.heading[0]), np.sin(mg.heading[0])])
                       + np.array([0.3, 0.4]))
    assert ground_velocity == pytest.approx([mg.ground_speed[0], 0.0])


def test_media_mark_impossible_water_infeasible_without_nan():
    mg = rp.linear_speed_medium(1.0).made_good(np.zeros(3), np.array([1.0, 0.0, -1.0]), 0.0)
    assert mg.feasible.tolist() == [True, False, False]
    assert mg.ground_speed.tolist() == [1.0, 0.0, 0.0]
    strong = rp.uniform_current_medium(1.0, (0.0, 2.0)).made_good(0.0, 0.0, 0.0)
    assert not strong.feasible and strong.ground_speed == 0.0 and strong.heading == 0.0


def test_refraction_band_speeds():
    medium = rp.refraction_band_medium(1.0, 2.0, 0.1)
    mg = medium.made_good(np.zeros(4), np.array([0.0, 0.05, 0.1, 0.5]), 0.0)
    assert mg.ground_speed == pytest.approx([2.0, 1.5, 1.0, 1.0])


def test_problem_rejects_unknown_numbers():
    with pytest.raises(ValueError, match='number.*7'):
        rp.problem(7)


def brute_hull_speed(speed_of_heading, bearing, n=720):
    """
    Return the best mix of two headings along φ, trying every pair of n headings (§4.6).

    Sailing p_i and p_j for fractions λ and 1 − λ makes good λ·p_i + (1 − λ)·p_j;
    along u it must have no cross component: λ = u×p_j / (u×p_j − u×p_i).
    """
    theta = np.linspace(-np.pi, np.pi, n, endpoint=False)
    g = speed_of_heading(theta)
    p = np.column_stack((g * np.cos(theta), g * np.sin(theta)))
    u = np.array([np.cos(bearing), np.sin(bearing)])
    cross = u[0] * p[:, 1] - u[1] * p[:, 0]
    along = p @ u
    ci, cj = cross[:, None], cross[None, :]
    same = ci == cj
    lam = np.where(same, 1.0, cj / np.where(same, 1.0, cj - ci))
    ok = np.where(same, ci == 0.0, ci * cj <= 0.0)      # the segment meets the ray's line
    made = lam * along[:, None] + (1.0 - lam) * along[None, :]
    return float(np.max(np.where(ok, made, -np.inf)))


def head_sea(ship):
    """Return a homogeneous sea of 20 ft waves travelling west: head seas going east."""
    return motion.Sea(ship, waves=fields.UniformWaves(HEAVY_M, np.pi))


def test_problem6_closed_form_is_the_support_of_the_polar():
    pb = rp.problem(6)
    assert pb.case == 2 and pb.exact_time_s == 12.0
    # s(0) = max cos θ − 0.75 cos² θ = 1/3 at cos θ = 2/3: T = 4/s = 12, straight 4/0.25 = 16.
    assert rp.homogeneous_polar_time(pb.medium, 4.0, 0.0) == pytest.approx(12.0, rel=1e-6)
    _, points = rp.polar_points(pb.medium)
    for bearing in (0.0, 0.4, 1.3, np.pi / 2, 2.5, np.pi):
        assert rp.polar_hull_speed(points, bearing) == pytest.approx(
            brute_hull_speed(lambda th: 1.0 - 0.75 * np.cos(th), bearing), rel=2e-5), bearing
    # Not convex at the slow heading (tacking pays), convex opposite it (s is the speed).
    assert rp.polar_hull_speed(points, 0.0) > 1.3 * 0.25
    assert rp.polar_hull_speed(points, np.pi) == pytest.approx(1.75, rel=1e-9)
    # On the axis of symmetry the hull's radial function is its support function.
    assert rp.polar_support(points, 0.0) == pytest.approx(1.0 / 3.0, rel=1e-6)


def test_polar_of_a_convex_medium_is_its_own_support():
    medium = rp.uniform_current_medium(1.0, (0.3, 0.4))
    _, points = rp.polar_points(medium)
    for bearing in (0.0, 1.0, 2.0, -2.5):
        g = float(medium.made_good(0.0, 0.0, bearing).ground_speed)
        assert rp.polar_hull_speed(points, bearing) == pytest.approx(g, rel=1e-6)
    # The support function is not the speed off the polar's axis of symmetry: the
    # circle of radius 1 about w = (0.3, 0.4) has support 1 + 0.3 along +x, G = 0.9165 + 0.3.
    assert rp.polar_support(points, 0.0) == pytest.approx(1.3, rel=1e-6)
    assert float(medium.made_good(0.0, 0.0, 0.0).ground_speed) == pytest.approx(
        np.sqrt(0.84) + 0.3)
    with pytest.raises(ValueError, match='n_directions'):
        rp.polar_points(medium, 4)
    with pytest.raises(ValueError, match='surround the origin'):
        rp.polar_hull_speed(points + 5.0, 0.0)


def test_eq13_in_20_ft_head_seas_is_convex_no_tacking():
    """V = 12 − 3·cos(rel) kn: a limaçon with 12 >= 2·3, convex; h(head) = 9 kn exactly."""
    sea = head_sea(speed_models.ContinuousWaveModel.named('eq13'))
    h = rp.polar_hull_speed(rp.polar_points(sea)[1], 0.0)
    assert units.ms_to_kn(h) == pytest.approx(18.0 - 0.45 * 20.0, abs=1e-9)


def test_james_in_20_ft_head_seas_needs_tacking():
    """James (5° transition): head 18.29 − 0.529·20 = 7.71 kn, beam 12.38 kn at 47.5°+."""
    ship = hamilton_sea.benchmark_ship(1)
    sea = head_sea(ship)
    h = rp.polar_hull_speed(rp.polar_points(sea)[1], 0.0)
    straight = sea.made_good(0.0, 0.0, 0.0).ground_speed
    assert units.ms_to_kn(straight) == pytest.approx(18.29 - 0.529 * 20.0, abs=1e-9)

    def v(theta):  # the heading's relative wave direction is −θ (waves from +x)
        return ship.speed(HEAVY_M, -theta)

    assert h == pytest.approx(brute_hull_speed(v, 0.0), rel=1e-9)
    # The best tack is the beam sector's first heading: 12.38·cos 47.5° = 8.364 kn.
    assert units.ms_to_kn(h) == pytest.approx((17.90 - 0.276 * 20.0) * np.cos(np.radians(47.5)),
                                              rel=1e-6)
    assert h > 1.08 * straight


@pytest.mark.parametrize('which', [
    # The graph search's route zigzags at the lattice's headings; polished in N pieces of
    # its own length (planner.py, n_legs), it reaches the tacking bound T = 12.
    'problem6',
    pytest.param('james20ft', marks=pytest.mark.xfail(
        strict=True, reason="James' sharp sectors at 20 ft in head seas: the graph search "
        'itself returns the straight line, 8.5 % above the tacking bound (its 45° edges lie '
        "on the sectors' jump; not investigated further)")),
])
def test_planner_tacks_in_a_homogeneous_sea(which):
    if which == 'problem6':
        pb = rp.problem(6)
        medium, goal, exact = pb.medium, pb.goal_xy, pb.exact_time_s
    else:
        medium = head_sea(hamilton_sea.benchmark_ship(1))
        goal = (units.nm_to_m(600.0), 0.0)
        exact = rp.homogeneous_polar_time(medium, goal[0], 0.0)
    route = planner.plan_route(medium, (0.0, 0.0), goal, case=2, n_legs=40,
                               tol_m=1e-6 * goal[0])
    # Any route of legs at the two tack headings meets the bound; 40 legs can.
    assert route.travel_time_s >= exact * (1.0 - 1e-6)
    assert route.travel_time_s == pytest.approx(exact, rel=2e-3)

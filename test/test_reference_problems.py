# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The SPEC §4 reference problems: closed forms and media."""

import numpy as np
import pytest

from ship_routing.sea import currents
from ship_routing.sea import reference_problems as rp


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

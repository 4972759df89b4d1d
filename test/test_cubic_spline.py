# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The not-a-knot cubic spline against closed forms and scipy's CubicSpline."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from ship_routing.solve.cubic_spline import NotAKnotSpline


def test_a_cubic_is_its_own_not_a_knot_spline():
    # Not-a-knot interpolation reproduces any cubic exactly (and its derivatives).
    x = np.array([0.0, 0.7, 1.5, 2.0, 3.1, 4.0])
    f = lambda t: 2.0 * t ** 3 - 3.0 * t ** 2 + 0.5 * t - 1.0  # noqa: E731
    spline = NotAKnotSpline(x, f(x))
    t = np.linspace(-1.0, 5.0, 61)     # extrapolated beyond both ends too
    assert np.allclose(spline(t), f(t), rtol=0.0, atol=1e-11)
    assert np.allclose(spline(t, 1), 6.0 * t ** 2 - 6.0 * t + 0.5, rtol=0.0, atol=1e-10)
    assert np.allclose(spline.derivative(2)(t), 12.0 * t - 6.0, rtol=0.0, atol=1e-9)
    assert np.allclose(spline.derivative(3)(t), 12.0, rtol=0.0, atol=1e-8)
    assert np.all(spline.derivative(4)(t) == 0.0)


def test_two_knots_give_the_line_and_three_the_parabola():
    line = NotAKnotSpline([1.0, 3.0], [[0.0, 2.0], [4.0, -2.0]])
    assert np.allclose(line([0.0, 2.0, 3.0]), [[-2.0, 4.0], [2.0, 0.0], [4.0, -2.0]])
    assert np.allclose(line(2.5, 2), [0.0, 0.0])
    x = np.array([0.0, 1.0, 3.0])
    parabola = NotAKnotSpline(x, 3.0 * x ** 2 - x + 2.0)
    assert np.allclose(parabola([-1.0, 2.0, 4.0]), [6.0, 12.0, 46.0])
    assert np.allclose(parabola(2.0, 2), 6.0)


@pytest.mark.parametrize('n', [2, 3, 4, 5, 64])
def test_the_same_spline_as_scipy_for_a_curve(n):
    # A curve (n, 2) on uneven knots: values and the first two derivatives, inside,
    # at the knots (the last one too) and beyond the ends, to round-off.
    rng = np.random.default_rng(n)
    x = np.cumsum(rng.uniform(0.5, 2.0, n)) * 1e4
    y = np.column_stack((np.cumsum(rng.normal(size=n)), np.sin(np.arange(n)))) * 1e5
    ours, theirs = NotAKnotSpline(x, y), CubicSpline(x, y, axis=0)
    t = np.concatenate((np.linspace(x[0] - 5e3, x[-1] + 5e3, 301), x))
    for nu in (0, 1, 2):
        got, want = ours(t, nu), theirs(t, nu)
        assert got.shape == t.shape + (2,)
        assert np.allclose(got, want, rtol=0.0, atol=1e-9 * np.max(np.abs(want)))
        assert np.allclose(ours.derivative(nu)(t), got, rtol=0.0, atol=0.0)
    grid = t[:300].reshape(2, 150)
    assert ours(grid).shape == (2, 150, 2)


def test_bad_knots_are_refused_by_name():
    with pytest.raises(ValueError, match='strictly increasing'):
        NotAKnotSpline([0.0, 0.0, 1.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match='x must be'):
        NotAKnotSpline([0.0], [1.0])

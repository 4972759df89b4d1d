# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The not-a-knot cubic interpolating spline of a curve, without importing scipy.interpolate.

:class:`NotAKnotSpline` is ``scipy.interpolate.CubicSpline(x, y, axis=0)``
(``bc_type='not-a-knot'``, extrapolating) for what the corridor asks of it:
values and derivatives at points.  The same equations as scipy's (de Boor,
*A Practical Guide to Splines*, 2001, ch. IV): the slopes ``s_i`` at the
knots from the tridiagonal system

    Δ_i s_{i−1} + 2(Δ_{i−1} + Δ_i) s_i + Δ_{i−1} s_{i+1} = 3(Δ_i m_{i−1} + Δ_{i−1} m_i),

``Δ_i = x_{i+1} − x_i``, ``m_i`` the secant slopes, closed by the not-a-knot
rows (a continuous third derivative at the second and the last but one
knot), then each interval's Hermite cubic.  Two knots give the line, three
the parabola, as scipy's.  The answers agree with scipy's to round-off
(not bit for bit: the sums are taken in another order).  scipy.interpolate
imports scipy.optimize and scipy.sparse with it, about a tenth of a second
of a plan's start-up for the one spline of its corridor (issue 17).
"""

import numpy as np
from scipy.linalg import solve, solve_banded


class NotAKnotSpline:
    """
    The not-a-knot cubic spline through ``(x_i, y_i)``: ``x`` (n,) increasing, ``y`` (n, ...).

    ``spline(t, nu=0)`` is the ``nu``-th derivative at ``t`` (any shape),
    shaped ``t.shape + y.shape[1:]``; beyond the ends the end intervals'
    cubics go on.  ``derivative(nu)`` is the spline of that derivative.
    """

    def __init__(self, x, y, _coef=None):
        self.x = np.asarray(x, dtype=float)
        if _coef is not None:
            self.c = _coef
            return
        y = np.asarray(y, dtype=float)
        n = self.x.size
        if self.x.ndim != 1 or n < 2 or y.shape[0] != n or not np.all(np.diff(self.x) > 0.0):
            raise ValueError('x must be (n >= 2,) strictly increasing with y (n, ...), got '
                             'shapes %r and %r' % (self.x.shape, y.shape))
        x = self.x
        dx = np.diff(x)
        dxr = dx.reshape((n - 1,) + (1,) * (y.ndim - 1))
        slope = np.diff(y, axis=0) / dxr
        if n == 2:
            s = np.concatenate((slope, slope))
        elif n == 3:
            a = np.array([[1.0, 1.0, 0.0],
                          [dx[1], 2.0 * (dx[0] + dx[1]), dx[0]],
                          [0.0, 1.0, 1.0]])
            b = np.stack((2.0 * slope[0], 3.0 * (dxr[0] * slope[1] + dxr[1] * slope[0]),
                          2.0 * slope[1]))
            s = solve(a, b.reshape(3, -1), check_finite=False).reshape(b.shape)
        else:
            band = np.zeros((3, n))
            rhs = np.empty(y.shape)
            band[1, 1:-1] = 2.0 * (dx[:-1] + dx[1:])
            band[0, 2:] = dx[:-1]
            band[2, :-2] = dx[1:]
            rhs[1:-1] = 3.0 * (dxr[1:] * slope[:-1] + dxr[:-1] * slope[1:])
            d = x[2] - x[0]
            band[1, 0], band[0, 1] = dx[1], d
            rhs[0] = ((dxr[0] + 2.0 * d) * dxr[1] * slope[0] + dxr[0] ** 2 * slope[1]) / d
            d = x[-1] - x[-3]
            band[1, -1], band[2, -2] = dx[-2], d
            rhs[-1] = (dxr[-1] ** 2 * slope[-2] + (2.0 * d + dxr[-1]) * dxr[-2] * slope[-1]) / d
            s = solve_banded((1, 1), band, rhs.reshape(n, -1), check_finite=False
                             ).reshape(rhs.shape)
        t = (s[:-1] + s[1:] - 2.0 * slope) / dxr
        # Coefficients of (t − x_i)^3, ^2, ^1, ^0 on each interval (scipy's PPoly layout).
        self.c = np.stack((t / dxr, (slope - s[:-1]) / dxr - t, s[:-1], y[:-1]))

    def derivative(self, nu=1):
        """Return the spline of the ``nu``-th derivative: a piecewise polynomial."""
        c = self.c
        for _ in range(int(nu)):
            k = c.shape[0] - 1
            if k == 0:
                c = np.zeros((1,) + c.shape[1:])
                break
            power = np.arange(k, 0, -1).reshape((k,) + (1,) * (c.ndim - 1))
            c = c[:-1] * power
        return NotAKnotSpline(self.x, None, _coef=c)

    def __call__(self, t, nu=0):
        """Return the ``nu``-th derivative at ``t``, shaped ``t.shape + y.shape[1:]``."""
        c = self.c if nu == 0 else self.derivative(nu).c
        t = np.asarray(t, dtype=float)
        i = np.clip(np.searchsorted(self.x, t, side='right') - 1, 0, self.x.size - 2)
        h = (t - self.x[i]).reshape(t.shape + (1,) * (c.ndim - 2))
        out = c[0][i]
        for row in c[1:]:
            out = out * h + row[i]
        return out

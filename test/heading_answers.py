# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Independent answers for the heading to steer (SPEC §3, Hamilton eq. 11), for tests."""

import numpy as np
from scipy.optimize import brentq


def eq11_ms(c, h_m, rel):
    """Eq. 11 by hand: V = c0 − (c1 + c2·cos rel)·H in knots with H in feet, as m/s."""
    return (c[0] - (c[1] + c[2] * np.cos(rel)) * h_m / 0.3048) * 1852.0 / 3600.0


def most_way_root(c, h_m, from_angle, track, c_perp):
    """Return the most-way δ (largest V·cos δ) of the roots of V(φ + δ)·sin δ + c⊥ (brentq)."""
    def f(d):
        return eq11_ms(c, h_m, from_angle - (track + d)) * np.sin(d) + c_perp

    grid = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 1201)
    values = f(grid)
    roots = [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in
             zip(grid[:-1], grid[1:], values[:-1], values[1:]) if fa * fb < 0.0]
    if not roots:
        return None
    way = [eq11_ms(c, h_m, from_angle - (track + d)) * np.cos(d) for d in roots]
    return roots[int(np.argmax(way))]

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Nautical units and headings: the one place that converts them.

The solver works in SI and in chart angles (REP-103: radians, counter-
clockwise from +x = east).  Navigators read nautical miles, knots, feet of
wave height, hours and degrees true (clockwise from north).  Every
conversion between the two lives here.
"""

import numpy as np

#: One international nautical mile in metres (exact by definition).
NM_M = 1852.0
#: One knot in metres per second (exact).
KN_MS = NM_M / 3600.0
#: One international foot in metres (exact).
FT_M = 0.3048
#: One hour in seconds.
HOUR_S = 3600.0


def nm_to_m(nm):
    """Convert nautical miles to metres."""
    return np.asarray(nm, dtype=float) * NM_M if np.ndim(nm) else float(nm) * NM_M


def m_to_nm(m):
    """Convert metres to nautical miles."""
    return np.asarray(m, dtype=float) / NM_M if np.ndim(m) else float(m) / NM_M


def kn_to_ms(kn):
    """Convert knots to metres per second."""
    return np.asarray(kn, dtype=float) * KN_MS if np.ndim(kn) else float(kn) * KN_MS


def ms_to_kn(ms):
    """Convert metres per second to knots."""
    return np.asarray(ms, dtype=float) / KN_MS if np.ndim(ms) else float(ms) / KN_MS


def ft_to_m(ft):
    """Convert feet to metres."""
    return np.asarray(ft, dtype=float) * FT_M if np.ndim(ft) else float(ft) * FT_M


def m_to_ft(m):
    """Convert metres to feet."""
    return np.asarray(m, dtype=float) / FT_M if np.ndim(m) else float(m) / FT_M


def h_to_s(hours):
    """Convert hours to seconds."""
    return np.asarray(hours, dtype=float) * HOUR_S if np.ndim(hours) else float(hours) * HOUR_S


def s_to_h(seconds):
    """Convert seconds to hours."""
    return (np.asarray(seconds, dtype=float) / HOUR_S if np.ndim(seconds)
            else float(seconds) / HOUR_S)


def wrap_pi(angle):
    """Wrap an angle in radians to the half-open interval [-pi, pi)."""
    wrapped = (np.asarray(angle, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi
    return wrapped if np.ndim(angle) else float(wrapped)


def yaw_to_true_deg(yaw):
    """
    Chart yaw (rad, CCW from east) to a true heading (deg, CW from north, [0, 360)).

    SPEC §6: a navigator's true heading is (90° − yaw) mod 360° on a chart
    whose y axis points north.
    """
    deg = (90.0 - np.degrees(np.asarray(yaw, dtype=float))) % 360.0
    # 359.9999999 rounds to 360 in printing; keep the interval half-open.
    deg = np.where(np.isclose(deg, 360.0, rtol=0.0, atol=1e-9), 0.0, deg)
    return deg if np.ndim(yaw) else float(deg)


def true_deg_to_yaw(true_deg):
    """Convert a true heading (deg, CW from north) to chart yaw (rad, CCW from east, [-pi, pi))."""
    return wrap_pi(np.radians(90.0 - np.asarray(true_deg, dtype=float))
                   if np.ndim(true_deg) else np.radians(90.0 - float(true_deg)))

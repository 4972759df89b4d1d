# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Minimum-time ship routing through waves and currents.

The solver modules in this package are pure Python (numpy, scipy, pyproj)
and never import ROS; everything that talks to ROS 2 lives in
:mod:`ship_routing.ros`.

Conventions of the solver core: SI units (metres, m/s, seconds, metres of
significant wave height) and REP-103 chart axes (x east, y north, angles in
radians counter-clockwise from +x).  Nautical units appear only at the edges
(the command line, reports, parameters whose names carry the unit) and are
converted in :mod:`ship_routing.units`.
"""

__version__ = '0.1.0'

from ship_routing import scipy_notes  # noqa: E402 - scipy's imports without docstring notes

scipy_notes.install()

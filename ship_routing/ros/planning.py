# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The node's door to the one planning pipeline (:mod:`ship_routing.solve.pipeline`).

Everything here is the pipeline's, re-exported for the nodes; :func:`plan`
turns its :class:`~ship_routing.solve.errors.PlanningError` into the ROS
layer's :class:`~ship_routing.ros.errors.MessageError` (same code, same text).
:func:`off_land` moves an end point in a land cell (a harbour) to the sea
as the command line does.
"""

from ship_routing.geo import coastline
from ship_routing.geo.chart import LambertChart
from ship_routing.geo.coastline import MAX_END_MOVE_NM
from ship_routing.ros.errors import MessageError
from ship_routing.solve import pipeline
from ship_routing.solve.errors import PlanningError
from ship_routing.solve.pipeline import (chart_scale_for, check_end_points, fales_initial,
                                         great_circle_arrays, limit_wave_height,
                                         make_ship, nearest_goal, Plan, Settings, shift_times,
                                         SHIP_MODELS)
from ship_routing.units import nm_to_m

__all__ = ['chart_scale_for', 'check_end_points', 'fales_initial', 'great_circle_arrays',
           'limit_wave_height', 'make_ship', 'nearest_goal', 'Plan', 'plan', 'prepare_kernels',
           'Settings', 'SHIP_MODELS', 'shift_times', 'off_land', 'MAX_END_MOVE_NM', 'chart_from']


def plan(*args, **kwargs):
    """Call :func:`ship_routing.solve.pipeline.plan`; a refusal raises MessageError."""
    try:
        return pipeline.plan(*args, **kwargs)
    except MessageError:
        raise
    except PlanningError as err:
        raise MessageError(err.code, str(err)) from None


def prepare_kernels():
    """Call :func:`ship_routing.solve.pipeline.prepare_kernels` (at a node's configure)."""
    pipeline.prepare_kernels()


def off_land(xy, land, max_m=nm_to_m(MAX_END_MOVE_NM)):
    """
    Return ``(xy, moved_m)``: an end point in a land cell moved to the nearest navigable one.

    The command line's rule (:mod:`ship_routing.files.scenario`): a
    departure or arrival in a land cell (a harbour, or a cell without
    forecast data) moves to the nearest centre of a cell that is not land
    within ``MAX_END_MOVE_NM`` (30 n mi), found by
    :func:`ship_routing.geo.coastline.nearest_navigable`.  Off land, without
    a land mask, or with no navigable cell that near, ``xy`` stays (the
    end-point check then refuses it with its reason).
    """
    if land is None:
        return tuple(xy), 0.0
    try:
        moved, dist = coastline.nearest_navigable(land, xy, max_m)
    except ValueError:
        return tuple(xy), 0.0
    return (float(moved[0]), float(moved[1])), float(dist)


def chart_from(p):
    """Return the LambertChart the ``chart.*`` parameters ``p`` name, or None (no projection)."""
    if p['chart.projection'] != 'lambert':
        return None
    lat1, lat2 = p['chart.standard_parallels_deg']
    return LambertChart(p['chart.origin_lat_deg'], p['chart.origin_lon_deg'], lat1, lat2)

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A miniature plan at a node's configure: the first plan's kernels loaded before its fields come.

A process loads each numba kernel from numba's on-disk cache at its first
call (its environment unpickled, its object code linked): about 0.35 s of
CPU for what a received wave field's sea-over-land fill and spline fit and
a first plan call (issue 17, item 2).  route_planner waits for its fields
after its configure (the DDS match, then the transfer: about a second for
an ocean forecast), so :func:`run` plans a miniature sea meanwhile, in a
thread of its own, through the node's own steps and settings
(:func:`ship_routing.ros.received_waves.prepare`, the current's splines,
:func:`ship_routing.ros.planning.plan`): a 3-slab wave field with a
corner without data, a current, a land block.  Nothing it makes is kept,
and loading a kernel gives the same code whoever calls it first, so every
plan is the same as without it.  ``stop()`` returning True (the node's
first real plan has begun, or the node is going away) ends it at the
solver's next check, so that it never competes with a plan for long.
"""

import numpy as np

from ship_routing.ros import planning
from ship_routing.ros import received_waves
from ship_routing.sea import fields
from ship_routing.solve import corridor

#: Cells of the miniature grid along x and y, and its wave slabs.
NX, NY, SLABS = 13, 7, 3
#: Its box in station spacings along x (the chord's axis) and y.
LENGTH_SPACINGS, WIDTH_SPACINGS = 12.0, 6.0


class Stopped(Exception):
    """The miniature plan was stopped before it ended (the node needs the CPU)."""


def miniature_sea(spacing_m):
    """
    Return ``(waves, currents, land, start, goal)``: a small sea scaled to the station spacing.

    The waves (Hs 2-4 m, 6 h slabs, a period) miss their data in a corner
    of two by two cells, so that a fill has cells to fill; the current
    turns across the box; a land block sits off the chord's far end.
    """
    x = np.linspace(0.0, LENGTH_SPACINGS * spacing_m, NX)
    y = np.linspace(-0.5 * WIDTH_SPACINGS * spacing_m, 0.5 * WIDTH_SPACINGS * spacing_m, NY)
    t = np.arange(SLABS) * 6.0 * 3600.0
    gx = np.linspace(0.0, 1.0, NX)[None, None, :]
    gy = np.linspace(0.0, 1.0, NY)[None, :, None]
    gt = np.arange(SLABS)[:, None, None] / max(SLABS - 1, 1)
    shape = (SLABS, NY, NX)
    hs = np.broadcast_to(2.0 + gx + gy * (1.0 - gt), shape).copy()
    hs[:, -2:, -2:] = np.nan
    angle = np.broadcast_to(np.pi * (0.8 + 0.3 * gy + 0.1 * gt), shape)
    waves = fields.WaveField(x, y, hs, np.cos(angle), np.sin(angle),
                             tp=np.broadcast_to(8.0 + 2.0 * gx, shape).copy(), t=t)
    current = np.broadcast_to(0.3 * np.cos(np.pi * (gx + gy)), (2, NY, NX))
    currents = fields.CurrentField(x, y, current, 0.5 * current, t=t[:2])
    land = np.zeros((NY, NX), dtype=bool)
    land[:2, -3:-1] = True
    start = (spacing_m, 0.0)
    goal = ((LENGTH_SPACINGS - 1.0) * spacing_m, 0.0)
    return waves, currents, fields.LandMask(x, y, land), start, goal


def run(ship, settings, cells, stop=lambda: False):
    """
    Plan the miniature sea with ``ship`` and ``settings`` after the node's own preparation.

    ``cells``: the node's ``sea_over_land_cells``; ``stop()`` True ends the
    run (:class:`Stopped`) between the steps and at the solver's checks.
    Return the plan (:class:`~ship_routing.solve.pipeline.Plan`).
    """
    waves, currents, land, start, goal = miniature_sea(settings.spacing_m)

    def check():
        if stop():
            raise Stopped()
    check()
    waves = received_waves.prepare(waves, cells, consume=True).field
    check()
    currents.fit_splines()
    check()
    try:
        plan = planning.plan(ship, waves, start, goal, settings, currents=currents, land=land,
                             cancel=stop)
    except Exception as err:  # noqa: B902 - PlanCancelled, whatever its base class
        if stop():
            raise Stopped() from err
        raise
    corridor.load_kernels()        # what a corridor this short and straight skips
    return plan

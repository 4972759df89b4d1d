# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A global first estimate: dynamic programming over a lattice of lateral offsets (issue #4).

In the route frame (:mod:`ship_routing.solve.track`) the chord is cut into
``n_stages`` equal stages; at every stage boundary ``K = n_offsets`` nodes
sit at the lateral offsets ``η_k = linspace(−W, W, K)`` with
``W = width_frac·L`` (default ±25 % of the chord ``L``; K odd so that η = 0,
the great circle, is a node).  The track starts and ends at η = 0.  An edge
joins node ``a`` of one stage to node ``b`` of the next when the lateral jump
``|η_b − η_a|`` is at most ``max_slope·Δξ`` (default slope 1, i.e. 45° off
the chord: a physical limit that also keeps the legs short).  Its cost is the
leg's time, ``length / G`` with G the medium's speed made good at the leg
midpoint along the leg direction (Case 2, so that the heading dependence and
currents are honoured; Case 1 along the chord bearing, as the Case-1 solver
prices legs; :func:`ship_routing.solve.track.psi`); infeasible edges cost +inf.
The least-time path through the lattice (Bellman's recursion, stage by
stage, all K × K edges of a stage at once) is the global first estimate the
Newton solver polishes: it sees both sides of a storm.

Time-dependent media are asked, for every edge of a stage, at departure + the
great circle's ETA at the stage's midpoint (an approximation good enough for
a first estimate; the solver that polishes it uses the track's own ETAs).
All edges are priced in ONE vectorised ``made_good`` call.
"""

from dataclasses import dataclass

import numpy as np

from ship_routing.solve import track as trk
from ship_routing.validation import count, positive

#: Defaults: stages along the chord, offsets per stage, half-width / chord, max slope.
DEFAULT_STAGES = 32
DEFAULT_OFFSETS = 41
DEFAULT_WIDTH_FRAC = 0.25
DEFAULT_MAX_SLOPE = 1.0


@dataclass(frozen=True)
class LatticePath:
    """
    The least-time lattice path: ``xi``, ``eta`` (n_stages + 1,) route-frame metres.

    ``travel_time_s`` is the lattice's own pricing of the path (+inf when
    no feasible path exists), ``offsets_m`` the lattice's lateral offsets.
    """

    xi: np.ndarray
    eta: np.ndarray
    travel_time_s: float
    offsets_m: np.ndarray

    def at(self, stations):
        """Return the path's η linearly interpolated at ``stations.xi`` (ends zero)."""
        out = np.interp(stations.xi, self.xi, self.eta)
        out[0] = out[-1] = 0.0
        return out


def search(sea, start_xy, goal_xy, *, case=2, n_stages=DEFAULT_STAGES,
           n_offsets=DEFAULT_OFFSETS, width_frac=DEFAULT_WIDTH_FRAC,
           max_slope=DEFAULT_MAX_SLOPE, departure_time_s=0.0):
    """
    Return the least-time :class:`LatticePath` from ``start_xy`` to ``goal_xy`` (chart m).

    ``n_stages`` (>= 2) stages, ``n_offsets`` (odd, >= 3) lateral nodes per
    stage spanning ``±width_frac·L``, lateral slope at most ``max_slope``;
    ``case`` 1 or 2 as in the solver.  Raises ValueError naming a bad
    parameter; a medium's own ValueError (a lattice node off its grid)
    propagates: narrow ``width_frac`` then.
    """
    if isinstance(case, bool) or case not in (1, 2):
        raise ValueError('case must be 1 or 2, got %r' % (case,))
    n_stages = count('n_stages', n_stages, 2)
    n_offsets = count('n_offsets', n_offsets, 3)
    if n_offsets % 2 == 0:
        raise ValueError('n_offsets must be odd (the great circle is a node), got %r'
                         % n_offsets)
    width_frac = positive('width_frac', width_frac)
    max_slope = positive('max_slope', max_slope)
    stations = trk.make_stations(start_xy, goal_xy, n_legs=n_stages)
    frame = stations.frame
    length = frame.length_m
    offsets = np.linspace(-width_frac * length, width_frac * length, n_offsets)
    d_xi = stations.spacing_m
    d_eta = offsets[1] - offsets[0]
    jump = int(np.floor(max_slope * d_xi / d_eta + 1e-9))
    jumps = np.arange(-jump, jump + 1)

    # Edges (stage s, from node a, jump j) to node a + j, for those inside the lattice.
    a = np.arange(n_offsets)
    b = a[:, None] + jumps[None, :]                        # (K, J)
    valid = (b >= 0) & (b < n_offsets)
    b_safe = np.clip(b, 0, n_offsets - 1)
    eta_a = np.broadcast_to(offsets[:, None], b.shape)
    eta_b = offsets[b_safe]
    mid_eta = 0.5 * (eta_a + eta_b)
    slope = (eta_b - eta_a) / d_xi
    leg_len = d_xi * np.hypot(1.0, slope)
    gc_time, gc_ok = trk.leg_times(sea, stations, np.zeros(n_stages + 1), departure_time_s, case)
    gc_eta = trk.station_etas(np.where(gc_ok, gc_time, 0.0))
    t_stage = departure_time_s + 0.5 * (gc_eta[1:] + gc_eta[:-1])
    mid_xi = 0.5 * (stations.xi[1:] + stations.xi[:-1])
    shape = (n_stages,) + b.shape
    xi_all = np.broadcast_to(mid_xi[:, None, None], shape)
    val, ok = trk.psi(sea, frame, xi_all, np.broadcast_to(mid_eta, shape),
                      None if case == 1 else np.broadcast_to(slope, shape),
                      np.broadcast_to(t_stage[:, None, None], shape))
    cost = np.where(ok & valid[None], leg_len[None] * val, np.inf)

    # Bellman's recursion over the stages.  Node b of the next stage is reached from
    # a = b − j; the candidates are ordered by increasing a, so that ties keep the
    # lowest a, and an unreachable node keeps parent 0 (a K × K argmin's choices).
    centre = n_offsets // 2
    src = a[None, :] - jumps[::-1, None]                  # (J, K): [jump, to b]
    src_ok = (src >= 0) & (src < n_offsets)
    src_c = np.clip(src, 0, n_offsets - 1)
    j_of = jumps.size - 1 - np.arange(jumps.size)         # column of cost per row of src
    into = np.where(src_ok[None], cost[:, src_c, j_of[:, None]], np.inf)   # (S, J, K)
    best = np.full(n_offsets, np.inf)
    best[centre] = 0.0
    choice = np.empty((n_stages, n_offsets), dtype=int)
    reached = np.empty((n_stages, n_offsets))
    for s in range(n_stages):
        total = best[src_c] + into[s]
        choice[s] = total.argmin(axis=0)
        reached[s] = best = total.min(axis=0)     # total[k, a]: the first least candidate
    # Every stage's parents at once (the loop keeps only the candidate chosen).
    parent = np.where(np.isinf(reached), 0, src_c[choice, a[None, :]])
    node = centre
    path = np.empty(n_stages + 1, dtype=int)
    path[-1] = node
    for s in range(n_stages - 1, -1, -1):
        node = parent[s, node]
        path[s] = node
    eta = offsets[path]
    eta[0] = eta[-1] = 0.0
    return LatticePath(xi=stations.xi.copy(), eta=eta, travel_time_s=float(best[centre]),
                       offsets_m=offsets)

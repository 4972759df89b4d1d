# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
:meth:`Sea.made_good` and :meth:`Sea.navigable` of a forecast's sea in one compiled pass (SPEC §3).

The sea a forecast gives: cubic gridded waves
(:class:`~ship_routing.sea.fields.WaveField`), no current or cubic gridded
currents (:class:`~ship_routing.sea.fields.CurrentField`), land as
:class:`~ship_routing.sea.fields.LandMask` parts (alone or in a
:class:`~ship_routing.sea.hazards.HazardMask`), the chart's scale factor as
a :class:`~ship_routing.sea.fields.ScalarField`, Hamilton's continuous model
(1961 eqs. 11–13) and no fixed heading.  Per point the kernel does what
:class:`~ship_routing.sea.motion.Sea`'s numpy path does, in the same order:
the fields by :func:`ship_routing.sea.fields._cubic_point`, the current split
along and across the track, the heading that holds it by
:func:`ship_routing.sea.heading.newton_from` (eq. 11's Newton steps), and
``G = V·cos(α − φ) + c∥`` — so the answers are the same numbers, bit for
bit (no fast-math) where numpy's sin, cos and arctan2 are libm's, and within
round-off where numpy brings its own SIMD ones (AVX-512 builds).  What goes
is the few dozen array temporaries of every call, most of the time of a
planner's call of a few hundred points.

A point whose heading needs the bisection (a current as strong as the
ship, a Newton step that does not settle) sends its whole call back to the
numpy path, as does any other sea (:func:`packed` is None).

A ship under IMO MSC.1/Circ.1228's ``avoid``
(:class:`~ship_routing.sea.imo_avoidance.Avoidance` on Hamilton's model or a
constant speed) is priced by its own kernel when there is no current: the
model's V, then the circular's cap
(:func:`~ship_routing.sea.imo_avoidance.safe_speed`, the wrapper's own
compiled function) per point, its gates judged with
:data:`~ship_routing.sea.adverse_weather.GATE_RTOL`.  (Numba's cache of a
kernel is keyed on its own file only: a change to ``safe_speed`` needs this
file touched, or the ``__pycache__`` ``*.nbi``/``*.nbc`` files removed, to be
compiled in.)  :func:`chart_scale` is the chart scale's
bilinear sample for the numpy path of the seas the kernels do not take.
"""

import math

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.sea import fields
from ship_routing.sea import hazards
from ship_routing.sea import heading as heading_kernel
from ship_routing.sea import imo_avoidance
from ship_routing.sea import speed_models
from ship_routing.units import FT_M, KN_MS


def _frozen_view(arr, dtype=float):
    """Return a read-only C-contiguous view (or copy) of ``arr``: one kernel type per argument."""
    out = np.ascontiguousarray(arr, dtype=dtype).view()
    out.flags.writeable = False
    return out


#: |d|² above which a wave direction d is surely at least UNDEFINED_DIRECTION long.
DEFINED_SQUARED = (1.0 + 1e-9) * fields.UNDEFINED_DIRECTION ** 2

_NO_AXIS = _frozen_view(np.zeros(2))
_NO_COEF = _frozen_view(np.zeros((1, 1, 1, 1)))
_NO_MASK = _frozen_view(np.zeros((0, 0, 0), dtype=bool), bool)


def _land_parts(land):
    """Return the :class:`LandMask` parts of ``land`` (a list), or None if one is not."""
    if land is None:
        return []
    if type(land).is_land is hazards.HazardMask.is_land and hasattr(land, 'masks'):
        parts = []
        for mask in land.masks:
            more = _land_parts(mask)
            if more is None:
                return None
            parts.extend(more)
        return parts
    if isinstance(land, fields.LandMask) and type(land).is_land is fields.LandMask.is_land:
        return [land]
    return None


def _is_cubic(field, kind):
    return type(field) is kind and field.interpolation == 'cubic'


def _grid(field, nv):
    """Return a cubic field's kernel arguments: axes, inverse steps, times, splines, NaNs."""
    return (_frozen_view(field.x), float(field._x_inv), _frozen_view(field.y),
            float(field._y_inv), _frozen_view(field.t), _frozen_view(field._coef_first(nv)),
            _frozen_view(field._nan, bool))


def _pack_land(parts):
    """Return the land parts as flat kernel arrays (cells, offsets, shapes, edges, steps)."""
    cells = [np.asarray(p.land, dtype=bool).reshape(-1) for p in parts]
    sizes = [0] + [c.size for c in cells]
    x_edges = [p._x_edges for p in parts]
    y_edges = [p._y_edges for p in parts]

    def offsets(arrays):
        return _frozen_view(np.cumsum([0] + [a.size for a in arrays]), np.int64)

    def joined(arrays, dtype=float):
        return _frozen_view(np.concatenate(arrays) if arrays else np.zeros(0, dtype=dtype),
                            dtype)
    return (joined(cells, bool), _frozen_view(np.cumsum(sizes), np.int64),
            _frozen_view([p.land.shape[1] for p in parts], np.int64),
            _frozen_view([p.land.shape[0] for p in parts], np.int64),
            joined(x_edges), offsets(x_edges), joined(y_edges), offsets(y_edges),
            _frozen_view([-1.0 if p._x_step is None else p._x_step for p in parts]),
            _frozen_view([-1.0 if p._y_step is None else p._y_step for p in parts]))


class _Packed:
    """A sea's fields as the kernels' arguments, and the objects they were taken from."""

    def __init__(self, sea, parts):
        self.source = _source(sea)
        self.waves = _grid(sea.waves, 3)            # hs and direction (no period)
        self.has_currents = sea.currents is not None
        self.currents = _grid(sea.currents, 2) if self.has_currents else \
            (_NO_AXIS, 0.0, _NO_AXIS, 0.0, _NO_AXIS, _NO_COEF, _NO_MASK)
        scale = sea.chart_scale
        self.has_scale = scale is not None
        self.scale = (_frozen_view(scale.x), _frozen_view(scale.y),
                      _frozen_view(scale.values[0])) if self.has_scale else \
            (_NO_AXIS, _NO_AXIS, _frozen_view(np.zeros((2, 2))))
        self.land = _pack_land(parts)
        self.avoid = _pack_avoidance(sea)


def _hamilton(model):
    """Return eq. 11's ``(c0, c1, c2)`` of Hamilton's model or a constant speed, else None."""
    if type(model) is speed_models.ContinuousWaveModel:
        return (float(model.c0_kn), float(model.c1_kn_per_ft), float(model.c2_kn_per_ft))
    if type(model) is speed_models.ConstantSpeed:
        # V = calm speed: eq. 11 with c1 = c2 = 0 gives KN_MS·(c0 − 0) = the same number.
        return (float(model.speed_kn), 0.0, 0.0)
    return None


def _avoiding(ship):
    """Return True for a ship under the circular's ``avoid`` on a :func:`_hamilton` model."""
    return type(ship) is imo_avoidance.Avoidance and _hamilton(ship.model) is not None


def _pack_avoidance(sea):
    """
    Return the avoiding ship's kernel arguments, or None (a plain Hamilton ship).

    ``(c0, c1, c2, parameters, waves)``: ``waves`` the wave grid with the
    period's spline (4 values) when the rules ask for the period and the
    field has one, else the grid of hs and direction (no period: NaN).
    """
    ship = sea.ship
    if not _avoiding(ship):
        return None
    period = ship.uses_wave_period and sea.waves.tp is not None
    return _hamilton(ship.model) + (_frozen_view(ship._params),
                                    _grid(sea.waves, 4 if period else 3))


def _source(sea):
    return (sea.ship, sea.waves, sea.currents, sea.land, sea.chart_scale,
            getattr(sea, 'wind', None))


def packed(sea):
    """
    Return the kernels' arguments for ``sea`` (cached on it), or None if its kind is not theirs.

    Theirs: Hamilton's continuous model (or it or a constant speed under the
    circular's ``avoid``, :class:`~ship_routing.sea.imo_avoidance.Avoidance`:
    :func:`made_good` without a current only), no wind (these models take
    none: a wind model's sea is the numpy path's), no fixed heading, points outside a
    field infeasible, cubic :class:`WaveField` waves, no current or a cubic
    :class:`CurrentField`, a :class:`ScalarField` chart scale or none, land
    masks or none.
    """
    cached = getattr(sea, '_kernel_fields', None)
    if cached is not None and all(a is b for a, b in zip(cached.source, _source(sea))):
        return cached
    if not ((type(sea.ship) is speed_models.ContinuousWaveModel or _avoiding(sea.ship))
            and getattr(sea, 'wind', None) is None and sea.fixed_heading is None
            and sea.outside == 'infeasible' and _is_cubic(sea.waves, fields.WaveField)
            and (sea.currents is None or _is_cubic(sea.currents, fields.CurrentField))
            and (sea.chart_scale is None or type(sea.chart_scale) is fields.ScalarField)):
        return None
    parts = _land_parts(sea.land)
    if parts is None:
        return None
    pack = _Packed(sea, parts)
    sea._kernel_fields = pack
    return pack


def _flat(arr, shape):
    """Return ``arr`` broadcast to ``shape`` as a read-only contiguous 1-D float64 array."""
    arr = np.asarray(arr, dtype=float)
    if arr.shape != shape:
        arr = np.broadcast_to(arr, shape)
    return _frozen_view(arr.reshape(-1) if arr.flags.c_contiguous else
                        np.ascontiguousarray(arr).reshape(-1))


def made_good(sea, x, y, track, t, limits):
    """
    Return ``(ground, heading, water, feasible, scale)`` of :meth:`Sea.made_good`, or None.

    ``limits`` the heading iteration's ``(steps, heading tolerance (rad),
    residual tolerance (m/s))``.  A ``track`` with leading dimensions the
    positions have not (several courses per position: the global search's
    directions at its nodes) samples the fields once per position, as the
    numpy path does.  None when the sea is not the kernel's kind
    (:func:`packed`), when the positions vary along a dimension before one
    of the track's alone, or when a point needs the bisection; the caller
    then takes the numpy path.  ``scale`` is None without a chart scale field.
    """
    pack = packed(sea)
    if pack is None:
        return None
    x, y, track, t = (np.asarray(a, dtype=float) for a in (x, y, track, t))
    shape = np.broadcast_shapes(x.shape, y.shape, track.shape, t.shape)
    places = _places(np.broadcast_shapes(x.shape, y.shape, t.shape), shape)
    if places is None:
        return None
    ship = sea.ship
    n = math.prod(shape)
    if pack.avoid is not None:
        if places != shape:
            return None
        return _made_good_avoiding(sea, pack, x, y, track, t, shape)
    ground, heading, water, scale = (np.empty(n) for _ in range(4))
    feasible = np.empty(n, dtype=bool)
    at = (1,) * (len(shape) - len(places)) + places
    done = _made_good_kernel(
        *(_flat(np.broadcast_to(a, at).reshape(places), places) for a in (x, y)),
        _flat(track, shape), _flat(np.broadcast_to(t, at).reshape(places), places), pack.waves,
        pack.has_currents, pack.currents, pack.has_scale, pack.scale, pack.land,
        float(ship.c0_kn), float(ship.c1_kn_per_ft), float(ship.c2_kn_per_ft),
        float(sea.min_speed_ms), int(limits[0]), float(limits[1]), float(limits[2]), ground,
        heading, water, feasible, scale)
    if not done:
        return None
    return (ground.reshape(shape), heading.reshape(shape), water.reshape(shape),
            feasible.reshape(shape), scale.reshape(shape) if pack.has_scale else None)


def _places(positions, shape):
    """
    Return the trailing part of ``shape`` the positions span (all of it: one course each), or None.

    ``positions`` the broadcast shape of x, y and t, ``shape`` with the
    track's: the positions must be constant along the leading dimensions
    they lack (or have as 1) and span the rest, so that a point's position
    is its flat index modulo their count.
    """
    padded = (1,) * (len(shape) - len(positions)) + tuple(positions)
    k = len(shape)
    while k > 0 and padded[k - 1] == shape[k - 1]:
        k -= 1
    if any(d != 1 for d in padded[:k]):
        return None
    return tuple(shape[k:])


class PointPrices:
    """
    ψ = 1/(k·G) and feasibility at fixed points along fixed tracks, asked at times, rows at a time.

    What :func:`made_good` and then :func:`ship_routing.solve.track.psi_from`
    give at those points, bit for bit (the same kernel on the same numbers,
    then the same ``k·G``, mask and division), without the per-call work of
    broadcasting, validating and wrapping the answer: the corridor
    optimiser's leg prices ask a few hundred points a call, thousands of
    calls a plan.  Made by :meth:`ship_routing.sea.motion.Sea.point_prices`.
    """

    def __init__(self, sea, pack, x, y, track, limits, before=None):
        self.shape = np.shape(x)
        self.x = np.ascontiguousarray(x, dtype=float)
        self.y = np.ascontiguousarray(y, dtype=float)
        self.track = np.ascontiguousarray(np.broadcast_to(np.asarray(track, dtype=float),
                                                          self.shape))
        ship = sea.ship
        self.pack = pack
        self.ship_args = (float(ship.c0_kn), float(ship.c1_kn_per_ft), float(ship.c2_kn_per_ft),
                          float(sea.min_speed_ms), int(limits[0]), float(limits[1]),
                          float(limits[2]))
        self.before = before
        flat = [_frozen_view(a.reshape(-1)) for a in (self.x, self.y, self.track)]
        self._flat = flat
        self._cache = _SplineCache(flat[0], flat[1], pack)

    def __call__(self, rows, times):
        """
        Return ``(ψ, feasible)`` of the rows ``rows`` (all: None) at ``times`` (theirs), or None.

        None when a point needs the heading's bisection (the caller asks
        :meth:`~ship_routing.sea.motion.Sea.made_good` then, as ever).
        """
        if self.before is not None:
            self.before()
        per_row = self.shape[-1] if len(self.shape) > 1 else 1
        if rows is None:
            rows = np.arange(self.x.size // per_row, dtype=np.int64)
            shape = self.shape
        else:
            rows = np.asarray(rows, dtype=np.int64).reshape(-1)
            shape = rows.shape + self.shape[1:]
        n = rows.size * per_row
        times = np.asarray(times, dtype=float)
        if times.size != n:
            return None
        pack = self.pack
        psi = np.empty(n)
        ok = np.empty(n, dtype=bool)
        c = self._cache
        if not _made_good_cached_kernel(
                rows, per_row, *self._flat, _frozen_view(times.reshape(-1)), pack.waves,
                pack.has_currents, pack.currents, pack.has_scale, pack.scale, pack.land,
                *self.ship_args, c.slot, c.wave_k, c.wave_sums, c.wave_bad, c.current_k,
                c.current_sums, c.current_bad, c.place, c.place_scale, psi, ok):
            return None
        return psi.reshape(shape), ok.reshape(shape)


class _SplineCache:
    """
    Per distinct position of a :class:`PointPrices`: the fields' spatial spline sums, by slab.

    A point asked again at another time (the next fixed-point pass of the
    implicit leg times, or the time stencil's rows at the centre's places)
    has the same cell, weights and per-slab sums ``Σ_b wy_b Σ_a wx_a c_ab``
    as before: only the blend in time, the heading and ``G`` are new.  The
    sums are kept for the slab pair last asked (``*_k``, −1 none) and the
    NaN rule's cell bits with them; the land and chart-scale look-ups per
    place (``place``: 0 not yet, 1 water, 2 land; ``place_scale``: k and
    inside as 1 or 0, NaN not yet).  Slot ``slots`` (the last) is scratch, for a non-finite point.
    """

    def __init__(self, x, y, pack):
        self.slot, slots = _slots(x, y)
        wave_values = pack.waves[5].shape[0]
        current_values = pack.currents[5].shape[0] if pack.has_currents else 1
        self.wave_k = np.full(slots + 1, -1, dtype=np.int64)
        self.wave_sums = np.empty((slots + 1, wave_values, 2))
        self.wave_bad = np.zeros((slots + 1, 2), dtype=bool)
        self.current_k = np.full(slots + 1, -1, dtype=np.int64)
        self.current_sums = np.empty((slots + 1, current_values, 2))
        self.current_bad = np.zeros((slots + 1, 2), dtype=bool)
        self.place = np.zeros(slots + 1, dtype=np.int8)
        self.place_scale = np.full((slots + 1, 2), np.nan)


@numba.njit(cache=True)
def _slots_kernel(xb, yb, slot):
    """Fill ``slot`` with one index per distinct (x, y) bit pattern; return their count."""
    n = xb.size
    size = 1
    while size < 2 * n:
        size *= 2
    table = np.full(size, -1, dtype=np.int64)
    first = np.empty(n, dtype=np.int64)
    count = 0
    for p in range(n):
        h = (xb[p] * np.int64(-7046029254386353131)) ^ (yb[p] * np.int64(-4658895280553007687))
        h ^= h >> np.int64(29)
        k = h & (size - 1)
        while True:
            q = table[k]
            if q < 0:
                table[k] = p
                first[count] = p
                slot[p] = count
                count += 1
                break
            if xb[q] == xb[p] and yb[q] == yb[p]:
                slot[p] = slot[q]
                break
            k = (k + 1) & (size - 1)
    return count


def _slots(x, y):
    """Return ``(slot, count)``: each point's index among the distinct positions (bit for bit)."""
    slot = np.empty(x.size, dtype=np.int64)
    count = _slots_kernel(np.ascontiguousarray(x).view(np.int64),
                          np.ascontiguousarray(y).view(np.int64), slot)
    return slot, count


def point_prices(sea, x, y, track, limits, before=None):
    """Return a :class:`PointPrices` of ``sea`` at the points, or None (not the kernel's kind)."""
    pack = packed(sea)
    if pack is None or pack.avoid is not None:
        return None
    return PointPrices(sea, pack, x, y, track, limits, before)


def _made_good_avoiding(sea, pack, x, y, track, t, shape):
    """
    Return :func:`made_good` of a ship under the circular's ``avoid``, or None with a current.

    The speed of :meth:`Avoidance.speed <ship_routing.sea.imo_avoidance.Avoidance.speed>`
    (its model's V, then :func:`~ship_routing.sea.imo_avoidance.safe_speed`)
    per point, compiled (:func:`_avoid_kernel`).  With a current the heading
    that holds the track is the numpy path's (its speed has no slope to take
    Newton's steps on): None.
    """
    if pack.has_currents:
        return None
    c0, c1, c2, prm, waves = pack.avoid
    n = math.prod(shape)
    ground, heading, water, scale = (np.empty(n) for _ in range(4))
    feasible = np.empty(n, dtype=bool)
    _avoid_kernel(_flat(x, shape), _flat(y, shape), _flat(track, shape), _flat(t, shape),
                  waves, waves[5].shape[0], pack.has_scale, pack.scale, pack.land, c0, c1, c2,
                  prm, float(sea.min_speed_ms), ground, heading, water, feasible, scale)
    return (ground.reshape(shape), heading.reshape(shape), water.reshape(shape),
            feasible.reshape(shape), scale.reshape(shape) if pack.has_scale else None)


def navigable(sea, x, y, t):
    """Return :meth:`Sea.navigable`'s mask of the broadcast shape, or None (not the kind)."""
    pack = packed(sea)
    if pack is None:
        return None
    x, y, t = (np.asarray(a, dtype=float) for a in (x, y, t))
    shape = np.broadcast_shapes(x.shape, y.shape, t.shape)
    out = np.empty(math.prod(shape), dtype=bool)
    _navigable_kernel(_flat(x, shape), _flat(y, shape), _flat(t, shape), pack.waves,
                      pack.has_currents, pack.currents, pack.has_scale, pack.scale, pack.land,
                      out)
    return out.reshape(shape)


def segments_on_land(sea, ax, ay, bx, by):
    """
    Return per segment whether it crosses a land cell of any of the sea's land parts, or None.

    :meth:`LandMask.segments_hit <ship_routing.sea.fields.LandMask.segments_hit>` of every
    part (a :class:`~ship_routing.sea.hazards.HazardMask`'s union) in one compiled pass
    over the packed parts: the same cuts and look-ups per part, so the same answer.  None
    when the sea is not the kernels' kind, it has no land, or a coordinate is not finite
    (the mask's own call names it).
    """
    pack = packed(sea)
    if pack is None or pack.land[1].size < 2:
        return None
    ax, ay, bx, by = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, dtype=float))
                                           for a in (ax, ay, bx, by)))
    if not np.isfinite(ax + ay + bx + by).all():
        return None
    out = np.zeros(ax.shape, dtype=bool)
    _segments_hit_parts(*(_flat(a, ax.shape) for a in (ax, ay, bx, by)), pack.land,
                        out.reshape(-1))
    return out


@numba.njit(cache=True)
def _segments_hit_parts(ax, ay, bx, by, land, out):
    """Fill ``out`` (False on entry): :func:`fields._segments_hit_kernel` of every part."""
    cells, cell_off, nx, ny, x_edges, x_off, y_edges, y_off, x_step, y_step = land
    for m in range(nx.size):
        part = cells[cell_off[m]:cell_off[m + 1]].reshape((ny[m], nx[m]))
        fields._segments_hit_kernel(ax, ay, bx, by, part, x_edges[x_off[m]:x_off[m + 1]],
                                    y_edges[y_off[m]:y_off[m + 1]], x_step[m], y_step[m], out)


def chart_scale(sea, x, y):
    """
    Return ``(k, inside)`` of ``sea.chart_scale`` at the positions (one compiled pass), or None.

    For :meth:`Sea.made_good`'s numpy path (a sea the kernels do not take
    whole, e.g. waves without a grid): the same bilinear sample as
    :meth:`ScalarField.sample` at the points inside the field's box (the
    numbers :func:`made_good` gives, summed in the same order), 1 and not
    inside elsewhere.  None unless the field is a :class:`ScalarField` and
    points outside are infeasible (``outside='infeasible'``): the caller then
    samples it with numpy.  ``x``, ``y`` finite arrays of one shape.
    """
    field = sea.chart_scale
    if type(field) is not fields.ScalarField or sea.outside != 'infeasible':
        return None
    cached = getattr(sea, '_kernel_scale', None)
    if cached is None or cached[0] is not field:
        cached = (field, _frozen_view(field.x), _frozen_view(field.y),
                  _frozen_view(field.values[0]))
        sea._kernel_scale = cached
    shape = np.shape(x)
    n = math.prod(shape)
    k = np.empty(n)
    inside = np.empty(n, dtype=bool)
    _scale_kernel(cached[1], cached[2], cached[3], _flat(x, shape), _flat(y, shape), k, inside)
    return k.reshape(shape), inside.reshape(shape)


@numba.njit(cache=True)
def _scale_kernel(kx, ky, kval, x, y, k, inside):
    """Fill :func:`chart_scale`: the bilinear sample inside the box, 1 (not inside) outside."""
    for p in range(x.size):
        k[p], inside[p] = _scale_at(kx, ky, kval, x[p], y[p])


@numba.njit(cache=True)
def _scale_at(kx, ky, kval, x, y):
    """Return ``(k, inside)``: the chart scale bilinear inside its box, else (1, False)."""
    if _contains(kx, ky, x, y):
        return _bilinear(kx, ky, kval, x, y), True
    return 1.0, False


@numba.njit(cache=True)
def _contains(xa, ya, x, y):
    """:meth:`fields._Grid.contains` at one point: inside the cell-centre box (edge tolerance)."""
    tx = fields._EDGE_TOL * (xa[-1] - xa[0])
    ty = fields._EDGE_TOL * (ya[-1] - ya[0])
    return x >= xa[0] - tx and x <= xa[-1] + tx and y >= ya[0] - ty and y <= ya[-1] + ty


@numba.njit(cache=True)
def _cell(axis, q):
    """:func:`fields._cell` at one in-range point: lower index (searchsorted) and fraction."""
    q = min(max(q, axis[0]), axis[-1])
    i = fields._lower(axis, q)              # searchsorted(axis, q, side='right') − 1, clipped
    return i, (q - axis[i]) / (axis[i + 1] - axis[i])


@numba.njit(cache=True)
def _term(value, weight):
    """One term of :meth:`fields._Grid._weighted`: a zero weight contributes 0 (even for NaN)."""
    return 0.0 if weight == 0.0 else value * weight


@numba.njit(cache=True)
def _bilinear(xa, ya, values, x, y):
    """:class:`ScalarField`'s bilinear sample at one inside point, summed as its numpy path."""
    ix, fx = _cell(xa, x)
    iy, fy = _cell(ya, y)
    gx, gy = 1.0 - fx, 1.0 - fy
    slab = 0.0
    slab = slab + _term(values[iy, ix], gx * gy)
    slab = slab + _term(values[iy, ix + 1], fx * gy)
    slab = slab + _term(values[iy + 1, ix], gx * fy)
    slab = slab + _term(values[iy + 1, ix + 1], fx * fy)
    return (0.0 + slab * 1.0) + 0.0          # the one time slab: weights 1 and 0


@numba.njit(cache=True)
def _edge_cell(q, edges, lo, hi, step):
    """
    :func:`fields._land_cell` on the edges ``edges[lo:hi]`` of one part (indices, no view).

    Evenly spaced (``step`` > 0): by arithmetic; otherwise the search
    ``searchsorted(edges, q, side='right') − 1``; clipped to the part's cells.
    """
    n = hi - lo - 1
    if step > 0.0:
        k = int(math.floor((q - edges[lo]) / step))
    else:
        a, b = lo, hi
        while a < b:
            mid = (a + b) >> 1
            if edges[mid] <= q:
                a = mid + 1
            else:
                b = mid
        k = a - lo - 1
    return min(max(k, 0), n - 1)


@numba.njit(cache=True)
def _on_land(land, x, y):
    """Return True where some part's nearest cell is land (:meth:`LandMask.is_land`)."""
    cells, cell_off, nx, ny, x_edges, x_off, y_edges, y_off, x_step, y_step = land
    for m in range(nx.size):
        x0, x1, y0, y1 = x_off[m], x_off[m + 1], y_off[m], y_off[m + 1]
        if x_edges[x0] <= x <= x_edges[x1 - 1] and y_edges[y0] <= y <= y_edges[y1 - 1]:
            row = _edge_cell(y, y_edges, y0, y1, y_step[m])
            col = _edge_cell(x, x_edges, x0, x1, x_step[m])
            if cells[cell_off[m] + row * nx[m] + col]:
                return True
    return False


@numba.njit(cache=True)
def _steer(ok, hs, dx, dy, trk, cos_t, sin_t, c_par, c_perp, has_currents, c0, c1, c2,
           min_speed, max_steps, heading_tol, residual_tol):
    """
    Return (settled, ok, G, heading, speed through water) of one point: eq. 11's heading and G.

    Hamilton's speed in waves Hs (m) from the direction (dx, dy) points
    (undefined below :data:`fields.UNDEFINED_DIRECTION`), on the track
    ``trk`` (cos, sin) with the current's parts along and across it: in a
    cross current the heading that holds the track (Newton, eq. 11), else the
    track; ``settled`` False where the Newton point needs the bisection.
    """
    from_angle = math.atan2(-dy, -dx) if has_currents else 0.0
    return _steer_from(ok, hs, dx, dy, from_angle, trk, cos_t, sin_t, c_par, c_perp,
                       has_currents, c0, c1, c2, min_speed, max_steps, heading_tol,
                       residual_tol)


@numba.njit(cache=True)
def _steer_from(ok, hs, dx, dy, from_angle, trk, cos_t, sin_t, c_par, c_perp, has_currents, c0,
                c1, c2, min_speed, max_steps, heading_tol, residual_tol):
    """
    Return :func:`_steer`'s answer given ``from_angle`` = atan2(−dy, −dx) (with a current).

    (Several courses at one position share the waves' direction: the
    caller takes its angle once per position, not once per course.)
    """
    squared = dx * dx + dy * dy
    # (|d|² above the threshold proves |d| is: motion's test by the squares.)
    defined = squared >= DEFINED_SQUARED or math.hypot(dx, dy) >= fields.UNDEFINED_DIRECTION
    h_ft = hs / FT_M
    if has_currents:
        speed = heading_kernel._speed(c0, c1, c2, KN_MS, h_ft,
                                      from_angle - trk if defined else 0.0)
        alpha = trk
        if ok and c_perp != 0.0:
            status, alpha, v_alpha = heading_kernel.newton_from(
                speed, h_ft, from_angle, defined, trk, c_perp, c0, c1, c2, KN_MS, max_steps,
                heading_tol, residual_tol)
            if status != heading_kernel.SETTLED:
                return False, ok, 0.0, alpha, 0.0
            speed = v_alpha
        g = speed * math.cos(alpha - trk) + c_par
        ok = ok and g > 0.0 and speed > min_speed and abs(c_perp) < speed
        w = speed if math.isfinite(speed) else 0.0
    else:
        cos_rel = 1.0
        if defined:
            inv = -1.0 / math.sqrt(squared)
            cos_rel = (dx * inv) * cos_t + (dy * inv) * sin_t
        speed = (c0 - (c1 + c2 * cos_rel) * h_ft) * KN_MS
        if not math.isfinite(speed):
            speed = 0.0
        alpha = trk
        g = speed
        ok = ok and g > 0.0 and speed > min_speed
        w = speed
    return True, ok, g, alpha, w


@numba.njit(cache=True, nogil=True)
def _made_good_kernel(x, y, track, t, waves, has_currents, currents, has_scale, scale_grid,
                      land, c0, c1, c2, min_speed, max_steps, heading_tol, residual_tol,
                      ground, heading, water, feasible, scale):
    """
    Fill the outputs of :func:`made_good` per point; return False if a point needs the bisection.

    ``x``, ``y``, ``t`` (P,) the positions; ``track`` and the outputs (C·P,),
    point q at position ``q % P`` (C courses per position, C = 1: one each).
    The order of :meth:`Sea.made_good`'s numpy path: the position made
    finite, the current (inside its box), the waves (inside their box, with
    data) and the direction they come from (its angle too, with a current),
    land and the chart scale, once per position; then per point the track
    made finite, the current split along and across it, the heading
    (Newton, eq. 11) and ``G``, and the chart scale's box (after the
    heading, as ever: a point outside it still asks the heading, and may
    need the bisection).
    """
    wx, wxi, wy, wyi, wt, wcoef, wnan = waves
    cx, cxi, cy, cyi, ct, ccoef, cnan = currents
    kx, ky, kval = scale_grid
    n_pos = x.size
    buf = np.empty((3, 1))
    # The fields at the positions: (u, v), (hs, dx, dy), k and whether all say feasible.
    here = np.empty(n_pos, dtype=np.bool_)
    scaled = np.empty(n_pos, dtype=np.bool_)
    fld = np.empty((n_pos, 7))
    for p in range(n_pos):
        xp, yp, tp = x[p], y[p], t[p]
        ok = True
        if not math.isfinite(xp + yp + tp):
            ok = False
            xp, yp, tp = 0.0, 0.0, 0.0
        u = v = 0.0
        if has_currents:
            if fields._cubic_point(xp, yp, tp, cx, cxi, cy, cyi, ct, True, ccoef, 2, cnan,
                                   False, 0, fields.UNDEFINED_DIRECTION, buf, 0):
                u, v = buf[0, 0], buf[1, 0]
            else:
                ok = False
        hs = dx = dy = 0.0
        if fields._cubic_point(xp, yp, tp, wx, wxi, wy, wyi, wt, True, wcoef, 3, wnan, True, 0,
                               fields.UNDEFINED_DIRECTION, buf, 0):
            hs, dx, dy = buf[0, 0], buf[1, 0], buf[2, 0]
            if not (math.isfinite(hs) and math.isfinite(dx) and math.isfinite(dy)):
                ok = False                  # no data (the bilinear NaN rule)
                hs = dx = dy = 0.0
        else:
            ok = False                      # outside the waves' box
        if ok and land[1].size > 1 and _on_land(land, xp, yp):
            ok = False
        k, inside = 1.0, True
        if has_scale:
            k, inside = _scale_at(kx, ky, kval, xp, yp)
        here[p] = ok
        scaled[p] = inside
        fld[p, 0], fld[p, 1], fld[p, 2], fld[p, 3], fld[p, 4], fld[p, 5] = u, v, hs, dx, dy, k
        fld[p, 6] = math.atan2(-dy, -dx) if has_currents else 0.0
    last, cos_t, sin_t = np.nan, 1.0, 0.0
    for q in range(track.size):
        p = q % n_pos
        raw = track[q]
        ok = math.isfinite(raw)
        trk = raw if ok else 0.0
        if trk != last:                     # (a leg's points share its course)
            last, cos_t, sin_t = trk, math.cos(trk), math.sin(trk)
        ok = ok and here[p]
        c_par = c_perp = 0.0
        if has_currents:
            u, v = fld[p, 0], fld[p, 1]
            c_par = u * cos_t + v * sin_t
            c_perp = -u * sin_t + v * cos_t
            if not (math.isfinite(c_par) and math.isfinite(c_perp)):
                ok = False
                c_par = c_perp = 0.0
        settled, ok, g, alpha, w = _steer_from(ok, fld[p, 2], fld[p, 3], fld[p, 4], fld[p, 6],
                                               trk, cos_t, sin_t, c_par, c_perp, has_currents,
                                               c0, c1, c2, min_speed, max_steps, heading_tol,
                                               residual_tol)
        if not settled:
            return False
        ok = ok and scaled[p]
        ground[q] = g if ok else 0.0
        heading[q] = alpha if ok else raw
        water[q] = w
        feasible[q] = ok
        scale[q] = fld[p, 5]
    return True


@numba.njit(cache=True)
def _slab_sums(x, y, xa, x_inv, ya, y_inv, coef, nv, k, slabs, nan_mask, sums, bad, q):
    """
    Store at slot ``q`` the spatial sums of :func:`fields._cubic_point` at slabs ``k … k+slabs−1``.

    ``sums[q, v, s]`` is that function's ``acc`` of value v at slab k + s (the
    same products summed in the same order), ``bad[q, s]`` its NaN rule's
    cell test there; (x, y) inside the grid's box.
    """
    i, fx = fields._find(xa, x_inv, min(max(x, xa[0]), xa[-1]))
    j, fy = fields._find(ya, y_inv, min(max(y, ya[0]), ya[-1]))
    wx = fields._weights(fx, False)
    wy = fields._weights(fy, False)
    for v in range(nv):
        for s in range(slabs):
            acc = 0.0
            for b in range(4):
                acc += wy[b] * (wx[0] * coef[v, k + s, j + b, i]
                                + wx[1] * coef[v, k + s, j + b, i + 1]
                                + wx[2] * coef[v, k + s, j + b, i + 2]
                                + wx[3] * coef[v, k + s, j + b, i + 3])
            sums[q, v, s] = acc
    if nan_mask.size > 0:
        for s in range(slabs):
            bad[q, s] = (nan_mask[k + s, j, i] and fx < 1.0 and fy < 1.0) or \
                (nan_mask[k + s, j, i + 1] and fx > 0.0 and fy < 1.0) or \
                (nan_mask[k + s, j + 1, i] and fx < 1.0 and fy > 0.0) or \
                (nan_mask[k + s, j + 1, i + 1] and fx > 0.0 and fy > 0.0)


@numba.njit(cache=True)
def _cached_point(x, y, t, xa, x_inv, ya, y_inv, ta, coef, nv, nan_mask, wave, undefined,
                  out, slab_k, sums, bad, q):
    """
    Write :func:`fields._cubic_point`'s values at (x, y, t) into ``out[:nv, 0]`` (times held).

    The same numbers, with the spatial sums of slot ``q`` taken from the
    cache (``slab_k``, ``sums``, ``bad``) when its slab pair is the one at t,
    else computed there and kept; False (``out`` untouched) outside the box.
    """
    x_tol = fields._EDGE_TOL * (xa[-1] - xa[0])
    y_tol = fields._EDGE_TOL * (ya[-1] - ya[0])
    nt = ta.size
    if not (x >= xa[0] - x_tol and x <= xa[-1] + x_tol
            and y >= ya[0] - y_tol and y <= ya[-1] + y_tol and math.isfinite(t)):
        return False
    k, ft = 0, 0.0
    if nt > 1:
        k, ft = fields._find(ta, 0.0, min(max(t, ta[0]), ta[-1]))
    if slab_k[q] != k:
        _slab_sums(x, y, xa, x_inv, ya, y_inv, coef, nv, k, 2 if nt > 1 else 1, nan_mask,
                   sums, bad, q)
        slab_k[q] = k
    for v in range(nv):
        total = 0.0
        for s in range(2):
            wt = 1.0 - ft if s == 0 else ft
            if wt == 0.0:
                continue
            total += wt * sums[q, v, s]
        out[v, 0] = total
    if nan_mask.size > 0:
        hit = False
        for s in range(2):
            if (1.0 - ft if s == 0 else ft) == 0.0:
                continue
            hit = hit or bad[q, s]
        if hit:
            out[0, 0] = np.nan
    if wave:
        if out[0, 0] < 0.0:
            out[0, 0] = 0.0
        norm = math.hypot(out[1, 0], out[2, 0])
        if norm >= undefined:
            out[1, 0] /= norm
            out[2, 0] /= norm
        else:
            out[1, 0] = 0.0
            out[2, 0] = 0.0
    return True


@numba.njit(cache=True)
def _made_good_cached_kernel(rows, per_row, x_all, y_all, track_all, t, waves, has_currents,
                             currents, has_scale, scale_grid, land, c0, c1, c2, min_speed,
                             max_steps, heading_tol, residual_tol, slot, wave_k, wave_sums,
                             wave_bad, current_k, current_sums, current_bad, place, place_scale,
                             psi, good):
    """
    :class:`PointPrices`' ψ and mask at the points of ``rows``, with a spline cache.

    :func:`_made_good_kernel`'s steps in the same order, point by point (so
    the same bits), then :class:`PointPrices`' ``k·G`` (``G`` 0 where not
    feasible), mask (feasible, finite and positive) and ``1/(k·G)`` (+inf
    where masked): only the fields' spatial sums, the land look-up and the
    chart scale of a place are taken from the cache when the place was
    asked before (at the same slab pair).  Row r's points are
    ``rows[r]·per_row … + per_row − 1`` of the fixed arrays; outputs per
    asked point, times ``t`` per asked point; False if a point needs the
    bisection.
    """
    wx, wxi, wy, wyi, wt, wcoef, wnan = waves
    cx, cxi, cy, cyi, ct, ccoef, cnan = currents
    kx, ky, kval = scale_grid
    buf = np.empty((3, 1))
    scratch = wave_k.size - 1
    last, cos_t, sin_t = np.nan, 1.0, 0.0
    for p in range(rows.size * per_row):
        a = rows[p // per_row] * per_row + p % per_row
        raw = track_all[a]
        ok = math.isfinite(raw)
        trk = raw if ok else 0.0
        if trk != last:                     # (a leg's points share its course)
            last, cos_t, sin_t = trk, math.cos(trk), math.sin(trk)
        xp, yp, tp = x_all[a], y_all[a], t[p]
        q = slot[a]
        if not math.isfinite(xp + yp + tp):
            ok = False
            xp, yp, tp = 0.0, 0.0, 0.0
            q = scratch                     # (sampled at the origin: not the place's sums)
            wave_k[q] = current_k[q] = -1
            place[q] = 0
            place_scale[q, 1] = np.nan
        c_par = c_perp = 0.0
        if has_currents:
            u = v = 0.0
            if _cached_point(xp, yp, tp, cx, cxi, cy, cyi, ct, ccoef, 2, cnan, False,
                             fields.UNDEFINED_DIRECTION, buf, current_k, current_sums,
                             current_bad, q):
                u, v = buf[0, 0], buf[1, 0]
            else:
                ok = False
            c_par = u * cos_t + v * sin_t
            c_perp = -u * sin_t + v * cos_t
            if not (math.isfinite(c_par) and math.isfinite(c_perp)):
                ok = False
                c_par = c_perp = 0.0
        hs = dx = dy = 0.0
        if _cached_point(xp, yp, tp, wx, wxi, wy, wyi, wt, wcoef, 3, wnan, True,
                         fields.UNDEFINED_DIRECTION, buf, wave_k, wave_sums, wave_bad, q):
            hs, dx, dy = buf[0, 0], buf[1, 0], buf[2, 0]
            if not (math.isfinite(hs) and math.isfinite(dx) and math.isfinite(dy)):
                ok = False                  # no data (the bilinear NaN rule)
                hs = dx = dy = 0.0
        else:
            ok = False                      # outside the waves' box
        if ok and land[1].size > 1:
            if place[q] == 0:
                place[q] = 2 if _on_land(land, xp, yp) else 1
            if place[q] == 2:
                ok = False
        settled, ok, g, _, _ = _steer(ok, hs, dx, dy, trk, cos_t, sin_t, c_par, c_perp,
                                      has_currents, c0, c1, c2, min_speed, max_steps,
                                      heading_tol, residual_tol)
        if not settled:
            return False
        k = 1.0
        if has_scale:
            if place_scale[q, 1] != place_scale[q, 1]:      # (NaN: not looked up yet)
                k, inside = _scale_at(kx, ky, kval, xp, yp)
                place_scale[q, 0], place_scale[q, 1] = k, 1.0 if inside else 0.0
            k = place_scale[q, 0]
            ok = ok and place_scale[q, 1] == 1.0
        speed = (g if ok else 0.0) * k if has_scale else (g if ok else 0.0)
        good[p] = ok and math.isfinite(speed) and speed > 0.0
        psi[p] = 1.0 / speed if good[p] else np.inf
    return True


@numba.njit(cache=True)
def _avoid_kernel(x, y, track, t, waves, nv, has_scale, scale_grid, land, c0, c1, c2, prm,
                  min_speed, ground, heading, water, feasible, scale):
    """
    Fill :func:`_made_good_avoiding`'s outputs per point (no current: the heading is the track).

    The order of :meth:`Sea.made_good`'s numpy path for a model that is not
    compiled there: the track and position made finite, the waves (inside
    their box, with data; the period where ``nv`` is 4, else NaN), land, the
    relative direction ``rel = from − φ`` (0 where the waves have none),
    eq. 11's ``V = KN_MS·(c0 − (c1 + c2·cos rel)·H)``, the circular's safe
    speed at most V (:func:`imo_avoidance.safe_speed`), 0 where not finite,
    ``G = V``, the chart scale.
    """
    wx, wxi, wy, wyi, wt, wcoef, wnan = waves
    kx, ky, kval = scale_grid
    buf = np.empty((4, 1))
    lo = np.empty(7)
    hi = np.empty(7)
    to_kn = 1.0 / KN_MS
    for p in range(track.size):
        raw = track[p]
        ok = math.isfinite(raw)
        trk = raw if ok else 0.0
        xp, yp, tp = x[p], y[p], t[p]
        if not math.isfinite(xp + yp + tp):
            ok = False
            xp, yp, tp = 0.0, 0.0, 0.0
        hs = dx = dy = 0.0
        period = math.nan
        if fields._cubic_point(xp, yp, tp, wx, wxi, wy, wyi, wt, True, wcoef, nv, wnan, True, 0,
                               fields.UNDEFINED_DIRECTION, buf, 0):
            hs, dx, dy = buf[0, 0], buf[1, 0], buf[2, 0]
            if not (math.isfinite(hs) and math.isfinite(dx) and math.isfinite(dy)):
                ok = False                  # no data (the bilinear NaN rule)
                hs = dx = dy = 0.0
            elif nv == 4:
                period = buf[3, 0]
        else:
            ok = False                      # outside the waves' box
        squared = dx * dx + dy * dy
        defined = squared >= DEFINED_SQUARED or math.hypot(dx, dy) >= fields.UNDEFINED_DIRECTION
        if ok and land[1].size > 1 and _on_land(land, xp, yp):
            ok = False
        rel = math.atan2(-dy, -dx) - trk if defined else 0.0
        v0 = KN_MS * (c0 - (c1 + c2 * math.cos(rel)) * (hs / FT_M))
        speed = imo_avoidance.safe_speed(v0, hs, rel, period, prm, to_kn, lo, hi)
        if not math.isfinite(speed):
            speed = 0.0
        ok = ok and speed > 0.0 and speed > min_speed
        k = 1.0
        if has_scale:
            k, inside = _scale_at(kx, ky, kval, xp, yp)
            ok = ok and inside
        ground[p] = speed if ok else 0.0
        heading[p] = trk if ok else raw
        water[p] = speed
        feasible[p] = ok
        scale[p] = k


@numba.njit(cache=True)
def _has_data(xa, ya, ta, nan, x, y, t):
    """:meth:`WaveField.has_data` (held times) at a point inside the box: the bilinear NaN rule."""
    if nan.size == 0:
        return True
    ix, fx = _cell(xa, x)
    iy, fy = _cell(ya, y)
    k, ft = 0, 0.0
    if ta.size > 1:
        k, ft = _cell(ta, t)
    for s in range(2):
        wt = 1.0 - ft if s == 0 else ft
        m = k + s if ta.size > 1 else 0     # (the slab by index: no view per point)
        if wt != 0.0 and (((1.0 - fx) * (1.0 - fy) != 0.0 and nan[m, iy, ix])
                          or (fx * (1.0 - fy) != 0.0 and nan[m, iy, ix + 1])
                          or ((1.0 - fx) * fy != 0.0 and nan[m, iy + 1, ix])
                          or (fx * fy != 0.0 and nan[m, iy + 1, ix + 1])):
            return False
    return True


@numba.njit(cache=True)
def _navigable_kernel(x, y, t, waves, has_currents, currents, has_scale, scale_grid, land, out):
    """Fill :func:`navigable`: finite, inside every field's box, wave data, not land."""
    wx, wxi, wy, wyi, wt, wcoef, wnan = waves
    cx, cy = currents[0], currents[2]
    kx, ky = scale_grid[0], scale_grid[1]
    for p in range(x.size):
        xp, yp, tp = x[p], y[p], t[p]
        ok = math.isfinite(xp) and math.isfinite(yp) and math.isfinite(tp) and \
            _contains(wx, wy, xp, yp) and (not has_currents or _contains(cx, cy, xp, yp)) and \
            (not has_scale or _contains(kx, ky, xp, yp))
        ok = ok and _has_data(wx, wy, wt, wnan, xp, yp, tp)
        out[p] = ok and not (land[1].size > 1 and _on_land(land, xp, yp))


def navigable_grid(sea, xs, ys, t):
    """
    Return :func:`navigable` at every point ``(xs[i], ys[j])`` of a raster, (ys, xs), or None.

    The same verdict as :func:`navigable` of the meshgrid's points, bit for
    bit: each point's tests are functions of x alone or of y alone (a box's
    sides, a grid's cell and fraction, a land part's column or row) but for
    the look-ups that combine them, so they are taken once per column and per
    row (:func:`_navigable_grid_kernel`).  ``xs``, ``ys`` 1-D, ``t`` a scalar.
    None when the sea is not the kernels' kind.
    """
    pack = packed(sea)
    if pack is None:
        return None
    xs, ys = (_frozen_view(np.asarray(a, dtype=float).reshape(-1)) for a in (xs, ys))
    out = np.empty((ys.size, xs.size), dtype=bool)
    _navigable_grid_kernel(xs, ys, float(t), pack.waves, pack.has_currents, pack.currents,
                           pack.has_scale, pack.scale, pack.land, out)
    return out


@numba.njit(cache=True)
def _axis_parts(q, waves_axis, currents_axis, has_currents, scale_axis, has_scale, edges, off,
                step):
    """
    Return the tests of :func:`_navigable_kernel` that depend on one coordinate ``q`` only.

    ``(inside, cell, fraction, part_inside, part_cell)``: finite and inside
    the waves', currents' and chart scale's boxes along this axis
    (:func:`_contains`' sides), the waves' cell and fraction (:func:`_cell`,
    as :func:`_has_data` takes them), and per land part whether ``q`` lies
    within its edges and its cell (:func:`_edge_cell`), as :func:`_on_land`.
    """
    n_parts = off.size - 1
    inside = math.isfinite(q) and _within(waves_axis, q) and \
        (not has_currents or _within(currents_axis, q)) and \
        (not has_scale or _within(scale_axis, q))
    cell, frac = 0, 0.0
    if inside:
        cell, frac = _cell(waves_axis, q)
    part_inside = np.zeros(n_parts, dtype=np.bool_)
    part_cell = np.zeros(n_parts, dtype=np.int64)
    for m in range(n_parts):
        lo, hi = off[m], off[m + 1]
        if edges[lo] <= q <= edges[hi - 1]:
            part_inside[m] = True
            part_cell[m] = _edge_cell(q, edges, lo, hi, step[m])
    return inside, cell, frac, part_inside, part_cell


@numba.njit(cache=True)
def _within(axis, q):
    """One axis of :func:`_contains`: inside the cell-centre span (edge tolerance)."""
    tol = fields._EDGE_TOL * (axis[-1] - axis[0])
    return q >= axis[0] - tol and q <= axis[-1] + tol


@numba.njit(cache=True)
def _navigable_grid_kernel(xs, ys, t, waves, has_currents, currents, has_scale, scale_grid,
                           land, out):
    """
    Fill :func:`navigable_grid`: :func:`_navigable_kernel`'s tests, split by axis.

    Per point, as there: finite and inside every box (both axes), the
    bilinear NaN rule of :func:`_has_data` on the cell and fractions of its
    axes, and not land (:func:`_on_land`: a part whose edges hold both
    coordinates and whose cell there is land).
    """
    wx, wy, wt, wnan = waves[0], waves[2], waves[4], waves[6]
    cx, cy = currents[0], currents[2]
    kx, ky = scale_grid[0], scale_grid[1]
    cells, cell_off, nx, ny, x_edges, x_off, y_edges, y_off, x_step, y_step = land
    n_parts = nx.size
    n_x = xs.size
    x_in = np.zeros(n_x, dtype=np.bool_)
    x_cell = np.zeros(n_x, dtype=np.int64)
    x_frac = np.zeros(n_x)
    x_part_in = np.zeros((n_x, n_parts), dtype=np.bool_)
    x_part_cell = np.zeros((n_x, n_parts), dtype=np.int64)
    for i in range(n_x):
        x_in[i], x_cell[i], x_frac[i], x_part_in[i], x_part_cell[i] = _axis_parts(
            xs[i], wx, cx, has_currents, kx, has_scale, x_edges, x_off, x_step)
    k, ft = 0, 0.0
    if wt.size > 1:
        k, ft = _cell(wt, t)
    for j in range(ys.size):
        y_in, iy, fy, y_part_in, y_part_cell = _axis_parts(
            ys[j], wy, cy, has_currents, ky, has_scale, y_edges, y_off, y_step)
        row_ok = y_in and math.isfinite(t)
        for i in range(n_x):
            ok = row_ok and x_in[i]
            if ok and wnan.size > 0:
                ix, fx = x_cell[i], x_frac[i]
                for s in range(2):
                    wgt = 1.0 - ft if s == 0 else ft
                    m = k + s if wt.size > 1 else 0
                    if wgt != 0.0 and (((1.0 - fx) * (1.0 - fy) != 0.0 and wnan[m, iy, ix])
                                       or (fx * (1.0 - fy) != 0.0 and wnan[m, iy, ix + 1])
                                       or ((1.0 - fx) * fy != 0.0 and wnan[m, iy + 1, ix])
                                       or (fx * fy != 0.0 and wnan[m, iy + 1, ix + 1])):
                        ok = False
                        break
            if ok:
                for m in range(n_parts):
                    if x_part_in[i, m] and y_part_in[m] and \
                            cells[cell_off[m] + y_part_cell[m] * nx[m] + x_part_cell[i, m]]:
                        ok = False
                        break
            out[j, i] = ok

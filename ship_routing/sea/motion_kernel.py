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
:func:`ship_routing.sea.heading.newton_point` (eq. 11's Newton steps), and
``G = V·cos(α − φ) + c∥`` — so the answers are the same numbers, bit for
bit (no fast-math) where numpy's sin, cos and arctan2 are libm's, and within
round-off where numpy brings its own SIMD ones (AVX-512 builds).  What goes
is the few dozen array temporaries of every call, most of the time of a
planner's call of a few hundred points.

A point whose heading needs the bisection (a current as strong as the
ship, a Newton step that does not settle) sends its whole call back to the
numpy path, as does any other sea (:func:`packed` is None).
"""

import math

import numba
import numpy as np

from ship_routing.sea import fields
from ship_routing.sea import hazards
from ship_routing.sea import heading as heading_kernel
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
#: :func:`_made_good_kernel`'s ``kept`` without :class:`FixedPoints` (no slots).
_NO_KEPT = (np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros((0, 3, 2)),
            np.zeros((0, 2), dtype=bool), np.zeros(0, dtype=np.int64), np.zeros((0, 2, 2)),
            np.zeros((0, 2), dtype=bool))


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


def _source(sea):
    return (sea.ship, sea.waves, sea.currents, sea.land, sea.chart_scale)


def packed(sea):
    """
    Return the kernels' arguments for ``sea`` (cached on it), or None if its kind is not theirs.

    Theirs: Hamilton's continuous model, no fixed heading, points outside a
    field infeasible, cubic :class:`WaveField` waves, no current or a cubic
    :class:`CurrentField`, a :class:`ScalarField` chart scale or none, land
    masks or none.
    """
    cached = getattr(sea, '_kernel_fields', None)
    if cached is not None and all(a is b for a, b in zip(cached.source, _source(sea))):
        return cached
    if not (type(sea.ship) is speed_models.ContinuousWaveModel and sea.fixed_heading is None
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
    residual tolerance (m/s))``.
    None when the sea is not the kernel's kind (:func:`packed`), when
    ``track`` has dimensions the positions have not (several directions per
    sample: the numpy path samples once for all) or when a point needs the
    bisection; the caller then takes the numpy path.  ``scale`` is None
    without a chart scale field.
    """
    pack = packed(sea)
    if pack is None:
        return None
    x, y, track, t = (np.asarray(a, dtype=float) for a in (x, y, track, t))
    shape = np.broadcast_shapes(x.shape, y.shape, track.shape, t.shape)
    if np.broadcast_shapes(x.shape, y.shape, t.shape) != shape:
        return None
    ship = sea.ship
    n = math.prod(shape)
    ground, heading, water, scale = (np.empty(n) for _ in range(4))
    feasible = np.empty(n, dtype=bool)
    done = _made_good_kernel(
        _flat(x, shape), _flat(y, shape), _flat(track, shape), _flat(t, shape), pack.waves,
        pack.has_currents, pack.currents, pack.has_scale, pack.scale, pack.land,
        float(ship.c0_kn), float(ship.c1_kn_per_ft), float(ship.c2_kn_per_ft),
        float(sea.min_speed_ms), int(limits[0]), float(limits[1]), float(limits[2]), ground,
        heading, water, feasible, scale, _NO_KEPT)
    if not done:
        return None
    return (ground.reshape(shape), heading.reshape(shape), water.reshape(shape),
            feasible.reshape(shape), scale.reshape(shape) if pack.has_scale else None)


class FixedPoints:
    """
    :func:`made_good` at fixed positions and tracks, asked again and again at new times.

    A leg's quadrature points are priced at the times of successive passes of
    its implicit time (:mod:`ship_routing.solve.polish`): here each point
    keeps its splines' spatial sums for the two slabs around its last time
    (:func:`_sample`), and a new time in those slabs costs only the time
    interpolation — the answers are :func:`made_good`'s, number for number.
    ``x``, ``y``, ``track`` arrays of one shape (the points); ``check()``, if
    given, is called before every answer (a cancellation poll).
    """

    def __init__(self, sea, pack, x, y, track, limits, check=None):
        self.sea, self.pack, self.check = sea, pack, check
        self.shape = np.shape(x)
        # (Read-only, as made_good's: one compiled type of the kernel.)
        self.x, self.y, self.track = (_frozen_view(np.reshape(a, -1)) for a in (x, y, track))
        n = self.x.size
        self.slots = np.arange(n).reshape(self.shape)
        ship = sea.ship
        self.constants = (float(ship.c0_kn), float(ship.c1_kn_per_ft), float(ship.c2_kn_per_ft),
                          float(sea.min_speed_ms), int(limits[0]), float(limits[1]),
                          float(limits[2]))
        self.kept = (self.slots.reshape(-1), np.full(n, -1, dtype=np.int64),
                     np.empty((n, 3, 2)), np.zeros((n, 2), dtype=bool),
                     np.full(n, -1, dtype=np.int64), np.empty((n, 2, 2)),
                     np.zeros((n, 2), dtype=bool))

    def made_good(self, t, rows=None):
        """
        Return the :class:`~ship_routing.sea.motion.SpeedMadeGood` of the points at ``t``.

        ``rows`` (indices along the first axis, or None for all): the points
        of those rows only, ``t`` of their shape.  A point that needs the
        bisection is answered by the sea's own ``made_good`` (the whole call).
        """
        from ship_routing.sea.motion import SpeedMadeGood
        if self.check is not None:
            self.check()
        if rows is None:
            shape, kept = self.shape, self.kept
            x, y, track = self.x, self.y, self.track
        else:
            slots = self.slots[rows]
            shape = slots.shape
            slots = slots.reshape(-1)
            kept = (slots,) + self.kept[1:]
            x, y, track = (_frozen_view(a[slots]) for a in (self.x, self.y, self.track))
        t = _flat(t, shape)
        pack = self.pack
        n = x.size
        ground, heading, water, scale = (np.empty(n) for _ in range(4))
        feasible = np.empty(n, dtype=bool)
        done = _made_good_kernel(
            x, y, track, t, pack.waves, pack.has_currents, pack.currents, pack.has_scale,
            pack.scale, pack.land, *self.constants, ground, heading, water, feasible, scale,
            kept)
        if not done:
            return self.sea.made_good(x.reshape(shape), y.reshape(shape), track.reshape(shape),
                                      t.reshape(shape))
        return SpeedMadeGood(ground_speed=ground.reshape(shape), heading=heading.reshape(shape),
                             water_speed=water.reshape(shape), feasible=feasible.reshape(shape),
                             chart_scale=scale.reshape(shape) if pack.has_scale else None)


def fixed_points(sea, x, y, track, limits, check=None):
    """
    Return a :class:`FixedPoints` of ``sea`` at these points, or None (not the kernel's kind).

    Hamilton's continuous model itself only (the kind :func:`packed` takes).
    """
    pack = packed(sea)
    if pack is None or type(sea.ship) is not speed_models.ContinuousWaveModel:
        return None
    x, y, track = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, track)))
    return FixedPoints(sea, pack, x, y, track, limits, check)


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
def _sample(x, y, t, grid, nv, wave, out, slot, kept_k, kept_sum, kept_nan):
    """
    Write a cubic field's values at (x, y, t) into ``out[:nv, 0]`` as :func:`fields._cubic_point`.

    ``slot`` >= 0: a :class:`FixedPoints` point, always at this position.  Its
    sums over the spline's 4 x 4 coefficients in the two slabs of time slab
    ``kept_k[slot]`` are kept (``kept_sum[slot, v, s]``, with the NaN rule's
    answer per slab ``kept_nan[slot, s]``): asked at another time in those
    slabs only the time interpolation is done again — the same operations
    on the same numbers as :func:`fields._cubic_point`, so the same values.
    """
    xa, x_inv, ya, y_inv, ta, coef, nan_mask = grid
    if slot < 0:
        return fields._cubic_point(x, y, t, xa, x_inv, ya, y_inv, ta, True, coef, nv, nan_mask,
                                   wave, 0, fields.UNDEFINED_DIRECTION, out, 0)
    x_tol = fields._EDGE_TOL * (xa[-1] - xa[0])
    y_tol = fields._EDGE_TOL * (ya[-1] - ya[0])
    if not (x >= xa[0] - x_tol and x <= xa[-1] + x_tol
            and y >= ya[0] - y_tol and y <= ya[-1] + y_tol and math.isfinite(t)):
        return False
    k, ft = 0, 0.0
    if ta.size > 1:
        k, ft = fields._find(ta, 0.0, min(max(t, ta[0]), ta[-1]))
    if kept_k[slot] != k:
        i, fx = fields._find(xa, x_inv, min(max(x, xa[0]), xa[-1]))
        j, fy = fields._find(ya, y_inv, min(max(y, ya[0]), ya[-1]))
        wx = fields._weights(fx, False)
        wy = fields._weights(fy, False)
        for s in range(2 if ta.size > 1 else 1):
            for v in range(nv):
                acc = 0.0
                for b in range(4):
                    acc += wy[b] * (wx[0] * coef[v, k + s, j + b, i]
                                    + wx[1] * coef[v, k + s, j + b, i + 1]
                                    + wx[2] * coef[v, k + s, j + b, i + 2]
                                    + wx[3] * coef[v, k + s, j + b, i + 3])
                kept_sum[slot, v, s] = acc
            kept_nan[slot, s] = nan_mask.size > 0 and (
                (nan_mask[k + s, j, i] and fx < 1.0 and fy < 1.0)
                or (nan_mask[k + s, j, i + 1] and fx > 0.0 and fy < 1.0)
                or (nan_mask[k + s, j + 1, i] and fx < 1.0 and fy > 0.0)
                or (nan_mask[k + s, j + 1, i + 1] and fx > 0.0 and fy > 0.0))
        kept_k[slot] = k
    bad = False
    for v in range(nv):
        total = 0.0
        for s in range(2):
            wt = 1.0 - ft if s == 0 else ft
            if wt == 0.0:
                continue
            total += wt * kept_sum[slot, v, s]
            if v == 0:
                bad = bad or kept_nan[slot, s]
        out[v, 0] = total
    if bad:
        out[0, 0] = np.nan
    if wave:
        if out[0, 0] < 0.0:
            out[0, 0] = 0.0
        norm = math.hypot(out[1, 0], out[2, 0])
        if norm >= fields.UNDEFINED_DIRECTION:
            out[1, 0] /= norm
            out[2, 0] /= norm
        else:
            out[1, 0] = 0.0
            out[2, 0] = 0.0
    return True


@numba.njit(cache=True)
def _made_good_kernel(x, y, track, t, waves, has_currents, currents, has_scale, scale_grid,
                      land, c0, c1, c2, min_speed, max_steps, heading_tol, residual_tol,
                      ground, heading, water, feasible, scale, kept):
    """
    Fill the outputs of :func:`made_good` per point; return False if a point needs the bisection.

    The order of :meth:`Sea.made_good`'s numpy path: the track and position
    made finite, the current (inside its box) split along and across the
    track, the waves (inside their box, with data) and the direction they come
    from, land, the heading (Newton, eq. 11) and ``G``, the chart scale.
    ``kept``: :class:`FixedPoints`' slots of the points and their splines' kept sums
    (``_NO_KEPT``: none).
    """
    wx, wxi, wy, wyi, wt, wcoef, wnan = waves
    cx, cxi, cy, cyi, ct, ccoef, cnan = currents
    kx, ky, kval = scale_grid
    buf = np.empty((3, 1))
    last, cos_t, sin_t = np.nan, 1.0, 0.0
    for p in range(track.size):
        raw = track[p]
        ok = math.isfinite(raw)
        trk = raw if ok else 0.0
        if trk != last:                     # (a leg's points share its course)
            last, cos_t, sin_t = trk, math.cos(trk), math.sin(trk)
        xp, yp, tp = x[p], y[p], t[p]
        slot = kept[0][p] if kept[0].size > 0 else -1
        if not math.isfinite(xp + yp + tp):
            ok = False
            xp, yp, tp = 0.0, 0.0, 0.0
            slot = -1                       # (not the slot's position)
        c_par = c_perp = 0.0
        if has_currents:
            u = v = 0.0
            if _sample(xp, yp, tp, currents, 2, False, buf, slot, kept[4], kept[5], kept[6]):
                u, v = buf[0, 0], buf[1, 0]
            else:
                ok = False
            c_par = u * cos_t + v * sin_t
            c_perp = -u * sin_t + v * cos_t
            if not (math.isfinite(c_par) and math.isfinite(c_perp)):
                ok = False
                c_par = c_perp = 0.0
        hs = dx = dy = 0.0
        if _sample(xp, yp, tp, waves, 3, True, buf, slot, kept[1], kept[2], kept[3]):
            hs, dx, dy = buf[0, 0], buf[1, 0], buf[2, 0]
            if not (math.isfinite(hs) and math.isfinite(dx) and math.isfinite(dy)):
                ok = False                  # no data (the bilinear NaN rule)
                hs = dx = dy = 0.0
        else:
            ok = False                      # outside the waves' box
        squared = dx * dx + dy * dy
        # (|d|² above the threshold proves |d| is: motion's test by the squares.)
        defined = squared >= DEFINED_SQUARED or math.hypot(dx, dy) >= fields.UNDEFINED_DIRECTION
        if ok and land[1].size > 1 and _on_land(land, xp, yp):
            ok = False
        h_ft = hs / FT_M
        if has_currents:
            from_angle = math.atan2(-dy, -dx)
            speed = heading_kernel._speed(c0, c1, c2, KN_MS, h_ft,
                                          from_angle - trk if defined else 0.0)
            alpha = trk
            if ok and c_perp != 0.0:
                status, alpha, v_alpha = heading_kernel.newton_point(
                    h_ft, from_angle, defined, trk, c_perp, c0, c1, c2, KN_MS, max_steps,
                    heading_tol, residual_tol)
                if status != heading_kernel.SETTLED:
                    return False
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
        k = 1.0
        if has_scale:
            if _contains(kx, ky, xp, yp):
                k = _bilinear(kx, ky, kval, xp, yp)
            else:
                ok = False
        ground[p] = g if ok else 0.0
        heading[p] = alpha if ok else raw
        water[p] = w
        feasible[p] = ok
        scale[p] = k
    return True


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
        m = nan[k + s] if ta.size > 1 else nan[0]
        if wt != 0.0 and (((1.0 - fx) * (1.0 - fy) != 0.0 and m[iy, ix])
                          or (fx * (1.0 - fy) != 0.0 and m[iy, ix + 1])
                          or ((1.0 - fx) * fy != 0.0 and m[iy + 1, ix])
                          or (fx * fy != 0.0 and m[iy + 1, ix + 1])):
            return False
    return True


@numba.njit(cache=True)
def _navigable_kernel(x, y, t, waves, has_currents, currents, has_scale, scale_grid, land, out):
    """Fill :func:`navigable`: finite, inside every field's box, wave data, not land."""
    for p in range(x.size):
        out[p] = _navigable_point(x[p], y[p], t[p], waves, has_currents, currents, has_scale,
                                  scale_grid, land)


@numba.njit(cache=True)
def _navigable_point(xp, yp, tp, waves, has_currents, currents, has_scale, scale_grid, land):
    """:func:`navigable` at one point."""
    wx, wy, wt, wnan = waves[0], waves[2], waves[4], waves[6]
    cx, cy = currents[0], currents[2]
    kx, ky = scale_grid[0], scale_grid[1]
    ok = math.isfinite(xp) and math.isfinite(yp) and math.isfinite(tp) and \
        _contains(wx, wy, xp, yp) and (not has_currents or _contains(cx, cy, xp, yp)) and \
        (not has_scale or _contains(kx, ky, xp, yp))
    ok = ok and _has_data(wx, wy, wt, wnan, xp, yp, tp)
    return ok and not (land[1].size > 1 and _on_land(land, xp, yp))


#: Cells per side of a block of :func:`sailable`'s bounds (a bound holds for the whole block).
BOUND_BLOCK = 4
#: Margin (m/s) by which :func:`sailable`'s lower bounds must clear the feasibility limits.
BOUND_MARGIN_MS = 1e-6
#: Relative allowance on a bound for the round-off of the spline's weighted sums.
BOUND_ROUNDOFF = 1e-9


@numba.njit(cache=True)
def _block_bounds(coef, nv, absolute, block):
    """
    Return the largest coefficient (or |coefficient|) per value, slab and block of cells.

    ``coef`` (values, nt, ny + 2, nx + 2) of a padded cubic B-spline: the
    value in cell (j, i) is a weighted mean of ``coef[v, k, j:j + 4, i:i + 4]``
    (weights >= 0, summing to 1), so no value in the block's cells exceeds the
    block's entry.  A NaN coefficient makes the entry +inf (no bound).
    """
    nt, rows, cols = coef.shape[1], coef.shape[2], coef.shape[3]
    nby = (rows - 3 + block - 1) // block
    nbx = (cols - 3 + block - 1) // block
    out = np.full((nv, nt, nby, nbx), -np.inf)
    for v in range(nv):
        for k in range(nt):
            for jb in range(nby):
                for ib in range(nbx):
                    top = -np.inf
                    for j in range(jb * block, min(rows, jb * block + block + 3)):
                        for i in range(ib * block, min(cols, ib * block + block + 3)):
                            c = coef[v, k, j, i]
                            if absolute:
                                c = abs(c)
                            if c != c:
                                top = np.inf
                            elif c > top:
                                top = c
                    out[v, k, jb, ib] = top
    return out


def _bounds(pack):
    """Return the block bounds of hs and of the current's |u|, |v| (cached on each field)."""
    tables = []
    for field, grid, nv, absolute in ((pack.source[1], pack.waves, 1, False),
                                      (pack.source[2], pack.currents, 2, True)):
        if field is None:
            tables.append(_frozen_view(np.zeros((2, 1, 1, 1))))
            continue
        coef = grid[5].base if grid[5].base is not None else grid[5]
        cached = getattr(field, '_kernel_bounds', None)
        if cached is None or cached[0] is not coef:
            # (Keyed by the coefficients' array: the same field, the same splines.)
            cached = (coef, _frozen_view(_block_bounds(grid[5], nv, absolute, BOUND_BLOCK)))
            field._kernel_bounds = cached
        tables.append(cached[1])
    return tables[0][0], tables[1]


def sailable(sea, ax, ay, bx, by, t, counts, yaw):
    """
    Return ``(sailable, undecided)`` per segment A→B from its dense samples, or None.

    The answer of :func:`ship_routing.solve.legs.segments_sailable`'s dense
    samples (``counts`` per segment, ends included, evenly spaced as there;
    ``t`` and ``yaw`` per segment) without its sample arrays: per sample the
    :func:`navigable` test, then feasibility proved by bounds — the largest
    wave height ``H`` and current ``C`` the splines can give in the sample's
    block (:func:`_block_bounds`) leave eq. 11's slowest speed
    ``V_lo = k·(c0 − (c1 + |c2|)·H)`` above the steerage floor and ``C``,
    and ``√(V_lo² − C²) − C > 0`` (no heading's V is below V_lo, so the
    current is held and G > 0), each by ``BOUND_MARGIN_MS``; a segment stops
    at its first sample not navigable.  A segment whose samples are all
    navigable but not all proved is *undecided* (the caller samples it as
    before); a segment proved is then asked the land mask's exact cells
    (:meth:`LandMask.segments_hit` of every part, as
    :func:`~ship_routing.solve.legs.segments_on_land`).  ``yaw`` None:
    navigable samples and cells only (``segments_navigable``; the ship is not
    asked).  None when the sea is not the kernel's kind (Hamilton's model
    itself to sail), the mask's ``segments_hit`` is its own or a segment is
    not finite.
    """
    pack = packed(sea)
    sail = yaw is not None
    if pack is None or (sail and type(sea.ship) is not speed_models.ContinuousWaveModel):
        return None
    hit = _hit_parts(sea.land)
    arrays = [_frozen_view(a) for a in (ax, ay, bx, by, t, yaw if sail else np.zeros(np.size(ax)))]
    if hit is None or not np.isfinite(arrays[0] + arrays[1] + arrays[2] + arrays[3]).all():
        return None
    ship = sea.ship
    waves_bound, current_bound = _bounds(pack)
    state = np.empty(arrays[0].size, dtype=np.int8)
    _sailable_kernel(*arrays[:5], _frozen_view(counts, np.int64), pack.waves, pack.has_currents,
                     pack.currents, pack.has_scale, pack.scale, pack.land, sail, waves_bound,
                     current_bound, BOUND_BLOCK, float(ship.c0_kn) if sail else 0.0,
                     float(ship.c1_kn_per_ft) if sail else 0.0,
                     float(ship.c2_kn_per_ft) if sail else 0.0, float(sea.min_speed_ms), state)
    out = state == 1
    for part in hit:
        # The exact cells of the land mask (legs.segments_on_land), for the segments left.
        k = np.flatnonzero(out)
        if k.size == 0:
            break
        on = np.zeros(k.size, dtype=bool)
        fields._segments_hit_kernel(*(a[k] for a in arrays[:4]), *part._kernel_grid(), on)
        out[k[on]] = False
    return out, state == 2


def _hit_parts(land):
    """
    Return the :class:`LandMask` parts whose ``segments_hit`` together are ``land``'s, or None.

    (``[]`` without land; None for a mask whose ``segments_hit`` is its own.)
    """
    if land is None:
        return []
    if type(land).segments_hit is hazards.HazardMask.segments_hit and hasattr(land, 'masks'):
        parts = []
        for mask in land.masks:
            more = _hit_parts(mask)
            if more is None:
                return None
            parts.extend(more)
        return parts
    if isinstance(land, fields.LandMask) and \
            type(land).segments_hit is fields.LandMask.segments_hit:
        return [land]
    return None


@numba.njit(cache=True)
def _block_bound(bound, grid, x, y, t, block):
    """
    Return the bound of :func:`_block_bounds`' table ``bound`` at (x, y, t) (both slabs).

    +inf where the spline's value there is NaN by :func:`fields._cubic_point`'s
    rule (the same cell, fractions and slabs; no bound then).
    """
    xa, x_inv, ya, y_inv, ta, nan = grid[0], grid[1], grid[2], grid[3], grid[4], grid[6]
    i, fx = fields._find(xa, x_inv, min(max(x, xa[0]), xa[-1]))
    j, fy = fields._find(ya, y_inv, min(max(y, ya[0]), ya[-1]))
    k, ft = 0, 0.0
    if ta.size > 1:
        k, ft = fields._find(ta, 0.0, min(max(t, ta[0]), ta[-1]))
    if nan.size > 0:
        for s in range(2):
            if (1.0 - ft if s == 0 else ft) == 0.0:
                continue
            if (nan[k + s, j, i] and fx < 1.0 and fy < 1.0) or \
                    (nan[k + s, j, i + 1] and fx > 0.0 and fy < 1.0) or \
                    (nan[k + s, j + 1, i] and fx < 1.0 and fy > 0.0) or \
                    (nan[k + s, j + 1, i + 1] and fx > 0.0 and fy > 0.0):
                return np.inf
    if ta.size > 1:
        return max(bound[k, j // block, i // block], bound[k + 1, j // block, i // block])
    return bound[0, j // block, i // block]


@numba.njit(cache=True)
def _sailable_kernel(ax, ay, bx, by, t, counts, waves, has_currents, currents, has_scale,
                     scale_grid, land, sail, waves_bound, current_bound, block, c0, c1, c2,
                     min_speed, out):
    """
    Fill :func:`sailable`: 1 sailable, 0 not, 2 undecided (``sail`` False: navigable only).

    Undecided: a sample the bounds cannot prove feasible before any sample fails.
    """
    slope = c1 + abs(c2)
    for s in range(ax.size):
        n = counts[s]
        out[s] = 1
        for q in range(n):
            frac = q / (n - 1.0)
            x = ax[s] + frac * (bx[s] - ax[s])
            y = ay[s] + frac * (by[s] - ay[s])
            if not _navigable_point(x, y, t[s], waves, has_currents, currents, has_scale,
                                    scale_grid, land):
                out[s] = 0
                break
            # (Navigable: finite, inside every box, with wave data, not land.)
            if not sail or out[s] == 2:
                continue
            h = max(_block_bound(waves_bound, waves, x, y, t[s], block), 0.0)
            c = 0.0
            if has_currents:
                cu = _block_bound(current_bound[0], currents, x, y, t[s], block)
                cv = _block_bound(current_bound[1], currents, x, y, t[s], block)
                c = math.sqrt(cu * cu + cv * cv) * (1.0 + BOUND_ROUNDOFF) + BOUND_MARGIN_MS
            v_lo = KN_MS * (c0 - slope * h * (1.0 + BOUND_ROUNDOFF) / FT_M)
            if not (slope >= 0.0 and v_lo > min_speed + BOUND_MARGIN_MS and v_lo > c
                    and math.sqrt(v_lo * v_lo - c * c) - c > BOUND_MARGIN_MS):
                out[s] = 2              # (still navigable everywhere? then sampled)

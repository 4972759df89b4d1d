# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Sea fields on a regular chart grid: validation and interpolation (SPEC §6 layout).

Grids are rectilinear: ``x`` (nx,) and ``y`` (ny,) strictly increasing cell
centres in chart metres (not necessarily evenly spaced), ``t`` (nt,) strictly
increasing seconds after the field's reference time, values shaped
``(nt, ny, nx)`` (rows in increasing y, x fastest, one slab per time).
Sampling is linear in time between slabs and, in space, either bilinear
(``interpolation='linear'``) or a cubic B-spline (``'cubic'``, the default of
:class:`WaveField` and :class:`CurrentField`; see :func:`_spline_coefficients`
and :func:`_cubic_kernel`).  Fields copy their inputs to float64 and make them
read-only.

Cubic interpolation, precisely: each slab of each value is interpolated in
*index space* by the tensor-product cubic B-spline on unit knots through
every node, with not-a-knot ends (natural ends on an axis of 3 nodes; an
axis of 2 is linear) (:func:`_prefilter`); a coordinate is first mapped to
its fractional index on the axis (piecewise linear, as
``np.interp(q, axis, arange(n))``).  So the interpolant passes through every
node, reproduces a field cubic in the indices exactly up to the edges (any
cubic polynomial field on evenly spaced axes), has continuous first and
second derivatives in the index, and its error on a smooth field is O(h⁴).
On an unevenly spaced axis the derivative in metres jumps at a node by the
ratio of the spacings either side.  The 4 x 4 weights of a point are
computed once and shared by every value and both time slabs (one compiled
pass, numba: about 5 times faster than the bilinear numpy path and than
``scipy.ndimage.map_coordinates``; benchmarks/interpolation_benchmark.py).
NaN ``hs`` (no data) does not spread: NaN cells are filled from the nearest
valid cell (in index space) before the spline is fitted, and a sample is NaN
exactly where the bilinear rule says so (some bilinear corner with non-zero
weight, in a slab with non-zero weight, is NaN).  Cubic overshoot may take
``hs`` slightly below zero near steep gradients: it is floored at 0 (the one
intended floor; no other value is clipped).

Also here: analytic seas that stand in for fields (anything whose
``sample(x, y, t)`` returns a :class:`WaveSample` or :class:`CurrentSample`
will do), each with a ``to_*_field(x, y)`` that samples it on a grid.
"""

import collections
import copy
import math

import numba
import numpy as np
from scipy import linalg, ndimage

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.validation import finite

#: Significant wave height (m), unit direction travelled toward, peak period (s or None).
WaveSample = collections.namedtuple('WaveSample', ['hs', 'dir_x', 'dir_y', 'tp'])
#: Current (m/s) toward +x and +y.
CurrentSample = collections.namedtuple('CurrentSample', ['u', 'v'])
#: Wind at 10 m (m/s) blowing toward +x and +y.
WindSample = collections.namedtuple('WindSample', ['u', 'v'])

#: An interpolated wave-direction vector shorter than this has no direction:
#: it is returned as (0, 0) (e.g. half way between opposite directions).
UNDEFINED_DIRECTION = 1e-6
#: A direction vector whose length is within this of 1 is stored as given (unit already).
UNIT_TOL = 1e-6
#: Points this fraction of an axis' span outside it count as on its edge.
_EDGE_TOL = 1e-9


def _frozen(array):
    """Return a read-only float64 copy."""
    out = np.array(array, dtype=float, copy=True)
    out.setflags(write=False)
    return out


def _float_copy(values):
    """
    Return a float64 copy of ``values``, a signalling NaN read as a quiet one.

    A float32 array from a message can hold signalling NaNs (hostile bytes),
    whose cast raises the floating-point 'invalid' flag; they are NaN like
    any other, which the callers' checks judge, so the flag says nothing.
    """
    with np.errstate(invalid='ignore'):
        return np.array(values, dtype=float, copy=True)


def _axis(name, values, min_len, unit):
    """Validate a strictly increasing finite 1-D axis."""
    try:
        arr = _float_copy(values)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a 1-D array of numbers, got {values!r}') from None
    if arr.ndim != 1 or arr.size < min_len:
        raise ValueError(f'{name} must be a 1-D array of at least {min_len} values, '
                         f'got shape {arr.shape}')
    if not np.isfinite(arr).all():
        bad = np.flatnonzero(~np.isfinite(arr))[0]
        raise ValueError(f'{name} must be finite, got {float(arr[bad])!r} at index {bad}')
    steps = np.diff(arr)
    if (steps <= 0.0).any():
        bad = np.flatnonzero(steps <= 0.0)[0]
        raise ValueError(f'{name} must increase strictly, got {float(arr[bad])!r} {unit} then '
                         f'{float(arr[bad + 1])!r} {unit} at index {bad + 1}')
    arr.setflags(write=False)
    return arr


def _values(name, values, shape, allow_nan=False, minimum=None):
    """
    Validate a value array shaped ``(nt, ny, nx)`` (or ``(ny, nx)`` when nt = 1).

    A read-only float64 array owning its data (another field's values, or
    a reader's handed over) is taken as it is: nobody holds a writeable
    reference to it.  Any other is copied.
    """
    try:
        if (isinstance(values, np.ndarray) and values.dtype == np.float64
                and values.base is None and not values.flags.writeable):
            arr = values
        else:
            arr = _float_copy(values)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be an array of numbers, got {values!r}') from None
    if arr.ndim == 2 and shape[0] == 1:
        arr = arr[np.newaxis]
    if arr.shape != shape:
        raise ValueError(f'{name} must have shape (nt, ny, nx) = {shape} (or (ny, nx) when '
                         f'nt = 1), got {arr.shape}')
    bad = ~np.isfinite(arr)
    if allow_nan:
        bad &= ~np.isnan(arr)
    if bad.any():
        k = tuple(int(i) for i in np.argwhere(bad)[0])
        rule = 'finite (NaN = no data)' if allow_nan else 'finite'
        raise ValueError(f'{name} must be {rule}, got {float(arr[k])!r} at index {k}')
    if minimum is not None and (arr < minimum).any():
        k = tuple(int(i) for i in np.argwhere(arr < minimum)[0])
        raise ValueError(f'{name} must be >= {minimum}, got {float(arr[k])!r} at index {k}')
    arr.setflags(write=False)
    return arr


def _unit_directions(dir_x, dir_y, hs):
    """
    Return read-only unit direction vectors; (0, 0) stays (no direction).

    Vectors already of unit length to ``UNIT_TOL`` are kept as they are
    (so that a field survives a float32 message unchanged); the others are
    divided by their length (scaled by their larger component first, so
    that 1e308 does not overflow).  A zero vector is kept: no direction, as
    :meth:`WaveField.sample` returns where directions cancel (a storm's eye);
    the message door refuses one where hs > 0.
    """
    # A slab at a time: the temporaries are a slab's, not the whole field's (a 21-slab
    # ocean forecast); each element's arithmetic is the same.
    fixes = [_not_unit(sx, sy) for sx, sy in zip(_slabs(dir_x), _slabs(dir_y))]
    if not any(fix.size for fix in fixes):
        return dir_x, dir_y
    ux, uy = np.array(dir_x), np.array(dir_y)
    for fix, tx, ty in zip(fixes, _slabs(ux), _slabs(uy)):
        fx, fy = tx.flat[fix], ty.flat[fix]
        big = np.maximum(np.abs(fx), np.abs(fy))
        fx, fy = fx / big, fy / big
        norm = np.hypot(fx, fy)
        tx.flat[fix], ty.flat[fix] = fx / norm, fy / norm
    ux.setflags(write=False)
    uy.setflags(write=False)
    return ux, uy


def _not_unit(dir_x, dir_y):
    """
    Return the flat indices of the vectors whose length is not 1 to ``UNIT_TOL``, nor 0.

    The length by ``np.hypot`` (as the vectors are then divided), asked only
    of the vectors whose squared length (cheaper) is not 1 to 1.9 ``UNIT_TOL``:
    a length within ``UNIT_TOL`` of 1 has a square within 2 ``UNIT_TOL``
    (+ 1e-12) of 1, which rounding moves by 1e-15, so none is missed.
    """
    with np.errstate(over='ignore', under='ignore'):      # an infinite square is kept
        square = np.multiply(dir_x, dir_x)
        square += np.multiply(dir_y, dir_y)
    square -= 1.0
    np.abs(square, out=square)
    maybe = np.flatnonzero(~(square <= 1.9 * UNIT_TOL))    # NaN too: hypot decides
    del square
    length = np.hypot(np.ravel(dir_x)[maybe], np.ravel(dir_y)[maybe])
    return maybe[(np.abs(length - 1.0) > UNIT_TOL) & (length != 0.0)]


def _slabs(values):
    """Return the slabs (views) of ``values`` (nt, ny, nx), or ``[values]`` with fewer axes."""
    return list(values) if np.ndim(values) >= 3 else [values]


def _coordinates(**named):
    """Broadcast named coordinates to float arrays, refusing non-finite values."""
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in named.values()))
    for name, arr in zip(named, arrays):
        if not np.isfinite(arr).all():
            bad = float(arr[~np.isfinite(arr)].flat[0])
            raise ValueError(f'{name} must be finite, got {bad!r}')
    return arrays


def _cell(axis, q, name, what, unit, hold=False):
    """
    Return the lower cell index and fraction of ``q`` on ``axis``, raising outside it.

    ``hold``: a ``q`` outside the axis takes its nearest end instead.
    """
    lo, hi = axis[0], axis[-1]
    if not hold:
        tol = _EDGE_TOL * (hi - lo)
        outside = (q < lo - tol) | (q > hi + tol)
        if outside.any():
            bad = float(q[outside].flat[0])
            raise ValueError(f'{name} = {bad!r} {unit} is outside the {what} {name} range '
                             f'[{float(lo)!r}, {float(hi)!r}] {unit}')
    q = np.clip(q, lo, hi)
    i = np.clip(np.searchsorted(axis, q, side='right') - 1, 0, axis.size - 2)
    frac = (q - axis[i]) / (axis[i + 1] - axis[i])
    return i, frac


def _times(t):
    """Validate the forecast times (default ``[0.0]``)."""
    return _axis('t', [0.0] if t is None else t, 1, 's')


INTERPOLATIONS = ('cubic', 'linear')


def _interpolation(interpolation):
    """Validate the interpolation keyword."""
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"interpolation must be 'cubic' or 'linear', got {interpolation!r}")
    return interpolation


def _prefilter(values, axis):
    """
    Return the padded cubic B-spline coefficients of ``values`` along ``axis`` (n + 2 of them).

    With unit knot spacing the spline is ``s(i + f) = Σ_b c[i − 1 + b]·w_b(f)``;
    the n coefficients at the nodes and the ghosts ``c[-1]``, ``c[n]`` solve
    ``(c[j−1] + 4 c[j] + c[j+1]) / 6 = v[j]`` at every node, closed by
    not-a-knot ends (continuous third derivative at the second and the last
    but one node; de Boor, *A Practical Guide to Splines*, ch. IV) when
    n >= 4, by natural ends (zero second derivative: ghosts
    ``2 c[0] − c[1]``, ``2 c[n−1] − c[n−2]``) when n <= 3.
    """
    moved = np.moveaxis(values, axis, -1)
    n = moved.shape[-1]
    rows = np.ascontiguousarray(moved).reshape(-1, n)
    if n >= 4:
        coef = np.empty((rows.shape[0], n + 2))
        _not_a_knot_rows(rows, coef)
    else:
        coef = rows
        if n == 3:
            band = np.array([[0.0, 0.0, 1.0 / 6.0], [1.0, 4.0 / 6.0, 1.0],
                             [1.0 / 6.0, 0.0, 0.0]])
            coef = linalg.solve_banded((1, 1), band, rows.T, check_finite=False).T
        coef = np.concatenate([2.0 * coef[:, :1] - coef[:, 1:2], coef,
                               2.0 * coef[:, -1:] - coef[:, -2:-1]], axis=1)
    return np.moveaxis(coef.reshape(moved.shape[:-1] + (n + 2,)), -1, axis)


@numba.njit(cache=True)
def _not_a_knot_rows(v, out):
    """
    Fill ``out`` (m, n + 2) with the not-a-knot coefficients ``c[-1] … c[n]`` of rows ``v`` (m, n).

    n >= 4.  Eliminating the ghosts, the end conditions give
    ``c[1] = (8 v[1] − v[0] − v[2]) / 6`` (and its mirror for ``c[n−2]``);
    the nodes 2 … n−3 leave a (1, 4, 1) tridiagonal system (Thomas'
    algorithm), then ``c[0]``, ``c[n−1]`` follow from the nodes 1 and n−2 and
    the ghosts from the not-a-knot conditions.
    """
    m, n = v.shape
    k = n - 4                                # interior unknowns c[2] … c[n−3]
    cp = np.empty(max(k, 1))
    if k > 0:
        cp[0] = 0.25
        for i in range(1, k):
            cp[i] = 1.0 / (4.0 - cp[i - 1])
    dp = np.empty(max(k, 1))
    for r in range(m):
        row = v[r]
        c = out[r, 1:n + 1]
        c[1] = (8.0 * row[1] - row[0] - row[2]) / 6.0
        c[n - 2] = (8.0 * row[n - 2] - row[n - 1] - row[n - 3]) / 6.0
        for i in range(k):
            d = 6.0 * row[i + 2]
            if i == 0:
                d -= c[1]
            if i == k - 1:
                d -= c[n - 2]
            dp[i] = d * 0.25 if i == 0 else (d - dp[i - 1]) * cp[i]
        for i in range(k - 1, -1, -1):
            c[i + 2] = dp[i] if i == k - 1 else dp[i] - cp[i] * c[i + 3]
        c[0] = 6.0 * row[1] - 4.0 * c[1] - c[2]
        c[n - 1] = 6.0 * row[n - 2] - c[n - 3] - 4.0 * c[n - 2]
        out[r, 0] = 4.0 * c[0] - 6.0 * c[1] + 4.0 * c[2] - c[3]
        out[r, n + 1] = 4.0 * c[n - 1] - 6.0 * c[n - 2] + 4.0 * c[n - 3] - c[n - 4]


def _fill_nan(slab, memo=None):
    """
    Return ``slab`` with NaN cells taking the value of the nearest valid cell (index space).

    ``memo`` (a dict, kept by the caller between slabs) holds the last NaN
    mask's nearest cells: a slab with the same NaN cells (a land mask fixed
    in time) reuses them instead of another distance transform.
    """
    missing = np.isnan(slab)
    if not missing.any():
        return slab
    if missing.all():
        return np.zeros_like(slab)
    if memo is not None and memo.get('missing') is not None \
            and np.array_equal(memo['missing'], missing):
        return np.take(slab, memo['nearest'])
    rows, cols = ndimage.distance_transform_edt(missing, return_distances=False,
                                                return_indices=True)
    nearest = rows * slab.shape[1] + cols
    if memo is not None:
        memo['missing'], memo['nearest'] = missing, nearest
    return np.take(slab, nearest)


def _spline_coefficients(values, memo=None, out=None):
    """
    Return the padded spline coefficients, ``(nt, ny + 2, nx + 2)``, of ``(nt, ny, nx)`` values.

    NaN cells are filled from the nearest valid cell first (:func:`_fill_nan`,
    ``memo`` passed on, and its scratch arrays).  ``out``: written there
    (and returned).  With ny, nx >= 4 slab by slab in one compiled pass
    (:func:`_not_a_knot_slab`), otherwise by :func:`_prefilter` along x
    then y: the same operations on every value, so the same bits.
    """
    nt, ny, nx = values.shape
    if out is None:
        out = np.empty((nt, ny + 2, nx + 2))
    if ny < 4 or nx < 4:
        filled = np.stack([_fill_nan(slab, memo) for slab in values])
        out[...] = _prefilter(_prefilter(filled, 2), 1)
        return out
    memo = {} if memo is None else memo
    if memo.get('scratch') is None or memo['scratch'][0].shape != (nx, ny):
        memo['scratch'] = (np.empty((nx, ny)), np.empty((nx + 2, ny)),
                           np.empty((ny, nx + 2)), np.empty((max(ny, nx) - 4, max(ny, nx) + 2)))
    for j, slab in enumerate(values):
        _not_a_knot_slab(np.ascontiguousarray(_fill_nan(slab, memo)), *memo['scratch'], out[j])
    return out


@numba.njit(cache=True)
def _not_a_knot_slab(v, vt, tmp, tmpt, dp, out):
    """
    Write the padded not-a-knot coefficients (ny + 2, nx + 2) of a slab ``v`` (ny, nx) to ``out``.

    ny, nx >= 4; ``vt`` (nx, ny), ``tmp`` (nx + 2, ny), ``tmpt`` (ny, nx + 2)
    and ``dp`` (at least (max − 4, max + 2)) scratch.  Along x, then along y,
    each by :func:`_not_a_knot_cols` on the transposed slab: every row and
    column takes :func:`_not_a_knot_rows`' operations in its order.
    """
    ny, nx = v.shape
    for r in range(ny):
        for c in range(nx):
            vt[c, r] = v[r, c]
    _not_a_knot_cols(vt, tmp, dp)
    for c in range(nx + 2):
        for r in range(ny):
            tmpt[r, c] = tmp[c, r]
    _not_a_knot_cols(tmpt, out, dp)


@numba.njit(cache=True)
def _not_a_knot_cols(v, out, dp):
    """
    Fill ``out`` (n + 2, m) with the not-a-knot coefficients of each column of ``v`` (n, m).

    :func:`_not_a_knot_rows` on the columns, all columns a step at a time
    (independent, so the loop runs over contiguous memory); ``dp`` scratch
    of at least (n − 4, m).  n >= 4.
    """
    n, m = v.shape
    k = n - 4                                # interior unknowns c[2] … c[n−3] (out[3] …)
    cp = np.empty(max(k, 1))
    if k > 0:
        cp[0] = 0.25
        for i in range(1, k):
            cp[i] = 1.0 / (4.0 - cp[i - 1])
    for r in range(m):
        out[2, r] = (8.0 * v[1, r] - v[0, r] - v[2, r]) / 6.0
        out[n - 1, r] = (8.0 * v[n - 2, r] - v[n - 1, r] - v[n - 3, r]) / 6.0
    for i in range(k):
        for r in range(m):
            d = 6.0 * v[i + 2, r]
            if i == 0:
                d -= out[2, r]
            if i == k - 1:
                d -= out[n - 1, r]
            dp[i, r] = d * 0.25 if i == 0 else (d - dp[i - 1, r]) * cp[i]
    for i in range(k - 1, -1, -1):
        for r in range(m):
            out[i + 3, r] = dp[i, r] if i == k - 1 else dp[i, r] - cp[i] * out[i + 4, r]
    for r in range(m):
        out[1, r] = 6.0 * v[1, r] - 4.0 * out[2, r] - out[3, r]
        out[n, r] = 6.0 * v[n - 2, r] - out[n - 2, r] - 4.0 * out[n - 1, r]
        out[0, r] = 4.0 * out[1, r] - 6.0 * out[2, r] + 4.0 * out[3, r] - out[4, r]
        out[n + 1, r] = 4.0 * out[n, r] - 6.0 * out[n - 1, r] + 4.0 * out[n - 2, r] \
            - out[n - 3, r]


def _uniform_step(axis):
    """Return 1 / spacing if ``axis`` is evenly spaced (to 1e-12 relative), else 0."""
    steps = np.diff(axis)
    mean = (axis[-1] - axis[0]) / (axis.size - 1)
    return 1.0 / mean if np.abs(steps - mean).max() <= 1e-12 * mean else 0.0


@numba.njit(cache=True)
def _find(axis, inv_step, q):
    """Return the lower cell index and fraction of an in-range ``q`` on ``axis``."""
    n = axis.size
    if inv_step > 0.0:
        u = (q - axis[0]) * inv_step
        i = min(max(int(u), 0), n - 2)
        return i, min(max(u - i, 0.0), 1.0)
    lo = _lower(axis, q)
    return lo, (q - axis[lo]) / (axis[lo + 1] - axis[lo])


@numba.njit(cache=True)
def _lower(axis, q):
    """
    Return the largest ``i <= n − 2`` with ``axis[i] <= q`` (0 if none) of an increasing axis.

    What ``searchsorted(axis, q, side='right') − 1``, clipped to the cells,
    gives; the cell an even spacing predicts (or a neighbour) is tried
    before the bisection.
    """
    n = axis.size
    if q == q and axis[n - 1] > axis[0]:
        g = (q - axis[0]) / (axis[n - 1] - axis[0]) * (n - 1)
        i = min(max(int(g), 0), n - 2) if -1.0 < g < n else (0 if g <= -1.0 else n - 2)
        for k in (i, i - 1, i + 1):
            if 0 <= k <= n - 2 and axis[k] <= q and (k == n - 2 or axis[k + 1] > q):
                return k
    lo, hi = 0, n - 1
    while hi - lo > 1:                       # largest i with axis[i] <= q
        mid = (lo + hi) // 2
        if axis[mid] <= q:
            lo = mid
        else:
            hi = mid
    return lo


@numba.njit(cache=True)
def _weights(f, deriv):
    """Return the 4 uniform cubic B-spline weights at fraction ``f`` (or their derivatives)."""
    if deriv:
        return (-0.5 * (1.0 - f) ** 2, 0.5 * (3.0 * f * f - 4.0 * f),
                0.5 * (-3.0 * f * f + 2.0 * f + 1.0), 0.5 * f * f)
    f2 = f * f
    f3 = f2 * f
    g = 1.0 - f
    return (g * g * g / 6.0, (3.0 * f3 - 6.0 * f2 + 4.0) / 6.0,
            (-3.0 * f3 + 3.0 * f2 + 3.0 * f + 1.0) / 6.0, f3 / 6.0)


@numba.njit(cache=True)
def _cubic_kernel(xq, yq, tq, xa, x_inv, ya, y_inv, ta, hold, coef, nan_mask, wave, deriv,
                  undefined, out):
    """
    Evaluate the padded spline ``coef`` (nv, nt, ny + 2, nx + 2) at points, linear in time.

    ``xq``, ``yq``, ``tq`` of length N or 1; ``out`` (nv, N).  ``deriv`` 0 =
    values, 1 = d/dx, 2 = d/dy (per metre).  ``nan_mask`` (nt, ny, nx) marks
    NaN cells of value 0 (empty when none): the bilinear NaN rule.  ``wave``:
    value 0 is hs (floored at 0), values 1 and 2 a direction (renormalised,
    (0, 0) when shorter than ``undefined``).  ``hold``: times outside ``ta``
    take the nearest slab.  Return the index of the first point outside the
    grid or forecast (or not finite), -1 if none; ``out`` is then incomplete.
    """
    n = out.shape[1]
    nv = coef.shape[0]
    for p in range(n):
        if not _cubic_point(xq[p if xq.size > 1 else 0], yq[p if yq.size > 1 else 0],
                            tq[p if tq.size > 1 else 0], xa, x_inv, ya, y_inv, ta, hold, coef,
                            nv, nan_mask, wave, deriv, undefined, out, p):
            return p
    return -1


@numba.njit(cache=True)
def _cubic_point(x, y, t, xa, x_inv, ya, y_inv, ta, hold, coef, nv, nan_mask, wave, deriv,
                 undefined, out, p):
    """
    Write :func:`_cubic_kernel`'s values at one point (x, y, t) into ``out[:nv, p]``.

    The first ``nv`` values of ``coef`` only; return False (``out`` untouched)
    when the point is outside the grid or forecast or not finite.
    """
    x_tol = _EDGE_TOL * (xa[-1] - xa[0])               # as _cell: the same points raise
    y_tol = _EDGE_TOL * (ya[-1] - ya[0])
    nt = ta.size
    if not (x >= xa[0] - x_tol and x <= xa[-1] + x_tol
            and y >= ya[0] - y_tol and y <= ya[-1] + y_tol and math.isfinite(t)):
        return False
    i, fx = _find(xa, x_inv, min(max(x, xa[0]), xa[-1]))
    j, fy = _find(ya, y_inv, min(max(y, ya[0]), ya[-1]))
    k, ft = 0, 0.0
    if nt > 1:
        t_tol = _EDGE_TOL * (ta[-1] - ta[0])
        if not hold and not (t >= ta[0] - t_tol and t <= ta[-1] + t_tol):
            return False
        k, ft = _find(ta, 0.0, min(max(t, ta[0]), ta[-1]))
    wx = _weights(fx, deriv == 1)
    wy = _weights(fy, deriv == 2)
    for v in range(nv):
        total = 0.0
        for s in range(2):
            wt = 1.0 - ft if s == 0 else ft
            if wt == 0.0:
                continue
            acc = 0.0
            for b in range(4):                # (indices, not views: no reference counts)
                acc += wy[b] * (wx[0] * coef[v, k + s, j + b, i]
                                + wx[1] * coef[v, k + s, j + b, i + 1]
                                + wx[2] * coef[v, k + s, j + b, i + 2]
                                + wx[3] * coef[v, k + s, j + b, i + 3])
            total += wt * acc
        if deriv == 1:
            total = total * (1.0 / (xa[i + 1] - xa[i])) * 1.0
        elif deriv == 2:
            total = total * 1.0 * (1.0 / (ya[j + 1] - ya[j]))
        out[v, p] = total                     # (values: total·1·1 is total)
    if nan_mask.size > 0:
        bad = False
        for s in range(2):
            if (1.0 - ft if s == 0 else ft) == 0.0:
                continue
            bad = bad or (nan_mask[k + s, j, i] and fx < 1.0 and fy < 1.0) or \
                (nan_mask[k + s, j, i + 1] and fx > 0.0 and fy < 1.0) or \
                (nan_mask[k + s, j + 1, i] and fx < 1.0 and fy > 0.0) or \
                (nan_mask[k + s, j + 1, i + 1] and fx > 0.0 and fy > 0.0)
        if bad:
            out[0, p] = np.nan
    if wave and deriv == 0:
        if out[0, p] < 0.0:
            out[0, p] = 0.0
        norm = math.hypot(out[1, p], out[2, p])
        if norm >= undefined:
            out[1, p] /= norm
            out[2, p] /= norm
        else:
            out[1, p] = 0.0
            out[2, p] = 0.0
    return True


def _flat(arr, shape):
    """
    Return ``arr`` as a read-only contiguous 1-D array: its own values if size 1, else broadcast.

    Always read-only, so that the kernel is compiled for one array type only.
    """
    if arr.size == 1:
        flat = arr.reshape(1).view()
    elif arr.shape == tuple(shape):
        flat = np.ascontiguousarray(arr).reshape(-1).view()
    else:
        flat = np.ascontiguousarray(np.broadcast_to(arr, shape)).reshape(-1).view()
    flat.flags.writeable = False
    return flat


class _Grid:
    """Shared grid geometry, location and bilinear weights of the fields."""

    _what = 'field'

    def _set_grid(self, x, y, t, interpolation='linear'):
        self.interpolation = _interpolation(interpolation)
        self.x = _axis('x', x, 2, 'm')
        self.y = _axis('y', y, 2, 'm')
        self.t = _times(t)
        self.shape = (self.t.size, self.y.size, self.x.size)

    def _fit(self, names):
        """
        Store the NaN mask of the first value; the splines of ``names`` (if cubic) come later.

        The coefficients are fitted at the first sample (:attr:`_coef`): a
        field only replaced (a forecast before its sea-over-land fill) never
        pays for them.  The values are read-only, so the fit is the same.
        """
        first = getattr(self, names[0])
        nan = np.isnan(first)
        self._nan = nan if nan.any() else np.zeros((0, 0, 0), dtype=bool)
        self._coef_names = tuple(names)
        self._coef_fitted = None
        if self.interpolation == 'cubic':
            self._x_inv = _uniform_step(self.x)
            self._y_inv = _uniform_step(self.y)

    def no_data_fixed_in_time(self):
        """
        Return True if the first value's NaN (no-data) cells are the same in every slab.

        From the NaN mask kept at construction, so that the values themselves
        (a forecast mapped from the cache) are not read for it.
        """
        return self._nan.size == 0 or bool((self._nan == self._nan[:1]).all())

    #: ``callback(field)`` called once when a sample first fits the last spline (when_fitted).
    _when_fitted = None

    def when_fitted(self, callback):
        """
        Call ``callback(field)`` once, when a sample (or fit_splines) first fits the last spline.

        The forecast cache stores a wave field with the period's splines not
        yet fitted; a plan that samples the period fits them, and the
        callback stores them for the next plan.  Not called if every spline
        is fitted already or the field is linear.
        """
        self._when_fitted = callback

    @property
    def _coef(self):
        """Return the splines' coefficients ``(names, nt, ny + 2, nx + 2)``, or None if linear."""
        return self._coef_first(len(self._coef_names)) if self.interpolation == 'cubic' \
            else None

    def _coef_first(self, count):
        """
        Return the coefficients of the first ``count`` values only (a cubic field), fitting those.

        The speed made good asks for ``hs`` and the direction, not the
        period: a planner never fits the period's splines.
        """
        full = len(self._coef_names)
        if self._coef_fitted is None or (count > self._coef_fitted.shape[0]):
            # (A field restored from the forecast cache holds the ones fitted before it.)
            done = self._coef_fitted
            self._coef_fitted = np.empty((full, self.t.size, self.y.size + 2,
                                          self.x.size + 2))
            if done is None:
                self._coef_count = 0
            else:
                self._coef_fitted[:self._coef_count] = done[:self._coef_count]
        fitting = self._coef_count < count
        for k in range(self._coef_count, count):
            values = getattr(self, self._coef_names[k])
            memo = {}                               # the NaN cells' nearest, slab to slab
            for j in range(self.t.size):            # a slab's temporaries, not the field's
                _spline_coefficients(values[j:j + 1], memo, self._coef_fitted[k, j:j + 1])
            self._coef_count = k + 1
        if fitting and self._coef_count == full and self._when_fitted is not None:
            callback, self._when_fitted = self._when_fitted, None
            callback(self)
        return self._coef_fitted[:count] if count < self._coef_fitted.shape[0] else \
            self._coef_fitted

    def fit_splines(self, count=None):
        """Fit now the splines of the first ``count`` values (all) that the first sample fits."""
        if self.interpolation == 'cubic':
            self._coef_first(len(self._coef_names) if count is None else count)

    def with_times(self, t):
        """
        Return this field with other valid times ``t`` (as many, increasing): a moved clock.

        The values, their NaN mask and the splines (fitted in index space,
        slab by slab, so independent of the times) are shared, not copied.
        """
        t = _times(t)
        if t.shape != self.t.shape:
            raise ValueError(f't must have {self.t.size} values, as the field has, '
                             f'got {t.size}')
        out = copy.copy(self)
        out.t = t
        return out

    def __getstate__(self):
        """Return the state to pickle: the coefficients fitted so far only, not the empty rest."""
        state = dict(self.__dict__)
        state.pop('_when_fitted', None)                # this process' own
        fitted = state.get('_coef_fitted')
        if fitted is not None and self._coef_count < fitted.shape[0]:
            state['_coef_fitted'] = fitted[:self._coef_count]
        return state

    def _cubic(self, x, y, t, hold, coef, nan_mask, wave=False, deriv=0):
        """Evaluate splines with :func:`_cubic_kernel`; return arrays of the broadcast shape."""
        x, y, t = (np.asarray(a, dtype=float) for a in (x, y, t))
        shape = np.broadcast_shapes(x.shape, y.shape, t.shape)
        out = np.empty((coef.shape[0], math.prod(shape)))
        bad = _cubic_kernel(_flat(x, shape), _flat(y, shape), _flat(t, shape), self.x,
                            self._x_inv, self.y, self._y_inv, self.t, hold, coef, nan_mask,
                            wave, deriv, UNDEFINED_DIRECTION, out)
        if bad >= 0:
            self._locate(x, y, t, hold)             # raises, naming the coordinate
            raise ValueError(f'x, y, t must be inside the {self._what}, got point {bad}')
        return [row.reshape(shape) for row in out]

    def contains(self, x, y):
        """Return a boolean mask of the points inside the grid's cell-centre box."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if x.shape != y.shape:
            x, y = np.broadcast_arrays(x, y)
        tx = _EDGE_TOL * (self.x[-1] - self.x[0])
        ty = _EDGE_TOL * (self.y[-1] - self.y[0])
        inside = x >= self.x[0] - tx
        inside &= x <= self.x[-1] + tx
        inside &= y >= self.y[0] - ty
        inside &= y <= self.y[-1] + ty
        return inside

    def _locate(self, x, y, t, hold=False):
        x, y, t = _coordinates(x=x, y=y, t=t)
        ix, fx = _cell(self.x, x, 'x', self._what, 'm')
        iy, fy = _cell(self.y, y, 'y', self._what, 'm')
        if self.t.size == 1:
            it = np.zeros(x.shape, dtype=int)
            ft = np.zeros(x.shape)
            it1 = it
        else:
            it, ft = _cell(self.t, t, 't', self._what, 's', hold)
            it1 = it + 1
        return ix, fx, iy, fy, it, ft, it1

    @staticmethod
    def _weighted(terms):
        """Sum value*weight terms, a zero weight contributing nothing (even for NaN)."""
        total = 0.0
        for value, weight in terms:
            total = total + np.where(weight == 0.0, 0.0, value * weight)
        return total

    def _slab(self, values, k, ix, fx, iy, fy):
        gx, gy = 1.0 - fx, 1.0 - fy
        return self._weighted([(values[k, iy, ix], gx * gy), (values[k, iy, ix + 1], fx * gy),
                               (values[k, iy + 1, ix], gx * fy),
                               (values[k, iy + 1, ix + 1], fx * fy)])

    def _interp(self, values, loc):
        ix, fx, iy, fy, it, ft, it1 = loc
        return self._weighted([(self._slab(values, it, ix, fx, iy, fy), 1.0 - ft),
                               (self._slab(values, it1, ix, fx, iy, fy), ft)])

    def _slab_gradient(self, values, k, ix, fx, iy, fy):
        v00, v10 = values[k, iy, ix], values[k, iy, ix + 1]
        v01, v11 = values[k, iy + 1, ix], values[k, iy + 1, ix + 1]
        dx = self.x[ix + 1] - self.x[ix]
        dy = self.y[iy + 1] - self.y[iy]
        d_dx = ((v10 - v00) * (1.0 - fy) + (v11 - v01) * fy) / dx
        d_dy = ((v01 - v00) * (1.0 - fx) + (v11 - v10) * fx) / dy
        return d_dx, d_dy

    def _gradient(self, values, loc):
        ix, fx, iy, fy, it, ft, it1 = loc
        a = self._slab_gradient(values, it, ix, fx, iy, fy)
        b = self._slab_gradient(values, it1, ix, fx, iy, fy)
        return (self._weighted([(a[0], 1.0 - ft), (b[0], ft)]),
                self._weighted([(a[1], 1.0 - ft), (b[1], ft)]))

    def gradient(self, name, x, y, t=0.0, *, hold_time=False):
        """
        Return ``(d/dx, d/dy)`` (per metre) of the interpolant of value ``name`` at (x, y, t).

        Linear: the derivative of the bilinear interpolant inside the cell
        holding the point (on a cell edge, the cell above/right of it, or the
        last one).  Cubic: the spline's own derivative (continuous on an evenly
        spaced axis; see the module notes), NaN where the sample of ``hs``
        is, and not floored.  ``hold_time`` as in ``sample``.
        """
        if name not in self._names:
            raise ValueError(f'name must be one of {self._names}, got {name!r}')
        values = getattr(self, name)
        if values is None:
            raise ValueError(f'name {name!r} is not present in this field')
        if self._coef is None:
            return self._gradient(values, self._locate(x, y, t, hold_time))
        v = self._coef_names.index(name)
        nan = self._nan if v == 0 else self._nan[:0]
        coef = self._coef[v:v + 1]
        return (self._cubic(x, y, t, hold_time, coef, nan, deriv=1)[0],
                self._cubic(x, y, t, hold_time, coef, nan, deriv=2)[0])


class WaveField(_Grid):
    """
    Significant wave height, direction and optional period on a grid (SPEC §6).

    ``hs`` metres (NaN = no sea-state data = not navigable; otherwise finite
    and >= 0), ``dir_x``, ``dir_y`` the direction the waves travel toward
    (finite; any length, stored as the unit vector: a length carries no
    information, and a vector of 1e30 beside unit ones would swamp the
    spline of its neighbours; (0, 0) is kept: no direction), ``tp`` peak period in seconds (finite,
    >= 0) or None.  ``interpolation`` ``'cubic'`` (default: cubic B-spline in
    space, module notes) or ``'linear'`` (bilinear); linear in time either way.
    """

    _what = 'wave field'
    _names = ('hs', 'dir_x', 'dir_y', 'tp')
    #: The splines every sample fits: hs and the direction's two (the period's at its first).
    SEA_STATE_SPLINES = 3

    def __init__(self, x, y, hs, dir_x, dir_y, tp=None, t=None, *, interpolation='cubic'):
        self._set_grid(x, y, t, interpolation)
        self.hs = _values('hs', hs, self.shape, allow_nan=True, minimum=0.0)
        self.dir_x, self.dir_y = _unit_directions(
            _values('dir_x', dir_x, self.shape), _values('dir_y', dir_y, self.shape), self.hs)
        self.tp = None if tp is None else _values('tp', tp, self.shape, minimum=0.0)
        self._fit(('hs', 'dir_x', 'dir_y') + (() if self.tp is None else ('tp',)))

    def __repr__(self):
        return (f'WaveField(shape={self.shape}, tp={self.tp is not None}, '
                f'interpolation={self.interpolation!r})')

    def sample(self, x, y, t=0.0, *, hold_time=False, period=True):
        """
        Return the :class:`WaveSample` at (x, y, t), arrays shaped like the broadcast inputs.

        ``period`` False leaves the period out (``tp`` None): its values and
        splines are then not read (a cached field's pages stay unmapped).

        The interpolated direction vector is renormalised to unit length;
        where it is shorter than ``UNDEFINED_DIRECTION`` (opposite directions
        cancelling) the direction is undefined and returned as (0, 0).  A NaN
        ``hs`` at any bilinear corner with non-zero weight gives NaN ``hs``;
        cubic ``hs`` is floored at 0.  A point outside the box, or a time
        outside ``t``, raises ValueError, unless ``hold_time``: then a time
        before ``t[0]`` or after ``t[-1]`` takes that slab (persistence).
        """
        if self.interpolation == 'cubic':
            coef = self._coef if period else self._coef_first(self.SEA_STATE_SPLINES)
            hs, dx, dy, *tp = self._cubic(x, y, t, hold_time, coef, self._nan, wave=True)
            return WaveSample(hs, dx, dy, tp[0] if tp else None)
        loc = self._locate(x, y, t, hold_time)
        dx = self._interp(self.dir_x, loc)
        dy = self._interp(self.dir_y, loc)
        norm = np.hypot(dx, dy)
        defined = norm >= UNDEFINED_DIRECTION
        scale = np.where(defined, 1.0 / np.where(defined, norm, 1.0), 0.0)
        tp = None if self.tp is None or not period else self._interp(self.tp, loc)
        return WaveSample(self._interp(self.hs, loc), dx * scale, dy * scale, tp)

    def has_data(self, x, y, t=0.0, *, hold_time=False):
        """
        Return a boolean mask: True where ``sample`` would give a finite ``hs`` without raising.

        False outside the box, for a non-finite coordinate, for a time
        outside ``t`` (unless ``hold_time``) and where the bilinear NaN rule
        makes ``hs`` NaN.  No spline work: cheap on dense samples.
        """
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        good = self.contains(x, y) & np.isfinite(t)
        if self.t.size > 1 and not hold_time:
            tol = _EDGE_TOL * (self.t[-1] - self.t[0])
            good &= (t >= self.t[0] - tol) & (t <= self.t[-1] + tol)
        if self._nan.size == 0 or not good.any():
            return good
        xs, ys, ts = (np.where(good, x, self.x[0]), np.where(good, y, self.y[0]),
                      np.where(good, t, self.t[0]))
        ix, fx, iy, fy, it, ft, it1 = self._locate(xs, ys, ts, True)
        missing = np.zeros(x.shape, dtype=bool)
        for k, wt in ((it, 1.0 - ft), (it1, ft)):
            for jj, ii, w in ((iy, ix, (1.0 - fx) * (1.0 - fy)), (iy, ix + 1, fx * (1.0 - fy)),
                              (iy + 1, ix, (1.0 - fx) * fy), (iy + 1, ix + 1, fx * fy)):
                missing |= (wt != 0.0) & (w != 0.0) & self._nan[k, jj, ii]
        return good & ~missing


class _VectorField(_Grid):
    """A horizontal vector (``u``, ``v``, m/s, chart axes) on a grid: currents and wind."""

    _names = ('u', 'v')
    #: The sample type :meth:`sample` returns.
    _sample_type = None

    def __init__(self, x, y, u, v, t=None, *, interpolation='cubic'):
        self._set_grid(x, y, t, interpolation)
        self.u = _values('u', u, self.shape)
        self.v = _values('v', v, self.shape)
        self._fit(('u', 'v'))

    def __repr__(self):
        return f'{type(self).__name__}(shape={self.shape}, interpolation={self.interpolation!r})'

    def sample(self, x, y, t=0.0, *, hold_time=False):
        """
        Return the current or wind (``u``, ``v``) at (x, y, t), shaped like the inputs broadcast.

        ``hold_time`` as for :meth:`WaveField.sample`.
        """
        if self._coef is not None:
            return self._sample_type(*self._cubic(x, y, t, hold_time, self._coef, self._nan))
        loc = self._locate(x, y, t, hold_time)
        return self._sample_type(self._interp(self.u, loc), self._interp(self.v, loc))


class CurrentField(_VectorField):
    """
    Current (m/s, direction the water moves toward, chart axes) on a grid (SPEC §6).

    ``interpolation`` as for :class:`WaveField` (default ``'cubic'``);
    :meth:`sample` returns a :class:`CurrentSample`.
    """

    _what = 'current field'
    _sample_type = CurrentSample


class WindField(_VectorField):
    """
    Wind at 10 m (m/s, the direction the air moves toward, chart axes) on a grid.

    The third field beside waves and currents (issue #20): GRIB2 ``u10``/``v10``
    as GFS and ECMWF publish them, rotated into chart axes like currents.
    ``interpolation`` as for :class:`WaveField` (default ``'cubic'``);
    :meth:`sample` returns a :class:`WindSample`.
    """

    _what = 'wind field'
    _sample_type = WindSample


class ScalarField(_Grid):
    """
    One scalar on a regular chart grid, bilinear (e.g. a chart's scale factor k).

    ``values`` (ny, nx), every one finite; ``name`` names it in errors.
    """

    _names = ('values',)

    def __init__(self, x, y, values, name='values'):
        self._what = f'{name} field'
        self._set_grid(x, y, None)
        self.values = _values(name, np.asarray(values, dtype=float)[np.newaxis], self.shape)
        self._fit(('values',))

    def __repr__(self):
        return f'ScalarField(shape={self.shape})'

    def sample(self, x, y, t=0.0, *, hold_time=False):
        """Return the interpolated value at (x, y), shaped like the broadcast inputs (any t)."""
        return self._interp(self.values, self._locate(x, y, t))


@numba.njit(cache=True)
def _land_cell(q, edges, step, n):
    """
    Return the nearest cell of ``q`` (inside the edges), clipped to ``0 … n − 1``.

    Evenly spaced centres (``step`` > 0): by arithmetic, as a search of the
    cells' edges finds it (a point on an edge belongs to the cell above);
    otherwise that search (``side='right'``).
    """
    if step > 0.0:
        k = int(math.floor((q - edges[0]) / step))
    else:
        k = np.searchsorted(edges, q, side='right') - 1
    return min(max(k, 0), n - 1)


@numba.njit(cache=True)
def _land_kernel(x, y, land, x_edges, y_edges, x_step, y_step,
                 out):  # pragma: no cover - compiled; tested against the cells by hand
    """Write ``land[cell(y), cell(x)]`` inside the cells' box, False outside (flat arrays)."""
    ny, nx = land.shape
    for i in range(x.size):
        xi, yi = x[i], y[i]
        if not (x_edges[0] <= xi <= x_edges[-1] and y_edges[0] <= yi <= y_edges[-1]):
            out[i] = False
            continue
        out[i] = land[_land_cell(yi, y_edges, y_step, ny), _land_cell(xi, x_edges, x_step, nx)]


@numba.njit(cache=True)
def _segments_hit_kernel(ax, ay, bx, by, land, x_edges, y_edges, x_step, y_step,
                         out):  # pragma: no cover - compiled; tested against the cells
    """
    Write per segment whether a piece between its cell-edge crossings lies on land.

    The parameters u ∈ [0, 1] where the segment crosses the cells' x and y
    edges, with 0 and 1, sorted; the midpoint of every piece between two
    consecutive ones (one per cell traversed; a crossing through a corner
    gives a piece of no length, looked up on the corner) is looked up as
    :meth:`LandMask.is_land` does.
    """
    ny, nx = land.shape
    for i in range(ax.size):
        a0, a1, b0, b1 = ax[i], ay[i], bx[i], by[i]
        counts = np.zeros(2, dtype=np.int64)
        firsts = np.zeros(2, dtype=np.int64)
        for axis in range(2):
            edges = x_edges if axis == 0 else y_edges
            a, b = (a0, b0) if axis == 0 else (a1, b1)
            if a != b:
                first = np.searchsorted(edges, min(a, b), side='right')
                last = np.searchsorted(edges, max(a, b), side='left')
                firsts[axis] = first
                counts[axis] = max(last - first, 0)
        u = np.empty(2 + counts[0] + counts[1])
        u[0], u[1] = 0.0, 1.0
        at = 2
        for axis in range(2):
            edges = x_edges if axis == 0 else y_edges
            a, b = (a0, b0) if axis == 0 else (a1, b1)
            for k in range(firsts[axis], firsts[axis] + counts[axis]):
                u[at] = (edges[k] - a) / (b - a)
                at += 1
        u.sort()
        for p in range(u.size - 1):
            mid = 0.5 * (u[p + 1] + u[p])
            x = a0 + mid * (b0 - a0)
            y = a1 + mid * (b1 - a1)
            if x_edges[0] <= x <= x_edges[-1] and y_edges[0] <= y <= y_edges[-1] and \
                    land[_land_cell(y, y_edges, y_step, ny), _land_cell(x, x_edges, x_step, nx)]:
                out[i] = True
                break


class LandMask:
    """
    Land cells on a grid of cell centres: ``land`` boolean ``(ny, nx)``.

    A point belongs to its nearest cell when it lies inside the cells' box
    (the centres extended by half the neighbouring spacing; an axis of one
    cell has no extent across it).  Outside the mask is not land.
    """

    def __init__(self, x, y, land):
        self.x = _axis('x', x, 1, 'm')
        self.y = _axis('y', y, 1, 'm')
        arr = np.asarray(land)
        if arr.shape != (self.y.size, self.x.size):
            raise ValueError(f'land must have shape (ny, nx) = {(self.y.size, self.x.size)}, '
                             f'got {arr.shape}')
        if arr.dtype != bool:
            try:
                numeric = np.asarray(arr, dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f'land must be booleans, got dtype {arr.dtype}') from None
            bad = ~np.isin(numeric, (0.0, 1.0))
            if bad.any():
                k = tuple(int(i) for i in np.argwhere(bad)[0])
                raise ValueError(f'land must be booleans (or 0/1), got {arr[k].item()!r} '
                                 f'at index {k}')
        self.land = np.array(arr, dtype=bool, copy=True)
        self.land.setflags(write=False)
        self._x_edges = self._edges(self.x)
        self._y_edges = self._edges(self.y)
        self._x_step = self._regular_step(self.x)
        self._y_step = self._regular_step(self.y)

    def __repr__(self):
        return f'LandMask(shape={self.land.shape}, land_cells={int(self.land.sum())})'

    @staticmethod
    def _edges(axis):
        if axis.size == 1:
            return np.array([axis[0], axis[0]])
        mid = 0.5 * (axis[1:] + axis[:-1])
        return np.concatenate([[axis[0] - (mid[0] - axis[0])], mid,
                               [axis[-1] + (axis[-1] - mid[-1])]])

    @staticmethod
    def _regular_step(axis):
        """Return the spacing of an evenly spaced axis (to 1e-9 of it), else None."""
        if axis.size < 2:
            return None
        steps = np.diff(axis)
        step = float(steps.mean())
        return step if np.all(np.abs(steps - step) <= 1e-9 * step) else None

    def contains(self, x, y):
        """Return a boolean mask of the points inside the mask's cells."""
        x, y = _coordinates(x=x, y=y)
        return ((x >= self._x_edges[0]) & (x <= self._x_edges[-1])
                & (y >= self._y_edges[0]) & (y <= self._y_edges[-1]))

    def segments_hit(self, ax, ay, bx, by):
        """
        Return a boolean array, one per segment A→B: True where it passes through a land cell.

        Exact on the mask's cells: the segment is cut where it crosses the cells'
        edges, and the midpoint of every piece (one per cell traversed) is looked
        up, so a leg that clips the corner of a land cell is caught however
        short the clip (dense sampling finds it only if a sample falls there).
        """
        ax, ay, bx, by = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, dtype=float))
                                               for a in (ax, ay, bx, by)))
        if not np.isfinite(ax + ay + bx + by).all():
            _coordinates(ax=ax, ay=ay, bx=bx, by=by)        # raises, naming the coordinate
        out = np.zeros(ax.shape, dtype=bool)
        # Contiguous and writable: one compiled signature (numba types read-only arrays apart).
        _segments_hit_kernel(*(np.require(a, requirements='CW').reshape(-1)
                               for a in (ax, ay, bx, by)),
                             *self._kernel_grid(), out.reshape(-1))
        return out

    def is_land(self, x, y):
        """Return a boolean mask: True where the nearest cell is land (outside: False)."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if x.shape != y.shape:
            x, y = np.broadcast_arrays(x, y)
        if not np.isfinite(x + y).all():
            x, y = _coordinates(x=x, y=y)           # raises, naming the coordinate
        out = np.empty(x.shape, dtype=bool)
        # One compiled pass (the planners ask it at every dense sample of every trial):
        # inside contains()'s box, the nearest cell (_land_cell).
        _land_kernel(np.ascontiguousarray(x).reshape(-1), np.ascontiguousarray(y).reshape(-1),
                     *self._kernel_grid(), out.reshape(-1))
        return out

    def _kernel_grid(self):
        """Return the kernels' grid: mask, cell edges and even steps (-1: uneven, search)."""
        return (self.land, self._x_edges, self._y_edges,
                -1.0 if self._x_step is None else self._x_step,
                -1.0 if self._y_step is None else self._y_step)


# --- analytic seas --------------------------------------------------------------

def _mesh(x, y):
    """Validate grid axes and return them with the (ny, nx) mesh of points."""
    x = _axis('x', x, 2, 'm')
    y = _axis('y', y, 2, 'm')
    gx, gy = np.meshgrid(x, y)
    return x, y, gx, gy


class _AnalyticCurrent:
    """A current given by a formula; sampled on a grid by :meth:`to_current_field`."""

    def to_current_field(self, x, y, *, interpolation='cubic'):
        """Return a one-slab :class:`CurrentField` of this current sampled at the grid points."""
        x, y, gx, gy = _mesh(x, y)
        s = self.sample(gx, gy)
        return CurrentField(x, y, s.u, s.v, interpolation=interpolation)


class _UniformVector:
    """The same vector ``(u, v)`` m/s (toward, chart axes) everywhere and always."""

    #: The sample type :meth:`sample` returns.
    _sample_type = None

    def __init__(self, u, v):
        self.u = finite('u', u)
        self.v = finite('v', v)

    def __repr__(self):
        return f'{type(self).__name__}(u={self.u!r}, v={self.v!r})'

    def sample(self, x, y, t=0.0):
        """Return the :attr:`_sample_type` (CurrentSample, WindSample) at the points."""
        x, y, t = _coordinates(x=x, y=y, t=t)
        return self._sample_type(np.full(x.shape, self.u), np.full(x.shape, self.v))


class UniformCurrent(_UniformVector, _AnalyticCurrent):
    """The same current ``(u, v)`` m/s everywhere and always (SPEC §4 problem 3)."""

    _sample_type = CurrentSample


class UniformWind(_UniformVector):
    """The same wind ``(u, v)`` m/s (toward, chart axes) everywhere and always."""

    _sample_type = WindSample


class ShearCurrent(_AnalyticCurrent):
    """
    Linear shear along x: ``u = u0_ms + shear_per_s·(y − y0_m)``, ``v = 0``.

    SPEC §4 problem 4 (Zermelo) is ``ShearCurrent(0.5)`` with unit speeds.
    """

    def __init__(self, shear_per_s, y0_m=0.0, u0_ms=0.0):
        self.shear_per_s = finite('shear_per_s', shear_per_s)
        self.y0_m = finite('y0_m', y0_m)
        self.u0_ms = finite('u0_ms', u0_ms)

    def __repr__(self):
        return (f'ShearCurrent(shear_per_s={self.shear_per_s!r}, y0_m={self.y0_m!r}, '
                f'u0_ms={self.u0_ms!r})')

    def sample(self, x, y, t=0.0):
        """Return the :class:`CurrentSample` at (x, y, t)."""
        x, y, t = _coordinates(x=x, y=y, t=t)
        return CurrentSample(self.u0_ms + self.shear_per_s * (y - self.y0_m), np.zeros(x.shape))


class BandCurrent(_AnalyticCurrent):
    """
    A current band parallel to an axis, in the manner of Fales (SPEC §2.2).

    The water moves along the axis direction ``axis_yaw`` (chart yaw, rad)
    through ``axis_xy`` with drift ``drift_ms·f(n / half_width_m)``, ``n``
    the signed distance across the axis (+ to its left).  ``profile``
    ``'triangular'``: ``f = max(0, 1 − |n|/w)``, zero at the edges and
    ``drift_ms`` on the axis (averaging ``drift_ms/2`` across each half, as
    Fales' first estimate assumes); ``'uniform'``: ``f = 1`` for ``|n| <= w``,
    else 0.  A negative ``drift_ms`` is a foul (counter-) current.
    """

    def __init__(self, drift_ms, half_width_m, axis_xy=(0.0, 0.0), axis_yaw=0.0,
                 profile='triangular'):
        self.drift_ms = finite('drift_ms', drift_ms)
        self.half_width_m = finite('half_width_m', half_width_m)
        if self.half_width_m <= 0.0:
            raise ValueError(f'half_width_m must be > 0, got {half_width_m!r}')
        try:
            ax, ay = axis_xy
        except (TypeError, ValueError):
            raise ValueError(f'axis_xy must be (x, y) in metres, got {axis_xy!r}') from None
        self.axis_xy = (finite('axis_xy x', ax), finite('axis_xy y', ay))
        self.axis_yaw = finite('axis_yaw', axis_yaw)
        if profile not in ('triangular', 'uniform'):
            raise ValueError(f"profile must be 'triangular' or 'uniform', got {profile!r}")
        self.profile = profile

    def __repr__(self):
        return (f'BandCurrent(drift_ms={self.drift_ms!r}, half_width_m={self.half_width_m!r}, '
                f'axis_xy={self.axis_xy!r}, axis_yaw={self.axis_yaw!r}, '
                f'profile={self.profile!r})')

    def drift(self, x, y):
        """Return the signed speed of the water along the axis direction (m/s) at (x, y)."""
        x, y = _coordinates(x=x, y=y)
        c, s = math.cos(self.axis_yaw), math.sin(self.axis_yaw)
        across = np.abs(-(x - self.axis_xy[0]) * s + (y - self.axis_xy[1]) * c)
        if self.profile == 'triangular':
            shape = np.maximum(0.0, 1.0 - across / self.half_width_m)
        else:
            shape = (across <= self.half_width_m).astype(float)
        return self.drift_ms * shape

    def sample(self, x, y, t=0.0):
        """Return the :class:`CurrentSample` at (x, y, t)."""
        x, y, t = _coordinates(x=x, y=y, t=t)
        d = self.drift(x, y)
        return CurrentSample(d * math.cos(self.axis_yaw), d * math.sin(self.axis_yaw))


class UniformWaves:
    """The same sea everywhere: ``hs_m`` travelling toward ``toward_yaw`` (chart yaw, rad)."""

    def __init__(self, hs_m, toward_yaw, tp_s=None):
        self.hs_m = finite('hs_m', hs_m)
        if self.hs_m < 0.0:
            raise ValueError(f'hs_m must be >= 0, got {hs_m!r}')
        self.toward_yaw = finite('toward_yaw', toward_yaw)
        self.tp_s = None if tp_s is None else finite('tp_s', tp_s)
        if self.tp_s is not None and self.tp_s < 0.0:
            raise ValueError(f'tp_s must be >= 0, got {tp_s!r}')

    def __repr__(self):
        return (f'UniformWaves(hs_m={self.hs_m!r}, toward_yaw={self.toward_yaw!r}, '
                f'tp_s={self.tp_s!r})')

    def sample(self, x, y, t=0.0):
        """Return the :class:`WaveSample` at (x, y, t)."""
        x, y, t = _coordinates(x=x, y=y, t=t)
        tp = None if self.tp_s is None else np.full(x.shape, self.tp_s)
        return WaveSample(np.full(x.shape, self.hs_m), np.full(x.shape, math.cos(self.toward_yaw)),
                          np.full(x.shape, math.sin(self.toward_yaw)), tp)

    def to_wave_field(self, x, y, *, interpolation='cubic'):
        """Return a one-slab :class:`WaveField` of this sea sampled at the grid points."""
        x, y, gx, gy = _mesh(x, y)
        s = self.sample(gx, gy)
        return WaveField(x, y, s.hs, s.dir_x, s.dir_y, tp=s.tp, interpolation=interpolation)

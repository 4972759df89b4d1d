# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A route's own corridor: a smooth curved frame round any polyline (issue #7 item 2).

The straight route frame of :mod:`ship_routing.solve.track` (ξ along the
chord, η to its left) cannot follow a route round a peninsula.  Here a smooth
reference curve ``C(s)``, parametrised by arc length ``s ∈ [0, S]``, is built
from the polyline of a global search (Gaussian smoothing of its offset from
the chord, end points kept, then a cubic spline re-parametrised by arc
length); a point is ``C(s) + η·N(s)`` with ``N`` the unit LEFT normal
(port side).  The nearest-point projection ``from_chart`` is unique within
``half_width_m`` (0.8 of the curve's least radius of curvature, at most
half the distance to any part of the curve that comes back near).  A straight
polyline gives exactly the chord's frame (``s = ξ``, η = η).
"""

import numba
import numpy as np
from scipy.ndimage import gaussian_filter1d

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.solve import track
from ship_routing.solve.cubic_spline import NotAKnotSpline

#: Half-width of the corridor as a fraction of the least radius of curvature (the
#: map (s, η) -> chart has Jacobian 1 − ηκ > 0 within it); also at most half the
#: distance between parts of the curve that come back near each other.
HALF_WIDTH_FRACTION = 0.8
#: Default smoothing (Gaussian σ) as a fraction of the polyline's length.
DEFAULT_SMOOTHING_FRACTION = 0.05
#: Halvings of the default smoothing tried so that the polyline fits its corridor.
ADAPT_HALVINGS = 8
#: The polyline must lie within this fraction of the half-width (default smoothing).
HOLD_FRACTION = 0.9
#: Resampled points of the polyline per smoothing σ (and at least MIN_SAMPLES).
SAMPLES_PER_SIGMA = 8
MIN_SAMPLES = 64
MAX_SAMPLES = 8192
#: Samples of the curve checked for parts that come back near each other.
GLOBAL_POINTS = 512
#: Newton steps of the nearest-point projection.
PROJECTION_STEPS = 12
#: A projection of at most this many (point, dense sample) pairs finds each point's nearest
#: sample by one pass over the samples instead of building the k-d tree.
BRUTE_PAIRS = 1 << 23


def _polyline(name, polyline_xy):
    """Return the polyline as an (M, 2) float array without repeated points, or raise."""
    try:
        arr = np.array(polyline_xy, dtype=float)
    except (TypeError, ValueError):
        raise ValueError('%s must be an (M, 2) array of finite chart metres, got %r'
                         % (name, polyline_xy))
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 2 or not np.all(np.isfinite(arr)):
        raise ValueError('%s must be an (M >= 2, 2) array of finite chart metres, got shape %r'
                         % (name, arr.shape))
    step = np.hypot(*np.diff(arr, axis=0).T)
    keep = np.concatenate(([True], step > 0.0))
    arr = arr[keep]
    if arr.shape[0] < 2:
        raise ValueError('%s must have two distinct points, got %r' % (name, polyline_xy))
    return arr


#: 5-point Gauss–Legendre nodes and weights on [-1, 1] (a spline interval's arc length).
_GX5, _GW5 = np.polynomial.legendre.leggauss(5)


class CurvedFrame:
    """
    A smooth curve ``C(s)`` (arc length s in [0, S]) with unit tangent and left normal.

    ``polyline_xy`` (M, 2) chart metres from start to goal (any shape, e.g. a
    lattice route round a cape); ``smoothing_m`` the Gaussian σ the offset
    from the chord is smoothed with (default 5 % of the polyline's length,
    halved up to ``ADAPT_HALVINGS`` times until the polyline's vertices and
    midpoints project in order within ``HOLD_FRACTION`` of the half-width).
    Attributes: ``length_m`` S, ``start``, ``goal``, ``half_width_m`` (within
    it the projection is unique; inf for a straight frame), ``straight``.
    """

    def __init__(self, polyline_xy, smoothing_m=None):
        pts = _polyline('polyline_xy', polyline_xy)
        if smoothing_m is None:
            # The default smoothing, halved until the polyline's own vertices and
            # midpoints lie inside the corridor in order (corridor_stations' terms).
            total = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
            smoothing = DEFAULT_SMOOTHING_FRACTION * total
            for k in range(ADAPT_HALVINGS):
                self._build(pts, smoothing)
                # (The last smoothing stands whether it holds or not: not checked.)
                if self.straight or k == ADAPT_HALVINGS - 1 or self._holds(pts):
                    return
                smoothing *= 0.5
            return
        self._build(pts, smoothing_m)

    def _holds(self, pts):
        """Return True if the polyline's vertices and midpoints project in order, inside."""
        mids = 0.5 * (pts[1:] + pts[:-1])
        dense = np.empty((2 * pts.shape[0] - 1, 2))
        dense[0::2], dense[1::2] = pts, mids
        s, eta = self.from_chart(dense[:, 0], dense[:, 1])
        # The order first: a smoothing that fails it never needs its half-width (the
        # curvature and the global check, a third of a build; a graph route that starts
        # at a repeated point fails it at every smoothing).
        return bool(np.all(np.diff(s) > 0.0)
                    and np.all(np.abs(eta[1:-1]) < HOLD_FRACTION * self.half_width_m))

    @property
    def half_width_m(self):
        """Return the corridor's half-width (m): within it the projection is unique."""
        if self._half is None:
            self._half = self._half_width()
        return self._half

    def _build(self, pts, smoothing_m):
        """Build the curve of ``pts`` with Gaussian smoothing σ = ``smoothing_m``."""
        self.start = pts[0].copy()
        self.goal = pts[-1].copy()
        chord = self.goal - self.start
        chord_len = float(np.hypot(*chord))
        if not chord_len > 0.0:
            raise ValueError('polyline_xy must end away from its start, got %r for both'
                             % (tuple(self.start),))
        along = chord / chord_len
        left = np.array([-along[1], along[0]])
        rel = pts - self.start
        xi, off = rel @ along, rel @ left
        self.straight = bool(np.all(np.abs(off) <= 1e-12 * chord_len)
                             and np.all(np.diff(xi) > 0.0))
        seg = np.hypot(*np.diff(pts, axis=0).T)
        total = float(seg.sum())
        if smoothing_m is None:
            smoothing_m = DEFAULT_SMOOTHING_FRACTION * total
        smoothing_m = float(smoothing_m)
        if not (np.isfinite(smoothing_m) and smoothing_m >= 0.0):
            raise ValueError('smoothing_m must be a finite number >= 0, got %r' % smoothing_m)
        self.smoothing_m = smoothing_m
        if self.straight:
            self._frame = track.RouteFrame(self.start, self.goal)
            self.length_m = self._frame.length_m
            self._half = float('inf')
            self.bearing = self._frame.bearing
            return
        self._frame = None
        self.bearing = float(np.arctan2(chord[1], chord[0]))
        # Resample by arc length, smooth the offset from the chord line (odd
        # reflection about both ends keeps them fixed), spline, re-parametrise.
        sigma_arc = np.concatenate(([0.0], np.cumsum(seg)))
        n = int(np.clip(SAMPLES_PER_SIGMA * total / max(smoothing_m, 1e-300), MIN_SAMPLES,
                        MAX_SAMPLES))
        n = max(n, min(MAX_SAMPLES, 4 * pts.shape[0]))
        u = np.linspace(0.0, total, n)
        q = np.column_stack([np.interp(u, sigma_arc, pts[:, k]) for k in (0, 1)])
        line = self.start + np.outer(u / total, chord)
        resid = q - line
        du = total / (n - 1)
        if smoothing_m > 0.0:
            width = smoothing_m / du
            pad = int(min(4.0 * width + 1, 4 * n))
            ext = np.pad(resid, ((pad, pad), (0, 0)), mode='reflect', reflect_type='odd')
            ext = gaussian_filter1d(ext, width, axis=0, mode='nearest')
            resid = ext[pad:pad + n]
            resid[0] = resid[-1] = 0.0
        q = line + resid
        keep = np.concatenate(([True], np.hypot(*np.diff(q, axis=0).T) > 1e-9 * du))
        u, q = u[keep], q[keep]
        first = NotAKnotSpline(u, q)
        # Arc length by 5-point Gauss–Legendre on every interval (the spline is a cubic).
        gx, gw = _GX5, _GW5
        a, b = u[:-1, None], u[1:, None]
        nodes = 0.5 * (a + b) + 0.5 * (b - a) * gx
        speed = np.hypot(*np.moveaxis(first(nodes, 1), -1, 0))
        arc = np.concatenate(([0.0], np.cumsum(0.5 * (b - a)[:, 0] * (speed @ gw))))
        self._spline = NotAKnotSpline(arc, q)
        self.length_m = float(arc[-1])
        self._d1 = self._spline.derivative(1)
        self._d2 = self._spline.derivative(2)
        dense = np.linspace(0.0, self.length_m, 8 * arc.size)
        self._dense_s = dense
        self._dense_xy = self._spline(dense)
        self._tree = None               # built when a large query asks (_nearest_sample)
        self._along = along
        self._half = None               # computed when asked (half_width_m)

    def _half_width(self):
        """Return the half-width: 0.8 / the greatest curvature, halved near far parts."""
        dense, along = self._dense_s, self._along
        d1, d2 = self._d1(dense), self._d2(dense)
        curv = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.hypot(*d1.T) ** 3
        kmax = float(curv.max())
        half = HALF_WIDTH_FRACTION / kmax if kmax > 0.0 else float('inf')
        pts_dense = self._dense_xy
        # Globally unique too: half the least distance between parts of the curve
        # that come back near each other (further apart along it than π half-widths).
        # (On at most GLOBAL_POINTS samples, their spacing taken off the distances.)
        # Not needed when every tangent is within acos(2/π) ≈ 50° of the chord: then two
        # points Δs > π·h apart along the curve are more than cos·Δs > 2h apart along
        # the chord, so no far part comes within 2h and h stands.
        cos_chord = (d1 @ along) / np.hypot(*d1.T)
        if float(cos_chord.min()) < 2.0 / np.pi:
            k = np.unique(np.linspace(0, dense.size - 1,
                                      min(dense.size, GLOBAL_POINTS)).astype(int))
            ss, pp = dense[k], np.ascontiguousarray(pts_dense[k])
            least = _least_far_distance(ss, pp, np.pi * min(half, self.length_m))
            if np.isfinite(least):
                spacing = float(np.max(np.diff(ss))) if ss.size > 1 else 0.0
                gap = least - spacing
                half = min(half, 0.5 * max(gap, 0.0))
        return half

    def _nearest_sample(self, p):
        """
        Return the index of the dense sample nearest each point of ``p`` (..., 2).

        A few points (a smoothing's check) by one compiled pass over the samples, more
        by a k-d tree (built once): both the exact nearest sample.
        """
        flat = np.ascontiguousarray(p.reshape(-1, 2))
        if self._tree is None and flat.shape[0] * self._dense_s.size <= BRUTE_PAIRS:
            return _nearest(flat, self._dense_xy).reshape(p.shape[:-1])
        if self._tree is None:
            from scipy.spatial import cKDTree    # (a large query only: 0.05 s of imports)
            self._tree = cKDTree(self._dense_xy)
        return self._tree.query(p)[1]

    def _curve(self, s, order=2):
        """
        Return ``(C(s), C'(s), C''(s))[:order + 1]`` (arrays (..., 2)).

        Beyond the ends the curve goes straight on along its end tangents (C''
        = 0 there); a derivative not asked for is not evaluated.
        """
        s = np.asarray(s, dtype=float)
        if self._frame is not None:
            x, y = self._frame.to_chart(s, 0.0)
            d1 = np.broadcast_to(self._frame.along, s.shape + (2,))
            return (np.stack((x, y), axis=-1), d1, np.zeros(s.shape + (2,)))[:order + 1]
        c = np.clip(s, 0.0, self.length_m)
        beyond = (s - c)[..., None]
        extend = bool(np.any(beyond != 0.0))
        pos = self._spline(c)
        d1 = self._d1(c) if order >= 1 or extend else None
        if extend:
            unit = d1 / np.hypot(d1[..., 0], d1[..., 1])[..., None]
            pos = pos + beyond * unit
        if order == 0:
            return (pos,)
        if order == 1:
            return pos, d1
        d2 = self._d2(c)
        if extend:
            d2 = np.where(beyond != 0.0, 0.0, d2)
        return pos, d1, d2

    def point(self, s):
        """Return C(s) as an array (..., 2) of chart metres."""
        return self._curve(s, 0)[0]

    def tangent(self, s):
        """Return the unit tangent T(s) (..., 2)."""
        s = np.asarray(s, dtype=float)
        d1 = self._curve(s)[1] if self._frame is not None else \
            self._d1(np.clip(s, 0.0, self.length_m))
        return d1 / np.hypot(d1[..., 0], d1[..., 1])[..., None]

    def normal(self, s):
        """Return the unit LEFT normal N(s) (..., 2): T turned +90°."""
        t = self.tangent(s)
        return np.stack((-t[..., 1], t[..., 0]), axis=-1)

    def to_chart(self, s, eta):
        """Return chart ``(x, y)`` (m) of frame ``(s, η)``: ``C(s) + η·N(s)``, broadcasting."""
        s, eta = np.broadcast_arrays(np.asarray(s, dtype=float), np.asarray(eta, dtype=float))
        if self._frame is not None:
            return self._frame.to_chart(s, eta)
        pos, nrm = self.point(s), self.normal(s)
        return pos[..., 0] + eta * nrm[..., 0], pos[..., 1] + eta * nrm[..., 1]

    def from_chart(self, x, y):
        """
        Return frame ``(s, η)`` of chart ``(x, y)`` (m): the nearest point of the curve.

        Newton on ``(P − C(s))·C'(s) = 0`` from the nearest dense sample; unique
        where ``|η| < half_width_m``.  Beyond the ends the curve continues
        straight along its end tangents.
        """
        if self._frame is not None:
            return self._frame.from_chart(x, y)
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        p = np.stack((x, y), axis=-1)
        s = self._dense_s[self._nearest_sample(p)]
        for _ in range(PROJECTION_STEPS):
            pos, d1, d2 = self._curve(s)
            r = pos - p
            f = np.sum(r * d1, axis=-1)
            fp = np.sum(d1 * d1, axis=-1) + np.sum(r * d2, axis=-1)
            step = f / np.where(fp > 0.0, fp, np.sum(d1 * d1, axis=-1))
            s = s - step
            if np.all(np.abs(step) <= 1e-13 * self.length_m):
                break
        pos = self.point(s)
        nrm = self.normal(s)
        eta = np.sum((p - pos) * nrm, axis=-1)
        return s, eta


#: Consecutive dense samples per bounding box of :func:`_nearest`.
NEAREST_BLOCK = 64


@numba.njit(cache=True)
def _nearest(p, q):
    """
    Return, per point of ``p`` (m, 2), the index of the nearest point of ``q`` (n, 2).

    The least squared distance, the first index among equal ones (as a pass
    over every point would give): blocks of ``NEAREST_BLOCK`` consecutive
    points are skipped where their bounding box is farther than the best
    point found (rounding is monotone, so a box's bound is never above a
    distance inside it).
    """
    n, size = q.shape[0], NEAREST_BLOCK
    blocks = (n + size - 1) // size
    box = np.empty((blocks, 4))
    for b in range(blocks):
        lo, hi = b * size, min(n, (b + 1) * size)
        box[b, 0], box[b, 1] = q[lo, 0], q[lo, 0]
        box[b, 2], box[b, 3] = q[lo, 1], q[lo, 1]
        for j in range(lo + 1, hi):
            box[b, 0] = min(box[b, 0], q[j, 0])
            box[b, 1] = max(box[b, 1], q[j, 0])
            box[b, 2] = min(box[b, 2], q[j, 1])
            box[b, 3] = max(box[b, 3], q[j, 1])
    out = np.empty(p.shape[0], dtype=np.intp)
    bound = np.empty(blocks)
    for i in range(p.shape[0]):
        px, py = p[i, 0], p[i, 1]
        first = 0
        for b in range(blocks):
            dx = max(0.0, box[b, 0] - px, px - box[b, 1])
            dy = max(0.0, box[b, 2] - py, py - box[b, 3])
            bound[b] = dx * dx + dy * dy
            if bound[b] < bound[first]:
                first = b
        best, k = np.inf, 0
        for step in range(blocks + 1):
            b = first if step == 0 else step - 1
            if (step > 0 and b == first) or bound[b] > best:
                continue
            for j in range(b * size, min(n, (b + 1) * size)):
                dx = px - q[j, 0]
                dy = py - q[j, 1]
                d = dx * dx + dy * dy
                if d < best or (d == best and j < k):
                    best, k = d, j
        out[i] = k
    return out


@numba.njit(cache=True)
def _least_far_distance(ss, pp, apart):
    """
    Return the least distance between samples ``pp`` more than ``apart`` apart along the curve.

    ``ss`` (n,) increasing arc lengths of the points ``pp`` (n, 2); inf when no
    two are that far apart.  Each pair once (j > i: the distance is
    symmetric, bit for bit), by ``hypot`` as numpy's: the least of the full
    matrix of distances, without the matrix.
    """
    least = np.inf
    n = ss.size
    for i in range(n):
        for j in range(i + 1, n):
            if ss[j] - ss[i] > apart:
                d = np.hypot(pp[i, 0] - pp[j, 0], pp[i, 1] - pp[j, 1])
                if d < least:
                    least = d
    return least


def _check_count(name, value, low):
    """Return an int >= low or raise ValueError naming ``name``."""
    if isinstance(value, bool) or int(value) != value or value < low:
        raise ValueError('%s must be an integer >= %d, got %r' % (name, low, value))
    return int(value)


def corridor_stations(frame, polyline_xy, n_legs=None, spacing_m=None):
    """
    Return ``(s, eta0)`` (N+1,): stations whose first positions lie ON the polyline.

    Every polyline vertex is a station; each polyline segment is split into
    equal parts so that no leg exceeds ``spacing_m`` (or, with ``n_legs``,
    the longest legs are split until there are N; default spacing 60 n mi,
    SPEC §5).  The stations are the points' projections on ``frame``; the
    first estimate's legs are the polyline's own segments.  End stations are
    the frame's ends (η = 0).  ValueError when the polyline leaves the
    corridor (|η| >= half-width) or runs backwards along the frame.
    """
    pts = _polyline('polyline_xy', polyline_xy)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    if n_legs is not None and spacing_m is not None:
        raise ValueError('give n_legs or spacing_m, not both, got %r and %r'
                         % (n_legs, spacing_m))
    if n_legs is not None:
        n_legs = _check_count('n_legs', n_legs, max(2, seg.size))
        parts = np.ones(seg.size, dtype=int)
        extra = n_legs - seg.size
        # Split the segment with the longest parts, one part at a time.
        for _ in range(extra):
            parts[np.argmax(seg / parts)] += 1
    else:
        spacing_m = track.DEFAULT_SPACING_M if spacing_m is None else float(spacing_m)
        if not (np.isfinite(spacing_m) and spacing_m > 0.0):
            raise ValueError('spacing_m must be a finite number > 0, got %r' % spacing_m)
        parts = np.maximum(1, np.ceil(seg / spacing_m * (1.0 - 1e-12)).astype(int))
        if parts.sum() < 2:
            parts[0] = 2
    owner = np.repeat(np.arange(seg.size), parts)
    first = np.concatenate(([0], np.cumsum(parts)[:-1]))
    frac = (np.arange(owner.size) - first[owner]) / parts[owner]
    xy = pts[owner] + frac[:, None] * (pts[owner + 1] - pts[owner])
    xy = np.vstack((xy, pts[-1]))
    s, eta = frame.from_chart(xy[:, 0], xy[:, 1])
    s, eta = np.array(s, dtype=float), np.array(eta, dtype=float)
    s[0], eta[0] = 0.0, 0.0
    s[-1], eta[-1] = frame.length_m, 0.0
    bad = np.flatnonzero(~(np.abs(eta) < frame.half_width_m))
    if bad.size:
        raise ValueError('polyline_xy must stay within the corridor half-width %r m, got '
                         '|eta| = %r m at station %d' % (frame.half_width_m,
                                                         abs(float(eta[bad[0]])), bad[0]))
    back = np.flatnonzero(~(np.diff(s) > 0.0))
    if back.size:
        raise ValueError('polyline_xy must advance along the frame, got s = %r after %r at '
                         'station %d' % (float(s[back[0] + 1]), float(s[back[0]]),
                                         back[0] + 1))
    return s, eta


def load_kernels():
    """
    Load (or compile) the corridor's kernels that a short plan may never call.

    The few-point nearest sample (a smoothing's check) and the least
    distance between far parts (a corridor turning more than 50° from its
    chord), on dummy points: for the warm-ups that load a first plan's
    kernels ahead of it (:mod:`ship_routing.warm_up`,
    :mod:`ship_routing.ros.warm_plan`).
    """
    _least_far_distance(np.zeros(2), np.zeros((2, 2)), 1.0)
    _nearest(np.zeros((1, 2)), np.zeros((2, 2)))

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Straight legs on the chart: are they navigable all along? (issue #7, a hard constraint).

A leg is navigable when every point along it is: not on land, inside every
field's box and with sea-state data (SPEC §6: NaN ``hs`` is not navigable).
Checking the end points or the midpoint alone lets a leg cut across an
island or a cape; here each leg is sampled densely, at most ``step_m``
apart (default half the sea's finest grid spacing), in one vectorised call,
and a land mask that can say so (``segments_hit``) is asked exactly which
cells the leg passes through, so that no clipped corner of a land cell is
missed.
"""

import numpy as np

#: Samples per leg when neither ``step_m`` nor the sea's resolution sets them.
DEFAULT_SAMPLES = 9
#: Default sample spacing as a fraction of the sea's finest grid spacing.
RESOLUTION_FRACTION = 0.5
#: Headings a medium without ``navigable`` is probed along.
PROBE_DIRECTIONS = 8
#: The most samples one leg gets (a guard against a tiny step on a long leg).
MAX_SAMPLES = 4097
#: The most points the medium is asked about in one call here (a bound on the memory of
#: its temporaries: larger requests are answered in pieces of this size).
CHUNK_POINTS = 1 << 20


def sample_count(length_m, step_m):
    """Return the samples per leg (ends included) so that they are at most ``step_m`` apart."""
    length_m = np.asarray(length_m, dtype=float)
    if step_m is None:
        return np.full(length_m.shape, DEFAULT_SAMPLES, dtype=int)
    n = np.ceil(length_m / float(step_m)).astype(int) + 1
    return np.clip(n, 2, MAX_SAMPLES)


def resolution(sea):
    """Return the sea's finest grid spacing (m) from its ``resolution_m()``, or None (analytic)."""
    method = getattr(sea, 'resolution_m', None)
    value = method() if callable(method) else None
    return None if value is None else float(value)


def default_step(sea):
    """Return the sample spacing (m) legs are checked at: half the sea's finest grid spacing."""
    value = resolution(sea)
    return None if value is None else RESOLUTION_FRACTION * value


def navigable_points(sea, x, y, t=0.0):
    """
    Return a boolean mask: True where the sea is navigable at (x, y, t).

    Uses ``sea.navigable`` when the medium has it (land, boxes, data); any
    other medium is asked ``made_good`` along ``PROBE_DIRECTIONS`` headings
    and a point is navigable where some heading is feasible (a current
    against one direction does not close the water).  More than
    ``CHUNK_POINTS`` points are asked in pieces.
    """
    x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
    if x.size > CHUNK_POINTS:
        flat = [np.ascontiguousarray(a).reshape(-1) for a in (x, y, t)]
        out = np.empty(x.size, dtype=bool)
        for k in range(0, x.size, CHUNK_POINTS):
            piece = slice(k, k + CHUNK_POINTS)
            out[piece] = navigable_points(sea, *(a[piece] for a in flat))
        return out.reshape(x.shape)
    nav = getattr(sea, 'navigable', None)
    if callable(nav):
        return np.asarray(nav(x, y, t), dtype=bool)
    yaws = np.linspace(-np.pi, np.pi, PROBE_DIRECTIONS, endpoint=False)
    track = yaws.reshape((-1,) + (1,) * x.ndim)
    feasible = np.asarray(sea.made_good(x, y, track, t).feasible, dtype=bool)
    return np.broadcast_to(feasible, (PROBE_DIRECTIONS,) + x.shape).any(axis=0)


def _samples(ax, ay, bx, by, t, step_m, sea):
    """Return ``(owner, x, y, t, m)``: dense samples of every segment and their segment."""
    ax, ay, bx, by = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (ax, ay, bx, by))
    ax, ay, bx, by = np.broadcast_arrays(ax, ay, bx, by)
    if step_m is None:
        step_m = default_step(sea)
    counts = sample_count(np.hypot(bx - ax, by - ay), step_m)
    t = np.broadcast_to(np.asarray(t, dtype=float), ax.shape)
    owner = np.repeat(np.arange(ax.size), counts)
    # Fraction along each segment: 0, 1/(n-1), ..., 1 for that segment's n.
    first = np.concatenate(([0], np.cumsum(counts)[:-1]))
    frac = (np.arange(owner.size) - first[owner]) / (counts[owner] - 1.0)
    x = ax[owner] + frac * (bx - ax)[owner]
    y = ay[owner] + frac * (by - ay)[owner]
    return owner, x, y, t[owner], ax.size


def _in_chunks(check, sea, ax, ay, bx, by, t, step_m, **extra):
    """
    Return ``check`` of the segments, asked in groups of about CHUNK_POINTS samples.

    Each group holds the segments whose first sample falls in one stretch of
    CHUNK_POINTS (so at most CHUNK_POINTS + MAX_SAMPLES samples).
    """
    ax, ay, bx, by = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (ax, ay, bx, by))
    ax, ay, bx, by = np.broadcast_arrays(ax, ay, bx, by)
    step = default_step(sea) if step_m is None else step_m
    counts = sample_count(np.hypot(bx - ax, by - ay), step)
    t = np.broadcast_to(np.asarray(t, dtype=float), ax.shape)
    if counts.sum() <= CHUNK_POINTS:
        return check(sea, ax, ay, bx, by, t, step_m, **extra)
    group = (np.cumsum(counts) - counts) // CHUNK_POINTS
    out = np.empty(ax.size, dtype=bool)
    for g in np.unique(group):
        k = np.flatnonzero(group == g)
        out[k] = check(sea, ax[k], ay[k], bx[k], by[k], t[k], step_m,
                       **{name: (v[k] if np.ndim(v) else v) for name, v in extra.items()})
    return out


def _compiled(sea, ax, ay, bx, by, t, step_m, track, course):
    """
    Return the verdicts of the same samples by the sea's compiled pass, or None.

    ``sea.segments_sailable`` (:meth:`ship_routing.sea.motion.Sea.segments_sailable`:
    every sample of every leg in one pass, a leg left at its first failing sample),
    asked with the samples' counts and courses of the numpy path below.  None (the
    numpy path answers) for a medium without it or that declines, legs that are not
    one-dimensional, or a coordinate that is not finite.
    """
    fast = getattr(sea, 'segments_sailable', None)
    if fast is None:
        return None
    ax, ay, bx, by = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, dtype=float))
                                           for a in (ax, ay, bx, by)))
    if ax.ndim != 1 or not np.isfinite(ax + ay + bx + by).all():
        return None
    step = default_step(sea) if step_m is None else step_m
    counts = sample_count(np.hypot(bx - ax, by - ay), step)
    t = np.broadcast_to(np.asarray(t, dtype=float), ax.shape)
    yaw = None
    if course:
        yaw = np.arctan2(by - ay, bx - ax) if track is None else \
            np.broadcast_to(np.asarray(track, dtype=float), ax.shape)
    return fast(ax, ay, bx, by, t, counts, yaw)


def segments_navigable(sea, ax, ay, bx, by, t=0.0, step_m=None):
    """
    Return a boolean array, one per segment A→B: navigable at every sample along it.

    ``ax, ay, bx, by`` (M,) chart metres; ``t`` scalar or (M,) seconds, the
    time the whole segment is judged at; ``step_m`` the largest gap between
    samples (default :func:`default_step`, or ``DEFAULT_SAMPLES`` per leg for
    an analytic sea).  Both ends are sampled; many samples are asked in
    pieces of at most ``CHUNK_POINTS``.
    """
    fast = _compiled(sea, ax, ay, bx, by, t, step_m, None, False)
    if fast is not None:
        return fast
    return _in_chunks(_navigable_once, sea, ax, ay, bx, by, t, step_m)


def _navigable_once(sea, ax, ay, bx, by, t, step_m):
    """Return :func:`segments_navigable` of segments asked in one call."""
    owner, x, y, ts, m = _samples(ax, ay, bx, by, t, step_m, sea)
    if m == 0:
        return np.zeros(0, dtype=bool)
    ok = navigable_points(sea, x, y, ts)
    return (np.bincount(owner[~ok], minlength=m) == 0) & ~segments_on_land(sea, ax, ay, bx, by)


def segments_on_land(sea, ax, ay, bx, by):
    """
    Return per segment whether it passes through a land cell of the sea's mask (exact).

    Asks the mask's ``segments_hit`` (every cell the segment crosses); a sea
    without land, or with a mask that cannot say, gives False (its land is
    then judged by the dense samples alone).
    """
    m = np.broadcast(*(np.atleast_1d(a) for a in (ax, ay, bx, by))).size
    # A forecast's sea: every land part in one compiled pass (the same answer).
    packed = getattr(sea, 'segments_on_land', None)
    found = packed(ax, ay, bx, by) if callable(packed) else None
    if found is not None:
        return np.broadcast_to(found.reshape(-1), (m,))
    hit = getattr(getattr(sea, 'land', None), 'segments_hit', None)
    if hit is None:
        return np.zeros(m, dtype=bool)
    return np.broadcast_to(np.asarray(hit(ax, ay, bx, by), dtype=bool), (m,))


def segments_sailable(sea, ax, ay, bx, by, t=0.0, step_m=None, track=None):
    """
    Return a boolean array, one per segment: navigable and sailable at every dense sample.

    As :func:`segments_navigable`, and the speed made good along the
    segment's course (or ``track``, chart yaw per segment, e.g. the chord
    bearing of Case 1) is feasible at every sample too: a leg whose course
    cannot be held somewhere along it (a cross current as fast as the ship,
    a sea over the hard limits) cannot be sailed as published, though its
    quadrature points may all miss the patch.
    """
    if track is not None and np.ndim(track) > 0:
        track = np.broadcast_to(np.asarray(track, dtype=float),
                                np.broadcast(*(np.atleast_1d(a) for a in (ax, ay, bx, by))).shape)
    fast = _compiled(sea, ax, ay, bx, by, t, step_m, track, True)
    if fast is not None:
        return fast
    return _in_chunks(_sailable_once, sea, ax, ay, bx, by, t, step_m, track=track)


def _sailable_once(sea, ax, ay, bx, by, t, step_m, track=None):
    """Return :func:`segments_sailable` of segments asked in one call."""
    owner, x, y, ts, m = _samples(ax, ay, bx, by, t, step_m, sea)
    if m == 0:
        return np.zeros(0, dtype=bool)
    ax, ay, bx, by = (np.broadcast_to(np.atleast_1d(np.asarray(a, dtype=float)), (m,))
                      for a in (ax, ay, bx, by))
    yaw = np.arctan2(by - ay, bx - ax) if track is None else \
        np.broadcast_to(np.asarray(track, dtype=float), (m,))
    ok = navigable_points(sea, x, y, ts)
    ok &= np.asarray(sea.made_good(x, y, yaw[owner], ts).feasible, dtype=bool)
    return (np.bincount(owner[~ok], minlength=m) == 0) & ~segments_on_land(sea, ax, ay, bx, by)

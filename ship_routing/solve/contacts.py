# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Legs held against a coast: linear contact constraints and Newton's step along them (issue 17).

A leg k of the corridor optimiser (:mod:`ship_routing.solve.polish`) joins
stations ``P_k = C(s_k) + η_k N_k`` and ``P_{k+1}``.  When a step would put
it on land it first touches the land at one point Q, a fraction u along the
leg.  The point of the leg at u moves by ``(1 − u) N_k dη_k + u N_{k+1} dη_{k+1}``
(exactly: it is linear in η), so to first order the leg keeps Q on its sea
side while

    c_a η_k + c_b η_{k+1} ≤ r,   (c_a, c_b) ∝ ((1 − u) n·N_k, u n·N_{k+1}),

n the leg's unit normal towards Q; ``(c_a, c_b)`` is scaled to unit length,
so ``r − c·η`` is the leg's clearance in metres of η.  A stretch of coast is
the intersection of such half-planes, one per corner the leg has touched:
each stays true while the leg slides along the coast (the corner is still
there), so the held set only ever narrows the feasible set to what it is.

Newton's step with the held contacts is the equality-constrained quadratic
programme ``min gᵀd + ½ dᵀHd`` subject to ``c_j·d = clearance_j − margin``
(H tridiagonal and shifted positive definite: one banded Cholesky factor,
one solve per contact, the multipliers from the small Schur complement
``A H⁻¹ Aᵀ``).  A contact whose multiplier is negative would be left by the
step the model wants: it is released and the step solved again (the
active-set method for a convex QP, Nocedal & Wright, *Numerical
Optimization*, 2nd ed., Algorithm 16.3).
"""

from dataclasses import dataclass

import numpy as np
from scipy.linalg.lapack import dpbtrf, dpbtrs

#: Shifts tried (decades of the diagonal) before the Hessian is taken as it is.
_SHIFTS = 40
#: Two contacts of one leg whose normals agree to this (cosine) are one contact.
SAME_NORMAL = 0.9999


@dataclass(frozen=True)
class Contact:
    """Leg ``leg`` (stations leg, leg+1) held by ``ca·η_leg + cb·η_{leg+1} ≤ r`` (|c| = 1)."""

    leg: int
    ca: float
    cb: float
    r: float

    def clearance(self, eta):
        """Return ``r − c·η`` (m): how far the leg may still move towards the contact."""
        return self.r - self.ca * eta[self.leg] - self.cb * eta[self.leg + 1]


def contact(leg, ca, cb, eta_a, eta_b):
    """Return the :class:`Contact` of normal (ca, cb) through offsets (η_a, η_b); None if c = 0."""
    norm = float(np.hypot(ca, cb))
    if not (np.isfinite(norm) and norm > 0.0):
        return None
    ca, cb = ca / norm, cb / norm
    return Contact(int(leg), float(ca), float(cb), float(ca * eta_a + cb * eta_b))


def merged(held, new, margin):
    """Return ``held`` and those of ``new`` unlike every held one (normal; r to ``margin``)."""
    out = list(held)
    for c in new:
        if not any(h.leg == c.leg and h.ca * c.ca + h.cb * c.cb > SAME_NORMAL
                   and abs(h.r - c.r) <= margin for h in out):
            out.append(c)
    return out


def shifted_factor(diag, off, idx):
    """
    Return (the banded Cholesky factor of H on stations ``idx``, the shift μ of H + μI).

    H tridiagonal symmetric (``diag``, ``off``; only consecutive stations of
    ``idx`` coupled), shifted until LAPACK pbtrf factorises it; (None, μ) if
    it never did.
    """
    dg = diag[idx]
    of = np.where(np.diff(idx) == 1, off[idx[:-1]], 0.0)
    scale = float(np.max(np.abs(dg))) if dg.size else 1.0
    scale = scale if scale > 0.0 and np.isfinite(scale) else 1.0
    shift = 0.0
    for _ in range(_SHIFTS):
        band = np.empty((2, idx.size))
        band[0, 0] = 0.0
        band[0, 1:] = of
        band[1] = dg + shift
        c, info = dpbtrf(band, lower=0)
        if info == 0:
            return c, shift
        shift = 1e-8 * scale if shift == 0.0 else 10.0 * shift
    return None, shift


def _solve(factor, rhs):
    """Return H⁻¹ rhs ((n,) or (n, m)) from the banded factor."""
    x, info = dpbtrs(factor, rhs if rhs.ndim == 2 else rhs[:, None], lower=0)
    if info != 0:
        return None
    return x if rhs.ndim == 2 else x[:, 0]


def held_step(g, diag, off, fixed, held, eta, margin):
    """
    Return ``(d, shift, active)``: Newton's step keeping the legs off their contacts.

    ``g`` (N+1,) the gradient, ``diag`` (N+1,) and ``off`` (N,) the
    tridiagonal Hessian H (shifted positive definite), ``fixed`` (N+1,)
    stations that do not move (d = 0 there), ``held`` the :class:`Contact`
    list, ``eta`` the offsets now.  d minimises ``gᵀd + ½ dᵀHd`` subject to
    every contact's ``c·d ≤ clearance − margin`` (a leg already closer keeps
    its clearance: ``c·d ≤ 0``): the working set starts with the contacts the
    free step would break, the most broken is added and the most negative
    multiplier released until none is broken and none negative (at most
    ``4·len(held) + 8`` changes; then the last step found).  ``active`` the
    contacts held at equality.  Without a positive definite factor d is 0.
    """
    d = np.zeros_like(g)
    idx = np.flatnonzero(~fixed)
    rows = [c for c in held if not (fixed[c.leg] and fixed[c.leg + 1])]
    if idx.size == 0:
        return d, 0.0, []
    factor, shift = shifted_factor(diag, off, idx)
    if factor is None:
        return d, shift, []
    y0 = _solve(factor, -g[idx])
    if y0 is None:
        return d, shift, []
    d[idx] = y0
    if not rows:
        return d, shift, []
    pos = np.full(g.size, -1)
    pos[idx] = np.arange(idx.size)
    a = np.zeros((len(rows), idx.size))
    for j, c in enumerate(rows):
        if pos[c.leg] >= 0:
            a[j, pos[c.leg]] = c.ca
        if pos[c.leg + 1] >= 0:
            a[j, pos[c.leg + 1]] = c.cb
    y = _solve(factor, np.ascontiguousarray(a.T))
    if y is None:
        return d, shift, []
    want = np.array([max(c.clearance(eta) - margin, 0.0) for c in rows])
    schur = a @ y
    base = a @ y0                          # c·d of the free step
    tol = 1e-9 * max(float(np.max(np.abs(want))), margin, 1e-300)
    work = []
    step = y0
    for _ in range(4 * len(rows) + 8):
        if work:
            w = np.array(work)
            lam = np.linalg.lstsq(schur[np.ix_(w, w)], base[w] - want[w], rcond=1e-12)[0]
            worst = int(np.argmin(lam))
            if lam[worst] < 0.0:
                work.pop(worst)
                continue
            step = y0 - y[:, w] @ lam
        broken = a @ step - want
        if work:
            broken[np.array(work)] = -np.inf
        j = int(np.argmax(broken))
        if broken[j] <= tol:
            break
        work.append(j)
    d[idx] = step
    return d, shift, [rows[j] for j in work]

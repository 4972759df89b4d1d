# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Local optimiser on a route's own corridor, exact in moving weather (issue #7 item 2).

Stations ``P_i = C(s_i) + η_i·N(s_i)`` of a :class:`~ship_routing.solve.corridor.CurvedFrame`
(ends fixed) join straight chart legs.  Leg i (``P_{i−1} → P_i``, chart length
``L_i``, course ``φ_i``) takes the implicit time (SPEC §3.1, Gauss–Legendre
in place of the midpoint; ``quadrature=1`` is the midpoint rule)

    τ_i = L_i · Σ_j w_j ψ(Q_ij, φ_i, t_{i−1} + u_j τ_i),   t_i = t_{i−1} + τ_i,

``Q_ij = P_{i−1} + u_j (P_i − P_{i−1})``, ``ψ = 1/(k·G)`` from the medium's
``made_good`` (Case 1 asked along the chord bearing start → goal, Case 2
along φ_i), +inf where infeasible.  ``T(η) = t_N − t_0`` is minimised by
Newton's method with the exact gradient of one backward (adjoint) pass,

    μ_N = 1,   μ_{i−1} = μ_i (1 + ∂τ_i/∂t_{i−1}),
    ∂T/∂η_k = μ_k ∂τ_k/∂η_k + μ_{k+1} ∂τ_{k+1}/∂η_k,

the partials by central differences of the per-leg implicit τ (all stencils
of all legs in one ``made_good`` call per fixed-point step), the tridiagonal
Hessian of ``Σ μ_i τ_i`` from the same stencil (shifted positive definite,
LAPACK pbtrf), and a backtracking line search on T itself.

Land is a hard constraint: a leg is feasible only when
:func:`ship_routing.solve.legs.segments_sailable` passes it (dense samples)
and every quadrature point is feasible.  The first estimate must be
navigable and every accepted step stays so: when a trial step puts legs on
land, each is held by the linearised half-plane of the point it first
touches (:mod:`ship_routing.solve.contacts`: found by searching the move's
fraction and the leg's pieces), and Newton's step is solved again as a
quadratic programme with those contacts as inequalities (an active set:
contacts held while the step would break them, released when their
multiplier turns negative), so that a leg slides along the coast instead of
stopping where it touched; the trust radius grows again after a step
accepted at its first try.  Where no point of a failing leg is found (an
infeasible quadrature point alone), or the held steps fail, the stations at
the ends of such legs are frozen for the step instead (the search of
``ACTIVE_SET = False``), and a sea without a dense check (analytic, no land)
freezes as ever.

Penalty zones (``Sea.penalty``, :mod:`ship_routing.sea.zone_penalty`) add
each leg's exact penalty P_i(P_{i−1}, P_i) (its true length inside a zone
times the zone's rate; independent of time) to the objective: J = T + Σ P_i
is minimised, with ∂P/∂η by the same central differences on the same
stencil (weight 1: the penalty does not move the clock, so no adjoint).
P is continuous but has kinks where a leg's end crosses a zone's edge or the
leg passes one of its vertices: there the central difference (the gradient's
step, ~1e-4 of a leg) averages the two one-sided slopes, the Hessian's wider
step sees the kink as a curvature, and the line search on J itself (not on
its model) decides; a route that goes round a zone ends against its edge
"at a kink", as one round land does.  ``travel_time_s`` and the ETAs stay
the sailed time; ``penalty_s`` is the penalty paid.
"""

from dataclasses import dataclass
import functools
import sys

import numpy as np
from scipy.linalg.lapack import dpbtrs

from ship_routing import validation
from ship_routing.sea.motion import Sea
from ship_routing.solve import contacts, legs, track

#: Central-difference step in η, relative to the mean leg length.
FD_REL = 1e-4
#: Central-difference step of the Hessian in η, relative to the mean leg length.
HESS_REL = 1e-2
#: A full step shorter than this many Hessian steps switches to the gradient's step.
HESS_SWITCH = 10.0
#: Central-difference step in time (s), relative to the mean leg time.
FD_TIME_REL = 1e-4
#: Relative tolerance of the implicit leg times and the ETAs.
TIME_RTOL = 1e-14
#: Fixed-point passes allowed beyond N (time-dependent seas).
EXTRA_PASSES = 40
#: Step halvings of the line search.
MAX_HALVINGS = 30
#: Tolerance of a coarse level of :func:`optimise_levels`, relative to its mean leg.
COARSE_TOL_REL = 1e-3
#: A cut step lowering T by less than this (relative) ends the iteration (a kink).
TIME_STALL_RTOL = 1e-9
#: A step shorter than tol_m that lowers T by less than this fraction ends the polish.
CRAWL_RTOL = 1e-8
#: Halvings of a step that puts legs on land before their stations are frozen.
CUTS_BEFORE_FREEZE = 3
#: First trust radius (largest station step) in mean leg lengths.
TRUST_LEGS = 4.0
#: Contacts: rounds of the search for the fraction of a move that first puts a leg on land
#: and the fractions tried a round (also the pieces a touching leg is cut into, twice, to
#: find where it touches), the clearance a held leg keeps (a fraction
#: of tol_m) and the rounds of contacts found in one line search before its steps are halved.
TOUCH_ROUNDS = 6
TOUCH_PIECES = 32
CONTACT_MARGIN = 0.1
CONTACT_ROUNDS = 8
#: A contact whose leg has moved this many mean legs away from it is forgotten.
CONTACT_FAR = 1.0
#: Legs pressed against land are held by contact constraints (:mod:`contacts`); False:
#: their stations are frozen for the step instead.
ACTIVE_SET = True
#: Armijo constant of the line search.
ARMIJO = 1e-4
#: The smoothing phase (``smooth_rel``) ends when a step the line search cut lowered T by
#: less than this (relative): it only prepares the exact phase, which refines from there.
SMOOTH_GAIN_RTOL = 1e-7
#: The planner's exact phase stops when a step lowers T by less than this (relative): where
#: Newton converges quadratically that step was the last one that mattered; along a kink
#: (a calm's edge, a coast) the steps crawl on, each gaining a few 1e-8 of T (on
#: Hamilton's sea 8 more steps for 1.4e-7 of T in all).
EXACT_GAIN_RTOL = 1e-7
#: The smoothing phase also stops after LINEAR_STEPS steps each longer than this fraction
#: of the one before (linear convergence: the exact phase does better from there).
SMOOTH_LINEAR_RATIO = 0.6
LINEAR_STEPS = 4
#: A step the line search had to cut, taken with the exact Hessian, brings back the wide
#: one (the exact curvature at a kink is only the legs' geometry: Newton overshoots it).
HESS_BACKOFF = True
#: A coarse level of :func:`optimise_levels` runs the exact phase after the smoothing one.
COARSE_EXACT = False
#: A smoothing step below this fraction of a gridded sea's resolution is skipped.
SMOOTH_MIN_RESOLUTION = 0.05
#: With ``final_agree_rtol`` (the planner's, on a sea with safety rules): the polish with
#: ``final_quadrature`` points is skipped where that price of the finest answer is within this
#: fraction of T of the 3-point one (the 3-point optimum then exploits no error of its rule
#: worth polishing; on the rules' walls and speed caps that polish only crawls along the kink).
FINAL_AGREE_RTOL = 1e-6
#: A coarse level of :func:`optimise_levels` has at least this many legs (coarser, its long
#: legs see little of the sea: on the realistic seas 4 legs of 1000 n mi cost a third of the
#: polish and led to worse basins as often as to better ones).
MIN_LEVEL_LEGS = 8

# Stencil (Δa, Δb) of leg i's start and end station: the centre and the four axis
# points at the gradient's step h (rows 0-4), then the four axis points and the four
# corners at the Hessian's step (rows 5-12; second and mixed derivatives).
_GRAD_STENCIL = np.array([(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)], dtype=float)
_HESS_STENCIL = np.array([(1, 0), (-1, 0), (0, 1), (0, -1),
                          (1, 1), (1, -1), (-1, 1), (-1, -1)], dtype=float)


class PolishCancelled(Exception):
    """Raised by :func:`optimise` when its ``cancel()`` callback returns True."""


@dataclass(frozen=True)
class Polished:
    """
    The optimised route (chart metres, seconds, chart yaw radians).

    ``xy`` (N+1, 2), ``s``, ``eta`` (N+1,) on the frame; ``travel_time_s`` the
    model's T; ``leg_time_s`` (N,) τ_i; ``eta_s`` (N+1,) station ETAs after
    departure; ``course`` (N,) course made good φ_i; ``heading`` (N,) heading
    to steer at each leg's midpoint at its time; ``ground_speed_ms`` (N,)
    true length / τ_i; ``leg_feasible`` (N,); ``feasible`` every leg is;
    ``converged``, ``iterations``, ``gradient_norm`` (max |∂T/∂η| over the
    free stations, s/m), ``frozen`` (N+1,) stations held by the land
    constraint in the last step (the ends, and the stations of legs on a
    contact or frozen), ``message``, ``steps_m`` the largest station
    move of every iteration (m; the last may be a step below ``tol_m``);
    ``penalty_s`` the zone penalty of the legs (s; the objective minimised is
    ``travel_time_s + penalty_s``).
    """

    xy: np.ndarray
    s: np.ndarray
    eta: np.ndarray
    travel_time_s: float
    leg_time_s: np.ndarray
    eta_s: np.ndarray
    course: np.ndarray
    heading: np.ndarray
    ground_speed_ms: np.ndarray
    leg_feasible: np.ndarray
    feasible: bool
    converged: bool
    iterations: int
    gradient_norm: float
    frozen: np.ndarray
    message: str
    steps_m: tuple = ()
    penalty_s: float = 0.0

    @property
    def objective_s(self):
        """Return what was minimised: the travel time plus the zone penalty (s)."""
        return self.travel_time_s + self.penalty_s


def is_static(sea):
    """
    Return True when the medium provably does not change with time.

    A reference-problem medium is static; a :class:`~ship_routing.sea.motion.Sea`
    is when each of its fields has at most one time slab, is the analytic
    Hamilton sea, or says ``time_dependent = False`` itself (an analytic
    field without a ``t`` axis may change with t: it is not assumed static);
    any other medium by its own ``time_dependent`` attribute.  Anything else
    is treated as time-dependent (correct, only slower).
    """
    if _is_zermelo(sea):
        return True
    if not isinstance(sea, Sea):
        flag = getattr(sea, 'time_dependent', None)
        return False if flag is None else not flag
    for fld in (sea.waves, sea.currents, getattr(sea, 'wind', None), sea.chart_scale):
        if fld is None or _is_hamilton(fld):
            continue
        flag = getattr(fld, 'time_dependent', None)
        if flag is not None:
            if flag:
                return False
            continue
        times = getattr(fld, 't', None)
        if times is None or np.size(times) > 1:
            return False
    return True


def has_rules(sea):
    """
    Return True when ``sea`` carries issue #21's safety rules.

    Keep-out zones or shallow water among its land (a
    :class:`~ship_routing.geo.zones.ZoneMask` or
    :class:`~ship_routing.sea.depth.ShallowMask`, alone or in a
    :class:`~ship_routing.sea.hazards.HazardMask`), penalty zones
    (``sea.penalty``) or IMO MSC.1/Circ.1228 phenomena avoided (a ship whose
    ``avoid`` names some).  Without their modules imported, no mask is one.
    """
    if getattr(sea, 'penalty', None) is not None:
        return True
    if getattr(getattr(sea, 'ship', None), 'avoid', ()):
        return True
    kinds = tuple(getattr(sys.modules.get(m), c) for m, c in (
        ('ship_routing.geo.zones', 'ZoneMask'), ('ship_routing.sea.depth', 'ShallowMask'))
        if m in sys.modules)
    land = getattr(sea, 'land', None)
    parts = getattr(land, 'masks', None) or (land,)
    return bool(kinds) and any(isinstance(m, kinds) for m in parts)


def _is_zermelo(sea):
    """
    Return whether ``sea`` is a :class:`~ship_routing.sea.reference_problems.ZermeloMedium`.

    Without importing that module (it imports scipy.optimize and scipy.spatial, a tenth of
    a second): when it was never imported, no medium can be one.
    """
    module = sys.modules.get('ship_routing.sea.reference_problems')
    return module is not None and isinstance(sea, module.ZermeloMedium)


def _is_hamilton(fld):
    """
    Return whether ``fld`` is an analytic :class:`~ship_routing.sea.hamilton_sea.HamiltonSea`.

    Without importing that module (its compiled kernel loads in tenths of a
    second): when it was never imported, no field can be one.
    """
    module = sys.modules.get('ship_routing.sea.hamilton_sea')
    return module is not None and isinstance(fld, module.HamiltonSea)


def _needs_dense_check(sea):
    """
    Return False only for a sea navigable everywhere (no land, no box, no missing data).

    That is a :class:`~ship_routing.sea.motion.Sea` without land whose fields
    are all analytic Hamilton seas (or absent); there the dense samples of
    :func:`ship_routing.solve.legs.segments_navigable` cannot fail and the
    quadrature points' feasibility is the whole constraint.
    """
    if not isinstance(sea, Sea) or sea.land is not None:
        return True
    return not all(f is None or _is_hamilton(f)
                   for f in (sea.waves, sea.currents, getattr(sea, 'wind', None),
                             sea.chart_scale))


def _gauss(quadrature):
    """Return Gauss–Legendre nodes u (0, 1) and weights summing to 1 (read-only arrays)."""
    if isinstance(quadrature, bool) or int(quadrature) != quadrature or quadrature < 1:
        raise ValueError('quadrature must be an integer >= 1, got %r' % (quadrature,))
    return _gauss_rule(int(quadrature))


@functools.lru_cache(maxsize=16)
def _gauss_rule(points):
    # numpy's leggauss costs 0.1-0.2 ms (an eigenvalue problem): a plan asks for the same
    # two or three rules a dozen times.
    x, w = np.polynomial.legendre.leggauss(points)
    u, w = 0.5 * (x + 1.0), 0.5 * w
    u.flags.writeable = w.flags.writeable = False
    return u, w


class _Problem:
    """The discrete travel time T(η) of SPEC §3.1 on fixed stations s, and its derivatives."""

    def __init__(self, sea, frame, s, case, departure_time_s, quadrature, static, fd_rel,
                 step_m, hess_rel=None):
        self.sea = sea
        self.frame = frame
        self.s = np.asarray(s, dtype=float)
        self.n = self.s.size - 1
        self.case = track.check_case(case)
        self.dep = float(departure_time_s)
        self.u, self.w = _gauss(quadrature)
        self.base = np.asarray(frame.point(self.s), dtype=float)
        self.nrm = np.asarray(frame.normal(self.s), dtype=float)
        self.static = static
        self.h = fd_rel * frame.length_m / self.n
        self.hh = self.h if hess_rel is None else hess_rel * frame.length_m / self.n
        # (Resolved once: the sea's resolution is a scan of its axes, asked per check.)
        self.step_m = legs.default_step(sea) if step_m is None else step_m
        self.dense_check = _needs_dense_check(sea)
        self.chord_yaw = float(np.arctan2(frame.goal[1] - frame.start[1],
                                          frame.goal[0] - frame.start[0]))
        self.calls = 0
        self.penalty = getattr(sea, 'penalty', None)
        # The legs the last dense check failed (asked first by :meth:`fails_a_suspect`).
        self.suspects = np.zeros(0, dtype=int)
        # Calls of :meth:`touches` (contacts looked for).
        self.touched = 0

    def leg_penalty(self, a, b):
        """Return the zone penalty (s) of legs a → b ((K, 2) each); zeros without zones."""
        if self.penalty is None:
            return np.zeros(len(a))
        return self.penalty.leg_seconds(a[:, 0], a[:, 1], b[:, 0], b[:, 1],
                                        getattr(self.sea, 'chart_scale', None))

    def points(self, eta):
        """Return the stations' chart positions (N+1, 2)."""
        return self.base + eta[:, None] * self.nrm

    def _prices(self, ax, ay, dx, dy):
        """Return the :class:`_LegPrices` of legs from (ax, ay) by (dx, dy) (K,) each."""
        return _LegPrices(self, ax, ay, dx, dy)

    def leg_times(self, a, b, t0, guess=None):
        """
        Return τ (K,) of legs a → b ((K, 2) each) leaving at ``t0`` (s after departure).

        Solves the implicit τ by fixed-point steps (one for a static sea).
        """
        dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
        length = np.hypot(dx, dy)
        t_abs = self.dep + t0
        prices = self._prices(a[:, 0], a[:, 1], dx, dy)
        if self.static:
            return length * prices(t_abs[:, None] + 0.0 * self.u)
        tau = guess
        if tau is None or not np.all(np.isfinite(tau)):
            tau = length * prices(t_abs[:, None] + 0.0 * self.u)
        for _ in range(EXTRA_PASSES):
            good = np.isfinite(tau)
            times = t_abs[:, None] + self.u * np.where(good, tau, 0.0)[:, None]
            val = prices(times)
            new = length * val
            both = good & np.isfinite(new)
            change = np.abs(np.where(both, new, 0.0) - np.where(both, tau, 0.0))
            tau = new
            if np.all(change <= TIME_RTOL * np.abs(np.where(np.isfinite(tau), tau, 0.0))):
                break
        return tau

    def _march(self, a, b):
        """Return τ (N,) of the legs a → b sailed one after another from the departure."""
        tau = np.full(self.n, np.inf)
        t0 = 0.0
        for k in range(self.n):
            tau[k] = self.leg_times(a[k:k + 1], b[k:k + 1], np.array([t0]))[0]
            if not np.isfinite(tau[k]):
                break
            t0 += tau[k]
        return tau

    def evaluate(self, eta, guess=None):
        """
        Return ``(T, τ, t)``: travel time, leg times (N,), station ETAs (N+1,) after departure.

        Time-dependent seas: every pass prices all legs at the previous pass's
        ETAs and implicit leg times (one ``made_good`` call) until the ETAs
        settle; T is inf when a leg is infeasible.
        """
        p = self.points(eta)
        a, b = p[:-1], p[1:]
        if self.static:
            tau = self.leg_times(a, b, np.zeros(self.n))
        else:
            dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
            length = np.hypot(dx, dy)
            prices = self._prices(a[:, 0], a[:, 1], dx, dy)
            if guess is None or not np.all(np.isfinite(guess)):
                tau = length * prices(np.full((self.n, self.u.size), self.dep))
                if not np.all(np.isfinite(tau)):
                    # Closed at the departure is not closed when the ship gets there (a
                    # sea over the hard limit that clears): leg by leg from the start.
                    tau = self._march(a, b)
            else:
                tau = np.array(guess, dtype=float)
            for _ in range(self.n + EXTRA_PASSES):
                if not np.all(np.isfinite(tau)):
                    break
                t0 = np.concatenate(([0.0], np.cumsum(tau)[:-1]))
                times = self.dep + t0[:, None] + self.u * tau[:, None]
                new = length * prices(times)
                done = np.all(np.isfinite(new)) and \
                    np.max(np.abs(np.cumsum(new) - np.cumsum(tau))) <= \
                    TIME_RTOL * np.sum(new)
                tau = new
                if done:
                    break
        etas = np.concatenate(([0.0], np.cumsum(tau)))
        total = float(etas[-1]) if np.all(np.isfinite(tau)) else float('inf')
        if self.penalty is not None and np.isfinite(total):
            total += float(np.sum(self.leg_penalty(a, b)))      # the objective J = T + P
        return total, tau, etas

    def navigable(self, eta, etas, only=None):
        """
        Return per-leg sailability (N,) by dense sampling, judged at the legs' mid times.

        Navigable (no land, inside the fields, with data) and the course held at every
        sample (:func:`ship_routing.solve.legs.segments_sailable`).  ``only`` (leg
        indices): those legs' answers alone, each the same as in the whole check (a
        leg's samples and time are its own).
        """
        if not self.dense_check:
            with np.errstate(invalid='ignore'):     # inf − inf after an infeasible leg
                ok = np.isfinite(np.diff(etas))
            return ok if only is None else ok[only]
        p = self.points(eta)
        t_mid = self.dep + 0.5 * (etas[1:] + etas[:-1]) if np.all(np.isfinite(etas)) \
            else self.dep
        a, b = p[:-1], p[1:]
        if only is not None:
            a, b = a[only], b[only]
            t_mid = t_mid[only] if np.ndim(t_mid) else t_mid
        ok = legs.segments_sailable(self.sea, a[:, 0], a[:, 1], b[:, 0], b[:, 1],
                                    t=t_mid, step_m=self.step_m,
                                    track=self.chord_yaw if self.case == 1 else None)
        if only is None and not ok.all():
            self.suspects = np.flatnonzero(~ok)
        return ok

    def legs_sailable(self, a, b, legs_k, etas):
        """
        Return whether legs a → b ((K, 2) each), in the places ``legs_k`` (K,), are sailable.

        Densely checked (:func:`ship_routing.solve.legs.segments_sailable`) at the mid
        times of the legs ``legs_k`` of the route now (ETAs ``etas``).
        """
        t_mid = self.dep + 0.5 * (etas[legs_k] + etas[legs_k + 1])
        return legs.segments_sailable(self.sea, a[:, 0], a[:, 1], b[:, 0], b[:, 1], t=t_mid,
                                      step_m=self.step_m,
                                      track=self.chord_yaw if self.case == 1 else None)

    def touches(self, eta, etas, d, bad, tol):
        """
        Return ``(found, unplaced)``: the :class:`~contacts.Contact` of the legs ``bad`` moved.

        The move η → η + d puts the legs ``bad`` on land (or out of the fields): the
        fraction θ of it at which each first fails the dense check is found to ``tol``
        metres of station move (``TOUCH_PIECES`` fractions a round, one check of them
        all), then the point touched along the leg, u, by the pieces of the leg just
        past θ that fail (two rounds of ``TOUCH_PIECES``).  ``unplaced``: legs whose
        dense check does not fail (an infeasible quadrature point alone).
        """
        bad = np.asarray(bad, dtype=int)
        self.touched += 1
        p0 = self.points(eta)
        move = d[:, None] * self.nrm
        scale = np.maximum(np.abs(d[bad]), np.abs(d[bad + 1]))
        lo, hi = np.zeros(bad.size), np.ones(bad.size)
        frac = np.arange(1, TOUCH_PIECES + 1) / TOUCH_PIECES
        for _ in range(TOUCH_ROUNDS):
            open_ = (hi - lo) * scale > tol
            if not open_.any():
                break
            k = np.flatnonzero(open_)
            theta = lo[k, None] + (hi - lo)[k, None] * frac             # (K, M)
            leg = np.repeat(bad[k], TOUCH_PIECES)
            th = theta.ravel()[:, None]
            ok = self.legs_sailable(p0[leg] + th * move[leg], p0[leg + 1] + th * move[leg + 1],
                                    leg, etas).reshape(k.size, TOUCH_PIECES)
            fails = ~ok
            any_fail = fails.any(axis=1)
            first = np.argmax(fails, axis=1)
            rows = np.arange(k.size)
            new_hi = np.where(any_fail, theta[rows, first], hi[k])
            new_lo = np.where(any_fail, np.where(first > 0, theta[rows, first - 1], lo[k]),
                              hi[k])
            lo[k], hi[k] = new_lo, new_hi
        placed = lo < 1.0
        a_hi = p0[bad] + hi[:, None] * move[bad]
        b_hi = p0[bad + 1] + hi[:, None] * move[bad + 1]
        u0, u1 = np.zeros(bad.size), np.ones(bad.size)
        for _ in range(2):
            edges = u0[:, None] + (u1 - u0)[:, None] * np.linspace(0.0, 1.0, TOUCH_PIECES + 1)
            pa = a_hi[:, None] + edges[:, :-1, None] * (b_hi - a_hi)[:, None]
            pb = a_hi[:, None] + edges[:, 1:, None] * (b_hi - a_hi)[:, None]
            t_mid = self.dep + 0.5 * (etas[bad] + etas[bad + 1])
            track = self.chord_yaw if self.case == 1 else None
            fail = ~legs.segments_sailable(
                self.sea, pa[..., 0].ravel(), pa[..., 1].ravel(), pb[..., 0].ravel(),
                pb[..., 1].ravel(), t=np.repeat(t_mid, TOUCH_PIECES), step_m=self.step_m,
                track=track).reshape(bad.size, TOUCH_PIECES)
            placed &= fail.any(axis=1)
            first = np.where(fail.any(axis=1), np.argmax(fail, axis=1), 0)
            last = np.where(fail.any(axis=1),
                            TOUCH_PIECES - 1 - np.argmax(fail[:, ::-1], axis=1), TOUCH_PIECES - 1)
            rows = np.arange(bad.size)
            u0, u1 = edges[rows, first], edges[rows, last + 1]
        u = 0.5 * (u0 + u1)
        found, unplaced = [], []
        for j, k in enumerate(bad):
            if not placed[j]:
                unplaced.append(int(k))
                continue
            ea, eb = eta[k] + lo[j] * d[k], eta[k + 1] + lo[j] * d[k + 1]
            a, b = self.base[k] + ea * self.nrm[k], self.base[k + 1] + eb * self.nrm[k + 1]
            tangent = b - a
            n = np.array([-tangent[1], tangent[0]]) / max(float(np.hypot(*tangent)), 1e-300)
            push = (1.0 - u[j]) * move[k] + u[j] * move[k + 1]
            if float(n @ push) < 0.0:
                n = -n
            c = contacts.contact(k, (1.0 - u[j]) * float(n @ self.nrm[k]),
                                 u[j] * float(n @ self.nrm[k + 1]), ea, eb)
            if c is None:
                unplaced.append(int(k))
            else:
                found.append(c)
        return found, unplaced

    def fails_a_suspect(self, eta, etas):
        """
        Return True when a leg the last failed dense check found unsailable still is.

        Then :meth:`navigable` is not all True either: a trial that only needs to know
        whether some leg fails (a cut before freezing) is answered by a few legs'
        samples (those pressed against a coast) instead of every leg's.  False says
        nothing: the whole check decides.
        """
        if not self.dense_check or self.suspects.size == 0:
            return False
        return not self.navigable(eta, etas, self.suspects).all()

    def derivatives(self, eta, tau, etas):
        """
        Return ``(g, diag, off, blocked)``: ∂T/∂η (N+1,) by the adjoint pass, the Hessian.

        ``diag`` (N+1,) and ``off`` (N,) (between stations k and k+1) of the
        Hessian of ``Σ μ_i τ_i`` with μ held fixed; ``blocked`` (N+1,) the
        stations of legs with an infeasible stencil point (their terms zero).
        """
        n, h, hh = self.n, self.h, self.hh
        p = self.points(eta)
        same = hh == h
        hess = _HESS_STENCIL[4:] if same else _HESS_STENCIL
        offsets = np.concatenate((h * _GRAD_STENCIL, hh * hess))
        m = offsets.shape[0]
        # Stencil legs, stacked (m, N, 2) -> (m·N, 2); then the two time stencils.
        a = p[:-1][None] + offsets[:, 0, None, None] * self.nrm[:-1][None]
        b = p[1:][None] + offsets[:, 1, None, None] * self.nrm[1:][None]
        if self.static:
            # The centre row is the legs' own times τ (the same points, no time): priced
            # are the other rows only, at no particular time.
            val = np.empty((m, n))
            val[0] = tau
            val[1:] = self.leg_times(a[1:].reshape(-1, 2), b[1:].reshape(-1, 2),
                                     np.zeros((m - 1) * n)).reshape(m - 1, n)
        else:
            t0 = np.broadcast_to(etas[:-1], (m, n))
            guess = np.broadcast_to(tau, (m, n))
            ht = FD_TIME_REL * max(float(np.mean(tau)), 1e-300)
            a = np.concatenate((a, p[:-1][None], p[:-1][None]))
            b = np.concatenate((b, p[1:][None], p[1:][None]))
            t0 = np.concatenate((t0, (etas[:-1] + ht)[None], (etas[:-1] - ht)[None]))
            guess = np.concatenate((guess, tau[None], tau[None]))
            rows = a.shape[0]
            val = self.leg_times(a.reshape(-1, 2), b.reshape(-1, 2), t0.reshape(-1),
                                 guess.reshape(-1)).reshape(rows, n)
        with np.errstate(invalid='ignore'):     # inf − inf where a stencil hits land
            out = self._assemble(val, n, m, h, hh, ht if not self.static else None, same)
        if self.penalty is None:
            return out
        # The penalty's terms: the same differences of the stencil legs' penalties, weight 1.
        pen = self.leg_penalty(a[:m].reshape(-1, 2), b[:m].reshape(-1, 2)).reshape(m, n)
        pg, pdiag, poff, _ = self._assemble(pen, n, m, h, hh, None, same, static=True)
        g, diag, off, blocked = out
        return (np.where(blocked, 0.0, g + pg), diag + pdiag,
                np.where(blocked[:-1] | blocked[1:], 0.0, off + poff), blocked)

    def _assemble(self, val, n, m, h, hh, ht, same, static=None):
        """
        Return :meth:`derivatives`' answer from the stencil's leg times ``val``.

        Central differences where both sides of a station's move are feasible; where
        one side is not (the leg pressed against land or the fields' edge) the
        one-sided difference of the feasible side, so a station beside a coast can
        still move away from it or along it; a curvature or a cross term that needs
        an infeasible point is left out (the Newton matrix is shifted definite
        anyway).  A station is blocked only when neither side of its own move is
        feasible on a leg it ends.
        """
        fin = np.isfinite(val)
        c = val[0]

        def slope(plus, minus, step):
            central = (val[plus] - val[minus]) / (2.0 * step)
            forward = (val[plus] - c) / step
            backward = (c - val[minus]) / step
            out = np.where(fin[plus] & fin[minus], central,
                           np.where(fin[plus], forward, np.where(fin[minus], backward, 0.0)))
            return np.where(fin[0], out, 0.0), fin[0] & (fin[plus] | fin[minus])

        def curvature(plus, minus, step):
            ok = fin[0] & fin[plus] & fin[minus]
            return np.where(ok, (val[plus] - 2.0 * c + val[minus]) / (step * step), 0.0)

        k = 1 if same else 5                     # rows of the Hessian's axis points
        everywhere = bool(fin.all())
        if everywhere:
            # Every stencil point priced (the usual case): the central differences, as
            # the masked forms below give them, without the masks.
            da = (val[1] - val[2]) / (2.0 * h)
            db = (val[3] - val[4]) / (2.0 * h)
            daa = (val[k] - 2.0 * c + val[k + 1]) / (hh * hh)
            dbb = (val[k + 2] - 2.0 * c + val[k + 3]) / (hh * hh)
            dab = (val[m - 4] - val[m - 3] - val[m - 2] + val[m - 1]) / (4.0 * hh * hh)
        else:
            da, ok_a = slope(1, 2, h)
            db, ok_b = slope(3, 4, h)
            daa = curvature(k, k + 1, hh)
            dbb = curvature(k + 2, k + 3, hh)
            cross = fin[m - 4] & fin[m - 3] & fin[m - 2] & fin[m - 1]
            dab = np.where(cross, (val[m - 4] - val[m - 3] - val[m - 2] + val[m - 1])
                           / (4.0 * hh * hh), 0.0)
        g = np.zeros(n + 1)
        diag = np.zeros(n + 1)
        if self.static if static is None else static:
            # μ = 1 (no leg's time depends on when it starts).
            g[1:] += db
            g[:-1] += da
            diag[1:] += dbb
            diag[:-1] += daa
            off = dab
        else:
            dt = (val[m] - val[m + 1]) / (2.0 * ht)
            dt = np.where(np.isfinite(dt), dt, 0.0)
            # Adjoint: mu[k] = dT/dt_k, mu[N] = 1, mu[i-1] = mu[i](1 + dτ_i/dt_{i-1}).
            mu = np.ones(n + 1)
            mu[:-1] = np.cumprod((1.0 + dt)[::-1])[::-1]
            g[1:] += mu[1:] * db      # leg k ends at station k: μ_k ∂τ_k/∂η_k
            g[:-1] += mu[1:] * da     # leg k+1 starts at station k: μ_{k+1} ∂τ_{k+1}/∂η_k
            diag[1:] += mu[1:] * dbb
            diag[:-1] += mu[1:] * daa
            off = mu[1:] * dab
        # A station neither of whose moves is feasible on one of its legs is held.
        blocked = np.zeros(n + 1, dtype=bool)
        if everywhere:
            return g, diag, off, blocked
        blocked[1:] |= ~ok_b
        blocked[:-1] |= ~ok_a
        if blocked.any():
            g = np.where(blocked, 0.0, g)
            diag = np.where(blocked, np.where(diag > 0.0, diag, 1.0), diag)
            off = np.where(blocked[:-1] | blocked[1:], 0.0, off)
        return g, diag, off, blocked


class _LegPrices:
    """
    Σ_j w_j ψ(Q_j, φ, t_j) of fixed legs (K,), asked at the times of successive passes.

    ψ of :func:`ship_routing.solve.track.psi_from`, +inf for a leg with an
    infeasible point.  A leg whose quadrature times are those of the
    previous pass, bit for bit (a leg whose implicit time has settled), has
    the same ψ there: only the other legs are asked of the medium.  The sum
    over the points is one matrix product over every leg, as ever (BLAS
    rounds a row by its place in the matrix: the same matrix, the same sums).
    """

    def __init__(self, prob, ax, ay, dx, dy):
        self.prob = prob
        self.qx = ax[:, None] + prob.u * dx[:, None]
        self.qy = ay[:, None] + prob.u * dy[:, None]
        self.yaw = prob.chord_yaw if prob.case == 1 else np.arctan2(dy, dx)[:, None]
        self.times = self.psi = self.ok = None
        # A forecast's sea prices fixed points without made_good's per-call work.
        points = getattr(prob.sea, 'point_prices', None)
        self.fast = points(self.qx, self.qy, self.yaw) if callable(points) else None

    def _ask(self, rows, times):
        """Return ψ and feasibility of the legs ``rows`` (all: None) at ``times`` of those."""
        if self.fast is not None:
            out = self.fast(rows, times)
            if out is not None:
                self.prob.calls += 1
                return out
        qx, qy, yaw = self.qx, self.qy, self.yaw
        if rows is not None:
            qx, qy = qx[rows], qy[rows]
            yaw = yaw if np.ndim(yaw) == 0 else yaw[rows]
        mg = self.prob.sea.made_good(qx, qy, yaw, times)
        self.prob.calls += 1
        psi, ok = track.psi_from(mg, qx.shape)
        return np.array(psi, dtype=float), np.array(ok, dtype=bool)

    def __call__(self, times):
        """Return the legs' Σ_j w_j ψ at ``times`` (K, points)."""
        changed = None if self.times is None else (times != self.times).any(axis=1)
        if changed is None or changed.all():
            self.psi, self.ok = self._ask(None, times)
        elif changed.any():
            rows = np.flatnonzero(changed)
            self.psi[rows], self.ok[rows] = self._ask(rows, times[rows])
        self.times = times
        w = self.prob.w
        if self.ok.all():                   # the usual case: every point feasible
            return self.psi @ w
        return np.where(self.ok.all(axis=1), np.where(self.ok, self.psi, 0.0) @ w, np.inf)


def _newton_step(g, diag, off, fixed):
    """
    Return the step d = −H⁻¹g on the free stations (0 where ``fixed``) and the shift used.

    H tridiagonal symmetric; shifted ``H + μI`` until LAPACK pbtrf factorises it.
    """
    free = ~fixed
    d = np.zeros_like(g)
    idx = np.flatnonzero(free)
    if idx.size == 0:
        return d, 0.0
    factor, shift = contacts.shifted_factor(diag, off, idx)
    if factor is not None:
        # LAPACK's pbtrs on the factor (what scipy's cho_solve_banded calls, without
        # its argument checks: a tenth of a millisecond a step).
        x, info = dpbtrs(factor, -g[idx][:, None], lower=0)
        if info == 0:
            d[idx] = x[:, 0]
    return d, shift


def _smoothing_sees_the_sea(sea, step_m):
    """
    Return False when a smoothing step of ``step_m`` is too fine to see a gridded sea's kinks.

    A gridded sea varies on the scale of its grid (``sea.resolution_m()``):
    finite differences narrower than ``SMOOTH_MIN_RESOLUTION`` of it see the
    same local slope as the exact ones (1 n mi legs on a 20 n mi grid), so a
    smoothing phase there only repeats the exact phase's work.  An analytic
    sea (no resolution) is always smoothed.
    """
    resolution = legs.resolution(sea)
    return resolution is None or step_m >= SMOOTH_MIN_RESOLUTION * resolution


def _legs_span_cells(sea, leg_m):
    """
    Return True when legs of ``leg_m`` are longer than a gridded sea's cell.

    Then a leg's price crosses several pieces of the fields' splines and a
    few Gauss–Legendre points misjudge it; within one cell they are exact
    enough (the integrand is smooth there).  False for an analytic sea (no
    grid: nothing measured says its legs need more points).
    """
    resolution = legs.resolution(sea)
    return resolution is not None and leg_m > resolution


def _validate_stations(frame, s, eta0):
    """Return s, η0 as float arrays or raise ValueError naming the bad one."""
    s = np.array(s, dtype=float)
    eta0 = np.array(eta0, dtype=float)
    if s.ndim != 1 or s.size < 3 or not np.all(np.isfinite(s)):
        raise ValueError('s must be a 1-D array of >= 3 finite station positions, got %r' % (s,))
    if not np.all(np.diff(s) > 0.0):
        raise ValueError('s must increase strictly, got %r' % (s,))
    if eta0.shape != s.shape or not np.all(np.isfinite(eta0)):
        raise ValueError('eta0 must be finite with the shape of s %r, got %r'
                         % (s.shape, eta0))
    return s, eta0


def optimise(sea, frame, s, eta0, *, case=2, departure_time_s=0.0, quadrature=3, tol_m=1.852,
             max_iter=50, cancel=None, time_dependent=None, fd_rel=FD_REL, hess_rel=HESS_REL,
             max_step_m=None, step_m=None, smooth_rel=None, time_rtol=TIME_STALL_RTOL,
             gain_rtol=None, linear_stop=None, exact=True, first=None):
    """
    Return the :class:`Polished` route minimising the discrete T(η) on stations s.

    ``frame`` a :class:`~ship_routing.solve.corridor.CurvedFrame` (or anything
    with ``point``, ``normal``, ``length_m``, ``start``, ``goal``), ``s``
    (N+1,) station positions along it, ``eta0`` (N+1,) the first estimate's
    offsets (its legs must be navigable; the ends stay where they are).
    ``tol_m``: converged when the full Newton step (with the legs on land held
    by their contacts, or their stations frozen) is shorter than this, or
    when no step along Newton's direction nor the diagonally scaled gradient,
    down to ``tol_m``, lowers
    T (a kink of the sea), or when a step the line search had to cut lowered T
    by less than ``time_rtol``·T (also a kink).  ``time_dependent`` None decides by
    :func:`is_static`.  ``fd_rel`` / ``hess_rel``: the gradient's and the
    Hessian's central-difference steps relative to the mean leg length (a
    larger Hessian step sees a kink of the sea as a curvature; after a full
    step shorter than ``HESS_SWITCH`` Hessian steps the gradient's step is
    used from then on, so that the last steps are quadratic).
    ``max_step_m`` caps a step (default no cap; a trust radius, first
    ``TRUST_LEGS`` mean legs, doubles after full capped steps: a step accepted
    at its first try after the last contact found is full).  ``step_m`` the
    dense sample spacing of the navigability check (default
    :func:`ship_routing.solve.legs.default_step`).  ``cancel()`` returning
    True raises :class:`PolishCancelled`.

    ``smooth_rel`` (e.g. 0.1, as the relaxation's finite differences): first
    run Newton with both steps that large (a kink of the sea seen as a
    curvature), to ``smooth_rel`` times the mean leg / 100, then the exact
    derivatives from there; ``iterations`` counts both.  The smoothing phase
    stops when a step gains less than ``SMOOTH_GAIN_RTOL``·T, and is skipped
    where its step is below ``SMOOTH_MIN_RESOLUTION`` of a gridded sea's
    resolution.  ``gain_rtol`` (default None): stop when any step lowers T by
    less than that fraction; ``linear_stop`` (default None; the smoothing
    phase's ``SMOOTH_LINEAR_RATIO``): stop after ``LINEAR_STEPS`` steps each
    longer than that fraction of the one before.  A step cut by the line
    search with the exact Hessian brings back the wide one (``HESS_BACKOFF``).
    ``exact`` False (with ``smooth_rel``): return after the smoothing phase.
    ``first``: ``(T, τ, ETAs)`` of ``eta0`` on these stations when already
    priced (:meth:`_Problem.evaluate`'s answer; not priced again).
    """
    s, eta = _validate_stations(frame, s, eta0)
    if smooth_rel is not None and _smoothing_sees_the_sea(sea, smooth_rel * frame.length_m
                                                          / (s.size - 1)):
        rough = optimise(sea, frame, s, eta, case=case, departure_time_s=departure_time_s,
                         quadrature=quadrature, tol_m=max(tol_m, 1e-2 * smooth_rel
                                                          * frame.length_m / (s.size - 1)),
                         max_iter=max_iter, cancel=cancel, time_dependent=time_dependent,
                         fd_rel=smooth_rel, hess_rel=smooth_rel, max_step_m=max_step_m,
                         step_m=step_m, time_rtol=time_rtol, gain_rtol=SMOOTH_GAIN_RTOL,
                         linear_stop=SMOOTH_LINEAR_RATIO, first=first)
        if rough.feasible and not exact:
            return rough
        if rough.feasible:
            fine = optimise(sea, frame, s, rough.eta, case=case,
                            departure_time_s=departure_time_s, quadrature=quadrature,
                            tol_m=tol_m, max_iter=max_iter, cancel=cancel,
                            time_dependent=time_dependent, fd_rel=fd_rel, hess_rel=hess_rel,
                            max_step_m=max_step_m, step_m=step_m, time_rtol=time_rtol,
                            gain_rtol=gain_rtol, linear_stop=linear_stop,
                            first=(rough.objective_s, rough.leg_time_s, rough.eta_s))
            return Polished(**{**fine.__dict__,
                               'iterations': rough.iterations + fine.iterations,
                               'steps_m': rough.steps_m + fine.steps_m})
    tol_m = float(tol_m)
    if not (np.isfinite(tol_m) and tol_m > 0.0):
        raise ValueError('tol_m must be a finite number > 0, got %r' % tol_m)
    if isinstance(max_iter, bool) or int(max_iter) != max_iter or max_iter < 0:
        raise ValueError('max_iter must be an integer >= 0, got %r' % (max_iter,))
    static = is_static(sea) if time_dependent is None else not time_dependent
    prob = _Problem(sea, frame, s, case, departure_time_s, quadrature, static, float(fd_rel),
                    step_m, hess_rel)
    n = prob.n
    cap = np.inf if max_step_m is None else float(max_step_m)
    if not cap > 0.0:
        raise ValueError('max_step_m must be a finite number > 0, got %r' % (max_step_m,))
    ends = np.zeros(n + 1, dtype=bool)
    ends[0] = ends[-1] = True
    radius = TRUST_LEGS * frame.length_m / n
    wide_hh = prob.hh
    total, tau, etas = prob.evaluate(eta) if first is None else first
    nav = prob.navigable(eta, etas)
    frozen = ends.copy()
    if not (np.isfinite(total) and nav.all()):
        return _result(prob, eta, tau, etas, nav, False, 0, float('nan'), frozen,
                       'first estimate not navigable: legs %s'
                       % (np.flatnonzero(~(nav & np.isfinite(tau))).tolist(),))
    converged, message, gnorm, it = False, 'iteration limit reached', float('nan'), 0
    steps = []
    # The legs held against land (contacts.Contact), or None: stations frozen instead.
    touching = [] if ACTIVE_SET and prob.dense_check else None
    margin = CONTACT_MARGIN * tol_m
    mean_leg = frame.length_m / n
    for it in range(1, int(max_iter) + 1):
        if cancel is not None and cancel():
            raise PolishCancelled('polish cancelled at iteration %d' % it)
        g, diag, off, blocked = prob.derivatives(eta, tau, etas)
        held = ends | blocked
        gnorm = float(np.max(np.abs(g[~held]))) if (~held).any() else 0.0
        frozen = held.copy()
        if touching is None:
            d, _ = _newton_step(g, diag, off, frozen)
        else:
            touching = [c for c in touching if c.clearance(eta) < CONTACT_FAR * mean_leg]
            d = contacts.held_step(g, diag, off, frozen, touching, eta, margin)[0]
        if float(np.max(np.abs(d))) < tol_m:
            # Newton's step is the error estimate: below the tolerance, take it if it
            # is navigable and not slower (round-off may say either), and stop.
            trial = eta + d
            t_total, t_tau, t_etas = prob.evaluate(trial, tau)
            if t_total <= total and not prob.fails_a_suspect(trial, t_etas) and \
                    prob.navigable(trial, t_etas).all():
                eta, total, tau, etas = trial, t_total, t_tau, t_etas
                steps.append(float(np.max(np.abs(d))))
            converged, message = True, 'converged'
            break
        found = None
        touched = prob.touched
        for direction in ('newton', 'gradient', 'freeze'):
            scale = np.where(diag > 0.0, diag, np.max(np.abs(diag)) + 1e-300)
            if direction == 'gradient':
                # Newton's direction failed (a kink): the diagonally scaled gradient.
                frozen = held.copy()
                if touching is None:
                    d = np.where(frozen, 0.0, -g / scale)
                else:
                    d = contacts.held_step(g, scale, np.zeros(n), frozen, touching, eta,
                                           margin)[0]
            elif direction == 'freeze':
                if touching is None or not (touching or prob.touched > touched):
                    break           # no contact held nor found: the same search again
                # The contacts' steps failed: Newton's, the stations on land frozen instead.
                touching = []
                frozen = held.copy()
                d, _ = _newton_step(g, diag, off, frozen)
            found = _line_search(prob, g, diag, off, d, eta, total, tau, frozen,
                                 min(radius, cap), tol_m, direction != 'gradient',
                                 None if direction == 'freeze' else touching,
                                 scale if direction == 'gradient' else None, margin)
            if found is not None:
                break
        if found is None:
            converged = True
            message = 'converged at a kink: no step down to tol_m lowers the travel time'
            break
        before = total
        eta, total, tau, etas, frozen, alpha, step, full = found[:8]
        if touching is not None:
            touching = found[8] if len(found) > 8 else []
        steps.append(step)
        if full and step < HESS_SWITCH * prob.hh:
            prob.hh = prob.h            # close in: the exact Hessian (quadratic steps)
        elif not full and prob.hh < wide_hh and HESS_BACKOFF:
            prob.hh = wide_hh           # cut with the exact Hessian: a kink; the wide one again
        if not full and before - total < time_rtol * total:
            converged = True
            message = 'converged in time at a kink: a cut step lowered T by < time_rtol'
            break
        if gain_rtol is not None and before - total < gain_rtol * total:
            converged = True
            message = 'converged in time: a step lowered T by < gain_rtol'
            break
        if linear_stop is not None and len(steps) > LINEAR_STEPS and \
                all(steps[-k] > linear_stop * steps[-k - 1] for k in range(1, LINEAR_STEPS + 1)):
            # Steps shrinking only linearly (a kink, or differences too wide for the
            # curvature): the phase has done what it can.
            converged = True
            message = 'stopped: the steps shrink only linearly'
            break
        if step < tol_m and before - total < CRAWL_RTOL * total:
            # Along a kink the steps stay shorter than the tolerance and each gains
            # almost nothing: the route is within tol_m of where it stops.
            converged = True
            message = 'converged: a step shorter than tol_m lowered T by < CRAWL_RTOL'
            break
        # Trust radius: doubled after a full capped step, the step taken after a cut.
        radius = 2.0 * radius if full and alpha < 1.0 else (radius if full else step)
        if alpha == 1.0 and step < tol_m:
            converged, message = True, 'converged'
            break
    nav = prob.navigable(eta, etas)
    out = _result(prob, eta, tau, etas, nav, converged, it, gnorm, frozen, message)
    return Polished(**{**out.__dict__, 'steps_m': tuple(steps)})


def _line_search(prob, g, diag, off, d, eta, total, tau, frozen, cap, tol_m, newton,
                 touching=None, scale=None, margin=0.0):
    """
    Backtrack along d on T itself, keeping every leg navigable (Armijo).

    A trial that makes legs infeasible is first halved (``CUTS_BEFORE_FREEZE``
    times), then the stations at the ends of those legs are frozen (the step
    re-solved without them, Newton's direction only) and the search goes on.
    With ``touching`` (a list of :class:`~ship_routing.solve.contacts.Contact`,
    d solved with them) such legs are held instead: the contact of each
    (:meth:`_Problem.touches`) is added and the step solved again with the
    Hessian (``scale``: the diagonal one of the gradient's direction), for up to
    ``CONTACT_ROUNDS`` rounds; a trial accepted at the first try after the last
    contact found is full.  Return ``(η, T, τ, ETAs, frozen, α, step, full)``
    (α the multiple of d taken, ``full`` True when the first trial was
    accepted), with the contacts held as a ninth item when ``touching`` is
    given, or None when no navigable step of at least ``tol_m / 2`` lowers T.
    """
    if touching is not None:
        return _held_search(prob, g, diag, off, d, eta, total, tau, frozen, cap, tol_m,
                            touching, scale, margin)
    frozen = frozen.copy()
    alpha = 1.0
    cuts = 0                    # halvings since the last freeze
    for trial_no in range(MAX_HALVINGS):
        size = float(np.max(np.abs(d)))
        limit = min(1.0, cap / size) if size > 0.0 else 1.0
        step = alpha * limit * size
        if step < 0.5 * tol_m:
            return None
        trial = eta + alpha * limit * d
        t_total, t_tau, t_etas = prob.evaluate(trial, tau)
        leg_ok = np.isfinite(t_tau)
        armijo = t_total <= total + ARMIJO * alpha * limit * min(float(g @ d), 0.0)
        if leg_ok.all() and not armijo:
            # Priced but not lower: halved as any such trial, without the dense check
            # (the costliest part of a trial near a coast).
            alpha *= 0.5
            continue
        if leg_ok.all():
            if cuts < CUTS_BEFORE_FREEZE and prob.fails_a_suspect(trial, t_etas):
                # Some leg is not sailable (a suspect's few samples say so) and the step
                # is halved whichever legs they are: the whole check is not needed.
                alpha *= 0.5
                cuts += 1
                continue
            leg_ok &= prob.navigable(trial, t_etas)
        if not leg_ok.all():
            bad = np.flatnonzero(~leg_ok)
            grow = frozen.copy()
            grow[bad] = True
            grow[bad + 1] = True
            if cuts < CUTS_BEFORE_FREEZE:
                # A shorter step first: a station pressed against a coast may still move
                # towards it (the last stretch to the wall), which freezing forbids.
                alpha *= 0.5
                cuts += 1
                continue
            cuts = 0
            if (grow & ~frozen).any():
                frozen = grow
                if newton:
                    d, _ = _newton_step(g, diag, off, frozen)
                else:
                    d = np.where(frozen, 0.0, d)
                alpha = 1.0
            else:
                alpha *= 0.5
            continue
        return trial, t_total, t_tau, t_etas, frozen, alpha * limit, step, trial_no == 0
    return None


def _held_search(prob, g, diag, off, d, eta, total, tau, frozen, cap, tol_m, touching, scale,
                 margin):
    """:func:`_line_search` with the legs on land held by contacts (see there)."""
    touching = list(touching)
    alpha = 1.0
    first_try = True
    rounds = 0
    now = None                  # the ETAs of η (priced when a contact is looked for)
    for _ in range(MAX_HALVINGS + CONTACT_ROUNDS):
        size = float(np.max(np.abs(d)))
        limit = min(1.0, cap / size) if size > 0.0 else 1.0
        step = alpha * limit * size
        if step < 0.5 * tol_m:
            return None
        move = alpha * limit * d
        trial = eta + move
        t_total, t_tau, t_etas = prob.evaluate(trial, tau)
        leg_ok = np.isfinite(t_tau)
        armijo = t_total <= total + ARMIJO * alpha * limit * min(float(g @ d), 0.0)
        if leg_ok.all() and not armijo:
            alpha *= 0.5
            first_try = False
            continue
        if leg_ok.all() and prob.suspects.size:
            # The legs the last failed check found unsailable first (a few legs' samples):
            # where one still is, those that are get their contacts.
            leg_ok[prob.suspects] = prob.navigable(trial, t_etas, prob.suspects)
        if leg_ok.all():
            leg_ok &= prob.navigable(trial, t_etas)
        if leg_ok.all():
            full = first_try
            held = _held_stations(frozen, touching, trial, margin)
            return (trial, t_total, t_tau, t_etas, held, alpha * limit, step, full, touching)
        bad = np.flatnonzero(~leg_ok)
        if rounds >= CONTACT_ROUNDS:
            alpha *= 0.5
            first_try = False
            continue
        rounds += 1
        if now is None:
            now = prob.evaluate(eta, tau)[2]
        found, unplaced = prob.touches(eta, now, move, bad, 0.5 * tol_m)
        if unplaced:
            # No point of the leg found on land (a quadrature point's price alone): its
            # stations are frozen, as without contacts.
            frozen = frozen.copy()
            frozen[unplaced] = True
            frozen[np.asarray(unplaced) + 1] = True
        touching = contacts.merged(touching, found, margin)
        if scale is None:
            d = contacts.held_step(g, diag, off, frozen, touching, eta, margin)[0]
        else:
            d = contacts.held_step(g, scale, np.zeros_like(off), frozen, touching, eta,
                                   margin)[0]
        alpha = 1.0
        first_try = True
    return None


def _held_stations(frozen, touching, eta, margin):
    """Return ``frozen`` with the stations of the legs on a contact (clearance ≤ 2 margins)."""
    out = frozen.copy()
    for c in touching:
        if c.clearance(eta) <= 2.0 * margin:
            out[c.leg] = out[c.leg + 1] = True
    return out


def _result(prob, eta, tau, etas, nav, converged, iterations, gnorm, frozen, message):
    """Assemble :class:`Polished` (headings from ``made_good`` at each leg's midpoint)."""
    p = prob.points(eta)
    a, b = p[:-1], p[1:]
    dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    course = np.arctan2(dy, dx)
    leg_ok = nav & np.isfinite(tau)
    t_mid = prob.dep + np.where(leg_ok, etas[:-1] + 0.5 * np.where(leg_ok, tau, 0.0), 0.0)
    mg = prob.sea.made_good(0.5 * (a[:, 0] + b[:, 0]), 0.5 * (a[:, 1] + b[:, 1]), course,
                            t_mid)
    fe = np.asarray(mg.feasible, dtype=bool)
    heading = np.where(fe, np.asarray(mg.heading, dtype=float), course)
    length = np.hypot(dx, dy)
    scale = getattr(mg, 'chart_scale', None)
    if scale is not None:
        length = length / np.asarray(scale, dtype=float)
    ground = np.where(leg_ok, length / np.where(leg_ok, tau, 1.0), 0.0)
    total = float(etas[-1]) if leg_ok.all() else float('inf')
    penalty = float(np.sum(prob.leg_penalty(a, b)))
    return Polished(xy=p, s=prob.s.copy(), eta=np.array(eta, dtype=float), travel_time_s=total,
                    leg_time_s=np.array(tau, dtype=float), eta_s=etas, course=course,
                    heading=heading, ground_speed_ms=ground, leg_feasible=leg_ok,
                    feasible=bool(leg_ok.all()), converged=bool(converged),
                    iterations=int(iterations), gradient_norm=gnorm, frozen=frozen,
                    message=message, penalty_s=penalty)


def travel_time_gradient(sea, frame, s, eta, *, case=2, departure_time_s=0.0, quadrature=3,
                         time_dependent=None, fd_rel=FD_REL):
    """
    Return ``(T, ∂T/∂η)`` (s, s/m, (N+1,) with the ends' entries) by the adjoint pass.

    With penalty zones (``sea.penalty``) T is the objective J = T + P.
    """
    s, eta = _validate_stations(frame, s, eta)
    static = is_static(sea) if time_dependent is None else not time_dependent
    prob = _Problem(sea, frame, s, case, departure_time_s, quadrature, static, float(fd_rel),
                    None)
    total, tau, etas = prob.evaluate(eta)
    g = prob.derivatives(eta, tau, etas)[0]
    return total, g


def travel_time(sea, frame, s, eta, *, case=2, departure_time_s=0.0, quadrature=3,
                time_dependent=None):
    """
    Return ``(T, τ, ETAs)`` of the discrete model on stations (s, η) (seconds).

    With penalty zones (``sea.penalty``) T is the objective J = T + P (τ, ETAs sailed).
    """
    s, eta = _validate_stations(frame, s, eta)
    static = is_static(sea) if time_dependent is None else not time_dependent
    prob = _Problem(sea, frame, s, case, departure_time_s, quadrature, static, FD_REL, None)
    return prob.evaluate(eta)


def _level_counts(n, factors, min_legs=2):
    """Return the leg counts of the levels (coarse to fine), each >= min_legs, ending at n."""
    counts = []
    for f in factors:
        c = max(2, int(round(n / float(f))))
        if min_legs <= c < n and (not counts or c > counts[-1]):
            counts.append(c)
    counts.append(n)
    return counts


def optimise_levels(sea, frame, s, eta0, *, factors=(16, 4, 1), min_legs=MIN_LEVEL_LEGS,
                    smooth_levels='all', final_quadrature=None, final_agree_rtol=None,
                    **kwargs):
    """
    Return :func:`optimise` run coarse to fine (default N/16 → N/4 → N legs).

    A coarse level takes every k-th fine station (and every station of a
    span whose coarse leg is not navigable, so that its first estimate is);
    each finer level starts from the coarser answer interpolated in s
    (blended back towards ``eta0`` until navigable), coarse levels to a
    tolerance of ``COARSE_TOL_REL`` of their mean leg and, with
    ``smooth_rel``, its smoothing phase only (``COARSE_EXACT``).  A coarse level of
    fewer than ``min_legs`` legs is skipped.  ``smooth_levels`` 'all' passes
    ``smooth_rel`` to every level, 'first' to the coarsest only.
    ``final_quadrature`` (e.g. 8): the finest level's answer is polished once
    more with that many Gauss–Legendre points per leg (exact differences)
    where the legs are longer than the sea's cells: the optimiser then
    minimises a price closer to the legs' sailed time instead of exploiting
    the 3-point rule's error (up to 1e-4 of T on 60 n mi legs near a storm's
    eye on a 20 n mi grid, 1e-5 with 8 points).  ``final_agree_rtol`` (e.g.
    ``FINAL_AGREE_RTOL``): that polish is skipped where the finest answer's
    price with ``final_quadrature`` points is within this fraction of its
    3-point T (the answer returned is then the 3-point one).
    ``iterations`` of the result counts every level's.
    """
    s, eta0 = _validate_stations(frame, s, eta0)
    if smooth_levels not in ('all', 'first'):
        raise ValueError("smooth_levels must be 'all' or 'first', got %r" % (smooth_levels,))
    n = s.size - 1
    counts = _level_counts(n, factors, validation.count('min_legs', min_legs, 2))
    static = is_static(sea) if kwargs.get('time_dependent') is None \
        else not kwargs['time_dependent']
    probe = _Problem(sea, frame, s, kwargs.get('case', 2), kwargs.get('departure_time_s', 0.0),
                     kwargs.get('quadrature', 3), static, FD_REL, kwargs.get('step_m'))
    prev, iterations = None, 0
    for count in counts:
        if count == n:
            idx = np.arange(n + 1)
        else:
            idx = np.unique(np.concatenate((np.round(np.linspace(0, n, count + 1)).astype(int),
                                            [0, n])))
            # Coarse legs that cut land: keep every fine station of their span.
            p = probe.points(eta0)
            ok = legs.segments_navigable(sea, p[idx[:-1], 0], p[idx[:-1], 1], p[idx[1:], 0],
                                         p[idx[1:], 1], t=probe.dep, step_m=probe.step_m)
            if not ok.all():
                extra = [np.arange(idx[k], idx[k + 1]) for k in np.flatnonzero(~ok)]
                idx = np.unique(np.concatenate([idx] + extra))
        start = eta0[idx]
        known = None                    # the start's (T, τ, ETAs) when priced here
        if prev is not None:
            guess = np.interp(s[idx], prev.s, prev.eta)
            sub = _Problem(sea, frame, s[idx], probe.case, probe.dep, probe.u.size, static,
                           FD_REL, probe.step_m)
            # The coarser answer is only a proposal: this level starts from it (blended back
            # towards the first estimate until navigable) only where that is no slower than
            # the first estimate itself, so the levels never make a route worse (a coarse
            # level's long legs may cut across a current band the fine legs ride).
            known = sub.evaluate(start)
            first_t = known[0]
            theta = 1.0
            for _ in range(8):
                cand = start + theta * (guess - start)
                priced = sub.evaluate(cand)
                tt, _, et = priced
                if np.isfinite(tt) and sub.navigable(cand, et).all():
                    if not tt > first_t:
                        start, known = cand, priced
                    break
                theta *= 0.5
        level = dict(kwargs)
        if smooth_levels == 'first' and count != counts[0]:
            level.pop('smooth_rel', None)
        if count != n:
            # A coarse level is only a first estimate: to a tolerance of its spacing.
            level['tol_m'] = max(kwargs.get('tol_m', 1.852),
                                 COARSE_TOL_REL * frame.length_m / (idx.size - 1))
            level['exact'] = COARSE_EXACT
        prev = optimise(sea, frame, s[idx], start, first=known, **level)
        iterations += prev.iterations
    if final_quadrature is not None and prev.feasible and \
            final_quadrature != kwargs.get('quadrature', 3) and \
            _legs_span_cells(sea, frame.length_m / n):
        level = dict(kwargs)
        level.pop('smooth_rel', None)
        level['quadrature'] = final_quadrature
        level['linear_stop'] = SMOOTH_LINEAR_RATIO
        known = None
        if final_agree_rtol is not None:
            fine = _Problem(sea, frame, s, probe.case, probe.dep, final_quadrature, static,
                            FD_REL, probe.step_m)
            known = fine.evaluate(prev.eta)
            if abs(known[0] - prev.objective_s) <= float(final_agree_rtol) * prev.objective_s:
                return Polished(**{**prev.__dict__, 'iterations': iterations})
        last = optimise(sea, frame, s, prev.eta, first=known, **level)
        iterations += last.iterations
        if last.feasible:
            prev = last
    return Polished(**{**prev.__dict__, 'iterations': iterations})

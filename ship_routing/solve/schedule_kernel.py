# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The speed schedule's legs compiled: fuel + λ·time of every leg and its least, per leg in numba.

:mod:`ship_routing.solve.speed_schedule` prices leg k at water speed V by
its Gauss–Legendre nodes i (weights w_i, chart length s_k, scale k_i):

    ``time_k = s_k Σ_i w_i / (k_i G_i)``,  ``fuel_k = s_k Σ_i w_i F(P_i(V)) / (k_i G_i)``,
    ``J_k = fuel_k + λ_k·time_k``

with the heading α_i = track + arcsin(−c⊥/V) (clipped), G_i = √(V² − c⊥²) + c∥,
the waves' direction from the bow wave_from − α_i (0 where undefined), the
wind's wind_from − α_i, P_i the brake power of
:func:`~ship_routing.sea.performance_kernel.power_at`'s balance (the same
compiled formula as the speed at a power), F = SFOC(P/MCR)·P on P clipped
to [0, MCR] (the SFOC curve's PCHIP, its pieces evaluated as the calm-water
table's).  A node is not sailable (the leg's time ∞, its fuel ∞) where G ≤
0 or the time is not finite, it has no data, P is above the power limit
(1e-12 relative slack) or, with IMO avoid rules, the speed is inside a
region (:func:`~ship_routing.sea.imo_avoidance.safe_speed`, the circular's
own compiled rule).

:func:`best_speeds` minimises J_k over [lo_k, hi_k] for every leg: a grid
of ``grid`` speeds, then in the two cells either side of the grid's best
Brent's minimisation (golden section with parabolic steps, *Algorithms
for Minimization without Derivatives*, 1973, ch. 5: tolerance
√ε·|V| + tol/3), kept when it is lower than the grid's best; at an end of
the grid a step of ``tol`` inwards that costs no less settles it (the end
is then the cell's minimum).  :func:`crossings` bisects, per leg, where the
largest (or least) node power crosses a limit, to ``tol`` on the allowed
side.  Refusals (a period or wind the balance refuses, a load outside the
SFOC curve, a speed outside the ship's range) return their code and the
leg and node, for the caller to raise the exact path's error.
"""

import math

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.sea import imo_avoidance
from ship_routing.sea import performance_kernel as pk
from ship_routing.units import KN_MS

#: A load outside the SFOC curve (or not finite) was met (beside performance_kernel's codes).
BAD_LOAD = 16
#: Iteration cap of Brent's minimisation (~10 in practice: golden section alone needs 30).
BRENT_MAX_ITER = 100
#: The packed SFOC: [MCR, constant (NaN for a curve), least load, top load, points, x..., c...].
_MCR, _CONSTANT, _MIN_LOAD, _MAX_LOAD, _N = range(5)
_SFOC_HEADER = 5
#: g/kWh × kW to kg/s.
_KG_PER_S = 1.0 / 3.6e6
_GOLD = 0.5 * (3.0 - math.sqrt(5.0))
_SQRT_EPS = math.sqrt(np.finfo(np.float64).eps)


def pack_sfoc(sfoc, mcr_kw):
    """Return the float64 array of a :class:`~ship_routing.sea.fuel.Sfoc` and the MCR."""
    if sfoc.curve is None:
        return np.array([mcr_kw, sfoc.constant, 0.0, np.inf, 0.0])
    x = np.asarray(sfoc._pchip.x, dtype=float)
    c = np.ascontiguousarray(sfoc._pchip.c, dtype=float).reshape(-1)
    return np.concatenate(([mcr_kw, np.nan, sfoc.min_load, sfoc.max_load, x.size], x, c))


@numba.njit(cache=True)
def _fuel_rate(p, sfoc, x, c):
    """
    Return (ok, kg/s): SFOC(P/MCR)·P at P clipped to [0, MCR] (not ok: a load refused).

    ``x``, ``c`` the curve's PCHIP breakpoints and flat coefficients (:func:`_sfoc_curve`).
    """
    mcr = sfoc[_MCR]
    p = min(max(p, 0.0), mcr)
    load = p / mcr
    if not math.isnan(sfoc[_CONSTANT]):
        if not (math.isfinite(load) and load >= 0.0):
            return False, np.nan
        return True, sfoc[_CONSTANT] * p * _KG_PER_S
    tol = 1e-12
    if not (load >= sfoc[_MIN_LOAD] - tol and load <= sfoc[_MAX_LOAD] + tol):
        return False, np.nan
    g = pk._calm_kw(x, c, min(max(load, sfoc[_MIN_LOAD]), sfoc[_MAX_LOAD]))[0]
    return True, g * p * _KG_PER_S


@numba.njit(cache=True)
def _sfoc_curve(sfoc):
    """Return the packed SFOC's PCHIP breakpoints and flat coefficients (empty: a constant)."""
    n = int(sfoc[_N])
    return (sfoc[_SFOC_HEADER:_SFOC_HEADER + n],
            sfoc[_SFOC_HEADER + n:_SFOC_HEADER + n + 4 * max(n - 1, 0)])


@numba.njit(cache=True)
def _leg_sea(k, hs, tp, wind_u, ship, ty, basis, iy, waves, wind, by, b2, hh):
    """
    Check leg k's nodes and write their period's B-splines; return (code, node).

    ``basis`` (q, 4), ``iy``, ``waves``, ``wind`` (q,) per node, as
    :func:`~ship_routing.sea.performance_kernel.point_sea` finds them (its
    refusals; a NaN Hs or direction cannot occur: the legs hold 0 and a
    defined direction there).
    """
    for i in range(hs.shape[1]):
        code, w_i, _, iy_i, _, wind_i, _, _, _ = pk.point_sea(hs[k, i], 0.0, tp[k, i],
                                                              wind_u[k, i], 0.0, ship, ty, by,
                                                              b2, hh)
        if code != pk.OK and code != pk.NAN:
            return code, i
        waves[i] = w_i
        wind[i] = wind_i
        iy[i] = iy_i
        for m in range(pk.DEGREE + 1):
            basis[i, m] = by[m] if w_i else 0.0
    return pk.OK, -1


@numba.njit(cache=True, inline='always')
def _node_power(k, i, v, heading, hs, wave_from, wind_u, wind_from, ship, w, calm_x, calm_c,
                tx, ny, coef, basis, iy, waves, wind, by, bx, b2, hh):
    """
    Return (P kW, the waves' direction from the bow) at node i of leg k, speed v, heading.

    The balance of :func:`~ship_routing.sea.performance_kernel.power_at`
    (``v`` within the ship's range) from :func:`_leg_sea`'s node data (the
    arrays passed one by one: a tuple unpacked per call costs its reference
    counts, ~0.7 µs).
    """
    rel = 0.0 if math.isnan(wave_from[k, i]) else wave_from[k, i] - heading
    aw = 0.0
    if waves[i]:
        aw = pk.wave_factor(hs[k, i], rel)
        for m in range(pk.DEGREE + 1):
            by[m] = basis[i, m]
    cos_b = 1.0
    sin_b = 0.0
    if wind[i]:
        beta = wind_from[k, i] - heading
        cos_b = math.cos(beta)
        sin_b = math.sin(beta)
    p = pk._balance(v, 0.0, aw, wind_u[k, i], cos_b, sin_b, waves[i], wind[i], calm_x, calm_c,
                    tx, coef, ny, iy[i], by, bx, b2, hh, w, ship[pk._ETA], ship[pk._V_LO],
                    ship[pk._V_HI])[0]
    return p, rel


@numba.njit(cache=True)
def _in_range(v, ship):
    """Return (ok, v at the range's end): v within the ship's speeds (1e-12 of the top slack)."""
    slack = 1e-12 * ship[pk._V_HI]
    if not (v >= ship[pk._V_LO] - slack and v <= ship[pk._V_HI] + slack):
        return False, v
    return True, min(max(v, ship[pk._V_LO]), ship[pk._V_HI])


@numba.njit(cache=True)
def _heading(track_k, c_perp, v):
    """Return the heading holding a leg's course (chart yaw) at water speed v (SPEC §3)."""
    return track_k + math.asin(min(max(-c_perp / v, -1.0), 1.0))


@numba.njit(cache=True)
def _leg_price(k, v, lam, s_m, weights, track, hs, wave_from, c_par, c_perp, scale, ok,
               tp_field, wind_u, wind_from, ship, w, calm_x, calm_c, tx, ny, coef, sfoc, sx, sc,
               max_power_kw, prm, basis, iy, waves, wind, by, bx, b2, hh, lo7, hi7):
    """
    Return (code, node, J, time, fuel, mean power) of leg k at water speed v (module notes).

    ``basis``, ``iy``, ``waves``, ``wind`` :func:`_leg_sea`'s for leg k.
    """
    good, vc = _in_range(v, ship)
    if not good:
        return pk.BAD_SPEED, 0, np.nan, np.nan, np.nan, np.nan
    limit = max_power_kw * (1.0 + 1e-12)
    avoid = prm.size > 0
    time = 0.0
    fuel = 0.0
    energy = 0.0
    sailable = True
    for i in range(weights.size):
        cp = c_perp[k, i]
        heading = _heading(track[k], cp, v)
        g2 = v * v - cp * cp
        ground = math.sqrt(g2) + c_par[k, i] if g2 >= 0.0 else np.nan
        p, rel = _node_power(k, i, vc, heading, hs, wave_from, wind_u, wind_from, ship, w,
                             calm_x, calm_c, tx, ny, coef, basis, iy, waves, wind, by, bx, b2,
                             hh)
        good, rate = _fuel_rate(p, sfoc, sx, sc)
        if not good:
            return BAD_LOAD, i, np.nan, np.nan, np.nan, np.nan
        dt = s_m[k] * weights[i] / (scale[k, i] * ground)
        fine = math.isfinite(dt) and ground > 0.0 and ok[k, i] and p <= limit
        if fine and avoid:
            kn = v / KN_MS
            fine = imo_avoidance.safe_speed(kn, hs[k, i], rel, tp_field[k, i], prm, 1.0, lo7,
                                            hi7) >= kn
        if not fine:
            sailable = False
            continue
        time += dt
        fuel += rate * dt
        energy += p * dt
    if not sailable:
        return pk.OK, -1, np.inf + lam * np.inf, np.inf, np.inf, np.nan
    return pk.OK, -1, fuel + lam * time, time, fuel, energy / time


@numba.njit(cache=True)
def _scratch_leg(q):
    """Return one leg's node scratch: (basis (q, 4), iy, waves, wind)."""
    return (np.zeros((q, pk.DEGREE + 1)), np.zeros(q, dtype=np.int64), np.zeros(q, dtype=np.bool_),
            np.zeros(q, dtype=np.bool_))


@numba.njit(cache=True)
def prices(v, lam, legs, ship, sfoc, max_power_kw, prm, j_out, time_out, fuel_out, power_out):
    """
    Write J, time, fuel and mean power of every leg at its speed v (N,), price lam (N,).

    ``legs`` the tuple of :class:`~ship_routing.solve.speed_schedule.Legs`
    (s_m, weights, track, hs, wave_from, c_par, c_perp, scale, ok, the
    power's Tp, the field's Tp, wind speed, wind from); return (code, leg,
    node): ``pk.OK`` or the first refusal.
    """
    s_m, weights, track, hs, wave_from, c_par, c_perp, scale, ok, tp, tp_field, wind_u, \
        wind_from = legs
    w, calm_x, calm_c, tx, ty, ny, coef, _, _ = pk.unpack(ship)
    by, bx, b2, hh = pk.scratch()
    sx, sc = _sfoc_curve(sfoc)
    lo7 = np.empty(7)
    hi7 = np.empty(7)
    basis, iy, waves, wind = _scratch_leg(weights.size)
    for k in range(v.size):
        code, i = _leg_sea(k, hs, tp, wind_u, ship, ty, basis, iy, waves, wind, by, b2, hh)
        if code != pk.OK:
            return code, k, i
        code, i, j, t, f, p = _leg_price(
            k, v[k], lam[k], s_m, weights, track, hs, wave_from, c_par, c_perp, scale, ok,
            tp_field, wind_u, wind_from, ship, w, calm_x, calm_c, tx, ny, coef, sfoc, sx, sc,
            max_power_kw, prm, basis, iy, waves, wind, by, bx, b2, hh, lo7, hi7)
        if code != pk.OK:
            return code, k, i
        j_out[k] = j
        time_out[k] = t
        fuel_out[k] = f
        power_out[k] = p
    return pk.OK, -1, -1


@numba.njit(cache=True)
def node_powers(v, legs, ship, out):
    """Write the brake power (kW) at every node (N, q) at leg speeds v (N,); (code, leg, node)."""
    _, weights, track, hs, wave_from, _, c_perp, _, _, tp, _, wind_u, wind_from = legs
    w, calm_x, calm_c, tx, ty, ny, coef, _, _ = pk.unpack(ship)
    by, bx, b2, hh = pk.scratch()
    basis, iy, waves, wind = _scratch_leg(weights.size)
    for k in range(v.size):
        code, i = _leg_sea(k, hs, tp, wind_u, ship, ty, basis, iy, waves, wind, by, b2, hh)
        if code != pk.OK:
            return code, k, i
        good, vc = _in_range(v[k], ship)
        if not good:
            return pk.BAD_SPEED, k, 0
        for i in range(weights.size):
            out[k, i] = _node_power(k, i, vc, _heading(track[k], c_perp[k, i], v[k]), hs,
                                    wave_from, wind_u, wind_from, ship, w, calm_x, calm_c, tx,
                                    ny, coef, basis, iy, waves, wind, by, bx, b2, hh)[0]
    return pk.OK, -1, -1


@numba.njit(cache=True)
def crossings(idx, lo, hi, limit, top, tol, legs, ship, out):
    """
    Write per leg ``idx`` the speed of [lo, hi] where its node power crosses ``limit``.

    ``top``: the largest node power, above the limit at hi and not at lo:
    the largest speed found with it ≤ the limit; else the least node power,
    below the limit at lo and not at hi: the smallest speed found with it ≥
    the limit.  Bisection to ``tol`` (m/s); a NaN power is on the wrong
    side.  Return (code, leg, node).
    """
    _, weights, track, hs, wave_from, _, c_perp, _, _, tp, _, wind_u, wind_from = legs
    w, calm_x, calm_c, tx, ty, ny, coef, _, _ = pk.unpack(ship)
    by, bx, b2, hh = pk.scratch()
    basis, iy, waves, wind = _scratch_leg(weights.size)
    for n in range(idx.size):
        k = idx[n]
        code, i = _leg_sea(k, hs, tp, wind_u, ship, ty, basis, iy, waves, wind, by, b2, hh)
        if code != pk.OK:
            return code, k, i
        good = lo[k] if top else hi[k]          # the allowed side
        bad = hi[k] if top else lo[k]
        while abs(bad - good) > tol:
            mid = 0.5 * (good + bad)
            if mid == good or mid == bad:
                break
            allowed = True
            for i in range(weights.size):
                p = _node_power(k, i, mid, _heading(track[k], c_perp[k, i], mid), hs, wave_from,
                                wind_u, wind_from, ship, w, calm_x, calm_c, tx, ny, coef, basis,
                                iy, waves, wind, by, bx, b2, hh)[0]
                if not ((p <= limit) if top else (p >= limit)):
                    allowed = False
                    break
            if allowed:
                good = mid
            else:
                bad = mid
        out[k] = good
    return pk.OK, -1, -1


@numba.njit(cache=True)
def best_speeds(lam, lo, hi, ok, grid, tol, legs, ship, sfoc, max_power_kw, prm, out):
    """
    Write per leg the water speed of least J on [lo, hi] (module notes); return (code, leg, node).

    ``lam`` (N,) each leg's price of time; a leg not ``ok`` sails hi; one
    not sailable at any grid speed sails lo.
    """
    s_m, weights, track, hs, wave_from, c_par, c_perp, scale, ok_node, tp, tp_field, wind_u, \
        wind_from = legs
    w_c, calm_x, calm_c, tx, ty, ny, coef, _, _ = pk.unpack(ship)
    by, bx, b2, hh = pk.scratch()
    sx, sc = _sfoc_curve(sfoc)
    lo7 = np.empty(7)
    hi7 = np.empty(7)
    basis, iy, waves, wind = _scratch_leg(weights.size)
    for k in range(lam.size):
        if not ok[k]:
            out[k] = hi[k]
            continue
        code, i = _leg_sea(k, hs, tp, wind_u, ship, ty, basis, iy, waves, wind, by, b2, hh)
        if code != pk.OK:
            return code, k, i
        lam_k = lam[k]
        a0 = lo[k]
        span = hi[k] - lo[k]
        j = 0
        f_grid = np.inf
        for m in range(grid):
            x = a0 + span * (m / (grid - 1.0))
            code, i, f, _, _, _ = _leg_price(
                k, x, lam_k, s_m, weights, track, hs, wave_from,
                c_par, c_perp, scale, ok_node, tp_field, wind_u, wind_from, ship, w_c, calm_x,
                calm_c, tx, ny, coef, sfoc, sx, sc, max_power_kw, prm, basis, iy, waves, wind,
                by, bx, b2, hh, lo7, hi7)
            if code != pk.OK:
                return code, k, i
            f = f if math.isfinite(f) else np.inf
            if f < f_grid:
                j = m
                f_grid = f
        x_grid = a0 + span * (j / (grid - 1.0))
        out[k] = x_grid
        if not math.isfinite(f_grid):
            continue
        if j == 0 or j == grid - 1:
            # A step inwards that costs no less: the end is the cell's minimum.
            inwards = x_grid + tol if j == 0 else x_grid - tol
            code, i, f, _, _, _ = _leg_price(
                k, inwards, lam_k, s_m, weights, track, hs,
                wave_from, c_par, c_perp, scale, ok_node, tp_field, wind_u, wind_from, ship, w_c,
                calm_x, calm_c, tx, ny, coef, sfoc, sx, sc, max_power_kw, prm, basis, iy, waves,
                wind, by, bx, b2, hh, lo7, hi7)
            if code != pk.OK:
                return code, k, i
            if f >= f_grid:
                continue
        a = a0 + span * (max(j - 1, 0) / (grid - 1.0))
        b = a0 + span * (min(j + 1, grid - 1) / (grid - 1.0))
        # Brent's minimisation on [a, b]: x the best point, w the second best, u the last.
        x = a + _GOLD * (b - a)
        code, i, fx, _, _, _ = _leg_price(
            k, x, lam_k, s_m, weights, track, hs, wave_from, c_par, c_perp, scale, ok_node,
            tp_field, wind_u, wind_from, ship, w_c, calm_x, calm_c, tx, ny, coef, sfoc, sx, sc,
            max_power_kw, prm, basis, iy, waves, wind, by, bx, b2, hh, lo7, hi7)
        if code != pk.OK:
            return code, k, i
        fx = fx if math.isfinite(fx) else np.inf
        w = x
        fw = fx
        u = x
        fu = fx
        d = 0.0
        e = 0.0
        for _ in range(BRENT_MAX_ITER):
            mid = 0.5 * (a + b)
            tol1 = _SQRT_EPS * abs(x) + tol / 3.0
            tol2 = 2.0 * tol1
            if abs(x - mid) <= tol2 - 0.5 * (b - a):
                break
            parabolic = False
            if abs(e) > tol1:
                r = (x - w) * (fx - fu)
                qq = (x - u) * (fx - fw)
                pp = (x - u) * qq - (x - w) * r
                qq = 2.0 * (qq - r)
                if qq > 0.0:
                    pp = -pp
                qq = abs(qq)
                e_old = e
                e = d
                if abs(pp) < abs(0.5 * qq * e_old) and pp > qq * (a - x) and pp < qq * (b - x):
                    d = pp / qq
                    parabolic = True
                    if (x + d) - a < tol2 or b - (x + d) < tol2:
                        d = tol1 if mid >= x else -tol1
            if not parabolic:
                e = (a - x) if x >= mid else (b - x)
                d = _GOLD * e
            t = x + (d if abs(d) >= tol1 else (tol1 if d >= 0.0 else -tol1))
            code, i, ft, _, _, _ = _leg_price(
                k, t, lam_k, s_m, weights, track, hs, wave_from, c_par, c_perp, scale, ok_node,
                tp_field, wind_u, wind_from, ship, w_c, calm_x, calm_c, tx, ny, coef, sfoc, sx,
                sc, max_power_kw, prm, basis, iy, waves, wind, by, bx, b2, hh, lo7, hi7)
            if code != pk.OK:
                return code, k, i
            ft = ft if math.isfinite(ft) else np.inf
            if ft <= fx:
                if t >= x:
                    a = x
                else:
                    b = x
                u, fu = w, fw
                w, fw = x, fx
                x, fx = t, ft
            else:
                if t < x:
                    a = t
                else:
                    b = t
                if ft <= fw or w == x:
                    u, fu = w, fw
                    w, fw = t, ft
                elif ft <= fu or u == x or u == w:
                    u, fu = t, ft
        if fx < f_grid:
            out[k] = x
    return pk.OK, -1, -1

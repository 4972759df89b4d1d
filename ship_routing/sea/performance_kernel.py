# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The speed attainable at a brake power, compiled: the balance of SPEC §11 per point in numba.

:meth:`ShipPerformance.speed_through_water
<ship_routing.sea.performance.ShipPerformance.speed_through_water>` solves

    ``f(V) = P_calm(V) + (Hs²·(1 + cos β)/2·r(V, Tp) + R_AA(V, U, β_w))·V/η − P = 0``

by scipy's vectorised Chandrupatla root, several milliseconds a call
whatever its size (Python per iteration).  The same function is evaluated here from
the very same interpolants, per point in one compiled pass:

* ``P_calm``: the calm-water PCHIP's piecewise cubic (its ``PPoly``
  breakpoints and coefficients, Horner) and its slope;
* ``r(V, Tp) = R_AW/Hs²`` in head seas:
  :class:`~ship_routing.sea.added_resistance.Stawave2Table`'s bicubic
  spline (its knots and coefficients, de Boor's recurrence as FITPACK's
  ``fpbspl``; the period's four basis values once per point) and its
  derivative in V (the quadratic B-splines of the same recurrence).
  STAWAVE-2 over Bretschneider's spectrum is exactly ``Hs²·(1 + cos β)/2·
  r(V, Tp)`` (the spectrum's shape is fixed by Tp, its scale is Hs²; the
  direction factor is the module's documented extension), so nothing
  beyond the existing table is tabulated;
* ``R_AA``: Blendermann's ``C_X`` against the apparent wind angle in closed
  form (:mod:`ship_routing.sea.wind_resistance`'s formula, the angle's
  cosine and sine from the apparent wind's components) and its dR/dV.

The end cases are the exact path's, in the same order: a NaN Hs gives NaN;
``f(V_max) ≤ 0`` gives ``V_max`` (throttled back), else NaN (not
attainable) unless ``f(V_min) = 0`` (``V_min``); a root where ``f(V_min) <
0 < f(V_max)``.  That root by Newton's method safeguarded by bisection:
every iterate narrows the bracket ``[a, b]`` by the sign of f, a step that
leaves it (or a slope ≤ 0) bisects, and the steps stop when one is below
``SPEED_TOL_MS`` (the exact path's absolute tolerance; at most
``ROOT_MAX_ITER``).  The first iterate is a table's: for a
:class:`~ship_routing.sea.performance.PowerSetting` (one power) the
kernel's own roots over (√(Hs²·(1 + cos β)/2), ln Tp) in calm air,
bilinear (:meth:`CompiledBalance.guess_table`; within ~1e-5 m/s: two or
three steps); otherwise the chord's root.  Both paths are within
``SPEED_TOL_MS`` of the same root: they agree to ~1e-11 of the speed
(test_performance_kernel; the benchmark prints the largest difference).
"""

import math

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler

#: Iteration cap and absolute tolerance of the root (as the exact path's).
ROOT_MAX_ITER = 60
SPEED_TOL_MS = 1e-10
#: A Newton step below this is the last (its error ~1e-2·δ² m/s: module notes).
NEWTON_LAST_STEP_MS = 1e-6
#: Degree of the added-resistance table's spline in speed and in ln Tp.
DEGREE = 3
#: The packed ship's header: constants, then the lengths of the arrays after it.
_ETA, _V_LO, _V_HI, _LN_LO, _LN_HI, _TP_LO, _TP_HI, _WAVES, _WIND = range(9)
_W = 9                                  # 6 wind constants (see CompiledBalance)
_N_CALM, _N_TX, _N_TY = 15, 16, 17
_CALM_LO, _CALM_HI = 18, 19            # P_calm at the ends of the speed range
_HEADER = 20
#: The guess table's steps: √(Hs²·(1 + cos β)/2) (m) and ln Tp over the wave table's range.
GUESS_HS_STEP_M = 0.25
GUESS_HS_MAX_M = 20.0
GUESS_LN_TP = (0.0, math.log(30.0))
GUESS_LN_STEP = GUESS_LN_TP[1] / 48
#: What :func:`_speeds` found wrong (the index of the point is returned with it).
OK, NEGATIVE_HS, BAD_PERIOD, BAD_WIND, BAD_SPEED, NAN = range(6)


_NO_GUESS = np.zeros((0, 0))
_NO_GUESS.flags.writeable = False


class CompiledBalance:
    """
    One :class:`~ship_routing.sea.performance.ShipPerformance`'s balance packed for the kernel.

    Built once per ship (:meth:`of` caches it on the performance): a single
    read-only float64 array of constants, the calm-water PCHIP's breakpoints
    and coefficients, the wave table's knots and coefficients (module
    notes), so that a call passes few arguments.
    """

    def __init__(self, performance):
        calm = performance.calm._pchip
        calm_x = np.asarray(calm.x, dtype=float)
        calm_c = np.ascontiguousarray(calm.c, dtype=float).reshape(-1)
        header = np.zeros(_HEADER)
        header[_ETA] = 1000.0 * performance.propulsive_efficiency
        header[_V_LO] = performance.min_speed_ms
        header[_V_HI] = performance.max_speed_ms
        header[_N_CALM] = calm_x.size
        header[_CALM_LO] = _calm_kw(calm_x, calm_c, header[_V_LO])[0]
        header[_CALM_HI] = _calm_kw(calm_x, calm_c, header[_V_HI])[0]
        parts = [header, calm_x, calm_c]
        table = performance._waves
        if table is not None:
            if tuple(table._spline.degrees) != (DEGREE, DEGREE):
                raise ValueError(f'the added-resistance table must be bicubic, got degrees '
                                 f'{table._spline.degrees!r}')
            tx, ty, c = (np.asarray(a, dtype=float) for a in table._spline.tck)
            header[_WAVES] = 1.0
            header[_LN_LO], header[_LN_HI] = table._ln_range
            lo, hi = table.PERIODS_S
            header[_TP_LO], header[_TP_HI] = lo * (1 - 1e-12), hi * (1 + 1e-12)
            header[_N_TX], header[_N_TY] = tx.size, ty.size
            # The spline at the two end speeds as splines in ln Tp alone (their coefficients):
            # the bracket's ends from the period's basis only.
            ny = ty.size - DEGREE - 1
            grid = c.reshape(-1, ny)
            ends = []
            for v in (performance.min_speed_ms, performance.max_speed_ms):
                ix = _span(tx, v)
                h, h2, hh = np.empty(DEGREE + 1), np.empty(DEGREE), np.empty(DEGREE + 1)
                _basis(tx, ix, v, h, h2, hh)
                ends.append(h @ grid[ix - DEGREE:ix + 1])
            parts += [tx, ty, c] + ends
        wind = performance.wind
        if wind is not None:
            from ship_routing.sea.wind_resistance import RHO_AIR
            c = wind.coefficients
            header[_WIND] = 1.0
            header[_W:_W + 6] = (c.cd_l_bow, c.cd_l_stern, c.cd_t, c.delta,
                                 wind.frontal_area_m2 / wind.lateral_area_m2,
                                 0.5 * RHO_AIR * wind.frontal_area_m2)
        packed = np.concatenate(parts)
        packed.flags.writeable = False
        self.packed = packed

    @classmethod
    def of(cls, performance):
        """Return the performance's balance, built on first use and kept on it."""
        balance = getattr(performance, '_compiled_balance', None)
        if balance is None:
            balance = cls(performance)
            performance._compiled_balance = balance
        return balance

    def speed(self, power_kw, hs_m, rel_wave_rad, tp_s, wind_speed_ms, rel_wind_rad, out,
              guess=None):
        """
        Write V (m/s) per point into ``out``; return (code, index): ``OK`` or what was refused.

        Every input a C-contiguous float64 array of ``out.size`` elements
        (in the same order) or of one (the same for all): brake power (kW),
        Hs (m; NaN gives NaN, negative refused), the waves' direction from
        the bow, Tp (s; used where Hs > 0, refused outside the table), the
        true wind's speed (m/s; negative or infinite refused, NaN gives
        NaN) and direction from the bow.  The speed of a point is that of
        :meth:`~ship_routing.sea.performance.ShipPerformance.speed_through_water`
        (module notes); after a refusal ``out`` is incomplete.  ``guess`` a
        :meth:`guess_table` of this power, or None.
        """
        return _speeds(power_kw, hs_m, rel_wave_rad, tp_s, wind_speed_ms, rel_wind_rad,
                       self.packed, _NO_GUESS if guess is None else guess, ROOT_MAX_ITER, out)

    def power(self, speed_ms, hs_m, rel_wave_rad, tp_s, wind_speed_ms, rel_wind_rad, out):
        """
        Write P (kW) per point at its speed through water into ``out``; return (code, index).

        Arguments as :meth:`speed`'s with the speed in place of the power
        (:func:`power_at`: ``BAD_SPEED`` refuses a speed outside the ship's
        range; NaN Hs or direction gives NaN).
        """
        return _powers(speed_ms, hs_m, rel_wave_rad, tp_s, wind_speed_ms, rel_wind_rad,
                       self.packed, out)

    def guess_table(self, power_kw):
        """
        Return the first iterates' table at one power: V over (√aw, ln Tp) in calm air.

        ``GUESS_HS_STEP_M`` steps of √(Hs²·(1 + cos β)/2) to ``GUESS_HS_MAX_M``
        and ``GUESS_LN_STEP`` of ln Tp over [0, ln 30]: the kernel's own roots
        (it only starts Newton's steps; any first iterate gives the same root).
        """
        s = np.arange(0.0, GUESS_HS_MAX_M + 0.5 * GUESS_HS_STEP_M, GUESS_HS_STEP_M)
        ln_tp = np.arange(0, 49) * GUESS_LN_STEP
        hs, lt = np.meshgrid(s, ln_tp, indexing='ij')
        out = np.empty(hs.size)
        one = np.zeros(1)
        _speeds(np.full(1, float(power_kw)), hs.reshape(-1), one, np.exp(lt).reshape(-1), one,
                one, self.packed, _NO_GUESS, ROOT_MAX_ITER, out)
        table = out.reshape(hs.shape)
        table.flags.writeable = False
        return table


@numba.njit(cache=True, inline='always')
def _last_at_most(a, x, lo, hi):
    """Return the largest i in lo..hi with a[i] <= x (lo if none), a non-decreasing: bisection."""
    while hi > lo:
        mid = (lo + hi + 1) // 2
        if a[mid] <= x:
            lo = mid
        else:
            hi = mid - 1
    return lo


@numba.njit(cache=True, inline='always')
def _span(t, x):
    """Return l with t[l] <= x < t[l+1] among the spline's inner intervals (x clipped)."""
    lo = DEGREE
    hi = t.size - DEGREE - 2
    if x <= t[lo]:
        return lo
    if x >= t[hi + 1]:
        return hi
    return _last_at_most(t, x, lo, hi)


@numba.njit(cache=True, inline='always')
def _basis(t, span, x, h, h2, hh):
    """
    Write the non-zero cubic B-splines at x into h and the quadratic ones into h2.

    De Boor's recurrence as FITPACK's ``fpbspl`` (hh scratch); the quadratic
    values are its second step, for the spline's derivative.
    """
    h[0] = 1.0
    for j in range(1, DEGREE + 1):
        for i in range(j):
            hh[i] = h[i]
        h[0] = 0.0
        for i in range(1, j + 1):
            li = span + i
            lj = li - j
            f = hh[i - 1] / (t[li] - t[lj])
            h[i - 1] += f * (t[li] - x)
            h[i] = f * (x - t[lj])
        if j == DEGREE - 1:
            for i in range(DEGREE):
                h2[i] = h[i]


@numba.njit(cache=True, inline='always')
def _calm_kw(x, c, v):
    """Return the PCHIP's (P_calm(v), dP_calm/dv): its piece's cubic in v − x_i (c flat)."""
    n = x.size - 1
    i = 0
    if v >= x[n]:
        i = n - 1
    elif v > x[0]:
        i = _last_at_most(x, v, 0, n - 1)
    s = v - x[i]
    return (((c[i] * s + c[n + i]) * s + c[2 * n + i]) * s + c[3 * n + i],
            (3.0 * c[i] * s + 2.0 * c[n + i]) * s + c[2 * n + i])


@numba.njit(cache=True, inline='always')
def _wind_n(v, u, cos_b, sin_b, w):
    """
    Return Blendermann's added resistance ½ρ_a·A_F·(C(γ)·V_r² − C(0)·V²) (N) and its dR/dV.

    ``w`` the packed constants; ``u``, ``cos_b``, ``sin_b`` the true wind.
    """
    ahead = u * cos_b + v
    abeam = abs(u * sin_b)
    vr2 = ahead * ahead + abeam * abeam
    # γ = atan2(abeam, ahead) in [0, π], by its cosine and sine (γ = 0 in still air).
    cos_g = 1.0
    sin_g = 0.0
    if vr2 > 0.0:
        vr = math.sqrt(vr2)
        cos_g = ahead / vr
        sin_g = abeam / vr
    cd_l_af = w[0] if ahead >= 0.0 else w[1]
    a = 0.5 * w[3] * (1.0 - cd_l_af * w[4] / w[2])
    s2 = 2.0 * sin_g * cos_g
    den = 1.0 - a * s2 * s2
    c = cd_l_af * cos_g / den
    # dC/dγ (d sin²2γ/dγ = 2·sin 4γ), and dγ/dV = −abeam / V_r², dV_r²/dV = 2·ahead.
    s4 = 2.0 * s2 * (cos_g * cos_g - sin_g * sin_g)
    dc = cd_l_af * (-sin_g * den - cos_g * (-2.0 * a * s4)) / (den * den)
    return (w[5] * (c * vr2 - w[0] * v * v),
            w[5] * (2.0 * c * ahead - dc * abeam - 2.0 * w[0] * v))


@numba.njit(cache=True, inline='always')
def _balance(v, p, aw, u, cos_b, sin_b, waves, wind, calm_x, calm_c, tx, coef, ny, iy, by,
             bx, b2, hh, w, eta_kw, v_lo, v_hi):
    """Return f(v) = P(v) − P at one point and df/dv (module notes)."""
    added = 0.0
    slope = 0.0
    if waves:
        vc = min(max(v, v_lo), v_hi)
        ix = _span(tx, vc)
        _basis(tx, ix, vc, bx, b2, hh)
        r = 0.0
        dr = 0.0
        prev = 0.0
        for a in range(DEGREE + 1):
            row = (ix - DEGREE + a) * ny + iy - DEGREE
            col = 0.0
            for b in range(DEGREE + 1):
                col += by[b] * coef[row + b]
            r += bx[a] * col
            if a > 0:
                m = a - 1
                dr += DEGREE * (col - prev) / (tx[ix + 1 + m] - tx[ix - 2 + m]) * b2[m]
            prev = col
        added += aw * r
        slope += aw * dr
    if wind:
        rw, drw = _wind_n(v, u, cos_b, sin_b, w)
        added += rw
        slope += drw
    calm, dcalm = _calm_kw(calm_x, calm_c, v)
    return calm + added * v / eta_kw - p, dcalm + (added + v * slope) / eta_kw


@numba.njit(cache=True)
def unpack(ship):
    """
    Return the packed ship's arrays: (w, calm_x, calm_c, tx, ty, ny, coef, end_lo, end_hi).

    The wind's constants, the calm-water PCHIP's breakpoints and flat
    coefficients, the wave table's knots in V and ln Tp, its number of
    coefficients per speed row, its flat coefficients and its rows at the
    two end speeds (:class:`CompiledBalance`).
    """
    w = ship[_W:_W + 6]
    n_calm = int(ship[_N_CALM])
    start = _HEADER
    calm_x = ship[start:start + n_calm]
    start += n_calm
    calm_c = ship[start:start + 4 * (n_calm - 1)]
    start += 4 * (n_calm - 1)
    n_tx = int(ship[_N_TX])
    n_ty = int(ship[_N_TY])
    tx = ship[start:start + n_tx]
    start += n_tx
    ty = ship[start:start + n_ty]
    start += n_ty
    ny = n_ty - DEGREE - 1
    n_coef = max(n_tx - DEGREE - 1, 0) * max(ny, 0)
    coef = ship[start:start + n_coef]
    start += n_coef
    end_lo = ship[start:start + max(ny, 0)]
    end_hi = ship[start + max(ny, 0):start + 2 * max(ny, 0)]
    return w, calm_x, calm_c, tx, ty, ny, coef, end_lo, end_hi


@numba.njit(cache=True)
def scratch():
    """Return the de Boor recurrence's scratch arrays (by, bx, b2, hh) for :func:`power_at`."""
    return (np.empty(DEGREE + 1), np.empty(DEGREE + 1), np.empty(DEGREE), np.empty(DEGREE + 1))


@numba.njit(cache=True)
def wave_factor(hs, rel):
    """Return Hs²·(1 + cos β)/2 (m²): the added resistance's scale of the table's r(V, Tp)."""
    return hs * hs * (0.5 * (1.0 + math.cos(rel)))


@numba.njit(cache=True)
def point_sea(hs, rel, tp, u, beta, ship, ty, by, b2, hh):
    """
    Return (code, waves, aw, iy, ln Tp, wind, U, cos β_w, sin β_w) of one point.

    ``code`` ``OK``, a refusal (``NEGATIVE_HS``, ``BAD_PERIOD``, ``BAD_WIND``)
    or ``NAN`` (a NaN Hs or direction: the point has no speed or power);
    the period's cubic B-splines written into ``by`` when the waves count.
    """
    if hs < 0.0:
        return NEGATIVE_HS, False, 0.0, DEGREE, 0.0, False, 0.0, 1.0, 0.0
    if math.isnan(hs):
        return NAN, False, 0.0, DEGREE, 0.0, False, 0.0, 1.0, 0.0
    waves = ship[_WAVES] != 0.0 and hs > 0.0
    aw = 0.0
    iy = DEGREE
    ln_tp = 0.0
    if waves:
        if not (tp >= ship[_TP_LO] and tp <= ship[_TP_HI]):
            return BAD_PERIOD, False, 0.0, DEGREE, 0.0, False, 0.0, 1.0, 0.0
        aw = wave_factor(hs, rel)
        if math.isnan(aw):
            return NAN, False, 0.0, DEGREE, 0.0, False, 0.0, 1.0, 0.0
        ln_tp = min(max(math.log(tp), ship[_LN_LO]), ship[_LN_HI])
        iy = _span(ty, ln_tp)
        _basis(ty, iy, ln_tp, by, b2, hh)
    cos_b = 1.0
    sin_b = 0.0
    wind = False
    if ship[_WIND] != 0.0:
        if u < 0.0 or math.isinf(u):
            return BAD_WIND, False, 0.0, DEGREE, 0.0, False, 0.0, 1.0, 0.0
        wind = u != 0.0
        if wind:
            cos_b = math.cos(beta)
            sin_b = math.sin(beta)
    else:
        u = 0.0
    return OK, waves, aw, iy, ln_tp, wind, u, cos_b, sin_b


@numba.njit(cache=True)
def power_at(v, hs, rel, tp, u, beta, ship, parts, work):
    """
    Return (code, P kW): the brake power at speed through water v at one point (module notes).

    The balance's own ``P(v)`` (:func:`_balance` at zero power), so the
    speed at a power and the power at a speed are one formula; arguments as
    :meth:`CompiledBalance.speed`'s per point, ``parts`` :func:`unpack` of
    ``ship``, ``work`` :func:`scratch`.  ``code`` ``OK``, ``BAD_SPEED`` (v
    outside the ship's range by more than 1e-12 of its top speed; within
    that, v is taken at the range's end, as
    :meth:`~ship_routing.sea.performance.ShipPerformance.power_kw`), a
    refusal of :func:`point_sea`, or ``NAN`` (P is NaN).
    """
    v_lo = ship[_V_LO]
    v_hi = ship[_V_HI]
    slack = 1e-12 * v_hi
    if not (v >= v_lo - slack and v <= v_hi + slack):
        return BAD_SPEED, np.nan
    v = min(max(v, v_lo), v_hi)
    by, bx, b2, hh = work
    w, calm_x, calm_c, tx, ty, ny, coef, _, _ = parts
    code, waves, aw, iy, _, wind, u, cos_b, sin_b = point_sea(hs, rel, tp, u, beta, ship, ty,
                                                              by, b2, hh)
    if code != OK:
        return code, np.nan
    return OK, _balance(v, 0.0, aw, u, cos_b, sin_b, waves, wind, calm_x, calm_c, tx, coef, ny,
                        iy, by, bx, b2, hh, w, ship[_ETA], v_lo, v_hi)[0]


@numba.njit(cache=True)
def _powers(v_all, hs_all, rel_all, tp_all, u_all, beta_all, ship, out):
    """Write the power of every point at its speed into out; return (code, index)."""
    parts = unpack(ship)
    work = scratch()
    for k in range(out.size):
        code, p = power_at(v_all[k if v_all.size > 1 else 0], hs_all[k if hs_all.size > 1 else 0],
                           rel_all[k if rel_all.size > 1 else 0],
                           tp_all[k if tp_all.size > 1 else 0], u_all[k if u_all.size > 1 else 0],
                           beta_all[k if beta_all.size > 1 else 0], ship, parts, work)
        if code != OK and code != NAN:
            return code, k
        out[k] = p
    return OK, -1


@numba.njit(cache=True)
def _speeds(p_all, hs_all, rel_all, tp_all, u_all, beta_all, ship, guess, max_iter, out):
    """Write the speed of every point at its power into out; return (code, index)."""
    eta_kw = ship[_ETA]
    v_lo = ship[_V_LO]
    v_hi = ship[_V_HI]
    w, calm_x, calm_c, tx, ty, ny, coef, end_lo, end_hi = unpack(ship)
    by = np.empty(DEGREE + 1)
    bx = np.empty(DEGREE + 1)
    b2 = np.empty(DEGREE)
    hh = np.empty(DEGREE + 1)
    eps = np.finfo(np.float64).eps
    # The guess table: V over (√aw, ln Tp) at this power (GUESS_* steps), or none.
    n_s = guess.shape[0]
    n_t = guess.shape[1]
    for k in range(out.size):
        p = p_all[k if p_all.size > 1 else 0]
        code, waves, aw, iy, ln_tp, wind, u, cos_b, sin_b = point_sea(
            hs_all[k if hs_all.size > 1 else 0], rel_all[k if rel_all.size > 1 else 0],
            tp_all[k if tp_all.size > 1 else 0], u_all[k if u_all.size > 1 else 0],
            beta_all[k if beta_all.size > 1 else 0], ship, ty, by, b2, hh)
        if code == NAN:
            out[k] = np.nan
            continue
        if code != OK:
            return code, k
        a = v_lo
        b = v_hi
        # f at the ends: the spline's end rows in ln Tp (the same values, summed the other way).
        add_a = 0.0
        add_b = 0.0
        if waves:
            for m in range(DEGREE + 1):
                add_a += by[m] * end_lo[iy - DEGREE + m]
                add_b += by[m] * end_hi[iy - DEGREE + m]
            add_a *= aw
            add_b *= aw
        if wind:
            add_a += _wind_n(a, u, cos_b, sin_b, w)[0]
            add_b += _wind_n(b, u, cos_b, sin_b, w)[0]
        fa = ship[_CALM_LO] + add_a * a / eta_kw - p
        fb = ship[_CALM_HI] + add_b * b / eta_kw - p
        res = v_hi if fb <= 0.0 else np.nan
        if fa == 0.0:
            res = v_lo
        if not (fa < 0.0 and fb > 0.0):
            out[k] = res
            continue
        # The first iterate: the guess table's bilinear value, else the chord's root.
        x = np.nan
        if n_s > 1:
            fs = min(math.sqrt(aw) / GUESS_HS_STEP_M, n_s - 1.0)
            i = min(int(fs), n_s - 2)
            fs -= i
            ft = min(max((ln_tp - GUESS_LN_TP[0]) / GUESS_LN_STEP, 0.0), n_t - 1.0)
            j = min(int(ft), n_t - 2)
            ft -= j
            x = (1.0 - fs) * ((1.0 - ft) * guess[i, j] + ft * guess[i, j + 1]) + \
                fs * ((1.0 - ft) * guess[i + 1, j] + ft * guess[i + 1, j + 1])
        if not (a < x < b):
            x = a - fa * (b - a) / (fb - fa)
            if not (a < x < b):
                x = 0.5 * (a + b)
        # Newton's steps on f, kept inside the bracket [a, b] (bisection when one leaves it).
        for _ in range(max_iter):
            fx, dfx = _balance(x, p, aw, u, cos_b, sin_b, waves, wind, calm_x, calm_c, tx, coef,
                               ny, iy, by, bx, b2, hh, w, eta_kw, v_lo, v_hi)
            if fx == 0.0:
                break
            if fx < 0.0:
                a = x
            else:
                b = x
            step = fx / dfx if dfx > 0.0 else np.inf
            tol = 4.0 * eps * abs(x) + SPEED_TOL_MS
            if abs(step) < NEWTON_LAST_STEP_MS and a < x - step < b:
                # Quadratic convergence: after a step δ the error is ~|f''/2f'|·δ² (f''/2f'
                # ~1e-2 s/m for these curves), far below SPEED_TOL_MS.
                x -= step
                break
            x -= step
            if not (a < x < b):
                x = 0.5 * (a + b)
                if b - a < tol:
                    break
        out[k] = x
    return OK, -1


@numba.njit(cache=True)
def pchip_value(x, c, v):
    """Return a packed PCHIP's value at v (breakpoints x, coefficients c flat as the calm's)."""
    return _calm_kw(x, c, v)[0]


@numba.njit(cache=True)
def level_basis(ship, speeds):
    """
    Return what :func:`powers_at` needs of fixed speeds: (P_calm (kW), span, B-splines (K, 4)).

    The calm-water PCHIP at each speed, and the wave table's span and cubic
    B-splines in V there (all zero without a wave model), computed once.
    """
    _, calm_x, calm_c, tx, _, _, _, _, _ = unpack(ship)
    n = speeds.size
    calm = np.empty(n)
    span = np.zeros(n, dtype=np.int64)
    basis = np.zeros((n, DEGREE + 1))
    b2 = np.empty(DEGREE)
    hh = np.empty(DEGREE + 1)
    bx = np.empty(DEGREE + 1)
    for k in range(n):
        calm[k] = _calm_kw(calm_x, calm_c, speeds[k])[0]
        if ship[_WAVES] != 0.0:
            vc = min(max(speeds[k], ship[_V_LO]), ship[_V_HI])
            span[k] = _span(tx, vc)
            _basis(tx, span[k], vc, bx, b2, hh)
            basis[k] = bx
    return calm, span, basis


@numba.njit(cache=True)
def powers_at(ship, speeds, calm, span, basis, cos_h, sin_h, hs, wave_from, tp, u, wind_from,
              out):
    """
    Write the brake power (kW) of each speed and heading of one point into ``out``; return a code.

    ``P = P_calm(V) + (Hs²·(1 + cos β)/2·r(V, Tp) + R_AA(V, U, β_w))·V/η``
    (module notes) at ``speeds[k]`` (m/s, in the ship's range; ``calm``,
    ``span``, ``basis`` their :func:`level_basis`) on the heading of cosine
    ``cos_h[k]`` and sine ``sin_h[k]`` (chart yaw; NaN gives NaN where the
    sea acts), in the point's sea: Hs (m, >= 0), the chart yaw the waves
    come from (NaN: judged head seas), Tp (s; used where Hs > 0), the true
    wind's speed (m/s) and the chart yaw it comes from.  The same
    interpolants, sums and Blendermann coefficient as
    :meth:`CompiledBalance.speed`'s balance, the period's basis once for
    all speeds.  ``OK``, or ``BAD_PERIOD`` (a period outside the wave table
    where Hs > 0; ``out`` then incomplete).
    """
    eta_kw = ship[_ETA]
    w = ship[_W:_W + 6]
    _, _, _, _, ty, ny, coef, _, _ = unpack(ship)
    by = np.empty(DEGREE + 1)
    b2 = np.empty(DEGREE)
    hh = np.empty(DEGREE + 1)
    waves = ship[_WAVES] != 0.0 and hs > 0.0
    wind = ship[_WIND] != 0.0 and u != 0.0
    iy = DEGREE
    if waves:
        if not (tp >= ship[_TP_LO] and tp <= ship[_TP_HI]):
            return BAD_PERIOD
        ln_tp = min(max(math.log(tp), ship[_LN_LO]), ship[_LN_HI])
        iy = _span(ty, ln_tp)
        _basis(ty, iy, ln_tp, by, b2, hh)
    head_seas = math.isnan(wave_from)
    cw = math.cos(wave_from) if waves and not head_seas else 1.0
    sw = math.sin(wave_from) if waves and not head_seas else 0.0
    cu = math.cos(wind_from) if wind else 1.0
    su = math.sin(wind_from) if wind else 0.0
    for k in range(speeds.size):
        v = speeds[k]
        added = 0.0
        if waves:
            # cos(from − heading), and the table's spline as _balance sums it.
            cos_rel = 1.0 if head_seas else cw * cos_h[k] + sw * sin_h[k]
            aw = hs * hs * (0.5 * (1.0 + cos_rel))
            r = 0.0
            for a in range(DEGREE + 1):
                row = (span[k] - DEGREE + a) * ny + iy - DEGREE
                col = 0.0
                for b in range(DEGREE + 1):
                    col += by[b] * coef[row + b]
                r += basis[k, a] * col
            added += aw * r
        if wind:
            added += _wind_n(v, u, cu * cos_h[k] + su * sin_h[k],
                             su * cos_h[k] - cu * sin_h[k], w)[0]
        out[k] = calm[k] + added * v / eta_kw
    return OK

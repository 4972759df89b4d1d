# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Mean added resistance in irregular waves by STAWAVE-2 (ITTC 7.5-04-01-01.1, ISO 15016:2015).

STAWAVE-2 (Boom, Huisman & Mennen 2013; ITTC Recommended Procedure
7.5-04-01-01.1 *Preparation, Conduct and Analysis of Speed/Power Trials*,
2017 revision, and ISO 15016:2015 annex) gives the added resistance of a ship
in regular head waves of circular frequency ω from its main dimensions:

* motion-induced, ``R_AWML = 4ρg·ζ_A²·(B²/L)·r̄(ω̄)`` with
  ``r̄ = ω̄^b1·exp(b1/d1·(1 − ω̄^d1))·a1·Fr^1.5·exp(−3.5·Fr)``,
  ``ω̄ = √(L/g)·k_yy^(1/3)·ω / (1.17·Fr^(−0.143))``, ``a1 = 60.3·C_B^1.34``,
  ``b1 = 11.0, d1 = 14.0`` for ω̄ < 1, ``b1 = −8.5, d1 = −566·(L/B)^(−2.66)``
  otherwise;
* wave reflection, ``R_AWRL = ½ρg·ζ_A²·B·α₁`` with
  ``α₁ = π²I₁²(1.5kT) / (π²I₁²(1.5kT) + K₁²(1.5kT))·f₁`` (modified Bessel
  functions, k = ω²/g deep water) and ``f₁ = 0.692·(V/√(Tg))^0.769 + 1.81·C_B^6.95``;

and in a sea of spectrum S(ω) the mean ``R_AW = 2∫ R(ω)/ζ_A² · S(ω) dω``
(ITTC eq. for irregular waves).  The spectrum here is Bretschneider's
two-parameter form, ``S = (5/16)·Hs²·ω_p⁴/ω⁵·exp(−1.25·(ω_p/ω)⁴)`` with
ω_p = 2π/Tp (the forecast's peak period), integrated by Gauss–Legendre on
``ln ω`` over ``[0.5, 12]·ω_p`` (the spectrum outside holds under 1e-4 of
its energy).  R_AW ∝ Hs² exactly.

Validity (ITTC): the ship within ``L > 75 m``, ``4 < L/B < 9``,
``2.2 < B/T < 9``, ``0.5 < C_B < 0.9``, and ``0.1 < Fr < 0.3``: particulars
outside (their bounds included) are refused at construction, a Froude
number outside [0.1, 0.3] at evaluation.  STAWAVE-2 is for head waves
within ±45° of the bow.  The bounds ``0.15 ≤ k_yy ≤ 0.4`` are this module's
plausibility check, not the ITTC's (which takes 0.25 when it is unknown).

**Extension to other encounter angles** (documented choice, not part of
the ITTC method): the head-sea value is scaled by ``(1 + cos β)/2`` (β the
direction the waves come from relative to the bow: 1 in head seas, ½ in
beam seas, 0 in following seas).  It is smooth and even in β and follows Kwon's (2008)
direction reduction coefficients C_β, published for the same use: at
Beaufort 6 Kwon gives bow (30–60°) 0.79, beam (60–150°) 0.45, following
(150–180°) 0.14, where ``(1 + cos β)/2`` gives 0.93–0.75, 0.75–0.07 and
0.07–0.

Sources checked (the procedure's own text was not at hand): the
equations above as two independent public implementations reproduce them,
one from ITTC 7.5-04-01-01.2 (2014) annex D.2, the other from ITTC
7.5-04-01-01.1 (2021) annex G.2, eqs. G-3 to G-11, and a third, an ISO
15016:2015 trial-analysis tool (sta.js), for a1, b1, d1, ω̄ and f₁: every
constant here agrees with all three.  Their validity ranges differ at the
upper ends (the 2014 reproduction gives ``L ≤ 350 m`` and ``B/T ≤ 5.5``, the
2021 one ``50 ≤ L ≤ 400 m`` and ``B/T ≤ 9``); this module keeps ``L > 75 m``
(2014), ``B/T < 9`` (2021), ``4 < L/B < 9`` and ``0.1 < Fr < 0.3`` (both) and
``0.5 < C_B < 0.9`` (2014).  No published worked example of the method was
found: the tests check its closed forms and values worked by hand from the
formulas.

Neglected: swell as a second system (one spectrum per point), short-crested
spreading, shallow water, the loss of propulsive efficiency in waves, and
speed loss taken voluntarily (slamming, green water: see SPEC §12).
"""

import math

import numpy as np
from scipy import special

from ship_routing.validation import positive

#: Gravity (m/s²) and sea-water density (kg/m³) as ISO 15016 takes them.
G = 9.80665
RHO_SEA = 1025.0
#: Gauss–Legendre nodes of the spectral integral and its span in ω / ω_p.
NODES = 96
SPAN = (0.5, 12.0)
#: Validity of STAWAVE-2 (ITTC 7.5-04-01-01.1).
MIN_LENGTH_M = 75.0
L_OVER_B = (4.0, 9.0)
B_OVER_T = (2.2, 9.0)
BLOCK = (0.5, 0.9)
FROUDE = (0.1, 0.3)

_U, _W = np.polynomial.legendre.leggauss(NODES)
_LN_LO, _LN_HI = math.log(SPAN[0]), math.log(SPAN[1])
#: Nodes x = ω/ω_p and weights of ∫ g(x) dx = ∫ g(x)·x d(ln x).
_X = np.exp(_LN_LO + 0.5 * (_U + 1.0) * (_LN_HI - _LN_LO))
_DX = 0.5 * (_LN_HI - _LN_LO) * _W * _X


def direction_factor(rel_rad):
    """Return the extension to oblique seas, ``(1 + cos β)/2`` (module notes)."""
    return 0.5 * (1.0 + np.cos(np.asarray(rel_rad, dtype=float)))


def bretschneider(omega, hs_m, tp_s):
    """Return Bretschneider's spectral density S(ω) (m²·s) for Hs (m) and peak period Tp (s)."""
    omega = np.asarray(omega, dtype=float)
    wp = 2.0 * np.pi / np.asarray(tp_s, dtype=float)
    r = wp / omega
    return 5.0 / 16.0 * np.asarray(hs_m, dtype=float) ** 2 * r ** 4 / omega \
        * np.exp(-1.25 * r ** 4)


def _in(name, value, bounds, strict=True):
    lo, hi = bounds
    if not (lo < value < hi):
        raise ValueError(f'{name} must be in ({lo}, {hi}) for STAWAVE-2 (ITTC '
                         f'7.5-04-01-01.1), got {value!r}')


class Stawave2:
    """
    STAWAVE-2 added resistance of a ship from its main dimensions (module notes).

    ``length_m`` L_pp, ``beam_m`` B, ``draught_m`` T (mean), ``block_coefficient``
    C_B, ``kyy`` the radius of gyration in pitch as a fraction of L_pp (ITTC:
    0.25 when unknown).  Particulars outside the method's validity are
    refused, naming the value.
    """

    def __init__(self, length_m, beam_m, draught_m, block_coefficient, kyy=0.25):
        self.length_m = positive('length_m', length_m)
        self.beam_m = positive('beam_m', beam_m)
        self.draught_m = positive('draught_m', draught_m)
        self.block_coefficient = positive('block_coefficient', block_coefficient)
        self.kyy = positive('kyy', kyy)
        if not self.length_m > MIN_LENGTH_M:
            raise ValueError(f'length_m must be > {MIN_LENGTH_M} for STAWAVE-2 (ITTC '
                             f'7.5-04-01-01.1), got {length_m!r}')
        _in('length_m / beam_m', self.length_m / self.beam_m, L_OVER_B)
        _in('beam_m / draught_m', self.beam_m / self.draught_m, B_OVER_T)
        _in('block_coefficient', self.block_coefficient, BLOCK)
        if not 0.15 <= self.kyy <= 0.4:
            raise ValueError(f'kyy (pitch radius of gyration / L_pp) must be in [0.15, 0.4], '
                             f'got {kyy!r}')
        self._a1 = 60.3 * self.block_coefficient ** 1.34
        self._d1_short = -566.0 * (self.length_m / self.beam_m) ** -2.66
        self._omega_scale = math.sqrt(self.length_m / G) * self.kyy ** (1.0 / 3.0) / 1.17
        self._f1_block = 1.81 * self.block_coefficient ** 6.95

    def __repr__(self):
        return (f'Stawave2(length_m={self.length_m!r}, beam_m={self.beam_m!r}, '
                f'draught_m={self.draught_m!r}, block_coefficient={self.block_coefficient!r}, '
                f'kyy={self.kyy!r})')

    def froude(self, speed_ms):
        """Return Fr = V / √(g·L_pp)."""
        return np.asarray(speed_ms, dtype=float) / math.sqrt(G * self.length_m)

    def _froude_checked(self, speed_ms):
        fr = self.froude(speed_ms)
        tol = 1e-12
        bad = ~((fr >= FROUDE[0] - tol) & (fr <= FROUDE[1] + tol))
        if bad.any():
            b = float(fr[bad].flat[0])
            speed = b * math.sqrt(G * self.length_m)
            raise ValueError(f'Froude number {b!r} (speed_ms = {speed!r}) is outside '
                             f'STAWAVE-2 validity [{FROUDE[0]}, {FROUDE[1]}]')
        return fr

    def motion_coefficient(self, omega, speed_ms):
        """Return r̄(ω̄), the motion-induced part R_AWML / (4ρgζ_A²B²/L) in regular head waves."""
        fr = self._froude_checked(speed_ms)
        return self._motion(np.asarray(omega, dtype=float), fr)

    def _motion(self, omega, fr):
        wbar = self._omega_scale * fr ** 0.143 * omega
        long_ = wbar < 1.0
        b1 = np.where(long_, 11.0, -8.5)
        d1 = np.where(long_, 14.0, self._d1_short)
        with np.errstate(over='ignore', under='ignore', divide='ignore', invalid='ignore'):
            shape = np.where(wbar > 0.0,
                             wbar ** b1 * np.exp(b1 / d1 * (1.0 - wbar ** d1)), 0.0)
        return shape * self._a1 * fr ** 1.5 * np.exp(-3.5 * fr)

    def reflection_fraction(self, omega):
        """Return π²I₁²(1.5kT) / (π²I₁²(1.5kT) + K₁²(1.5kT)), k = ω²/g (deep water)."""
        x = 1.5 * np.asarray(omega, dtype=float) ** 2 / G * self.draught_m
        with np.errstate(over='ignore', divide='ignore', invalid='ignore'):
            # K₁/I₁ = (k1e/i1e)·e^(−2x), scaled so that neither overflows.
            ratio = special.k1e(x) / (np.pi * special.i1e(x)) * np.exp(-2.0 * x)
            return np.where(x > 0.0, 1.0 / (1.0 + ratio * ratio), 0.0)

    def f1(self, speed_ms):
        """Return f₁ = 0.692·(V/√(Tg))^0.769 + 1.81·C_B^6.95."""
        v = np.asarray(speed_ms, dtype=float)
        return 0.692 * (v / math.sqrt(self.draught_m * G)) ** 0.769 + self._f1_block

    def regular_head(self, omega, speed_ms):
        """Return R_AW / ζ_A² (N/m²) in regular head waves of circular frequency ω (rad/s)."""
        fr = self._froude_checked(speed_ms)
        omega = np.asarray(omega, dtype=float)
        motion = 4.0 * RHO_SEA * G * self.beam_m ** 2 / self.length_m * self._motion(omega, fr)
        reflection = 0.5 * RHO_SEA * G * self.beam_m * self.reflection_fraction(omega) \
            * self.f1(speed_ms)
        return motion + reflection

    def unit_resistance(self, speed_ms, tp_s):
        """
        Return R_AW / Hs² (N/m²) in head seas of peak period ``tp_s`` (broadcasting).

        ``2∫ R(ω)/ζ_A² · S(ω)/Hs² dω`` by the module's quadrature; ``tp_s``
        must be finite and > 0; a Froude number outside [0.1, 0.3] is refused.
        """
        v, tp = np.broadcast_arrays(np.asarray(speed_ms, dtype=float),
                                    np.asarray(tp_s, dtype=float))
        bad = ~(np.isfinite(tp) & (tp > 0.0))
        if bad.any():
            raise ValueError(f'tp_s must be finite and > 0, got {float(tp[bad].flat[0])!r}')
        fr = self._froude_checked(v)
        wp = 2.0 * np.pi / tp
        omega = wp[..., None] * _X
        weights = 2.0 * bretschneider(omega, 1.0, tp[..., None]) * wp[..., None] * _DX
        motion = 4.0 * RHO_SEA * G * self.beam_m ** 2 / self.length_m * np.sum(
            self._motion(omega, fr[..., None]) * weights, axis=-1)
        reflection = 0.5 * RHO_SEA * G * self.beam_m * np.sum(
            self.reflection_fraction(omega) * weights, axis=-1) * self.f1(v)
        return motion + reflection

    def resistance_n(self, speed_ms, hs_m, rel_rad, tp_s):
        """
        Return the mean added resistance R_AW (N) in a sea of Hs, direction and Tp.

        ``Hs²·(1 + cos β)/2·unit_resistance(V, Tp)``: ``rel_rad`` β the
        direction the waves come from relative to the bow (0 head seas),
        ``tp_s`` the peak period; broadcasting.  Hs = 0 gives 0 (any
        period); a NaN Hs gives NaN; a negative one is refused.
        """
        return _scaled(self.unit_resistance, speed_ms, hs_m, rel_rad, tp_s)


def _scaled(unit, speed_ms, hs_m, rel_rad, tp_s):
    """Return ``Hs²·(1 + cos β)/2·unit(V, Tp)``, Tp ignored (and 1 s used) where Hs is 0 or NaN."""
    v, hs, rel, tp = np.broadcast_arrays(
        *(np.asarray(a, dtype=float) for a in (speed_ms, hs_m, rel_rad, tp_s)))
    if (hs < 0.0).any():
        raise ValueError(f'hs_m must be >= 0, got {float(hs[hs < 0.0].flat[0])!r}')
    waves = hs > 0.0
    if not waves.any():
        return np.where(np.isnan(hs), np.nan, np.zeros(hs.shape))
    out = hs * hs * direction_factor(rel) * unit(v, np.where(waves, tp, 1.0))
    return np.where(waves | np.isnan(hs), out, 0.0)


class Stawave2Table:
    """
    :class:`Stawave2`'s ``unit_resistance`` tabulated on a speed range, for fast balances.

    A bicubic spline (``scipy.interpolate.RectBivariateSpline``) through the
    exact values on ``SPEED_NODES`` speeds evenly over ``[min_speed_ms,
    max_speed_ms]`` and ``PERIOD_NODES`` periods evenly in ``ln Tp`` over
    ``PERIODS_S``; it departs from the quadrature by under 1e-3 of the
    value (2e-4 measured: the quadrature's own error at long periods, where
    the spectrum's tail meets the kink of r̄ at ω̄ = 1; test_added_resistance).
    Same ``resistance_n`` as the model; a speed or period outside the table
    is refused.
    """

    SPEED_NODES = 33
    PERIOD_NODES = 193
    PERIODS_S = (1.0, 30.0)

    def __init__(self, model, min_speed_ms, max_speed_ms):
        from scipy.interpolate import RectBivariateSpline
        self.model = model
        self.min_speed_ms = float(min_speed_ms)
        self.max_speed_ms = float(max_speed_ms)
        model._froude_checked(np.array([self.min_speed_ms, self.max_speed_ms]))
        v = np.linspace(self.min_speed_ms, self.max_speed_ms, self.SPEED_NODES)
        ln_tp = np.linspace(math.log(self.PERIODS_S[0]), math.log(self.PERIODS_S[1]),
                            self.PERIOD_NODES)
        values = model.unit_resistance(v[:, None], np.exp(ln_tp)[None, :])
        self._spline = RectBivariateSpline(v, ln_tp, values, kx=3, ky=3, s=0)
        self._ln_range = (ln_tp[0], ln_tp[-1])

    def __repr__(self):
        return (f'Stawave2Table({self.model!r}, min_speed_ms={self.min_speed_ms!r}, '
                f'max_speed_ms={self.max_speed_ms!r})')

    def froude(self, speed_ms):
        """Return the model's Froude number."""
        return self.model.froude(speed_ms)

    def check_period(self, tp_s):
        """Refuse a peak period outside the table's ``PERIODS_S`` (or NaN), naming it."""
        tp = np.asarray(tp_s, dtype=float)
        lo, hi = self.PERIODS_S
        bad = ~((tp >= lo * (1 - 1e-12)) & (tp <= hi * (1 + 1e-12)))
        if bad.any():
            raise ValueError(f'tp_s = {float(tp[bad].flat[0])!r} is outside the added-resistance '
                             f'table [{lo}, {hi}] s')

    def unit_resistance(self, speed_ms, tp_s):
        """Return the tabulated R_AW / Hs² (N/m²) in head seas (broadcasting)."""
        v, tp = np.broadcast_arrays(np.asarray(speed_ms, dtype=float),
                                    np.asarray(tp_s, dtype=float))
        tol = 1e-9
        bad = ~((v >= self.min_speed_ms - tol) & (v <= self.max_speed_ms + tol))
        if bad.any():
            raise ValueError(f'speed_ms = {float(v[bad].flat[0])!r} is outside the added-'
                             f'resistance table [{self.min_speed_ms!r}, {self.max_speed_ms!r}]')
        self.check_period(tp)
        ln_tp = np.clip(np.log(tp), *self._ln_range)
        return self._spline.ev(np.clip(v, self.min_speed_ms, self.max_speed_ms), ln_tp)

    def resistance_n(self, speed_ms, hs_m, rel_rad, tp_s):
        """Return R_AW (N) as :meth:`Stawave2.resistance_n`, from the table."""
        return _scaled(self.unit_resistance, speed_ms, hs_m, rel_rad, tp_s)

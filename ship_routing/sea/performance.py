# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A ship's speed, power and fuel in a seaway by resistance balance (SPEC §11).

In calm water the brake power at speed through water V is the table's
P_calm(V) (:mod:`ship_routing.sea.calm_water`).  With a propulsive
efficiency η = P_E / P_B = R·V / P_B taken the same in a seaway as in calm
water, the balance R_calm(V) + R_waves + R_wind = T(P, V) = η·P / V becomes

    ``P = P_calm(V) + (R_AW(V) + R_AA(V))·V / η``,

R_AW the mean added resistance in waves (:mod:`ship_routing.sea.added_resistance`)
and R_AA the wind's (:mod:`ship_routing.sea.wind_resistance`).  That gives the
power needed for a speed in closed form (:meth:`ShipPerformance.power_kw`)
and the speed attainable at a power by a bracketed root on the ship's speed
range (:meth:`ShipPerformance.speed_through_water`: Chandrupatla's method,
``scipy.optimize.elementwise.find_root``, vectorised, at most
``ROOT_MAX_ITER`` iterations); :meth:`ShipPerformance.attainable_speed` is
the same root compiled (:mod:`ship_routing.sea.performance_kernel`: the
same interpolants, Newton's method safeguarded by bisection per point in
numba; within 1e-10 m/s of the exact root, the same NaN, throttled and
refused cases), which the planners use through :class:`PowerSetting`.
Fuel rate = SFOC(P / MCR)·P and CO₂ = C_F·fuel (:mod:`ship_routing.sea.fuel`).

SI inside (m/s, N, s, kg) with power in kW; knots only at the file's edge
(:mod:`ship_routing.files.ship_file`).  Directions are relative to the bow,
0 when waves or wind come from ahead, as the speed models take them.

Neglected: the change of propulsive efficiency in waves and wind (η is the
calm-water value), drift and rudder resistance, fouling, shallow water.

:class:`PowerSetting` shows such a model at a fixed power through the speed
models' interface (``speed(hs_m, rel[, tp_s[, wind_speed_ms, rel_wind_rad]])``,
``calm_speed_ms``) so that the planner minimises time at that power setting.
"""

import numpy as np
from scipy.optimize import elementwise

from ship_routing.sea.added_resistance import direction_factor, FROUDE, Stawave2Table
from ship_routing.sea.calm_water import CalmWaterPower
from ship_routing.sea.fuel import co2_factor, Sfoc
from ship_routing.sea.performance_kernel import CompiledBalance
from ship_routing.sea.wind_resistance import checked_wind_speed
from ship_routing.units import ms_to_kn
from ship_routing.validation import finite, positive

#: Iteration cap of the speed root (Chandrupatla converges in ~10; bounded work).
ROOT_MAX_ITER = 60
#: Absolute tolerance of the attainable speed (m/s).
SPEED_TOL_MS = 1e-10


class ShipPerformance:
    """
    Speed–power–fuel model of one ship (module notes).

    ``calm`` a :class:`CalmWaterPower` (or its ``[[speed_kn, kW], ...]``
    table), ``mcr_kw`` the engine's maximum continuous rating, ``sfoc`` a
    :class:`Sfoc` (or its number / curve), ``fuel`` 'HFO' | 'LFO' | 'MDO' |
    'MGO' | 'LNG', ``propulsive_efficiency`` η in (0, 1), ``min_speed_ms`` and
    ``max_speed_ms`` the speeds through water the ship sails between (default
    the table's range; within it), ``waves`` a :class:`Stawave2` (tabulated
    over the speed range by :class:`Stawave2Table`; the Froude numbers of the
    speed range must be within its validity) or None (waves ignored),
    ``wind`` a wind model with ``resistance_n`` (:class:`BlendermannWind`) or
    None (wind ignored).
    """

    def __init__(self, calm, mcr_kw, sfoc, fuel, propulsive_efficiency, min_speed_ms=None,
                 max_speed_ms=None, waves=None, wind=None, name='ship'):
        self.calm = calm if isinstance(calm, CalmWaterPower) else CalmWaterPower(calm)
        self.mcr_kw = positive('mcr_kw', mcr_kw)
        self.sfoc = sfoc if isinstance(sfoc, Sfoc) else Sfoc(sfoc)
        self.fuel = fuel
        self.co2_per_fuel = co2_factor(fuel)
        eta = finite('propulsive_efficiency', propulsive_efficiency)
        if not 0.0 < eta < 1.0:
            raise ValueError(f'propulsive_efficiency must be in (0, 1), '
                             f'got {propulsive_efficiency!r}')
        self.propulsive_efficiency = eta
        lo = self.calm.min_speed_ms if min_speed_ms is None else \
            positive('min_speed_ms', min_speed_ms)
        hi = self.calm.max_speed_ms if max_speed_ms is None else \
            positive('max_speed_ms', max_speed_ms)
        tol = 1e-9
        if lo < self.calm.min_speed_ms - tol:
            raise ValueError(f'min_speed_kn = {ms_to_kn(lo)!r} is below the calm-water table '
                             f'(from {self.calm.table_kn_kw[0, 0]!r} kn)')
        if hi > self.calm.max_speed_ms + tol:
            raise ValueError(f'max_speed_kn = {ms_to_kn(hi)!r} is above the calm-water table '
                             f'(to {self.calm.table_kn_kw[-1, 0]!r} kn)')
        if not lo < hi:
            raise ValueError(f'min_speed_kn must be < max_speed_kn, got {ms_to_kn(lo)!r} and '
                             f'{ms_to_kn(hi)!r}')
        self.min_speed_ms = max(lo, self.calm.min_speed_ms)
        self.max_speed_ms = min(hi, self.calm.max_speed_ms)
        self.waves = waves
        self.wind = wind
        self.name = name
        self._waves = None
        if waves is not None:
            for key, v in (('min_speed_kn', self.min_speed_ms),
                           ('max_speed_kn', self.max_speed_ms)):
                fr = float(waves.froude(v))
                if not FROUDE[0] - 1e-12 <= fr <= FROUDE[1] + 1e-12:
                    raise ValueError(
                        f'{key} = {ms_to_kn(v):.6g} gives Froude number {fr:.4f}, outside the '
                        f'validity of the added-resistance method [{FROUDE[0]}, {FROUDE[1]}]')
            self._waves = Stawave2Table(waves, self.min_speed_ms, self.max_speed_ms)

    def __repr__(self):
        return (f'ShipPerformance(name={self.name!r}, mcr_kw={self.mcr_kw!r}, '
                f'fuel={self.fuel!r}, waves={self.waves!r}, wind={self.wind!r})')

    # ------------------------------------------------------------------
    # inputs

    def _speed(self, speed_ms):
        v = np.asarray(speed_ms, dtype=float)
        tol = 1e-12 * self.max_speed_ms
        bad = ~((v >= self.min_speed_ms - tol) & (v <= self.max_speed_ms + tol)) & ~np.isnan(v)
        if bad.any():
            b = float(v[bad].flat[0])
            raise ValueError(f'speed_ms = {b!r} ({ms_to_kn(b):.6g} kn) is outside the '
                             f'speed range of the ship [{ms_to_kn(self.min_speed_ms):.6g}, '
                             f'{ms_to_kn(self.max_speed_ms):.6g}] kn')
        return np.clip(v, self.min_speed_ms, self.max_speed_ms)

    def _power(self, power_kw):
        p = np.asarray(power_kw, dtype=float)
        bad = ~((p >= 0.0) & (p <= self.mcr_kw * (1.0 + 1e-12)))
        if bad.any():
            raise ValueError(f'power_kw must be in [0, mcr_kw = {self.mcr_kw!r}], got '
                             f'{float(p[bad].flat[0])!r}')
        return p

    def _sea(self, hs_m, rel_wave_rad, tp_s, wind_speed_ms, rel_wind_rad):
        """Return the waves' (Hs²·(1 + cos β)/2, Tp) (or None) and the wind's (U, β) (or None)."""
        waves = None
        hs = np.asarray(hs_m, dtype=float)
        if (hs < 0.0).any():
            raise ValueError(f'hs_m must be >= 0, got {float(hs[hs < 0.0].flat[0])!r}')
        if self.waves is not None and np.any(hs > 0.0):
            some = hs > 0.0
            tp = np.asarray(tp_s, dtype=float)
            waves = (np.where(some, hs * hs * direction_factor(rel_wave_rad), 0.0),
                     np.where(some, tp, self._waves.PERIODS_S[0]))
        wind = None
        if self.wind is not None and np.any(np.asarray(wind_speed_ms, dtype=float) != 0.0):
            wind = (np.asarray(wind_speed_ms, dtype=float), np.asarray(rel_wind_rad, dtype=float))
        return waves, wind

    def _added_resistance_n(self, v, waves, wind):
        total = np.zeros(v.shape)
        if waves is not None:
            total = total + waves[0] * self._waves.unit_resistance(v, waves[1])
        if wind is not None:
            total = total + self.wind.resistance_n(v, *wind)
        return total

    # ------------------------------------------------------------------
    # the balance

    def added_resistance_n(self, speed_ms, hs_m=0.0, rel_wave_rad=0.0, tp_s=np.nan,
                           wind_speed_ms=0.0, rel_wind_rad=0.0):
        """Return R_AW + R_AA (N) at ``speed_ms`` in the given sea (broadcasting)."""
        v, hs, rel, tp, u, beta = np.broadcast_arrays(
            *(np.asarray(a, dtype=float) for a in (speed_ms, hs_m, rel_wave_rad, tp_s,
                                                   wind_speed_ms, rel_wind_rad)))
        v = self._speed(v)
        return self._added_resistance_n(v, *self._sea(hs, rel, tp, u, beta))

    def power_kw(self, speed_ms, hs_m=0.0, rel_wave_rad=0.0, tp_s=np.nan, wind_speed_ms=0.0,
                 rel_wind_rad=0.0):
        """
        Return the brake power (kW) for speed through water ``speed_ms`` in the given sea.

        ``P_calm(V) + (R_AW + R_AA)·V/η``; may exceed the MCR (the speed is
        then not attainable).  Speeds outside the ship's range are refused.
        """
        v, hs, rel, tp, u, beta = np.broadcast_arrays(
            *(np.asarray(a, dtype=float) for a in (speed_ms, hs_m, rel_wave_rad, tp_s,
                                                   wind_speed_ms, rel_wind_rad)))
        v = self._speed(v)
        added = self._added_resistance_n(v, *self._sea(hs, rel, tp, u, beta))
        return self.calm.power_kw(v) + added * v / (1000.0 * self.propulsive_efficiency)

    def speed_through_water(self, power_kw, hs_m=0.0, rel_wave_rad=0.0, tp_s=np.nan,
                            wind_speed_ms=0.0, rel_wind_rad=0.0):
        """
        Return the speed through water (m/s) attainable at brake power ``power_kw``.

        The root V of ``power_kw(V) = P`` on ``[min_speed_ms, max_speed_ms]``
        (broadcasting over every argument).  Where even ``min_speed_ms`` needs
        more power the speed is NaN (not attainable at that power); where
        ``max_speed_ms`` needs less it is ``max_speed_ms`` (the ship's limit:
        the engine is throttled back).  A NaN wave height gives NaN.  Power
        outside [0, MCR] is refused.
        """
        p, hs, rel, tp, u, beta = np.broadcast_arrays(
            *(np.asarray(a, dtype=float) for a in (power_kw, hs_m, rel_wave_rad, tp_s,
                                                   wind_speed_ms, rel_wind_rad)))
        shape = p.shape
        p = self._power(p).reshape(-1)
        hs, rel, tp, u, beta = (a.reshape(-1) for a in (hs, rel, tp, u, beta))
        nan_hs = np.isnan(hs)
        waves, wind = self._sea(np.where(nan_hs, 0.0, hs), rel, tp, u, beta)
        eta_kw = 1000.0 * self.propulsive_efficiency

        def excess(v, index):
            k = index.astype(np.intp)
            w = None if waves is None else (waves[0][k], waves[1][k])
            wd = None if wind is None else (wind[0][k], wind[1][k])
            return self.calm.power_kw(v) + self._added_resistance_n(v, w, wd) * v / eta_kw - p[k]

        index = np.arange(p.size, dtype=float)
        lo = np.full(p.size, self.min_speed_ms)
        hi = np.full(p.size, self.max_speed_ms)
        f_lo = excess(lo, index)
        f_hi = excess(hi, index)
        out = np.where(f_hi <= 0.0, self.max_speed_ms, np.nan)
        out = np.where(f_lo == 0.0, self.min_speed_ms, out)
        todo = (f_lo < 0.0) & (f_hi > 0.0)
        if todo.any():
            res = elementwise.find_root(
                excess, (lo[todo], hi[todo]), args=(index[todo],),
                tolerances={'xatol': SPEED_TOL_MS, 'xrtol': 0.0, 'fatol': 0.0, 'frtol': 0.0},
                maxiter=ROOT_MAX_ITER)
            out[todo] = res.x
        out = np.where(nan_hs, np.nan, out)
        out = out.reshape(shape)
        return out if out.ndim else float(out)

    def attainable_speed(self, power_kw, hs_m=0.0, rel_wave_rad=0.0, tp_s=np.nan,
                         wind_speed_ms=0.0, rel_wind_rad=0.0):
        """
        Return :meth:`speed_through_water`'s speed (m/s), by the compiled root.

        The same balance from the same interpolants, arguments, refusals, NaN
        and throttled cases (:mod:`ship_routing.sea.performance_kernel`);
        the speed within 1e-10 m/s of the exact root's.
        """
        out = self._attainable(self._power(np.asarray(power_kw, dtype=float)), hs_m,
                               rel_wave_rad, tp_s, wind_speed_ms, rel_wind_rad)
        return out if out.ndim else float(out)

    def _attainable(self, power_kw, hs_m, rel_wave_rad, tp_s, wind_speed_ms, rel_wind_rad,
                    guess=None):
        """
        Return the compiled speeds (an array) of a checked power (:meth:`attainable_speed`).

        ``guess`` the balance's first-iterate table of that one power, or None.
        """
        arrays = [a if type(a) is np.ndarray and a.dtype == np.float64 else
                  np.asarray(a, dtype=float) for a in (power_kw, hs_m, rel_wave_rad, tp_s,
                                                       wind_speed_ms, rel_wind_rad)]
        shapes = {a.shape for a in arrays}
        shape = shapes.pop() if len(shapes) == 1 else np.broadcast_shapes(*shapes)
        out = np.empty(shape)
        code, _ = CompiledBalance.of(self).speed(*(_points(a, shape) for a in arrays),
                                                 out.reshape(-1), guess)
        if code:
            # The exact path's refusals, in its order and words.
            hs, rel, tp, u, beta = np.broadcast_arrays(*arrays[1:])
            self._sea(hs, rel, tp, u, beta)         # a negative Hs
            if self.waves is not None:
                self._waves.check_period(tp[hs > 0.0])
            if self.wind is not None:
                checked_wind_speed(u)
            raise AssertionError(f'the compiled balance refused a point the checks pass '
                                 f'(code {code})')
        return out

    # ------------------------------------------------------------------
    # fuel

    def fuel_rate_kg_per_s(self, power_kw):
        """Return the fuel rate SFOC(P / MCR)·P (kg/s) at brake power ``power_kw`` in [0, MCR]."""
        return self.sfoc.fuel_rate_kg_per_s(self._power(power_kw), self.mcr_kw)

    def fuel_rate_at_speed_kg_per_s(self, speed_ms, hs_m=0.0, rel_wave_rad=0.0, tp_s=np.nan,
                                    wind_speed_ms=0.0, rel_wind_rad=0.0):
        """Return the fuel rate (kg/s) at ``speed_ms`` in the sea; power over MCR refused."""
        return self.fuel_rate_kg_per_s(self.power_kw(speed_ms, hs_m, rel_wave_rad, tp_s,
                                                     wind_speed_ms, rel_wind_rad))

    def co2_kg(self, fuel_kg):
        """Return CO₂ (kg) of ``fuel_kg`` of the ship's fuel: C_F·fuel (IMO MEPC.308(73))."""
        return self.co2_per_fuel * np.asarray(fuel_kg, dtype=float)


def _points(a, shape):
    """Return ``a`` flat for the kernel: one element, or all of ``shape`` (C order, writeable)."""
    if a.shape != shape and a.size != 1:
        full = np.empty(shape)
        full[...] = a
        return full.reshape(-1)
    if not (a.flags.c_contiguous and a.flags.writeable):
        a = np.array(a, dtype=np.float64, order='C')
    return a.reshape(-1)


class PowerSetting:
    """
    A :class:`ShipPerformance` at a fixed brake power, as a speed model (``speed(hs_m, rel)``).

    For :class:`ship_routing.sea.motion.Sea` and the planners: ``speed`` is
    the speed through water at ``power_kw`` (:meth:`ShipPerformance.attainable_speed`,
    compiled; :meth:`ShipPerformance.speed_through_water`, scipy's root,
    with ``exact=True``); ``calm_speed_ms`` the speed at that power in calm
    water.  Where the speed is not attainable it is NaN, which the Sea
    judges not navigable.

    The wave period: with an added-resistance model the setting has
    ``uses_wave_period`` True, so the Sea passes each point's peak period
    from the wave field (NaN where the field has none); the speed uses it
    where it is given and the voyage's ``tp_s`` where it is NaN or not
    passed (a field without periods sails as the voyage's Tp throughout).
    A period outside the added-resistance table (:class:`Stawave2Table`'s
    ``PERIODS_S``) where Hs > 0 is refused, naming it.

    The wind: with a wind model the setting has ``uses_wind`` True and
    takes ``speed(hs_m, rel, tp_s, wind_speed_ms, rel_wind_rad)``, the true
    wind's speed and the direction it comes from relative to the bow (0 =
    from ahead), as :meth:`ShipPerformance.power_kw` takes them (the
    apparent wind is the model's business); without them, no wind.
    """

    def __init__(self, performance, power_kw, tp_s=None, exact=False):
        self.performance = performance
        self.power_kw = positive('power_kw', power_kw)
        performance._power(self.power_kw)
        if tp_s is None and performance.waves is not None:
            raise ValueError('tp_s (the wave period for the voyage, s) is required when the '
                             'ship has an added-resistance model, got None')
        self.tp_s = np.nan if tp_s is None else positive('tp_s', tp_s)
        self.exact = bool(exact)
        self.uses_wave_period = performance.waves is not None
        self.uses_wind = performance.wind is not None
        self._guess = None
        self.calm_speed_ms = float(self.speed(0.0, 0.0))        # the same root as speed's
        if not np.isfinite(self.calm_speed_ms):
            raise ValueError(f'power_kw = {power_kw!r} does not reach min_speed_kn '
                             f'{ms_to_kn(performance.min_speed_ms):.6g} in calm water')

    def __repr__(self):
        return (f'PowerSetting({self.performance.name!r}, power_kw={self.power_kw!r}, '
                f'tp_s={self.tp_s!r})')

    def speed(self, hs_m, rel, tp_s=None, wind_speed_ms=0.0, rel_wind_rad=0.0):
        """
        Return the speed through water (m/s) at the power setting in the given sea.

        Waves of Hs, direction ``rel`` from the bow and peak period ``tp_s``
        (NaN or None: the voyage's), the true wind (class notes); broadcasting.
        """
        if tp_s is None or not self.uses_wave_period:
            tp = self.tp_s
        else:
            tp = np.asarray(tp_s, dtype=float)
            tp = np.where(np.isnan(tp), self.tp_s, tp)
        if self.exact:
            return np.asarray(self.performance.speed_through_water(
                self.power_kw, hs_m, rel, tp, wind_speed_ms, rel_wind_rad), dtype=float)
        if self._guess is None:
            self._guess = CompiledBalance.of(self.performance).guess_table(self.power_kw)
        return self.performance._attainable(self.power_kw, hs_m, rel, tp, wind_speed_ms,
                                            rel_wind_rad, self._guess)

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
IMO MSC.1/Circ.1228's ``avoid`` as a hard constraint: a ship that never sails a dangerous region.

At one point and heading each phenomenon of the circular
(:mod:`ship_routing.sea.adverse_weather`) is a set of *open* intervals of the
speed through the water V (kn), with ``c = cos α`` (α the angle of encounter):

* surf-riding and broaching-to (§4.2.1): ``V > 1.8·√L/cos(180° − α)`` in the
  following sector;
* successive high-wave attack (§4.2.2), synchronous rolling (§4.2.3.1) and
  parametric rolling (§4.2.3.2): the encounter period
  ``T_E = 3·T_W²/|3·T_W + V·c|`` (§1.6) in a band ``(a, b)``, i.e.
  ``u = V·c`` in ``(−3·T_W + p, −3·T_W + q)`` or ``(−3·T_W − q, −3·T_W − p)``
  with ``p = 3·T_W²/b``, ``q = 3·T_W²/a``.  The bands are ``(1.8, 3.0)·T_W``
  (where ``λ > 0.8·L`` and ``Hs > 0.04·L``), ``T_R·(1 ∓ m)`` and
  ``T_R/2·(1 ∓ m)`` (head and following sectors) with the margins of
  :class:`~ship_routing.sea.adverse_weather.Margins`.

:class:`Avoidance` wraps a speed model: the ship sails the fastest speed at
most its model's ``V0`` outside every interval of the phenomena to avoid —
``V0`` itself when it is outside, else just below the lower end of the union
of intervals holding it (it slows, as the circular advises); where that end
is at or below zero no speed at that heading is safe and the speed is 0, not
feasible for the :class:`~ship_routing.sea.motion.Sea`, so the search and
the optimiser turn.  Every solver asks the speed model, so every solver
honours the rule unchanged.  The boundary of a region is safe (the circular's
"higher than", "nearly"), yet a slowed ship sails at ``(1 − SLACK)`` times a
region's lower end, so that round-off never puts it back inside.  The gates
of the sea (``Hs > 0.04·L``, ``λ > 0.8·L``, ``Hs > min_hs_m``, the sectors'
edges) are judged with :data:`~ship_routing.sea.adverse_weather.GATE_RTOL`,
as :mod:`~ship_routing.sea.adverse_weather` judges them: ``Hs = 0.04·L``
(give or take the spline's round-off) does not switch successive high waves
on.  So is the upper end of a region for the model's own speed: a ``V0``
within ``GATE_RTOL`` below it is at the boundary, outside (it would
otherwise drop to the lower end or not by round-off, e.g. 20 kn at
``T_E = 3·T_W`` in following seas).
"""

import math

import numba
import numpy as np

from ship_routing import numba_cache  # noqa: F401 - kernels load cached, without the compiler
from ship_routing.sea import adverse_weather as aw
from ship_routing.units import KN_MS
from ship_routing.validation import at_least

#: What a scenario may ask of each phenomenon.
RULES = ('off', 'warn', 'avoid')
#: The phenomena that need the waves' period (all but surf-riding).
NEED_PERIOD = ('high_wave_attack', 'synchronous_rolling', 'parametric_rolling')
#: The phenomena that need the ship's natural roll period.
NEED_ROLL = ('synchronous_rolling', 'parametric_rolling')
#: A slowed ship sails this fraction below a region's lower end (outside it after round-off).
SLACK = 1e-9


class Avoidance:
    """
    A speed model that keeps out of the circular's regions of ``avoid`` (module docstring).

    ``model`` any speed model (``speed(hs_m, rel)`` m/s, ``calm_speed_ms``);
    ``ship`` :class:`~ship_routing.sea.adverse_weather.ShipParticulars`;
    ``avoid`` the phenomena (names of ``adverse_weather.PHENOMENA``);
    ``margins`` the circular's words as numbers; ``min_hs_m`` no rule at or
    below this significant height (m).  ``rel`` is the architecture's relative
    wave direction (0 head seas, π following), so ``cos α = cos rel``.  The
    :class:`~ship_routing.sea.motion.Sea` gives ``speed`` the waves' period
    ``tp_s`` (s) as third argument (``uses_wave_period``); a NaN period (no
    data) judges none of the three period phenomena there.  A model that
    takes the period itself (``uses_wave_period``: a
    :class:`~ship_routing.sea.performance.PowerSetting`) is given it too.
    """

    def __init__(self, model, ship, avoid, margins=aw.Margins(), min_hs_m=0.0):
        """Wrap ``model``; ValueError names a bad phenomenon or a missing roll period."""
        if not (hasattr(model, 'speed') and hasattr(model, 'calm_speed_ms')):
            raise ValueError(f'model must have speed() and calm_speed_ms, got {model!r}')
        avoid = tuple(avoid)
        for name in avoid:
            if name not in aw.PHENOMENA:
                raise ValueError(f'avoid must name phenomena of {list(aw.PHENOMENA)}, '
                                 f'got {name!r}')
        if any(n in NEED_ROLL for n in avoid) and ship.roll_period_s is None:
            raise ValueError('roll_period_s is needed to avoid rolling, got None')
        self.model = model
        self.ship = ship
        self.avoid = tuple(n for n in aw.PHENOMENA if n in avoid)
        self.margins = margins
        self.min_hs_m = at_least('min_hs_m', min_hs_m, 0.0)
        self.calm_speed_ms = model.calm_speed_ms
        # The period for the rules, or for a model that takes it (a PowerSetting).
        self._model_period = bool(getattr(model, 'uses_wave_period', False))
        self.uses_wave_period = any(n in NEED_PERIOD for n in self.avoid) or self._model_period
        self._params = _parameters(ship, self.avoid, margins, self.min_hs_m)

    def __repr__(self):
        """Return the wrapper, its model and what it avoids."""
        return f'Avoidance({self.model!r}, avoid={list(self.avoid)!r}, ship={self.ship!r})'

    def without(self, phenomenon):
        """Return the ship with ``phenomenon`` no longer avoided (the bare model when none is)."""
        rest = tuple(n for n in self.avoid if n != phenomenon)
        if not rest:
            return self.model
        return Avoidance(self.model, self.ship, rest, self.margins, self.min_hs_m)

    def safe_speed_kn(self, v0_kn, hs_m, rel, tp_s=None):
        """
        Return the fastest speed (kn) at most ``v0_kn`` outside every interval to avoid.

        Arrays broadcast together; one compiled pass over the points
        (:func:`_safe_speeds`), the regions judged as
        :mod:`~ship_routing.sea.adverse_weather` judges them (α in degrees).
        """
        return self._safe(v0_kn, hs_m, rel, tp_s, 1.0)

    def speed(self, hs_m, rel, tp_s=None):
        """Return the model's speed through the water in m/s, slowed out of every region."""
        hs = np.asarray(hs_m, dtype=float)
        period = (tp_s,) if self._model_period and tp_s is not None else ()
        vel = np.asarray(self.model.speed(hs, rel, *period), dtype=float)
        if not self.avoid:
            return vel
        return self._safe(vel, hs, rel, tp_s, 1.0 / KN_MS)

    def _safe(self, v0, hs, rel, tw, to_kn):
        """Return :func:`_safe_speeds` of the broadcast inputs, in v0's unit (kn = to_kn·v0)."""
        arrays = [np.asarray(a, dtype=float) for a in (v0, hs, rel, np.nan if tw is None else tw)]
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
        flat = [np.ascontiguousarray(a if a.shape == shape else np.broadcast_to(a, shape))
                .reshape(-1) for a in arrays]
        out = np.empty(flat[0].size)
        _safe_speeds(*flat, self._params, to_kn, out)
        return out.reshape(shape)


#: The circular's λ/T_W² (m/s²), for the compiled kernel.
_WAVE_LENGTH = aw.WAVE_LENGTH_PER_PERIOD2
#: A gate's tolerance (adverse_weather.GATE_RTOL), for the compiled kernel.
_GATE_RTOL = aw.GATE_RTOL
_GATE_UP = 1.0 + _GATE_RTOL
_GATE_DOWN = 1.0 - _GATE_RTOL
#: _safe_speeds' parameter slots.
_P_SURF, _P_HIGH, _P_SYNC, _P_PARAM, _P_LENGTH, _P_ROLL, _P_MIN_HS = range(7)
_P_FACTOR, _P_SURF_SECTOR, _P_LENGTH_RATIO, _P_HEIGHT_RATIO = range(7, 11)
_P_BAND_LO, _P_BAND_HI, _P_SYNC_MARGIN, _P_PARAM_MARGIN, _P_PARAM_SECTOR = range(11, 16)


def _parameters(ship, avoid, margins, min_hs_m):
    """Return the float64 parameter vector of :func:`_safe_speeds`."""
    m = margins
    roll = math.nan if ship.roll_period_s is None else ship.roll_period_s
    return np.array([
        'surf_riding' in avoid, 'high_wave_attack' in avoid, 'synchronous_rolling' in avoid,
        'parametric_rolling' in avoid, ship.length_m, roll, min_hs_m,
        m.surf_riding_factor, m.surf_sector_deg, m.high_wave_length_ratio,
        m.high_wave_height_ratio, m.high_wave_band[0], m.high_wave_band[1], m.synchronous,
        m.parametric, m.parametric_sector_deg], dtype=float)


@numba.njit(cache=True)
def _band(tw, c, a, b, lo, hi, k):
    """Add the (up to two) open V intervals (kn) where ``a < T_E < b`` to lo/hi from k."""
    p = 3.0 * tw * tw / b
    q = 3.0 * tw * tw / a if a > 0.0 else math.inf
    base = -3.0 * tw
    if c == 0.0:                        # beam seas: T_E = T_W at every speed
        if a < tw < b:
            lo[k], hi[k] = -math.inf, math.inf
            k += 1
        return k
    for u1, u2 in ((base + p, base + q), (base - q, base - p)):
        v1, v2 = u1 / c, u2 / c
        lo[k], hi[k] = min(v1, v2), max(v1, v2)
        k += 1
    return k


@numba.njit(cache=True)
def _safe_speeds(v0, hs, rel, tw, prm, to_kn, out):
    """
    Write the fastest safe speed of each point to ``out`` (:func:`safe_speed` per point).

    ``v0`` the model's speed (``to_kn·v0`` in kn; out in v0's unit), ``hs``
    (m), ``rel`` (rad), ``tw`` (s, NaN: none), ``prm`` :func:`_parameters`.
    """
    lo = np.empty(7)
    hi = np.empty(7)
    for i in range(v0.size):
        out[i] = safe_speed(v0[i], hs[i], rel[i], tw[i], prm, to_kn, lo, hi)


@numba.njit(cache=True)
def safe_speed(v0, hs, rel, tw, prm, to_kn, lo, hi):
    """
    Return the fastest safe speed at one point (module docstring), in ``v0``'s unit.

    The arguments of :func:`_safe_speeds` at one point; ``lo``, ``hi`` room
    for 7 intervals.  The open intervals of V to avoid, then V lowered to
    just below the lower end of any interval holding it until none does (at
    most once per interval), floored at 0.  Compiled callers
    (:mod:`~ship_routing.sea.motion_kernel`) share it: the same numbers.
    """
    length = prm[_P_LENGTH]
    v = v0 * to_kn
    if not (hs > prm[_P_MIN_HS] * _GATE_UP) or not math.isfinite(v):
        return v0
    alpha = (-math.degrees(rel)) % 360.0
    c = math.cos(math.radians(alpha))
    k = 0
    if prm[_P_SURF] != 0.0:
        off = abs(alpha - 180.0)
        if off < prm[_P_SURF_SECTOR] * _GATE_DOWN:
            lo[k] = prm[_P_FACTOR] * math.sqrt(length) / math.cos(math.radians(off))
            hi[k] = math.inf
            k += 1
    t = tw
    if math.isfinite(t):
        if prm[_P_HIGH] != 0.0 and _WAVE_LENGTH * t * t > \
                prm[_P_LENGTH_RATIO] * length * _GATE_UP and \
                hs > prm[_P_HEIGHT_RATIO] * length * _GATE_UP:
            k = _band(t, c, prm[_P_BAND_LO] * t, prm[_P_BAND_HI] * t, lo, hi, k)
        roll = prm[_P_ROLL]
        if prm[_P_SYNC] != 0.0:
            k = _band(t, c, roll * (1.0 - prm[_P_SYNC_MARGIN]),
                      roll * (1.0 + prm[_P_SYNC_MARGIN]), lo, hi, k)
        off_axis = min(alpha, 360.0 - alpha, abs(alpha - 180.0))
        if prm[_P_PARAM] != 0.0 and off_axis <= prm[_P_PARAM_SECTOR] * _GATE_UP:
            k = _band(t, c, 0.5 * roll * (1.0 - prm[_P_PARAM_MARGIN]),
                      0.5 * roll * (1.0 + prm[_P_PARAM_MARGIN]), lo, hi, k)
    for _ in range(k):
        moved = False
        for j in range(k):
            edge = lo[j] - SLACK * abs(lo[j])   # the boundary itself is not sailed
            top = hi[j]                         # a speed at the upper end (a gate) is out
            if math.isfinite(top):
                top -= _GATE_RTOL * abs(top)
            if edge < v < top:
                v = edge
                moved = True
        if not moved:
            break
    return v0 if v == v0 * to_kn else max(v, 0.0) / to_kn


class SafetyRules:
    """
    What a plan asks of the circular: a rule per phenomenon, the ship, the margins.

    ``rules`` maps each of ``adverse_weather.PHENOMENA`` to 'off', 'warn' or
    'avoid' (missing ones are 'off'); ``ship``
    :class:`~ship_routing.sea.adverse_weather.ShipParticulars`; ``margins``;
    ``min_hs_m`` no rule at or below this significant height.
    """

    def __init__(self, rules, ship, margins=aw.Margins(), min_hs_m=0.0):
        """Check every rule (ValueError names the phenomenon and the value)."""
        self.rules = {}
        for name, rule in dict(rules).items():
            if name not in aw.PHENOMENA:
                raise ValueError(f'rules must name phenomena of {list(aw.PHENOMENA)}, '
                                 f'got {name!r}')
            if rule not in RULES:
                raise ValueError(f'{name} must be one of {", ".join(RULES)}, got {rule!r}')
            self.rules[name] = rule
        self.rules = {n: self.rules.get(n, 'off') for n in aw.PHENOMENA}
        self.ship = ship
        self.margins = margins
        self.min_hs_m = at_least('min_hs_m', min_hs_m, 0.0)

    def __repr__(self):
        """Return the rules that are on."""
        on = {n: r for n, r in self.rules.items() if r != 'off'}
        return f'SafetyRules({on!r}, ship={self.ship!r})'

    def with_rule(self, phenomenon, rule):
        """Return these rules with ``phenomenon`` set to ``rule``."""
        return SafetyRules({**self.rules, phenomenon: rule}, self.ship, self.margins,
                           self.min_hs_m)

    @property
    def avoided(self):
        """Return the phenomena to avoid (hard constraints), in PHENOMENA order."""
        return tuple(n for n in aw.PHENOMENA if self.rules[n] == 'avoid')

    @property
    def warned(self):
        """Return the phenomena only reported, in PHENOMENA order."""
        return tuple(n for n in aw.PHENOMENA if self.rules[n] == 'warn')

    def limit(self, model):
        """Return ``model`` wrapped to avoid :attr:`avoided` (itself when nothing is)."""
        if not self.avoided:
            return model
        return Avoidance(model, self.ship, self.avoided, self.margins, self.min_hs_m)


def rules_from_parameters(rules, length_m, roll_period_s=0.0, min_hs_m=0.0):
    """
    Return the :class:`SafetyRules` of a node's flat parameters, or None when all are off.

    ``rules`` maps phenomena to 'off', 'warn' or 'avoid' (keys as
    ``safety.<phenomenon>``); ``length_m`` and ``roll_period_s`` 0 mean not
    given.  ValueError names the parameter: ``ship.length_m`` is needed by any
    rule, ``ship.roll_period_s`` by the rolling ones.
    """
    rules = {n: rules.get(n, 'off') for n in aw.PHENOMENA}
    for name, rule in rules.items():
        if rule not in RULES:
            raise ValueError(f'safety.{name} must be one of {", ".join(RULES)}, got {rule!r}')
    used = [n for n in aw.PHENOMENA if rules[n] != 'off']
    if not used:
        return None
    if not length_m > 0.0:
        raise ValueError(f'ship.length_m must be > 0 with safety.{used[0]}: {rules[used[0]]}, '
                         f'got {length_m!r}')
    rolling = [n for n in used if n in NEED_ROLL]
    if rolling and not roll_period_s > 0.0:
        raise ValueError(f'ship.roll_period_s must be > 0 with safety.{rolling[0]}: '
                         f'{rules[rolling[0]]}, got {roll_period_s!r}')
    roll = float(roll_period_s) if roll_period_s > 0.0 else None
    return SafetyRules(rules, aw.ShipParticulars(float(length_m), roll), min_hs_m=min_hs_m)

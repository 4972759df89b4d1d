# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Through-water speed of a ship in waves (SPEC §2.1).

Every model has ``speed(hs_m, rel) -> ndarray`` in m/s, broadcasting over
numpy arrays, and ``calm_speed_ms``.  ``hs_m`` is the significant wave height
in metres; ``rel`` is the relative wave direction in radians,
``rel = angle(waves come from) − heading``: 0 head seas, ±π/2 beam seas, π
following seas.  Models are even in ``rel``.  Models published in knots and
feet (Hamilton 1961, James 1957) convert inside, through
:mod:`ship_routing.units`.

Models never clip: where the sea is too high they return speeds at or below
zero, and :class:`ship_routing.sea.motion.Sea` marks ``V <= min_speed_ms`` as not
navigable (its ``min_speed_ms`` is the documented steerage floor).  A NaN wave
height (no sea-state data) gives a NaN speed; a negative one is refused.
"""

import numpy as np

from ship_routing.units import kn_to_ms, m_to_ft
from ship_routing.validation import finite

#: Hamilton (1961) continuous-model coefficients (c0 kn, c1 kn/ft, c2 kn/ft).
NAMED_COEFFICIENTS = {
    'eq11': (18.23, 0.302, 0.189),
    'eq12a': (18.23, 0.302, 0.225),
    'eq12b': (18.23, 0.302, 0.153),
    'eq13': (18.0, 0.30, 0.15),
}

#: James (1957) sector coefficients (intercept kn, slope kn/ft).
JAMES_HEAD = (18.29, 0.529)
JAMES_BEAM = (17.90, 0.276)
JAMES_FOLLOWING = (18.50, 0.168)


def _height_ft(hs_m):
    """Wave height in feet from metres; refuse negative heights (NaN passes)."""
    hs = np.asarray(hs_m, dtype=float)
    negative = hs < 0.0
    if negative.any():
        bad = hs[negative].flat[0]
        raise ValueError(f'hs_m must be >= 0 (or NaN for no data), got {bad!r}')
    return m_to_ft(hs)


def _abs_rel(rel):
    """
    Fold a relative wave direction (rad) onto [0, π]: ``|((rel + π) mod 2π) − π|``.

    Within two turns (``rel + π`` in [−2π, 4π], as a difference of two yaws
    always is) the float modulo is replaced by comparisons, bitwise the same:
    numpy's ``s % 2π`` is ``s`` on [0, 2π), ``s − 2π`` (exact, Sterbenz) on
    [2π, 4π] and ``s + 2π`` rounded on [−2π, 0).
    """
    rel = np.asarray(rel, dtype=float)
    s = rel + np.pi
    turn = 2.0 * np.pi
    if s.size:
        lo, hi = s.min(), s.max()
        if lo >= 0.0 and hi < turn:
            return np.abs(s - np.pi)
        if lo >= -turn and hi <= 2.0 * turn:
            return np.abs(np.where(s < 0.0, s + turn, np.where(s >= turn, s - turn, s)) - np.pi)
    return np.abs(s % turn - np.pi)


class ConstantSpeed:
    """A ship whose speed through the water ignores the sea."""

    def __init__(self, speed_kn):
        speed_kn = finite('speed_kn', speed_kn)
        if speed_kn <= 0.0:
            raise ValueError(f'speed_kn must be > 0, got {speed_kn!r}')
        self.speed_kn = speed_kn
        self.calm_speed_ms = kn_to_ms(speed_kn)

    def speed(self, hs_m, rel):
        """Return the calm-water value (m/s) broadcast to ``hs_m`` and ``rel``; NaN where hs is."""
        hs = np.asarray(hs_m, dtype=float)
        rel = np.asarray(rel, dtype=float)
        out = np.full(np.broadcast_shapes(hs.shape, rel.shape), self.calm_speed_ms)
        return np.where(np.isnan(hs), np.nan, out)

    def __repr__(self):
        return f'ConstantSpeed(speed_kn={self.speed_kn!r})'


class ContinuousWaveModel:
    """
    Hamilton's speed continuous in relative wave direction (1961, eqs. 11–13).

    ``V = c0 − (c1 + c2·cos(rel))·H`` with V in knots and H in feet, so head
    seas give ``c0 − (c1 + c2)·H``, beam seas ``c0 − c1·H`` and following seas
    ``c0 − (c1 − c2)·H``.  Coefficients must be finite, ``c0 > 0`` and
    ``c1 >= |c2|`` (speed never rises with wave height in any direction).
    """

    def __init__(self, c0_kn, c1_kn_per_ft, c2_kn_per_ft):
        self.c0_kn = finite('c0_kn', c0_kn)
        self.c1_kn_per_ft = finite('c1_kn_per_ft', c1_kn_per_ft)
        self.c2_kn_per_ft = finite('c2_kn_per_ft', c2_kn_per_ft)
        if self.c0_kn <= 0.0:
            raise ValueError(f'c0_kn (calm-water speed) must be > 0, got {c0_kn!r}')
        if self.c1_kn_per_ft < abs(self.c2_kn_per_ft):
            raise ValueError(
                f'c1_kn_per_ft must be >= |c2_kn_per_ft| = {abs(self.c2_kn_per_ft)!r} so that '
                f'speed never rises with wave height, got {c1_kn_per_ft!r}')
        self.calm_speed_ms = kn_to_ms(self.c0_kn)

    @classmethod
    def named(cls, name):
        """Return the model with Hamilton's named coefficients 'eq11', 'eq12a', 'eq12b', 'eq13'."""
        try:
            return cls(*NAMED_COEFFICIENTS[name])
        except (KeyError, TypeError):
            raise ValueError(
                f'name must be one of {sorted(NAMED_COEFFICIENTS)}, got {name!r}') from None

    def speed(self, hs_m, rel):
        """Return V(H, rel) in m/s (Hamilton 1961 eq. 11 form)."""
        h_ft = _height_ft(hs_m)
        v_kn = self.c0_kn - (self.c1_kn_per_ft + self.c2_kn_per_ft * np.cos(rel)) * h_ft
        return kn_to_ms(v_kn)

    def speed_slope(self, hs_m, rel):
        """
        Return ``(V, ∂V/∂rel)`` in m/s and m/s per radian (eq. 11 and its derivative).

        ``∂V/∂rel = c2·sin(rel)·H``; :class:`ship_routing.sea.motion.Sea` uses it
        for Newton's method on the heading that holds a track in a current.
        """
        slope_kn = self.c2_kn_per_ft * np.sin(rel) * _height_ft(hs_m)
        return self.speed(hs_m, rel), kn_to_ms(slope_kn)

    def __repr__(self):
        return (f'ContinuousWaveModel({self.c0_kn!r}, {self.c1_kn_per_ft!r}, '
                f'{self.c2_kn_per_ft!r})')


class JamesSectors:
    """
    James (1957) speeds by 90° sectors of relative wave direction.

    Each sector is ``V = a − b·H`` (a kn, b kn/ft): head for ``|rel| < 45°``,
    beam for ``45° <= |rel| <= 135°``, following for ``|rel| > 135°`` (a
    boundary belongs to the beam sector).  With ``transition_deg = w > 0`` the
    speed is blended linearly in ``|rel|`` between the two neighbouring sector
    speeds across ``[45° − w/2, 45° + w/2]`` and ``[135° − w/2, 135° + w/2]``
    (SPEC §5 allows a few degrees), so that it is continuous in heading.

    ``calm_speed_ms`` is the largest sector intercept (the model's upper bound
    at H = 0; James' intercepts differ by sector).
    """

    def __init__(self, head=JAMES_HEAD, beam=JAMES_BEAM, following=JAMES_FOLLOWING,
                 transition_deg=0.0):
        self.head = self._sector('head', head)
        self.beam = self._sector('beam', beam)
        self.following = self._sector('following', following)
        self.transition_deg = finite('transition_deg', transition_deg)
        if not 0.0 <= self.transition_deg < 90.0:
            raise ValueError(f'transition_deg must be in [0, 90), got {transition_deg!r}')
        self.calm_speed_ms = kn_to_ms(max(self.head[0], self.beam[0], self.following[0]))

    @staticmethod
    def _sector(name, coefficients):
        try:
            a, b = coefficients
        except (TypeError, ValueError):
            raise ValueError(
                f'{name} must be (intercept_kn, slope_kn_per_ft), got {coefficients!r}') from None
        a = finite(f'{name} intercept_kn', a)
        b = finite(f'{name} slope_kn_per_ft', b)
        if a <= 0.0:
            raise ValueError(f'{name} intercept_kn must be > 0, got {a!r}')
        if b < 0.0:
            raise ValueError(f'{name} slope_kn_per_ft must be >= 0, got {b!r}')
        return (a, b)

    def speed(self, hs_m, rel):
        """Return the sector speed V(H, rel) in m/s (James 1957)."""
        h_ft = _height_ft(hs_m)
        deg = np.degrees(_abs_rel(rel))
        v_head = self.head[0] - self.head[1] * h_ft
        v_beam = self.beam[0] - self.beam[1] * h_ft
        v_follow = self.following[0] - self.following[1] * h_ft
        w = self.transition_deg
        if w > 0.0:
            s1 = np.clip((deg - (45.0 - 0.5 * w)) / w, 0.0, 1.0)
            s2 = np.clip((deg - (135.0 - 0.5 * w)) / w, 0.0, 1.0)
            v_kn = np.where(deg < 90.0,
                            v_head + s1 * (v_beam - v_head),
                            v_beam + s2 * (v_follow - v_beam))
        else:
            v_kn = np.where(deg < 45.0, v_head, np.where(deg <= 135.0, v_beam, v_follow))
        return kn_to_ms(v_kn)

    def __repr__(self):
        return (f'JamesSectors(head={self.head!r}, beam={self.beam!r}, '
                f'following={self.following!r}, transition_deg={self.transition_deg!r})')


def by_name(name, speed_kn=None):
    """
    Return a speed model by name: 'james', 'eq11', 'eq12a', 'eq12b', 'eq13' or 'constant'.

    ``speed_kn`` is required for (and only used by) 'constant'.
    """
    if name == 'james':
        return JamesSectors()
    if name == 'constant':
        if speed_kn is None:
            raise ValueError("speed_kn is required for the 'constant' model, got None")
        return ConstantSpeed(speed_kn)
    if name in NAMED_COEFFICIENTS:
        return ContinuousWaveModel.named(name)
    raise ValueError(f"name must be one of {['constant', 'james', *sorted(NAMED_COEFFICIENTS)]}"
                     f', got {name!r}')

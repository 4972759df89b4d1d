# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Joining a fair current, crossing a foul one: Fales' optimiser (SPEC §2.2).

The geometry: the ship is at P, bound for A on the axis BA of a current;
B is the foot of the perpendicular from P, PB = a (``perpendicular_m``),
BA = y (``along_m``).  She crosses the water between P and the axis on a
straight track PX, joining the axis at X, BX = x, then follows the axis to
A.  θ is the angle PX makes with PB; the track makes 90° − θ with the axis.

Conventions (SI throughout: m, m/s, s, rad):

* **Drifts are signed along BA**: positive fair (setting toward A),
  negative foul, zero still water.
* **Bands** are ``(max_drift_ms, width_m)`` pairs from P toward the axis,
  contiguous, widths summing to a; each band's drift rises linearly from
  zero to its maximum, so it averages half of it (SPEC §2.2).  The default
  is one band of width a with maximum ``axis_drift_ms`` (mean D/2).
* **Fair case** (``foul=False``): ``axis_drift_ms`` = D ≥ 0 is the fair
  drift at the axis and V2 = V + D.
* **Foul case** (``foul=True``): the water between P and the line to be
  joined sets against the ship; ``axis_drift_ms`` = D < 0 is that foul
  current's strongest drift (|D| < V) and feeds the default band.  The line
  to be joined, at distance a from P, is the fastest water on the far side:
  the axis of a counter-current whose fair drift is ``counter_drift_ms``
  (V2 = V + counter drift) or, if there is none, still water (V2 = V).
* The averaged drift D̄ = Σ Dn·Wn/(2a) acts along BA; on a straight track
  from P to the axis at angle θ from PB its component along the track is
  D̄·sin θ and across it D̄·cos θ (on a straight line the distance from the
  axis falls linearly with the distance run, so the track average equals
  the average over PB).
* **Direct time** is the time on the straight course PA through the same
  banded water: |PA|/(V + D̄·sin θA), tan θA = y/a.
* **Course to steer**: to hold the track against the set across it the ship
  turns into the set by the crab angle c = arcsin(D̄·cos θ/V) (positive:
  away from the axis direction BA, toward the perpendicular PB, as a fair
  current needs).  The heading makes ``steer_offset = (90° − θ) + c`` with
  the axis.  Like Fales, the speed made good ignores the V·(1 − cos c) lost
  by crabbing: V1 = V + D̄·sin θ.
"""

import dataclasses
import math
from typing import NamedTuple, Optional

import numpy as np

from ship_routing.units import m_to_nm, ms_to_kn, s_to_h

from ship_routing.validation import finite, positive, positive_array


class Refraction(NamedTuple):
    """Where a track refracts onto a faster axis (SPEC §4 problem 5)."""

    #: BX, the distance along the axis from the foot of the perpendicular, m.
    join_distance_m: object
    #: θ, the angle of the track with the perpendicular PB, rad (sin θ = V1/V2).
    theta_rad: object


@dataclasses.dataclass(frozen=True)
class FalesIteration:
    """One estimate of Fales' method: V1, then x and θ from it (None when V2 ≤ V1)."""

    v1_ms: float
    join_distance_m: Optional[float]
    theta_rad: Optional[float]


@dataclasses.dataclass(frozen=True)
class FalesSolution:
    """
    The answer of :func:`fales_course` (SI, radians; angles as in the module notes).

    When the axis is joined the track is PX then XA; otherwise
    (``joins_axis`` False) every track value describes the direct course
    PA: ``join_distance_m == along_m`` and ``theta_rad`` is the angle of PA
    with PB.
    """

    #: True when joining the axis saves time.
    joins_axis: bool
    #: What to do and why, in words.
    message: str
    #: BX, where the track meets the axis (``along_m`` for the direct course), m.
    join_distance_m: float
    #: θ, the angle of the track from P with the perpendicular PB, rad.
    theta_rad: float
    #: 90° − θ, the angle between the track made good and the axis, rad.
    course_offset_rad: float
    #: c = arcsin(D̄·cos θ/V), the turn into the set across the track, rad.
    crab_rad: float
    #: (90° − θ) + c, the angle between the heading to steer and the axis, rad.
    steer_offset_rad: float
    #: V1, the speed made good on the track from P (V + D̄·sin θ), m/s.
    v1_ms: float
    #: V2, the speed on the axis (V + D fair; V + counter drift or V foul), m/s.
    v2_ms: float
    #: D̄, the drift averaged over the bands (Σ Dn·Wn/(2a)), m/s.
    mean_drift_ms: float
    #: Time from P to A on the answer, s.
    time_s: float
    #: Time on the direct course PA through the same bands, s.
    direct_time_s: float
    #: direct_time_s − time_s (0 for the direct course), s.
    time_saved_s: float
    #: Length of the track from P to the axis (|PX|, or |PA|), m.
    track_distance_m: float
    #: Angle of the direct course PA with PB, rad.
    direct_theta_rad: float
    #: Speed made good on the direct course, V + D̄·sin θA, m/s.
    direct_v1_ms: float
    #: Fales' estimates: the banded first V1, then the sin θ correction.
    iterations: tuple

    def to_nautical(self):
        """
        Return the answer in a navigator's units as a JSON-ready dict.

        Keys: ``join_distance_nm, theta_deg, v1_kn, v2_kn,
        course_offset_deg, time_h, direct_time_h, joins_axis`` and also
        ``crab_deg, steer_offset_deg, mean_drift_kn, time_saved_h,
        message``.
        """
        return {
            'join_distance_nm': m_to_nm(self.join_distance_m),
            'theta_deg': math.degrees(self.theta_rad),
            'v1_kn': ms_to_kn(self.v1_ms),
            'v2_kn': ms_to_kn(self.v2_ms),
            'course_offset_deg': math.degrees(self.course_offset_rad),
            'time_h': s_to_h(self.time_s),
            'direct_time_h': s_to_h(self.direct_time_s),
            'joins_axis': bool(self.joins_axis),
            'crab_deg': math.degrees(self.crab_rad),
            'steer_offset_deg': math.degrees(self.steer_offset_rad),
            'mean_drift_kn': ms_to_kn(self.mean_drift_ms),
            'time_saved_h': s_to_h(self.time_saved_s),
            'message': self.message,
        }


def refraction_join(perpendicular_m, v1_ms, v2_ms):
    """
    Return where a track from P joins a faster axis: x = a·V1/(V2² − V1²)^½ (SPEC §2.2, §4.5).

    With uniform speeds V1 off the axis and V2 on it this minimises
    :func:`join_time_s` exactly, and sin θ = V1/V2 (Snell's law for a ray
    refracting along the faster medium).  Broadcasts over arrays.
    """
    a = positive_array('perpendicular_m', perpendicular_m)
    v1 = positive_array('v1_ms', v1_ms)
    v2 = positive_array('v2_ms', v2_ms)
    a, v1, v2 = np.broadcast_arrays(a, v1, v2)
    slow = v2 <= v1
    if slow.any():
        raise ValueError('v2_ms must exceed v1_ms (no refraction onto slower water), got '
                         f'v2_ms={float(v2[slow].flat[0])!r} with '
                         f'v1_ms={float(v1[slow].flat[0])!r}')
    x = a * v1 / np.sqrt(v2 ** 2 - v1 ** 2)
    theta = np.arctan2(x, a)
    scalar = np.ndim(perpendicular_m) == np.ndim(v1_ms) == np.ndim(v2_ms) == 0
    return Refraction(*(float(v) if scalar else v for v in (x, theta)))


def join_time_s(perpendicular_m, along_m, join_distance_m, v1_ms, v2_ms):
    """Return T = (a² + x²)^½/V1 + (y − x)/V2, the time via the joining point (SPEC §2.2)."""
    a, y, x = (np.asarray(v, dtype=float) for v in (perpendicular_m, along_m, join_distance_m))
    t = np.hypot(a, x) / np.asarray(v1_ms, dtype=float) + (y - x) / np.asarray(v2_ms,
                                                                               dtype=float)
    return float(t) if np.ndim(t) == 0 else t


def fales_course(speed_ms, perpendicular_m, along_m, axis_drift_ms, bands=None, foul=False,
                 counter_drift_ms=0.0):
    """
    Return Fales' course to join a fair current or cross a foul one (SPEC §2.2).

    1. V1 = V + D̄ (the banded first estimate), V2 from the case;
       x = a·V1/(V2² − V1²)^½, θ = arctan(x/a).
    2. V1 = V + D̄·sin θ, and x, θ once more from it.
    3. If V2 ≤ V1, or x ≥ y, or the joined route is no quicker than the
       direct course, joining gains nothing: the answer is the direct
       course PA (``joins_axis`` False, with the reason in ``message``).

    ``speed_ms`` V (still water), ``perpendicular_m`` a = PB, ``along_m``
    y = BA, ``axis_drift_ms`` D and ``bands`` as in the module notes.
    Returns a :class:`FalesSolution`.
    """
    speed = positive('speed_ms', speed_ms)
    a = positive('perpendicular_m', perpendicular_m)
    y = positive('along_m', along_m)
    drift = finite('axis_drift_ms', axis_drift_ms)
    counter = finite('counter_drift_ms', counter_drift_ms)
    if not isinstance(foul, (bool, np.bool_)):
        raise ValueError(f'foul must be True or False, got {foul!r}')
    if foul:
        if drift >= 0.0:
            raise ValueError('axis_drift_ms must be negative (foul drifts are negative) '
                             f'when foul=True, got {drift!r}')
        if drift <= -speed:
            raise ValueError(f'axis_drift_ms: a foul current of {-drift!r} m/s is at or above '
                             f'the ship speed {speed!r} m/s, got {drift!r}')
        if counter < 0.0:
            raise ValueError(f'counter_drift_ms must be >= 0 (fair for the ship), got {counter!r}')
        v2 = speed + counter
    else:
        if drift < 0.0:
            raise ValueError('axis_drift_ms must be >= 0 for a fair current (use foul=True for '
                             f'a foul one), got {drift!r}')
        if counter != 0.0:
            raise ValueError(f'counter_drift_ms applies only when foul=True, got {counter!r}')
        v2 = speed + drift
    mean = _mean_drift(bands if bands is not None else [(drift, a)], a, speed)

    # Direct course PA through the same bands.
    direct_theta = math.atan2(y, a)
    direct_v1 = speed + mean * math.sin(direct_theta)
    direct_track = math.hypot(a, y)
    direct_time = direct_track / direct_v1

    iterations = []
    v1 = speed + mean
    reason = None
    for step in range(2):
        if v2 <= v1:
            iterations.append(FalesIteration(v1, None, None))
            reason = ('no gain: the axis (V2) is no faster than the water on the way (V1); '
                      'steer the direct course to A')
            break
        x, theta = refraction_join(a, v1, v2)
        iterations.append(FalesIteration(v1, x, theta))
        if step == 0:
            v1 = speed + mean * math.sin(theta)
    if reason is None:
        time = join_time_s(a, y, x, v1, v2)
        if x >= y:
            reason = ('no gain: the best joining point lies at or beyond A (x >= y); '
                      'steer the direct course to A')
        elif time >= direct_time:
            reason = ('no gain: joining the axis takes no less time than the direct course; '
                      'steer the direct course to A')

    if reason is None:
        message = ('join the axis: steer 90° − θ off the axis to meet it at X, '
                   'then follow it to A')
        track, speed_made_good = math.hypot(a, x), v1
    else:
        x, theta, time = y, direct_theta, direct_time
        message, track, speed_made_good = reason, direct_track, direct_v1
    set_across = mean * math.cos(theta)
    if abs(set_across) >= speed:
        raise ValueError(f'bands: the set across the track, {set_across!r} m/s (mean drift '
                         f'{mean!r} m/s), is at or above the ship speed {speed!r} m/s')
    crab = math.asin(set_across / speed)
    offset = 0.5 * math.pi - theta
    return FalesSolution(
        joins_axis=reason is None, message=message, join_distance_m=float(x),
        theta_rad=float(theta), course_offset_rad=offset, crab_rad=crab,
        steer_offset_rad=offset + crab, v1_ms=float(speed_made_good), v2_ms=float(v2),
        mean_drift_ms=float(mean), time_s=float(time), direct_time_s=float(direct_time),
        time_saved_s=float(direct_time - time), track_distance_m=float(track),
        direct_theta_rad=direct_theta, direct_v1_ms=direct_v1, iterations=tuple(iterations))


def _mean_drift(bands, perpendicular_m, speed_ms):
    """Return D̄ = Σ Dn·Wn/(2a) after validating the bands (SPEC §2.2)."""
    try:
        pairs = [tuple(band) for band in bands]
    except TypeError:
        raise ValueError(f'bands must be a sequence of (max_drift_ms, width_m) pairs, '
                         f'got {bands!r}') from None
    if not pairs:
        raise ValueError(f'bands must hold at least one (max_drift_ms, width_m) pair, '
                         f'got {bands!r}')
    total = 0.0
    weighted = 0.0
    for k, pair in enumerate(pairs):
        if len(pair) != 2:
            raise ValueError(f'bands[{k}] must be a (max_drift_ms, width_m) pair, got {pair!r}')
        band_drift = finite(f'bands[{k}] max_drift_ms', pair[0])
        width = positive(f'bands[{k}] width_m', pair[1])
        if band_drift <= -speed_ms:
            raise ValueError(f'bands[{k}] max_drift_ms: a foul current of {-band_drift!r} m/s '
                             f'is at or above the ship speed {speed_ms!r} m/s, '
                             f'got {band_drift!r}')
        total += width
        weighted += band_drift * width
    if not math.isclose(total, perpendicular_m, rel_tol=1e-9, abs_tol=1e-6):
        raise ValueError(f'bands: the widths must sum to perpendicular_m={perpendicular_m!r}, '
                         f'got {total!r}')
    return weighted / (2.0 * perpendicular_m)

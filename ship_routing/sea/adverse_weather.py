# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
IMO MSC.1/Circ.1228: the dangerous regions of speed and heading in waves (issue #21, SPEC §12).

The Revised guidance to the master for avoiding dangerous situations in
adverse weather and sea conditions (IMO, 11 January 2007) names four
phenomena, each a region of the ship's speed V and the angle of encounter
α with the waves.  Its units are the ones used here (they are the
circular's, converted at the edge by the caller): V in knots, α in degrees
(0° head seas, 90° a sea from starboard, 180° following seas; the
circular's table of symbols), periods in seconds, L the length between
perpendiculars in metres.

* Wave length (§1.5, deep water): ``λ = g·T_W²/(2π) = 1.56·T_W²`` m.
* Encounter period (§1.6 and its figure 1, a nomogram of the deep-water
  relation ``ω_e = ω + ω²·V·cos α/g`` with V in knots):
  ``T_E = 3·T_W² / (3·T_W + V·cos α)``.  Where the ship outruns the waves
  (``V·cos α < −3·T_W``) the waves are met from the other side and the
  period is the magnitude; it is infinite where they keep pace.
* Surf-riding and broaching-to (§4.2.1, figure 2): ``135° < α < 225°`` and
  ``V > 1.8·√L / cos(180° − α)`` kn.
* Successive high-wave attack (§4.2.2, figure 3): mean wave length
  ``λ > 0.8·L`` and significant height ``Hs > 0.04·L``, and ``T_E`` nearly
  twice ``T_W`` ("about 1.8–3.0 times", §4.2.2.2: ``1.8 < T_E/T_W < 3.0``).
* Synchronous rolling (§4.2.3.1): ``T_E`` nearly equal to the natural roll
  period ``T_R``.
* Parametric rolling (§4.2.3.2): in head or following seas, ``T_E`` nearly
  ``T_R/2`` (the circular also cautions against ``T_E ≈ T_R`` there, which
  the synchronous criterion covers).

"Nearly" is not quantified by the circular: the margins are parameters
(:class:`Margins`), as are the band of §4.2.2.2 and the sector of head and
following seas.  Every region is open: its boundary is safe (the speed a
ship that avoids it slows to, :mod:`ship_routing.sea.imo_avoidance`).

**Gates.**  Where a criterion switches on with a value of the sea rather than
the ship's speed — ``Hs > 0.04·L``, ``λ > 0.8·L``, ``Hs`` above
``min_hs_m``, α inside the surf-riding or parametric sector — a value within
:data:`GATE_RTOL` (relative) of the threshold is judged *at* the threshold
(:func:`above`, :func:`below`, :func:`within`): so ``Hs = 0.04·L`` is not
above it (the circular's "more than"), and neither is the ``4.0 ± 1e-15`` m a
cubic spline gives of a forecast's 4 m for a 100 m ship.  Without it the
round-off switched the rule on and off along a leg, and the ETA integrator,
which splits an interval until its jumps are resolved, asked the sea tens of
millions of times (issue #21).  The sectors' edges in α (degrees) likewise.
Without a measured roll period, :func:`natural_roll_period_s` estimates it
from GM and the beam by the IS Code's formula.

Every function is vectorised (numpy broadcasting) and pure, so that a speed
model wrapper or the speed made good can ask it for every point and heading
of a trial at once (:func:`assess`);
:class:`~ship_routing.sea.imo_avoidance.Avoidance` is such a wrapper (the
hard constraint of ``avoid``), :func:`assess_route` the verdict on a
planned route (``warn`` and the reports).
"""

from dataclasses import dataclass
import math

import numpy as np
from ship_routing.validation import finite, positive

#: Standard gravity (m/s²).
G_MS2 = 9.80665
#: The circular's deep-water wave length per period squared, 1.56 m/s² (= g/2π).
WAVE_LENGTH_PER_PERIOD2 = 1.56
#: A value of the sea within this share of a gate's threshold is judged at it (module notes).
GATE_RTOL = 1e-9
#: Phenomena :func:`assess` reports, in its fields' order.
PHENOMENA = ('surf_riding', 'high_wave_attack', 'synchronous_rolling', 'parametric_rolling')


@dataclass(frozen=True)
class Margins:
    """
    The circular's words as numbers: what "nearly" and "about" mean here.

    ``surf_riding_factor`` the 1.8 of §4.2.1 (kn/√m); ``surf_sector_deg``
    the half-width of its sector about following seas (45°: 135°–225°);
    ``high_wave_length_ratio`` 0.8 and ``high_wave_height_ratio`` 0.04 of
    §4.2.2.1; ``high_wave_band`` the ``T_E/T_W`` band of §4.2.2.2 (1.8,
    3.0); ``synchronous`` the relative margin of ``T_E ≈ T_R`` (0.1:
    within ±10 %); ``parametric`` that of ``T_E ≈ T_R/2``;
    ``parametric_sector_deg`` the half-width of the head and following
    sectors in which parametric rolling is judged (45°).
    """

    surf_riding_factor: float = 1.8
    surf_sector_deg: float = 45.0
    high_wave_length_ratio: float = 0.8
    high_wave_height_ratio: float = 0.04
    high_wave_band: tuple = (1.8, 3.0)
    synchronous: float = 0.1
    parametric: float = 0.1
    parametric_sector_deg: float = 45.0

    def __post_init__(self):
        """Check every margin (ValueError names the field and the value)."""
        for name in ('surf_riding_factor', 'high_wave_length_ratio', 'high_wave_height_ratio',
                     'synchronous', 'parametric'):
            positive(name, getattr(self, name))
        for name in ('surf_sector_deg', 'parametric_sector_deg'):
            value = finite(name, getattr(self, name))
            if not 0.0 < value <= 90.0:
                raise ValueError(f'{name} must be in (0, 90] degrees, got {value!r}')
        try:
            lo, hi = (float(v) for v in self.high_wave_band)
        except (TypeError, ValueError):
            raise ValueError(f'high_wave_band must be (low, high), got '
                             f'{self.high_wave_band!r}') from None
        if not 0.0 < lo < hi or not math.isfinite(hi):
            raise ValueError(f'high_wave_band must be 0 < low < high, got '
                             f'{self.high_wave_band!r}')


@dataclass(frozen=True)
class Assessment:
    """Per point, True where the phenomenon may occur (arrays broadcast like the inputs)."""

    surf_riding: np.ndarray
    high_wave_attack: np.ndarray
    synchronous_rolling: np.ndarray
    parametric_rolling: np.ndarray
    encounter_period_s: np.ndarray

    @property
    def any_phenomenon(self):
        """Return True where any phenomenon may occur."""
        return (self.surf_riding | self.high_wave_attack | self.synchronous_rolling
                | self.parametric_rolling)


def above(value, threshold):
    """
    Return True where ``value > threshold`` by more than :data:`GATE_RTOL` of it (a gate).

    ``threshold`` ≥ 0; a value within the tolerance counts as the threshold
    itself, so not above it (module notes).
    """
    return np.asarray(value, dtype=float) > np.asarray(threshold, dtype=float) * (
        1.0 + GATE_RTOL)


def below(value, threshold):
    """Return True where ``value < threshold`` by more than :data:`GATE_RTOL` of it (> 0)."""
    return np.asarray(value, dtype=float) < np.asarray(threshold, dtype=float) * (
        1.0 - GATE_RTOL)


def within(value, threshold):
    """Return True where ``value <= threshold``, within :data:`GATE_RTOL` above counting too."""
    return np.asarray(value, dtype=float) <= np.asarray(threshold, dtype=float) * (
        1.0 + GATE_RTOL)


def wave_length_m(wave_period_s):
    """Return the deep-water wave length ``1.56·T_W²`` (m) of the circular's §1.5."""
    return WAVE_LENGTH_PER_PERIOD2 * np.asarray(wave_period_s, dtype=float) ** 2


def encounter_angle_deg(heading_yaw, wave_dir_x, wave_dir_y):
    """
    Return the angle of encounter α in [0°, 360°) from the solver's conventions.

    ``heading_yaw`` chart yaw (rad, CCW from east); ``wave_dir_x/y`` the unit
    vector the waves travel *toward* (the architecture's convention).  α is
    the angle from the bow to the direction the waves come from, clockwise
    (to starboard): 0° head seas, 90° from starboard, 180° following seas.
    """
    from_yaw = np.arctan2(-np.asarray(wave_dir_y, dtype=float),
                          -np.asarray(wave_dir_x, dtype=float))
    return np.mod(np.degrees(np.asarray(heading_yaw, dtype=float) - from_yaw), 360.0)


def encounter_period_s(wave_period_s, speed_kn, encounter_deg):
    """
    Return the period of encounter ``T_E = 3·T_W²/(3·T_W + V·cos α)`` (s), circular §1.6.

    Its magnitude where the ship outruns the waves, ``inf`` where it keeps
    pace with them (denominator zero).
    """
    tw = np.asarray(wave_period_s, dtype=float)
    denominator = 3.0 * tw + np.asarray(speed_kn, dtype=float) * np.cos(
        np.radians(np.asarray(encounter_deg, dtype=float)))
    with np.errstate(divide='ignore'):
        return np.abs(3.0 * tw * tw / denominator)


def surf_riding_speed_kn(length_m, encounter_deg, margins=Margins()):
    """
    Return the speed above which surf-riding may occur: ``1.8·√L/cos(180° − α)`` kn (§4.2.1).

    ``inf`` outside the following sector (135° < α < 225° by default, open;
    its edges are gates, :func:`below`).
    """
    alpha = np.mod(np.asarray(encounter_deg, dtype=float), 360.0)
    off_stern = np.abs(alpha - 180.0)
    inside = below(off_stern, margins.surf_sector_deg)
    cosine = np.cos(np.radians(np.where(inside, off_stern, 0.0)))
    limit = margins.surf_riding_factor * np.sqrt(np.asarray(length_m, dtype=float)) / cosine
    return np.where(inside, limit, np.inf)


def surf_riding(speed_kn, encounter_deg, length_m, margins=Margins()):
    """Return True where surf-riding and broaching-to may occur (§4.2.1, figure 2)."""
    limit = surf_riding_speed_kn(length_m, encounter_deg, margins)
    return np.asarray(speed_kn, dtype=float) > limit


def high_wave_attack(speed_kn, encounter_deg, wave_period_s, hs_m, length_m,
                     margins=Margins()):
    """
    Return True where successive high-wave attack may occur (§4.2.2, figure 3).

    The waves long and high enough for the ship (``λ > 0.8·L``, ``Hs > 0.04·L``,
    gates judged by :func:`above`: ``Hs = 0.04·L`` is not high enough) and
    ``T_E/T_W`` inside ``margins.high_wave_band`` (1.8–3.0, open).
    """
    length = np.asarray(length_m, dtype=float)
    big = (above(wave_length_m(wave_period_s), margins.high_wave_length_ratio * length)
           & above(hs_m, margins.high_wave_height_ratio * length))
    ratio = encounter_period_s(wave_period_s, speed_kn, encounter_deg) / np.asarray(
        wave_period_s, dtype=float)
    lo, hi = margins.high_wave_band
    return big & (ratio > lo) & (ratio < hi)


def synchronous_rolling(speed_kn, encounter_deg, wave_period_s, roll_period_s,
                        margins=Margins()):
    """Return True where ``|T_E/T_R − 1| < margins.synchronous`` (§4.2.3.1)."""
    te = encounter_period_s(wave_period_s, speed_kn, encounter_deg)
    return np.abs(te / np.asarray(roll_period_s, dtype=float) - 1.0) < margins.synchronous


def parametric_rolling(speed_kn, encounter_deg, wave_period_s, roll_period_s,
                       margins=Margins()):
    """
    Return True where parametric rolling may occur (§4.2.3.2).

    Head or following seas (α within ``margins.parametric_sector_deg`` of 0°
    or 180°) and ``|T_E/(T_R/2) − 1| < margins.parametric``.
    """
    te = encounter_period_s(wave_period_s, speed_kn, encounter_deg)
    half = 0.5 * np.asarray(roll_period_s, dtype=float)
    return in_parametric_sector(encounter_deg, margins) & \
        (np.abs(te / half - 1.0) < margins.parametric)


def in_parametric_sector(encounter_deg, margins=Margins()):
    """Return True where α is within ``margins.parametric_sector_deg`` of 0° or 180° (a gate)."""
    alpha = np.mod(np.asarray(encounter_deg, dtype=float), 360.0)
    off_axis = np.minimum(np.minimum(alpha, 360.0 - alpha), np.abs(alpha - 180.0))
    return within(off_axis, margins.parametric_sector_deg)


def natural_roll_period_s(gm_m, beam_m, draught_m, waterline_length_m):
    """
    Return the natural roll period ``T_R = 2·C·B/√GM`` (s), IS Code 2008 Part A §2.3.4.

    ``C = 0.373 + 0.023·(B/d) − 0.043·(L_wl/100)`` (the weather criterion's
    formula, resolution MSC.267(85)); GM metacentric height corrected for
    free surface, B moulded beam, d mean moulded draught, L_wl waterline
    length, all in metres.  An estimate: a measured roll period is better.
    """
    gm = positive('gm_m', gm_m)
    beam = positive('beam_m', beam_m)
    draught = positive('draught_m', draught_m)
    length = positive('waterline_length_m', waterline_length_m)
    c = 0.373 + 0.023 * beam / draught - 0.043 * length / 100.0
    if c <= 0.0:
        raise ValueError(f'the IS Code roll coefficient C must be > 0, got {c!r} '
                         f'(beam_m {beam!r}, draught_m {draught!r}, waterline_length_m '
                         f'{length!r})')
    return 2.0 * c * beam / math.sqrt(gm)


@dataclass(frozen=True)
class ShipParticulars:
    """
    What the criteria need of the ship: ``length_m`` (between perpendiculars), ``roll_period_s``.

    :meth:`with_estimated_roll` fills ``roll_period_s`` from GM and the
    hull by :func:`natural_roll_period_s` when it was not measured; None
    (unknown) judges neither rolling phenomenon.
    """

    length_m: float
    roll_period_s: float = None

    def __post_init__(self):
        """Check the particulars (ValueError names the field and the value)."""
        positive('length_m', self.length_m)
        if self.roll_period_s is not None:
            positive('roll_period_s', self.roll_period_s)

    @classmethod
    def with_estimated_roll(cls, length_m, gm_m, beam_m, draught_m, waterline_length_m=None):
        """Return the particulars with T_R by the IS Code (L_wl defaults to ``length_m``)."""
        lwl = length_m if waterline_length_m is None else waterline_length_m
        return cls(length_m, natural_roll_period_s(gm_m, beam_m, draught_m, lwl))


def assess(speed_kn, encounter_deg, wave_period_s, hs_m, ship, margins=Margins()):
    """
    Return the :class:`Assessment` of every phenomenon at once (arrays broadcast together).

    ``ship`` a :class:`ShipParticulars`; a NaN period or height judges no
    phenomenon that needs it (no data, no verdict: the caller decides).
    """
    speed, alpha, tw, hs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (
        speed_kn, encounter_deg, wave_period_s, hs_m)))
    roll = np.nan if ship.roll_period_s is None else ship.roll_period_s
    with np.errstate(invalid='ignore'):
        return Assessment(
            surf_riding=surf_riding(speed, alpha, ship.length_m, margins),
            high_wave_attack=high_wave_attack(speed, alpha, tw, hs, ship.length_m, margins),
            synchronous_rolling=synchronous_rolling(speed, alpha, tw, roll, margins),
            parametric_rolling=parametric_rolling(speed, alpha, tw, roll, margins),
            encounter_period_s=encounter_period_s(tw, speed, alpha))


@dataclass(frozen=True)
class LegAssessment:
    """
    The circular applied to each leg of a route (N legs), judged at its midpoint and mid-time.

    ``encounter_deg`` α, ``speed_kn`` the speed through the water, ``hs_m`` and
    ``wave_period_s`` (NaN without a period in the forecast: no verdict on
    the criteria that need it), ``assessment`` the :class:`Assessment`.
    """

    encounter_deg: np.ndarray
    speed_kn: np.ndarray
    hs_m: np.ndarray
    wave_period_s: np.ndarray
    assessment: Assessment

    def legs_with(self, phenomenon):
        """Return the indices of the legs where ``phenomenon`` (one of PHENOMENA) may occur."""
        if phenomenon not in PHENOMENA:
            raise ValueError(f'phenomenon must be one of {list(PHENOMENA)}, got {phenomenon!r}')
        return np.flatnonzero(getattr(self.assessment, phenomenon))


def assess_route(sea, route, ship, margins=Margins(), scheduled=True):
    """
    Return the :class:`LegAssessment` of a route sailed through ``sea`` (warn, don't steer).

    ``sea`` the medium the route was planned in (``made_good`` and
    ``waves.sample``); ``route`` a :class:`~ship_routing.solve.route.Route`
    (its ``heading``, ``course``, ``eta_s`` after ``departure_time_s``);
    ``ship`` :class:`ShipParticulars`.  Each leg is judged at its midpoint at
    the mid-time of its sailing, on the heading the sea gives for its
    course there, at the speed the sea gives there — or, for a voyage sailed
    on a speed schedule (a ship file's route: ``route.water_speed_ms`` per
    leg), at the schedule's speed and heading, the ones the ship sails
    (``scheduled`` False: the sea's, e.g. to judge what full power would
    meet).  Without waves, nothing may occur (all False).
    """
    from ship_routing.units import ms_to_kn
    xy = np.asarray(route.xy, dtype=float)
    mid = 0.5 * (xy[1:] + xy[:-1])
    eta = np.asarray(route.eta_s, dtype=float)
    t = float(route.departure_time_s) + 0.5 * (eta[1:] + eta[:-1])
    course = np.arctan2(xy[1:, 1] - xy[:-1, 1], xy[1:, 0] - xy[:-1, 0])
    mg = sea.made_good(mid[:, 0], mid[:, 1], course, t)
    speed_kn = np.asarray(ms_to_kn(np.asarray(mg.water_speed, dtype=float)), dtype=float)
    heading = np.asarray(mg.heading, dtype=float)
    schedule = getattr(route, 'water_speed_ms', None) if scheduled else None
    if schedule is not None:
        speed_kn = np.asarray(ms_to_kn(np.asarray(schedule, dtype=float)), dtype=float)
        heading = np.asarray(route.heading, dtype=float)[:-1]
    waves = getattr(sea, 'waves', None)
    n = mid.shape[0]
    if waves is None:
        nan = np.full(n, np.nan)
        return LegAssessment(np.full(n, np.nan), speed_kn, nan, nan,
                             assess(speed_kn, 0.0, nan, nan, ship, margins))
    times = getattr(waves, 't', None)
    if times is not None:
        t = np.clip(t, times[0], times[-1])     # the Sea holds the first and last slabs
    sample = waves.sample(mid[:, 0], mid[:, 1], t)
    hs = np.asarray(sample.hs, dtype=float)
    tw = np.full(n, np.nan) if sample.tp is None else np.asarray(sample.tp, dtype=float)
    alpha = encounter_angle_deg(heading, sample.dir_x, sample.dir_y)
    return LegAssessment(alpha, speed_kn, hs, tw, assess(speed_kn, alpha, tw, hs, ship,
                                                         margins))

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Added resistance of wind on the hull and superstructure by Blendermann's coefficients.

Blendermann (1994), *Parameter identification of wind loads on ships*,
J. Wind Eng. Ind. Aerodyn. 51, 339–351, fits the longitudinal wind-force
coefficient of merchant ships against the apparent wind angle γ (0 = wind
from ahead) as

    ``C_X(γ) = −CD_l,AF(γ)·cos γ / (1 − ½δ·(1 − CD_l/CD_t)·sin²(2γ))``,
    ``CD_l = CD_l,AF·A_F/A_L``,

with, per ship type, the head-wind and stern-wind longitudinal coefficients
CD_l,AF(0), CD_l,AF(π) (on the frontal area A_F), the transverse coefficient
CD_t (on the lateral area A_L) and the cross-force parameter δ: his table 2,
as reprinted by Fossen (2021), *Handbook of Marine Craft Hydrodynamics and
Motion Control*, 2nd ed., §10.1.2 (:data:`BLENDERMANN`).

The wind force along the ship is ``X = ½ρ_a·C_X(γ)·A_F·V_r²`` with V_r the
apparent wind speed.  The speed–power table, corrected to no wind by ISO
15016 / ITTC 7.5-04-01-01.1, still holds the air drag of the ship's own
motion in still air (the ITTC correction subtracts it: ``R_AA = ½ρ_a·A_F·
(C(γ)·V_r² − C(0)·V²)``), so the *added* resistance here is that
difference: zero in still air, negative (a push) when a following wind
outruns the ship.  ρ_a = 1.225 kg/m³, the ISO standard atmosphere at sea
level (15 °C; the ITTC takes ρ_a from the air temperature and pressure
measured on trial).  Wind speed is taken at the height the forecast gives
it (10 m); no height correction is made.  The formula holds at every
apparent angle; outside it only a ship type not in the table, areas not
> 0 (or ``A_L < A_F``) and a negative or infinite wind speed are refused.

Sources checked (Blendermann's paper was not at hand): the table and
``C_X`` as Fossen (2021) reprints them, in his Marine Systems Simulator
(MSS, ``blendermann94.m``), and a second, independent implementation's
table of all 17 types: the nine merchant rows here agree with both in
every entry.  The tests check each entry and ``C_X`` worked by hand at the
bow and stern quarters.
"""

import collections

import numpy as np

from ship_routing.validation import positive

#: Air density (kg/m³): ISO standard atmosphere at sea level, 15 °C.
RHO_AIR = 1.225

#: Blendermann (1994) table 2 (Fossen 2021 §10.1.2): CD_t, CD_l,AF(0), CD_l,AF(π), δ.
BlendermannType = collections.namedtuple('BlendermannType', ['cd_t', 'cd_l_bow', 'cd_l_stern',
                                                             'delta'])
BLENDERMANN = {
    'car_carrier': BlendermannType(0.95, 0.55, 0.60, 0.80),
    'cargo_loaded': BlendermannType(0.85, 0.65, 0.55, 0.40),
    'cargo_container_on_deck': BlendermannType(0.85, 0.55, 0.50, 0.40),
    'container_loaded': BlendermannType(0.90, 0.55, 0.55, 0.40),
    'ferry': BlendermannType(0.90, 0.45, 0.50, 0.80),
    'lng_tanker': BlendermannType(0.70, 0.60, 0.65, 0.50),
    'passenger_liner': BlendermannType(0.90, 0.40, 0.40, 0.80),
    'tanker_loaded': BlendermannType(0.70, 0.90, 0.55, 0.40),
    'tanker_ballast': BlendermannType(0.70, 0.75, 0.55, 0.40),
}


def apparent_wind(speed_ms, wind_speed_ms, rel_wind_rad):
    """
    Return (V_r m/s, γ rad in [0, π]): the apparent wind of a ship sailing at ``speed_ms``.

    ``rel_wind_rad`` is the direction the true wind comes *from* relative to
    the bow (0 head wind, π following wind), ``wind_speed_ms`` its speed.
    The air meets the ship at ``(U·cos β + V, U·sin β)`` (ahead, abeam).
    """
    v = np.asarray(speed_ms, dtype=float)
    u = np.asarray(wind_speed_ms, dtype=float)
    beta = np.asarray(rel_wind_rad, dtype=float)
    ahead = u * np.cos(beta) + v
    abeam = np.abs(u * np.sin(beta))
    return np.hypot(ahead, abeam), np.arctan2(abeam, ahead)


def checked_wind_speed(wind_speed_ms):
    """Return the wind speeds as an array; a negative or infinite one refused (NaN passes)."""
    u = np.asarray(wind_speed_ms, dtype=float)
    bad = ~(u >= 0.0) & ~np.isnan(u)
    if bad.any() or np.isinf(u).any():
        raise ValueError(f'wind_speed_ms must be finite and >= 0, got '
                         f'{float(u[bad | np.isinf(u)].flat[0])!r}')
    return u


class BlendermannWind:
    """
    Wind added resistance (N) of a ship type by Blendermann (1994) (module notes).

    ``ship_type`` one of :data:`BLENDERMANN`; ``frontal_area_m2`` A_F and
    ``lateral_area_m2`` A_L, the projected areas above the waterline.
    """

    def __init__(self, ship_type, frontal_area_m2, lateral_area_m2):
        try:
            self.coefficients = BLENDERMANN[ship_type]
        except (KeyError, TypeError):
            raise ValueError(f'ship_type must be one of {sorted(BLENDERMANN)}, '
                             f'got {ship_type!r}') from None
        self.ship_type = ship_type
        self.frontal_area_m2 = positive('frontal_area_m2', frontal_area_m2)
        self.lateral_area_m2 = positive('lateral_area_m2', lateral_area_m2)
        if self.lateral_area_m2 < self.frontal_area_m2:
            raise ValueError(f'lateral_area_m2 must be >= frontal_area_m2 = '
                             f'{self.frontal_area_m2!r}, got {lateral_area_m2!r}')

    def __repr__(self):
        return (f'BlendermannWind({self.ship_type!r}, frontal_area_m2={self.frontal_area_m2!r}, '
                f'lateral_area_m2={self.lateral_area_m2!r})')

    def resistance_coefficient(self, gamma_rad):
        """Return −C_X(γ): the resistance coefficient on A_F (positive in a head wind)."""
        gamma = np.abs(np.asarray(gamma_rad, dtype=float))
        c = self.coefficients
        cd_l_af = np.where(gamma <= 0.5 * np.pi, c.cd_l_bow, c.cd_l_stern)
        cd_l = cd_l_af * self.frontal_area_m2 / self.lateral_area_m2
        den = 1.0 - 0.5 * c.delta * (1.0 - cd_l / c.cd_t) * np.sin(2.0 * gamma) ** 2
        return cd_l_af * np.cos(gamma) / den

    def resistance_n(self, speed_ms, wind_speed_ms, rel_wind_rad):
        """
        Return the wind's added resistance ½ρ_a·A_F·(C(γ)·V_r² − C(0)·V²) in N.

        Zero with no wind; ``wind_speed_ms`` must be finite and >= 0.
        """
        u = checked_wind_speed(wind_speed_ms)
        v = np.asarray(speed_ms, dtype=float)
        vr, gamma = apparent_wind(v, u, rel_wind_rad)
        still = self.coefficients.cd_l_bow * v * v
        return 0.5 * RHO_AIR * self.frontal_area_m2 * (
            self.resistance_coefficient(gamma) * vr * vr - still)

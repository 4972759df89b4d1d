# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A ship that takes the wind, for the wind tests (issue #20).

:class:`WindPower` is :meth:`ShipPerformance.speed_through_water` at a fixed
power as a speed model with ``uses_wind`` (the Sea's five-argument
``speed``); it checks that the five arrays have one shape.
The ship file's own :class:`~ship_routing.sea.performance.PowerSetting`
takes the wind too (its compiled root).
"""

import numpy as np
from ship_routing.sea.performance import ShipPerformance
from ship_routing.sea.wind_resistance import BlendermannWind
from ship_routing.units import kn_to_ms

MCR = 30000.0
SFOC = 170.0
#: P = c·V³ every 0.05 kn from 10 to 25 kn, MCR at 25 kn.
CUBE_TABLE = [[round(float(v), 2), MCR * (float(v) / 25.0) ** 3]
              for v in np.arange(10.0, 25.001, 0.05)]
#: Blendermann's loaded container ship with the KCS-like areas of examples/ship_kcs.yaml.
WIND = {'ship_type': 'container_loaded', 'frontal_area_m2': 740.0, 'lateral_area_m2': 3900.0}
#: The ship file of that ship: only wind (no waves model).
SHIP_FILE = {'name': 'cube with wind', 'length_m': 230.0, 'beam_m': 32.2, 'draught_m': 10.8,
             'block_coefficient': 0.651, 'mcr_kw': MCR, 'sfoc_g_per_kwh': SFOC, 'fuel': 'HFO',
             'propulsive_efficiency': 0.7, 'waves': 'none', 'wind': dict(WIND),
             'calm_power_kw': CUBE_TABLE}


def performance_with_wind():
    """Return the ShipPerformance of :data:`SHIP_FILE` (wind only)."""
    return ShipPerformance(CUBE_TABLE, MCR, SFOC, 'HFO', 0.7, kn_to_ms(10.0), kn_to_ms(25.0),
                           wind=BlendermannWind(**WIND))


class WindPower:
    """The speed through water at ``power_kw`` with the Sea's wind (``uses_wind``)."""

    uses_wind = True

    def __init__(self, perf, power_kw, tp_s=np.nan):
        self.perf = perf
        self.power_kw = float(power_kw)
        self.tp_s = tp_s
        self.calm_speed_ms = float(perf.speed_through_water(self.power_kw))
        self.calls = 0

    def speed(self, hs_m, rel, tp_s, wind_speed_ms, rel_wind_rad):
        """Return V (m/s) at the power in the sea given; the five arrays must share a shape."""
        shapes = {np.shape(a) for a in (hs_m, rel, tp_s, wind_speed_ms, rel_wind_rad)}
        assert len(shapes) == 1, shapes
        self.calls += 1
        return np.asarray(self.perf.speed_through_water(
            self.power_kw, hs_m, rel, self.tp_s, wind_speed_ms, rel_wind_rad), dtype=float)

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The voyage's wave period from the forecast's own (issue #20 item 4).

The added-resistance model (:mod:`ship_routing.sea.added_resistance`, ITTC
STAWAVE-2) needs the waves' peak period T_p.  Where the wave field carries a
period (``tp`` of a :class:`~ship_routing.sea.fields.WaveField`: the peak
period of a file's ``perpw``/``pp1d``/``VTPK``, else its mean period
``mwp``/``VTM10``, :mod:`ship_routing.files.forecast`; a ``wave_field``
message's optional ``tp``), the voyage's period is taken from it rather than
from a key: the **median** of the field's period at ``SAMPLES`` points evenly
spaced on the chord from departure to arrival (the planners' great-circle
start), each at the time the ship passes it at ``speed_ms`` (its calm-water
speed at the power limit), times held within the forecast.  Cells without a
period (NaN: land, no data) are left out; a field without any is refused.

Neglected (said in the README): the period's change along the route and in
time — one period serves the whole voyage, as a ``wave_period_s`` key does.
"""

import math

import numpy as np

from ship_routing.validation import positive

#: Points on the chord where the period is sampled.
SAMPLES = 101


def voyage_period_s(waves, start_xy, goal_xy, departure_time_s, speed_ms, chart_scale=None):
    """
    Return the median wave period (s) along the chord at the ship's passing times (module notes).

    ``waves`` a wave field with ``tp`` (s); ``speed_ms`` the speed that times
    the chord (> 0); ``chart_scale`` the chart's scale factor (a field with
    ``sample(x, y)``, or None: chart metres are true metres).  Raises
    ValueError when the field has no period or none along the chord.
    """
    speed = positive('speed_ms', speed_ms)
    frac = np.linspace(0.0, 1.0, SAMPLES)
    x = start_xy[0] + frac * (goal_xy[0] - start_xy[0])
    y = start_xy[1] + frac * (goal_xy[1] - start_xy[1])
    step = math.hypot(goal_xy[0] - start_xy[0], goal_xy[1] - start_xy[1]) / (SAMPLES - 1)
    scale = np.ones(SAMPLES)
    if chart_scale is not None:
        scale = np.asarray(chart_scale.sample(x, y), dtype=float)
        scale = np.where(np.isfinite(scale) & (scale > 0.0), scale, 1.0)
    true_step = step / np.sqrt(scale[:-1] * scale[1:])      # chart length / k, per segment
    t = float(departure_time_s) + np.concatenate(([0.0], np.cumsum(true_step))) / speed
    times = getattr(waves, 't', None)
    if times is not None and np.ndim(times) == 1 and len(times) >= 1:
        t = np.clip(t, float(times[0]), float(times[-1]))
    tp = waves.sample(x, y, t).tp
    if tp is None:
        raise ValueError('the wave field has no period (tp): give ship.wave_period_s')
    tp = np.broadcast_to(np.asarray(tp, dtype=float), x.shape)
    good = tp[np.isfinite(tp) & (tp > 0.0)]
    if good.size == 0:
        raise ValueError('the wave field has no period (tp) along the chord from departure to '
                         'arrival: give ship.wave_period_s')
    return float(np.median(good))

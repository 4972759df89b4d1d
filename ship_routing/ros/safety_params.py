# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
The route planner's IMO MSC.1/Circ.1228 parameters (issue #21): rules, margins and the ship.

* ``safety.<phenomenon>`` — ``off``, ``warn`` (listed on ``/diagnostics``
  per waypoint) or ``avoid`` (a hard constraint of every solver: the ship
  slows or turns, :mod:`ship_routing.sea.imo_avoidance`), for each of
  :data:`~ship_routing.sea.adverse_weather.PHENOMENA`; ``safety.min_hs_m``.
* ``safety.<margin>`` — the circular's numbers and what its "nearly" means,
  the fields of :class:`~ship_routing.sea.adverse_weather.Margins` (the
  scenario's ``safety`` keys, same names and defaults).
* ``ship.length_m`` (any rule) and the natural roll period (the rolling
  rules): ``ship.roll_period_s`` measured, or estimated from ``ship.gm_m``,
  ``ship.beam_m``, ``ship.draught_m`` and ``ship.waterline_length_m`` (0:
  ``ship.length_m``) by the IS Code 2008 (resolution MSC.267(85)), Part A
  §2.3.4: ``T_R = 2·C·B/√GM``, ``C = 0.373 + 0.023·(B/d) − 0.043·(L_wl/100)``
  (:func:`~ship_routing.sea.adverse_weather.natural_roll_period_s`).  A
  measured period wins; giving both is refused (one would be ignored).

The length, beam and draught may instead come from a ship file's particulars
(``particulars``, a mapping such as :mod:`ship_routing.files.ship_file`'s
``length_m``, ``beam_m``, ``draught_m``): a parameter left at 0 takes the
file's value, a parameter that contradicts it is refused.

:func:`rules` builds the :class:`~ship_routing.sea.imo_avoidance.SafetyRules`
(None when every rule is off); :func:`check` says why values cannot be used.
"""

from ship_routing.ros import params as prm
from ship_routing.sea import adverse_weather as aw
from ship_routing.sea import imo_avoidance as imo

#: The circular's margins as parameters: name, description, range (Margins' fields).
_MARGINS = (
    ('surf_riding_factor', 'The 1.8 of surf-riding (§4.2.1): speed above factor·√L/cos(180° − α) '
     'kn.', 0.01, 10.0),
    ('surf_sector_deg', 'Half-width of the following sector of surf-riding about 180° (deg; '
     '45: 135°–225°).', 0.01, 90.0),
    ('high_wave_length_ratio', 'Successive high waves (§4.2.2.1): mean wave length above this '
     'times L.', 0.01, 10.0),
    ('high_wave_height_ratio', 'Successive high waves (§4.2.2.1): Hs above this times L.', 1e-4,
     1.0),
    ('synchronous', 'Synchronous rolling (§4.2.3.1): |T_E/T_R − 1| below this.', 1e-4, 1.0),
    ('parametric', 'Parametric rolling (§4.2.3.2): |T_E/(T_R/2) − 1| below this.', 1e-4, 1.0),
    ('parametric_sector_deg', 'Half-width of the head and following sectors in which '
     'parametric rolling is judged (deg).', 0.01, 90.0),
)
_DEFAULT = aw.Margins()

PARAMETERS = (
    prm.Spec('ship.length_m', 0.0, 'Length between perpendiculars (m; 0: not given, or the '
             "ship file's), needed by the safety.* rules.", 0.0, 1000.0),
    prm.Spec('ship.roll_period_s', 0.0, 'Natural roll period T_R (s; 0: not given), needed '
             'by safety.synchronous_rolling and safety.parametric_rolling; without it '
             'estimated from ship.gm_m, ship.beam_m and ship.draught_m (IS Code 2008 Part A '
             '2.3.4: T_R = 2·C·B/√GM).', 0.0, 200.0),
    prm.Spec('ship.gm_m', 0.0, 'Metacentric height GM corrected for free surface (m; 0: not '
             'given), to estimate ship.roll_period_s.', 0.0, 100.0),
    prm.Spec('ship.beam_m', 0.0, "Moulded beam B (m; 0: not given, or the ship file's), to "
             'estimate ship.roll_period_s.', 0.0, 200.0),
    prm.Spec('ship.waterline_length_m', 0.0, 'Waterline length L_wl (m; 0: ship.length_m), '
             'to estimate ship.roll_period_s.', 0.0, 1000.0),
    *(prm.Spec('safety.' + name, 'off', 'IMO MSC.1/Circ.1228: off, warn (listed on '
               '/diagnostics per waypoint) or avoid (never sailed: the ship slows or turns).',
               choices=imo.RULES) for name in aw.PHENOMENA),
    prm.Spec('safety.min_hs_m', 0.0, 'No safety.* rule at or below this significant wave '
             'height (m).', 0.0, 100.0),
    *(prm.Spec('safety.' + name, float(getattr(_DEFAULT, name)), text, lo, hi)
      for name, text, lo, hi in _MARGINS),
    prm.Spec('safety.high_wave_band', [float(v) for v in _DEFAULT.high_wave_band],
             'Successive high waves (§4.2.2.2): T_E/T_W inside (low, high).'),
)
#: The parameters this module reads (ship.draught_m is declared with the depth's).
NAMES = tuple(spec.name for spec in PARAMETERS) + ('ship.draught_m',)


def _particular(p, name, particulars):
    """Return ship.<name> (0: not given) merged with the ship file's value; ValueError."""
    given = float(p['ship.' + name])
    own = None if not particulars else particulars.get(name)
    if own is None:
        return given
    if given > 0.0 and abs(given - float(own)) > 1e-9 * max(1.0, abs(given)):
        raise ValueError(f"ship.{name} {given!r} contradicts the ship file's {name} "
                         f'{float(own)!r}: leave ship.{name} at 0')
    return float(own)


def roll_period_s(p, particulars=None):
    """
    Return the natural roll period (s) of the parameters, or 0 when neither way gives it.

    ``ship.roll_period_s`` when > 0 (then ``ship.gm_m`` must be 0), else the
    IS Code's estimate from GM, beam, draught and waterline length when GM
    is given (each of the others then required: ValueError names it).
    """
    measured, gm = float(p['ship.roll_period_s']), float(p['ship.gm_m'])
    if measured > 0.0:
        if gm > 0.0:
            raise ValueError(f'ship.roll_period_s {measured!r} and ship.gm_m {gm!r} are both '
                             'given: give one (the measured period, or GM to estimate it)')
        return measured
    if not gm > 0.0:
        return 0.0
    length = _particular(p, 'length_m', particulars)
    need = {'ship.beam_m': _particular(p, 'beam_m', particulars),
            'ship.draught_m': _particular(p, 'draught_m', particulars)}
    for name, value in need.items():
        if not value > 0.0:
            raise ValueError(f'{name} must be > 0 to estimate the roll period from ship.gm_m '
                             f'{gm!r}, got {value!r}')
    lwl = float(p['ship.waterline_length_m']) or length
    if not lwl > 0.0:
        raise ValueError('ship.waterline_length_m (or ship.length_m) must be > 0 to estimate '
                         f'the roll period from ship.gm_m {gm!r}, got {lwl!r}')
    try:
        return aw.natural_roll_period_s(gm, need['ship.beam_m'], need['ship.draught_m'], lwl)
    except ValueError as exc:
        raise ValueError(f'ship.gm_m: {exc}') from None


def margins(p):
    """Return the :class:`~ship_routing.sea.adverse_weather.Margins` of ``safety.*``."""
    values = {name: float(p['safety.' + name]) for name, *_ in _MARGINS}
    band = list(p['safety.high_wave_band'])
    if len(band) != 2:
        raise ValueError(f'safety.high_wave_band must be [low, high], got {band}')
    try:
        return aw.Margins(**values, high_wave_band=tuple(float(v) for v in band))
    except ValueError as exc:
        raise ValueError(f'safety.{exc}') from None


def rules(p, particulars=None):
    """
    Return the :class:`~ship_routing.sea.imo_avoidance.SafetyRules` of ``p``, or None.

    None when every ``safety.<phenomenon>`` is off.  ValueError names the
    parameter: ``ship.length_m`` is needed by any rule, a roll period
    (:func:`roll_period_s`) by the rolling ones.
    """
    chosen = margins(p)                 # checked even while every rule is off
    found = imo.rules_from_parameters(
        {name: p['safety.' + name] for name in aw.PHENOMENA},
        _particular(p, 'length_m', particulars), roll_period_s(p, particulars),
        p['safety.min_hs_m'])
    if found is None:
        return None
    return imo.SafetyRules(found.rules, found.ship, chosen, found.min_hs_m)


def check(p, particulars=None):
    """Return why the safety parameters of ``p`` cannot be used, or ''."""
    try:
        rules(p, particulars)
    except ValueError as err:
        return str(err)
    return ''

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
``ship-routing voyage``: a voyage sailed underway without ROS (issue #19 item 5, SPEC §10).

The ship sails the scenario's first plan in the solver's own simulator
(:mod:`ship_routing.solve.simulator`) through a *truth* sea, replanning as
the node does (:mod:`ship_routing.solve.underway`), and the report sets the
voyage against the same first plan sailed without replanning and against
the hindsight optimum (the route planned from the departure on the truth).

* The truth: ``--truth TRUTH.yaml`` (a scenario whose sea is the truth; its
  chart must be the scenario's), or ``--truth-waves``/``--truth-currents``
  (files replacing the scenario's sea), or by default the scenario's own
  sea (truth = forecast).
* The forecast: the scenario's sea is the issue in force from the
  departure; ``--reissue FILE.yaml ...`` are the later issues, the k-th
  valid from the departure + k × ``--forecast-cycle-h`` (the same chart
  again; only their sea is used).  Times of gridded forecasts are put on
  the scenario's clock by their reference times.

Reports are nautical (n mi, h, min, degrees, UTC); ``--json`` has stable
keys (:data:`VOYAGE_KEYS`).  Exit code 0 when the ship arrived, 1 when it
did not, 2 on bad input.
"""

import argparse
import math
import textwrap

from ship_routing import units
from ship_routing.files.report import format_table, to_json

#: Keys of ``voyage --json``, in order.
VOYAGE_KEYS = ('scenario', 'truth', 'departure_utc', 'arrival_utc', 'arrived',
               'planned_time_h', 'sailed_time_h', 'no_replan_time_h', 'hindsight_time_h',
               'lost_h', 'recovered_h', 'recovered_fraction', 'arrival_error_nm',
               'no_replan_arrival_error_nm', 'replans', 'switches', 'replan_log',
               'first_route', 'sailed_track', 'hindsight_route', 'settings', 'plot',
               'message')
#: Keys of each ``replan_log`` entry.
REPLAN_KEYS = ('time_utc', 'elapsed_h', 'lat', 'lon', 'reasons', 'forecast', 'switched',
               'gain_min', 'current_time_to_go_h', 'new_time_to_go_h', 'global_search',
               'message')


def _same_chart(base, other, label):
    a, b = base.chart, other.chart
    keys = ('lat0_deg', 'lon0_deg', 'lat1_deg', 'lat2_deg', 'earth')
    if any(getattr(a, k) != getattr(b, k) for k in keys):
        raise ValueError("%s must lie on the scenario's chart (%s), got %s: give it the same "
                         'from, to and chart' % (label, a, b))


def _clock(sc):
    """Return the UTC time of second 0 of a scenario's clock."""
    return sc.reference_utc if sc.reference_utc is not None else sc.departure_utc


def _on_clock(base, sc):
    """Return ``(waves, currents)`` of ``sc`` on ``base``'s clock."""
    from ship_routing.solve import pipeline
    shift = (_clock(sc) - _clock(base)).total_seconds()
    out = []
    for field in (sc.waves, sc.currents):
        if field is not None and len(getattr(field, 't', ())) > 1 and shift:
            field = pipeline.shift_times(field, shift)
        out.append(field)
    return tuple(out)


def build_voyage(args):
    """Return what the loop needs from the command line: scenario, issues, truth, ship, etc."""
    from ship_routing.files import scenario as scn
    from ship_routing.solve import pipeline
    from ship_routing.solve import simulator as sim
    from ship_routing.solve import underway as uw
    if args.truth and (args.truth_waves or args.truth_currents):
        raise ValueError('give --truth or --truth-waves/--truth-currents, not both')
    sc = scn.load_scenario(args.scenario)
    if sc.wind is not None:
        # The voyage's replanning and its simulated ship carry waves and currents only.
        raise ValueError('sea.wind is not simulated by ship-routing voyage (waves and currents '
                         'only), got sea.wind in %s: use ship-routing plan' % args.scenario)
    if args.truth:
        truth = scn.load_scenario(args.truth)
        _same_chart(sc, truth, '--truth %s' % args.truth)
        truth_name = args.truth
    elif args.truth_waves or args.truth_currents:
        truth = scn.load_scenario(args.scenario, waves=args.truth_waves,
                                  currents=args.truth_currents)
        truth_name = ' '.join(p for p in (args.truth_waves, args.truth_currents) if p)
    else:
        truth, truth_name = sc, 'the forecast (truth = forecast)'
    t0 = sc.departure_time_s
    issues = [uw.ForecastIssue(t0, sc.waves, sc.currents, args.scenario)]
    for k, path in enumerate(args.reissue or (), start=1):
        other = scn.load_scenario(path)
        _same_chart(sc, other, '--reissue %s' % path)
        waves, currents = _on_clock(sc, other)
        issues.append(uw.ForecastIssue(t0 + k * units.h_to_s(args.forecast_cycle_h), waves,
                                       currents, path))
    settings = pipeline.Settings(case=sc.case, method=sc.method, spacing_m=sc.spacing_m,
                                 min_speed_ms=sc.min_speed_ms)
    planner = uw.Planner(sc.ship, sc.goal_xy, settings, land=sc.land,
                         chart_scale=sc.chart_scale)
    hindsight = uw.Planner(sc.ship, sc.goal_xy, settings, land=truth.land,
                           chart_scale=sc.chart_scale)
    waves, currents = _on_clock(sc, truth)
    ship = sim.ShipSimulator(sc.ship, waves, currents, truth.land, chart_scale=sc.chart_scale,
                             min_speed_ms=sc.min_speed_ms,
                             heading_time_constant_s=args.heading_time_constant_s)
    truth_issue = uw.ForecastIssue(t0, waves, currents, truth_name)
    underway = uw.UnderwaySettings.nautical(
        replan_period_h=args.replan_every_h, max_cross_track_nm=args.max_cross_track_nm,
        max_eta_drift_min=args.max_eta_drift_min, min_gain_min=args.min_gain_min,
        min_interval_min=args.min_interval_min)
    return sc, truth, truth_name, planner, hindsight, issues, truth_issue, ship, underway


def _hours(seconds):
    return None if seconds is None or not math.isfinite(seconds) else seconds / 3600.0


def _nm(metres):
    return None if not math.isfinite(metres) else units.m_to_nm(metres)


def _lat_lon(sc, xy):
    lat, lon = sc.chart.to_geographic(xy[:, 0], xy[:, 1])
    return [[round(float(a), 5), round(float(o), 5)] for a, o in zip(lat, lon)]


def voyage_summary(args, sc, truth_name, c, underway, plot=None):
    """Return the report of a :class:`~ship_routing.solve.simulator.Comparison` (plain JSON)."""
    import datetime as dt
    import numpy as np
    from ship_routing.files.export import iso_utc
    r = c.replanned

    def utc(t_s):
        return iso_utc(sc.departure_utc + dt.timedelta(seconds=t_s - sc.departure_time_s))

    log = []
    for p in r.replans:
        lat, lon = sc.chart.to_geographic(*p.xy)
        log.append(dict(zip(REPLAN_KEYS, (
            utc(p.time_s), (p.time_s - r.departure_time_s) / 3600.0, float(lat), float(lon),
            list(p.reasons), p.forecast, p.switched,
            p.gain_s / 60.0 if math.isfinite(p.gain_s) else None,
            _hours(p.current_time_to_go_s), _hours(p.new_time_to_go_s), p.global_search,
            p.message))))
    hourly = np.unique(np.concatenate((
        np.searchsorted(r.track_t_s, r.track_t_s[0] + 3600.0 * np.arange(
            0.0, (r.track_t_s[-1] - r.track_t_s[0]) / 3600.0 + 1.0)),
        [r.track_t_s.size - 1])))
    hourly = hourly[hourly < r.track_t_s.size]
    track = [[a, o, round((r.track_t_s[i] - r.track_t_s[0]) / 3600.0, 4)]
             for (a, o), i in zip(_lat_lon(sc, r.track_xy[hourly]), hourly)]
    fraction = c.recovered_fraction
    values = (
        sc.name, truth_name, iso_utc(sc.departure_utc),
        utc(r.arrival_time_s) if r.arrived else None, r.arrived,
        _hours(r.planned_time_s), _hours(r.sailed_time_s), _hours(c.no_replan.sailed_time_s),
        _hours(float(c.hindsight.travel_time_s)), _hours(c.lost_s), _hours(c.recovered_s),
        fraction if math.isfinite(fraction) else None, _nm(r.arrival_error_m),
        _nm(c.no_replan.arrival_error_m), len(r.replans), r.switches, log,
        _lat_lon(sc, np.asarray(r.first_route.xy)), track,
        _lat_lon(sc, np.asarray(c.hindsight.xy)) if c.hindsight.feasible else None,
        {'replan_every_h': args.replan_every_h, 'forecast_cycle_h': args.forecast_cycle_h,
         'max_cross_track_nm': args.max_cross_track_nm,
         'max_eta_drift_min': args.max_eta_drift_min, 'min_gain_min': args.min_gain_min,
         'min_interval_min': args.min_interval_min,
         'fix_period_min': args.fix_period_min, 'issues': 1 + len(args.reissue or ())},
        plot, r.message)
    return dict(zip(VOYAGE_KEYS, values))


def _text(s):
    def h(value):
        return '—' if value is None else '%.2f h' % value

    lines = ['%s: voyage sailed underway through %s' % (s['scenario'], s['truth']),
             'Departure %s   arrival %s' % (s['departure_utc'], s['arrival_utc'] or '—'),
             '  first plan (ETA)        %s' % h(s['planned_time_h']),
             '  sailed, replanning      %s   arrival error %s' % (
                 h(s['sailed_time_h']), '—' if s['arrival_error_nm'] is None
                 else '%.2f n mi' % s['arrival_error_nm']),
             '  sailed, no replanning   %s' % h(s['no_replan_time_h']),
             '  hindsight optimum       %s' % h(s['hindsight_time_h']),
             '  replans %d, switches %d' % (s['replans'], s['switches'])]
    if s['recovered_fraction'] is not None:
        lines.append('  recovered %.2f h of the %.2f h lost without replanning (%.0f %%)' % (
            s['recovered_h'], s['lost_h'], 100.0 * s['recovered_fraction']))
    rows = [{'time': e['time_utc'], 'elapsed': e['elapsed_h'], 'why': ','.join(e['reasons']),
             'switched': 'yes' if e['switched'] else 'no',
             'gain': '—' if e['gain_min'] is None else '%.1f' % e['gain_min']}
            for e in s['replan_log'] if e['switched'] or e['reasons'] != ['period']]
    if rows:
        lines += ['', 'Replans other than by the period alone:',
                  format_table(rows, (('time', 'time (UTC)', 's'), ('elapsed', 'elapsed h', '.1f'),
                                      ('why', 'why', 's'), ('switched', 'switched', 's'),
                                      ('gain', 'gain min', 's'))).rstrip('\n')]
    if s['message'] and s['message'] != 'arrived':
        lines.append('Note: %s' % s['message'])
    return '\n'.join(lines) + '\n'


def cmd_voyage(args, out):
    """Sail the voyage of a scenario underway and report it (exit 0 arrived, 1 not)."""
    from ship_routing.solve import simulator as sim
    if args.plot:
        from ship_routing.files import plotting
        plotting.require_coastline()
    sc, truth, truth_name, planner, hindsight, issues, truth_issue, ship, underway = \
        build_voyage(args)
    c = sim.compare_voyages(planner, issues, ship, truth_issue, sc.start_xy,
                            sc.departure_time_s, underway, hindsight_planner=hindsight,
                            fix_period_s=60.0 * args.fix_period_min)
    if args.plot:
        _plot(args.plot, sc, truth, c)
    summary = voyage_summary(args, sc, truth_name, c, underway, plot=args.plot)
    out.write(to_json(summary) + '\n' if args.json else _text(summary))
    return 0 if c.replanned.arrived else 1


def _plot(path, sc, truth, c):
    import numpy as np
    from ship_routing.files import plotting
    from ship_routing.files.export import iso_utc
    r = c.replanned
    pts = [np.asarray(r.first_route.xy), r.track_xy]
    if c.hindsight.feasible:
        pts.append(np.asarray(c.hindsight.xy))
    hind = np.asarray(c.hindsight.xy) if c.hindsight.feasible else r.track_xy[:1]
    title = '%s: sailed %.1f h, first plan %.1f h, hindsight %.1f h' % (
        sc.name, r.sailed_time_s / 3600.0, r.planned_time_s / 3600.0,
        float(c.hindsight.travel_time_s) / 3600.0)
    plotting.plot_voyage(truth.wave_field(np.vstack(pts), n=(241, 161)),
                         np.asarray(r.first_route.xy), r.track_xy, hind, path, title,
                         chart=sc.chart, wave_time_label=iso_utc(sc.departure_utc) + ' (truth)')


def _number(name, low, strict):
    def parse(text):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError('%s must be a number, got %r' % (name, text))
        if not math.isfinite(value) or value < low or (strict and value == low):
            raise argparse.ArgumentTypeError('%s must be %s %g, got %r' % (
                name, '>' if strict else '>=', low, text))
        return value
    return parse


def add_parser(sub):
    """Add the ``voyage`` subcommand to ``ship-routing``'s subparsers."""
    p = sub.add_parser(
        'voyage', help='sail a scenario underway in the simulator, replanning',
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description=textwrap.fill(
            "Sail the first plan of a scenario in the solver's simulator through a truth "
            'sea, replanning underway as the node does, and report the sailed time against '
            'the first plan, the same plan sailed without replanning and the hindsight '
            'optimum (the route planned from the departure on the truth).', 79),
        epilog='\n\n'.join(textwrap.fill(text, 79) for text in (
            '--json keys: ' + ', '.join(VOYAGE_KEYS) + '.',
            'Each of "replan_log": ' + ', '.join(REPLAN_KEYS) + '.',
            'Exit code 0 when the ship arrived, 1 when not, 2 on bad input.')))
    p.add_argument('scenario', metavar='SCENARIO.yaml', help='the scenario (its sea: the '
                   'forecast issued at the departure)')
    p.add_argument('--truth', metavar='TRUTH.yaml',
                   help='a scenario whose sea (waves, currents, land) is the truth, on the '
                        'same chart (default: truth = forecast)')
    p.add_argument('--truth-waves', metavar='FILE.grib2', help='a GRIB2 wave file: the truth')
    p.add_argument('--truth-currents', metavar='FILE.nc', help='a NetCDF current file: the '
                   'truth')
    p.add_argument('--reissue', nargs='+', metavar='FILE.yaml',
                   help='later forecast issues (scenarios on the same chart; their sea), the '
                        'k-th valid from the departure + k x --forecast-cycle-h')
    p.add_argument('--forecast-cycle-h', type=_number('--forecast-cycle-h', 0.0, True),
                   default=6.0, help='hours between forecast issues (default 6)')
    p.add_argument('--replan-every-h', type=_number('--replan-every-h', 0.0, True),
                   default=6.0, help='replan period of voyage time, h (default 6)')
    p.add_argument('--max-cross-track-nm', type=_number('--max-cross-track-nm', 0.0, True),
                   default=10.0, help='replan above this cross-track error, n mi (default 10)')
    p.add_argument('--max-eta-drift-min', type=_number('--max-eta-drift-min', 0.0, True),
                   default=60.0, help='replan when the ETA drifts by more, min (default 60)')
    p.add_argument('--min-gain-min', type=_number('--min-gain-min', 0.0, False), default=15.0,
                   help='switch only to a route faster by more than this, min (default 15)')
    p.add_argument('--min-interval-min', type=_number('--min-interval-min', 0.0, True),
                   default=60.0, help='a lasting cross-track error, ETA drift or unnavigable '
                   'route replans at most this often, min (default 60)')
    p.add_argument('--fix-period-min', type=_number('--fix-period-min', 0.0, True),
                   default=10.0, help='minutes between fixes (default 10)')
    p.add_argument('--heading-time-constant-s',
                   type=_number('--heading-time-constant-s', 0.0, False), default=0.0,
                   help="the ship's first-order heading response, s (default 0: at once)")
    p.add_argument('--plot', metavar='FILE.png',
                   help='draw the first plan, the sailed track and the hindsight route over '
                        "the truth's wave height at the departure")
    p.add_argument('--json', action='store_true', help='print JSON instead of a report')
    p.set_defaults(func=cmd_voyage)

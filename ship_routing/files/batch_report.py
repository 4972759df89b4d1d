# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Pictures of departure sweeps and ensembles (issue #10; matplotlib, Agg backend).

:func:`plot_sweep` draws a sweep report (``ship-routing sweep --json``
layout) against departure time; :func:`plot_ensemble` the member routes and
the recommended one over the members' mean significant wave height, on the
earth (shipped coastline and graticule, as
:func:`ship_routing.files.plotting.plot_route`).
"""

import numpy as np

from ship_routing import units
from ship_routing.files import plotting

#: Colours of the routes that are not recommended (the recommended one is red).
ROUTE_COLOURS = ('tab:blue', 'tab:orange', 'tab:green', 'tab:purple', 'tab:brown', 'tab:pink',
                 'tab:gray', 'tab:olive', 'tab:cyan')


def _utc(text):
    """Return a naive UTC datetime of ISO text (matplotlib's date axis), None for None."""
    from ship_routing.files.export import parse_utc
    return None if text is None else parse_utc(text).replace(tzinfo=None)


def plot_sweep(summary, path):
    """
    Draw travel time (and the great circle's) and arrival against departure; return ``path``.

    ``summary`` is the sweep report (keys ``departures`` with
    ``departure_utc``, ``arrival_utc``, ``travel_time_h``,
    ``great_circle_time_h``, ``best``); the best departure is starred.
    """
    import matplotlib.dates as mdates
    plt = plotting._pyplot()
    rows = summary['departures']
    dep = [_utc(r['departure_utc']) for r in rows]
    planned = [k for k, r in enumerate(rows) if r['travel_time_h'] is not None]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 7), dpi=110, sharex=True)
    top.plot([dep[k] for k in planned], [rows[k]['travel_time_h'] for k in planned], '-o',
             color='tab:red', ms=3, label='minimum-time route')
    gc = [k for k in planned if rows[k]['great_circle_time_h'] is not None]
    if gc:
        top.plot([dep[k] for k in gc], [rows[k]['great_circle_time_h'] for k in gc], '--',
                 color='k', lw=1.0, label='great circle')
    bottom.plot([dep[k] for k in planned], [_utc(rows[k]['arrival_utc']) for k in planned],
                '-o', color='tab:blue', ms=3, label='arrival')
    best = summary.get('best_index')
    if best is not None:
        b = rows[best]
        top.plot([dep[best]], [b['travel_time_h']], '*', color='gold', mec='k', ms=16,
                 label='best departure %s' % b['departure_utc'], zorder=5)
        bottom.plot([dep[best]], [_utc(b['arrival_utc'])], '*', color='gold', mec='k', ms=16,
                    zorder=5)
    failed = [k for k in range(len(rows)) if k not in planned]
    for k in failed:
        top.axvline(dep[k], color='0.6', lw=0.8, ls=':')
    top.set_ylabel('travel time (h)')
    bottom.set_ylabel('arrival (UTC)')
    bottom.set_xlabel('departure (UTC)')
    for ax in (top, bottom):
        ax.grid(True, lw=0.4, alpha=0.6)
        ax.xaxis.set_major_formatter(mdates.DateFormatter('%d %b\n%H%MZ'))
    bottom.yaxis.set_major_formatter(mdates.DateFormatter('%d %b %H%MZ'))
    top.legend(loc='best', fontsize=8)
    top.set_title('%s: departures every %g h%s' % (
        summary['scenario'], summary['every_h'],
        '' if not failed else ' (dotted: not planned)'))
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def mean_wave_height(members, x, y, times_s):
    """
    Return the mean significant wave height (m) over members and times on the grid (ny, nx).

    ``members`` name -> :class:`~ship_routing.batch.SeaFields`; ``times_s``
    on their common clock (clipped to each forecast's valid times).  A cell
    outside a member's grid, or without data, is NaN.
    """
    gx, gy = np.meshgrid(x, y)
    total = np.zeros(gx.shape)
    count = 0
    for fields in members.values():
        waves = fields.waves
        for t in times_s:
            hs = np.full(gx.shape, np.nan)
            inside = (np.asarray(waves.contains(gx, gy), dtype=bool)
                      if hasattr(waves, 'contains') else np.ones(gx.shape, dtype=bool))
            valid = getattr(waves, 't', None)
            tt = float(np.clip(t, valid[0], valid[-1])) if valid is not None else float(t)
            if inside.any():
                hs[inside] = waves.sample(gx[inside], gy[inside], tt).hs
            total = total + hs
            count += 1
    return total / max(count, 1)


def ensemble_title(name, departure_utc, result):
    """Return the title of an ensemble's picture: the scenario, departure and its criterion."""
    return '%s, departure %s: %s route by least %s' % (name, departure_utc, result.recommended,
                                                       result.criterion)


def plot_ensemble(scenario, members, result, departure_s, path, title=None, n=(201, 121)):
    """
    Draw every member route and the recommended one over the mean wave height; return ``path``.

    ``scenario`` gives the chart (the picture is on the earth when it has
    one); ``members`` name -> SeaFields; ``result`` a
    :class:`~ship_routing.batch.Ensemble`.  The wave height is the mean over
    the members and over the recommended route's voyage (five times from
    departure to arrival), shaded in feet as the other pictures.
    """
    routes = {name: o.route for name, o in result.outcomes.items() if o.route is not None}
    xy = np.vstack([r.xy for r in routes.values()] + [scenario.great_circle_xy()])
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    margin = max(units.nm_to_m(100.0), float(np.max(hi - lo)) / 6.0)
    x = np.linspace(lo[0] - margin, hi[0] + margin, n[0])
    y = np.linspace(lo[1] - margin, hi[1] + margin, n[1])
    best = routes[result.recommended]
    times = departure_s + np.linspace(0.0, float(best.travel_time_s), 5)
    hs = mean_wave_height(members, x, y, times)
    chart = getattr(scenario, 'chart', None)
    if chart is not None:
        plotting.require_coastline()
    plt = plotting._pyplot()
    x_nm, y_nm = units.m_to_nm(x), units.m_to_nm(y)
    ratio = (y_nm[-1] - y_nm[0]) / max(1e-9, x_nm[-1] - x_nm[0])
    fig, ax = plt.subplots(figsize=(12, min(9.0, max(4.0, 10.0 * ratio + 1.2))), dpi=110)
    hs_ft = units.m_to_ft(hs)
    top = float(np.nanmax(hs_ft)) if np.isfinite(hs_ft).any() else 1.0
    mesh = ax.pcolormesh(x_nm, y_nm, hs_ft, shading='auto', cmap='Blues', vmin=0.0,
                         vmax=max(1.0, top))
    fig.colorbar(mesh, ax=ax, pad=0.01, shrink=0.9,
                 label='significant wave height (ft), mean of %d members over the voyage'
                 % len(members))
    if chart is not None:
        plotting._draw_earth(ax, chart, (x_nm[0], x_nm[-1], y_nm[0], y_nm[-1]))
    gc = units.m_to_nm(scenario.great_circle_xy())
    ax.plot(gc[:, 0], gc[:, 1], '--', color='k', lw=1.0, label='great circle', zorder=5)
    others = [name for name in routes if name != result.recommended]
    for k, name in enumerate(others):
        r = units.m_to_nm(routes[name].xy)
        ax.plot(r[:, 0], r[:, 1], '-', color=ROUTE_COLOURS[k % len(ROUTE_COLOURS)], lw=1.1,
                label='route of %s' % name, zorder=6)
    r = units.m_to_nm(best.xy)
    ax.plot(r[:, 0], r[:, 1], '-o', color='tab:red', lw=2.4, ms=2.5, zorder=7,
            label='recommended: %s (least %s)' % (result.recommended, result.criterion))
    return plotting.finish_map(plt, fig, ax, chart, x_nm, y_nm, title, path)


__all__ = ['ensemble_title', 'mean_wave_height', 'plot_ensemble', 'plot_sweep']

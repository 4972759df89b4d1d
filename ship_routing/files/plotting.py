# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Pictures of routes over the sea state (matplotlib, Agg backend).

Axes are chart coordinates in nautical miles; wave height is drawn in feet
as the thesis did, with arrows showing the direction the waves travel.
"""

import matplotlib
import numpy as np

from ship_routing import units


def _pyplot():
    """Return pyplot on the file-only Agg backend (no screen is assumed)."""
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _draw_waves(ax, waves, x_nm, y_nm, arrows=(24, 12)):
    """Shade wave height (ft) and draw travel-direction arrows on ``ax``."""
    gx, gy = np.meshgrid(units.nm_to_m(x_nm), units.nm_to_m(y_nm))
    sample = waves.sample(gx, gy, 0.0)
    hs_ft = units.m_to_ft(sample.hs)
    mesh = ax.pcolormesh(x_nm, y_nm, hs_ft, shading='auto', cmap='Blues',
                         vmin=0.0, vmax=max(1.0, float(np.nanmax(hs_ft))))
    step_x = max(1, len(x_nm) // arrows[0])
    step_y = max(1, len(y_nm) // arrows[1])
    sl = (slice(None, None, step_y), slice(None, None, step_x))
    ax.quiver(x_nm[::step_x], y_nm[::step_y], sample.dir_x[sl], sample.dir_y[sl],
              color='0.35', scale=40, width=0.0015, headwidth=4)
    return mesh


def plot_hamilton(solved, case, path, y_half_width_nm=600.0):
    """
    Draw the Hamilton sea of the largest Hmax with every solved track.

    ``solved`` is a sequence of ``(hmax_ft, sea, route)``.  The great circle
    is the dashed line y = 0; each minimum-time track is labelled with its
    Hmax and time saved.
    """
    plt = _pyplot()
    hmax_top, sea_top, _ = max(solved, key=lambda item: item[0])
    fig, ax = plt.subplots(figsize=(12, 5.2), dpi=110)
    x_nm = np.linspace(0.0, 4800.0, 241)
    y_nm = np.linspace(-y_half_width_nm, y_half_width_nm, 121)
    mesh = _draw_waves(ax, sea_top.waves, x_nm, y_nm)
    fig.colorbar(mesh, ax=ax, label='wave height at Hmax = %g ft (ft)' % hmax_top, pad=0.01)
    ax.plot([0, 4800], [0, 0], '--', color='k', lw=1.2, label='great circle')
    colours = plt.cm.autumn(np.linspace(0.0, 0.8, max(1, len(solved))))
    for (hmax, _, route), colour in zip(solved, colours):
        saved_h = units.s_to_h(route.great_circle_time_s - route.travel_time_s)
        ax.plot(units.m_to_nm(route.xy[:, 0]), units.m_to_nm(route.xy[:, 1]), '-',
                color=colour, lw=1.8,
                label='Hmax %g ft: %.1f h, saves %.1f h'
                % (hmax, units.s_to_h(route.travel_time_s), saved_h))
    ax.set_xlim(0, 4800)
    ax.set_ylim(-y_half_width_nm, y_half_width_nm)
    ax.set_xlabel('along the great circle (n mi)')
    ax.set_ylabel('north of the great circle (n mi)')
    ax.set_title('Minimum-time tracks across the Hamilton benchmark sea, Case %d' % case)
    ax.legend(loc='upper left', fontsize=8, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def plot_route(waves, route_xy, great_circle_xy, path, title, currents=None, labels=None):
    """
    Draw one route and its great circle over a wave field (and current arrows).

    ``route_xy`` and ``great_circle_xy`` are (N, 2) chart metres; ``labels``
    optional ``(xy, text)`` pairs written beside waypoints.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(12, 5.2), dpi=110)
    x_nm = units.m_to_nm(np.linspace(waves.x[0], waves.x[-1], 241))
    y_nm = units.m_to_nm(np.linspace(waves.y[0], waves.y[-1], 121))
    mesh = _draw_waves(ax, waves, x_nm, y_nm)
    fig.colorbar(mesh, ax=ax, label='significant wave height (ft)', pad=0.01)
    if currents is not None:
        cx_nm, cy_nm = x_nm[6::12], y_nm[1::3]
        cx, cy = np.meshgrid(units.nm_to_m(cx_nm), units.nm_to_m(cy_nm))
        cur = currents.sample(cx, cy, 0.0)
        speed = np.hypot(cur.u, cur.v)
        keep = speed > 1e-3 * max(1e-9, float(speed.max()))
        gx, gy = np.meshgrid(cx_nm, cy_nm)
        ax.quiver(gx[keep], gy[keep], cur.u[keep], cur.v[keep], color='tab:green',
                  scale_units='width', scale=30.0, width=0.0022, label='current')
    gc = units.m_to_nm(np.asarray(great_circle_xy))
    rt = units.m_to_nm(np.asarray(route_xy))
    ax.plot(gc[:, 0], gc[:, 1], '--', color='k', lw=1.2, label='great circle')
    ax.plot(rt[:, 0], rt[:, 1], '-o', color='tab:red', lw=1.8, ms=2.5,
            label='minimum-time route')
    for xy, text in labels or ():
        ax.annotate(text, units.m_to_nm(np.asarray(xy)), fontsize=7, xytext=(3, 4),
                    textcoords='offset points')
    ax.set_xlim(x_nm[0], x_nm[-1])
    ax.set_ylim(y_nm[0], y_nm[-1])
    ax.set_xlabel('chart x, east (n mi)')
    ax.set_ylabel('chart y, north (n mi)')
    ax.set_title(title)
    ax.legend(loc='upper left', fontsize=8, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path

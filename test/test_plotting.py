# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Pictures on the earth: land from the shipped coastline, a graticule (issue #8 item 5)."""

import importlib.util

import matplotlib.colors
import matplotlib.image
import numpy as np
import pytest
from ship_routing import units
from ship_routing.files import plotting
from ship_routing.geo import coastline
from ship_routing.geo.chart import LambertChart
from ship_routing.sea.fields import WaveField


def _picture(tmp_path, chart):
    """Draw a route across the Bay of Biscay's mouth (land: Brittany and Spain)."""
    start = chart.to_chart(48.0, -8.0)
    goal = chart.to_chart(43.8, -3.0)
    x = np.linspace(start[0] - 3e5, goal[0] + 3e5, 40)
    y = np.linspace(goal[1] - 3e5, start[1] + 3e5, 30)
    hs = np.full((30, 40), 3.0)
    waves = WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs))
    route = np.array([start, goal])
    path = tmp_path / 'picture.png'
    plotting.plot_route(waves, route, route, path, 'test', chart=chart,
                        labels=[(route[0], 'WP0')], wave_time_label='2026-01-15T00:00:00Z')
    return path, waves


def test_a_picture_on_the_earth_shows_the_land_of_the_shipped_coastline(tmp_path):
    """The land colour covers about the land fraction of the drawn box (coastline raster)."""
    chart = LambertChart(46.0, -5.0)
    path, waves = _picture(tmp_path, chart)
    image = matplotlib.image.imread(path)[:, :, :3]
    land_rgb = np.array(matplotlib.colors.to_rgb(plotting.LAND_COLOUR))
    land_pixels = np.all(np.abs(image - land_rgb) < 0.02, axis=-1).sum()
    mask = coastline.builtin_land_mask(chart, np.linspace(waves.x[0], waves.x[-1], 120),
                                       np.linspace(waves.y[0], waves.y[-1], 90))
    assert 0.05 < mask.land.mean() < 0.6           # Brittany, Aquitaine and Cantabria
    # Pixels of the axes box: between a third and the whole of the figure's; land takes its
    # share of them, within a generous tolerance for the frame, labels and legend.
    share = land_pixels / image[..., 0].size
    assert 0.3 * mask.land.mean() < share < 1.0 * mask.land.mean()


def test_without_the_coastline_package_it_says_so(tmp_path, monkeypatch):
    """No global-land-mask: a CoastlineError naming the package, and no picture."""
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, 'find_spec',
                        lambda name, *a: None if name == 'global_land_mask' else real(name, *a))
    with pytest.raises(coastline.CoastlineError, match='global-land-mask'):
        _picture(tmp_path, LambertChart(46.0, -5.0))
    assert not (tmp_path / 'picture.png').exists()


def test_graticule_labels_and_spacing():
    """Labels as a navigator writes them; at most GRATICULE_LINES lines each way."""
    assert plotting._degrees_text(45.0, 'N', 'S') == '45°N'
    assert plotting._degrees_text(-10.0, 'N', 'S') == '10°S'
    assert plotting._degrees_text(-75.0, 'E', 'W') == '75°W'
    assert plotting._degrees_text(190.0, 'E', 'W') == '170°W'
    assert plotting._degrees_text(0.0, 'E', 'W') == '0°'
    assert plotting._graticule_step(8.0) == 1.0
    assert plotting._graticule_step(40.0) == 5.0
    assert plotting._graticule_step(70.0) == 10.0
    # Where a line crosses a level, linearly: y = 2x crosses x = 0.25 at y = 0.5.
    x = np.array([0.0, 0.5, 1.0])
    assert plotting._crossing(x, 2.0 * x, 0.25, 'x') == pytest.approx(0.5)
    assert plotting._crossing(x, 2.0 * x, 2.0, 'x') is None


def test_the_chart_only_picture_still_draws(tmp_path):
    """Without a chart (the demo's call) the picture is the chart in n mi, as before."""
    x = units.nm_to_m(np.linspace(0.0, 100.0, 11))
    y = units.nm_to_m(np.linspace(-50.0, 50.0, 11))
    hs = np.full((11, 11), 2.0)
    waves = WaveField(x, y, hs, np.ones_like(hs), np.zeros_like(hs))
    route = np.array([[0.0, 0.0], [x[-1], 0.0]])
    path = plotting.plot_route(waves, route, route, tmp_path / 'flat.png', 'flat')
    assert matplotlib.image.imread(path).shape[0] > 100

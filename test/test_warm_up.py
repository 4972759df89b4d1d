# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The install's warm-up: one plan from small forecast files with the coastline (issue 17)."""

import io
import os

from ship_routing import warm_up
from ship_routing.files import forecast_cache
from ship_routing.geo import land_raster


def test_the_warm_up_plans_builds_the_land_raster_and_leaves_no_forecast_entry(
        tmp_path, monkeypatch):
    monkeypatch.setenv(land_raster.CACHE_ENV, str(tmp_path))
    monkeypatch.setenv(forecast_cache.ENABLE_ENV, '1')
    out = io.StringIO()
    assert warm_up.main(out=out) == 0
    assert out.getvalue().startswith('ship_routing warm-up: numba kernels compiled')
    assert (tmp_path / 'land' / land_raster.FILE_NAME).is_file()
    assert not (tmp_path / forecast_cache.SUBDIR).exists()     # temporary files: not kept
    assert os.environ[forecast_cache.ENABLE_ENV] == '1'         # restored


def test_the_warm_up_files_hold_a_coast_without_data(tmp_path):
    """The fill and the land mask's kernels run too: the files miss the French coast."""
    from ship_routing.files import forecast
    from ship_routing.geo.chart import LambertChart
    warm_up.write_files(str(tmp_path))
    chart = LambertChart(48.0, -7.0)
    waves = forecast.read_waves(tmp_path / 'waves.grib2', chart, route=(48.35, -5.45, 47, -9.5))
    currents = forecast.read_currents(tmp_path / 'currents.nc', chart,
                                      route=(48.35, -5.45, 47, -9.5))
    assert waves.missing.land.any() and currents.missing.land.any()
    assert not waves.missing.land.all()
    assert waves.field.t.size == 5 and currents.field.t.size == 3

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""forecast_publisher.read_all: a wind file becomes a ``wind_field`` message (issue #20)."""

import datetime

import numpy as np
import pytest
from ship_routing.files.forecast_writer import write_grib_waves
from ship_routing.ros import conversions as cv
from ship_routing.ros import forecast_publisher as fp
from ship_routing.sea.fields import WindField

REF = datetime.datetime(2026, 1, 15, 6, tzinfo=datetime.timezone.utc)


def _params(**changes):
    p = {spec.name: spec.default for spec in fp.PARAMETERS}
    p.update({k.replace('__', '.'): v for k, v in changes.items()})
    return p


def test_a_wind_file_is_published_on_wind_field(tmp_path):
    """ECMWF 10u/10v of 8 m/s toward east, 6 m/s toward north: x y t u v on the chart."""
    lat = np.arange(52.0, 37.9, -1.0)
    lon = np.arange(-45.0, -24.9, 1.0)
    ones = np.ones((2, lat.size, lon.size))
    path = tmp_path / 'wind.grib2'
    write_grib_waves(path, lat, lon, (0, 6), {'u10': 8.0 * ones, 'v10': 6.0 * ones}, REF,
                     centre='ecmwf', bits=16)
    p = _params(wind__path=str(path), land='none', box__lonlat_deg=[-40.0, -30.0, 42.0, 48.0],
                box__margin_deg=1.0)
    msgs, summary = fp.read_all(p, fp.make_chart(p))
    assert sorted(msgs) == ['wind_field']
    assert [f.name for f in msgs['wind_field'].fields] == list(cv.WIND_FIELD_NAMES)
    wind, stamp = cv.cloud_to_wind_field(msgs['wind_field'], 'map')
    assert isinstance(wind, WindField) and stamp == cv.parse_utc('2026-01-15T06:00:00Z')
    np.testing.assert_array_equal(wind.t, [0.0, 6 * 3600.0])
    # Rotated into chart axes by the meridian convergence: the speed is kept, 10 m/s.
    np.testing.assert_allclose(np.hypot(wind.u, wind.v), 10.0, rtol=1e-5)
    assert summary['wind_slabs'] == 2 and summary['wind_variables'] == 'u=u10, v=v10'
    assert summary['wind_valid_utc'].startswith('2026-01-15T06:00:00')


def test_a_bad_wind_file_is_refused_naming_it(tmp_path):
    path = tmp_path / 'wind.grib2'
    path.write_bytes(b'GRIB garbage')
    p = _params(wind__path=str(path), land='none')
    with pytest.raises(ValueError, match='wind.grib2'):
        fp.read_all(p, fp.make_chart(p))

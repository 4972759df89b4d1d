# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The synthetic_sea node: the fields it builds, and what it publishes over DDS."""

import math

import numpy as np
import pytest
from sensor_msgs.msg import PointCloud2
from ship_routing.ros import conversions as cv
from ship_routing.ros import launcher as h
from ship_routing.ros import synthetic_sea as ss
from ship_routing.sea import hamilton_sea
from ship_routing.units import ft_to_m
from ship_routing.units import kn_to_ms
from ship_routing.units import nm_to_m


def defaults(**changes):
    """Return the node's default parameters with ``changes`` (dots written as __)."""
    p = {spec.name: spec.default for spec in ss.PARAMETERS}
    p.update({k.replace('__', '.'): v for k, v in changes.items()})
    return p


def test_default_grid_covers_the_benchmark_region_in_60_nmi_cells():
    x, y = ss.grid_axes(defaults())
    np.testing.assert_allclose(x, nm_to_m(np.arange(0.0, 4800.1, 60.0)), rtol=1e-15)
    np.testing.assert_allclose(y, nm_to_m(np.arange(-1200.0, 1200.1, 60.0)), rtol=1e-15)


def test_waves_are_hamiltons_sea_at_the_cell_centres():
    waves, currents = ss.build_fields(defaults(sea__hmax_ft=20.0))
    assert currents is None and waves.shape == (1, 41, 81)
    # SPEC §5: H = Hmax − 0.03·d_x − 0.06·|y − W3| (ft).  At (2400, 120) n mi, d_x = 0.
    j, i = list(waves.y).index(nm_to_m(120.0)), 40
    assert math.isclose(waves.hs[0, j, i], ft_to_m(20.0 - 0.06 * 121.0), rel_tol=1e-12)
    # At (1080, -60): d_x = 120, |y − W3| = 59.
    j, i = list(waves.y).index(nm_to_m(-60.0)), 18
    assert math.isclose(waves.hs[0, j, i], ft_to_m(20.0 - 0.03 * 120 - 0.06 * 59),
                        rel_tol=1e-12)
    # Cyclonic: above the segment waves travel west (head seas for an eastbound ship).
    j = list(waves.y).index(nm_to_m(300.0))
    assert (waves.dir_x[0, j, 40], waves.dir_y[0, j, 40]) == pytest.approx((-1.0, 0.0))
    exact = hamilton_sea.HamiltonSea(20.0).sample(*np.meshgrid(waves.x, waves.y))
    np.testing.assert_allclose(waves.hs[0], exact.hs, rtol=1e-12, atol=0.0)


def test_forecast_slabs_step_hmax_and_time():
    waves, _ = ss.build_fields(defaults(forecast__slabs=3, forecast__interval_h=6.0,
                                        forecast__hmax_step_ft=-8.0, sea__hmax_ft=10.0))
    np.testing.assert_array_equal(waves.t, [0.0, 21600.0, 43200.0])
    peak = waves.hs.max(axis=(1, 2))
    # Hmax 10, 2 and 0 ft (never below zero); the highest cells are on the row y = 0,
    # 1 n mi from W3: H = Hmax − 0.06.
    np.testing.assert_allclose(peak, ft_to_m(np.array([10.0 - 0.06, 2.0 - 0.06, 0.0])),
                               rtol=1e-12)


def test_currents_uniform_shear_and_band():
    _, cur = ss.build_fields(defaults(current__type='uniform', current__u_kn=1.5,
                                      current__v_kn=-0.5))
    assert np.allclose(cur.u, kn_to_ms(1.5)) and np.allclose(cur.v, kn_to_ms(-0.5))
    _, cur = ss.build_fields(defaults(current__type='shear', current__shear_kn_per_nm=0.01,
                                      current__y0_nm=60.0, current__u0_kn=1.0))
    j = list(cur.y).index(nm_to_m(300.0))
    np.testing.assert_allclose(cur.u[0, j], kn_to_ms(1.0 + 0.01 * 240.0), rtol=1e-12)
    assert not cur.v.any()
    _, cur = ss.build_fields(defaults(current__type='band', current__drift_kn=3.0,
                                      current__half_width_nm=240.0, current__axis_y_nm=300.0,
                                      current__axis_true_deg=90.0, forecast__slabs=2))
    assert cur.shape == (2, 41, 81)
    col = cur.u[1, :, 7]
    y_nm = cur.y / nm_to_m(1.0)
    expected = kn_to_ms(3.0) * np.maximum(0.0, 1.0 - np.abs(y_nm - 300.0) / 240.0)
    np.testing.assert_allclose(col, expected, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(cur.v, 0.0, atol=1e-12)  # flows due east
    # Flowing toward 000°T (north) instead: v carries the drift.
    _, cur = ss.build_fields(defaults(current__type='band', current__axis_true_deg=0.0,
                                      current__axis_x_nm=2400.0))
    assert cur.v.max() == pytest.approx(kn_to_ms(2.0)) and np.allclose(cur.u, 0.0, atol=1e-12)


def test_bad_grids_and_times_are_refused_by_name():
    with pytest.raises(ValueError, match='grid.x_max_nm'):
        ss.grid_axes(defaults(grid__x_max_nm=-10.0))
    with pytest.raises(ValueError, match='ISO 8601'):
        ss.valid_time_ns('noon', 0)
    assert ss.valid_time_ns('', 42) == 42
    assert ss.valid_time_ns('1970-01-01T00:00:01Z', 42) == 10 ** 9


def test_a_uniform_wind_comes_from_its_true_direction():
    """30 kn from 090°T (frame y north): the air moves toward −x at 30 kn, on every slab."""
    assert ss.build_wind(defaults()) is None
    wind = ss.build_wind(defaults(wind__type='uniform', wind__speed_kn=30.0,
                                  wind__from_true_deg=90.0, forecast__slabs=3))
    assert wind.u.shape == (3, 41, 81)
    np.testing.assert_allclose(wind.u, -kn_to_ms(30.0), rtol=1e-15)
    np.testing.assert_allclose(wind.v, 0.0, atol=1e-14)
    north = ss.build_wind(defaults(wind__type='uniform', wind__speed_kn=10.0,
                                   wind__from_true_deg=0.0))
    np.testing.assert_allclose(north.v, -kn_to_ms(10.0), rtol=1e-15)
    np.testing.assert_allclose(north.u, 0.0, atol=1e-14)


@pytest.mark.ros
def test_publishes_latched_fields_over_dds(tmp_path):
    domain = h.domain_id(50)
    params = {'forecast.slabs': 2, 'current.type': 'band', 'grid.nx': 21, 'grid.ny': 11,
              'valid_time': '2026-01-15T00:00:00Z', 'wind.type': 'uniform',
              'wind.speed_kn': 30.0, 'wind.from_true_deg': 90.0}
    with h.running(lambda: h.NodeProcess(h.SYNTHETIC_SEA, domain, tmp_path, params)) as procs:
        client = h.Client(domain)
        try:
            # Subscribe after the one-off publication: transient local delivers it.
            assert h.wait_until(lambda: 'sea Hmax' in procs[0].log(), 20.0)
            waves_key = client.subscribe(PointCloud2, 'wave_field', ss.FIELD_QOS)
            current_key = client.subscribe(PointCloud2, 'current_field', ss.FIELD_QOS)
            wind_key = client.subscribe(PointCloud2, 'wind_field', ss.FIELD_QOS)
            wave_msg = client.wait_for_message(waves_key)
            current_msg = client.wait_for_message(current_key)
            wind_msg = client.wait_for_message(wind_key)
        finally:
            client.close()
        assert procs[0].alive()
    assert wave_msg is not None and current_msg is not None and wind_msg is not None
    waves, stamp = cv.cloud_to_wave_field(wave_msg, 'map')
    currents, _ = cv.cloud_to_current_field(current_msg, 'map')
    wind, wind_stamp = cv.cloud_to_wind_field(wind_msg, 'map')
    assert wind_stamp == stamp and wind.u.shape == (2, 11, 21)
    np.testing.assert_array_equal(wind.u, np.float32(-kn_to_ms(30.0)))
    assert stamp == cv.parse_utc('2026-01-15T00:00:00Z')
    expected_waves, expected_currents = ss.build_fields(defaults(**{
        k.replace('.', '__'): v for k, v in params.items()}))
    np.testing.assert_array_equal(waves.hs, np.float32(expected_waves.hs))
    np.testing.assert_array_equal(currents.u, np.float32(expected_currents.u))
    np.testing.assert_array_equal(waves.t, [0.0, 21600.0])
    assert (wave_msg.width, wave_msg.height) == (21, 2 * 11)

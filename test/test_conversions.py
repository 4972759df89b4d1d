# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Message conversions: field <-> PointCloud2, masks, paths, quaternions, stamps."""

import math

from geometry_msgs.msg import PoseStamped
from geometry_msgs.msg import Quaternion
import numpy as np
import pytest
from sensor_msgs.msg import PointField

from ship_routing.ros import conversions as cv
from ship_routing.ros.errors import ErrorCode
from ship_routing.ros.errors import MessageError
from ship_routing.sea import fields
from ship_routing.units import true_deg_to_yaw
from ship_routing.units import yaw_to_true_deg

RNG = np.random.default_rng(7)


def f32(a):
    """Return the float32 rounding of an array, as float64."""
    return np.asarray(a, dtype=np.float32).astype(float)


def make_wave_field(nx=5, ny=4, nt=3, tp=True, rounded=True):
    """Return a random WaveField, with float32-representable values if ``rounded``."""
    x = np.linspace(-1.0e5, 3.0e5, nx)
    y = np.linspace(-2.0e5, 1.0e5, ny) + 0.3
    t = np.arange(nt) * 10800.0
    hs = RNG.uniform(0.0, 9.0, (nt, ny, nx))
    ang = RNG.uniform(-np.pi, np.pi, (nt, ny, nx))
    dx, dy = np.cos(ang), np.sin(ang)
    period = RNG.uniform(4.0, 14.0, (nt, ny, nx)) if tp else None
    if rounded:
        x, y, t, hs, dx, dy = (f32(a) for a in (x, y, t, hs, dx, dy))
        period = f32(period) if tp else None
    return fields.WaveField(x, y, hs, dx, dy, tp=period, t=t)


def make_current_field(nx=6, ny=3, nt=2):
    """Return a random CurrentField with float32-representable values."""
    x = f32(np.linspace(0.0, 5.0e5, nx))
    y = f32(np.linspace(-1.0e5, 1.0e5, ny))
    t = f32(np.arange(nt) * 3600.0)
    u = f32(RNG.normal(0.0, 1.0, (nt, ny, nx)))
    v = f32(RNG.normal(0.0, 1.0, (nt, ny, nx)))
    return fields.CurrentField(x, y, u, v, t=t)


STAMP = 1_768_464_000 * 10 ** 9 + 123_456_789  # 2026-01-15T08:00:00.123456789Z


# --- round trips ---------------------------------------------------------------

def test_wave_field_round_trip_is_identical():
    field = make_wave_field()
    msg = cv.wave_field_to_cloud(field, 'map', STAMP)
    assert (msg.width, msg.height) == (5, 3 * 4)
    assert [f.name for f in msg.fields] == list(cv.WAVE_FIELD_NAMES) + ['tp']
    back, stamp = cv.cloud_to_wave_field(msg, 'map')
    assert stamp == STAMP
    for name in ('x', 'y', 't', 'hs', 'dir_x', 'dir_y', 'tp'):
        np.testing.assert_array_equal(getattr(back, name), getattr(field, name), err_msg=name)


def test_wave_field_round_trip_rounds_to_float32_exactly():
    field = make_wave_field(nt=1, tp=False, rounded=False)
    back, _ = cv.cloud_to_wave_field(cv.wave_field_to_cloud(field, 'map', 0), 'map')
    assert back.tp is None
    np.testing.assert_array_equal(back.hs, f32(field.hs))
    np.testing.assert_array_equal(back.x, f32(field.x))
    # And the rounding is real: the float64 values do not survive.
    assert not np.array_equal(back.hs, field.hs)


def test_cloud_layout_is_x_fastest_rows_increasing_y_one_slab_per_time():
    field = make_wave_field(nx=3, ny=2, nt=2)
    msg = cv.wave_field_to_cloud(field, 'map', 0)
    pts = np.frombuffer(msg.data, dtype=np.float32).reshape(msg.height, msg.width, -1)
    np.testing.assert_array_equal(pts[0, :, 0], f32(field.x))
    np.testing.assert_array_equal(pts[:, 0, 1], np.tile(f32(field.y), 2))
    np.testing.assert_array_equal(pts[:, 0, 2], np.repeat(f32(field.t), 2))
    np.testing.assert_array_equal(pts[3, 2, 3], field.hs[1, 1, 2])
    assert msg.point_step == 4 * 7 and msg.row_step == msg.point_step * 3


def test_current_field_round_trip_is_identical():
    field = make_current_field()
    msg = cv.current_field_to_cloud(field, 'map', STAMP)
    assert [f.name for f in msg.fields] == list(cv.CURRENT_FIELD_NAMES)
    back, stamp = cv.cloud_to_current_field(msg, 'map')
    assert stamp == STAMP
    for name in ('x', 'y', 't', 'u', 'v'):
        np.testing.assert_array_equal(getattr(back, name), getattr(field, name), err_msg=name)


def test_wind_field_round_trip_and_refusals():
    """wind_field: the currents' layout x y t u v, a WindField back, code 257 when bad."""
    cur = make_current_field()
    field = fields.WindField(cur.x, cur.y, cur.u * 10.0, cur.v * 10.0, t=cur.t)
    msg = cv.wind_field_to_cloud(field, 'map', STAMP)
    assert [f.name for f in msg.fields] == list(cv.WIND_FIELD_NAMES) == ['x', 'y', 't', 'u', 'v']
    back, stamp = cv.cloud_to_wind_field(msg, 'map')
    assert isinstance(back, fields.WindField) and stamp == STAMP
    for name in ('x', 'y', 't', 'u', 'v'):
        np.testing.assert_array_equal(getattr(back, name), f32(getattr(field, name)))
    with pytest.raises(MessageError, match="frame_id must be 'odom', got 'map'") as err:
        cv.cloud_to_wind_field(msg, 'odom')
    assert err.value.code == ErrorCode.FRAME_MISMATCH
    nan = fields.WindField(cur.x, cur.y, cur.u, cur.v, t=cur.t)
    bad = cv.wind_field_to_cloud(nan, 'map', STAMP)
    pts = np.frombuffer(bad.data, dtype=np.float32).copy()
    pts[3] = np.nan                                  # the first point's u
    bad.data = pts.tobytes()
    with pytest.raises(MessageError, match='wind_field: u must be finite') as err:
        cv.cloud_to_wind_field(bad, 'map')
    assert err.value.code == ErrorCode.INVALID_WIND_FIELD == 257
    cv.check_wind_values(back, 100.0)
    with pytest.raises(MessageError, match=r'wind_field: wind speed .* exceeds '
                                           r'limits.max_wind_speed_kn \(1 m/s\)') as err:
        cv.check_wind_values(back, 1.0)
    assert err.value.code == ErrorCode.INVALID_WIND_FIELD


def test_big_endian_and_reordered_padded_fields_decode():
    field = make_current_field(nx=3, ny=2, nt=1)
    names = ['v', 'x', 'u', 'y', 't']
    step = 4 * len(names) + 4
    dtype = np.dtype({'names': names, 'formats': ['>f4'] * 5,
                      'offsets': [0, 4, 8, 12, 16], 'itemsize': step})
    pts = np.zeros((2, 3), dtype=dtype)
    pts['x'] = field.x[None, :]
    pts['y'] = field.y[:, None]
    pts['u'] = field.u[0]
    pts['v'] = field.v[0]
    msg = cv.current_field_to_cloud(field, 'map', 0)
    msg.fields = [PointField(name=n, offset=4 * k, datatype=PointField.FLOAT32, count=1)
                  for k, n in enumerate(names)]
    msg.is_bigendian = True
    msg.point_step = step
    msg.row_step = step * 3
    msg.data = pts.tobytes()
    back, _ = cv.cloud_to_current_field(msg, 'map')
    np.testing.assert_array_equal(back.u, field.u)
    np.testing.assert_array_equal(back.v, field.v)


def test_nan_wave_height_survives_and_direction_is_ignored_there():
    field = make_wave_field(nt=1, tp=False)
    msg = cv.wave_field_to_cloud(field, 'map', 0)
    pts = np.frombuffer(bytes(msg.data), dtype=np.float32).reshape(4, 5, 6).copy()
    pts[1, 2, 3:] = np.nan  # hs and both direction components
    msg.data = pts.tobytes()
    back, _ = cv.cloud_to_wave_field(msg, 'map')
    assert np.isnan(back.hs[0, 1, 2]) and np.isfinite(back.hs).sum() == 19
    assert (back.dir_x[0, 1, 2], back.dir_y[0, 1, 2]) == (1.0, 0.0)


@pytest.mark.parametrize('bigendian', [False, True])
def test_signalling_nans_are_read_as_nan_without_a_floating_point_warning(bigendian):
    # Hostile bytes can spell a signalling NaN, whose cast to float64 raises numpy's
    # 'invalid value' warning: in a coordinate it is refused as not finite, in hs it
    # is no data, like any NaN.
    import warnings
    field = make_wave_field(nt=1, tp=False)
    msg = cv.wave_field_to_cloud(field, 'map', 0)
    order = '>' if bigendian else '<'
    pts = np.frombuffer(bytes(msg.data), dtype='<f4').reshape(4, 5, 6).astype(order + 'f4')
    hostile = pts.copy()
    hostile.view(order + 'u4')[1, 2, 3] = 0x7F800001          # hs: a signalling NaN
    msg.is_bigendian = bigendian
    msg.data = hostile.tobytes()
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        back, _ = cv.cloud_to_wave_field(msg, 'map')
        assert np.isnan(back.hs[0, 1, 2]) and np.isfinite(back.hs).sum() == 19
        bad_y = pts.copy()
        bad_y.view(order + 'u4')[2, 0, 1] = 0xFF800001          # y: a signalling NaN
        msg.data = bad_y.tobytes()
        with pytest.raises(MessageError, match=r'y is not finite at row 2, column 0'):
            cv.cloud_to_wave_field(msg, 'map')


def test_a_decoded_wave_field_holds_one_float64_copy_of_its_own_and_the_message_may_go():
    """
    Every value is the message's float32 exactly, and no array is a view of the message.

    After release_data (the node empties its subscription's message) the field is
    unchanged.  Cells without hs (slab 2) take direction (1, 0) and a non-finite period 0; a dry
    cell's finite period is kept.
    """
    field = make_wave_field(nt=3, tp=True)
    hs, tp = np.array(field.hs), np.array(field.tp)
    hs[2, 1, 1:3] = np.nan
    tp[2, 1, 1] = np.nan
    msg = cv.pack_cloud(field.x, field.y, field.t, {'hs': hs, 'wave_dir_x': field.dir_x,
                                                    'wave_dir_y': field.dir_y, 'tp': tp},
                        'map', 0)
    back, _ = cv.cloud_to_wave_field(msg, 'map')
    want_dx, want_dy, want_tp = np.array(field.dir_x), np.array(field.dir_y), f32(tp)
    want_dx[2, 1, 1:3], want_dy[2, 1, 1:3], want_tp[2, 1, 1] = 1.0, 0.0, 0.0
    data = np.frombuffer(msg.data, dtype=np.uint8)
    for name, want in (('hs', f32(hs)), ('dir_x', want_dx), ('dir_y', want_dy),
                       ('tp', want_tp)):
        got = getattr(back, name)
        assert got.dtype == np.float64 and not got.flags.writeable
        assert not np.shares_memory(got, data), name
        np.testing.assert_array_equal(got, want)
    assert back.tp[2, 1, 2] == want_tp[2, 1, 2] > 0.0             # a dry cell's own period
    kept = {name: np.array(getattr(back, name)) for name in ('hs', 'dir_x', 'dir_y', 'tp')}
    del data
    cv.release_data(msg)
    assert len(msg.data) == 0
    for name, values in kept.items():
        np.testing.assert_array_equal(getattr(back, name), values)


def test_a_bad_direction_in_a_later_slab_is_refused_with_its_own_index():
    field = make_wave_field(nt=3, tp=False)
    dx, dy = np.array(field.dir_x), np.array(field.dir_y)
    dx[2, 3, 4], dy[2, 3, 4] = 3.0, 0.0
    dx[0, 0, 0], dy[0, 0, 0] = 0.0, 0.0        # (0, 0): refused only where hs > 0
    hs = np.array(field.hs)
    hs[0, 0, 0] = 0.0
    with pytest.raises(MessageError, match=r'got length 3(\.0*)? at index \(2, 3, 4\)'):
        cv.cloud_to_wave_field(_raw_wave_cloud(field, hs, dx, dy), 'map')


# --- malformed clouds ----------------------------------------------------------

def _cloud():
    return cv.wave_field_to_cloud(make_wave_field(nx=4, ny=3, nt=2, tp=False), 'map', 0)


def _set_point(msg, row, col, k, value):
    pts = np.frombuffer(bytes(msg.data), dtype=np.float32).reshape(
        msg.height, msg.width, -1).copy()
    pts[row, col, k] = value
    msg.data = pts.tobytes()


def _misname(msg):
    msg.fields[4].name = 'wave_dir'


def _drop_field(msg):
    msg.fields = msg.fields[:-1]


def _float64(msg):
    msg.fields[3].datatype = PointField.FLOAT64


def _point_step(msg):
    msg.point_step += 4


def _row_step(msg):
    msg.row_step -= 4


def _short_data(msg):
    msg.data = bytes(msg.data)[:-msg.point_step]


def _height(msg):
    msg.height = 5


def _nan_x(msg):
    _set_point(msg, 2, 1, 0, np.nan)


def _nan_t(msg):
    _set_point(msg, 4, 0, 2, np.inf)


def _x_varies(msg):
    _set_point(msg, 1, 1, 0, 7.0)


def _x_decreasing(msg):
    pts = np.frombuffer(bytes(msg.data), dtype=np.float32).reshape(6, 4, -1).copy()
    msg.data = pts[:, ::-1].tobytes()


def _t_varies_in_slab(msg):
    _set_point(msg, 1, 3, 2, 5.0)


def _overlap(msg):
    msg.fields[5].offset = 18


@pytest.mark.parametrize('spoil, words', [
    (_misname, 'missing field'),
    (_drop_field, 'missing field'),
    (_float64, 'FLOAT32'),
    (_point_step, 'row_step'),
    (_row_step, 'row_step'),
    (_short_data, 'data length'),
    (_height, 'data length'),
    (_nan_x, 'x is not finite'),
    (_nan_t, 't is not finite'),
    (_x_varies, 'x must be the same'),
    (_x_decreasing, 'x must increase'),
    (_t_varies_in_slab, 't must be equal'),
    (_overlap, 'overlap'),
])
def test_malformed_wave_cloud_is_refused_with_code_and_reason(spoil, words):
    msg = _cloud()
    cv.cloud_to_wave_field(msg, 'map')  # the unspoiled message is fine
    spoil(msg)
    with pytest.raises(MessageError, match=words) as info:
        cv.cloud_to_wave_field(msg, 'map')
    assert info.value.code == ErrorCode.INVALID_WAVE_FIELD
    assert isinstance(info.value, ValueError)
    assert str(info.value).startswith('wave_field: ')


def _raw_wave_cloud(field, hs, dir_x, dir_y):
    """Return a wave cloud of these values as they are (a WaveField would normalise them)."""
    return cv.pack_cloud(field.x, field.y, field.t, {'hs': hs, 'wave_dir_x': dir_x,
                                                     'wave_dir_y': dir_y}, 'map', 0)


def test_huge_direction_vectors_are_refused_at_the_door_and_near_unit_ones_normalised():
    """wave_dir_x = 1e30 in cells of hs = 0 (issue 18's repro): not a unit vector, refused."""
    field = make_wave_field(nt=1, tp=False)
    hs = np.array(field.hs)
    hs[0, 1, 1:4] = 0.0
    dx = np.array(field.dir_x)
    dx[0, 1, 1:4] = 1e30
    msg = _raw_wave_cloud(field, hs, dx, field.dir_y)
    with pytest.raises(MessageError, match=r'wave_field: \(wave_dir_x, wave_dir_y\) must be '
                       r'a unit vector \(a length in \[0.5, 2.0\] is normalised\), got '
                       r'length 1e\+30 at index \(0, 1, 1\)') as info:
        cv.cloud_to_wave_field(msg, 'map')
    assert info.value.code == ErrorCode.INVALID_WAVE_FIELD
    # A producer's rounding or interpolation (lengths 0.6 and 1.9): stored as unit vectors.
    dx, dy = np.array(field.dir_x), np.array(field.dir_y)
    dx[0, 1, 1], dy[0, 1, 1] = 0.6, 0.0
    dx[0, 2, 2], dy[0, 2, 2] = 0.0, -1.9
    back, _ = cv.cloud_to_wave_field(_raw_wave_cloud(field, field.hs, dx, dy), 'map')
    np.testing.assert_allclose(np.hypot(back.dir_x, back.dir_y), 1.0, rtol=0, atol=1e-6)
    assert (back.dir_x[0, 1, 1], back.dir_y[0, 1, 1]) == (1.0, 0.0)
    assert (back.dir_x[0, 2, 2], back.dir_y[0, 2, 2]) == (0.0, -1.0)
    for bad in (0.49, 2.01):
        dx[0, 1, 1] = bad
        with pytest.raises(MessageError, match=r'at index \(0, 1, 1\)'):
            cv.cloud_to_wave_field(_raw_wave_cloud(field, field.hs, dx, dy), 'map')


def test_a_direction_of_zero_length_where_hs_is_positive_is_refused():
    msg = _cloud()
    _set_point(msg, 1, 2, 4, 0.0)
    _set_point(msg, 1, 2, 5, 0.0)
    _set_point(msg, 1, 2, 3, 2.5)
    with pytest.raises(MessageError, match=r'wave_field: wave_dir_x, wave_dir_y must not be '
                       r'\(0, 0\) where hs > 0, got \(0, 0\) with hs 2.5 at index '
                       r'\(0, 1, 2\)') as info:
        cv.cloud_to_wave_field(msg, 'map')
    assert info.value.code == ErrorCode.INVALID_WAVE_FIELD
    # Where hs is 0 a zero vector is no direction, and none is needed.
    _set_point(msg, 1, 2, 3, 0.0)
    back, _ = cv.cloud_to_wave_field(msg, 'map')
    assert (back.dir_x[0, 1, 2], back.dir_y[0, 1, 2]) == (0.0, 0.0)


def test_a_field_scaled_by_1e_30_is_a_degenerate_box_refused_at_the_door():
    field = make_wave_field(nt=1, tp=False)
    msg = cv.wave_field_to_cloud(fields.WaveField(field.x * 1e-30, field.y, field.hs,
                                                  field.dir_x, field.dir_y), 'map', 0)
    with pytest.raises(MessageError, match=r'wave_field: x spacing 1e-25 m \(from -1e-25 to '
                       r'0 m\) is below 1 m: a degenerate box \[-1e-25, 3e-25\] m') as info:
        cv.cloud_to_wave_field(msg, 'map')
    assert info.value.code == ErrorCode.INVALID_WAVE_FIELD
    current = make_current_field()
    msg = cv.current_field_to_cloud(fields.CurrentField(current.x, current.y * 1e-30,
                                                        current.u, current.v, t=current.t),
                                    'map', 0)
    with pytest.raises(MessageError, match='current_field: y spacing .* degenerate box'):
        cv.cloud_to_current_field(msg, 'map')
    # One metre apart is a grid (the floor is inclusive).
    ok = cv.wave_field_to_cloud(fields.WaveField([0.0, 1.0], [0.0, 1.0], np.ones((2, 2)),
                                                 np.ones((2, 2)), np.zeros((2, 2))), 'map', 0)
    assert cv.cloud_to_wave_field(ok, 'map')[0].x.tolist() == [0.0, 1.0]


def test_wrong_frame_is_refused_as_frame_mismatch():
    msg = cv.current_field_to_cloud(make_current_field(), 'odom', 0)
    with pytest.raises(MessageError, match="'map'.*'odom'") as info:
        cv.cloud_to_current_field(msg, 'map')
    assert info.value.code == ErrorCode.FRAME_MISMATCH


def test_current_cloud_missing_v_is_an_invalid_current_field():
    msg = cv.current_field_to_cloud(make_current_field(), 'map', 0)
    msg.fields[4].name = 'w'
    with pytest.raises(MessageError, match=r"missing field\(s\) \['v'\]") as info:
        cv.cloud_to_current_field(msg, 'map')
    assert info.value.code == ErrorCode.INVALID_CURRENT_FIELD


# --- land mask -----------------------------------------------------------------

def test_land_mask_round_trip_and_cell_centres():
    x = 1000.0 + 500.0 * np.arange(6)
    y = -250.0 + 500.0 * np.arange(4)
    land = RNG.uniform(size=(4, 6)) > 0.6
    grid = cv.land_mask_to_grid(fields.LandMask(x, y, land), 'map', STAMP)
    assert grid.info.resolution == 500.0
    assert (grid.info.origin.position.x, grid.info.origin.position.y) == (750.0, -500.0)
    assert list(grid.data[:6]) == [100 if v else 0 for v in land[0]]
    back, stamp = cv.grid_to_land_mask(grid, 'map')
    assert stamp == STAMP
    np.testing.assert_array_equal(back.x, x)
    np.testing.assert_array_equal(back.y, y)
    np.testing.assert_array_equal(back.land, land)


def test_land_mask_unknown_cells_and_bad_grids():
    mask = fields.LandMask(np.arange(3.0), np.arange(2.0), np.zeros((2, 3), bool))
    grid = cv.land_mask_to_grid(mask, 'map', 0)
    grid.data = [0, -1, 100, 49, 50, 0]
    back, _ = cv.grid_to_land_mask(grid, 'map')
    np.testing.assert_array_equal(back.land, [[0, 0, 1], [0, 1, 0]])
    back, _ = cv.grid_to_land_mask(grid, 'map', unknown_is_land=True)
    np.testing.assert_array_equal(back.land, [[0, 1, 1], [0, 1, 0]])
    grid.data = [0, 0, 0, 0, 0]
    with pytest.raises(MessageError, match='data length') as info:
        cv.grid_to_land_mask(grid, 'map')
    assert info.value.code == ErrorCode.INVALID_LAND_MASK
    grid.data = [0] * 6
    grid.info.origin.orientation = cv.yaw_to_quaternion(0.3)
    with pytest.raises(MessageError, match='rotated'):
        cv.grid_to_land_mask(grid, 'map')


# --- angles, stamps, paths ------------------------------------------------------

@pytest.mark.parametrize('yaw', [0.0, 0.5, -2.0, math.pi - 1e-6, -math.pi + 1e-6, 3.0])
def test_yaw_quaternion_round_trip(yaw):
    q = cv.yaw_to_quaternion(yaw)
    assert (q.x, q.y) == (0.0, 0.0)
    assert math.isclose(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2, 1.0, abs_tol=1e-15)
    assert math.isclose(cv.quaternion_to_yaw(q), yaw, abs_tol=1e-12)


def test_quaternion_of_known_yaws_and_general_rotation():
    q = cv.yaw_to_quaternion(math.pi / 2)
    assert math.isclose(q.z, math.sqrt(0.5)) and math.isclose(q.w, math.sqrt(0.5))
    # A non-normalised quaternion about z still gives its yaw.
    assert math.isclose(cv.quaternion_to_yaw(Quaternion(x=0.0, y=0.0, z=2.0, w=2.0)),
                        math.pi / 2)
    with pytest.raises(ValueError, match='quaternion'):
        cv.quaternion_to_yaw(Quaternion(x=0.0, y=0.0, z=0.0, w=0.0))


@pytest.mark.parametrize('true_deg, yaw', [(0.0, math.pi / 2), (90.0, 0.0),
                                           (180.0, -math.pi / 2), (270.0, -math.pi),
                                           (47.6, math.radians(42.4))])
def test_heading_true_to_yaw_and_back_through_a_quaternion(true_deg, yaw):
    assert math.isclose(true_deg_to_yaw(true_deg), yaw, abs_tol=1e-12)
    q = cv.yaw_to_quaternion(true_deg_to_yaw(true_deg))
    assert math.isclose(cv.quaternion_to_true_deg(q), true_deg, abs_tol=1e-9)
    assert math.isclose(yaw_to_true_deg(cv.quaternion_to_yaw(q)), true_deg, abs_tol=1e-9)


def test_stamps_and_utc():
    assert cv.stamp_to_ns(cv.ns_to_stamp(STAMP)) == STAMP
    stamp = cv.ns_to_stamp(STAMP)
    assert (stamp.sec, stamp.nanosec) == (1_768_464_000, 123_456_789)
    assert cv.parse_utc('2026-01-15T08:00:00Z') == 1_768_464_000 * 10 ** 9
    assert cv.parse_utc('2026-01-15T09:00:00+01:00') == 1_768_464_000 * 10 ** 9
    assert cv.parse_utc('2026-01-15T08:00:00') == 1_768_464_000 * 10 ** 9
    with pytest.raises(ValueError, match='ISO 8601'):
        cv.parse_utc('yesterday')
    assert cv.ns_to_utc(STAMP).strftime('%Y-%m-%d %H:%M:%S') == '2026-01-15 08:00:00'


def test_path_carries_departure_etas_positions_and_heading_quaternions():
    xy = np.array([[0.0, 0.0], [1.0e5, 2.0e4], [2.0e5, 0.0]])
    eta = np.array([0.0, 3600.25, 7300.5])
    heading = np.array([0.2, -0.2, -0.2])
    path = cv.arrays_to_path(xy, eta, heading, 'map', STAMP)
    assert path.header.frame_id == 'map'
    assert cv.stamp_to_ns(path.header.stamp) == STAMP
    assert cv.stamp_to_ns(path.poses[1].header.stamp) == STAMP + 3_600_250_000_000
    assert path.poses[2].pose.position.x == 2.0e5 and path.poses[2].pose.position.z == 0.0
    back_xy, back_eta, back_heading, dep = cv.path_to_arrays(path)
    assert dep == STAMP
    np.testing.assert_array_equal(back_xy, xy)
    np.testing.assert_allclose(back_eta, eta, rtol=0, atol=1e-9)
    np.testing.assert_allclose(back_heading, heading, rtol=0, atol=1e-12)


def test_markers_label_heading_true_and_eta_utc():
    path = cv.arrays_to_path([[0, 0], [1, 0], [2, 0]], [0.0, 3600.0, 7200.0],
                             [math.pi / 2, 0.0, 0.0], 'map', 1_768_464_000 * 10 ** 9)
    markers = cv.route_markers(path, label_every=2).markers
    assert [m.type for m in markers[1:]] == [4, 9, 9]  # LINE_STRIP, TEXT, TEXT
    assert len(markers[1].points) == 3
    assert markers[2].text == '000.0°T 2026-01-15 08:00Z'
    assert markers[3].text == '090.0°T 2026-01-15 10:00Z'


def test_pose_xy_checks_frame_and_finiteness():
    pose = PoseStamped()
    pose.header.frame_id = 'map'
    pose.pose.position.x, pose.pose.position.y = 5.0, -3.0
    assert cv.pose_xy(pose, 'map') == (5.0, -3.0)
    with pytest.raises(MessageError) as info:
        cv.pose_xy(pose, 'odom')
    assert info.value.code == ErrorCode.FRAME_MISMATCH
    pose.pose.position.y = math.nan
    with pytest.raises(MessageError, match='finite') as info:
        cv.pose_xy(pose, 'map')
    assert info.value.code == ErrorCode.INVALID_POSE


def test_xy_to_pose_round_trips_through_pose_xy():
    pose = cv.xy_to_pose((1234.5, -6789.25), 'map', 2_000_000_123)
    assert cv.pose_xy(pose) == (1234.5, -6789.25)
    assert cv.stamp_to_ns(pose.header.stamp) == 2_000_000_123
    assert pose.pose.orientation.w == 1.0 and pose.header.frame_id == 'map'

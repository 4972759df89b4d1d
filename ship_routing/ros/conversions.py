# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Messages <-> solver arrays: PointCloud2 fields, OccupancyGrid masks, paths.

Layouts follow SPEC §6.  A field cloud is organized: ``width = nx``,
``height = nt·ny``, x varying fastest, rows in increasing y, one ny×nx slab
per forecast time, FLOAT32 fields named exactly ``x, y, t, hs, wave_dir_x,
wave_dir_y`` (+ optional ``tp``) for waves and ``x, y, t, u, v`` for
currents and for the 10 m wind (``wind_field``: m/s, the direction the air
moves toward, frame axes; issue #20).  Every decoder validates the whole message and raises
:class:`~ship_routing.ros.errors.MessageError` (a ``ValueError``) carrying the
error code.

Values travel as float32, so field -> cloud -> field returns the float32
rounding of the original values, exactly (a field built from float32 values
comes back identical).  Times in messages are ``builtin_interfaces/Time``;
here they are handled as integer nanoseconds so that ETAs never lose
precision against an epoch of 1.7e9 s.
"""

import datetime
import math
import sys

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import PoseStamped
from geometry_msgs.msg import Quaternion
from nav_msgs.msg import OccupancyGrid
from nav_msgs.msg import Path
import numpy as np
from sensor_msgs.msg import PointCloud2
from sensor_msgs.msg import PointField
from ship_routing.ros.errors import ErrorCode
from ship_routing.ros.errors import MessageError
from ship_routing.sea import fields
from ship_routing.units import yaw_to_true_deg
from visualization_msgs.msg import Marker
from visualization_msgs.msg import MarkerArray

#: Required FLOAT32 fields of a ``wave_field`` cloud, in publishing order.
WAVE_FIELD_NAMES = ('x', 'y', 't', 'hs', 'wave_dir_x', 'wave_dir_y')
#: A wave direction is a unit vector (SPEC §6); a length within these bounds (a producer's
#: rounding or interpolation) is normalised, one outside them refused as corrupt.
MIN_DIRECTION_LENGTH = 0.5
MAX_DIRECTION_LENGTH = 2.0
#: Optional FLOAT32 fields of a ``wave_field`` cloud.
WAVE_FIELD_OPTIONAL = ('tp',)
#: Required FLOAT32 fields of a ``current_field`` cloud, in publishing order.
CURRENT_FIELD_NAMES = ('x', 'y', 't', 'u', 'v')
#: Required FLOAT32 fields of a ``wind_field`` cloud (the 10 m wind, toward), in publishing order.
WIND_FIELD_NAMES = ('x', 'y', 't', 'u', 'v')

_FLOAT32_SIZE = 4
_NS = 1_000_000_000

#: Door limits (issue #9): no chart coordinate lies farther than half the Earth's
#: circumference from the origin.
MAX_CHART_M = 2.0e7
#: Grids and poses must stay this far from the poles (deg of latitude).
MAX_LAT_DEG = 85.0
#: Largest |t| of a forecast slab, and largest gap between two fields' stamps (s).
MAX_FORECAST_S = 366 * 86400
#: Smallest time between two forecast slabs (s).
MIN_SLAB_STEP_S = 1.0
#: Header stamps must lie in [0, MAX_STAMP_S] s: room for a forecast and a voyage
#: after them in int32 seconds (builtin_interfaces/Time).
MAX_STAMP_S = 2 ** 31 - 1 - 2 * MAX_FORECAST_S
#: Largest plausible wave peak period (s).
MAX_TP_S = 100.0
#: Chart positions that travel out and back through the projection must agree to this (m).
ROUND_TRIP_M = 1.0
#: OccupancyGrid values at or above this are land (0 free, 100 land, -1 unknown).
LAND_THRESHOLD = 50
#: Smallest spacing of a field's cell centres and of a land mask's cells (m): a finer
#: grid is a degenerate box (a field scaled by 1e-30 spans [0, 0] x [-0, 0]).
MIN_GRID_STEP_M = 1.0


# --- numbers in messages ----------------------------------------------------

def num(value):
    """Return ``value`` with at most 6 significant digits (never a 300-digit number)."""
    try:
        return f'{float(value):.6g}'
    except (TypeError, ValueError):
        return repr(value)[:40]


# --- time -------------------------------------------------------------------

def stamp_to_ns(stamp):
    """Return a ``builtin_interfaces/Time`` as integer nanoseconds."""
    return int(stamp.sec) * _NS + int(stamp.nanosec)


def ns_to_stamp(ns):
    """Return integer nanoseconds as a ``builtin_interfaces/Time``."""
    ns = int(ns)
    sec, nanosec = divmod(ns, _NS)
    if not -2 ** 31 <= sec < 2 ** 31:
        raise ValueError(f'stamp must fit int32 seconds, got {ns} ns')
    return Time(sec=sec, nanosec=nanosec)


def seconds_to_ns(seconds):
    """Return float seconds as integer nanoseconds (rounded to the nearest)."""
    seconds = float(seconds)
    if not math.isfinite(seconds):
        raise ValueError(f'seconds must be finite, got {seconds}')
    return int(round(seconds * _NS))


def ns_to_utc(ns):
    """Return integer nanoseconds since the epoch as an aware UTC datetime."""
    return (datetime.datetime(1970, 1, 1, tzinfo=datetime.timezone.utc)
            + datetime.timedelta(microseconds=int(ns) // 1000))


def parse_utc(text):
    """
    Parse an ISO 8601 time (``2026-01-15T06:00:00Z``) into nanoseconds since the epoch.

    A time without a zone is taken as UTC.  Raises ValueError naming the text.
    """
    try:
        when = datetime.datetime.fromisoformat(str(text).strip().replace('Z', '+00:00'))
    except ValueError:
        raise ValueError(f'time must be ISO 8601 such as 2026-01-15T06:00:00Z, '
                         f'got {text!r}') from None
    if when.tzinfo is None:
        when = when.replace(tzinfo=datetime.timezone.utc)
    epoch = datetime.datetime(1970, 1, 1, tzinfo=datetime.timezone.utc)
    delta = when - epoch
    return (delta.days * 86400 + delta.seconds) * _NS + delta.microseconds * 1000


# --- angles -----------------------------------------------------------------

def yaw_to_quaternion(yaw):
    """Return the REP-103 yaw quaternion (0, 0, sin(yaw/2), cos(yaw/2)) (SPEC §6)."""
    half = 0.5 * float(yaw)
    return Quaternion(x=0.0, y=0.0, z=math.sin(half), w=math.cos(half))


def quaternion_to_yaw(q):
    """
    Return the yaw (rad, [-pi, pi]) of a quaternion, i.e. the rotation about z.

    Raises ValueError for a non-finite or zero quaternion.
    """
    comps = (q.x, q.y, q.z, q.w)
    norm = math.sqrt(sum(c * c for c in comps))
    if not math.isfinite(norm) or norm == 0.0:
        raise ValueError(f'quaternion must be finite and non-zero, got {comps}')
    x, y, z, w = (c / norm for c in comps)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_to_true_deg(q):
    """Return the true heading (deg, clockwise from north) of a yaw quaternion."""
    return yaw_to_true_deg(quaternion_to_yaw(q))


# --- PointCloud2 <-> grid arrays ----------------------------------------------

def pack_cloud(x, y, t, values, frame_id, stamp_ns):
    """
    Return an organized PointCloud2 of a grid (SPEC §6 layout).

    ``x`` (nx,), ``y`` (ny,), ``t`` (nt,) and ``values``, a dict
    name -> (nt, ny, nx) array, written as FLOAT32 fields ``x, y, t`` then
    the values in dict order, little- or big-endian as this machine.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    t = np.asarray(t, dtype=float)
    nx, ny, nt = x.size, y.size, t.size
    names = ('x', 'y', 't') + tuple(values)
    grid = np.empty((nt, ny, nx, len(names)), dtype=np.float32)
    grid[..., 0] = x[None, None, :]
    grid[..., 1] = y[None, :, None]
    grid[..., 2] = t[:, None, None]
    for k, name in enumerate(values, start=3):
        arr = np.asarray(values[name], dtype=float)
        if arr.shape != (nt, ny, nx):
            raise ValueError(f'{name} must have shape {(nt, ny, nx)}, got {arr.shape}')
        grid[..., k] = arr
    msg = PointCloud2()
    msg.header.frame_id = frame_id
    msg.header.stamp = ns_to_stamp(stamp_ns)
    msg.height = nt * ny
    msg.width = nx
    msg.fields = [PointField(name=name, offset=_FLOAT32_SIZE * k,
                             datatype=PointField.FLOAT32, count=1)
                  for k, name in enumerate(names)]
    msg.is_bigendian = sys.byteorder == 'big'
    msg.point_step = _FLOAT32_SIZE * len(names)
    msg.row_step = msg.point_step * nx
    msg.data = grid.tobytes()
    msg.is_dense = bool(np.isfinite(grid).all())
    return msg


def _refuse(code, what, reason):
    raise MessageError(code, f'{what}: {reason}')


def unpack_cloud(msg, required, optional=(), frame_id=None, code=ErrorCode.UNKNOWN,
                 what='cloud'):
    """
    Decode and validate an organized field cloud; return ``(x, y, t, values, stamp_ns)``.

    ``values`` maps each required (and present optional) name other than
    x, y, t to a read-only float32 (nt, ny, nx) view of the message.  Checks the frame, the field
    names, datatypes, counts and offsets, point_step, row_step, the data
    length, the byte order, finite coordinates, a rectilinear strictly
    increasing grid of cells at least MIN_GRID_STEP_M apart and one time
    per slab.  Raises MessageError with
    ``code`` (or FRAME_MISMATCH) and a reason starting with ``what``.
    """
    if frame_id is not None and msg.header.frame_id != frame_id:
        _refuse(ErrorCode.FRAME_MISMATCH, what,
                f'frame_id must be {frame_id!r}, got {msg.header.frame_id!r}')
    width, height = int(msg.width), int(msg.height)
    if width < 1 or height < 1:
        _refuse(code, what, f'width and height must be >= 1, got {width}x{height}')
    by_name = {}
    for f in msg.fields:
        if f.name in by_name:
            _refuse(code, what, f'field {f.name!r} appears twice')
        by_name[f.name] = f
    wanted = list(required) + [n for n in optional if n in by_name]
    missing = [n for n in required if n not in by_name]
    if missing:
        _refuse(code, what, f'missing field(s) {missing}; has {sorted(by_name)}')
    point_step = int(msg.point_step)
    spans = []
    for name in wanted:
        f = by_name[name]
        if f.datatype != PointField.FLOAT32 or f.count != 1:
            _refuse(code, what, f'field {name!r} must be FLOAT32 (7) with count 1, '
                    f'got datatype {f.datatype} count {f.count}')
        if f.offset + _FLOAT32_SIZE > point_step:
            _refuse(code, what, f'field {name!r} at offset {f.offset} does not fit '
                    f'point_step {point_step}')
        spans.append((int(f.offset), name))
    spans.sort()
    for (o1, n1), (o2, n2) in zip(spans, spans[1:]):
        if o2 < o1 + _FLOAT32_SIZE:
            _refuse(code, what, f'fields {n1!r} and {n2!r} overlap (offsets {o1}, {o2})')
    if int(msg.row_step) != point_step * width:
        _refuse(code, what, f'row_step must be point_step*width = {point_step * width}, '
                f'got {msg.row_step}')
    nbytes = len(msg.data)
    if nbytes != int(msg.row_step) * height:
        _refuse(code, what, f'data length must be row_step*height = '
                f'{int(msg.row_step) * height}, got {nbytes}')
    order = '>' if msg.is_bigendian else '<'
    dtype = np.dtype({'names': wanted, 'formats': [order + 'f4'] * len(wanted),
                      'offsets': [int(by_name[n].offset) for n in wanted],
                      'itemsize': point_step})
    points = np.frombuffer(msg.data, dtype=dtype).reshape(height, width)
    # The checks read the float32 values in place (no float64 copy of a whole grid).
    xs, ys, ts = points['x'], points['y'], points['t']
    for name, arr in (('x', xs), ('y', ys), ('t', ts)):
        if not np.isfinite(arr).all():
            bad = np.argwhere(~np.isfinite(arr))[0]
            _refuse(code, what, f'{name} is not finite at row {bad[0]}, column {bad[1]}')
    x = xs[0].astype(float)
    if not (xs == xs[0][None, :]).all():
        _refuse(code, what, 'x must be the same in every row (organized grid)')
    if width > 1 and not (np.diff(x) > 0).all():
        _refuse(code, what, 'x must increase strictly along a row')
    col = ys[:, 0].astype(float)
    if not (ys == ys[:, :1]).all():
        _refuse(code, what, 'y must be the same along every row')
    drops = np.flatnonzero(np.diff(col) <= 0)
    ny = int(drops[0]) + 1 if drops.size else height
    if height % ny:
        _refuse(code, what, f'height {height} is not a multiple of the {ny} rows of a slab')
    nt = height // ny
    y = col[:ny]
    if not (col.reshape(nt, ny) == y[None, :]).all():
        _refuse(code, what, f'every slab must repeat the same {ny} increasing y rows')
    ts = ts.reshape(nt, ny * width)
    if not (ts == ts[:, :1]).all():
        _refuse(code, what, 't must be equal within each ny×nx slab')
    t = ts[:, 0].astype(float)
    if nt > 1 and not (np.diff(t) > 0).all():
        _refuse(code, what, f't must increase strictly from slab to slab, got {t.tolist()}')
    for name, axis in (('x', x), ('y', y)):
        _check_steps(axis, name, what, code)
    # float32 views of the message: the fields make their one float64 copy of them.
    values = {name: points[name].reshape(nt, ny, width)
              for name in wanted if name not in ('x', 'y', 't')}
    return x, y, t, values, stamp_to_ns(msg.header.stamp)


def _check_steps(axis, name, what, code):
    """Refuse an axis whose cell centres lie closer than MIN_GRID_STEP_M (a degenerate box)."""
    steps = np.diff(axis)
    small = np.flatnonzero(steps < MIN_GRID_STEP_M)
    if small.size:
        k = int(small[0])
        _refuse(code, what, f'{name} spacing {num(steps[k])} m (from {num(axis[k])} to '
                f'{num(axis[k + 1])} m) is below {num(MIN_GRID_STEP_M)} m: a degenerate box '
                f'[{num(axis[0])}, {num(axis[-1])}] m')


def wave_field_to_cloud(field, frame_id='map', stamp_ns=0):
    """Return a ``wave_field`` PointCloud2 of a :class:`fields.WaveField`."""
    values = {'hs': field.hs, 'wave_dir_x': field.dir_x, 'wave_dir_y': field.dir_y}
    if getattr(field, 'tp', None) is not None:
        values['tp'] = field.tp
    return pack_cloud(field.x, field.y, field.t, values, frame_id, stamp_ns)


def _float64(values):
    """Return a float64 copy of float32 ``values`` (a signalling NaN: quiet, no warning)."""
    with np.errstate(invalid='ignore'):
        return np.array(values, dtype=float)


def cloud_to_wave_field(msg, frame_id='map'):
    """
    Decode a ``wave_field`` cloud into ``(WaveField, stamp_ns)``.

    NaN ``hs`` marks cells without sea-state data (not navigable); the wave
    direction there carries no information and is set to (1, 0) so that the
    field's "every other value finite" rule holds.  Direction vectors are
    stored as unit vectors: a length within ``[MIN_DIRECTION_LENGTH,
    MAX_DIRECTION_LENGTH]`` is normalised, any other refused naming the cell;
    (0, 0) only where hs is 0.  Each value is copied once to float64 (exact:
    the message's float32), checked in place and handed to the field
    uncopied; the message's data is not referenced by the field (it may be
    released, :func:`release_data`).  Raises MessageError
    (INVALID_WAVE_FIELD or FRAME_MISMATCH).
    """
    code = ErrorCode.INVALID_WAVE_FIELD
    x, y, t, v, stamp = unpack_cloud(msg, WAVE_FIELD_NAMES, WAVE_FIELD_OPTIONAL,
                                     frame_id, code, 'wave_field')
    hs, dir_x, dir_y = (_float64(v[name]) for name in ('hs', 'wave_dir_x', 'wave_dir_y'))
    tp = _float64(v['tp']) if 'tp' in v else None
    del v
    dry = np.isnan(hs)
    if dry.any():
        dir_x[dry] = 1.0
        dir_y[dry] = 0.0
        if tp is not None:
            tp[dry & ~np.isfinite(tp)] = 0.0
    del dry
    zero = (dir_x == 0.0) & (dir_y == 0.0)
    missing = zero & (hs > 0.0)
    if missing.any():
        k = tuple(int(i) for i in np.argwhere(missing)[0])
        _refuse(code, 'wave_field', f'wave_dir_x, wave_dir_y must not be (0, 0) where hs > 0, '
                f'got (0, 0) with hs {float(hs[k])!r} at index {k}')
    del missing
    for slab in range(hs.shape[0]):      # a slab's temporaries at a time, not the field's
        with np.errstate(over='ignore', invalid='ignore'):
            length = np.hypot(dir_x[slab], dir_y[slab])
        off = ~zero[slab] & ~((length >= MIN_DIRECTION_LENGTH) &
                              (length <= MAX_DIRECTION_LENGTH))
        if off.any():
            j, i = (int(a) for a in np.argwhere(off)[0])
            _refuse(code, 'wave_field', f'(wave_dir_x, wave_dir_y) must be a unit vector (a '
                    f'length in [{MIN_DIRECTION_LENGTH}, {MAX_DIRECTION_LENGTH}] is '
                    f'normalised), got length {num(float(length[j, i]))} at index '
                    f'{(slab, j, i)}')
    del zero
    for values in (hs, dir_x, dir_y, tp):
        if values is not None:
            values.setflags(write=False)    # the field's own: taken as they are
    try:
        field = fields.WaveField(x, y, hs, dir_x, dir_y, tp=tp, t=t)
    except ValueError as err:
        # The field's names for the message's (dir_x is wave_dir_x on the wire).
        reason = str(err).replace('dir_x', 'wave_dir_x').replace('dir_y', 'wave_dir_y')
        raise MessageError(code, f'wave_field: {reason}') from None
    return field, stamp


def release_data(msg):
    """
    Empty a decoded message's ``data`` (a PointCloud2's or an OccupancyGrid's), in place.

    The decoded field holds copies of its own, so the message's bytes (the
    size of the whole forecast) need not live on while the field is
    prepared; the message must not be decoded again.
    """
    msg.data = []


def current_field_to_cloud(field, frame_id='map', stamp_ns=0):
    """Return a ``current_field`` PointCloud2 of a :class:`fields.CurrentField`."""
    return pack_cloud(field.x, field.y, field.t, {'u': field.u, 'v': field.v},
                      frame_id, stamp_ns)


def cloud_to_current_field(msg, frame_id='map'):
    """
    Decode a ``current_field`` cloud into ``(CurrentField, stamp_ns)``.

    Raises MessageError (INVALID_CURRENT_FIELD or FRAME_MISMATCH).
    """
    code = ErrorCode.INVALID_CURRENT_FIELD
    x, y, t, v, stamp = unpack_cloud(msg, CURRENT_FIELD_NAMES, (), frame_id, code,
                                     'current_field')
    try:
        field = fields.CurrentField(x, y, v['u'], v['v'], t=t)
    except ValueError as err:
        raise MessageError(code, f'current_field: {err}') from None
    return field, stamp


def wind_field_to_cloud(field, frame_id='map', stamp_ns=0):
    """Return a ``wind_field`` PointCloud2 of a :class:`fields.WindField`."""
    return pack_cloud(field.x, field.y, field.t, {'u': field.u, 'v': field.v},
                      frame_id, stamp_ns)


def cloud_to_wind_field(msg, frame_id='map'):
    """
    Decode a ``wind_field`` cloud into ``(WindField, stamp_ns)`` (the currents' checks).

    Raises MessageError (INVALID_WIND_FIELD or FRAME_MISMATCH).
    """
    code = ErrorCode.INVALID_WIND_FIELD
    x, y, t, v, stamp = unpack_cloud(msg, WIND_FIELD_NAMES, (), frame_id, code, 'wind_field')
    try:
        field = fields.WindField(x, y, v['u'], v['v'], t=t)
    except ValueError as err:
        raise MessageError(code, f'wind_field: {err}') from None
    return field, stamp


# --- OccupancyGrid <-> LandMask -----------------------------------------------

def land_mask_to_grid(mask, frame_id='map', stamp_ns=0):
    """
    Return an OccupancyGrid (0 sea, 100 land) of a :class:`fields.LandMask`.

    The mask's cells must be square and evenly spaced (an OccupancyGrid has
    one resolution); raises ValueError otherwise.
    """
    x = np.asarray(mask.x, dtype=float)
    y = np.asarray(mask.y, dtype=float)
    steps = np.concatenate([np.diff(x), np.diff(y)])
    if steps.size == 0 or not np.allclose(steps, steps[0], rtol=1e-9, atol=0.0):
        raise ValueError('mask must have square, evenly spaced cells for an OccupancyGrid')
    res = float(steps[0])
    msg = OccupancyGrid()
    msg.header.frame_id = frame_id
    msg.header.stamp = ns_to_stamp(stamp_ns)
    msg.info.map_load_time = msg.header.stamp
    msg.info.resolution = res
    msg.info.width = x.size
    msg.info.height = y.size
    msg.info.origin.position.x = x[0] - 0.5 * res
    msg.info.origin.position.y = y[0] - 0.5 * res
    msg.data = np.where(np.asarray(mask.land, dtype=bool), 100, 0).astype(np.int8).ravel()\
        .tolist()
    return msg


def grid_to_land_mask(msg, frame_id='map', unknown_is_land=False):
    """
    Decode a ``land_mask`` OccupancyGrid into ``(LandMask, stamp_ns)``.

    Values >= 50 are land, 0..49 sea, -1 unknown (land only if
    ``unknown_is_land``).  The grid must not be rotated.  Raises MessageError
    (INVALID_LAND_MASK or FRAME_MISMATCH).
    """
    code = ErrorCode.INVALID_LAND_MASK
    what = 'land_mask'
    if msg.header.frame_id != frame_id:
        _refuse(ErrorCode.FRAME_MISMATCH, what,
                f'frame_id must be {frame_id!r}, got {msg.header.frame_id!r}')
    info = msg.info
    width, height, res = int(info.width), int(info.height), float(info.resolution)
    if width < 1 or height < 1:
        _refuse(code, what, f'width and height must be >= 1, got {width}x{height}')
    if not (math.isfinite(res) and res >= MIN_GRID_STEP_M):
        _refuse(code, what, f'resolution must be finite and >= {num(MIN_GRID_STEP_M)} m, '
                f'got {num(res)}')
    if len(msg.data) != width * height:
        _refuse(code, what, f'data length must be width*height = {width * height}, '
                f'got {len(msg.data)}')
    pos, q = info.origin.position, info.origin.orientation
    if not all(math.isfinite(c) for c in (pos.x, pos.y, q.x, q.y, q.z, q.w)):
        _refuse(code, what, 'origin must be finite')
    try:
        yaw = quaternion_to_yaw(q)
    except ValueError as err:
        _refuse(code, what, f'origin orientation: {err}')
    if abs(yaw) > 1e-9 or abs(q.x) > 1e-9 or abs(q.y) > 1e-9:
        _refuse(code, what, f'origin must not be rotated, got yaw {yaw} rad')
    data = np.asarray(msg.data, dtype=np.int8).reshape(height, width)
    bad = (data < -1) | (data > 100)
    if bad.any():
        _refuse(code, what, f'cell values must be -1..100, got {int(data[bad][0])}')
    land = data >= LAND_THRESHOLD
    if unknown_is_land:
        land |= data == -1
    x = pos.x + (np.arange(width) + 0.5) * res
    y = pos.y + (np.arange(height) + 0.5) * res
    try:
        mask = fields.LandMask(x, y, land)
    except ValueError as err:
        raise MessageError(code, f'{what}: {err}') from None
    return mask, stamp_to_ns(msg.header.stamp)


# --- poses and paths ----------------------------------------------------------

def pose_xy(msg, frame_id='map', what='pose'):
    """
    Return the chart position (x, y) in metres of a PoseStamped.

    Raises MessageError (FRAME_MISMATCH, or INVALID_POSE for a non-finite
    position).
    """
    if msg.header.frame_id != frame_id:
        _refuse(ErrorCode.FRAME_MISMATCH, what,
                f'frame_id must be {frame_id!r}, got {msg.header.frame_id!r}')
    p = msg.pose.position
    if not (math.isfinite(p.x) and math.isfinite(p.y)):
        _refuse(ErrorCode.INVALID_POSE, what,
                f'position must be finite, got ({num(p.x)}, {num(p.y)})')
    return float(p.x), float(p.y)


def xy_to_pose(xy, frame_id='map', stamp_ns=0):
    """Return a PoseStamped at chart position ``xy`` (m), unit orientation; pose_xy's inverse."""
    pose = PoseStamped()
    pose.header.frame_id = frame_id
    pose.header.stamp = ns_to_stamp(stamp_ns)
    pose.pose.position.x, pose.pose.position.y = (float(v) for v in xy)
    pose.pose.orientation.w = 1.0
    return pose


def arrays_to_path(xy, eta_s, heading, frame_id, departure_ns):
    """
    Return a nav_msgs/Path of waypoints (SPEC §6).

    ``header.stamp`` is the departure, ``poses[k].header.stamp`` the ETA
    ``departure + eta_s[k]``, the orientation the yaw quaternion of
    ``heading[k]`` (heading to steer on the leg leaving waypoint k).
    """
    xy = np.asarray(xy, dtype=float)
    eta_s = np.asarray(eta_s, dtype=float)
    heading = np.asarray(heading, dtype=float)
    path = Path()
    path.header.frame_id = frame_id
    path.header.stamp = ns_to_stamp(departure_ns)
    for (px, py), eta, yaw in zip(xy, eta_s, heading):
        pose = PoseStamped()
        pose.header.frame_id = frame_id
        pose.header.stamp = ns_to_stamp(departure_ns + seconds_to_ns(eta))
        pose.pose.position.x = float(px)
        pose.pose.position.y = float(py)
        pose.pose.orientation = yaw_to_quaternion(yaw)
        path.poses.append(pose)
    return path


def route_to_path(route, frame_id, departure_ns):
    """Return the planned path of a solver ``Route`` (xy, eta_s, heading)."""
    return arrays_to_path(route.xy, route.eta_s, route.heading, frame_id, departure_ns)


def path_to_arrays(path):
    """
    Return ``(xy, eta_s, heading, departure_ns)`` of a Path: the inverse of arrays_to_path.

    ``eta_s`` are seconds after the path's header stamp.
    """
    dep = stamp_to_ns(path.header.stamp)
    xy = np.array([[p.pose.position.x, p.pose.position.y] for p in path.poses], dtype=float)
    eta = np.array([(stamp_to_ns(p.header.stamp) - dep) / _NS for p in path.poses])
    heading = np.array([quaternion_to_yaw(p.pose.orientation) for p in path.poses])
    return xy.reshape(-1, 2), eta, heading, dep


# --- markers and diagnostics --------------------------------------------------

def waypoint_label(yaw, eta_ns, true_deg=None):
    """
    Return a label such as ``047.6°T 2026-01-15 06:00Z`` (heading true, ETA UTC).

    ``true_deg`` overrides the true heading (e.g. corrected for the chart's
    meridian convergence); by default it is (90° − yaw) mod 360° (SPEC §6).
    """
    true_deg = yaw_to_true_deg(yaw) if true_deg is None else float(true_deg)
    return f'{true_deg:05.1f}°T {ns_to_utc(eta_ns):%Y-%m-%d %H:%MZ}'


def route_markers(path, label_every=1, namespace='route', scale_m=20000.0, true_heading=None):
    """
    Return a MarkerArray for a planned path: a line strip and text labels.

    The first marker deletes earlier ones; labels (heading to steer in
    degrees true, ETA in UTC) sit on every ``label_every``-th waypoint and
    on the last.  ``scale_m`` is the line width and text height on the chart;
    ``true_heading(yaw, x, y) -> degrees`` converts a yaw at a waypoint to
    degrees true (default (90° − yaw) mod 360°).
    """
    if int(label_every) < 1:
        raise ValueError(f'label_every must be >= 1, got {label_every}')
    header = path.header
    clear = Marker(action=Marker.DELETEALL)
    clear.header = header
    clear.ns = namespace
    line = Marker(type=Marker.LINE_STRIP, action=Marker.ADD, id=0)
    line.header = header
    line.ns = namespace
    line.scale.x = float(scale_m)
    line.color.r, line.color.g, line.color.b, line.color.a = 1.0, 0.5, 0.0, 1.0
    line.pose.orientation.w = 1.0
    line.points = [p.pose.position for p in path.poses]
    markers = [clear, line]
    last = len(path.poses) - 1
    for k, pose in enumerate(path.poses):
        if k % int(label_every) and k != last:
            continue
        text = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, id=k + 1)
        text.header = header
        text.ns = namespace
        text.pose.position = pose.pose.position
        text.pose.orientation.w = 1.0
        text.scale.z = float(scale_m)
        text.color.r = text.color.g = text.color.b = text.color.a = 1.0
        yaw = quaternion_to_yaw(pose.pose.orientation)
        p = pose.pose.position
        text.text = waypoint_label(yaw, stamp_to_ns(pose.header.stamp),
                                   None if true_heading is None else true_heading(yaw, p.x, p.y))
        markers.append(text)
    return MarkerArray(markers=markers)


def _value_text(value):
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return f'{value:.6g}'
    return str(value)


def diagnostic_status(name, hardware_id, level, message, values):
    """Return a DiagnosticStatus whose values are the (key, value) pairs of ``values``."""
    return DiagnosticStatus(level=bytes([int(level)]) if isinstance(level, int) else level,
                            name=name, message=message, hardware_id=hardware_id,
                            values=[KeyValue(key=str(k), value=_value_text(v))
                                    for k, v in values.items()])


# --- plausibility at the door (issue #9) ---------------------------------------

def check_stamp(stamp_ns, what, code):
    """Raise MessageError unless a header stamp lies in [0, MAX_STAMP_S] s."""
    sec = int(stamp_ns) // _NS
    if not 0 <= sec <= MAX_STAMP_S:
        _refuse(code, what, f'header.stamp must be within [0, {MAX_STAMP_S}] s, got {sec} s')


def check_time_axis(t, what, code):
    """Raise MessageError unless slab times lie within ±MAX_FORECAST_S, MIN_SLAB_STEP_S apart."""
    t = np.asarray(t, dtype=float)
    big = np.flatnonzero(np.abs(t) > MAX_FORECAST_S)
    if big.size:
        _refuse(code, what, f't must be within ±{MAX_FORECAST_S} s of header.stamp, got '
                f'{num(t[big[0]])} s in slab {int(big[0])}')
    steps = np.diff(t)
    close = np.flatnonzero(steps < MIN_SLAB_STEP_S)
    if close.size:
        k = int(close[0])
        _refuse(code, what, f'slabs must be >= {num(MIN_SLAB_STEP_S)} s apart, got '
                f'{num(t[k])} s then {num(t[k + 1])} s')


def check_on_chart(x, y, chart, what, code):
    """
    Raise MessageError unless every point (x, y) (m) lies in the chart's valid domain.

    Finite, within MAX_CHART_M of the origin and, on a Lambert chart
    (``chart`` not None), at most MAX_LAT_DEG from the equator and mapped
    back onto itself by the projection to within ROUND_TRIP_M.
    """
    x = np.atleast_1d(np.asarray(x, dtype=float)).ravel()
    y = np.atleast_1d(np.asarray(y, dtype=float)).ravel()
    bad = np.flatnonzero(~(np.isfinite(x) & np.isfinite(y))
                         | (np.abs(x) > MAX_CHART_M) | (np.abs(y) > MAX_CHART_M))
    if bad.size:
        k = int(bad[0])
        _refuse(code, what, f'({num(x[k])}, {num(y[k])}) m is outside the chart: |x|, |y| '
                f'must be <= {num(MAX_CHART_M)} m')
    if chart is None:
        return
    try:
        lat, _ = chart.to_geographic(x, y)
        lat = np.atleast_1d(lat)
    except Exception as err:  # noqa: B902 - PROJ may raise its own errors
        _refuse(code, what, f'({num(x[0])}, {num(y[0])}) m ...: no position on the chart '
                f'({str(err)[:80]})')
    polar = np.flatnonzero(~(np.abs(lat) <= MAX_LAT_DEG))
    if polar.size:
        k = int(polar[0])
        _refuse(code, what, f'({num(x[k])}, {num(y[k])}) m lies at latitude {num(lat[k])} deg:'
                f' the chart is valid within ±{num(MAX_LAT_DEG)} deg')
    try:
        lat, lon = chart.to_geographic(x, y)
        bx, by = chart.to_chart(lat, lon)
        miss = np.hypot(np.atleast_1d(bx) - x, np.atleast_1d(by) - y)
    except Exception as err:  # noqa: B902 - PROJ may raise its own errors
        _refuse(code, what, f'({num(x[0])}, {num(y[0])}) m ...: no position on the chart '
                f'({str(err)[:80]})')
    off = np.flatnonzero(~(miss <= ROUND_TRIP_M))
    if off.size:
        k = int(off[0])
        _refuse(code, what, f'({num(x[k])}, {num(y[k])}) m is outside the valid domain of '
                f'the chart (it projects back {num(miss[k])} m away)')


def check_box_on_chart(x_range, y_range, chart, what, code, n=17):
    """Raise MessageError unless an n×n grid over the box x_range × y_range is on the chart."""
    gx, gy = np.meshgrid(np.linspace(*map(float, x_range), n),
                         np.linspace(*map(float, y_range), n))
    check_on_chart(gx, gy, chart, what, code)


def check_wave_values(field, max_hs_m, what='wave_field'):
    """Raise MessageError if a wave height exceeds ``max_hs_m`` or a period MAX_TP_S."""
    code = ErrorCode.INVALID_WAVE_FIELD
    hs = field.hs
    high = np.flatnonzero(hs.ravel() > max_hs_m)
    if high.size:
        k = int(high[0])
        _refuse(code, what, f'hs {num(hs.flat[k])} m exceeds the plausible '
                f'limits.max_field_wave_height_m {num(max_hs_m)} m at cell {k}')
    if field.tp is not None:
        slow = np.flatnonzero(field.tp.ravel() > MAX_TP_S)
        if slow.size:
            k = int(slow[0])
            _refuse(code, what, f'tp {num(field.tp.flat[k])} s exceeds {num(MAX_TP_S)} s '
                    f'at cell {k}')


def _check_vector_speed(field, max_speed_ms, code, what, name, parameter):
    """Raise MessageError (``code``) at the first cell faster than ``max_speed_ms`` (m/s)."""
    speed = np.hypot(field.u, field.v).ravel()
    fast = np.flatnonzero(~(speed <= max_speed_ms))
    if fast.size:
        k = int(fast[0])
        _refuse(code, what, f'{name} speed {num(speed[k])} m/s exceeds {parameter} '
                f'({num(max_speed_ms)} m/s) at cell {k}')


def check_current_values(field, max_speed_ms, what='current_field'):
    """Raise MessageError if a current is faster than ``max_speed_ms`` (m/s)."""
    _check_vector_speed(field, max_speed_ms, ErrorCode.INVALID_CURRENT_FIELD, what, 'current',
                        'limits.max_current_speed_kn')


def check_wind_values(field, max_speed_ms, what='wind_field'):
    """Raise MessageError if a wind is faster than ``max_speed_ms`` (m/s)."""
    _check_vector_speed(field, max_speed_ms, ErrorCode.INVALID_WIND_FIELD, what, 'wind',
                        'limits.max_wind_speed_kn')

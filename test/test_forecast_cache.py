# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The forecast cache: a later read of the same file is the first one's, bit for bit (issue 17)."""

import contextlib
import datetime as dt
import os
import pickle
import signal
import socket
import subprocess
import sys

import numpy as np
import pytest
from ship_routing.files import forecast, forecast_cache, scenario
from ship_routing.files import forecast_writer as fw
from ship_routing.sea import fields
from ship_routing.sea.fields import CurrentField, WaveField

REF = dt.datetime(2026, 1, 15, tzinfo=dt.timezone.utc)
LAT = np.arange(55.0, 29.99, -0.5)         # the publishers' habit: north first
LON = np.arange(-50.0, -5.0, 0.5)


def _waves(path, hs=3.0, gap=True):
    """Write WAVEWATCH III-style waves: ``hs`` m from 250°, a block without data (land)."""
    shape = (3, LAT.size, LON.size)
    height = np.full(shape, hs)
    height += 0.01 * np.arange(LON.size)                # not uniform: the splines matter
    if gap:
        height[:, 10:14, 30:35] = np.nan
    fw.write_grib_waves(path, LAT, LON, (0, 24, 48),
                        {'hs': height, 'dir': np.full(shape, 250.0), 'tp': np.full(shape, 9.0)},
                        REF)


def _currents(path):
    """Write Copernicus Marine currents: 0.3 m/s toward 045°, masked in a block (land)."""
    times = [REF + dt.timedelta(hours=h) for h in (0, 48)]
    u = np.full((2, 2, LAT.size, LON.size), 0.2)
    u[..., 20:23, 40:44] = np.nan
    fw.write_netcdf_currents(path, LAT, LON, times, u, u)


def _scenario_dict(folder):
    return {'from': [45.0, -35.0], 'to': [40.0, -20.0], 'ship': {'model': 'eq13'},
            'departure': '2026-01-15T06:00:00Z', 'land': 'none', 'solver': {'spacing_nm': 60},
            'sea': {'waves': {'type': 'grib', 'path': str(folder / 'waves.grib2')},
                    'currents': {'type': 'netcdf', 'path': str(folder / 'currents.nc')}}}


@pytest.fixture
def files(tmp_path, monkeypatch):
    """Forecast files in ``tmp_path``, the cache on in ``tmp_path/cache``; the readers counted."""
    monkeypatch.setenv('SHIP_ROUTING_CACHE_DIR', str(tmp_path / 'cache'))
    monkeypatch.setenv(forecast_cache.ENABLE_ENV, '1')
    _waves(tmp_path / 'waves.grib2')
    _currents(tmp_path / 'currents.nc')
    reads = []
    for name in ('read_waves', 'read_currents'):
        original = getattr(forecast, name)

        def counted(*args, _original=original, _name=name, **kw):
            reads.append(_name)
            return _original(*args, **kw)
        monkeypatch.setattr(forecast, name, counted)
    return tmp_path, reads


def _state(obj):
    """
    Return the state of a field or mask, arrays with their flags, for comparison.

    A field's as it pickles it: the splines fitted, not the slabs still to fit.
    """
    state = obj.__getstate__()
    out = {}
    for key, value in sorted((state if isinstance(state, dict) else vars(obj)).items()):
        if isinstance(value, np.ndarray):
            out[key] = (value.dtype.str, value.shape, value.flags.writeable,
                        value.flags.c_contiguous, value.tobytes())
        else:
            out[key] = value
    return out


def _same_forecasts(a, b):
    assert [role for role, _ in a.forecasts] == [role for role, _ in b.forecasts]
    for (_, fa), (_, fb) in zip(a.forecasts, b.forecasts):
        assert _state(fa.field) == _state(fb.field)
        assert _state(fa.missing) == _state(fb.missing)
        for name in ('reference_utc', 'source', 'variables', 'box_lonlat', 'notes'):
            assert getattr(fa, name) == getattr(fb, name)
    assert [_state(m) for m in a.opened] == [_state(m) for m in b.opened]
    assert a.notes == b.notes


def test_a_second_read_is_the_cached_first_bit_for_bit_and_plans_the_same_route(files):
    """The file is read once; the cached forecasts, splines, fill and route are the first's."""
    folder, reads = files
    first = scenario.scenario_from_dict(_scenario_dict(folder))
    assert reads == ['read_waves', 'read_currents']
    assert len(os.listdir(folder / 'cache' / forecast_cache.SUBDIR)) == 2
    # The fill opened cells in both fields (the entries hold what it opened, too).
    assert len(first.opened) == 2 and all(m.land.any() for m in first.opened)
    second = scenario.scenario_from_dict(_scenario_dict(folder))
    assert reads == ['read_waves', 'read_currents']          # not read again
    _same_forecasts(first, second)
    # Mapped, not copied: the values live in the cache file's pages.
    base = second.forecasts[0][1].field.hs
    while isinstance(base, np.ndarray):
        base = base.base
    assert isinstance(base, memoryview)
    got, want = second.plan(), first.plan()
    assert got.travel_time_s == want.travel_time_s
    assert np.array_equal(got.xy, want.xy)


def test_the_cache_off_and_an_unwritable_cache_read_the_file_with_the_same_result(
        files, monkeypatch):
    folder, reads = files
    cached = scenario.scenario_from_dict(_scenario_dict(folder))
    monkeypatch.setenv(forecast_cache.ENABLE_ENV, '0')
    off = scenario.scenario_from_dict(_scenario_dict(folder))
    assert reads == ['read_waves', 'read_currents'] * 2
    _same_forecasts(cached, off)
    blocked = folder / 'not-a-directory'
    blocked.write_text('x', encoding='utf-8')
    monkeypatch.setenv(forecast_cache.ENABLE_ENV, '1')
    monkeypatch.setenv('SHIP_ROUTING_CACHE_DIR', str(blocked))
    unwritable = scenario.scenario_from_dict(_scenario_dict(folder))
    assert reads == ['read_waves', 'read_currents'] * 3
    _same_forecasts(cached, unwritable)


def test_a_file_rewritten_with_its_old_size_and_time_is_read_again(files):
    """The key is the content: new values of the same size and mtime are never the stale ones."""
    folder, reads = files
    path = folder / 'waves.grib2'
    first = scenario.scenario_from_dict(_scenario_dict(folder))
    stat = os.stat(path)
    _waves(path, hs=4.0)
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert os.stat(path).st_size == stat.st_size and os.stat(path).st_mtime_ns == \
        stat.st_mtime_ns
    second = scenario.scenario_from_dict(_scenario_dict(folder))
    assert reads == ['read_waves', 'read_currents', 'read_waves']   # currents still cached
    hs1, hs2 = (sc.forecasts[0][1].field.hs for sc in (first, second))
    np.testing.assert_allclose(np.nan_to_num(hs2 - hs1), np.where(np.isnan(hs1), 0.0, 1.0),
                               atol=1e-4)


def test_another_chart_route_or_fill_is_another_entry(files):
    folder, reads = files
    base = _scenario_dict(folder)
    scenario.scenario_from_dict(base)
    variants = [dict(base, sea=dict(base['sea'], sea_over_land_cells=1)),
                dict(base, to=[40.0, -21.0]),
                dict(base, chart={'earth': 'wgs84'})]
    for variant in variants:
        scenario.scenario_from_dict(variant)
    assert reads == ['read_waves', 'read_currents'] * 4
    assert len(os.listdir(folder / 'cache' / forecast_cache.SUBDIR)) == 8


def test_a_truncated_or_foreign_entry_is_read_again(files):
    folder, reads = files
    first = scenario.scenario_from_dict(_scenario_dict(folder))
    entries = sorted((folder / 'cache' / forecast_cache.SUBDIR).iterdir(),
                     key=lambda p: p.stat().st_size)
    small, big = entries
    with open(big, 'r+b') as stream:
        stream.truncate(big.stat().st_size // 2)
    small.write_bytes(b'not an entry')
    second = scenario.scenario_from_dict(_scenario_dict(folder))
    assert sorted(reads) == sorted(['read_waves', 'read_currents'] * 2)
    _same_forecasts(first, second)
    third = scenario.scenario_from_dict(_scenario_dict(folder))   # rewritten whole: a hit
    assert len(reads) == 4
    _same_forecasts(first, third)


def test_a_reading_error_is_raised_and_nothing_stored(files):
    folder, _ = files
    (folder / 'waves.grib2').write_bytes(b'GRIB' + bytes(100))
    with pytest.raises(ValueError, match='waves.grib2'):
        scenario.scenario_from_dict(_scenario_dict(folder))
    assert not (folder / 'cache' / forecast_cache.SUBDIR).exists() or not any(
        p.name.endswith('.fc') and not p.name.startswith('.')
        and p.stat().st_size > 5e5 for p in (folder / 'cache' / forecast_cache.SUBDIR).iterdir())


def test_entries_keep_the_flags_of_their_arrays_and_prune_drops_the_least_recent(tmp_path):
    ro = np.arange(5.0)
    ro.setflags(write=False)
    value = {'ro': ro, 'rw': np.arange(6.0).reshape(2, 3), 'empty': np.zeros(0),
             'mask': np.array([True, False]), 'plain': ('a', 1.5)}
    paths = [tmp_path / ('%d.fc' % k) for k in range(3)]
    for k, path in enumerate(paths):
        assert forecast_cache.store(str(path), value)
        os.utime(path, ns=(k * 10 ** 9, k * 10 ** 9))
    back = forecast_cache.load(str(paths[0]))
    assert back['plain'] == ('a', 1.5)
    for key in ('ro', 'rw', 'empty', 'mask'):
        assert back[key].dtype == value[key].dtype
        assert np.array_equal(back[key], value[key])
        assert back[key].flags.writeable == value[key].flags.writeable
        assert back[key].ctypes.data % 64 == 0 or back[key].size == 0
    back['rw'][0, 0] = 99.0                          # copy on write: the file keeps its value
    assert forecast_cache.load(str(paths[0]))['rw'][0, 0] == 0.0
    assert forecast_cache.load(str(tmp_path / 'absent.fc')) is None
    size = paths[0].stat().st_size
    forecast_cache.prune(str(tmp_path), max_bytes=2 * size)
    assert [p.exists() for p in paths] == [False, True, True]


KILLED_MID_WRITE = """
import os, signal, sys
import numpy as np
from ship_routing.files import forecast_cache

def killed(*args):   # the entry is written but not yet renamed into place: killed
    os.kill(os.getpid(), signal.SIGKILL)
forecast_cache.os.replace = killed
forecast_cache.store(sys.argv[1], {'hs': np.arange(1000.0)})
"""


def test_a_temporary_left_by_a_writer_killed_mid_write_is_removed_by_the_next_write(tmp_path):
    live = subprocess.Popen([sys.executable, '-c', 'import sys; sys.stdin.read()'],
                            stdin=subprocess.PIPE)
    try:
        killed = subprocess.Popen([sys.executable, '-c', KILLED_MID_WRITE,
                                   str(tmp_path / 'a.fc')])
        assert killed.wait(timeout=60) == -signal.SIGKILL
        (left,) = [p.name for p in tmp_path.iterdir()]       # the whole entry, hidden
        host = socket.gethostname()
        assert left.startswith(f'.{killed.pid}@{host}.') and left.endswith('.fc')
        assert (tmp_path / left).stat().st_size > 8000
        writing = tmp_path / f'.{live.pid}@{host}.abcd1234.fc'   # another live writer's
        writing.write_bytes(b'being written')
        assert forecast_cache.store(str(tmp_path / 'b.fc'), {'x': np.arange(3.0)})
        assert sorted(p.name for p in tmp_path.iterdir()) == sorted(['b.fc', writing.name])
    finally:
        live.kill()
        live.wait()


def _field():
    x, y, t = np.arange(6.0) * 1e4, np.arange(5.0) * 1e4, np.array([0.0, 3600.0, 7200.0])
    gx = np.broadcast_to(x, (3, 5, 6))
    hs = 2.0 + np.sin(gx / 3e4) + np.arange(3.0)[:, None, None]
    hs[1, 2, 3] = np.nan
    return WaveField(x, y, hs, np.cos(gx / 5e4), np.sin(gx / 5e4), tp=8.5 + 0.1 * gx / 1e4,
                     t=t)


def test_a_pickled_field_with_some_splines_fitted_fits_the_rest_as_a_fresh_one():
    """__getstate__ keeps the fitted coefficients only; the restored field extends them."""
    fresh, part = _field(), _field()
    part.fit_splines(3)
    back = pickle.loads(pickle.dumps(part))
    assert back._coef_fitted.shape[0] == 3
    x, y, t = np.array([1.5e4, 3.3e4]), np.array([1.2e4, 2.9e4]), np.array([100.0, 5000.0])
    got, want = back.sample(x, y, t), fresh.sample(x, y, t)    # fits the period's too
    for a, b in zip(got, want):
        assert np.array_equal(a, b, equal_nan=True)
    assert back._coef_fitted.shape[0] == 4


def test_with_times_moves_the_clock_and_shares_values_and_splines():
    field = _field()
    field.fit_splines()
    moved = field.with_times(field.t + 600.0)
    rebuilt = WaveField(field.x, field.y, field.hs, field.dir_x, field.dir_y, tp=field.tp,
                        t=field.t + 600.0)
    x, y = np.array([1.5e4, 3.3e4]), np.array([1.2e4, 2.9e4])
    for a, b in zip(moved.sample(x, y, np.array([700.0, 5600.0])),
                    rebuilt.sample(x, y, np.array([700.0, 5600.0]))):
        assert np.array_equal(a, b, equal_nan=True)
    assert moved.hs is field.hs and moved._coef_fitted is field._coef_fitted
    assert np.array_equal(field.t, [0.0, 3600.0, 7200.0])       # the original is unmoved
    with pytest.raises(ValueError, match='t must have 3 values'):
        field.with_times([0.0, 1.0])
    with pytest.raises(ValueError, match='t must increase strictly'):
        field.with_times([0.0, 2.0, 1.0])
    current = CurrentField(field.x, field.y, field.dir_x, field.dir_y, t=field.t)
    assert np.array_equal(current.with_times(field.t - 60.0).t, field.t - 60.0)


def test_the_period_s_splines_are_fitted_at_its_first_sample_whatever_the_plan_same_bits(
        files):
    """
    A plan that ignores the period and one that uses it share one entry, the period unfitted.

    eq13 never samples the period, IMO's high-wave attack does: both read the
    same entry (the file read once), which holds the period's values and the
    splines of hs and the direction only; a first sample of the period fits
    its splines, the same bits as a field fitted at once.
    """
    folder, reads = files
    ignores = scenario.scenario_from_dict(_scenario_dict(folder))
    uses = scenario.scenario_from_dict({**_scenario_dict(folder), 'ship': {
        'model': 'constant', 'speed_kn': 20.0, 'length_m': 100.0},
        'safety': {'high_wave_attack': 'avoid'}})
    assert uses.ship.uses_wave_period and not getattr(ignores.ship, 'uses_wave_period', False)
    assert reads == ['read_waves', 'read_currents']                 # once each
    assert len(os.listdir(folder / 'cache' / forecast_cache.SUBDIR)) == 2
    waves = ignores.forecasts[0][1].field
    for field in (waves, uses.forecasts[0][1].field):
        assert field.tp is not None and field._coef_count == 3   # as stored
    fresh = WaveField(waves.x, waves.y, waves.hs, waves.dir_x, waves.dir_y, tp=waves.tp,
                      t=waves.t)
    fresh.fit_splines()
    x0, x1 = waves.x[[3, -4]]
    y0, y1 = waves.y[[3, -4]]
    x = np.linspace(x0, x1, 57)
    y = np.linspace(y0, y1, 57)
    t = np.linspace(waves.t[0], waves.t[-1], 57)
    want = fresh.sample(x, y, t)
    assert np.isfinite(want.tp).sum() > 40
    for field in (waves, uses.forecasts[0][1].field):
        got = field.sample(x, y, t)                           # fits the period's now
        for a, b in zip(got, want):
            assert np.array_equal(a, b, equal_nan=True)
        assert field._coef_count == 4


@pytest.mark.parametrize('behind', [False, True], ids=['at-once', 'written-behind'])
def test_the_period_s_splines_fitted_once_are_kept_in_the_entry_for_the_next_read(
        files, spy, behind):
    """
    A first sample of the period writes its splines to the entry; the next read maps them.

    The entry holds then what a field fitted at once pickles (the values and
    all four splines, bit for bit) under the same key, and a later read samples
    the period without fitting anything; a read that ignores the period finds
    the same entry.
    """
    folder, reads = files
    entries = folder / 'cache' / forecast_cache.SUBDIR
    uses = {**_scenario_dict(folder), 'ship': {
        'model': 'constant', 'speed_kn': 20.0, 'length_m': 100.0},
        'safety': {'high_wave_attack': 'avoid'}}
    with forecast_cache.written_behind() if behind else contextlib.nullcontext():
        first = scenario.scenario_from_dict(uses).forecasts[0][1].field
        assert first._coef_count == 3
        x = np.linspace(first.x[3], first.x[-4], 57)
        y = np.linspace(first.y[3], first.y[-4], 57)
        t = np.linspace(first.t[0], first.t[-1], 57)
        want = first.sample(x, y, t)                          # fits the period's: kept
    fits = spy(fields, '_spline_coefficients')
    for ship in (uses, _scenario_dict(folder)):
        again = scenario.scenario_from_dict(ship).forecasts[0][1].field
        assert again._coef_count == 4                         # mapped from the entry
        for a, b in zip(again.sample(x, y, t), want):
            assert np.array_equal(a, b, equal_nan=True)
        assert _state(again) == _state(first)
    assert fits == [] and reads == ['read_waves', 'read_currents']
    assert len([p for p in entries.iterdir() if not p.name.startswith('.')]) == 2
    fresh = WaveField(first.x, first.y, first.hs, first.dir_x, first.dir_y, tp=first.tp,
                      t=first.t)
    fresh.fit_splines()
    assert _state(again) == _state(fresh)


def test_entries_written_behind_are_in_place_at_the_blocks_end_and_the_same(files, monkeypatch):
    """The caller goes on while a thread writes; the block ends with the entries as store's."""
    import threading
    folder, reads = files
    gate, started = threading.Event(), []
    write = forecast_cache._write

    def held(final, *job):
        started.append(final)
        assert gate.wait(60.0)
        return write(final, *job)

    monkeypatch.setattr(forecast_cache, '_write', held)
    entries = folder / 'cache' / forecast_cache.SUBDIR
    with forecast_cache.written_behind():
        first = scenario.scenario_from_dict(_scenario_dict(folder))
        assert len(started) == 2 and reads == ['read_waves', 'read_currents']
        assert not entries.exists() or not any(
            p.name.endswith('.fc') and not p.name.startswith('.') for p in entries.iterdir())
        gate.set()
        again = scenario.scenario_from_dict(_scenario_dict(folder))     # waits, then a hit
        assert reads == ['read_waves', 'read_currents']
    _same_forecasts(first, again)
    behind = {p.name: p.read_bytes() for p in entries.iterdir()}
    assert len(behind) == 2
    monkeypatch.setattr(forecast_cache, '_write', write)
    for name in behind:
        os.unlink(entries / name)
    scenario.scenario_from_dict(_scenario_dict(folder))                 # written at once
    assert {p.name: p.read_bytes() for p in entries.iterdir()} == behind
    assert forecast_cache._behind is None


def _counted_digests(monkeypatch):
    """Return the list of paths content_digest hashes from now on."""
    hashed = []
    original = forecast_cache.content_digest

    def counted(path):
        hashed.append(path)
        return original(path)
    monkeypatch.setattr(forecast_cache, 'content_digest', counted)
    return hashed


def test_a_files_digest_is_remembered_while_its_stat_is_unchanged(files, monkeypatch):
    """Hashed once; a rewrite of the same size with its old mtime moves ctime: hashed again."""
    import time
    folder, _ = files
    path = str(folder / 'waves.grib2')
    monkeypatch.setattr(forecast_cache, 'RACY_S', 0.3)
    time.sleep(0.4)                                     # the file is no longer racy
    hashed = _counted_digests(monkeypatch)
    first = forecast_cache.file_digest(path)
    assert hashed == [path]
    assert forecast_cache.file_digest(path) == first and hashed == [path]   # remembered
    memo = os.listdir(folder / 'cache' / forecast_cache.DIGESTS)
    assert len(memo) == 1
    stat = os.stat(path)
    _waves(path, hs=4.0)
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert (os.stat(path).st_size, os.stat(path).st_mtime_ns) == (stat.st_size,
                                                                  stat.st_mtime_ns)
    second = forecast_cache.file_digest(path)
    assert hashed == [path, path] and second != first
    hashed.clear()
    assert second == forecast_cache.content_digest(path)
    # Just rewritten (racy): hashed, not remembered, hashed again next time.
    assert forecast_cache.file_digest(path) == second and hashed == [path, path]
    assert forecast_cache.file_digest(path) == second and len(hashed) == 3


def test_a_damaged_digest_memo_is_hashed_again(files, monkeypatch):
    folder, _ = files
    path = str(folder / 'currents.nc')
    monkeypatch.setattr(forecast_cache, 'RACY_S', -1.0)   # remembered however recent
    hashed = _counted_digests(monkeypatch)
    digest = forecast_cache.file_digest(path)
    memo = folder / 'cache' / forecast_cache.DIGESTS
    (entry,) = memo.iterdir()
    for damage in (b'', b'\xff\xfe', entry.read_bytes()[:-10]):
        entry.write_bytes(damage)
        assert forecast_cache.file_digest(path) == digest
    assert len(hashed) == 4
    assert forecast_cache.file_digest(path) == digest and len(hashed) == 4

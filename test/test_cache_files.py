# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Cache files written atomically and pruned: the forecast's and the coastline's (issue 17)."""

import os
import socket
import subprocess
import sys

import numpy as np
from ship_routing import cache_files
from ship_routing.geo import coast_cache


def _dead_pid():
    """Return the pid of a process that has ended (and been waited for)."""
    child = subprocess.Popen([sys.executable, '-c', 'pass'])
    child.wait()
    return child.pid


def test_a_temporary_is_stale_when_its_writer_ended_or_it_is_an_hour_untouched():
    host, now = socket.gethostname(), 1.0e9
    fresh, old = now - 1.0, now - cache_files.STALE_TEMPORARY_S - 1.0
    dead, mine, parent = _dead_pid(), os.getpid(), os.getppid()
    cases = {  # name: (stale when fresh, stale when old)
        f'.{dead}@{host}.k2j4_x9a.fc': (True, True),      # its writer ended here
        f'.{parent}@{host}.k2j4_x9a.fc': (False, True),   # runs: a reused pid once old
        f'.{mine}@{host}.k2j4_x9a.fc': (False, False),    # this process' own
        f'.{dead}@elsewhere.k2j4_x9a.fc': (False, True),  # another host: by age only
        '.k2j4_x9a.fc': (False, True),                    # names no writer (older code)
        'entry.fc': (False, False),                       # an entry, not a temporary
        f'.{dead}@{host}.k2j4_x9a.lock': (False, False),  # not the cache's
    }
    for name, expected in cases.items():
        got = tuple(cache_files.stale_temporary(name, mtime, '.fc', now) for mtime in (fresh, old))
        assert got == expected, name


def test_a_write_lands_whole_under_its_name_or_not_at_all(tmp_path):
    final = tmp_path / 'sub' / 'entry.bin'
    assert cache_files.write_atomically(str(final), lambda s: s.write(b'abc'), '.bin')
    assert final.read_bytes() == b'abc'

    def fails(stream):
        stream.write(b'half')
        raise OSError('disk full')
    assert not cache_files.write_atomically(str(final), fails, '.bin')
    assert final.read_bytes() == b'abc'                     # the old entry, whole
    assert sorted(p.name for p in final.parent.iterdir()) == ['entry.bin']   # no temporary


def test_prune_keeps_the_newest_within_the_bytes_and_the_count(tmp_path):
    paths = [tmp_path / f'{i}.bin' for i in range(4)]
    for i, path in enumerate(paths):
        path.write_bytes(b'x' * 100)
        os.utime(path, (1e9 + i, 1e9 + i))                # 3 is the newest
    other = tmp_path / 'notes.txt'
    other.write_bytes(b'y' * 1000)
    cache_files.prune(str(tmp_path), '.bin', max_bytes=250)
    assert [p.exists() for p in paths] == [False, False, True, True]
    cache_files.prune(str(tmp_path), '.bin', max_files=1)
    assert [p.exists() for p in paths] == [False, False, False, True]
    assert other.exists()                                   # another suffix: not an entry


def test_the_coast_cache_removes_a_dead_writers_temporary_when_it_writes(tmp_path):
    left = tmp_path / f'.{_dead_pid()}@{socket.gethostname()}.k2j4_x9a.bin'
    left.write_bytes(b'a killed write')
    assert coast_cache.store(str(tmp_path / 'a.bin'), np.eye(3, dtype=bool))
    assert sorted(p.name for p in tmp_path.iterdir()) == ['a.bin']
    assert np.array_equal(coast_cache.load(str(tmp_path / 'a.bin'), (3, 3)), np.eye(3))

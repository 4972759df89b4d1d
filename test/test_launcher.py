# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
ship_routing.ros.launcher.domain_id: one domain per offset, never shared between processes.

And the suite's guard (conftest.py): only a test marked ``ros`` starts a node.
"""

import fcntl
import os
import subprocess
import sys

import pytest
from ship_routing.ros import launcher

HOLDER = """
import fcntl, sys
paths = sys.argv[1:]
streams = [open(p, 'a') for p in paths]
for s in streams:
    fcntl.flock(s, fcntl.LOCK_EX | fcntl.LOCK_NB)
print('held', flush=True)
sys.stdin.read()
"""


@pytest.fixture
def fresh(monkeypatch, tmp_path):
    """Reservations of this test only, with lock files under tmp_path."""
    monkeypatch.setattr(launcher, '_RESERVED', {})
    monkeypatch.setattr(launcher, '_lock_dir', lambda: str(tmp_path))
    yield tmp_path
    for _, stream in launcher._RESERVED.values():
        stream.close()


def _first(offset):
    ids = launcher.DOMAIN_IDS
    return ids[(os.getpid() * 7 + 13 * offset) % len(ids)]


def _hold(paths):
    """Start a process that holds flocks on ``paths`` until its stdin closes."""
    proc = subprocess.Popen([sys.executable, '-c', HOLDER, *map(str, paths)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == 'held'
    return proc


def _release(proc):
    proc.stdin.close()
    proc.wait(timeout=30)


def test_an_offset_keeps_its_domain_and_offsets_get_distinct_domains(fresh):
    ids = [launcher.domain_id(offset) for offset in range(40)]
    assert ids == [launcher.domain_id(offset) for offset in range(40)]
    assert len(set(ids)) == 40
    assert all(1 <= d <= 101 for d in ids)
    assert launcher.domain_id(5) == _first(5)  # nothing else holds it: the derived id


def test_a_domain_another_process_holds_is_skipped_and_free_again_when_it_ends(fresh):
    taken = _first(7)
    after = launcher.DOMAIN_IDS[(launcher.DOMAIN_IDS.index(taken) + 1) % 101]
    holder = _hold([fresh / f'{taken}.lock'])
    try:
        assert launcher.domain_id(7) == after
    finally:
        _release(holder)
    # The holder is gone, so its lock went with it: a new reservation may take the id.
    with open(fresh / f'{taken}.lock', 'a') as stream:
        fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)


def test_a_domain_this_process_reserved_blocks_the_other_process(fresh):
    mine = launcher.domain_id(3)
    with open(fresh / f'{mine}.lock', 'a') as stream, pytest.raises(OSError):
        fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)


def test_no_free_domain_is_a_clear_error(fresh, monkeypatch):
    monkeypatch.setattr(launcher, 'DOMAIN_IDS', range(1, 3))
    holder = _hold([fresh / '1.lock', fresh / '2.lock'])
    try:
        with pytest.raises(RuntimeError, match=r'no free ROS domain id in 1\.\.2'):
            launcher.domain_id(0)
    finally:
        _release(holder)


@pytest.mark.parametrize('starter', ['NodeProcess', 'Client'])
def test_a_test_not_marked_ros_cannot_start_a_node(starter, tmp_path):
    """The suite's guard (conftest): a test not marked ``ros`` that starts a node fails."""
    started = []
    with pytest.raises(RuntimeError) as refused:
        if starter == 'NodeProcess':   # a module that does not exist: nothing to stop
            started.append(launcher.NodeProcess('no_such_module', 1, tmp_path))
        else:
            started.append(launcher.Client(launcher.domain_id(9)))
    for node in started:   # only if the guard failed
        node.stop() if starter == 'NodeProcess' else node.close()
    assert str(refused.value) == (
        f'test/test_launcher.py::test_a_test_not_marked_ros_cannot_start_a_node[{starter}] '
        f'starts a ROS node (launcher.{starter}) but is not marked ros: '
        f"`make test`'s second pass (-m 'not ros') would run it again")

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every node exits 0 with no traceback on two signals to its process group (issue #18, item 2).

A terminal's Ctrl-C signals the whole group and ``ros2 launch`` then sends
its own SIGINT: each node is started in a process group of its own, and once
it is in the ROS graph the group gets two signals 50 ms apart.
``benchmarks/shutdown_signals.py`` repeats this 20 times per node.

The tests that start a node are marked ``ros``; the signal handlers and the
executor's error after a signal (a stand-in node, no ROS graph) are not.
"""

import itertools
import os
import signal
import subprocess
import sys

import pytest
from ship_routing.ros import launcher
from ship_routing.ros import lifetime

NODES = {'route_planner': launcher.ROUTE_PLANNER, 'synthetic_sea': launcher.SYNTHETIC_SEA,
         'forecast_publisher': launcher.FORECAST_PUBLISHER}
TWO_SIGINTS = (signal.SIGINT, signal.SIGINT)
SIGTERM_THEN_SIGINT = (signal.SIGTERM, signal.SIGINT)
_RUNS = itertools.count()


def interrupted(module, name, signals, domain, log_dir, client):
    """Start ``module``, signal its group once it is in the graph; return (status, log)."""
    unique = f'{name}_{os.getpid()}_{next(_RUNS)}'   # other runs may share the domain
    proc = launcher.NodeProcess(module, domain, log_dir, name=name, node_name=unique)
    try:
        seen = launcher.wait_until(
            lambda: unique in client.node.get_node_names(), timeout=60.0, period=0.1)
        assert seen, proc.log()
        proc.signal_group(signals, gap_s=0.05)
        status = proc.wait(timeout=20.0)
        return status, proc.log()
    finally:
        proc.stop()


@pytest.fixture(scope='module')
def domain_client():
    domain = launcher.domain_id(offset=41)
    client = launcher.Client(domain, name='lifetime_test')
    yield domain, client
    client.close()


@pytest.mark.ros
@pytest.mark.parametrize('name', sorted(NODES))
@pytest.mark.parametrize('signals', [TWO_SIGINTS, SIGTERM_THEN_SIGINT],
                         ids=['sigint-sigint', 'sigterm-sigint'])
def test_two_signals_to_the_group_exit_0_without_a_traceback(name, signals, domain_client,
                                                             tmp_path):
    domain, client = domain_client
    status, log = interrupted(NODES[name], name, signals, domain, tmp_path, client)
    assert status == 0, log
    assert 'Traceback' not in log and 'KeyboardInterrupt' not in log, log


def test_signals_only_note_themselves():
    """The handlers raise nothing (no KeyboardInterrupt) and count every signal."""
    previous = {sig: signal.getsignal(sig) for sig in lifetime.STOP_SIGNALS}
    try:
        signals = lifetime.Signals().install()
        assert not signals.received.is_set()
        signal.raise_signal(signal.SIGINT)
        signal.raise_signal(signal.SIGTERM)
        signal.raise_signal(signal.SIGINT)
        assert signals.received.is_set() and signals.count == 3
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


@pytest.mark.ros
def test_a_node_that_cannot_start_says_why_in_one_line_and_exits_1(tmp_path):
    domain = launcher.domain_id(offset=42)
    proc = launcher.NodeProcess(launcher.ROUTE_PLANNER, domain, tmp_path,
                                parameters={'solver.method': 'bogus'})
    try:
        status = proc.wait(timeout=60.0)
        log = proc.log()
    finally:
        proc.stop()
    assert status == 1, log
    assert 'Traceback' not in log, log
    lines = [line for line in log.splitlines() if 'cannot start' in line]
    assert len(lines) == 1 and 'solver.method must be one of' in lines[0] and 'bogus' in lines[0]


STUCK = """
import sys, threading, time
import rclpy.node
from rclpy.executors import MultiThreadedExecutor
from ship_routing.ros import lifetime

def make():
    node = rclpy.node.Node('stuck_{suffix}')
    started = threading.Event()
    def forever():
        started.set()
        print('callback running', flush=True)
        while True:
            time.sleep(0.05)   # a callback that never ends
    node.create_timer(0.01, forever)
    return node

sys.exit(lifetime.run('stuck', make, executor=lambda: MultiThreadedExecutor(2)))
"""


@pytest.mark.ros
def test_a_callback_that_never_ends_does_not_hold_the_exit(tmp_path):
    script = tmp_path / 'stuck.py'
    script.write_text(STUCK.replace('{suffix}', str(os.getpid())))
    domain = launcher.domain_id(offset=43)
    log = tmp_path / 'stuck.log'
    with open(log, 'w') as out:
        proc = subprocess.Popen([sys.executable, str(script)], stdout=out,
                                stderr=subprocess.STDOUT, start_new_session=True,
                                env=launcher.ros_env(domain, tmp_path))
    try:
        assert launcher.wait_until(lambda: 'callback running' in log.read_text(), 60.0)
        os.killpg(proc.pid, signal.SIGINT)
        status = proc.wait(timeout=15.0)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert status == 0, log.read_text()
    assert 'Traceback' not in log.read_text()


SPIN_FAILS = """
import signal, sys
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from ship_routing.ros import lifetime

class Node:
    def destroy_node(self):
        pass

class WaitSetFails:
    '''Spins as the executor does when the context is shut as it makes its wait set.'''
    def add_node(self, node):
        pass
    def shutdown(self, timeout_sec=None):
        pass
    def spin(self):
        if {signalled}:
            signal.raise_signal(signal.SIGINT)   # rclpy's handler shuts the context down
        raise _rclpy.RCLError('failed to initialize wait set')

sys.exit(lifetime.run('spin_fails', Node, executor=WaitSetFails))
"""


@pytest.mark.parametrize('signalled', [True, False], ids=['after-sigint', 'no-signal'])
def test_an_rcl_error_after_our_signal_is_the_shutdown(signalled, tmp_path):
    """The executor's RCLError once a signal shut the context: exit 0; without one, raised."""
    script = tmp_path / 'spin_fails.py'
    script.write_text(SPIN_FAILS.replace('{signalled}', str(signalled)))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=60.0, env=launcher.ros_env(launcher.domain_id(44), tmp_path))
    if signalled:
        assert done.returncode == 0 and 'Traceback' not in done.stderr, done.stderr
    else:
        assert done.returncode == 1, done.stderr
        assert 'RCLError: failed to initialize wait set' in done.stderr, done.stderr

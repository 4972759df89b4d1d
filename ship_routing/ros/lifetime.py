# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
A node process from start to exit: exit 0 on any number of SIGINTs and SIGTERMs, no traceback.

A terminal's Ctrl-C reaches every process of its group, and ``ros2 launch``
then sends each node a SIGINT of its own (SIGTERM after its timeout): a node
gets two or more signals while it is shutting down.  :func:`run` installs
Python handlers for SIGINT and SIGTERM *before* ``rclpy.init``, so rclpy's
own handlers (which shut the context down and wake the executor) chain to
them; ours only note the signal.  No signal ever raises KeyboardInterrupt, so
the second one is a no-op wherever it lands (``destroy_node``, the executor's
shutdown, ``rclpy.try_shutdown``), and every step of the shutdown is
guarded.  Once the node is gone the signals are ignored (the interpreter's
own exit would otherwise restore their default action: exit -2), and a
thread still running a callback does not hold the exit for more than 2 s.
A node that cannot start (a parameter of the wrong type, a combination
refused) says why in one log line and exits 1.
"""

import contextlib
import os
import signal
import sys
import threading
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
import rclpy.logging

#: The signals that stop a node.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Signals:
    """Python's SIGINT/SIGTERM handlers: each signal only sets :attr:`received`."""

    def __init__(self):
        self.received = threading.Event()
        self.count = 0

    def install(self):
        """Install the handlers (call in the main thread, before ``rclpy.init``)."""
        for sig in STOP_SIGNALS:
            signal.signal(sig, self._handle)
        return self

    @staticmethod
    def ignore():
        """Ignore further signals: the process is exiting (Python's exit restores SIG_DFL else)."""
        for sig in STOP_SIGNALS:
            signal.signal(sig, signal.SIG_IGN)

    def _handle(self, signum, frame):
        self.count += 1
        self.received.set()


def _quietly(step, *args, **kwargs):
    """Run one shutdown step; a failure there (the context already gone) changes nothing."""
    with contextlib.suppress(Exception):
        return step(*args, **kwargs)
    return None


def run(name, make_node, args=None, executor=SingleThreadedExecutor, start=None, stop=None):
    """
    Run the node ``make_node()`` until SIGINT or SIGTERM; return the exit status (0 or 1).

    ``executor()`` (made after ``rclpy.init``) spins the node; ``start(node)``
    runs before spinning (autostart), ``stop(node)`` before ``destroy_node``
    (joining the node's threads).  An exception while the node is built or
    started is its refusal to start: one line on the ``name`` logger, exit 1
    (unless a signal already asked it to stop: then it is the shutdown).
    """
    signals = Signals().install()
    node = spinner = None
    status = 0
    try:
        rclpy.init(args=args)
    except Exception as err:  # noqa: B902 - bad --ros-args: say so in one line
        rclpy.logging.get_logger(name).fatal(f'cannot start: {err}')
        return 1
    try:
        try:
            spinner = executor()
            node = make_node()
            spinner.add_node(node)
            if start is not None and not signals.received.is_set():
                start(node)
        except (KeyboardInterrupt, ExternalShutdownException):
            raise
        except Exception as err:  # noqa: B902 - a refusal to start, never a traceback
            if not signals.received.is_set():
                rclpy.logging.get_logger(name).fatal(f'cannot start: {err}')
                status = 1
            return status
        if not signals.received.is_set():
            spinner.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except _rclpy.RCLError:
        # The executor made its wait set just as our signal shut the context down: that is
        # the shutdown asked for, not a failure (seen with a SIGINT during a slow solve).
        if not signals.received.is_set():
            raise
    finally:
        if node is not None and stop is not None:
            _quietly(stop, node)
        if spinner is not None:
            _quietly(spinner.shutdown, timeout_sec=1.0)
        if node is not None:
            _quietly(node.destroy_node)
        _quietly(rclpy.try_shutdown)
        signals.ignore()
        if spinner is not None:
            # rclpy's MultiThreadedExecutor never shuts its thread pool down itself.
            pool = getattr(spinner, '_executor', None)
            if pool is not None:
                _quietly(pool.shutdown, wait=False, cancel_futures=True)
        _exit_if_stuck(status)
    return status


def _exit_if_stuck(status, timeout_s=2.0):
    """
    Wait at most ``timeout_s`` for the threads the interpreter would join; else exit now.

    A callback still running when the node is gone (a long computation in
    an executor thread) would hold the process at the interpreter's exit,
    with the signals ignored: nothing is left to do, so the process ends
    with ``status`` (output flushed).
    """
    deadline = time.monotonic() + timeout_s
    for thread in threading.enumerate():
        if thread is not threading.current_thread() and not thread.daemon:
            thread.join(max(0.0, deadline - time.monotonic()))
    if any(t.is_alive() and not t.daemon for t in threading.enumerate()
           if t is not threading.current_thread()):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)

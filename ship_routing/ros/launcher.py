# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Start ROS nodes as subprocesses and talk to them over real DDS, without hanging.

Used by the demo, the latency benchmark and the end-to-end tests, so that all
three keep DDS on this machine and stop every process they start.

Every run gets its own ROS domain on loopback (``ROS_AUTOMATIC_DISCOVERY_RANGE
= LOCALHOST``; :func:`domain_id` reserves it machine-wide by a lock file, so
that concurrent runs never share one), ``AMENT_PREFIX_PATH`` led by the virtual environment (a
workspace's prefixes kept after it) and its own ``ROS_LOG_DIR``.
:class:`NodeProcess` stops what it started (SIGINT, then terminate, then
kill); :class:`Client` is an rclpy context of its own
spun in a thread, and every wait it offers has a timeout.
"""

import contextlib
import ctypes
import fcntl
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor

#: Modules of the nodes, runnable with ``python -m``.
ROUTE_PLANNER = 'ship_routing.ros.route_planner'
SYNTHETIC_SEA = 'ship_routing.ros.synthetic_sea'
FORECAST_PUBLISHER = 'ship_routing.ros.forecast_publisher'
SHIP_SIMULATOR = 'ship_routing.ros.ship_simulator'


#: Domain ids handed out (1..101: the ids whose DDS ports fit on Linux with many participants).
DOMAIN_IDS = range(1, 102)
#: This process's reservations: offset -> (domain id, the open lock file holding it).
_RESERVED = {}


def _lock_dir():
    """Return the directory of the machine-wide domain lock files (created if missing)."""
    path = os.path.join(tempfile.gettempdir(), f'ship_routing_ros_domains_{os.getuid()}')
    os.makedirs(path, exist_ok=True)
    return path


def domain_id(offset=0):
    """
    Return a ROS domain id in 1..101 for ``offset``, reserved on this machine for this process.

    The first candidate derives from the process id and ``offset``; the id is
    then held by an exclusive ``flock`` on a lock file, so that two test runs
    or benchmarks started at once (each deriving ids from its own pid) never
    share a domain: a taken id moves on to the next free one.  The kernel
    drops the lock when the process ends, however it ends.  The same
    ``offset`` gives the same id for the life of the process.
    """
    offset = int(offset)
    if offset in _RESERVED:
        return _RESERVED[offset][0]
    first = (os.getpid() * 7 + 13 * offset) % len(DOMAIN_IDS)
    lock_dir = _lock_dir()
    for step in range(len(DOMAIN_IDS)):
        domain = DOMAIN_IDS[(first + step) % len(DOMAIN_IDS)]
        stream = open(os.path.join(lock_dir, f'{domain}.lock'), 'a')
        try:
            fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            stream.close()
            continue
        _RESERVED[offset] = (domain, stream)
        return domain
    raise RuntimeError(f'no free ROS domain id in {DOMAIN_IDS.start}..{DOMAIN_IDS.stop - 1}: '
                       f'all are held by other processes (lock files in {lock_dir})')


def _die_with_parent():
    """Ask Linux to SIGTERM the child if the test process dies without cleaning up."""
    with contextlib.suppress(Exception):
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def ros_env(domain, log_dir):
    """Return the environment for nodes in ``domain`` logging to ``log_dir``."""
    env = dict(os.environ)
    # This environment's prefix first; a workspace's own (colcon install) ones stay after it.
    prefixes = [sys.prefix] + [p for p in env.get('AMENT_PREFIX_PATH', '').split(os.pathsep)
                               if p and p != sys.prefix]
    env.update(ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               AMENT_PREFIX_PATH=os.pathsep.join(prefixes), ROS_LOG_DIR=str(log_dir),
               OPENBLAS_NUM_THREADS='1', PYTHONUNBUFFERED='1')
    env.pop('ROS_STATIC_PEERS', None)
    return env


class NodeProcess:
    """
    A node started as ``python -m module --ros-args ...``; stop() always cleans up.

    ``namespace`` and ``node_name`` remap the node's (``__ns``, ``__node``);
    ``params_file`` and ``parameters`` are passed as ``--params-file`` and ``-p``;
    ``remaps`` (old -> new names) as ``-r old:=new``.
    """

    def __init__(self, module, domain, log_dir, parameters=None, params_file=None, name=None,
                 namespace=None, node_name=None, remaps=None):
        self.name = name or module.rsplit('.', 1)[-1]
        args = [sys.executable, '-m', module, '--ros-args']
        if namespace is not None:
            args += ['-r', f'__ns:={namespace}']
        if node_name is not None:
            args += ['-r', f'__node:={node_name}']
        if params_file is not None:
            args += ['--params-file', str(params_file)]
        for key, value in (parameters or {}).items():
            args += ['-p', f'{key}:={value}']
        for old, new in (remaps or {}).items():
            args += ['-r', f'{old}:={new}']
        self.log_path = os.path.join(str(log_dir), f'{self.name}.log')
        self._log = open(self.log_path, 'w')
        self.process = subprocess.Popen(args, env=ros_env(domain, log_dir), stdout=self._log,
                                        stderr=subprocess.STDOUT, start_new_session=True,
                                        preexec_fn=_die_with_parent
                                        if sys.platform.startswith('linux') else None)

    @property
    def pid(self):
        """Return the process id."""
        return self.process.pid

    def alive(self):
        """Return True while the process runs."""
        return self.process.poll() is None

    def log(self):
        """Return what the process wrote so far."""
        if not self._log.closed:
            self._log.flush()
        with open(self.log_path) as handle:
            return handle.read()

    def signal_group(self, signals=(signal.SIGINT, signal.SIGINT), gap_s=0.05):
        """Send ``signals`` to the process group ``gap_s`` apart (Ctrl-C, then launch's own)."""
        for k, sig in enumerate(signals):
            if k:
                time.sleep(gap_s)
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.process.pid, sig)

    def wait(self, timeout):
        """Return the exit status once the process ends, or None after ``timeout`` s."""
        with contextlib.suppress(subprocess.TimeoutExpired):
            return self.process.wait(timeout=timeout)
        return None

    def stop(self, timeout=5.0):
        """Stop the process: SIGINT, then SIGTERM, then SIGKILL, each after ``timeout``."""
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if self.process.poll() is not None:
                break
            with contextlib.suppress(ProcessLookupError):
                self.process.send_signal(sig)
            with contextlib.suppress(subprocess.TimeoutExpired):
                self.process.wait(timeout=timeout)
        self._log.close()
        return self.process.returncode


@contextlib.contextmanager
def running(*starters):
    """Start nodes from zero-argument callables; stop every one that started, always."""
    procs = []
    try:
        for start in starters:
            procs.append(start())
        yield procs
    finally:
        for proc in reversed(procs):
            proc.stop()


def wait_until(predicate, timeout, period=0.05):
    """Return ``predicate()`` once it is truthy, or the last falsy value after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value or time.monotonic() > deadline:
            return value
        time.sleep(period)


class Client:
    """An rclpy context, node and executor thread of its own in ``domain``."""

    def __init__(self, domain, name='test_client'):
        os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._lock = threading.Lock()
        self._inbox = {}
        self._times = {}
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        with contextlib.suppress(Exception):
            self.executor.spin()

    def close(self):
        """Stop spinning and shut the context down."""
        self.executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        self._thread.join(timeout=5.0)

    def subscribe(self, msg_type, topic, qos):
        """Subscribe; received messages collect in :meth:`messages`. Return the key."""
        key = (topic, len(self._inbox))
        with self._lock:
            self._inbox[key] = []
            self._times[key] = []

        def keep(msg):
            with self._lock:
                self._inbox[key].append(msg)
                self._times[key].append(time.monotonic())
        self.node.create_subscription(msg_type, topic, keep, qos)
        return key

    def messages(self, key):
        """Return a copy of the messages received on subscription ``key``."""
        with self._lock:
            return list(self._inbox[key])

    def arrivals(self, key):
        """Return the monotonic receipt times of the messages on ``key`` (as messages())."""
        with self._lock:
            return list(self._times[key])

    def clear(self, key):
        """Forget the messages received so far on ``key``."""
        with self._lock:
            self._inbox[key].clear()
            self._times[key].clear()

    def publish(self, msg_type, topic, msg, qos, timeout=20.0):
        """
        Publish ``msg`` on ``topic`` once a subscriber has matched; return the publisher.

        The node keeps the publisher (a latched topic's last message stays
        offered to late joiners); TimeoutError when no subscriber matches.
        """
        pub = self.node.create_publisher(msg_type, topic, qos)
        if not wait_until(lambda: pub.get_subscription_count() > 0, timeout):
            raise TimeoutError(f'no subscriber on {topic} after {timeout} s')
        pub.publish(msg)
        return pub

    def wait_for_message(self, key, predicate=lambda m: True, timeout=20.0):
        """Return the newest message on ``key`` satisfying ``predicate``, or None."""
        def find():
            for msg in reversed(self.messages(key)):
                if predicate(msg):
                    return msg
            return None
        return wait_until(find, timeout)

    def call(self, srv_type, name, request, timeout=30.0):
        """Call a service; return the response, or raise TimeoutError."""
        return self.timed_call(srv_type, name, request, timeout)[0]

    def timed_call(self, srv_type, name, request, timeout=30.0):
        """
        Call a service; return ``(response, seconds from the request sent to its answer)``.

        The seconds leave out the wait for the service to appear (a node
        still starting up on a busy machine); TimeoutError as :meth:`call`.
        """
        client = self.node.create_client(srv_type, name)
        try:
            if not client.wait_for_service(timeout_sec=timeout):
                raise TimeoutError(f'service {name} not available after {timeout} s')
            done = threading.Event()
            sent = time.monotonic()
            future = client.call_async(request)
            future.add_done_callback(lambda _: done.set())
            if not done.wait(timeout):
                future.cancel()
                raise TimeoutError(f'service {name} did not answer within {timeout} s')
            return future.result(), time.monotonic() - sent
        finally:
            self.node.destroy_client(client)

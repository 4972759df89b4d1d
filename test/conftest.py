# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Shared pytest configuration: the package root, where lint looks, hypothesis' profiles."""

import contextlib
import os
import pathlib

from hypothesis import settings
import pytest

# Property tests replay the same examples on every machine and every run ('ci', the
# default: derandomized, no example database, no deadline, which a machine 3x slower
# would miss); HYPOTHESIS_PROFILE=dev searches afresh each run and keeps what failed.
settings.register_profile('ci', derandomize=True, database=None, deadline=None,
                          print_blob=True)
settings.register_profile('dev', deadline=None)
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'ci'))


def pytest_report_header(config):
    """Name the BLAS kernels and the numba target: round-off differs between machines."""
    import numba
    import numpy  # noqa: F401 - loads its OpenBLAS, which threadpoolctl then reports
    import scipy.linalg  # noqa: F401 - likewise scipy's own
    from threadpoolctl import threadpool_info
    blas = sorted({f"{i.get('internal_api')} {i.get('version')} {i.get('architecture')}"
                   for i in threadpool_info() if i.get('user_api') == 'blas'})
    return [f"BLAS: {'; '.join(blas) or 'none found'}",
            f'numba target: {numba.config.CPU_NAME or "host"} '
            f'(hypothesis profile {settings.get_current_profile_name()})']


#: The package root (the folder holding package.xml and setup.py).
PACKAGE_ROOT = pathlib.Path(__file__).resolve().parent.parent

#: The Python sources the lint tests check, relative to PACKAGE_ROOT.
LINT_PATHS = [p for p in ('ship_routing', 'test', 'benchmarks', 'scripts', 'setup.py')
              if (PACKAGE_ROOT / p).exists()]


@pytest.fixture
def bisections(monkeypatch):
    """Count, per call of ``motion._bisect`` (the heading solve's fallback), its pending points."""
    from ship_routing.sea import motion
    calls = []
    original = motion._bisect

    def spy(*args):
        calls.append(int(args[4].sum()))
        return original(*args)
    monkeypatch.setattr(motion, '_bisect', spy)
    return calls


@pytest.fixture
def spy(monkeypatch):
    """
    Return ``watch(owner, name)``: ``owner.name`` wrapped, and the list of its calls.

    Each call is recorded (after it returns) as a namespace with ``args``,
    ``kwargs`` and ``result``; the wrapped function still does its work.
    """
    from types import SimpleNamespace

    def watch(owner, name):
        calls = []
        original = getattr(owner, name)

        def wrapper(*args, **kwargs):
            result = original(*args, **kwargs)
            calls.append(SimpleNamespace(args=args, kwargs=kwargs, result=result))
            return result
        monkeypatch.setattr(owner, name, wrapper)
        return calls
    return watch


@pytest.fixture(autouse=True)
def _no_forecast_cache(monkeypatch):
    """
    Read forecast files and the coastline afresh in every test (their tests turn caches on).

    A test must neither depend on the user's cache nor fill it, and a test that patches a
    reader must see its patch, not an entry a previous read stored.
    """
    monkeypatch.setenv('SHIP_ROUTING_FORECAST_CACHE', '0')
    monkeypatch.setenv('SHIP_ROUTING_COAST_CACHE', '0')


#: The launcher's ways to start a ROS node, which only a test marked ``ros`` may use.
NODE_STARTERS = ('NodeProcess', 'Client')


@contextlib.contextmanager
def _nodes_only_if_marked_ros(item):
    """Refuse the launcher's node starters in ``item`` unless it is marked ``ros``."""
    if item.get_closest_marker('ros') is not None:
        yield
        return
    from ship_routing.ros import launcher

    def refuse(starter):
        def init(self, *args, **kwargs):
            raise RuntimeError(f'{item.nodeid} starts a ROS node (launcher.{starter}) but is '
                               f"not marked ros: `make test`'s second pass (-m 'not ros') "
                               f'would run it again')
        return init
    with pytest.MonkeyPatch.context() as patch:
        for starter in NODE_STARTERS:
            patch.setattr(getattr(launcher, starter), '__init__', refuse(starter))
        yield


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_setup(item):
    """Let fixtures (a module's client included) start nodes only for tests marked ``ros``."""
    with _nodes_only_if_marked_ros(item):
        yield


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    """Let a test's body start nodes only if it is marked ``ros``."""
    with _nodes_only_if_marked_ros(item):
        yield

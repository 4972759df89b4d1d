# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""One BLAS thread for a planning process unless its user chose otherwise (issue 17)."""

import json
import os
import subprocess
import sys
import textwrap

from conftest import PACKAGE_ROOT
import pytest
from ship_routing import blas_threads

PROBE = textwrap.dedent("""
    import json, os, sys
    import numpy                                   # numpy's OpenBLAS loaded before the limit
    from threadpoolctl import threadpool_info
    if sys.argv[1] == 'cli':
        from ship_routing import cli
        cli.main(['sail', '--from', '48.35', '-5.45', '--to', '40.45', '-73.75'],
                 out=open(os.devnull, 'w'))
        limited = None
    else:
        from ship_routing import blas_threads
        limited = blas_threads.limit()
    import scipy.linalg                            # scipy's own OpenBLAS loaded after it
    print(json.dumps({'limited': limited, 'env': os.environ.get('OPENBLAS_NUM_THREADS'),
                      'blas': sorted((i['filepath'], i['num_threads']) for i in threadpool_info()
                                     if i['user_api'] == 'blas')}))
""")


def _probe(how, **env):
    clean = {k: v for k, v in os.environ.items() if k not in blas_threads.USER_VARIABLES}
    # The path given is kept after the package (a mutation run's mutmut is on it).
    given = os.environ.get('PYTHONPATH', '').split(os.pathsep)
    path = [str(PACKAGE_ROOT)] + [p for p in given if p]
    clean.update(env, PYTHONPATH=os.pathsep.join(path))
    done = subprocess.run([sys.executable, '-c', PROBE, how], env=clean, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_limit_runs_every_blas_on_one_thread_loaded_before_or_after():
    """The OpenBLAS of numpy (loaded before) and of scipy (after): one thread each."""
    out = _probe('limit')
    assert out['limited'] is True and out['env'] == '1'
    assert len(out['blas']) >= 2, out                  # numpy's and scipy's own builds
    assert all(threads == 1 for _, threads in out['blas']), out


def test_the_command_limits_them_too():
    out = _probe('cli')
    assert out['env'] == '1' and all(threads == 1 for _, threads in out['blas']), out


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason='OpenBLAS caps its threads at the cores')
def test_a_users_choice_is_left_alone():
    """OPENBLAS_NUM_THREADS=2 (or an OMP_NUM_THREADS) given: nothing changed."""
    out = _probe('limit', OPENBLAS_NUM_THREADS='2')
    assert out['limited'] is False and out['env'] == '2'
    assert all(threads == 2 for _, threads in out['blas']), out
    out = _probe('limit', OMP_NUM_THREADS='2')
    assert out['limited'] is False and out['env'] is None
    assert any(threads == 2 for _, threads in out['blas']), out


def test_limit_sets_the_variable_and_limits_the_loaded_libraries_once(monkeypatch):
    """In process (threadpoolctl's call recorded): what limit does, and when it does nothing."""
    import threadpoolctl
    calls = []
    monkeypatch.setattr(threadpoolctl, 'threadpool_limits',
                        lambda *args, **kwargs: calls.append((args, kwargs)))
    for name in blas_threads.USER_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv('MKL_NUM_THREADS', '  ')            # blank: not a choice
    assert blas_threads.limit() is True
    assert os.environ['OPENBLAS_NUM_THREADS'] == '1'
    assert calls == [((), {'limits': 1, 'user_api': 'blas'})]
    for name in blas_threads.USER_VARIABLES:
        calls.clear()
        for other in blas_threads.USER_VARIABLES:
            monkeypatch.delenv(other, raising=False)
        monkeypatch.setenv(name, '3')
        assert blas_threads.limit() is False and calls == []
        kept = '3' if name == 'OPENBLAS_NUM_THREADS' else None
        assert os.environ.get('OPENBLAS_NUM_THREADS') == kept
    assert set(blas_threads.USER_VARIABLES) == {
        'OPENBLAS_NUM_THREADS', 'MKL_NUM_THREADS', 'OMP_NUM_THREADS', 'BLIS_NUM_THREADS'}

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Start-up: heavy libraries imported only where used, numba's cache kept per CPU (issue 17)."""

import json
import os
import subprocess
import sys

from conftest import PACKAGE_ROOT
import pytest

#: Libraries that cost tenths of a second (or 100 MB) to import.
HEAVY = ('numba', 'scipy', 'matplotlib', 'xarray', 'dask', 'distributed', 'pandas', 'cfgrib',
         'netCDF4', 'pyproj', 'ship_routing.sea.hamilton_sea')

SCENARIO = """name: Biscay
departure: 2026-01-15T06:00:00Z
from: {lat: 46.0, lon: -6.0}
to: {lat: 44.0, lon: -9.5}
ship: {model: eq13}
sea: {waves: {type: uniform, hs_m: 3.0, from_deg: 300}}
land: none
solver: {spacing_nm: 30}
"""


def _loaded(code, tmp_path, env=None):
    """Run ``code`` in a fresh interpreter; return the heavy modules it left loaded."""
    probe = ('import json, sys\n%s\n'
             'print(json.dumps([m for m in %r if m in sys.modules]))' % (code, HEAVY))
    run_env = dict(os.environ, MPLBACKEND='Agg', **(env or {}))
    out = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                         timeout=300, check=True, cwd=str(tmp_path), env=run_env).stdout
    return set(json.loads(out.strip().splitlines()[-1]))


def _main(*argv):
    """Return the code of ``ship-routing ARGV`` run in-process (exit code 0 asserted)."""
    return 'from ship_routing import cli\nassert cli.main(%r) == 0' % (list(argv),)


def test_importing_the_command_line_loads_no_heavy_library(tmp_path):
    assert _loaded('import ship_routing.cli', tmp_path) == set()


def test_sail_loads_only_pyproj(tmp_path):
    loaded = _loaded(_main('sail', '--from', '48.35', '-5.45', '--to', '40.45', '-73.75'),
                     tmp_path)
    assert loaded == {'pyproj'}


def test_a_plan_without_files_or_plot_loads_no_plotting_nor_files_nor_dask(tmp_path):
    (tmp_path / 'biscay.yaml').write_text(SCENARIO)
    loaded = _loaded(_main('plan', 'biscay.yaml'), tmp_path)
    assert {'numba', 'scipy', 'pyproj'} <= loaded           # the solver did run
    assert not loaded & {'matplotlib', 'xarray', 'dask', 'distributed', 'pandas', 'cfgrib',
                         'netCDF4', 'ship_routing.sea.hamilton_sea'}, loaded


def test_a_plan_from_cached_forecasts_loads_no_reader(tmp_path):
    """The second plan of the same files maps the forecast cache: no GRIB or NetCDF library."""
    from ship_routing import warm_up
    warm_up.write_files(str(tmp_path))
    (tmp_path / 'files.yaml').write_text(warm_up.SCENARIO.replace('builtin', 'none'))
    env = {'SHIP_ROUTING_CACHE_DIR': str(tmp_path / 'cache'),
           'SHIP_ROUTING_FORECAST_CACHE': '1'}
    readers = {'eccodes', 'gribapi', 'netCDF4', 'cfgrib', 'xarray'}
    probe = _main('plan', 'files.yaml') + '\nimport sys\nprint(sorted(%r & set(sys.modules)))' \
        % (readers,)
    first = _loaded(probe, tmp_path, env)
    assert 'scipy' in first
    out = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                         timeout=300, check=True, cwd=str(tmp_path),
                         env=dict(os.environ, MPLBACKEND='Agg', **env)).stdout
    assert out.strip().splitlines()[-1] == '[]', out           # the second: none of them
    run = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                         timeout=300, check=True, cwd=str(tmp_path),
                         env=dict(os.environ, MPLBACKEND='Agg',
                                  **dict(env, SHIP_ROUTING_FORECAST_CACHE='0'))).stdout
    assert 'eccodes' in run.strip().splitlines()[-1]            # the probe sees a reader


#: scipy's packages a plan needs none of (scipy.interpolate alone brings the next three).
SCIPY_UNUSED = ('scipy.interpolate', 'scipy.optimize', 'scipy.sparse', 'scipy.spatial')


def test_a_plan_loads_no_scipy_interpolate_nor_optimize(tmp_path):
    """The corridor's spline is solve/cubic_spline.py's: scipy.interpolate is not imported."""
    (tmp_path / 'biscay.yaml').write_text(SCENARIO)
    probe = '%s\nimport sys\nprint(sorted(m for m in %r if m in sys.modules))'
    code = probe % (_main('plan', 'biscay.yaml'), SCIPY_UNUSED)
    plan = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                          timeout=300, check=True, cwd=str(tmp_path),
                          env=dict(os.environ, MPLBACKEND='Agg')).stdout
    assert plan.strip().splitlines()[-1] == '[]', plan
    # The probe sees them where they are imported (the reference problems' root finder).
    other = subprocess.run([sys.executable, '-c', probe % (
        'import ship_routing.sea.reference_problems', SCIPY_UNUSED)], capture_output=True,
        text=True, timeout=300, check=True, cwd=str(tmp_path)).stdout
    assert 'scipy.optimize' in other.strip().splitlines()[-1], other


#: numpy's submodules scipy's copy of numpy's namespace imported (ship_routing.scipy_notes);
#: numpy.ma is numba's (its typeof of an array), numpy.polynomial the solver's (leggauss).
NUMPY_UNUSED = ('numpy.f2py', 'numpy.testing', 'unittest')


def test_a_plan_loads_none_of_numpys_lazy_submodules(tmp_path):
    """The array-API copy of numpy's namespace (scipy's) leaves numpy.f2py... unimported."""
    (tmp_path / 'biscay.yaml').write_text(SCENARIO)
    probe = '%s\nimport sys\nprint(sorted(m for m in %r if m in sys.modules))' % (
        _main('plan', 'biscay.yaml'), NUMPY_UNUSED)

    def loaded(**env):
        out = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                             timeout=300, check=True, cwd=str(tmp_path),
                             env=dict(os.environ, MPLBACKEND='Agg', **env)).stdout
        return out.strip().splitlines()[-1]
    assert loaded() == '[]'
    # The probe sees them where scipy copies numpy's namespace as it does by itself.
    assert loaded(SHIP_ROUTING_SCIPY_NUMPY_COPY='1') == repr(sorted(NUMPY_UNUSED))


def test_a_plot_does_load_matplotlib(tmp_path):
    """The probe sees an import where there is one (the tests above can fail)."""
    (tmp_path / 'biscay.yaml').write_text(SCENARIO)
    loaded = _loaded(_main('plan', 'biscay.yaml', '--plot', 'p.png'), tmp_path)
    assert 'matplotlib' in loaded


def test_the_node_module_loads_no_plotting_nor_files(tmp_path):
    pytest.importorskip('rclpy')
    loaded = _loaded('import ship_routing.ros.route_planner', tmp_path)
    assert not loaded & {'matplotlib', 'xarray', 'dask', 'distributed', 'pandas', 'cfgrib',
                         'netCDF4', 'ship_routing.sea.hamilton_sea'}, loaded


def _freeze_count_at_exit(code, tmp_path):
    """Return gc's frozen-object count seen by an atexit handler registered before ``code``."""
    probe = ('import atexit, gc\n'
             'atexit.register(lambda: print("frozen", gc.get_freeze_count()))\n' + code)
    out = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                         timeout=300, check=True, cwd=str(tmp_path),
                         env=dict(os.environ, MPLBACKEND='Agg')).stdout
    line = out.strip().splitlines()[-1]
    assert line.startswith('frozen '), out
    return int(line.split()[1])


def test_the_command_line_exits_without_collecting_its_heap(tmp_path):
    """After a command the heap is frozen (gc.freeze) before the interpreter's finalisation."""
    frozen = _freeze_count_at_exit(
        _main('sail', '--from', '48.35', '-5.45', '--to', '40.45', '-73.75'), tmp_path)
    assert frozen > 10_000                  # every object the command's imports made
    # The probe sees no freeze where there is none: the module alone, main not run.
    assert _freeze_count_at_exit('import ship_routing.cli', tmp_path) == 0


# --------------------------------------------------------------------------
# numba's on-disk cache


KERNEL = """
import numpy as np
from ship_routing.sea import fields
print('value', repr(fields._weights(0.3, False)))
"""


def _kernel_run(cache, cpu_name):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), NUMBA_DEBUG_CACHE='1',
               PYTHONPATH=str(PACKAGE_ROOT))
    env.pop('NUMBA_CPU_NAME', None)
    if cpu_name:
        env['NUMBA_CPU_NAME'] = cpu_name
    run = subprocess.run([sys.executable, '-c', KERNEL], capture_output=True, text=True,
                         timeout=300, check=True, env=env)
    out = run.stdout + run.stderr
    value = next(line for line in out.splitlines() if line.startswith('value'))
    lines = [line for line in out.splitlines() if '_weights' in line]
    return value, lines


def test_numba_cache_is_kept_per_cpu(tmp_path):
    """A kernel cached for this CPU is not loaded for another target: compiled and kept beside."""
    host, host_lines = _kernel_run(tmp_path, None)
    assert any('data saved' in line for line in host_lines), host_lines
    again, again_lines = _kernel_run(tmp_path, None)
    assert any('data loaded' in line for line in again_lines), again_lines
    assert not any('data saved' in line for line in again_lines), again_lines
    generic, generic_lines = _kernel_run(tmp_path, 'generic')
    assert any('data saved' in line for line in generic_lines), generic_lines
    assert not any('data loaded' in line for line in generic_lines), generic_lines
    back, back_lines = _kernel_run(tmp_path, None)             # the host entry is still there
    assert any('data loaded' in line for line in back_lines), back_lines
    assert host == again == generic == back


def test_an_unwritable_installed_tree_caches_under_the_user_cache_dir(tmp_path):
    """No writable ``__pycache__`` beside the sources: numba keeps its cache in the user's."""
    import shutil
    tree = tmp_path / 'site'
    shutil.copytree(PACKAGE_ROOT / 'ship_routing', tree / 'ship_routing',
                    ignore=shutil.ignore_patterns('__pycache__'))
    for folder in (tree / 'ship_routing').rglob('*'):
        if folder.is_dir():
            (folder / '__pycache__').write_text('')    # not a directory: nothing written there
    (tree / 'ship_routing' / '__pycache__').write_text('')
    xdg = tmp_path / 'xdg'
    env = dict(os.environ, PYTHONPATH=str(tree), XDG_CACHE_HOME=str(xdg),
               NUMBA_DEBUG_CACHE='1', PYTHONDONTWRITEBYTECODE='1')
    env.pop('NUMBA_CACHE_DIR', None)
    outs = []
    for _ in range(2):
        run = subprocess.run([sys.executable, '-c', KERNEL], capture_output=True, text=True,
                             timeout=300, check=True, env=env, cwd=str(tmp_path))
        outs.append([line for line in (run.stdout + run.stderr).splitlines()
                     if '_weights' in line])
    saved = [line for line in outs[0] if 'data saved' in line]
    assert saved and all(str(xdg / 'numba') in line for line in saved), outs[0]
    assert any('data loaded' in line and str(xdg / 'numba') in line for line in outs[1]), outs[1]

# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Mutation testing of the solver modules with mutmut 3 (issue #11; `make mutants`).

For every module asked for, a scratch copy of the package and of the module's
fast unit tests is made OUTSIDE the repository (``--workdir``, default a
temporary directory), with a ``setup.cfg`` holding only the ``[mutmut]``
section (source ``ship_routing``, ``only_mutate`` the module, the tests
selected); mutmut runs there (it copies that tree into its own ``mutants/``)
and the kill rate and the surviving mutants are printed.  Nothing is written
into the repository.  Slow: minutes per module on two cores.

mutmut and what it needs (coverage among them) are not installed into the
project's environment: numba imports ``coverage`` whenever it can, which
would cost every plan and node 60 ms and 5 MB.  ``make mutants`` installs
them into ``.venv/mutmut-lib`` (``pip install --target``) and names that
folder in ``MUTMUT_LIB``, which this script puts on the path of mutmut's
processes only.

    python benchmarks/mutants.py speed_models currents
    python benchmarks/mutants.py --all
"""

import argparse
import configparser
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
#: The folder mutmut is installed in, outside the environment's site packages (``make mutants``).
MUTMUT_LIB_ENV = 'MUTMUT_LIB'

#: module name -> (path in the package, the fast unit tests that should kill its mutants).
MODULES = {
    'speed_models': ('ship_routing/sea/speed_models.py',
                     ['test/test_speed_models.py']),
    'currents': ('ship_routing/sea/currents.py', ['test/test_currents.py']),
    'fields': ('ship_routing/sea/fields.py', ['test/test_fields.py']),
    'motion': ('ship_routing/sea/motion.py',
               ['test/test_motion.py', 'test/test_motion_heading.py',
                'test/test_motion_mutants.py']),
    'track': ('ship_routing/solve/track.py', ['test/test_track.py']),
    'relaxation': ('ship_routing/solve/relaxation.py',
                   ['test/test_relaxation.py', 'test/test_case2_terms.py']),
    'newton': ('ship_routing/solve/newton.py',
               ['test/test_newton.py', 'test/test_case2_terms.py']),
    'sailings': ('ship_routing/geo/sailings.py', ['test/test_sailings.py']),
    'legs': ('ship_routing/solve/legs.py', ['test/test_legs.py']),
    'voyage': ('ship_routing/solve/voyage.py', ['test/test_voyage.py']),
    # test_graph's 300 m raster case alone takes 20 s (its 1700 m twin stays): deselected.
    'graph': ('ship_routing/solve/graph.py',
              ['test/test_graph.py', '--deselect=test/test_graph.py::test_raster_prefilter_'
               'keeps_exactly_the_edges_the_dense_check_keeps[300.0]']),
    'polish': ('ship_routing/solve/polish.py',
               ['test/test_polish.py', 'test/test_polish_levels.py',
                'test/test_polish_mutants.py']),
    'forecast': ('ship_routing/files/forecast.py',
                 ['test/test_forecast.py', 'test/test_forecast_mutants.py',
                  'test/test_forecast_providers.py']),
    'warm_plan': ('ship_routing/ros/warm_plan.py', ['test/test_warm_plan.py']),
    'blas_threads': ('ship_routing/blas_threads.py', ['test/test_blas_threads.py']),
}
#: Test helpers (not tests) copied with every module's tests.
HELPERS = ['test/conftest.py', 'test/forecast_files.py', 'test/heading_answers.py',
           'test/polish_seas.py']
#: Default set for `make mutants`: the solver modules, most important first.
DEFAULT = ('motion', 'legs', 'voyage', 'speed_models', 'currents', 'sailings', 'track',
           'fields', 'relaxation', 'newton', 'graph', 'polish', 'forecast')


def prepare(workdir, module):
    """Copy the package and the module's tests into ``workdir``; write its setup.cfg."""
    path, tests = MODULES[module]
    if workdir.exists():
        shutil.rmtree(workdir)
    workdir.mkdir(parents=True)
    shutil.copytree(ROOT / 'ship_routing', workdir / 'ship_routing',
                    ignore=shutil.ignore_patterns('__pycache__'))
    (workdir / 'test').mkdir()
    for name in [*HELPERS, *tests]:
        if (ROOT / name).exists():
            shutil.copy2(ROOT / name, workdir / name)
    for name in ('package.xml', 'setup.py'):
        if (ROOT / name).exists():
            shutil.copy2(ROOT / name, workdir / name)
    cfg = configparser.ConfigParser()
    cfg['mutmut'] = {
        'source_paths': 'ship_routing',
        'only_mutate': path,
        'pytest_add_cli_args_test_selection': '\n' + '\n'.join(tests),
        'pytest_add_cli_args': '\n-p\nno:cacheprovider\n-q',
    }
    # The repository's own pytest settings (markers, and RuntimeWarnings of the package as
    # errors): a mutant that only warns must fail here as it would in make test.
    repo = configparser.ConfigParser(interpolation=None)
    repo.read(ROOT / 'setup.cfg')
    if repo.has_section('tool:pytest'):
        cfg['tool:pytest'] = {k: v for k, v in repo['tool:pytest'].items()
                              if k != 'testpaths'}
    with open(workdir / 'setup.cfg', 'w') as f:
        cfg.write(f)


def _path(workdir):
    """Return the ``PYTHONPATH`` of mutmut's processes: its copy of the package, then mutmut."""
    lib = os.environ.get(MUTMUT_LIB_ENV)
    return os.pathsep.join([str(workdir / 'mutants')] + ([lib] if lib else []))


def run(workdir, max_children):
    """Run mutmut in ``workdir``; return ``{mutant name: status}``."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1', PYTHONDONTWRITEBYTECODE='1')
    # The package must come from mutmut's copy, not the editable install of the repo: the
    # directory must exist when Python starts, or the path entry is skipped.
    (workdir / 'mutants').mkdir(exist_ok=True)
    env['PYTHONPATH'] = _path(workdir)
    mutmut = [sys.executable, '-m', 'mutmut']
    with open(workdir / 'mutmut.log', 'w') as log:
        subprocess.run([*mutmut, 'run', '--max-children', str(max_children)], cwd=workdir,
                       env=env, check=False, stdout=log, stderr=subprocess.STDOUT)
    out = subprocess.run([*mutmut, 'results', '--all', 'true'], cwd=workdir, env=env,
                         check=True, capture_output=True, text=True).stdout
    return dict(re.findall(r'^\s*(\S+): (.+)$', out, flags=re.M))


def show(workdir, name):
    """Return mutmut's diff of one mutant."""
    env = dict(os.environ, PYTHONPATH=_path(workdir))
    return subprocess.run([sys.executable, '-m', 'mutmut', 'show', name], cwd=workdir, env=env,
                          check=False, capture_output=True, text=True).stdout


def main(argv=None):
    """Run the modules asked for and print the kill rate per module and the survivors."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('modules', nargs='*', choices=[[], *MODULES], default=[])
    parser.add_argument('--all', action='store_true', help='every module of MODULES')
    parser.add_argument('--workdir', type=pathlib.Path, default=None,
                        help='scratch directory outside the repository (default: a temporary one)')
    parser.add_argument('--max-children', type=int, default=2)
    parser.add_argument('--diffs', action='store_true', help="print each survivor's diff")
    args = parser.parse_args(argv)
    modules = list(MODULES) if args.all else (args.modules or list(DEFAULT))
    base = args.workdir or pathlib.Path(tempfile.mkdtemp(prefix='ship_routing_mutants_'))
    if base.resolve().is_relative_to(ROOT):
        parser.error('--workdir must be outside the repository, got %s' % base)
    rows, survivors = [], {}
    for module in modules:
        workdir = base / module
        prepare(workdir, module)
        start = time.monotonic()
        status = run(workdir, args.max_children)
        seconds = time.monotonic() - start
        counts = {}
        for s in status.values():
            counts[s] = counts.get(s, 0) + 1
        total = len(status)
        killed = counts.get('killed', 0) + counts.get('timeout', 0)
        rows.append((module, total, killed, counts.get('survived', 0),
                     total - killed - counts.get('survived', 0), seconds))
        survivors[module] = [(n, show(workdir, n) if args.diffs else '')
                             for n, s in sorted(status.items()) if s == 'survived']
    print('%-14s %8s %8s %8s %8s %9s %8s' % ('module', 'mutants', 'killed', 'survived',
                                             'other', 'kill rate', 'time s'))
    for module, total, killed, survived, other, seconds in rows:
        rate = killed / total if total else float('nan')
        print('%-14s %8d %8d %8d %8d %8.1f%% %8.0f'
              % (module, total, killed, survived, other, 100.0 * rate, seconds))
    for module, names in survivors.items():
        if names:
            print('\nsurvivors in %s:' % module)
            for name, diff in names:
                print('  ' + name)
                if diff:
                    print('\n'.join('    ' + line for line in diff.splitlines()))
    print('\nscratch: %s' % base)
    return 0


if __name__ == '__main__':
    sys.exit(main())

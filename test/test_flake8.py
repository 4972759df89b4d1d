# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The ament_flake8 check of the ament_python template."""

import os

import ament_flake8
from ament_flake8.main import main_with_errors
from conftest import LINT_PATHS, PACKAGE_ROOT
import pytest


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8(tmp_path):
    """
    Every source file passes ament's flake8 configuration.

    ament's own configuration plus ``jobs = 1``: flake8's default process pool
    forks this test process, which by now holds numba's and Dask's threads,
    and a forked child of a threaded process may crash (it did, in flake8-quotes).
    """
    ament_ini = os.path.join(os.path.dirname(ament_flake8.__file__), 'configuration',
                             'ament_flake8.ini')
    with open(ament_ini, encoding='utf-8') as handle:
        config = handle.read().rstrip('\n') + '\njobs = 1\n'
    serial_ini = tmp_path / 'ament_flake8_serial.ini'
    serial_ini.write_text(config, encoding='utf-8')
    cwd = os.getcwd()
    os.chdir(PACKAGE_ROOT)
    try:
        rc, errors = main_with_errors(argv=['--config', str(serial_ini)] + LINT_PATHS)
    finally:
        os.chdir(cwd)
    assert rc == 0, 'Found %d code style errors / warnings:\n' % len(errors) + \
        '\n'.join(errors)

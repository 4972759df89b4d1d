# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The ament_flake8 check of the ament_python template."""

import os

from ament_flake8.main import main_with_errors
from conftest import LINT_PATHS, PACKAGE_ROOT
import pytest


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    """Every source file passes ament's flake8 configuration."""
    cwd = os.getcwd()
    os.chdir(PACKAGE_ROOT)
    try:
        rc, errors = main_with_errors(argv=LINT_PATHS)
    finally:
        os.chdir(cwd)
    assert rc == 0, 'Found %d code style errors / warnings:\n' % len(errors) + \
        '\n'.join(errors)

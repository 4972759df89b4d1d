# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The ament_pep257 check of the ament_python template."""

import os

from ament_pep257.main import main
from conftest import LINT_PATHS, PACKAGE_ROOT
import pytest


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    """Every docstring follows ament's pep257 conventions."""
    cwd = os.getcwd()
    os.chdir(PACKAGE_ROOT)
    try:
        rc = main(argv=LINT_PATHS)
    finally:
        os.chdir(cwd)
    assert rc == 0, 'Found code style errors / warnings'

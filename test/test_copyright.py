# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every Python source carries the project's copyright and licence header.

ament_copyright is not installable from PyPI, so this is the small check
that stands in for it.
"""

import re

from conftest import LINT_PATHS, PACKAGE_ROOT
import pytest

HEADER = re.compile(
    r'\A(#![^\n]*\n)?# Copyright \d{4} ship_routing contributors\n'
    r'# SPDX-License-Identifier: Apache-2\.0\n')


def _sources():
    for rel in LINT_PATHS:
        path = PACKAGE_ROOT / rel
        yield from ([path] if path.is_file() else sorted(path.rglob('*.py')))


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright_headers():
    """Each .py file starts with the copyright and SPDX lines."""
    missing = [str(p.relative_to(PACKAGE_ROOT)) for p in _sources()
               if not HEADER.match(p.read_text(encoding='utf-8'))]
    assert not missing, 'Files without the copyright header: ' + ', '.join(missing)


def test_header_pattern_rejects_a_bare_file():
    """The header check is not vacuous: a file without the header fails it."""
    assert HEADER.match('"""Docstring."""\n') is None
    assert HEADER.match('# Copyright 2026 ship_routing contributors\n'
                        '# SPDX-License-Identifier: Apache-2.0\n"""D."""\n')

#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""ctest's entry to the pytest suite: run_pytest.py <tests folder> [pytest args]. Exit 77 (skipped)
when pytest (Debian's python3-pytest) is not installed."""
import sys

try:
    import pytest
except ImportError:
    print("run_pytest: pytest is not installed (apt-get install python3-pytest): skipped")
    sys.exit(77)

sys.exit(pytest.main([sys.argv[1], "-q", "-p", "no:cacheprovider", "-rs"] + sys.argv[2:]))

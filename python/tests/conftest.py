# SPDX-License-Identifier: GPL-2.0-or-later
"""Shared fixtures of the Python tests: the paths ctest passes in the environment."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("VPPROX_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CONFIG = os.path.join(SOURCE_DIR, "config", "paper.yaml")


def exe(var):
    path = os.environ.get(var)
    if not path or not os.path.exists(path):
        pytest.skip(f"{var} not set (run the tests through ctest)")
    return path


@pytest.fixture(scope="session")
def reference():
    """The results of vpprox_python_reference: key -> list of floats (exact, from hexadecimal)."""
    out = subprocess.run([exe("VPPROX_REFERENCE_EXE")], check=True, capture_output=True, text=True).stdout
    ref = {}
    for line in out.splitlines():
        key, _, values = line.partition(":")
        if key == "render.fnv1a":
            ref[key] = int(values)
        else:
            ref[key] = [float.fromhex(v) for v in values.split()]
    return ref

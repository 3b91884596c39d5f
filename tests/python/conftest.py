"""Shared fixtures of the Python tests: the source tree, the built command, a scratch folder.

ctest runs these with PYTHONPATH=build/python, TACKSIM_SOURCE_DIR and TACKSIM_BINARY set
(tests/CMakeLists.txt); run by hand: PYTHONPATH=build/python python3 -m pytest tests/python.
"""

import os
import subprocess

import pytest

SOURCE = os.environ.get("TACKSIM_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BINARY = os.environ.get("TACKSIM_BINARY", os.path.join(SOURCE, "build", "cli", "tacksim"))
TESTBED = os.path.join(SOURCE, "scenes", "testbed.yaml")


@pytest.fixture
def testbed():
    return TESTBED


def tacksim_cli(*args, check=True):
    """Runs the tacksim command; returns the completed process (stderr as text)."""
    p = subprocess.run([BINARY, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"tacksim {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p


def last_row(csv_path):
    with open(csv_path) as f:
        lines = f.read().splitlines()
    names = lines[0].split(",")
    return dict(zip(names, lines[-1].split(",")))

"""Fixtures of the Python binding tests (tests/CMakeLists.txt runs them with pytest).

TSTN_BIN names the built `tstn` command, whose output each binding is checked against;
PYTHONPATH holds build/python. Tests that read ../shared/data skip when it is absent, and fail
under TSTN_CI=1, where it is always beside the clone.
"""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import tstn

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def tstn_bin():
    path = os.environ.get("TSTN_BIN")
    if not path:
        pytest.fail("TSTN_BIN is not set: run these tests through ctest (tests/CMakeLists.txt)")
    return path


@pytest.fixture(scope="session")
def run_cli(tstn_bin):
    """Runs `tstn ARGS...`; returns the completed process (stdout and stderr as text)."""
    def run(*args, check=True):
        done = subprocess.run([tstn_bin, *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"tstn {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
        return done
    return run


@pytest.fixture(scope="session")
def cli_json(run_cli):
    def run(*args):
        return json.loads(run_cli(*args, "--json").stdout)
    return run


@pytest.fixture(scope="session")
def shared_data():
    path = pathlib.Path(os.environ.get("TSTN_SHARED_DATA") or os.environ.get("TSTN_SHARED_DATA_DEFAULT")
                        or SOURCE_DIR.parent / "shared" / "data")
    if not path.is_dir():
        if os.environ.get("TSTN_CI") == "1":
            pytest.fail(f"shared data folder not found ({path}) under TSTN_CI=1, where it is always beside the clone")
        pytest.skip(f"shared data folder not found ({path}); set TSTN_SHARED_DATA to run this test")
    return path


@pytest.fixture(scope="session")
def body():
    return tstn.Body("procedural:1000")


def max_abs(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))

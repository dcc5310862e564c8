"""Shared fixtures of the Python module's tests (docs/PYTHON.md, Tests).

The module comes from PYTHONPATH (ctest and scripts/test.sh set it to <build>/python); the
`tendril` executable whose results the module must equal from TENDRIL_BIN (default
<build>/app/tendril next to the module).
"""
import json
import os
import subprocess

import pytest

import tendril

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _binary():
    path = os.environ.get("TENDRIL_BIN")
    if not path:
        module_dir = os.path.dirname(os.path.abspath(tendril.__file__))
        path = os.path.join(os.path.dirname(module_dir), "app", "tendril")
    return path


@pytest.fixture(scope="session")
def tendril_bin():
    path = _binary()
    if not os.access(path, os.X_OK):
        pytest.fail("the tendril executable is not at %s (set TENDRIL_BIN)" % path)
    return path


@pytest.fixture(scope="session")
def cli(tendril_bin):
    """Runs `tendril ARGS...` (bounded); returns its stdout, failing the test on a bad exit."""

    def run(*args, timeout=600, json_out=False):
        p = subprocess.run([tendril_bin, *args], capture_output=True, text=True, timeout=timeout)
        if p.returncode != 0:
            pytest.fail("tendril %s exited %d: %s" % (" ".join(args), p.returncode, p.stderr))
        return json.loads(p.stdout) if json_out else p.stdout

    return run


@pytest.fixture(scope="session")
def robot():
    return tendril.Robot.load("paper-sim")

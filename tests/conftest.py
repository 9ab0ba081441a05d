"""Shared helpers: run the CLI in a subprocess, small cases, MPI launch."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"


def run_cli(*args, cwd=None, timeout=600, env_extra=None, faults=None):
    """``python -m parsph ARGS`` in a subprocess (with ``faults``, FIELD:STEP:ID:VALUE
    strings, through ``tests/fault_injection.py``); returns the CompletedProcess."""
    env = dict(os.environ)
    env.setdefault("NUMBA_NUM_THREADS", "1")
    if env_extra:
        env.update(env_extra)
    program = fault_args(faults) if faults else ["-m", "parsph"]
    return subprocess.run([sys.executable, *map(str, program), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout, env=env)


@pytest.fixture
def tmp_case(tmp_path):
    """Write a case file from a YAML string; returns its path."""
    def write(text, name="case.yaml"):
        path = tmp_path / name
        path.write_text(text)
        return path
    return write


SMALL_TANK = """
name: small_tank
time: {end: 0.01, dt: auto}
particles: {dx: 0.02}
walls:
  - {start: [0.0, 0.0], end: [0.4, 0.0]}
  - {start: [0.0, 0.0], end: [0.0, 0.3]}
  - {start: [0.4, 0.0], end: [0.4, 0.3]}
fluid:
  - {x: [0.0, 0.2], y: [0.0, 0.2]}
output: {interval: 0.005}
"""


def fault_args(faults, *args):
    """Arguments of ``tests/fault_injection.py``: the faults (FIELD:STEP:ID:VALUE),
    then the command line's ARGS."""
    return [ROOT / "tests" / "fault_injection.py", *faults, "--", *args]


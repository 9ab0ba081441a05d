"""Every case in cases/ runs a couple of steps and writes a readable file."""

import numpy as np
import pytest

from conftest import CASES, run_cli
from parsph.io import read_snapshot

ALL_CASES = sorted(CASES.glob("*.yaml"))


@pytest.mark.parametrize("case", ALL_CASES, ids=[c.stem for c in ALL_CASES])
def test_case_runs(tmp_path, case):
    out = tmp_path / "smoke.h5"
    r = run_cli(case, "--output", out, "--set", "time.end=0.0005",
                "--set", "output.interval=0.00025", timeout=300)
    assert r.returncode == 0, r.stderr
    assert "steps" in r.stdout and "particle-steps/s" in r.stdout
    snap = read_snapshot(out, -1)
    assert snap["time"] == pytest.approx(0.0005, abs=1e-15)
    assert np.isfinite(snap["position"]).all() and np.isfinite(snap["density"]).all()


def test_python_m_and_check(tmp_path):
    r = run_cli(CASES / "dam_break.yaml", "--check")
    assert r.returncode == 0, r.stderr
    assert "dam_break" in r.stdout and "3600 fluid" in r.stdout

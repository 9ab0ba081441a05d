"""The HDF5 file: layout, resolved case, ids, and snapshots that survive a kill."""

import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import yaml

from conftest import SMALL_TANK, run_cli
from parsph import __version__
from parsph.io import SNAPSHOT_FIELDS, read_snapshot, read_times, snapshot_names


def test_layout_and_resolved_case(tmp_path, tmp_case):
    out = tmp_path / "tank.h5"
    r = run_cli(tmp_case(SMALL_TANK), "--output", out, "--set", "physics.alpha=0.02")
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["parsph_version"] == __version__
        case = yaml.safe_load(f.attrs["case"])
        assert case["physics"]["alpha"] == 0.02          # the override
        assert case["particles"]["h_factor"] == 1.3      # a default, filled in
        assert case["time"]["dt"] == "auto"
        assert f["parameters"].attrs["c0"] > 0
        names = sorted(f["snapshots"])
        assert names == [f"{k:06d}" for k in range(len(names))]
        g = f["snapshots"][names[-1]]
        n = g["id"].shape[0]
        assert g["position"].shape == (n, 2) and g["velocity"].shape == (n, 2)
        for k in ("density", "pressure", "mass", "kind"):
            assert g[k].shape == (n,)
        assert g["id"].dtype == np.int64 and g["kind"].dtype == np.int8
        assert "steps" in f["summary"].attrs
    np.testing.assert_allclose(read_times(out), [0.0, 0.005, 0.01], rtol=0, atol=1e-15)
    first, last = read_snapshot(out, 0), read_snapshot(out, -1)
    # ids are a stable, unique labelling: the same particles at every time
    assert len(np.unique(first["id"])) == len(first["id"])
    np.testing.assert_array_equal(first["id"], last["id"])
    np.testing.assert_array_equal(first["kind"], last["kind"])
    assert set(np.unique(first["kind"])) == {0, 1}
    assert last["step"] > 0 and set(SNAPSHOT_FIELDS) <= set(last)
    # wall particles are fixed; fluid ones moved
    walls = last["kind"] == 1
    np.testing.assert_array_equal(first["position"][walls], last["position"][walls])
    assert np.abs(first["position"][~walls] - last["position"][~walls]).max() > 0


def test_snapshots_readable_after_kill(tmp_path, tmp_case):
    out = tmp_path / "killed.h5"
    case = tmp_case(SMALL_TANK.replace("end: 0.01", "end: 50.0").replace(
        "interval: 0.005", "interval: 0.002"))
    proc = subprocess.Popen([sys.executable, "-m", "parsph", str(case), "--output", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            time.sleep(0.5)
            try:
                if len(snapshot_names(out)) >= 4:
                    break
            except (OSError, KeyError):
                pass
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    names = snapshot_names(out)
    assert len(names) >= 4
    for name in names[:-1]:
        snap = read_snapshot(out, name)
        assert np.isfinite(snap["position"]).all() and len(snap["id"]) > 0

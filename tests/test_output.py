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
from parsph.io import RESTART_FIELDS, SNAPSHOT_FIELDS, read_snapshot, read_times, snapshot_names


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
        for k in ("density", "pressure", "kind"):
            assert g[k].shape == (n,)
        assert g["id"].dtype == np.int64 and g["kind"].dtype == np.int8
        # the masses do not change: written once, by id; nor do the Lennard-Jones
        # walls (kind 1 only in /fixed, once)
        n_fixed = f["fixed"]["id"].shape[0]
        assert n_fixed > 0 and (f["fixed"]["kind"][...] == 1).all() and (g["kind"][...] == 0).all()
        assert "mass" not in g
        assert f["static"]["mass"].shape == f["static"]["id"].shape == (n + n_fixed,)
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
    complete = snapshot_names(out, complete_only=True)
    assert len(complete) >= 4 and complete == names[:len(complete)]
    # at most the one being written when the run was killed is incomplete
    assert len(names) - len(complete) <= 1
    first = read_snapshot(out, complete[0])
    for name in complete:   # every snapshot that says it is complete, every field
        snap = read_snapshot(out, name)
        n = len(first["id"])
        for key in SNAPSHOT_FIELDS + RESTART_FIELDS:
            assert len(snap[key]) == n, (name, key)
            assert np.isfinite(snap[key].astype(float)).all(), (name, key)
        assert np.array_equal(snap["id"], first["id"])


def test_single_precision_snapshots_and_their_restart(tmp_path):
    # float32 snapshots, less than half the bytes; the latest state kept in
    # double, so the run continues bit for bit from the last snapshot
    from conftest import CASES
    args = ["--set", "particles.dx=0.02", "--set", "output.interval=0.05"]
    full, small = tmp_path / "full.h5", tmp_path / "small.h5"
    assert run_cli(CASES / "dam_break.yaml", "--output", full, *args,
                   "--set", "time.end=0.2").returncode == 0
    r = run_cli(CASES / "dam_break.yaml", "--output", small, *args, "--set", "time.end=0.1",
                "--set", "output.precision=single")
    assert r.returncode == 0, r.stderr

    def bytes_per_row(path, name="000001"):
        with h5py.File(path, "r") as f:
            g = f["snapshots"][name]
            return sum(g[k].id.get_storage_size() for k in g) / g["id"].shape[0]

    assert bytes_per_row(full) == 73.0 and bytes_per_row(small) == 33.0
    snap = read_snapshot(small, 1)
    assert snap["position"].dtype == np.float32 and snap["mass"].dtype == np.float64
    ref = read_snapshot(full, 1)
    assert np.array_equal(snap["position"], ref["position"].astype(np.float32))
    r = run_cli("--restart", small, "--from", "0", "--output", tmp_path / "x.h5",
                "--set", "time.end=0.2")
    assert r.returncode == 2 and "single precision" in r.stderr
    r = run_cli("--restart", small, "--set", "time.end=0.2", "--set", "output.precision=double")
    assert r.returncode == 0, r.stderr
    for name in ("000003", "000004"):
        a, b = read_snapshot(full, name), read_snapshot(small, name)
        assert a["position"].tobytes() == b["position"].tobytes()

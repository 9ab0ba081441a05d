"""ParaView output: the XDMF index read back by VTK's own XDMF reader (the one
ParaView uses) gives the point counts, times and field values h5py reads."""

import numpy as np
import pytest

from conftest import CASES, ROOT, run_cli
from parsph.io import read_snapshot, read_times, snapshot_names
from parsph.io.xdmf import read_entries, read_fixed, xdmf_text

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def _arrays(grid):
    data = grid.GetPointData()
    step = {"points": vtk_to_numpy(grid.GetPoints().GetData())}
    for a in range(data.GetNumberOfArrays()):
        step[data.GetArrayName(a)] = vtk_to_numpy(data.GetArray(a))
    return step


def read_with_vtk(path):
    """{time: {'points': (N, 3), field: array, 'fixed walls': {...}}} of every time
    step of an XDMF file (the fixed walls, when they are a grid of their own)."""
    reader = vtk.vtkXdmfReader()
    reader.SetFileName(str(path))
    reader.UpdateInformation()
    info = reader.GetOutputInformation(0)
    key = vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS()
    out = {}
    for k in range(info.Length(key)):
        t = info.Get(key, k)
        reader.UpdateTimeStep(t)
        reader.Update()
        grid = reader.GetOutputDataObject(0)
        if grid.IsA("vtkMultiBlockDataSet"):   # particles, then the fixed walls
            step = _arrays(grid.GetBlock(0))
            step["fixed walls"] = _arrays(grid.GetBlock(1))
        else:
            step = _arrays(grid)
        out[t] = step
    return out


def check_against_h5(h5, xdmf, fixed_apart=False):
    import h5py
    steps = read_with_vtk(xdmf)
    times = read_times(h5)
    assert sorted(steps) == pytest.approx(sorted(times), abs=0)
    with h5py.File(h5, "r") as f:
        fixed = ({k: f["fixed"][k][...] for k in f["fixed"]}
                 if "fixed" in f and f["fixed"]["id"].shape[0] else None)
    assert (fixed is not None) == fixed_apart
    for name, t in zip(snapshot_names(h5), times):
        with h5py.File(h5, "r") as f:   # the rows the index points to, as stored
            snap = {k: f["snapshots"][name][k][...] for k in f["snapshots"][name]}
        got = steps[t]
        if fixed is not None:
            walls = got["fixed walls"]
            assert np.array_equal(walls["points"][:, :2], fixed["position"])
            assert np.array_equal(walls["kind"], fixed["kind"]) and (fixed["kind"] == 1).all()
        n = len(snap["id"])
        assert got["points"].shape == (n, 3)
        assert np.array_equal(got["points"][:, :2], snap["position"])
        assert not got["points"][:, 2].any()
        for field in ("velocity", "density", "pressure", "kind", "id"):
            values = got[field][:, :2] if field == "velocity" else got[field]
            assert np.array_equal(values, snap[field]), (name, field)
        assert "build_position" not in got


def test_every_run_writes_an_index_paraview_reads(tmp_path):
    out = tmp_path / "db.h5"
    r = run_cli(CASES / "dam_break.yaml", "--output", out, "--set", "particles.dx=0.02",
                "--set", "time.end=0.05", "--set", "output.interval=0.01")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "db.xdmf").exists()
    # Lennard-Jones walls do not change: written once, a grid of their own
    check_against_h5(out, tmp_path / "db.xdmf", fixed_apart=True)
    # continued into the same file: the index grows with it
    r = run_cli("--restart", out, "--set", "time.end=0.08")
    assert r.returncode == 0, r.stderr
    assert len(read_with_vtk(tmp_path / "db.xdmf")) == len(snapshot_names(out)) == 9
    check_against_h5(out, tmp_path / "db.xdmf", fixed_apart=True)
    # the run adds one grid per snapshot to those it keeps (the continued run
    # remade the first six from the file): the same text as made from scratch
    assert (tmp_path / "db.xdmf").read_text() == xdmf_text(
        "db.h5", read_entries(out), read_fixed(out))
    # the readers put the fixed walls back into every snapshot
    assert (read_snapshot(out, -1)["kind"] == 1).sum() == (read_snapshot(out, 0)["kind"] == 1).sum() > 0


def test_script_writes_the_index_for_an_existing_file(tmp_path):
    import subprocess
    import sys
    out = tmp_path / "slosh.h5"
    r = run_cli(CASES / "sloshing.yaml", "--output", out, "--set", "particles.dx=0.02",
                "--set", "time.end=0.04", "--set", "output.interval=0.02")
    assert r.returncode == 0, r.stderr
    (tmp_path / "slosh.xdmf").unlink()
    r = subprocess.run([sys.executable, ROOT / "scripts" / "xdmf.py", out], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    check_against_h5(out, tmp_path / "slosh.xdmf")
    bad = tmp_path / "bad.h5"
    bad.write_bytes(b"not hdf5")
    r = subprocess.run([sys.executable, ROOT / "scripts" / "xdmf.py", bad], capture_output=True,
                       text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr

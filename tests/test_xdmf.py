"""ParaView output: the XDMF index read back by VTK's own XDMF reader (the one
ParaView uses) gives the point counts, times and field values h5py reads."""

import numpy as np
import pytest

from conftest import CASES, ROOT, run_cli
from parsph.io import read_snapshot, read_times, snapshot_names

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read_with_vtk(path):
    """{time: {'points': (N, 3), field: array}} of every time step of an XDMF file."""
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
        data = grid.GetPointData()
        step = {"points": vtk_to_numpy(grid.GetPoints().GetData())}
        for a in range(data.GetNumberOfArrays()):
            step[data.GetArrayName(a)] = vtk_to_numpy(data.GetArray(a))
        out[t] = step
    return out


def check_against_h5(h5, xdmf):
    steps = read_with_vtk(xdmf)
    times = read_times(h5)
    assert sorted(steps) == pytest.approx(sorted(times), abs=0)
    for name, t in zip(snapshot_names(h5), times):
        snap = read_snapshot(h5, name, sort_by_id=False)
        got = steps[t]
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
    check_against_h5(out, tmp_path / "db.xdmf")
    # continued into the same file: the index grows with it
    r = run_cli("--restart", out, "--set", "time.end=0.08")
    assert r.returncode == 0, r.stderr
    assert len(read_with_vtk(tmp_path / "db.xdmf")) == len(snapshot_names(out)) == 9
    check_against_h5(out, tmp_path / "db.xdmf")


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

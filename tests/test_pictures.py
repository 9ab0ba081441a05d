"""Pictures: one colour scale for all frames, animations with a frame per
snapshot, and the figures `make run` ends with."""

import subprocess
import sys

import numpy as np
import pytest

from conftest import CASES, ROOT, run_cli
from parsph.io import read_attrs, snapshot_names

PIL = pytest.importorskip("PIL.Image")


@pytest.fixture(scope="module")
def slosh(tmp_path_factory):
    out = tmp_path_factory.mktemp("slosh") / "slosh.h5"
    r = run_cli(CASES / "sloshing.yaml", "--output", out, "--set", "particles.dx=0.02",
                "--set", "time.end=0.3", "--set", "output.interval=0.02")
    assert r.returncode == 0, r.stderr
    return out


def script(name, *args):
    return subprocess.run([sys.executable, ROOT / "scripts" / name, *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def test_one_colour_scale_from_hydrostatics(slosh):
    from parsph.plotting import colour_range, snapshots_at
    par = read_attrs(slosh, "parameters")
    snaps = snapshots_at(slosh, [0.1, 0.2, 0.3])
    lo, hi = colour_range(slosh, snaps, "pressure", "hydrostatic")
    assert (lo, hi) == (0.0, pytest.approx(par["rho0"] * par["gravity"] * par["depth"] / 1e3))
    rlo, rhi = colour_range(slosh, snaps, "pressure", "robust")
    values = np.concatenate([s["pressure"][s["kind"] == 0] for s in snaps]) / 1e3
    assert rlo == pytest.approx(np.percentile(values, 1))
    assert rhi == pytest.approx(np.percentile(values, 99))
    alo, ahi = colour_range(slosh, snaps, "pressure", "auto")
    assert alo == min(lo, rlo) and ahi == max(hi, rhi)


def test_frames_and_animation(slosh, tmp_path):
    png = tmp_path / "frames.png"
    r = script("plot_particles.py", slosh, "--times", 0.1, 0.2, "--out", png, "--xlim", 0, 1.3)
    assert r.returncode == 0, r.stderr
    assert PIL.open(png).size[0] >= 1000
    gif = tmp_path / "run.gif"
    r = script("animate.py", slosh, "--out", gif, "--color", "speed")
    assert r.returncode == 0, r.stderr
    movie = PIL.open(gif)
    assert movie.n_frames == len(snapshot_names(slosh)) == 16
    r = script("animate.py", slosh, "--out", tmp_path / "run.avi")
    assert r.returncode != 0 and "gif or .mp4" in r.stderr


def test_the_main_jobs_figures(slosh, tmp_path):
    r = script("sloshing_figures.py", slosh, "--out-dir", tmp_path, "--frames", 3)
    assert r.returncode == 0, r.stderr
    paths = [line.split(" ")[0] for line in r.stdout.splitlines()]
    names = sorted(p.rsplit("/", 1)[-1] for p in paths)
    assert names == ["slosh.gif", "slosh_frames.png", "slosh_walls.csv", "slosh_walls.png"]
    table = np.loadtxt(tmp_path / "slosh_walls.csv", delimiter=",", skiprows=1)
    assert table.shape == (16, 3)
    # the tank starts moving right: the water rises at the left wall first
    assert table[5, 1] > table[0, 1] > table[5, 2]

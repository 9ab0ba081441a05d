"""Bad input of every kind ends in exit 0 or exit 2 with one line, never a
traceback: a generated corpus over every key of every case, and files that are
not what a case file should be."""

import os
import subprocess

import pytest
import yaml

from conftest import CASES, run_cli
from parsph.config import CaseError, flat_keys, load_case, to_dict
from parsph.scene import check_size

WRONG = {"text": "abc", "negative": -1, "huge": 1e300, "list": [1, 2, 3],
         "mapping": {"a": 1}, "null": None, "400 digits": int("7" * 400)}


def corpus():
    for path in sorted(CASES.glob("*.yaml")):
        keys = flat_keys(to_dict(load_case(path)))
        for key in keys:
            if key.endswith(".len"):
                continue
            for label, value in WRONG.items():
                yield path, key, label, value


@pytest.mark.parametrize("path", sorted(CASES.glob("*.yaml")), ids=lambda p: p.stem)
def test_every_key_given_a_wrong_kind_of_value(path):
    # in process, parse and size check only (the CLI path is the same code and
    # is exercised below): a CaseError with one line, or a case that is valid
    checked = refused = 0
    for case_path, key, label, value in corpus():
        if case_path != path:
            continue
        assignment = f"{key}={yaml.safe_dump(value, default_flow_style=True).strip()}"
        assignment = assignment.removesuffix("...").strip()
        checked += 1
        try:
            case = load_case(case_path, [assignment])
            check_size(case)
        except CaseError as err:
            text = str(err)
            assert "\n" not in text and len(text) < 600, (assignment, text)
            refused += 1
    assert checked > 100 and refused > checked // 2


def cli(tmp_path, content, *extra):
    path = tmp_path / "case.yaml"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    return run_cli(path, "--check", *extra, timeout=120)


def one_line(r, *words):
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr[-2000:]
    for w in words:
        assert w in lines[0], lines[0]


def test_files_that_are_not_case_files(tmp_path):
    good = (CASES / "dam_break.yaml").read_text()
    one_line(cli(tmp_path, os.urandom(3000)), "not UTF-8")
    one_line(cli(tmp_path, "name: caf\xe9\n".encode("latin-1")), "not UTF-8")
    one_line(cli(tmp_path, "a: " + "[" * 5000 + "]" * 5000 + "\n"), "nested too deeply")
    one_line(cli(tmp_path, "- 1\n- 2\n"), "mapping of keys")
    one_line(cli(tmp_path, "name: a\n\tparticles: {dx: 0.01}\n"), "not valid YAML")
    one_line(cli(tmp_path, good + "\nname: twice\n"), "name", "given twice")
    one_line(cli(tmp_path, good, "--set", "fluid.0.x=[0, " + "9" * 400 + "]"), "fluid[0].x")
    # the default output file is <name>.h5: a 5000-character name cannot be one
    one_line(cli(tmp_path, good, "--set", "name=" + "x" * 5000), "output.path", "...",
             "File name too long")
    one_line(cli(tmp_path, good, "--set", "time.end=" + "1" * 400), "time.end", "...")


def test_too_many_particles_is_refused_before_allocating(tmp_path):
    r = run_cli(CASES / "dam_break.yaml", "--check", "--set", "particles.dx=0.00001",
                timeout=60)
    one_line(r, "particles.dx", "particles", "GiB")


@pytest.fixture
def tiny_disk(tmp_path):
    """A 1.5 MiB file system (tmpfs), or skip where mounting is not allowed."""
    where = tmp_path / "disk"
    where.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1536k", "tmpfs", str(where)],
                       capture_output=True)
    if r.returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    yield where
    subprocess.run(["umount", "-l", str(where)])


def test_full_disk_while_writing(tiny_disk, tmp_path):
    import shutil
    from parsph.io import read_snapshot, snapshot_names
    out = tiny_disk / "run.h5"
    r = run_cli(CASES / "dam_break.yaml", "--output", out, "--set", "particles.dx=0.01",
                "--set", "output.interval=0.01", "--set", "time.end=0.5")
    assert r.returncode == 4, (r.returncode, r.stderr[-3000:])
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("parsph:")]
    assert len(lines) == 1 and "No space left" in lines[0] and "--restart" in lines[0]
    assert "Traceback" not in r.stderr
    names = snapshot_names(out, complete_only=True)
    assert len(names) >= 2
    first = read_snapshot(out, names[0])
    for name in names:
        snap = read_snapshot(out, name)
        assert len(snap["id"]) == len(snap["position"]) == len(first["id"]) > 0
    # room made (the file moved to a larger disk): the run continues from there
    moved = tmp_path / "moved.h5"
    shutil.copy(out, moved)
    t_last = float(read_snapshot(moved, names[-1])["time"])
    r = run_cli("--restart", moved, "--set", f"time.end={t_last + 0.05:.2f}")
    assert r.returncode == 0, r.stderr[-2000:]
    assert len(snapshot_names(moved, complete_only=True)) == len(names) + 5

"""Short runs of every case with every wall method, time scheme and density
diffusion, serial and on 2 ranks, to check that a change of the code leaves
every result as it was, bit for bit.

    python scripts/same_results.py run DIR            # the runs into DIR/*.h5
    python scripts/same_results.py compare OLD NEW    # every run of OLD against NEW
    python scripts/same_results.py list               # the runs, one line each

``run`` writes DIR/<case>-<method>-<scheme>-<diffusion>-n<ranks>.h5 (a run the
case refuses is recorded as DIR/<name>.refused with the message). ``compare``
compares the snapshots of each pair of files of the same name with
:func:`scripts.compare_runs.compare` (every particle dataset of every snapshot,
the build positions a restart needs included, as bytes, rows sorted by id) and
the probes' tables, and also each 2-rank run of NEW against its serial twin
(runs OLD refused too); it exits 0 when everything is identical, 1 when
something differs or is missing. Restarts, guard stops, signals and
single-precision output are the test suite's (tests/test_restart.py,
test_mpi.py). Each run is coarse (dx 1-2 cm) and short (a few dozen steps, a few
neighbour-list rebuilds, two or three snapshots), so the whole set takes a few
minutes on two cores.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compare_runs import compare  # noqa: E402

from parsph.io import RESTART_FIELDS, SNAPSHOT_FIELDS, read_probes  # noqa: E402
from parsph.launch import run as launch  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent

#: per case: the overrides that make it short and coarse
SHORT = {
    "dam_break": ["particles.dx=0.02", "time.end=0.08", "output.interval=0.04"],
    "gravity_wave": ["particles.dx=0.02", "time.end=0.06", "output.interval=0.03"],
    # with the seed paper's sums and kernel (the case's Riemann sums are in the
    # wall-impact runs): the standard loop with moving walls
    "sloshing": ["particles.dx=0.02", "time.end=0.06", "output.interval=0.03",
                 "probes.pressure=[{name: W1, at: [0.0, 0.05], motion: tank}]",
                 "physics.formulation=standard", "particles.kernel=cubic_spline",
                 "particles.h_factor=1.3"],
    "wall_impact": ["particles.dx=0.02", "time.end=0.06", "output.interval=0.03"],
    "still_water": ["particles.dx=0.025", "time.end=0.06", "output.interval=0.03"],
    "wave_maker": ["particles.dx=0.01", "time.end=0.06", "output.interval=0.03"],
}
#: (wall method, time scheme, density diffusion)
VARIANTS = [
    ("lennard_jones", "predictor_corrector", 0.0),
    ("lennard_jones", "kick_drift_kick", 0.1),
    ("dummy", "predictor_corrector", 0.1),
    ("dummy", "kick_drift_kick", 0.0),
    ("dynamic", "predictor_corrector", 0.0),
    ("dynamic", "kick_drift_kick", 0.1),
]
SCHEME_TAG = {"predictor_corrector": "pc", "kick_drift_kick": "kdk"}
RANKS = (1, 2)


def runs():
    """(file stem, case file, overrides, ranks) of every run."""
    out = []
    for case, short in SHORT.items():
        for method, scheme, diffusion in VARIANTS:
            sets = short + [f"boundary.method={method}", f"time.scheme={scheme}",
                            f"physics.density_diffusion={diffusion}"]
            for ranks in RANKS:
                stem = f"{case}-{method}-{SCHEME_TAG[scheme]}-d{diffusion:g}-n{ranks}"
                out.append((stem, ROOT / "cases" / f"{case}.yaml", sets, ranks))
    return out


def run_all(directory: Path) -> int:
    directory.mkdir(parents=True, exist_ok=True)
    failed = 0
    for stem, case, sets, ranks in runs():
        target = directory / f"{stem}.h5"
        args = ["-m", "parsph", str(case), "--output", str(target), "--overwrite"]
        for s in sets:
            args += ["--set", s]
        done = launch(args, ranks=ranks, timeout=600, cwd=ROOT)
        refused = directory / f"{stem}.refused"
        refused.unlink(missing_ok=True)
        if done.returncode == 2:
            refused.write_text(done.stderr)
            print(f"{stem}: refused: {done.stderr.strip().splitlines()[-1]}")
        elif done.returncode != 0:
            failed += 1
            print(f"{stem}: FAILED (exit {done.returncode})\n{done.stderr[-2000:]}")
        else:
            print(f"{stem}: done")
    return 1 if failed else 0


def same_probes(a: Path, b: Path) -> bool:
    pa, pb = read_probes(a), read_probes(b)
    if sorted(pa) != sorted(pb):
        return False
    for name in pa:
        x, y = np.asarray(pa[name]), np.asarray(pb[name])
        if x.shape != y.shape or x.tobytes() != y.tobytes():
            return False
    return True


def compare_pair(a: Path, b: Path) -> str | None:
    """None when the two files hold the same snapshots and probes; else why not."""
    try:
        rows = compare(a, b, SNAPSHOT_FIELDS + RESTART_FIELDS)
    except ValueError as err:
        return str(err)
    for name, t, diffs in rows:
        differ = [k for k, d in diffs.items() if d is not None]
        if differ:
            return f"snapshot {name} (t = {t:.6g} s) differs in {', '.join(differ)}"
    if not same_probes(a, b):
        return "probes differ"
    return None


def compare_all(old: Path, new: Path) -> int:
    bad = 0
    for stem, _, _, ranks in runs():
        a, b = old / f"{stem}.h5", new / f"{stem}.h5"
        refused = (old / f"{stem}.refused").exists()
        if not b.exists():
            if not refused:
                bad += 1
            print(f"{stem}: " + ("refused in OLD and not run in NEW" if refused
                                 else f"missing in {new}"))
            continue
        if not refused and not a.exists():
            bad += 1
            print(f"{stem}: missing in {old}")
            continue
        # a run OLD refused is checked only against its serial twin in NEW
        why = None if refused else compare_pair(a, b)
        if why is None and ranks > 1:
            twin = new / f"{stem[:-len(str(ranks))]}1.h5"
            if twin.exists():
                why = compare_pair(twin, b)
                why = None if why is None else f"2 ranks against serial: {why}"
        if why is not None:
            bad += 1
            print(f"{stem}: DIFFERS: {why}")
        elif refused:
            print(f"{stem}: refused in OLD; " + ("identical to its serial twin"
                                                  if ranks > 1 else "runs in NEW"))
        else:
            print(f"{stem}: identical")
    print(f"{bad} of {len(runs())} runs differ or are missing" if bad else "all identical")
    return 1 if bad else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("directory", type=Path)
    c = sub.add_parser("compare")
    c.add_argument("old", type=Path)
    c.add_argument("new", type=Path)
    sub.add_parser("list")
    args = ap.parse_args(argv)
    if args.command == "run":
        return run_all(args.directory)
    if args.command == "compare":
        return compare_all(args.old, args.new)
    for stem, case, sets, ranks in runs():
        print(stem, case.name, " ".join(sets), f"ranks={ranks}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

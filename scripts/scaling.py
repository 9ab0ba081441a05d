#!/usr/bin/env python
"""Wall time of a case on 1 and 2 ranks: by default the dam break at the paper's resolution and 4x the particles.

    python scripts/scaling.py [--case cases/dam_break.yaml] [--end 0.15] [--dx 0.005 0.0025]
                              [--no-oversubscribe] [--repeat K] [--ceiling]
                              [--set KEY=VALUE ...] [--record [FILE]]

    python scripts/scaling.py --case cases/dam_break_3d.yaml --end 6 --ceiling \
        --record scripts/results/scaling_3d.txt     # SPHERIC Test 2 at its dx, the whole run

Each run is ``[mpirun -n R] parsph CASE`` with one numba
thread per rank; the table gives wall seconds (compile excluded: the first
step is left out), the parallel efficiency T1 / (2 T2), the share of rank 0's
time spent communicating (rebalance, migration, halo build and refresh) and
the load imbalance (max / mean work per rank, over the rebuilds: fluid particles
times the rank's measured seconds per particle).
With ``--repeat K`` the serial and 2-rank runs alternate K times and each
2-rank run's efficiency is taken against the serial run just before it (this
machine's speed drifts by tens of percent over minutes; a pair run back to
back does not), then the median efficiency is given.

With ``--ceiling`` each pair also gets two independent serial runs at once,
one pinned to each of cores 0 and 1 (``taskset``): ``ceiling`` = serial
time alone / the slower of the two. Two ranks wait for each other at every
step, so they can go no faster than the slower of two processes that share
the machine: the efficiency this machine allows at that moment. ``of_ceiling`` = efficiency / ceiling.
Runs are started through :mod:`parsph.launch` (Open MPI's settings as root included).
"""

import argparse
import os
import subprocess
import statistics
import tempfile
from pathlib import Path

import h5py

from parsph import launch
from parsph.config import load_case

ROOT = Path(__file__).resolve().parent.parent


DEFAULT_CASE = ROOT / "cases" / "dam_break.yaml"


def case_args(case, dx, end, out, sets=()):
    """``python`` arguments of one run of ``case`` (``dx`` None: the case's)."""
    args = ["-m", "parsph", str(case), "--set", f"time.end={end}",
            "--set", f"output.interval={end}", "--set", "output.progress=false",
            "--output", str(out), "--overwrite"]
    if dx is not None:
        args += ["--set", f"particles.dx={dx}"]
    for o in sets:
        args += ["--set", o]
    return args


def run(case, ranks, dx, end, out, sets=(), oversubscribe=True):
    args = case_args(case, dx, end, out, sets)
    result = launch.run(args, ranks=ranks, env=dict(os.environ, NUMBA_NUM_THREADS="1"),
                        oversubscribe=oversubscribe)
    if result.returncode != 0:
        raise SystemExit(f"scaling: run failed ({result.returncode}): {result.stderr[-2000:]}")
    with h5py.File(out, "r") as f:
        return dict(f["summary"].attrs)


def side_by_side(case, dx, end, tmp, sets=()):
    """Loop seconds of two serial runs started together, one pinned to each core."""
    procs, outs = [], []
    for core in (0, 1):
        out = tmp / f"side{core}_{dx}.h5"
        cmd = ["taskset", "-c", str(core)] + launch.command(case_args(case, dx, end, out, sets), 1)
        procs.append(subprocess.Popen(cmd, env=launch.environment(dict(
            os.environ, NUMBA_NUM_THREADS="1")), stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE, text=True))
        outs.append(out)
    seconds = []
    for proc, out in zip(procs, outs):
        _, err = proc.communicate()
        if proc.returncode != 0:
            raise SystemExit(f"scaling: side-by-side run failed ({proc.returncode}): {err[-2000:]}")
        with h5py.File(out, "r") as f:
            a = f["summary"].attrs
            seconds.append(float(a["wall_seconds"] - a["first_step_seconds"]))
    return seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", type=Path, default=DEFAULT_CASE,
                    help="the case file (default: cases/dam_break.yaml)")
    ap.add_argument("--end", type=float, default=0.15)
    ap.add_argument("--dx", type=float, nargs="+", default=None,
                    help="spacings (default: 0.005 0.0025 for the dam break, else the case's)")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                    help="a case override for every run")
    ap.add_argument("--no-oversubscribe", action="store_true",
                    help="start mpirun without --oversubscribe (as many cores as ranks)")
    ap.add_argument("--repeat", type=int, default=1, metavar="K",
                    help="alternate the serial and 2-rank runs K times (median efficiency)")
    ap.add_argument("--ceiling", action="store_true",
                    help="also time two serial runs at once, one per core (the machine's ceiling)")
    ap.add_argument("--record", nargs="?", const=ROOT / "scripts" / "results" / "scaling.txt",
                    type=Path, default=None, metavar="FILE",
                    help="write the table to FILE (default: scripts/results/scaling.txt)")
    args = ap.parse_args()
    if not args.case.is_file():
        ap.error(f"--case {args.case}: no such file")
    if args.dx is None:
        args.dx = [0.005, 0.0025] if args.case.resolve() == DEFAULT_CASE else [None]
    case_dx = load_case(args.case, args.sets).particles.dx
    tmp = Path(tempfile.mkdtemp(prefix="parsph-scaling-"))
    lines = [f"# {args.case.stem}, {args.end:g} s simulated, one numba thread per rank"
             + (", without --oversubscribe" if args.no_oversubscribe else "")
             + "".join(f", {o}" for o in args.sets),
             f"{'dx':>7} {'particles':>9} {'ranks':>5} {'steps':>6} {'wall_s':>8} "
             f"{'efficiency':>10} {'comm_%':>7} {'imbalance mean/max':>19}"]
    for dx in args.dx:
        pairs, ceilings = [], []
        for _ in range(args.repeat):
            base = None
            for ranks in (1, 2):
                s = run(args.case, ranks, dx, args.end, tmp / f"r{ranks}_{dx}.h5", args.sets,
                        not args.no_oversubscribe)
                loop = s["wall_seconds"] - s["first_step_seconds"]
                base = base or loop
                eff = base / (ranks * loop)
                comm = 100 * s["comm_seconds"] / s["wall_seconds"]
                lines.append(f"{dx or case_dx:7.4f} {s['particles']:9d} {ranks:5d} {s['steps']:6d} "
                             f"{loop:8.2f} {eff:10.2f} {comm:7.1f} "
                             f"{s['imbalance_mean']:9.3f}/{s['imbalance_max']:.3f}")
                print(lines[-1], flush=True)
            pairs.append(eff)
            if args.ceiling:
                a, b = side_by_side(args.case, dx, args.end, tmp, args.sets)
                ceiling = base / max(a, b)
                ceilings.append(ceiling)
                lines.append(f"# two serial runs at once, one per core: {a:.2f} s and {b:.2f} s; "
                             f"ceiling {ceiling:.2f}, efficiency / ceiling {eff / ceiling:.2f}")
                print(lines[-1], flush=True)
        if args.repeat > 1:
            lines.append(f"# dx {dx or case_dx:g}: median efficiency of {len(pairs)} back-to-back pairs "
                         f"{statistics.median(pairs):.2f} (each: "
                         f"{', '.join(f'{e:.2f}' for e in pairs)})")
            print(lines[-1], flush=True)
        if args.ceiling:
            lines.append(f"# dx {dx or case_dx:g}: median ceiling {statistics.median(ceilings):.2f}, "
                         f"median efficiency / ceiling "
                         f"{statistics.median(e / c for e, c in zip(pairs, ceilings)):.2f}")
            print(lines[-1], flush=True)
    text = "\n".join(lines)
    if args.record:
        args.record.write_text(text + "\n")
    print(text)


if __name__ == "__main__":
    main()

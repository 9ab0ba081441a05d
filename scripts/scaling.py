#!/usr/bin/env python
"""Wall time of the dam break on 1 and 2 ranks, at the paper's resolution and 4x the particles.

    python scripts/scaling.py [--end 0.15] [--dx 0.005 0.0025] [--no-oversubscribe]
                              [--set KEY=VALUE ...] [--record]

Each run is ``[mpirun -n R] parsph cases/dam_break.yaml`` with one numba
thread per rank; the table gives wall seconds (compile excluded: the first
step is left out), the parallel efficiency T1 / (2 T2), the share of rank 0's
time spent communicating (rebalance, migration, halo build and refresh) and
the load imbalance (max / mean fluid particles per rank, over the rebuilds).
Runs are started through :mod:`parsph.launch` (Open MPI's settings as root included).
"""

import argparse
import os
import tempfile
from pathlib import Path

import h5py

from parsph import launch

ROOT = Path(__file__).resolve().parent.parent


def run(ranks, dx, end, out, sets=(), oversubscribe=True):
    args = ["-m", "parsph", str(ROOT / "cases" / "dam_break.yaml"),
            "--set", f"particles.dx={dx}", "--set", f"time.end={end}",
            "--set", f"output.interval={end}", "--set", "output.progress=false",
            "--output", str(out)]
    for o in sets:
        args += ["--set", o]
    result = launch.run(args, ranks=ranks, env=dict(os.environ, NUMBA_NUM_THREADS="1"),
                        oversubscribe=oversubscribe)
    if result.returncode != 0:
        raise SystemExit(f"scaling: run failed ({result.returncode}): {result.stderr[-2000:]}")
    with h5py.File(out, "r") as f:
        return dict(f["summary"].attrs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--end", type=float, default=0.15)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.005, 0.0025])
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                    help="a case override for every run")
    ap.add_argument("--no-oversubscribe", action="store_true",
                    help="start mpirun without --oversubscribe (as many cores as ranks)")
    ap.add_argument("--record", action="store_true", help="write scripts/results/scaling.txt")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="parsph-scaling-"))
    lines = [f"# dam break, {args.end:g} s simulated, one numba thread per rank"
             + (", without --oversubscribe" if args.no_oversubscribe else "")
             + "".join(f", {o}" for o in args.sets),
             f"{'dx':>7} {'particles':>9} {'ranks':>5} {'steps':>6} {'wall_s':>8} "
             f"{'efficiency':>10} {'comm_%':>7} {'imbalance mean/max':>19}"]
    for dx in args.dx:
        base = None
        for ranks in (1, 2):
            s = run(ranks, dx, args.end, tmp / f"r{ranks}_{dx}.h5", args.sets,
                    not args.no_oversubscribe)
            loop = s["wall_seconds"] - s["first_step_seconds"]
            base = base or loop
            eff = base / (ranks * loop)
            comm = 100 * s["comm_seconds"] / s["wall_seconds"]
            lines.append(f"{dx:7.4f} {s['particles']:9d} {ranks:5d} {s['steps']:6d} "
                         f"{loop:8.2f} {eff:10.2f} {comm:7.1f} "
                         f"{s['imbalance_mean']:9.3f}/{s['imbalance_max']:.3f}")
            print(lines[-1], flush=True)
    text = "\n".join(lines)
    if args.record:
        (ROOT / "scripts" / "results" / "scaling.txt").write_text(text + "\n")
    print(text)


if __name__ == "__main__":
    main()

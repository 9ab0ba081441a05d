#!/usr/bin/env python
"""SPHERIC Test 2 (Kleefsman et al. 2005, the MARIN 3D dam break): the water
heights H1-H4 of runs of cases/dam_break_3d.yaml against the experiment.

    python scripts/spheric_test2.py RUN.h5 [RUN2.h5 ...] [--dualsphysics DIR[:THREADS] ...]
                                   [--until 6] [--csv T.csv] [--plot H.png]

For each run (parsph's HDF5 files; DualSPHysics run folders with the heights
of its gauges in heights_gauges.csv, columns t_s, H1_m .. H4_m, beside its
Run.out and RunPARTs.csv):
per gauge, the RMS difference to the measured heights over 0 to ``--until``
(or to the run's end, if sooner) on the experiment's samples, and the time
the front first raises the water at H3, H2, H1 above ``--wet`` (2 cm) against
the experiment's; and the run's spacing and run time (wall seconds to the
simulated time it reached; DualSPHysics': its RunPARTs.csv). A height is NaN
where no water is over
the gauge: it counts as 0 (the floor), as the experiment reads a dry gauge.
Writes the table as CSV and a figure of the four gauges.
"""

from __future__ import annotations

import argparse
import csv
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from parsph.io import read_probes  # noqa: E402

#: the measured heights (their source in the file's header)
EXPERIMENT = ROOT / "parsph" / "data" / "spheric_test2_heights.csv"
GAUGES = ("H1", "H2", "H3", "H4")
#: the gauges the front reaches, in the order it reaches them (H4 is in the reservoir)
FRONT = ("H3", "H2", "H1")


def read_table(path) -> dict:
    """A CSV table with one header line (after any '#' lines), by column name."""
    lines = [ln for ln in Path(path).read_text().splitlines() if ln and not ln.startswith("#")]
    names = [n.strip() for n in lines[0].split(",")]
    values = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {n: values[:, k] for k, n in enumerate(names)}


def experiment(path=EXPERIMENT) -> dict:
    data = read_table(path)
    return {"t": data["t_s"], **{g: data[f"{g}_m"] for g in GAUGES}}


def parsph_run(path) -> dict:
    """Heights and facts of a parsph run (its elevation probes H1-H4)."""
    import h5py
    probes = read_probes(path)
    with h5py.File(path, "r") as f:
        par, summary = dict(f["parameters"].attrs), dict(f["summary"].attrs)
        ranks = int(f.attrs.get("ranks", 1))
    return {"label": f"parsph dx {par['dx'] * 100:g} cm, c0 {par['c0']:.3g} m/s, "
                     f"{ranks} rank{'s' * (ranks > 1)}",
            "code": "parsph", "dx": float(par["dx"]), "t": probes["time"],
            **{g: np.nan_to_num(probes[g], nan=0.0) for g in GAUGES},
            "seconds": float(summary.get("wall_seconds", np.nan)), "cores": ranks}


def dualsphysics_run(spec) -> dict:
    """Heights and facts of a DualSPHysics run folder, given as ``DIR`` or
    ``DIR:THREADS`` (the solver's files do not say how many threads it had):
    heights_gauges.csv (heights.py), the spacing from Run.out, the run time
    to the last part written from RunPARTs.csv (a run stopped early counts to
    where it got)."""
    folder, _, threads = str(spec).partition(":")
    folder = Path(folder)
    data = read_table(folder / "heights_gauges.csv")
    dp = re.search(r"Dp=([0-9.eE+-]+)", (folder / "Run.out").read_text(errors="replace"))
    dp = float(dp.group(1)) if dp else np.nan
    parts = [ln.split(";") for ln in (folder / "RunPARTs.csv").read_text().splitlines()[1:]]
    seconds = float(parts[-1][12]) if parts else np.nan   # SimRuntime [s]
    cores = int(threads) if threads else 0
    return {"label": f"DualSPHysics dp {dp * 100:g} cm"
                     + (f", {cores} thread{'s' * (cores > 1)}" if cores else ""),
            "code": "DualSPHysics", "dx": dp, "t": data["t_s"],
            **{g: np.nan_to_num(data[f"{g}_m"], nan=0.0) for g in GAUGES},
            "seconds": seconds, "cores": cores}


def arrival(t, height, wet: float) -> float:
    """The first time the height exceeds ``wet`` (NaN: never)."""
    above = np.flatnonzero(height > wet)
    return float(t[above[0]]) if len(above) else np.nan


def compare(run: dict, exp: dict, until: float, wet: float) -> dict:
    """RMS of run - experiment per gauge over [0, min(until, run's end)] on the
    experiment's samples, and the front's arrival times."""
    end = min(until, float(run["t"][-1]))
    keep = (exp["t"] >= 0.0) & (exp["t"] <= end)
    t = exp["t"][keep]
    row = {"run": run["label"], "code": run["code"], "dx_m": run["dx"], "until_s": end,
           "run_end_s": float(run["t"][-1]), "run_seconds": run["seconds"],
           "cores": run["cores"]}
    for g in GAUGES:
        sim = np.interp(t, run["t"], run[g])
        row[f"rms_{g}_m"] = float(np.sqrt(np.mean((sim - exp[g][keep]) ** 2)))
    for g in FRONT:
        row[f"arrival_{g}_s"] = arrival(run["t"], run[g], wet)
        row[f"arrival_{g}_exp_s"] = arrival(exp["t"], exp[g], wet)
    return row


def plot(runs: list, exp: dict, until: float, path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for ax, g in zip(axes, GAUGES):
        keep = exp["t"] <= until
        ax.plot(exp["t"][keep], exp[g][keep], color="black", lw=1.2, label="experiment (MARIN)")
        for run in runs:
            ax.plot(run["t"], run[g], lw=1.0, label=run["label"])
        ax.set_ylabel(f"{g} height (m)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("t (s)")
    axes[-1].set_xlim(0.0, until)
    fig.suptitle("SPHERIC Test 2: water heights at the gauges", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", help="parsph output files of cases/dam_break_3d.yaml")
    ap.add_argument("--dualsphysics", nargs="*", default=[], metavar="DIR[:THREADS]",
                    help="run_marin.sh output folders (with heights_gauges.csv, Run.out "
                         "and RunPARTs.csv), each with its thread count")
    ap.add_argument("--until", type=float, default=6.0, help="end of the RMS window, s")
    ap.add_argument("--wet", type=float, default=0.02,
                    help="height that marks the front's arrival, m")
    ap.add_argument("--csv", help="table (default: spheric_test2.csv beside the first run)")
    ap.add_argument("--plot", help="figure (default: spheric_test2.png beside the first run)")
    args = ap.parse_args(argv)
    if not args.runs and not args.dualsphysics:
        ap.error("give at least one run")
    exp = experiment()
    runs = [parsph_run(p) for p in args.runs] + [dualsphysics_run(d) for d in args.dualsphysics]
    rows = [compare(r, exp, args.until, args.wet) for r in runs]
    first = Path(args.runs[0] if args.runs else args.dualsphysics[0].partition(":")[0])
    here = first.parent if first.suffix else first
    table = Path(args.csv) if args.csv else here / "spheric_test2.csv"
    with open(table, "w", newline="") as fh:
        # (the run's label has commas: the csv module quotes it)
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"{'run':40s} {'to s':>5s} {'run s':>14s}  RMS H1    H2     H3     H4 (m)   "
          "arrival H3 H2 H1 (s)")
    for row in rows:
        rms = " ".join(f"{row[f'rms_{g}_m']:.4f}" for g in GAUGES)
        arr = " ".join(f"{row[f'arrival_{g}_s']:.3f}" for g in FRONT)
        took = f"{row['run_seconds']:.1f} to {row['run_end_s']:.2f}"
        print(f"{row['run']:40s} {row['until_s']:5.2f} {took:>14s}  {rms}   {arr}")
    exp_arr = " ".join(f"{rows[0][f'arrival_{g}_exp_s']:.3f}" for g in FRONT)
    print(f"{'experiment':40s} {'':5s} {'':14s}  {'':27s}   {exp_arr}")
    png = Path(args.plot) if args.plot else here / "spheric_test2.png"
    plot(runs, exp, min(args.until, max(float(r["t"][-1]) for r in runs)), png)
    print(table)
    print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main())

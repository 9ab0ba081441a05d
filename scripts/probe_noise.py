#!/usr/bin/env python
"""The noise of a run's pressure: at each pressure probe and in the water's field.

    python scripts/probe_noise.py RUN.h5 ... [--from T0] [--to T1] [--window W] [--csv FILE]

Per run and pressure probe, over the wet samples in [T0, T1] s: the mean and
the noise (std of the probe minus its running mean over W s; default 0.2 in
t sqrt(g / depth), as in the wall-impact case), both relative to
rho0 g depth. Also the field's particle-to-particle noise (RMS of each
particle's pressure minus the Shepard average around it, over the snapshots in
[T0, T1]), measured with the same yardstick for every run (cubic spline,
h = 1.3 dx), so that runs with other kernels compare. Then the run's settings
and run time.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from parsph.io import read_attrs  # noqa: E402
from parsph.kernels.smoothing import CUBIC_SPLINE  # noqa: E402
from parsph.measure import pressure_noise, probe_noise, settings_label  # noqa: E402


def field_noise(path, t0, t1) -> float:
    """The field's particle-to-particle pressure noise over the snapshots in
    [t0, t1], in rho0 g depth, with one yardstick for every run (cubic spline,
    h = 1.3 dx)."""
    dx = float(read_attrs(path, "parameters")["dx"])
    return pressure_noise(path, t0, t1, h=1.3 * dx, kernel=CUBIC_SPLINE)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path, help="parsph output files")
    ap.add_argument("--from", dest="t0", type=float, default=0.0, help="start of the window, s")
    ap.add_argument("--to", dest="t1", type=float, default=math.inf, help="end of the window, s")
    ap.add_argument("--window", type=float,
                    help="running-mean width, s (default: 0.2 in t sqrt(g / depth))")
    ap.add_argument("--csv", type=Path, help="the table as CSV")
    args = ap.parse_args(argv)
    for p in args.runs:
        if not p.is_file():
            ap.error(f"{p}: no such file")
    rows = []
    for path in args.runs:
        par = read_attrs(path, "parameters")
        summary = read_attrs(path, "summary")
        field = field_noise(path, args.t0, args.t1)
        for name, (mean, noise) in probe_noise(path, args.t0, args.t1, args.window).items():
            rows.append({"run": str(path), "settings": settings_label(par), "probe": name,
                         "mean": mean, "noise": noise, "field_noise": field,
                         "run_seconds": float(summary.get("wall_seconds", math.nan))})
    print(f"{'settings':62s} {'probe':>6s} {'mean':>6s} {'noise':>6s} {'field':>6s} {'s':>7s}")
    for r in rows:
        print(f"{r['settings']:62s} {r['probe']:>6s} {r['mean']:6.3f} {r['noise']:6.3f} "
              f"{r['field_noise']:6.3f} {r['run_seconds']:7.1f}")
    if args.csv:
        with open(args.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["run"])
            w.writeheader()
            w.writerows(rows)
        print(args.csv)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python
"""Wave gauges: free-surface elevation at given x over time, as CSV and a plot.

    python scripts/wave_gauge.py RUN.h5 --x 0.75 1.5 2.25 [--moving] [--csv g.csv] [--plot g.png]

The elevation at x is the top of the bulk fluid (spray excluded) among the
particles within one dx of x. With ``--moving`` the gauges ride with the
moving walls (x measured in the tank's frame). Works on any output file.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.measure import gauge_history  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--x", type=float, nargs="+", required=True, help="gauge positions, m")
    ap.add_argument("--moving", action="store_true", help="gauges move with the moving walls")
    ap.add_argument("--csv", help="CSV file (default: RUN_gauges.csv)")
    ap.add_argument("--plot", help="PNG file (default: RUN_gauges.png)")
    args = ap.parse_args()
    t, eta = gauge_history(args.file, args.x, args.moving)
    stem = str(Path(args.file).with_suffix(""))
    csv = args.csv or stem + "_gauges.csv"
    header = "t_s," + ",".join(f"eta_at_{x:g}_m" for x in args.x)
    np.savetxt(csv, np.column_stack([t, eta]), delimiter=",", header=header, comments="")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for k, x in enumerate(args.x):
        ax.plot(t, eta[:, k], label=f"x = {x:g} m")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("surface elevation y (m)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    png = args.plot or stem + "_gauges.png"
    fig.savefig(png, dpi=120)
    print(csv)
    print(png)


if __name__ == "__main__":
    main()

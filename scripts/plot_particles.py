#!/usr/bin/env python
"""Particle plots of a run at chosen times, coloured by pressure or speed (PNG).

    python scripts/plot_particles.py RUN.h5 --times 0.15 0.25 [--color pressure|speed]
                                     [--out frames.png]

Works on any parsph output file, however many ranks wrote it. Each time is
shown by the snapshot closest to it; wall particles are drawn in grey.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.io import read_attrs, read_snapshot, read_times, snapshot_names  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--times", type=float, nargs="+", help="simulated times (default: last)")
    ap.add_argument("--color", choices=["pressure", "speed"], default="pressure")
    ap.add_argument("--out", help="PNG file (default: RUN_COLOR.png)")
    ap.add_argument("--xlim", type=float, nargs=2)
    ap.add_argument("--ylim", type=float, nargs=2)
    args = ap.parse_args()

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    times = read_times(args.file)
    names = snapshot_names(args.file)
    wanted = args.times or [times[-1]]
    dx = read_attrs(args.file, "parameters")["dx"]
    fig, axes = plt.subplots(len(wanted), 1, figsize=(9, 2.6 * len(wanted)), squeeze=False)
    for ax, t in zip(axes[:, 0], wanted):
        k = int(np.argmin(np.abs(times - t)))
        snap = read_snapshot(args.file, names[k])
        fluid = snap["kind"] == 0
        pos = snap["position"]
        if args.color == "pressure":
            value, label = snap["pressure"][fluid], "pressure (Pa)"
        else:
            value, label = np.linalg.norm(snap["velocity"][fluid], axis=1), "speed (m/s)"
        size = max(0.3, 2.0e4 * dx * dx)
        ax.scatter(pos[~fluid, 0], pos[~fluid, 1], s=size, c="0.6", marker="s", lw=0)
        sc = ax.scatter(pos[fluid, 0], pos[fluid, 1], s=size, c=value, cmap="viridis", lw=0)
        fig.colorbar(sc, ax=ax, label=label)
        ax.set_aspect("equal")
        ax.set_title(f"t = {times[k]:.3f} s")
        if args.xlim:
            ax.set_xlim(*args.xlim)
        if args.ylim:
            ax.set_ylim(*args.ylim)
    fig.tight_layout()
    out = args.out or str(Path(args.file).with_suffix("")) + f"_{args.color}.png"
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()

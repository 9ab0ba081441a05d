#!/usr/bin/env python
"""Pictures of a 3D run without ParaView: per chosen time, a perspective view
of the fluid particles and a slice through the tank's centreline (PNG).

    python scripts/plot_3d.py RUN.h5 --times 0.4 1.0 [--color speed|pressure|density]
                              [--y Y] [--out RUN_3d.png]

Each time is shown by the snapshot closest to it, in one row: on the left the
fluid particles in perspective with the walls' outlines, on the right the
particles within half a spacing of the plane y = Y (default: the middle of the
walls' extent across), walls grey. Every panel uses one colour scale (as
scripts/plot_particles.py's 'auto': the hydrostatic range, widened to the
flow's 1st-99th percentiles).
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.plotting import (LABELS, colour_range, draw_perspective, draw_slice,  # noqa: E402
                             snapshots_at, wall_rectangles)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--times", type=float, nargs="+", help="simulated times (default: last)")
    ap.add_argument("--color", choices=list(LABELS), default="speed")
    ap.add_argument("--y", type=float, help="the slice's plane, m (default: the walls' middle)")
    ap.add_argument("--out", help="PNG file (default: RUN_3d.png)")
    args = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    snaps = snapshots_at(args.file, args.times) if args.times else snapshots_at(args.file, [1e30])
    if snaps[0]["position"].shape[1] != 3:
        ap.error(f"{args.file}: a 2D run; use scripts/plot_particles.py")
    corners = np.concatenate(wall_rectangles(args.file))
    y = args.y if args.y is not None else 0.5 * (corners[:, 1].min() + corners[:, 1].max())
    vmin, vmax = colour_range(args.file, snaps, args.color, "auto")
    fig = plt.figure(figsize=(12, 4.2 * len(snaps)))
    for row, snap in enumerate(snaps):
        ax = fig.add_subplot(len(snaps), 2, 2 * row + 1, projection="3d")
        sc = draw_perspective(ax, args.file, snap, args.color, vmin, vmax)
        ax.set_title(f"t = {snap['time']:.3f} s", fontsize=9)
        ax2 = fig.add_subplot(len(snaps), 2, 2 * row + 2)
        draw_slice(ax2, args.file, snap, args.color, vmin, vmax, y)
        ax2.set_title(f"slice y = {y:.3g} m, t = {snap['time']:.3f} s", fontsize=9)
        fig.colorbar(sc, ax=ax2, label=LABELS[args.color], shrink=0.8)
    fig.tight_layout()
    out = args.out or str(Path(args.file).with_suffix("")) + "_3d.png"
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python
"""Particle frames of a run at chosen times, on one colour scale (PNG).

    python scripts/plot_particles.py RUN.h5 --times 0.15 0.25 [--color pressure|speed|density]
                                     [--scale auto|hydrostatic|robust] [--vmin V --vmax V]
                                     [--xlim X0 X1 --ylim Y0 Y1] [--out frames.png]

Each time is shown by the snapshot closest to it. Every frame uses the same
colour scale: by default ('hydrostatic') the scene's hydrostatic range
(pressure 0 to rho0 g depth; speed 0 to sqrt(2 g depth)), values beyond it
drawn in the end colours; 'robust' uses the 1st-99th percentiles over the
frames, 'auto' the wider of the two; --vmin/--vmax fix it.
Wall particles are grey and the wall lines black, where they are at each
frame's time; --xlim/--ylim zoom. Works on any parsph output file.
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.plotting import (LABELS, colour_range, draw_frame, frame_extent,  # noqa: E402
                             snapshots_at)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--times", type=float, nargs="+", help="simulated times (default: last)")
    ap.add_argument("--color", choices=list(LABELS), default="pressure")
    ap.add_argument("--scale", choices=["auto", "hydrostatic", "robust"], default="hydrostatic")
    ap.add_argument("--vmin", type=float)
    ap.add_argument("--vmax", type=float)
    ap.add_argument("--out", help="PNG file (default: RUN_COLOR.png)")
    ap.add_argument("--xlim", type=float, nargs=2)
    ap.add_argument("--ylim", type=float, nargs=2)
    args = ap.parse_args(argv)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    snaps = snapshots_at(args.file, args.times) if args.times else snapshots_at(args.file)[-1:]
    vmin, vmax = colour_range(args.file, snaps, args.color, args.scale)
    vmin = args.vmin if args.vmin is not None else vmin
    vmax = args.vmax if args.vmax is not None else vmax
    x0, x1, y0, y1 = frame_extent(args.file, snaps)
    if args.xlim:
        x0, x1 = args.xlim
    if args.ylim:
        y0, y1 = args.ylim
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    fig, axes = plt.subplots(len(snaps), 1, squeeze=False, layout="constrained",
                             figsize=(10, min(max(1.5, 8.5 * aspect + 0.5), 8) * len(snaps)))
    for ax, snap in zip(axes[:, 0], snaps):
        sc = draw_frame(ax, args.file, snap, args.color, vmin, vmax, (x0, x1, y0, y1))
        ax.set_title(f"t = {float(snap['time']):.3f} s", fontsize=9)
    fig.colorbar(sc, ax=axes[:, 0].tolist(), label=LABELS[args.color], shrink=0.9,
                 extend="both")
    out = args.out or str(Path(args.file).with_suffix("")) + f"_{args.color}.png"
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

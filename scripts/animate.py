#!/usr/bin/env python
"""Animation of a run: every snapshot as a frame, fixed axes, walls drawn, time stamped.

    python scripts/animate.py RUN.h5 --out run.gif|run.mp4 [--color pressure|speed|density]
                              [--scale hydrostatic|robust|auto] [--every K] [--fps 20]
                              [--xlim X0 X1 --ylim Y0 Y1]

GIF is written with Pillow (which matplotlib brings); MP4 needs ffmpeg on the
PATH (Debian: apt-get install ffmpeg). All frames share one colour scale (see
scripts/plot_particles.py) and one set of axes, which hold the walls and the
water of every frame unless --xlim/--ylim zoom.
"""

import argparse
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.plotting import (LABELS, colour_range, draw_frame, frame_extent,  # noqa: E402
                             snapshots_at, update_frame)


def animate(path, out, color="pressure", scale="hydrostatic", every=1, fps=20, xlim=None,
            ylim=None, dpi=100):
    """Write the animation; returns the number of frames."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation

    out = Path(out)
    if out.suffix.lower() not in (".gif", ".mp4"):
        raise SystemExit(f"animate: --out {out}: give a .gif or .mp4 file")
    if out.suffix.lower() == ".mp4" and shutil.which("ffmpeg") is None:
        raise SystemExit("animate: MP4 needs ffmpeg on the PATH (apt-get install ffmpeg); "
                         "or write a .gif")
    snaps = snapshots_at(path, every=max(1, every))
    vmin, vmax = colour_range(path, snaps, color, scale)
    x0, x1, y0, y1 = frame_extent(path, snaps)
    if xlim:
        x0, x1 = xlim
    if ylim:
        y0, y1 = ylim
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    fig, ax = plt.subplots(figsize=(8, min(max(2.0, 6.5 * aspect + 0.9), 8)),
                           layout="constrained")
    sc = draw_frame(ax, path, snaps[0], color, vmin, vmax, (x0, x1, y0, y1))
    fig.colorbar(sc, ax=ax, label=LABELS[color], extend="both", shrink=0.9)
    title = ax.set_title(f"{Path(path).stem}   t = {float(snaps[0]['time']):.3f} s", fontsize=9)
    # lay the figure out once: every frame has the same axes
    fig.canvas.draw()
    fig.set_layout_engine("none")

    def show(k):
        update_frame(ax, path, snaps[k], color)
        title.set_text(f"{Path(path).stem}   t = {float(snaps[k]['time']):.3f} s")

    writer = (animation.PillowWriter(fps=fps) if out.suffix.lower() == ".gif"
              else animation.FFMpegWriter(fps=fps))
    # one draw per frame (FuncAnimation draws each frame twice more)
    with writer.saving(fig, str(out), dpi):
        for k in range(len(snaps)):
            show(k)
            writer.grab_frame()
    plt.close(fig)
    return len(snaps)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--out", required=True, help="run.gif or run.mp4")
    ap.add_argument("--color", choices=list(LABELS), default="pressure")
    ap.add_argument("--scale", choices=["auto", "hydrostatic", "robust"], default="hydrostatic")
    ap.add_argument("--every", type=int, default=1, help="use every K-th snapshot")
    ap.add_argument("--fps", type=int, default=20)
    ap.add_argument("--xlim", type=float, nargs=2)
    ap.add_argument("--ylim", type=float, nargs=2)
    args = ap.parse_args(argv)
    n = animate(args.file, args.out, args.color, args.scale, args.every, args.fps, args.xlim,
                args.ylim)
    print(f"{args.out}: {n} frames")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python
"""The figures of a sloshing run: particle frames coloured by pressure, the water
height at both walls against time, and an animation.

    python scripts/sloshing_figures.py RUN.h5 [--frames 4] [--out-dir DIR] [--gif|--mp4]

Writes DIR/RUN_frames.png (frames at evenly spaced times, one colour scale:
0 to rho0 g depth), DIR/RUN_walls.png and .csv (the free-surface height next
to the tank's left and right walls, one dx inside, in the tank's frame: the
gauges ride with the walls), and DIR/RUN.gif (or .mp4), and prints their
paths. ``make run`` calls it after the sloshing run.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from animate import animate  # noqa: E402

from parsph.analysis import wall_lines  # noqa: E402
from parsph.io import read_attrs, read_times  # noqa: E402
from parsph.measure import gauge_history  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--out-dir", help="where the figures go (default: beside RUN.h5)")
    ap.add_argument("--mp4", action="store_true", help="an MP4 (needs ffmpeg) instead of a GIF")
    args = ap.parse_args(argv)
    path = Path(args.file)
    out_dir = Path(args.out_dir or path.parent)
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = out_dir / path.stem

    import plot_particles
    times = read_times(path)
    wanted = np.linspace(times[-1] / args.frames, times[-1], args.frames)
    frames = f"{stem}_frames.png"
    plot_particles.main([str(path), "--times", *map(str, wanted), "--out", frames])

    dx = read_attrs(path, "parameters")["dx"]
    starts, ends, _, _ = wall_lines(path)
    vertical = [k for k in range(len(starts)) if abs(starts[k][0] - ends[k][0]) < 1e-9]
    xs = sorted(starts[k][0] for k in vertical) if vertical else [starts[:, 0].min(),
                                                                   ends[:, 0].max()]
    gauges = [xs[0] + dx, xs[-1] - dx]
    t, eta = gauge_history(path, gauges, moving=True)
    csv = f"{stem}_walls.csv"
    np.savetxt(csv, np.column_stack([t, eta]), delimiter=",",
               header="t_s,height_left_m,height_right_m", comments="")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 3.4), layout="constrained")
    ax.plot(t, eta[:, 0], label=f"left wall (x = {gauges[0]:g} m in the tank)")
    ax.plot(t, eta[:, 1], label=f"right wall (x = {gauges[1]:g} m in the tank)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("water height at the wall (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    walls_png = f"{stem}_walls.png"
    fig.savefig(walls_png, dpi=120)
    plt.close(fig)
    print(walls_png)
    print(csv)

    movie = f"{stem}.{'mp4' if args.mp4 else 'gif'}"
    n = animate(path, movie)
    print(f"{movie} ({n} frames)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

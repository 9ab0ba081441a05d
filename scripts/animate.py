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

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.analysis import wall_lines, walls_at  # noqa: E402
from parsph.io import read_attrs  # noqa: E402
from parsph.plotting import (LABELS, colour_range, frame_extent, particle_raster,  # noqa: E402
                             paste_raster, snapshots_at, square_pixels)


def animate(path, out, color="pressure", scale="hydrostatic", every=1, fps=20, xlim=None,
            ylim=None, dpi=100):
    """Write the animation; returns the number of frames.

    The figure is laid out and its static parts (axes, ticks, colour bar) drawn
    once; each frame restores that background and draws only what moves: the
    particles painted straight into the axes' pixels (see
    :func:`parsph.plotting.particle_raster`), then the wall lines, the spines
    over them and the title with the time.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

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
    extent = (x0, x1, y0, y1)
    dx = read_attrs(path, "parameters")["dx"]
    cmap, norm = matplotlib.colormaps["viridis"], Normalize(vmin, vmax)
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    fig, ax = plt.subplots(figsize=(8, min(max(2.0, 6.5 * aspect + 0.9), 8)), dpi=dpi,
                           layout="constrained")
    starts, ends, _, _ = wall_lines(path)
    lines = [ax.plot([a[0], b[0]], [a[1], b[1]], color="k", lw=0.8)[0]
             for a, b in zip(starts, ends)]
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    fig.colorbar(ScalarMappable(norm, cmap), ax=ax, label=LABELS[color], extend="both",
                 shrink=0.9)
    stem = Path(path).stem
    title = ax.set_title(f"{stem}   t = {float(snaps[0]['time']):.3f} s", fontsize=9)
    # lay the figure out once: every frame has the same axes
    fig.canvas.draw()
    fig.set_layout_engine("none")
    # the particles go into the axes' pixel box, one image pixel per figure pixel
    box = ax.get_window_extent()
    left, bottom = int(round(box.x0)), int(round(box.y0))
    shape = (max(1, int(round(box.y1)) - bottom), max(1, int(round(box.x1)) - left))
    side = square_pixels(dx, extent, shape[1])
    # the background: everything but what moves (the title emptied, not
    # hidden: a hidden title is moved off the figure by the axes' draw)
    title.set_text("")
    for line in lines:
        line.set_visible(False)
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)
    for line in lines:
        line.set_visible(True)

    def frame(snap):
        """The figure's pixels (rows, columns, RGBA) at one snapshot: a view of
        the canvas, valid until the next frame is drawn."""
        fig.canvas.restore_region(background)
        pixels = np.asarray(fig.canvas.buffer_rgba())
        paste_raster(pixels, particle_raster(snap, color, cmap, norm, extent, shape, side),
                     left, bottom)
        for line, a, b in zip(lines, *walls_at(starts, ends, snap)):
            line.set_data([a[0], b[0]], [a[1], b[1]])
        title.set_text(f"{stem}   t = {float(snap['time']):.3f} s")
        for artist in [*lines, *ax.spines.values(), title]:
            ax.draw_artist(artist)
        return pixels

    try:
        if out.suffix.lower() == ".gif":
            write_gif(out, (frame(s) for s in snaps), fps)
        else:
            write_mp4(out, (frame(s) for s in snaps), fps)
    finally:
        plt.close(fig)
    return len(snaps)


def packed_rgb(rgba: np.ndarray) -> np.ndarray:
    """Each pixel of an RGBA uint8 image (rows, columns, 4) as one integer
    R + 256 G + 65536 B, flattened."""
    # read as little-endian words: R is the low byte on any machine
    return np.ascontiguousarray(rgba).view("<u4").ravel() & np.uint32(0xFFFFFF)


class GifColours:
    """Frames to palette indices on one palette: the 256 colours most frequent
    in the first frame, exactly (the background white, black lines and text,
    the colour bar's colours); any other colour goes to the nearest palette
    colour (RGB distance), looked up once and remembered. No dithering, so a
    pixel that does not change keeps its index from frame to frame."""

    def __init__(self, first_rgba: np.ndarray):
        packed = packed_rgb(first_rgba)
        colours, counts = np.unique(packed, return_counts=True)
        self.colours = colours[np.argsort(-counts, kind="stable")[:256]]
        self.rgb = np.column_stack([self.colours & 255, self.colours >> 8 & 255,
                                    self.colours >> 16]).astype(np.int64)
        # palette index of every 24-bit colour, -1 until first seen
        self.index = np.full(1 << 24, -1, dtype=np.int16)
        self.index[self.colours] = np.arange(len(self.colours))

    def palette(self) -> bytes:
        """The palette as 768 bytes, unused entries repeating the first colour."""
        table = np.empty((256, 3), dtype=np.uint8)
        table[:] = self.rgb[0]
        table[:len(self.rgb)] = self.rgb
        return table.tobytes()

    def indices(self, rgba: np.ndarray) -> np.ndarray:
        """Palette indices (uint8, rows x columns) of an RGBA frame."""
        packed = packed_rgb(rgba)
        out = self.index[packed]
        new = out < 0
        if new.any():
            fresh = np.unique(packed[new])
            rgb = np.column_stack([fresh & 255, fresh >> 8 & 255, fresh >> 16]).astype(np.int64)
            d2 = ((rgb[:, None, :] - self.rgb[None, :, :]) ** 2).sum(axis=2)
            self.index[fresh] = np.argmin(d2, axis=1)
            out = self.index[packed]
        return out.astype(np.uint8).reshape(rgba.shape[:2])


def write_gif(out, frames, fps):
    """A looping GIF of RGBA frames (all the same size), every frame on one
    palette made from the first (see :class:`GifColours`): static parts keep
    the same indices from frame to frame (and compress to nothing), and no
    frame pays for choosing a palette of its own."""
    from PIL import Image
    images, colours = [], None
    for rgba in frames:
        if colours is None:
            colours = GifColours(rgba)
            palette = colours.palette()
        image = Image.fromarray(colours.indices(rgba))
        image.putpalette(palette)
        images.append(image)
    images[0].save(out, save_all=True, append_images=images[1:], duration=1000 / fps, loop=0)


def write_mp4(out, frames, fps):
    """An H.264 MP4 of RGBA frames (all the same size), piped to ffmpeg as raw
    video; odd sizes are padded to even ones with white (yuv420p needs them)."""
    import subprocess
    import tempfile
    frames = iter(frames)
    first = next(frames)
    rows, cols = first.shape[:2]
    cmd = ["ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba",
           "-s", f"{cols}x{rows}", "-r", str(fps), "-i", "-", "-pix_fmt", "yuv420p",
           "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white", str(out)]
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=err)
        try:
            proc.stdin.write(first.tobytes())
            for rgba in frames:
                proc.stdin.write(rgba.tobytes())
            proc.stdin.close()
        except BrokenPipeError:
            pass
        except BaseException:
            proc.kill()
            proc.wait()
            raise
        if proc.wait() != 0:
            err.seek(0)
            raise SystemExit(f"animate: ffmpeg failed writing {out}:\n"
                             + err.read().decode(errors="replace").strip())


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

"""Pictures of a run: particle frames on one colour scale, with the walls where
they are at each frame's time (used by scripts/plot_particles.py,
scripts/animate.py and scripts/sloshing_figures.py). matplotlib is imported
by the caller; nothing here runs during a simulation.

Still frames draw the particles as scatter markers (:func:`draw_frame`);
animations paint them into an RGBA raster the size of the axes' pixel box
(:func:`particle_raster`) and copy that into the figure's pixels
(:func:`paste_raster`), a few array operations per frame.
"""

from __future__ import annotations

import numpy as np

from .analysis import wall_lines
from .io import read_attrs, read_snapshot, read_times, snapshot_names
from .particles import Kind

LABELS = {"pressure": "pressure (kPa)", "speed": "speed (m/s)", "density": "density (kg/m^3)"}
SCALE = {"pressure": 1e-3, "speed": 1.0, "density": 1.0}
#: grey level of the wall particles in every picture
WALL_GREY = 0.7


def field_values(snap: dict, color: str) -> np.ndarray:
    """The coloured quantity of the fluid particles of a snapshot, in plot units."""
    fluid = snap["kind"] == Kind.FLUID
    if color == "speed":
        return np.linalg.norm(snap["velocity"][fluid], axis=1)
    return snap[color][fluid] * SCALE[color]


def colour_range(path, snaps: list, color: str, mode: str = "auto"):
    """(vmin, vmax) shared by every frame, in plot units. ``mode``:
    'hydrostatic' (pressure 0 to rho0 g depth, speed 0 to sqrt(2 g depth),
    density rho0 (1 +- the Tait density of rho0 g depth)), 'robust' (the 1st
    and 99th percentiles over all frames), or 'auto' (hydrostatic, widened to
    the robust range when the flow goes beyond it)."""
    par = read_attrs(path, "parameters")
    g, depth, rho0 = par["gravity"], par["depth"], par["rho0"]
    values = np.concatenate([field_values(s, color) for s in snaps]) if snaps else np.zeros(1)
    values = values[np.isfinite(values)]
    robust = (float(np.percentile(values, 1)), float(np.percentile(values, 99))) \
        if len(values) else (0.0, 1.0)
    if color == "pressure":
        hydro = (0.0, rho0 * g * depth * SCALE["pressure"])
    elif color == "speed":
        hydro = (0.0, float(np.sqrt(2.0 * g * depth)))
    else:
        spread = rho0 * g * depth / (par["c0"] ** 2)
        hydro = (rho0 - spread, rho0 + spread)
    if mode == "hydrostatic":
        return hydro
    if mode == "robust":
        return robust
    return min(hydro[0], robust[0]), max(hydro[1], robust[1])


def frame_extent(path, snaps: list, pad_cells: float = 2.0):
    """Axis limits (x0, x1, y0, y1) that hold the walls and the fluid of all frames."""
    dx = read_attrs(path, "parameters")["dx"]
    pts = [s["position"] for s in snaps]
    allp = np.concatenate(pts) if pts else np.zeros((1, 2))
    x0, y0 = allp.min(axis=0) - pad_cells * dx
    x1, y1 = allp.max(axis=0) + pad_cells * dx
    return float(x0), float(x1), float(y0), float(y1)


def snapshots_at(path, times=None, every: int = 1) -> list:
    """The snapshots closest to ``times`` (default: every ``every``-th one)."""
    names = snapshot_names(path, complete_only=True)
    if times is None:
        return [read_snapshot(path, n) for n in names[::every]]
    stamps = read_times(path)
    return [read_snapshot(path, names[int(np.argmin(np.abs(stamps - t)))]) for t in times]


def draw_frame(ax, path, snap: dict, color: str, vmin: float, vmax: float, extent=None,
               cmap: str = "viridis"):
    """One frame: wall particles grey, wall lines black where they are at the
    frame's time, fluid coloured on the shared scale; returns the fluid's
    scatter (for a colour bar)."""
    dx = read_attrs(path, "parameters")["dx"]
    fluid = snap["kind"] == Kind.FLUID
    pos = snap["position"]
    if extent is None:
        extent = frame_extent(path, [snap])
    x0, x1, y0, y1 = extent
    # a marker about one particle spacing wide at this figure's scale
    width_pts = ax.get_window_extent().width * 72.0 / ax.figure.dpi
    size = max(0.05, (width_pts * dx / max(x1 - x0, 1e-12)) ** 2)
    ax.scatter(pos[~fluid, 0], pos[~fluid, 1], s=size, c=str(WALL_GREY), marker="s", lw=0)
    starts, ends, _, _ = wall_lines(path, snap)
    for a, b in zip(starts, ends):
        ax.plot([a[0], b[0]], [a[1], b[1]], color="k", lw=0.8)
    # squares: a marker this small looks the same either way, and draws faster
    sc = ax.scatter(pos[fluid, 0], pos[fluid, 1], s=size, c=field_values(snap, color),
                    cmap=cmap, vmin=vmin, vmax=vmax, lw=0, marker="s")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    return sc


def square_pixels(dx: float, extent, width_px: int) -> int:
    """Side in pixels of a particle's square on a raster ``width_px`` pixels
    across ``extent``: the particle spacing ``dx`` in pixels rounded up (at
    least 1), so that squares on a lattice of spacing dx leave no gaps, as
    markers one spacing wide do (rounding 1.4 pixels down to 1 would leave
    half the water white)."""
    x0, x1 = extent[0], extent[1]
    spacing = width_px * dx / max(x1 - x0, 1e-12)
    # a spacing a hair above a whole number (rounding in the limits) is that number
    return max(1, int(np.ceil(spacing - 1e-6)))


def paint_squares(pos: np.ndarray, rgba: np.ndarray, extent, shape, side: int) -> np.ndarray:
    """An RGBA uint8 image of ``shape`` (rows, columns) covering ``extent``
    (x0, x1, y0, y1), row 0 at y0 (see :func:`paste_raster`), with a
    square of ``side`` pixels centred on each point of ``pos`` in that point's
    colour ``rgba`` (uint8, one row per point); transparent where nothing is.

    Where squares overlap the later point wins (as markers drawn in order), so
    pass the points to be on top last. Parts outside the image are cut off;
    points with a non-finite position are left out.
    """
    rows, cols = shape
    x0, x1, y0, y1 = extent
    pos = np.asarray(pos, dtype=np.float64).reshape(-1, 2)
    keep = np.flatnonzero(np.isfinite(pos).all(axis=1))
    # pixel coordinates; the square's first pixel is the one whose centre is
    # the first inside [p - side/2, p + side/2]
    px = (pos[keep, 0] - x0) * (cols / max(x1 - x0, 1e-300))
    py = (pos[keep, 1] - y0) * (rows / max(y1 - y0, 1e-300))
    i0 = np.floor(px - 0.5 * side + 0.5).astype(np.int64)
    j0 = np.floor(py - 0.5 * side + 0.5).astype(np.int64)
    # each pixel belongs to the highest-index point whose square covers it: mark
    # every point at its square's first pixel (on a grid padded by side - 1 so
    # squares that start left of or below the image count), then take the
    # largest mark in the side x side window behind each pixel, a row pass and
    # a column pass
    pad = side - 1
    prow, pcol = rows + pad, cols + pad
    i0 += pad
    j0 += pad
    ok = (i0 >= 0) & (i0 < pcol) & (j0 >= 0) & (j0 < prow)
    # marks are index + 1, 0 where no point is
    first = np.zeros(prow * pcol, dtype=np.int64)
    np.maximum.at(first, j0[ok] * pcol + i0[ok], keep[ok] + 1)
    first = first.reshape(prow, pcol)
    across = first[:, pad:].copy()
    for a in range(1, side):
        np.maximum(across, first[:, pad - a:pcol - a], out=across)
    owner = across[pad:].copy()
    for b in range(1, side):
        np.maximum(owner, across[pad - b:prow - b], out=owner)
    palette = np.zeros((len(pos) + 1, 4), dtype=np.uint8)
    palette[1:] = rgba
    return np.take(palette, owner, axis=0)


def particle_colours(snap: dict, color: str, cmap, norm):
    """Positions and RGBA uint8 colours of a snapshot's particles for
    :func:`paint_squares`: the walls first in grey, then the fluid coloured by
    ``color`` through ``norm`` and ``cmap`` (the fluid drawn over the walls)."""
    fluid = snap["kind"] == Kind.FLUID
    pos = snap["position"]
    grey = int(round(WALL_GREY * 255))
    walls = np.empty((int((~fluid).sum()), 4), dtype=np.uint8)
    walls[:] = (grey, grey, grey, 255)
    water = cmap(norm(field_values(snap, color)), bytes=True)
    return (np.concatenate([pos[~fluid], pos[fluid]]),
            np.concatenate([walls, np.asarray(water, dtype=np.uint8).reshape(-1, 4)]))


def particle_raster(snap: dict, color: str, cmap, norm, extent, shape, side: int) -> np.ndarray:
    """One frame's particles as an RGBA image (see :func:`paint_squares` and
    :func:`particle_colours`)."""
    pos, rgba = particle_colours(snap, color, cmap, norm)
    return paint_squares(pos, rgba, extent, shape, side)


def paste_raster(pixels: np.ndarray, raster: np.ndarray, left: int, bottom: int) -> None:
    """Copy the painted (non-transparent) pixels of ``raster`` (row 0 at the
    bottom, as :func:`paint_squares` makes it) into ``pixels``, a figure's RGBA
    buffer (row 0 at the top), the raster's bottom-left pixel at column
    ``left`` and ``bottom`` rows above the buffer's bottom edge: a figure
    pixel per raster pixel, no resampling. What falls outside is cut off."""
    rows, cols = raster.shape[:2]
    height, width = pixels.shape[:2]
    # the raster's rows top down, and the buffer rows they land on
    top = height - bottom - rows
    r0, c0 = max(0, -top), max(0, -left)
    r1, c1 = min(rows, height - top), min(cols, width - left)
    if r0 >= r1 or c0 >= c1:
        return
    # whole pixels as 32-bit words: a transparent one is 0 in all four bytes
    # (as paint_squares leaves it), a painted one has alpha > 0
    src = np.ascontiguousarray(raster).view(np.uint32)[::-1, :, 0][r0:r1, c0:c1]
    dst = pixels.view(np.uint32)[top + r0:top + r1, left + c0:left + c1, 0]
    np.copyto(dst, src, where=src != 0)


# ---------------------------------------------------------------- 3D runs
def wall_rectangles(path, snap: dict = None) -> list:
    """The 3D walls of a run's file as closed outlines (5, 3): corner, along the
    first edge, both, the second edge, back to the corner; moved where the
    snapshot has them."""
    from .io import read_attrs
    walls = read_attrs(path, "walls")
    starts = np.asarray(walls["start"], dtype=float).reshape(-1, 3)
    edges = np.asarray(walls["edges"], dtype=float).reshape(-1, 2, 3)
    if snap is not None and "wall_edges" in snap:   # turned walls: as written
        starts = np.asarray(snap["wall_start"], dtype=float).reshape(-1, 3)
        edges = np.asarray(snap["wall_edges"], dtype=float).reshape(-1, 2, 3)
    elif snap is not None and "wall_shift" in snap:
        starts = starts + np.asarray(snap["wall_shift"]).reshape(-1, 3)
    return [np.array([a, a + e[0], a + e[0] + e[1], a + e[1], a]) for a, e in zip(starts, edges)]


def draw_perspective(ax, path, snap: dict, color: str, vmin: float, vmax: float,
                     cmap: str = "viridis", max_points: int = 60000):
    """A perspective view of a 3D snapshot (``ax`` a matplotlib 3D axes): the
    fluid coloured on the shared scale (every k-th particle beyond
    ``max_points``), the walls as outlines; returns the fluid's scatter."""
    fluid = snap["kind"] == Kind.FLUID
    pos = snap["position"][fluid]
    values = field_values(snap, color)
    step = max(1, len(pos) // max_points)
    sc = ax.scatter(pos[::step, 0], pos[::step, 1], pos[::step, 2], c=values[::step], s=1.0,
                    cmap=cmap, vmin=vmin, vmax=vmax, lw=0, depthshade=False)
    outlines = wall_rectangles(path, snap)
    for r in outlines:
        ax.plot(r[:, 0], r[:, 1], r[:, 2], color="k", lw=0.6)
    corners = np.concatenate(outlines + [pos])
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(hi - lo)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=28, azim=-60)
    ax.locator_params(nbins=4)
    return sc


def draw_slice(ax, path, snap: dict, color: str, vmin: float, vmax: float, y: float,
               cmap: str = "viridis"):
    """The fluid particles of a 3D snapshot in the slab [y - dx/2, y + dx/2) (one
    layer of a lattice, whichever way its rows fall), in x and z, coloured on
    the shared scale, and the wall particles within a wall spacing of the plane,
    grey (the walls' own rows need not fall in the fluid's slab); returns the
    fluid's scatter."""
    par = read_attrs(path, "parameters")
    dx = par["dx"]
    pos = snap["position"]
    near = (pos[:, 1] >= y - 0.5 * dx) & (pos[:, 1] < y + 0.5 * dx)
    fluid = (snap["kind"] == Kind.FLUID) & near
    walls = (snap["kind"] != Kind.FLUID) & (np.abs(pos[:, 1] - y) <= par["wall_spacing"])
    values = field_values(snap, color)[near[snap["kind"] == Kind.FLUID]]
    shown = pos[near]
    x0, x1 = shown[:, 0].min() - 2 * dx, shown[:, 0].max() + 2 * dx
    z0, z1 = shown[:, 2].min() - 2 * dx, shown[:, 2].max() + 2 * dx
    width_pts = ax.get_window_extent().width * 72.0 / ax.figure.dpi
    size = max(0.05, (width_pts * dx / max(x1 - x0, 1e-12)) ** 2)
    ax.scatter(pos[walls, 0], pos[walls, 2], s=size, c=str(WALL_GREY), marker="s", lw=0)
    sc = ax.scatter(pos[fluid, 0], pos[fluid, 2], s=size, c=values, cmap=cmap, vmin=vmin,
                    vmax=vmax, lw=0, marker="s")
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    return sc

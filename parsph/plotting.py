"""Pictures of a run: particle frames on one colour scale, with the walls where
they are at each frame's time (used by scripts/plot_particles.py,
scripts/animate.py and scripts/sloshing_figures.py). matplotlib is imported
by the caller; nothing here runs during a simulation.
"""

from __future__ import annotations

import numpy as np

from .analysis import wall_lines
from .io import read_attrs, read_snapshot, read_times, snapshot_names
from .particles import Kind

LABELS = {"pressure": "pressure (kPa)", "speed": "speed (m/s)", "density": "density (kg/m^3)"}
SCALE = {"pressure": 1e-3, "speed": 1.0, "density": 1.0}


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
    ax.scatter(pos[~fluid, 0], pos[~fluid, 1], s=size, c="0.7", marker="s", lw=0)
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


def update_frame(ax, path, snap: dict, color: str) -> None:
    """Move what :func:`draw_frame` drew on ``ax`` to ``snap`` (the same particles
    and walls, axes and scale kept): far cheaper than drawing it again, for
    animations."""
    fluid = snap["kind"] == Kind.FLUID
    pos = snap["position"]
    walls_sc, fluid_sc = ax.collections[:2]
    walls_sc.set_offsets(pos[~fluid])
    fluid_sc.set_offsets(pos[fluid])
    fluid_sc.set_array(field_values(snap, color))
    starts, ends, _, _ = wall_lines(path, snap)
    for line, a, b in zip(ax.lines, starts, ends):
        line.set_data([a[0], b[0]], [a[1], b[1]])

"""Measurements on snapshots: surge front, free-surface elevation, reference data.

Used by the validation scripts and the physics tests; all work on the arrays
that :func:`parsph.io.read_snapshot` returns, so on any output file, written
by any number of ranks.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .integrate import CellList
from .kernels.clusters import cluster_labels
from .particles import FLUID

#: Reference data shipped with the package: Martin & Moyce (1952), Phil. Trans.
#: R. Soc. A 244, 312-324, square-column surge front (the file's header names
#: where the digitised values come from).
REFERENCE_DIR = Path(__file__).resolve().parent / "data"


def bulk_mask(pos: np.ndarray, radius: float) -> np.ndarray:
    """True for particles in the largest group linked by chains of neighbours
    closer than ``radius`` (the bulk); detached spray is False."""
    n = len(pos)
    if n == 0:
        return np.zeros(0, dtype=bool)
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    grid = CellList(pos, n, np.arange(n, dtype=np.int64), radius, (0.0, 0.0))
    labels = cluster_labels(pos, n, *grid.args(), radius)
    values, counts = np.unique(labels, return_counts=True)
    return labels == values[np.argmax(counts)]


def surge_front(snapshot: dict, radius: float) -> float:
    """Largest x of the fluid attached to the bulk (see :func:`bulk_mask`)."""
    fluid = snapshot["kind"] == FLUID
    pos = snapshot["position"][fluid]
    if len(pos) == 0:
        return float("nan")
    return float(pos[bulk_mask(pos, radius), 0].max())


def read_reference(name: str = "martin_moyce_1952_n1_front.csv", directory=None) -> dict:
    """Columns of a reference CSV (comment lines start with '#') as float arrays."""
    path = Path(directory or REFERENCE_DIR) / name
    with open(path) as fh:
        rows = [line for line in fh if not line.startswith("#") and line.strip()]
    reader = csv.DictReader(rows)
    data = {k: [] for k in reader.fieldnames}
    for row in reader:
        for k, v in row.items():
            data[k].append(float(v))
    return {k: np.array(v) for k, v in data.items()}


def front_errors(t: np.ndarray, x_front: np.ndarray, width: float, gravity: float,
                 ref_T: np.ndarray, ref_Z: np.ndarray, shifts=np.linspace(-1.0, 1.0, 2001)):
    """RMS error in Z = x / a of a simulated front against reference points.

    The simulation is interpolated at the reference times T = t sqrt(g / a);
    before t = 0 the front is at the column's foot, Z = 1. Returns
    ``(raw_rms, best_shift, shifted_rms)``, the shift s in units of T being the
    one that minimises the RMS of Z_sim(T - s) - Z_ref(T), i.e. s > 0 delays
    the simulation (the experiment's gate took time to lift).
    """
    T = np.asarray(t) * np.sqrt(gravity / width)
    Z = np.asarray(x_front) / width

    def rms(shift):
        zs = np.interp(ref_T - shift, T, Z, left=1.0)
        return float(np.sqrt(np.mean((zs - ref_Z) ** 2)))

    raw = rms(0.0)
    errors = np.array([rms(s) for s in shifts])
    k = int(np.argmin(errors))
    return raw, float(shifts[k]), float(errors[k])


def hydrostatic_errors(snapshot: dict, rho0: float, gravity: float, surface: float,
                       dx: float) -> dict:
    """Pressure of still water against rho0 g (surface - y).

    Returns the relative L2 error over all fluid particles, and the mean
    pressure of the lowest row of particles against the hydrostatic pressure at
    that row's mean height (the bottom pressure), with that relative error.
    """
    fluid = snapshot["kind"] == FLUID
    y = snapshot["position"][fluid, 1]
    p = snapshot["pressure"][fluid]
    exact = rho0 * gravity * (surface - y)
    l2 = float(np.sqrt(np.mean((p - exact) ** 2)) / np.sqrt(np.mean(exact ** 2)))
    bottom = y < y.min() + 0.5 * dx
    p_bottom = float(p[bottom].mean())
    p_exact = float(rho0 * gravity * (surface - y[bottom].mean()))
    return {"l2": l2, "bottom_pressure": p_bottom, "bottom_exact": p_exact,
            "bottom_error": p_bottom / p_exact - 1.0}


def displacement(first: dict, later: dict) -> np.ndarray:
    """Distance each fluid particle has moved (both snapshots sorted by id)."""
    fluid = first["kind"] == FLUID
    ids = first["id"][fluid]
    idx = np.searchsorted(later["id"], ids)
    return np.linalg.norm(later["position"][idx] - first["position"][fluid], axis=1)


def surface_elevation(snapshot: dict, x: float, half_width: float, radius: float) -> float:
    """Free-surface height at ``x``: the top of the bulk fluid (see
    :func:`bulk_mask`) among particles within ``half_width`` of x, NaN if none."""
    fluid = snapshot["kind"] == FLUID
    pos = snapshot["position"][fluid]
    pos = pos[bulk_mask(pos, radius)]
    near = np.abs(pos[:, 0] - x) < half_width
    return float(pos[near, 1].max()) if near.any() else float("nan")


def wall_displacement(snapshot: dict, first: dict) -> np.ndarray:
    """Mean displacement of the moving wall particles since ``first`` (both sorted
    by id), zero when nothing moves: the frame of a moving tank."""
    moving = first["kind"] == 2
    if not moving.any():
        return np.zeros(2)
    return (snapshot["position"][moving] - first["position"][moving]).mean(axis=0)


def penetrations(path, name) -> int:
    """Fluid particles of a snapshot that are behind a wall line (on the dry
    side, within the wall's length), the walls where their motions have them."""
    import yaml

    from .config import parse_case
    from .io import read_attrs, read_snapshot
    from .motion import make_motion
    from .scene import behind_walls
    import dataclasses

    case = parse_case(yaml.safe_load(read_attrs(path)["case"]))
    snap = read_snapshot(path, name)
    t = float(snap["time"])
    walls = []
    for w in case.walls:
        shift = make_motion(case.motions[w.motion]).displacement(t) if w.motion else np.zeros(2)
        walls.append(dataclasses.replace(w, start=tuple(np.add(w.start, shift)),
                                         end=tuple(np.add(w.end, shift))))
    moved = dataclasses.replace(case, walls=walls)
    fluid = snap["position"][snap["kind"] == FLUID]
    return int(behind_walls(fluid, moved, 0.0).sum())


def surface_profile(snapshot: dict, x0: float, x1: float, dx: float, radius: float):
    """Free-surface height of the bulk fluid in bins of width dx over [x0, x1):
    returns (bin left edges, top y in each bin, NaN where the bin is empty)."""
    fluid = snapshot["kind"] == FLUID
    pos = snapshot["position"][fluid]
    pos = pos[bulk_mask(pos, radius)]
    edges = np.arange(x0, x1, dx)
    top = np.full(len(edges), np.nan)
    k = np.floor((pos[:, 0] - x0) / dx).astype(np.int64)
    ok = (k >= 0) & (k < len(edges))
    np.fmax.at(top, k[ok], pos[ok, 1])
    return edges, top

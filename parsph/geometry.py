"""Geometry of a scene as set up: wall lines and their normals, the water's
surface, points along and behind walls. What the scene builder and the
boundary methods' wall placement share (of the kernels only the inverse Tait
law, for the hydrostatic start; of the case only its blocks and walls).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .config import CaseConfig
from .kernels.eos import density_from_pressure
from .motion import make_motion

if TYPE_CHECKING:
    from .scene import Parameters


@dataclass(frozen=True)
class WallLines:
    """The walls of a scene as segments, as set up: ends (W, 2), unit normals into
    the water (W, 2), names, and the index of each wall's motion in ``motions``
    (-1 for a fixed wall). What the guard and the post-processing know of walls."""
    starts: np.ndarray
    ends: np.ndarray
    normals: np.ndarray
    names: tuple
    motion: np.ndarray
    motions: tuple

    def __len__(self) -> int:
        return len(self.names)

    @cached_property
    def any_moving(self) -> bool:
        # asked by the guard at every step: worked out once
        return bool((self.motion >= 0).any())

    def shifts(self, t: float) -> np.ndarray:
        """Displacement (W, 2) of every wall at time t from where it starts."""
        out = np.zeros((len(self), 2))
        for k, m in enumerate(self.motion):
            if m >= 0:
                out[k] = self.motions[m].displacement(t)
        return out

    def at(self, t: float):
        """Wall ends ``(starts, ends)`` where their motions have them at time t."""
        if not self.any_moving:
            return self.starts, self.ends
        shift = self.shifts(t)
        return self.starts + shift, self.ends + shift

    def meets_other(self, point, index: int, tol: float) -> bool:
        """True when ``point`` lies within ``tol`` of a wall other than ``index``."""
        p = np.asarray(point)
        for k in range(len(self)):
            if k == index:
                continue
            a, b = self.starts[k], self.ends[k]
            t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
            if np.linalg.norm(a + t * (b - a) - p) <= tol:
                return True
        return False


def wall_lines(case: CaseConfig) -> WallLines:
    """The case's walls as :class:`WallLines`, with their motions built."""
    centre = water_centre(case)
    names = list(case.motions)
    motions = tuple(make_motion(case.motions[n]) for n in names)
    w = case.walls
    return WallLines(
        starts=np.array([x.start for x in w], dtype=float).reshape(-1, 2),
        ends=np.array([x.end for x in w], dtype=float).reshape(-1, 2),
        normals=np.array([_inward_normal(x, centre) for x in w], dtype=float).reshape(-1, 2),
        names=tuple(x.name or f"walls[{k}]" for k, x in enumerate(w)),
        motion=np.array([names.index(x.motion) if x.motion else -1 for x in w], dtype=np.int64),
        motions=motions)


def water_surface(case: CaseConfig, x: np.ndarray) -> np.ndarray:
    """Height of the water's top at x as set up (the highest block over x), -inf
    where there is no water."""
    x = np.asarray(x, dtype=float)
    surface = np.full(len(x), -np.inf)
    for b in case.fluid:
        inside = (x >= b.x[0]) & (x <= b.x[1])
        surface[inside] = np.maximum(surface[inside], surface_height(b, x[inside]))
    return surface


def hydrostatic_density(pos: np.ndarray, surface: np.ndarray, par: Parameters) -> np.ndarray:
    """Inverse Tait density of the pressure rho0 g (surface - y)."""
    p = par.rho0 * par.gravity * (surface - pos[:, 1])
    return np.array([density_from_pressure(pi, par.rho0, par.c0, par.gamma) for pi in p])


def _inward_normal(w, fluid_centre):
    """Unit normal of the wall pointing to its water side: ``side`` left or right
    of start -> end, or (auto) towards the middle of the water."""
    a, b = np.array(w.start), np.array(w.end)
    tangent = (b - a) / np.linalg.norm(b - a)
    left = np.array([-tangent[1], tangent[0]])
    if w.side == "left":
        return left
    if w.side == "right":
        return -left
    return left if np.dot(fluid_centre - 0.5 * (a + b), left) >= 0.0 else -left


def water_centre(case: CaseConfig) -> np.ndarray:
    return np.mean([[np.mean(b.x), np.mean(b.y)] for b in case.fluid], axis=0)


def surface_height(block, x: np.ndarray) -> np.ndarray:
    """Top of a water block at x: its y_max, plus the half-sine hump
    h sin(pi (x - x1) / (x2 - x1)) over [x1, x2] (seed paper, scene 2)."""
    top = np.full(np.shape(x), block.y[1], dtype=float)
    if block.hump_height > 0.0:
        x1, x2 = block.hump_x
        inside = (x >= x1) & (x <= x2)
        top[inside] += block.hump_height * np.sin(np.pi * (x[inside] - x1) / (x2 - x1))
    return top


def behind_lines(pos: np.ndarray, lines: WallLines, clearance: float,
                 starts=None, ends=None) -> np.ndarray:
    """True for points closer than ``clearance`` to a wall's water side, or behind
    it, within the wall's length: where no water particle may be. ``starts`` and
    ``ends`` default to the walls as set up (pass ``lines.at(t)`` for moved walls)."""
    starts = lines.starts if starts is None else starts
    ends = lines.ends if ends is None else ends
    out = np.zeros(len(pos), dtype=bool)
    for k in range(len(lines)):
        a, b = starts[k], ends[k]
        ab = b - a
        t = (pos - a) @ ab / (ab @ ab)
        d = (pos - a) @ lines.normals[k]
        out |= (t >= 0.0) & (t <= 1.0) & (d < clearance)
    return out


def line_points(lines: WallLines, k: int, spacing: float):
    """Particles along wall ``k``'s line, ends included, and their normals."""
    a, b = lines.starts[k], lines.ends[k]
    n = max(int(round(np.linalg.norm(b - a) / spacing)), 1)
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return a + t * (b - a), np.tile(lines.normals[k], (n + 1, 1))


def layer_points(lines: WallLines, k: int, spacing: float, layers: int):
    """Layers of particles behind wall ``k``, on the side away from the water,
    at (j + 1/2) spacing from the wall line; continued past an end that meets
    another wall by the layers' depth, so that the corner is filled."""
    a, b = lines.starts[k], lines.ends[k]
    extend_start = lines.meets_other(a, k, spacing)
    extend_end = lines.meets_other(b, k, spacing)
    length = np.linalg.norm(b - a)
    tangent = (b - a) / length
    normal = lines.normals[k]
    n_along = max(int(round(length / spacing)), 1)
    step = length / n_along
    along = (np.arange(-layers * extend_start, n_along + layers * extend_end) + 0.5) * step
    depth = (np.arange(layers) + 0.5) * spacing
    s, d = np.meshgrid(along, depth, indexing="xy")
    points = a + s.ravel()[:, None] * tangent - d.ravel()[:, None] * normal
    return points, np.tile(normal, (len(points), 1))


def _cell_key(p, cell: float):
    """The key of the square cell of side ``cell`` that holds point ``p``."""
    return int(np.floor(p[0] / cell)), int(np.floor(p[1] / cell))


def _near_cells(cells: dict, key):
    """The items of ``cells`` (cell key -> items) in the 3 x 3 cells around ``key``."""
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            yield from cells.get((key[0] + dx, key[1] + dy), ())


def _drop_close(points, tol):
    """Indices of the points kept when any point closer than ``tol`` to an earlier
    kept one is dropped."""
    kept = []
    cells = {}
    for k, p in enumerate(points):
        key = _cell_key(p, tol)
        near = any((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 < tol * tol
                   for q in _near_cells(cells, key))
        if not near:
            kept.append(k)
            cells.setdefault(key, []).append(p)
    return np.array(kept, dtype=np.int64)


def inner_neighbours(pos, normal, motion, ids, spacing: float) -> np.ndarray:
    """Per wall particle, the id of the wall particle one spacing from it along
    its normal, toward the water, in the same motion (its neighbour in the layer
    before it; the nearest within 0.4 spacing of that point, where corners merged
    two walls' layers), or -1: the first layer has none."""
    cells = {}
    for k, p in enumerate(pos):
        cells.setdefault(_cell_key(p, spacing), []).append(k)
    inner = np.full(len(pos), -1, dtype=np.int64)
    for k in range(len(pos)):
        tx, ty = pos[k] + spacing * normal[k]
        best = (0.4 * spacing) ** 2
        for j in _near_cells(cells, _cell_key((tx, ty), spacing)):
            d2 = (pos[j, 0] - tx) ** 2 + (pos[j, 1] - ty) ** 2
            if d2 < best and motion[j] == motion[k] and j != k:
                best, inner[k] = d2, ids[j]
    return inner

"""Geometry of a scene as set up: wall lines and their normals, the water's
surface, points along and behind walls. What the scene builder and the
boundary methods' wall placement share (of the kernels only the inverse Tait
law, for the hydrostatic start; of the case only its blocks and walls).

A wall is a flat patch in D dimensions: a corner and D - 1 edge vectors (in
2D a segment from ``start`` to ``end``, in 3D a rectangle; a 3D box is its six
faces, or those not left open), with the unit normal that points into the
water. The vertical is the last axis (y in 2D, z in 3D).
"""

from __future__ import annotations

import itertools

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .config import CaseConfig
from .kernels.cells import keep_apart
from .kernels.eos import densities_from_pressures
from .motion import make_motion

if TYPE_CHECKING:
    from .scene import Parameters


@dataclass(frozen=True)
class WallLines:
    """The walls of a scene as flat patches, as set up: corners ``starts`` (W, D),
    ``ends`` (W, D: in 2D the other end, in 3D the opposite corner), ``edges``
    (W, D - 1, D: from the corner along each side; in 2D end - start), unit
    normals into the water (W, D), names, and the index of each wall's motion
    in ``motions`` (-1 for a fixed wall). What the guard and the
    post-processing know of walls."""
    starts: np.ndarray
    ends: np.ndarray
    normals: np.ndarray
    names: tuple
    motion: np.ndarray
    motions: tuple
    edges: np.ndarray = None
    #: per wall, the index of the case's ``walls`` entry it comes from (a 3D
    #: box gives several); None: wall k is entry k
    entry: np.ndarray = None

    def __post_init__(self):
        if self.edges is None:   # a segment's one edge
            object.__setattr__(self, "edges", (self.ends - self.starts)[:, None, :])
        if self.entry is None:
            object.__setattr__(self, "entry", np.arange(len(self.names)))

    def __len__(self) -> int:
        return len(self.names)

    @property
    def dim(self) -> int:
        return self.starts.shape[1]

    @cached_property
    def any_moving(self) -> bool:
        # asked by the guard at every step: worked out once
        return bool((self.motion >= 0).any())

    def shifts(self, t: float) -> np.ndarray:
        """Displacement (W, D) of every wall at time t from where it starts."""
        out = np.zeros((len(self), self.dim))
        for k, m in enumerate(self.motion):
            if m >= 0:
                out[k] = self.motions[m].displacement(t)
        return out

    @cached_property
    def any_turning(self) -> bool:
        return any(m.rotates for m in self.motions)

    def at(self, t: float):
        """Wall ends ``(starts, ends)`` where their motions have them at time t."""
        if not self.any_moving:
            return self.starts, self.ends
        shift = self.shifts(t)
        starts, ends = self.starts + shift, self.ends + shift
        if self.any_turning:
            for k, m in enumerate(self.motion):
                if m >= 0 and self.motions[m].rotates:
                    motion = self.motions[m]
                    starts[k] = motion.place(self.starts[k:k + 1], t)[0]
                    ends[k] = motion.place(self.ends[k:k + 1], t)[0]
        return starts, ends

    def normals_at(self, t: float) -> np.ndarray:
        """The walls' normals at time t (turned with the walls that turn)."""
        if not self.any_turning:
            return self.normals
        out = self.normals.copy()
        for k, m in enumerate(self.motion):
            if m >= 0 and self.motions[m].rotates:
                out[k] = self.motions[m].turn(self.normals[k:k + 1], t)[0]
        return out

    def edges_at(self, starts=None, ends=None, t=None) -> np.ndarray:
        """The edges of the walls moved to ``starts, ends``: in 2D end - start of
        the moved ends (as the guard has always measured them); in 3D as set up,
        turned with the walls that turn (given the time ``t`` they are at)."""
        if self.dim == 2 and starts is not None:
            return (ends - starts)[:, None, :]
        if t is None or not self.any_turning:
            return self.edges
        out = self.edges.copy()
        for k, m in enumerate(self.motion):
            if m >= 0 and self.motions[m].rotates:
                out[k] = self.motions[m].turn(self.edges[k], t)
        return out

    def closed_sides(self, tol: float) -> np.ndarray:
        """(W, 2, 2): for the low and high side of each edge of each wall (a
        segment's two ends; a rectangle's four sides, at their middles) 1.0
        where it lies within ``tol`` of another wall whose dry side lies beyond
        it (a tank's corner, which the guard closes), 0.0 where it meets
        another wall the other way (an obstacle's edge, convex: the water
        goes round it, the other wall's face covers it) and -1.0 where it meets
        none (a free end, which the guard rounds off: water may go over it)."""
        out = -np.ones((len(self), 2, 2))
        for k in range(len(self)):
            a, e = self.starts[k], self.edges[k]
            for j in range(len(e)):
                other = e[1 - j] if len(e) == 2 else np.zeros_like(a)
                for side, point, outward in ((0, a + 0.5 * other, -e[j]),
                                             (1, a + e[j] + 0.5 * other, e[j])):
                    if self.meets_other(point, k, tol, towards=outward):
                        out[k, j, side] = 1.0
                    elif self.meets_other(point, k, tol):
                        out[k, j, side] = 0.0
        return out

    def meets_other(self, point, index: int, tol: float, towards=None) -> bool:
        """True when ``point`` lies within ``tol`` of a wall other than ``index``;
        with ``towards`` (a direction), only of a wall whose dry side lies that
        way (its normal against it): the corner a tank's walls make, where the
        layers behind one wall continue behind the other, and not the corner of
        an obstacle, where continuing them would put wall particles in the
        water."""
        p = np.asarray(point)
        for k in range(len(self)):
            if k == index:
                continue
            if towards is not None and np.dot(self.normals[k], towards) > -1e-6:
                continue
            a = self.starts[k]
            foot = a
            for e in self.edges[k]:
                t = np.clip(np.dot(p - a, e) / np.dot(e, e), 0.0, 1.0)
                foot = foot + t * e
            if np.linalg.norm(foot - p) <= tol:
                return True
        return False


def wall_lines(case: CaseConfig) -> WallLines:
    """The case's walls as :class:`WallLines`, with their motions built."""
    centre = water_centre(case)
    names = list(case.motions)
    motions = tuple(make_motion(case.motions[n], case.physics.gravity, _reach(case, n))
                    for n in names)
    w = case.walls
    if case.dim == 3:
        return _patches_3d(case, centre, names, motions)
    return WallLines(
        starts=np.array([x.start for x in w], dtype=float).reshape(-1, 2),
        ends=np.array([x.end for x in w], dtype=float).reshape(-1, 2),
        normals=np.array([_inward_normal(x, centre) for x in w], dtype=float).reshape(-1, 2),
        names=tuple(x.name or f"walls[{k}]" for k, x in enumerate(w)),
        motion=np.array([names.index(x.motion) if x.motion else -1 for x in w], dtype=np.int64),
        motions=motions)


def _reach(case: CaseConfig, name: str) -> float:
    """The largest distance of the ends of the walls moved by motion ``name``
    from its pivot, m (0 for a motion without one), the wall particles behind
    the lines taken in with the kernel support 2h (layered walls fill it)."""
    m = case.motions[name]
    if m.pivot is None:
        return 0.0
    pivot = np.asarray(m.pivot, dtype=float)
    if case.dim == 3:   # a rectangle's or a box's corners
        ends = [np.array(c, dtype=float) for x in case.walls if x.motion == name
                for c in itertools.product(x.x, x.y, x.z)]
    else:
        ends = [np.asarray(p, dtype=float) for x in case.walls if x.motion == name
                for p in (x.start, x.end)]
    far = max((float(np.linalg.norm(p - pivot)) for p in ends), default=0.0)
    return far + 2.0 * case.particles.h_factor * case.particles.dx


def _patches_3d(case, centre, motion_names, motions) -> WallLines:
    """3D walls as rectangles: a rectangle wall as it is, a box as its faces
    (those not left open), each face named after its box ("tank (bottom)")."""
    corners, edge_pairs, normals, names, motion, entry = [], [], [], [], [], []
    for k, w in enumerate(case.walls):
        lo = np.array([w.x[0], w.y[0], w.z[0]], dtype=float)
        hi = np.array([w.x[1], w.y[1], w.z[1]], dtype=float)
        span = hi - lo
        label = w.name or f"walls[{k}]"
        faces = []
        flat = np.flatnonzero(span == 0.0)
        if len(flat):   # a rectangle, flat along axis a
            a = int(flat[0])
            sign = {"positive": 1.0, "negative": -1.0}.get(
                w.side, 1.0 if centre[a] >= lo[a] else -1.0)
            faces.append((label, lo, a, sign))
        else:
            inside = w.side == "inside" or (
                w.side == "auto" and bool(np.all((centre >= lo) & (centre <= hi))))
            into = 1.0 if inside else -1.0
            for a, (low_face, high_face) in enumerate((("x_min", "x_max"), ("y_min", "y_max"),
                                                        ("bottom", "top"))):
                if low_face not in w.open:
                    faces.append((f"{label} ({low_face})", lo, a, into))
                if high_face not in w.open:
                    corner = lo.copy()
                    corner[a] = hi[a]
                    faces.append((f"{label} ({high_face})", corner, a, -into))
        for name, corner, a, sign in faces:
            others = [b for b in range(3) if b != a]
            edges = np.zeros((2, 3))
            for j, b in enumerate(others):
                edges[j, b] = span[b]
            normal = np.zeros(3)
            normal[a] = sign
            corners.append(corner)
            edge_pairs.append(edges)
            normals.append(normal)
            names.append(name)
            motion.append(motion_names.index(w.motion) if w.motion else -1)
            entry.append(k)
    starts = np.array(corners, dtype=float).reshape(-1, 3)
    edges = np.array(edge_pairs, dtype=float).reshape(-1, 2, 3)
    return WallLines(starts=starts, ends=starts + edges.sum(axis=1),
                     normals=np.array(normals, dtype=float).reshape(-1, 3), names=tuple(names),
                     motion=np.array(motion, dtype=np.int64), motions=motions, edges=edges,
                     entry=np.array(entry, dtype=np.int64))


def water_surface(case: CaseConfig, x: np.ndarray) -> np.ndarray:
    """Height of the water's top as set up (the highest block over the point),
    -inf where there is no water; ``x`` the horizontal coordinates of the
    points: (N,) x in 2D, (N, 2) x and y in 3D."""
    x = np.asarray(x, dtype=float)
    surface = np.full(len(x), -np.inf)
    for b in case.fluid:
        if x.ndim == 2:
            inside = ((x[:, 0] >= b.x[0]) & (x[:, 0] <= b.x[1])
                      & (x[:, 1] >= b.y[0]) & (x[:, 1] <= b.y[1]))
            surface[inside] = np.maximum(surface[inside], b.z[1])
            continue
        inside = (x >= b.x[0]) & (x <= b.x[1])
        surface[inside] = np.maximum(surface[inside], surface_height(b, x[inside]))
    return surface


def horizontal(pos: np.ndarray) -> np.ndarray:
    """The horizontal coordinates of points, as :func:`water_surface` takes
    them: x in 2D, (x, y) in 3D."""
    return pos[:, 0] if pos.shape[1] == 2 else pos[:, :2]


def hydrostatic_density(pos: np.ndarray, surface: np.ndarray, par: Parameters) -> np.ndarray:
    """Inverse Tait density of the pressure rho0 g (surface - height), the height
    along the last axis."""
    p = np.ascontiguousarray(par.rho0 * par.gravity * (surface - pos[:, -1]))
    rho = np.empty(len(p))
    densities_from_pressures(p, par.rho0, par.c0, par.gamma, rho)
    return rho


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
    blocks = [(b.x, b.y) + ((b.z,) if case.dim == 3 else ()) for b in case.fluid]
    return np.mean([[np.mean(r) for r in ranges] for ranges in blocks], axis=0)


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
    it, within the wall's length: where no water particle may be. A point
    behind a wall with another wall between them, whose water side faces the
    point, is not behind the far one: water in front of an obstacle's near
    face lies behind the plane of its far face, and is water. ``starts`` and
    ``ends`` default to the walls as set up; other ones may only translate them
    (the normals and, in 3D, the edges are those as set up)."""
    starts = lines.starts if starts is None else starts
    ends = lines.ends if ends is None else ends
    edges = lines.edges_at(starts, ends)
    out = np.zeros(len(pos), dtype=bool)
    for k in range(len(lines)):
        a = starts[k]
        d = (pos - a) @ lines.normals[k]
        within = d < clearance
        for ab in edges[k]:
            t = (pos - a) @ ab / (ab @ ab)
            within &= (t >= 0.0) & (t <= 1.0)
        near = np.flatnonzero(within & ~out)
        if len(near):
            near = near[~_screened(pos[near], -d[near], k, lines, starts, edges)]
        out[near] = True
    return out


def _screened(points: np.ndarray, depth: np.ndarray, k: int, lines: WallLines, starts,
              edges) -> np.ndarray:
    """True for the points (depth: how far behind wall k, along its normal) whose
    path to wall k along its normal first goes through another wall from that
    wall's water side."""
    out = np.zeros(len(points), dtype=bool)
    normal = lines.normals[k]
    for m in range(len(lines)):
        facing = float(normal @ lines.normals[m])
        if m == k or abs(facing) < 1e-12:
            continue
        ahead = (points - starts[m]) @ lines.normals[m]     # > 0: on m's water side
        t = -ahead / facing                                 # where the path meets m's plane
        hit = (ahead > 0.0) & (t > 0.0) & (t < depth)
        if not hit.any():
            continue
        at = points + t[:, None] * normal
        for ab in edges[m]:
            s = (at - starts[m]) @ ab / (ab @ ab)
            hit &= (s >= 0.0) & (s <= 1.0)
        out |= hit
    return out


def line_points(lines: WallLines, k: int, spacing: float):
    """Particles on wall ``k`` (along its line in 2D, a grid on its rectangle in
    3D), edges included, and their normals."""
    a = lines.starts[k]
    if lines.dim == 2:
        b = lines.ends[k]
        n = max(int(round(np.linalg.norm(b - a) / spacing)), 1)
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        return a + t * (b - a), np.tile(lines.normals[k], (n + 1, 1))
    e1, e2 = lines.edges[k]
    n1 = max(int(round(np.linalg.norm(e1) / spacing)), 1)
    n2 = max(int(round(np.linalg.norm(e2) / spacing)), 1)
    s, t = np.meshgrid(np.linspace(0.0, 1.0, n1 + 1), np.linspace(0.0, 1.0, n2 + 1),
                       indexing="xy")
    points = a + s.ravel()[:, None] * e1 + t.ravel()[:, None] * e2
    return points, np.tile(lines.normals[k], (len(points), 1))


def layer_points(lines: WallLines, k: int, spacing: float, layers: int):
    """Layers of particles behind wall ``k``, on the side away from the water,
    at (j + 1/2) spacing from the wall line; continued past an end that meets
    another wall behind which they continue (a tank's corner) by the layers'
    depth, so that the corner is filled."""
    if lines.dim == 3:
        return _layer_points_3d(lines, k, spacing, layers)
    a, b = lines.starts[k], lines.ends[k]
    length = np.linalg.norm(b - a)
    tangent = (b - a) / length
    extend_start = lines.meets_other(a, k, spacing, -tangent)
    extend_end = lines.meets_other(b, k, spacing, tangent)
    normal = lines.normals[k]
    n_along = max(int(round(length / spacing)), 1)
    step = length / n_along
    along = (np.arange(-layers * extend_start, n_along + layers * extend_end) + 0.5) * step
    depth = (np.arange(layers) + 0.5) * spacing
    s, d = np.meshgrid(along, depth, indexing="xy")
    points = a + s.ravel()[:, None] * tangent - d.ravel()[:, None] * normal
    return points, np.tile(normal, (len(points), 1))


def _layer_points_3d(lines: WallLines, k: int, spacing: float, layers: int):
    """:func:`layer_points` for a rectangle: a grid of (j + 1/2) spacings in
    both directions of the rectangle, continued past an edge that meets
    another wall by the layers' depth (edges and corners of a tank filled)."""
    a = lines.starts[k]
    e = lines.edges[k]
    normal = lines.normals[k]
    along = []
    for j in range(2):
        other = e[1 - j]
        length = np.linalg.norm(e[j])
        low = lines.meets_other(a + 0.5 * other, k, spacing, -e[j])
        high = lines.meets_other(a + e[j] + 0.5 * other, k, spacing, e[j])
        n_along = max(int(round(length / spacing)), 1)
        step = length / n_along
        along.append((np.arange(-layers * low, n_along + layers * high) + 0.5) * step)
    depth = (np.arange(layers) + 0.5) * spacing
    t1, t2, d = np.meshgrid(along[0], along[1], depth, indexing="ij")
    u1 = e[0] / np.linalg.norm(e[0])
    u2 = e[1] / np.linalg.norm(e[1])
    points = (a + t1.ravel()[:, None] * u1 + t2.ravel()[:, None] * u2
              - d.ravel()[:, None] * normal)
    return points, np.tile(normal, (len(points), 1))


def _cell_key(p, cell: float):
    """The key of the square (cubic) cell of side ``cell`` that holds point ``p``."""
    return tuple(int(np.floor(c / cell)) for c in p)


def _near_cells(cells: dict, key):
    """The items of ``cells`` (cell key -> items) in the 3^D cells around ``key``."""
    for step in itertools.product((-1, 0, 1), repeat=len(key)):
        yield from cells.get(tuple(k + s for k, s in zip(key, step)), ())


def _drop_close(points, tol):
    """Indices of the points kept when any point closer than ``tol`` to an earlier
    kept one is dropped (:func:`parsph.kernels.cells.keep_apart`)."""
    points = np.ascontiguousarray(points, dtype=np.float64)
    keep = np.empty(len(points), dtype=np.bool_)
    keep_apart(points, float(tol), keep)
    return np.flatnonzero(keep)


def ghost_offsets(pos: np.ndarray, motion: np.ndarray, lines: WallLines) -> np.ndarray:
    """Per wall particle, the vector (P, D) to its ghost node: its mirror image
    through the nearest point of the walls that move with it (the modified
    dynamic boundary condition of English et al. 2022, Comput. Part. Mech. 9,
    1: along the normal for a particle behind a wall's face, through the
    corner point for one in a tank's corner, where both walls' layers meet).
    The walls only translate, so the offset is the same all run."""
    best = np.full(len(pos), np.inf)
    foot_best = np.array(pos, dtype=float, copy=True)
    for k in range(len(lines)):
        mine = motion == lines.motion[k]
        if not mine.any():
            continue
        a = lines.starts[k]
        foot = np.broadcast_to(a, pos.shape).copy()
        for e in lines.edges[k]:
            t = np.clip((pos - a) @ e / np.dot(e, e), 0.0, 1.0)
            foot = foot + t[:, None] * e
        d2 = ((foot - pos) ** 2).sum(axis=1)
        nearer = mine & (d2 < best)
        best[nearer] = d2[nearer]
        foot_best[nearer] = foot[nearer]
    return 2.0 * (foot_best - pos)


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
        target = pos[k] + spacing * normal[k]
        best = (0.4 * spacing) ** 2
        for j in _near_cells(cells, _cell_key(target, spacing)):
            d2 = _distance2(pos[j], target)
            if d2 < best and motion[j] == motion[k] and j != k:
                best, inner[k] = d2, ids[j]
    return inner


def _distance2(p, q) -> float:
    """|p - q|^2, summed axis by axis in order."""
    total = (p[0] - q[0]) ** 2
    for a in range(1, len(p)):
        total += (p[a] - q[a]) ** 2
    return total

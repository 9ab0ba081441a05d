"""Scene building: derived physical parameters, water blocks and wall particles.

Everything here runs once, before the time loop, from a validated case.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import boundary
from .config import AUTO, CaseConfig, CaseError, wall_spacing
from .kernels import records
from .kernels.eos import density_from_pressure
from .kernels.smoothing import KERNELS, SUPPORT, normalisation_2d
from .motion import make_motion
from .particles import Kind, ParticleSet


@dataclass(frozen=True)
class Parameters:
    """Numbers the kernels need, resolved from the case (all SI units)."""
    dx: float
    h: float
    rho0: float
    gamma: float
    gravity: float
    depth: float
    c0: float
    alpha: float
    beta: float
    wall_spacing: float
    r0: float
    strength: float
    p1: float
    p2: float
    boundary: str
    wall_layers: int
    kernel: int
    delta: float
    kinematic_viscosity: float = 0.0
    slip: str = "free"

    @property
    def support(self) -> float:
        """Kernel support radius 2h."""
        return SUPPORT * self.h

    @property
    def with_viscosity(self) -> bool:
        return self.alpha > 0.0 or self.beta > 0.0

    def as_attrs(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}

    def smoothing(self) -> records.Smoothing:
        inv_h = 1.0 / self.h
        grad_norm = normalisation_2d(self.h, self.kernel) * inv_h * inv_h
        return records.Smoothing(self.kernel, self.h, inv_h, grad_norm, self.support,
                                 0.01 * self.h * self.h)

    def tait(self) -> records.Tait:
        return records.Tait(self.rho0, self.c0, self.gamma,
                            self.rho0 * self.c0 * self.c0 / self.gamma)

    def viscosity(self) -> records.Viscosity:
        nu = self.kinematic_viscosity
        return records.Viscosity(self.alpha, self.beta, self.with_viscosity, nu,
                                 nu if self.slip == "no_slip" else 0.0)

    @property
    def viscous_dt_limit(self) -> float:
        """The laminar term's diffusion limit dt <= 0.125 h^2 / nu (Morris et al.
        1997); inf without it."""
        nu = self.kinematic_viscosity
        return 0.125 * self.h * self.h / nu if nu > 0.0 else math.inf

    def flow(self) -> records.Flow:
        """Gravity along -y, and the delta-SPH constants."""
        return records.Flow(0.0, -self.gravity, 2.0 * self.delta * self.h * self.c0,
                            self.rho0 / (self.c0 * self.c0))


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


@dataclass
class Scene:
    """Everything the run is built from, made once from the validated case: the
    parameters, the particles (every rank builds the whole scene, then keeps its
    share), the wall lines and motions, the removal box and the boundary method."""
    par: Parameters
    fluid: ParticleSet
    walls: ParticleSet
    lines: WallLines
    box: tuple
    method: type


#: memory a particle costs during a run, bytes (arrays, packed rows, rates,
#: neighbour lists of ~30 entries, copies of the step start): an estimate
BYTES_PER_PARTICLE = 700


def check_size(case: CaseConfig, par: Parameters = None, memory: float = None) -> None:
    """Refuse, before anything is allocated, a scene whose particles would not
    fit in this machine's memory (``memory`` bytes; default: all of it)."""
    par = par or resolve_parameters(case)
    fluid = 0.0
    for b in case.fluid:
        fluid += (math.floor((b.x[1] - b.x[0]) / par.dx + 1e-9)
                  * math.floor((b.y[1] + b.hump_height - b.y[0]) / par.dx + 1e-9))
    rows = boundary.method_class(case.boundary.method).wall_rows(par)
    walls = sum((math.dist(w.start, w.end) / par.wall_spacing + 1) * rows for w in case.walls)
    if memory is None:
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    need = (fluid + walls) * BYTES_PER_PARTICLE
    if need > 0.8 * memory:
        raise CaseError(
            f"particles.dx = {par.dx:g}: the scene would have about {fluid:.3g} fluid and "
            f"{walls:.3g} wall particles, needing about {need / 2**30:.3g} GiB of memory; "
            f"this machine has {memory / 2**30:.3g} GiB; use a larger dx")


def build_scene(case: CaseConfig) -> Scene:
    par = resolve_parameters(case)
    check_size(case, par)
    method = boundary.method_class(case.boundary.method)
    lines = wall_lines(case)
    fluid = build_fluid(case, par, lines)
    walls = build_walls(lines, par, method, len(fluid), lambda x: water_surface(case, x))
    return Scene(par, fluid, walls, lines, removal_box(case, par), method)


def water_depth(case: CaseConfig) -> float:
    """Height of the water's top (a hump's crest included) above the lowest wall
    (or the water's bottom)."""
    top = max(b.y[1] + b.hump_height for b in case.fluid)
    if case.walls:
        bottom = min(min(w.start[1], w.end[1]) for w in case.walls)
    else:
        bottom = min(b.y[0] for b in case.fluid)
    return top - bottom


def resolve_parameters(case: CaseConfig) -> Parameters:
    """c0 = factor sqrt(2 g depth) (seed paper, section 2.1); D = 2 g depth (D ~ v^2)."""
    ph, bd = case.physics, case.boundary
    dx = case.particles.dx
    depth = water_depth(case) if ph.depth == AUTO else ph.depth
    v_char = math.sqrt(2.0 * ph.gravity * depth)
    c0 = ph.sound_speed_factor * v_char
    if c0 <= 0.0:
        raise CaseError(f"physics.gravity = {ph.gravity:g}: gives sound speed 0 "
                        "(c0 = factor sqrt(2 g depth)); gravity must be > 0")
    spacing = wall_spacing(case)
    h = case.particles.h_factor * dx
    layers = int(math.ceil(SUPPORT * h / spacing - 1e-9)) if bd.layers == AUTO else int(bd.layers)
    r0 = spacing if bd.r0 == AUTO else bd.r0
    strength = v_char * v_char if bd.strength == AUTO else bd.strength
    return Parameters(dx=dx, h=h, rho0=ph.rho0, gamma=ph.gamma,
                      gravity=ph.gravity, depth=depth, c0=c0, alpha=ph.alpha, beta=ph.beta,
                      wall_spacing=spacing, r0=r0, strength=strength, p1=bd.p1, p2=bd.p2,
                      boundary=bd.method, wall_layers=layers,
                      kernel=KERNELS[case.particles.kernel], delta=ph.density_diffusion,
                      kinematic_viscosity=ph.viscosity, slip=bd.slip)


def lattice(lo: float, hi: float, dx: float) -> np.ndarray:
    """Cell centres of a row of particles of spacing dx filling [lo, hi]."""
    n = int(math.floor((hi - lo) / dx + 1e-9))
    return lo + dx * (np.arange(n) + 0.5)


def build_fluid(case: CaseConfig, par: Parameters, lines: WallLines,
                first_id: int = 0) -> ParticleSet:
    """Water blocks on a square lattice, in hydrostatic balance, clear of the
    wall ``lines``.

    The pressure at depth d below the local surface is rho0 g d; the density is
    its inverse Tait value, so that still water starts still. Each particle
    carries the volume dx^2: m = rho dx^2.
    """
    blocks = []
    clearance = case.particles.wall_clearance
    clearance = 0.5 * par.dx if clearance == AUTO else float(clearance)
    for k, b in enumerate(case.fluid):
        top = b.y[1] + b.hump_height
        xs, ys = np.meshgrid(lattice(*b.x, par.dx), lattice(b.y[0], top, par.dx), indexing="xy")
        p = np.column_stack([xs.ravel(), ys.ravel()])
        p = p[p[:, 1] < surface_height(b, p[:, 0])]
        # water fills what is in front of the walls, half a spacing clear of them
        # unless asked otherwise
        p = p[~behind_lines(p, lines, clearance * (1.0 - 1e-9))]
        if len(p) == 0:
            raise CaseError(f"fluid[{k}] = x {list(b.x)}, y {list(b.y)}: no water left: "
                            f"it is all behind (or within particles.wall_clearance = "
                            f"{clearance:g} m of) the walls")
        blocks.append(p)
    pos = np.concatenate(blocks) if blocks else np.empty((0, 2))
    rho = hydrostatic_density(pos, water_surface(case, pos[:, 0]), par)
    mass = rho * par.dx * par.dx
    ids = first_id + np.arange(len(pos), dtype=np.int64)
    kind = np.full(len(pos), Kind.FLUID, dtype=np.int8)
    return ParticleSet(pos, np.zeros_like(pos), rho, mass, ids, kind)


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


def build_walls(lines: WallLines, par: Parameters, method, first_id: int,
                surface) -> ParticleSet:
    """Wall particles where the boundary method puts them (``method.wall_points``),
    with its mass and initial density; particles closer than half the spacing to
    one already placed (shared corners) are dropped. ``surface(x)`` is the
    water's top at x as set up."""
    points = method.wall_points(lines, par)
    if points:
        keep = _drop_close(np.concatenate([p for p, _ in points]), 0.5 * par.wall_spacing)
        pos = np.concatenate([p for p, _ in points])[keep]
        normal = np.concatenate([q for _, q in points])[keep]
        motion = np.concatenate([np.full(len(p), m) for (p, _), m
                                 in zip(points, lines.motion)])[keep]
    else:
        pos, normal, motion = np.empty((0, 2)), np.empty((0, 2)), np.empty(0, dtype=int)
    n = len(pos)
    ids = first_id + np.arange(n, dtype=np.int64)
    kind = np.where(motion >= 0, Kind.MOVING_WALL, Kind.FIXED_WALL).astype(np.int8)
    rho = method.initial_wall_density(pos, par, surface)
    extra = {"normal": normal, "motion": motion.astype(np.int64), "origin": pos.copy()}
    if method.uses_wall_acceleration:
        extra["acc"] = np.zeros_like(pos)
    if method.uses_inner_neighbours:
        extra["inner"] = inner_neighbours(pos, normal, motion, ids, par.wall_spacing)
    return ParticleSet(pos, np.zeros_like(pos), rho, np.full(n, method.wall_mass(par)), ids,
                       kind, extra=extra)


def removal_box(case: CaseConfig, par: Parameters):
    """Region outside which fluid particles are removed (the case's ``domain``):
    ((x_min, x_max), (y_min, y_max))."""
    xs = [v for b in case.fluid for v in b.x] + [p[0] for w in case.walls for p in (w.start, w.end)]
    ys = [v for b in case.fluid for v in b.y] + [p[1] for w in case.walls for p in (w.start, w.end)]
    pad = par.support
    x = case.domain.x or (min(xs) - pad, max(xs) + pad)
    y = case.domain.y or (min(ys) - pad, math.inf)
    return tuple(x), tuple(y)

"""Scene building: derived physical parameters, water blocks and wall particles.

Everything here runs once, before the time loop, from a validated case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .config import AUTO, CaseConfig, CaseError
from .kernels.eos import density_from_pressure
from .kernels.smoothing import SUPPORT
from .particles import FLUID, FIXED_WALL, ParticleSet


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

    @property
    def support(self) -> float:
        """Kernel support radius 2h."""
        return SUPPORT * self.h

    @property
    def with_viscosity(self) -> bool:
        return self.alpha > 0.0 or self.beta > 0.0

    def as_attrs(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def water_depth(case: CaseConfig) -> float:
    """Height of the water's top above the lowest wall (or the water's bottom)."""
    top = max(b.y[1] for b in case.fluid)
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
    spacing = dx / 2.0 if bd.spacing == AUTO else bd.spacing
    r0 = spacing if bd.r0 == AUTO else bd.r0
    strength = v_char * v_char if bd.strength == AUTO else bd.strength
    return Parameters(dx=dx, h=case.particles.h_factor * dx, rho0=ph.rho0, gamma=ph.gamma,
                      gravity=ph.gravity, depth=depth, c0=c0, alpha=ph.alpha, beta=ph.beta,
                      wall_spacing=spacing, r0=r0, strength=strength, p1=bd.p1, p2=bd.p2)


def lattice(lo: float, hi: float, dx: float) -> np.ndarray:
    """Cell centres of a row of particles of spacing dx filling [lo, hi]."""
    n = int(math.floor((hi - lo) / dx + 1e-9))
    return lo + dx * (np.arange(n) + 0.5)


def build_fluid(case: CaseConfig, par: Parameters, first_id: int = 0) -> ParticleSet:
    """Water blocks on a square lattice, in hydrostatic balance.

    The pressure at depth d below the local surface is rho0 g d; the density is
    its inverse Tait value, so that still water starts still. Each particle
    carries the volume dx^2: m = rho dx^2.
    """
    blocks = []
    for b in case.fluid:
        xs, ys = np.meshgrid(lattice(*b.x, par.dx), lattice(*b.y, par.dx), indexing="xy")
        blocks.append(np.column_stack([xs.ravel(), ys.ravel()]))
    pos = np.concatenate(blocks) if blocks else np.empty((0, 2))
    surface = np.full(len(pos), -np.inf)
    for b in case.fluid:
        inside = (pos[:, 0] >= b.x[0]) & (pos[:, 0] <= b.x[1])
        surface[inside] = np.maximum(surface[inside], b.y[1])
    p = par.rho0 * par.gravity * (surface - pos[:, 1])
    rho = np.array([density_from_pressure(pi, par.rho0, par.c0, par.gamma) for pi in p])
    mass = rho * par.dx * par.dx
    ids = first_id + np.arange(len(pos), dtype=np.int64)
    kind = np.full(len(pos), FLUID, dtype=np.int8)
    return ParticleSet(pos, np.zeros_like(pos), rho, mass, ids, kind)


def build_walls(case: CaseConfig, par: Parameters, first_id: int) -> ParticleSet:
    """Boundary particles at equal spacing along each wall, ends included;
    a point shared by two walls (a corner) carries one particle."""
    points = []
    for w in case.walls:
        a, b = np.array(w.start), np.array(w.end)
        n = max(int(round(np.linalg.norm(b - a) / par.wall_spacing)), 1)
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        points.append(a + t * (b - a))
    pos = np.concatenate(points) if points else np.empty((0, 2))
    if len(pos):
        key = np.round(pos / (1e-6 * par.wall_spacing)).astype(np.int64)
        _, first = np.unique(key, axis=0, return_index=True)
        pos = pos[np.sort(first)]
    n = len(pos)
    ids = first_id + np.arange(n, dtype=np.int64)
    return ParticleSet(pos, np.zeros_like(pos), np.full(n, par.rho0), np.zeros(n), ids,
                       np.full(n, FIXED_WALL, dtype=np.int8))


def domain_box(case: CaseConfig, par: Parameters):
    """Region outside which fluid particles are removed: ((x_min, x_max), (y_min, y_max))."""
    xs = [v for b in case.fluid for v in b.x] + [p[0] for w in case.walls for p in (w.start, w.end)]
    ys = [v for b in case.fluid for v in b.y] + [p[1] for w in case.walls for p in (w.start, w.end)]
    pad = par.support
    x = case.domain.x or (min(xs) - pad, max(xs) + pad)
    y = case.domain.y or (min(ys) - pad, math.inf)
    return tuple(x), tuple(y)

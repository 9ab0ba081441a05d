"""The density a dry dynamic-wall particle lacks (set-up only, no time loop).

A dynamic wall particle's density follows the continuity equation, so it
rises by about sum_f m_f W(r_wf) as water arrives over it. Under water from
the start it begins at the water's hydrostatic density with that share
already there, and its pressure balances the water's. Dry at the start, it
begins at rho0 with none of it: a sheet running onto it raises its density
by that whole share, a pressure of the order of rho0 c0^2 / 3, which lifts
the sheet off the wall until the water is far enough away (a gap of 1-1.5 h
over the floor in the wall-impact case, docs/validation.md). A dry wall
particle therefore starts below rho0 by what a full kernel of water at rest
would give it, less what the water placed at the start gives it:

    deficit_w = max(0, rho0 dx^D sum_{k fluid side} W(|k|) - sum_f m_f W(r_wf)),

the first sum over the points of a lattice of the fluid's spacing, in the
frame of the wall particle's normal, that lie on the water's side of every
wall (where water could stand). Its pressure is that of max(rho_w, rho0):
it pushes only once the water over it is as dense as water at rest.
"""

from __future__ import annotations

import numpy as np

from ...geometry import behind_lines
from ...kernels.smoothing import kernel_values
from ...neighbour_lists import VerletList
from ...particles import ParticleSet


def _frames(normals: np.ndarray) -> np.ndarray:
    """Per unit normal (n, D), an orthonormal frame (n, D, D): rows the tangent
    direction(s), then the normal."""
    n, dim = normals.shape
    if dim == 2:
        return np.stack([np.stack([normals[:, 1], -normals[:, 0]], -1), normals], 1)
    axis = np.eye(3)[np.argmin(np.abs(normals), axis=1)]
    first = axis - np.sum(axis * normals, axis=1)[:, None] * normals
    first /= np.linalg.norm(first, axis=1)[:, None]
    return np.stack([first, np.cross(normals, first), normals], 1)


#: lattice points tested at once (bounds the memory of the set-up: a few
#: tens of MB)
CHUNK_POINTS = 1 << 20


def full_share(walls: ParticleSet, lines, par) -> np.ndarray:
    """rho0 dx^D sum W over the lattice points within 2h of each owned wall
    particle that lie on the water's side of every wall and in front of the
    particle's own wall (kg/m^D per m^D: a density)."""
    dim, dx, support = par.dim, par.dx, par.support
    reach = int(np.ceil(support / dx))
    steps = np.arange(-reach, reach + 1, dtype=np.float64) * dx
    grid = np.stack(np.meshgrid(*[steps] * dim, indexing="ij"), -1).reshape(-1, dim)
    grid = grid[np.linalg.norm(grid, axis=1) < support]
    weights = np.empty(len(grid))
    kernel_values(np.linalg.norm(grid, axis=1), par.h, par.kernel, dim, weights)
    # a point at the fluid's first row (half a spacing in front of a line) counts
    clearance = 0.5 * dx * (1.0 - 1e-6)
    n = walls.n_owned
    out = np.zeros(n)
    chunk = max(1, CHUNK_POINTS // len(grid))
    for first in range(0, n, chunk):
        rows = slice(first, min(first + chunk, n))
        k = walls.wall[rows].astype(np.int64)
        # (particles, lattice points, D): the lattice turned into each normal's frame
        points = walls.pos[rows, None, :] + np.einsum("gd,nde->nge", grid,
                                                      _frames(walls.normal[rows]))
        # in front of its own wall, unbounded: beyond a corner, outside the tank
        # (in front of no wall's segment) is not water
        ahead = np.einsum("ngd,nd->ng", points - lines.starts[k][:, None, :],
                          lines.normals[k]) > clearance
        dry = behind_lines(points.reshape(-1, dim), lines, clearance).reshape(ahead.shape)
        # each particle's own sum of its points (the same sums, in the same order,
        # as one particle at a time)
        out[rows] = [weights[water].sum() for water in ahead & ~dry]
    return par.rho0 * dx ** dim * out


def water_share(walls: ParticleSet, fluid: ParticleSet, par) -> np.ndarray:
    """sum_f m_f W(r_wf) over the owned fluid within 2h of each owned wall particle."""
    n = walls.n_owned
    if n == 0 or fluid.n_owned == 0:
        return np.zeros(n)
    origin = tuple(np.minimum(walls.pos[:n].min(axis=0), fluid.pos[: fluid.n_owned].min(axis=0)))
    near = VerletList(par.support, 0.0, False, origin, par.support)
    near.build(walls, fluid)
    rows = np.repeat(np.arange(n), near.count)
    cols = near.table[np.arange(near.table.shape[1])[None, :] < near.count[:, None]]
    r = np.linalg.norm(walls.pos[rows] - fluid.pos[cols], axis=1)
    w = np.empty(len(r))
    kernel_values(r, par.h, par.kernel, par.dim, w)
    return np.bincount(rows, weights=fluid.mass[cols] * w, minlength=n)


def near_open_edge(walls: ParticleSet, lines, par) -> np.ndarray:
    """True for the owned wall particles within 2h of a wall's free end (one
    meeting no other wall: the top of an open tank's side) or of a convex
    edge (an obstacle's: where the wall meets another that turns away from
    the water)."""
    closed = lines.closed_sides(par.wall_spacing)
    n = walls.n_owned
    out = np.zeros(n, dtype=bool)
    for k in range(len(lines)):
        mine = np.flatnonzero(walls.wall[:n] == k)
        for j, edge in enumerate(lines.edges[k]):
            length = float(np.linalg.norm(edge))
            along = (walls.pos[mine] - lines.starts[k]) @ edge / length
            if closed[k, j, 0] <= 0:
                out[mine[along < par.support]] = True
            if closed[k, j, 1] <= 0:
                out[mine[along > length - par.support]] = True
    return out


def dry_deficit(walls: ParticleSet, fluid: ParticleSet, lines, par) -> np.ndarray:
    """How far below its start density each owned wall particle begins (>= 0).
    None within 2h of a wall's free end or of an obstacle's edge: water
    reaches those as a jet or drops over the end, or leaves the wall there as
    a jet over the edge, not as a layer over the wall, never gives them a full
    share, and would go over the end with nothing to push it back (the wall
    impact's run-up falling back onto the top of the downstream wall at
    dx = H / 120; the water over the box of SPHERIC Test 2 in 3D)."""
    deficit = np.maximum(full_share(walls, lines, par) - water_share(walls, fluid, par), 0.0)
    deficit[near_open_edge(walls, lines, par)] = 0.0
    return deficit

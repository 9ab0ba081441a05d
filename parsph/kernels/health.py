"""Per-step health checks of the owned fluid: the numbers the run guard acts on.

Each kernel makes one pass over the owned particles and returns the worst
offender, so the check costs a small fraction of one rate evaluation.
"""

import math

import numpy as np

from . import by_dimension, jit

#: What a scan found, most serious first; 0 = nothing wrong.
OK = 0
NOT_FINITE = 1
TOO_FAST = 2
DENSITY = 3


def scan_fluid(dim):
    """Look for the first non-finite particle, else the fastest one above
    ``max_speed``, else the largest density deviation |rho / rho0 - 1| above
    ``band``.

    Returns ``(code, index, value, largest deviation, largest speed)``; the last
    two are over all owned particles (they feed the run's summary). Compiled
    per D (:func:`parsph.kernels.by_dimension`)."""

    @jit
    def scan_fluid_in_d(n_owned, pos, vel, rho, rho0, band, max_speed):
        worst_dev = 0.0
        worst_dev_i = -1
        worst_speed = 0.0
        worst_speed_i = -1
        for i in range(n_owned):
            r = rho[i]
            u = vel[i, 0]
            x = pos[i, 0]
            # x - x == 0 only for finite x: one test catches NaN and both infinities
            finite = x - x == 0.0 and u - u == 0.0 and r - r == 0.0
            v2 = u * u
            for d in range(1, dim):
                x = pos[i, d]
                u = vel[i, d]
                finite = finite and x - x == 0.0 and u - u == 0.0
                v2 += u * u
            if not finite:
                return NOT_FINITE, i, math.nan, math.nan, math.nan
            speed = math.sqrt(v2)
            if speed > worst_speed:
                worst_speed = speed
                worst_speed_i = i
            dev = abs(r / rho0 - 1.0)
            if dev > worst_dev:
                worst_dev = dev
                worst_dev_i = i
        if worst_speed > max_speed:
            return TOO_FAST, worst_speed_i, worst_speed, worst_dev, worst_speed
        if worst_dev > band:
            return DENSITY, worst_dev_i, worst_dev, worst_dev, worst_speed
        return OK, -1, 0.0, worst_dev, worst_speed

    return scan_fluid_in_d


scan_fluid = by_dimension(scan_fluid, lambda *args: args[1].shape[1])


def wall_passage(dim):
    """What the owned particles did to the walls in one step, from ``pos_start``
    (the walls' corners at ``starts_then``) to ``pos`` (the corners at
    ``starts``; walls only translate). A wall is a flat patch: its corner, its
    D - 1 ``edges`` (W, D - 1, D: a segment's one, a rectangle's two) and its
    unit normal into the water.

    Only particles that started the step no deeper than ``depth`` behind a
    wall count for it (water that went round a wall's end, over the top of an
    open tank's side, is behind the wall's plane but never went through it).
    Returns ``(clearance, particle, wall, crossed, crossing particle, crossing
    wall)``: the smallest signed distance to a wall at the end of the step
    (positive on the water side) over those particles whose foot lies within
    the wall (``(inf, -1, -1)`` when there is none), and the deepest of them
    whose path, in the wall's frame, crossed the wall moved ``depth`` to its
    dry side within the wall (extended by ``depth`` beyond each side that
    ``closed`` (W, 2, 2: edge, low or high side) marks with 1, so that a
    tank's corner is closed, as it is at a side marked 0, an obstacle's edge,
    where water beyond the edge is outside the obstacle, and shortened by
    ``depth`` at a side it marks with -1, a free end: water going over the
    top of an open tank's side may land on the wall's top within that depth):
    ``crossed`` is how far behind the wall it ended (0 and -1 when none). Compiled per D (:func:`parsph.kernels.by_dimension`):
    the second edge exists only in 3D."""

    @jit
    def wall_passage_in_d(n_owned, pos_start, pos, starts_then, starts, edges, normals, closed,
                          depth):
        best = math.inf
        best_i = -1
        best_w = -1
        crossed = 0.0
        cross_i = -1
        cross_w = -1
        e2 = dim - 2   # the second edge's index (3D); in 2D the first again, unused
        for w in range(starts.shape[0]):
            length1 = _dot(edges[w, 0], edges[w, 0], dim)
            length2 = _dot(edges[w, e2], edges[w, e2], dim)
            reach1 = depth * math.sqrt(length1)   # depth, in units of the projection
            reach2 = depth * math.sqrt(length2)
            for i in range(n_owned):
                d0 = _dot_from(pos_start, i, starts_then[w], normals[w], dim)
                if d0 < -depth:
                    continue
                along1 = _dot_from(pos, i, starts[w], edges[w, 0], dim)
                along2 = _dot_from(pos, i, starts[w], edges[w, e2], dim) if dim == 3 else 0.0
                d = _dot_from(pos, i, starts[w], normals[w], dim)
                within = along1 >= 0.0 and along1 <= length1
                if dim == 3:
                    within = within and along2 >= 0.0 and along2 <= length2
                if within and d < best:
                    best = d
                    best_i = i
                    best_w = w
                if d < -depth:
                    # where the path meets the moved wall, as projections on its edges
                    s = (d0 + depth) / (d0 - d)
                    a0 = _dot_from(pos_start, i, starts_then[w], edges[w, 0], dim)
                    at = a0 + s * (along1 - a0)
                    met = (at >= -reach1 * closed[w, 0, 0]
                           and at <= length1 + reach1 * closed[w, 0, 1])
                    if dim == 3:
                        a0 = _dot_from(pos_start, i, starts_then[w], edges[w, e2], dim)
                        at = a0 + s * (along2 - a0)
                        met = met and (at >= -reach2 * closed[w, 1, 0]
                                       and at <= length2 + reach2 * closed[w, 1, 1])
                    if met and -d > crossed:
                        crossed = -d
                        cross_i = i
                        cross_w = w
        return best, best_i, best_w, crossed, cross_i, cross_w

    return wall_passage_in_d


wall_passage = by_dimension(wall_passage, lambda *args: args[2].shape[1])


@jit
def _dot(a, b, dim):
    """a . b in D = ``dim``, summed in the order of the components (a constant
    ``dim`` from the caller unrolls the loop)."""
    total = a[0] * b[0]
    for d in range(1, dim):
        total += a[d] * b[d]
    return total


@jit
def _dot_from(points, i, origin, b, dim):
    """(points[i] - origin) . b in D = ``dim``, summed in the order of the components."""
    total = (points[i, 0] - origin[0]) * b[0]
    for d in range(1, dim):
        total += (points[i, d] - origin[d]) * b[d]
    return total


@jit
def fastest_leaving(n_owned, vel, keep):
    """Index of the fastest owned particle that leaves (``keep`` False, as
    :func:`parsph.kernels.budgets.mark_leaving` set it), -1 if none."""
    best = -1.0
    best_i = -1
    for i in range(n_owned):
        if keep[i]:
            continue
        s = vel[i, 0] * vel[i, 0]
        for d in range(1, vel.shape[1]):
            s += vel[i, d] * vel[i, d]
        if s > best:
            best = s
            best_i = i
    return best_i

"""Per-step health checks of the owned fluid: the numbers the run guard acts on.

Each kernel makes one pass over the owned particles and returns the worst
offender, so the check costs a small fraction of one rate evaluation.
"""

import math

import numpy as np

from . import jit

#: What a scan found, most serious first; 0 = nothing wrong.
OK = 0
NOT_FINITE = 1
TOO_FAST = 2
DENSITY = 3


@jit
def scan_fluid(n_owned, pos, vel, rho, rho0, band, max_speed):
    """Look for the first non-finite particle, else the fastest one above
    ``max_speed``, else the largest density deviation |rho / rho0 - 1| above
    ``band``.

    Returns ``(code, index, value, largest deviation, largest speed)``; the last
    two are over all owned particles (they feed the run's summary)."""
    worst_dev = 0.0
    worst_dev_i = -1
    worst_speed = 0.0
    worst_speed_i = -1
    dim = pos.shape[1]
    for i in range(n_owned):
        r = rho[i]
        # x - x == 0 only for finite x: one test catches NaN and both infinities
        finite = r - r == 0.0
        v2 = 0.0
        for d in range(dim):
            x = pos[i, d]
            u = vel[i, d]
            finite = finite and x - x == 0.0 and u - u == 0.0
            v2 += u * u   # from 0: in 2D u^2 + v^2 as before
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


@jit
def _dot(a, i, b, j):
    """a[i] . b[j] over the last axis, summed in order."""
    total = a[i, 0] * b[j, 0]
    for d in range(1, a.shape[1]):
        total += a[i, d] * b[j, d]
    return total


@jit
def wall_passage(n_owned, pos_start, pos, starts_then, starts, edges, normals, depth):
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
    dry side within the wall (extended by ``depth`` beyond each edge, so that
    a corner is closed): ``crossed`` is how far behind the wall it ended (0
    and -1 when none)."""
    dim = pos.shape[1]
    n_edges = edges.shape[1]
    best = math.inf
    best_i = -1
    best_w = -1
    crossed = 0.0
    cross_i = -1
    cross_w = -1
    length2 = np.empty(n_edges)
    reach = np.empty(n_edges)
    r0 = np.empty((1, dim))
    r = np.empty((1, dim))
    along0 = np.empty(n_edges)
    along = np.empty(n_edges)
    for w in range(starts.shape[0]):
        tangents = edges[w]
        for e in range(n_edges):
            length2[e] = _dot(tangents, e, tangents, e)
            reach[e] = depth * math.sqrt(length2[e])   # depth, in units of the projection
        for i in range(n_owned):
            for d in range(dim):
                r0[0, d] = pos_start[i, d] - starts_then[w, d]
            d0 = _dot(r0, 0, normals, w)
            if d0 < -depth:
                continue
            for d in range(dim):
                r[0, d] = pos[i, d] - starts[w, d]
            within = True
            for e in range(n_edges):
                along[e] = _dot(r, 0, tangents, e)
                within = within and along[e] >= 0.0 and along[e] <= length2[e]
            dist = _dot(r, 0, normals, w)
            if within and dist < best:
                best = dist
                best_i = i
                best_w = w
            if dist < -depth:
                # where the path meets the moved wall, as projections on its edges
                s = (d0 + depth) / (d0 - dist)
                met = True
                for e in range(n_edges):
                    a0 = _dot(r0, 0, tangents, e)
                    at = a0 + s * (along[e] - a0)
                    met = met and at >= -reach[e] and at <= length2[e] + reach[e]
                if met and -dist > crossed:
                    crossed = -dist
                    cross_i = i
                    cross_w = w
    return best, best_i, best_w, crossed, cross_i, cross_w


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

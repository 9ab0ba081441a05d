"""Per-step health checks of the owned fluid: the numbers the run guard acts on.

Each kernel makes one pass over the owned particles and returns the worst
offender, so the check costs a small fraction of one rate evaluation.
"""

import math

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
    for i in range(n_owned):
        x = pos[i, 0]
        y = pos[i, 1]
        u = vel[i, 0]
        v = vel[i, 1]
        r = rho[i]
        # x - x == 0 only for finite x: one test catches NaN and both infinities
        if not (x - x == 0.0 and y - y == 0.0 and u - u == 0.0 and v - v == 0.0
                and r - r == 0.0):
            return NOT_FINITE, i, math.nan, math.nan, math.nan
        speed = math.sqrt(u * u + v * v)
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
def wall_passage(n_owned, pos_start, pos, starts_then, ends_then, starts, ends, normals,
                 depth):
    """What the owned particles did to the wall lines in one step, from
    ``pos_start`` (the walls at ``starts_then, ends_then``) to ``pos`` (the
    walls at ``starts, ends``; walls only translate).

    Only particles that started the step no deeper than ``depth`` behind a
    line count for it (water that went round a wall's end, over the top of an
    open tank's side, is behind the line but never went through it). Returns
    ``(clearance, particle, wall, crossed, crossing particle, crossing wall)``:
    the smallest signed distance to a line at the end of the step (positive
    on the water side) over those particles whose foot lies within the line's
    length (``(inf, -1, -1)`` when there is none), and the deepest of them whose path, in the wall's
    frame, crossed the line moved ``depth`` to its dry side within the line's
    length (extended by ``depth`` at both ends, so that a corner is closed):
    ``crossed`` is how far behind the line it ended (0 and -1 when none)."""
    best = math.inf
    best_i = -1
    best_w = -1
    crossed = 0.0
    cross_i = -1
    cross_w = -1
    for w in range(starts.shape[0]):
        ax = starts[w, 0]
        ay = starts[w, 1]
        bx = starts_then[w, 0]
        by = starts_then[w, 1]
        tx = ends[w, 0] - ax
        ty = ends[w, 1] - ay
        length2 = tx * tx + ty * ty
        reach = depth * math.sqrt(length2)   # depth, in units of the projection
        nx = normals[w, 0]
        ny = normals[w, 1]
        for i in range(n_owned):
            rx0 = pos_start[i, 0] - bx
            ry0 = pos_start[i, 1] - by
            d0 = rx0 * nx + ry0 * ny
            if d0 < -depth:
                continue
            rx = pos[i, 0] - ax
            ry = pos[i, 1] - ay
            along = rx * tx + ry * ty
            d = rx * nx + ry * ny
            if along >= 0.0 and along <= length2 and d < best:
                best = d
                best_i = i
                best_w = w
            if d < -depth:
                # where the path meets the moved line, as a projection on the wall
                s = (d0 + depth) / (d0 - d)
                along0 = rx0 * tx + ry0 * ty
                at = along0 + s * (along - along0)
                if at >= -reach and at <= length2 + reach and -d > crossed:
                    crossed = -d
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
        s = vel[i, 0] * vel[i, 0] + vel[i, 1] * vel[i, 1]
        if s > best:
            best = s
            best_i = i
    return best_i

"""Sums over owned particles for the mass, momentum and energy budgets."""

import numpy as np

from . import jit
from .eos import elastic_energy


@jit
def fluid_budget(n_owned, pos, vel, rho, mass, rho0, c0, gamma, gx, gy):
    """Return [mass, momentum x, momentum y, kinetic, potential (gravity), elastic]
    summed over ``[0, n_owned)``; the gravitational potential is -m g . r."""
    out = np.zeros(6)
    for i in range(n_owned):
        m = mass[i]
        ux = vel[i, 0]
        uy = vel[i, 1]
        out[0] += m
        out[1] += m * ux
        out[2] += m * uy
        out[3] += 0.5 * m * (ux * ux + uy * uy)
        out[4] -= m * (gx * pos[i, 0] + gy * pos[i, 1])
        out[5] += m * elastic_energy(rho[i], rho0, c0, gamma)
    return out


@jit
def count_outside(pos, n, x0, x1, y0, y1):
    """Number of ``pos[:n]`` outside the box [x0, x1] x [y0, y1] (NaN counts as outside)."""
    k = 0
    for i in range(n):
        x = pos[i, 0]
        y = pos[i, 1]
        if not (x >= x0 and x <= x1 and y >= y0 and y <= y1):
            k += 1
    return k


@jit
def elastic_sum(n, rho, mass, eos):
    """sum over ``[0, n)`` of m e(rho), the stored compression energy (J) of the
    Tait law (``eos``: :class:`parsph.kernels.records.Tait`)."""
    total = 0.0
    for i in range(n):
        total += mass[i] * elastic_energy(rho[i], eos.rho0, eos.c0, eos.gamma)
    return total

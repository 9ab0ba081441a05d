"""Sums over owned particles for the mass, momentum and energy budgets.

:func:`fluid_budget` returns one vector (so that the ranks' shares are summed
in one reduction); its entries are named here, and :func:`fluid_totals` turns
the summed vector into named quantities: no caller reads it by position.
"""

import numpy as np

from . import jit
from .eos import elastic_energy

#: the entries of :func:`fluid_budget`'s vector: mass (kg), momentum x and y
#: (kg m/s), kinetic, gravitational potential and elastic energy (J)
FLUID_MASS, MOMENTUM_X, MOMENTUM_Y, KINETIC, POTENTIAL, ELASTIC = range(6)
WIDTH = 6


@jit
def fluid_budget(n_owned, pos, vel, rho, mass, rho0, c0, gamma, gx, gy):
    """Return the vector (FLUID_MASS, MOMENTUM_X, MOMENTUM_Y, KINETIC, POTENTIAL,
    ELASTIC) summed over ``[0, n_owned)``; the gravitational potential is
    -m g . r."""
    out = np.zeros(WIDTH)
    for i in range(n_owned):
        m = mass[i]
        ux = vel[i, 0]
        uy = vel[i, 1]
        out[FLUID_MASS] += m
        out[MOMENTUM_X] += m * ux
        out[MOMENTUM_Y] += m * uy
        out[KINETIC] += 0.5 * m * (ux * ux + uy * uy)
        out[POTENTIAL] -= m * (gx * pos[i, 0] + gy * pos[i, 1])
        out[ELASTIC] += m * elastic_energy(rho[i], rho0, c0, gamma)
    return out


def fluid_totals(summed) -> dict:
    """The named quantities of a (summed) :func:`fluid_budget` vector:
    ``fluid_mass``, ``momentum`` (a view of the x and y entries),
    ``kinetic_energy``, ``potential_energy``, ``elastic_energy``."""
    return {"fluid_mass": summed[FLUID_MASS], "momentum": summed[MOMENTUM_X:MOMENTUM_Y + 1],
            "kinetic_energy": summed[KINETIC], "potential_energy": summed[POTENTIAL],
            "elastic_energy": summed[ELASTIC]}


@jit
def mark_leaving(n, pos, vel, rho, x0, x1, y0, y1, keep):
    """Set ``keep[i]`` False for each of ``[0, n)`` that leaves the run: outside
    the box [x0, x1] x [y0, y1], or with a non-finite position, velocity or
    density (a particle that has blown up, in a run without the guard, would
    poison its neighbours' sums at the next step). Returns how many leave."""
    k = 0
    for i in range(n):
        x = pos[i, 0]
        y = pos[i, 1]
        u = vel[i, 0]
        v = vel[i, 1]
        # NaN fails every comparison; x - x == 0 only for finite x
        inside = x >= x0 and x <= x1 and y >= y0 and y <= y1
        finite = u - u == 0.0 and v - v == 0.0 and rho[i] - rho[i] == 0.0
        keep[i] = inside and finite
        if not keep[i]:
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

"""Sums over owned particles for the mass, momentum and energy budgets.

:func:`fluid_budget` returns one vector (so that the ranks' shares are summed
in one reduction); its entries are named here, and :func:`fluid_totals` turns
the summed vector into named quantities: no caller reads it by position.
"""

import numpy as np

from . import by_dimension, jit
from .eos import elastic_energy

#: the entries of :func:`fluid_budget`'s vector: mass (kg), kinetic,
#: gravitational potential and elastic energy (J), then the D components of
#: the momentum (kg m/s) from MOMENTUM on
FLUID_MASS, KINETIC, POTENTIAL, ELASTIC, MOMENTUM = range(5)


def width(dim: int) -> int:
    """Entries of :func:`fluid_budget`'s vector in D dimensions."""
    return MOMENTUM + dim


@jit
def fluid_budget(n_owned, pos, vel, rho, mass, rho0, c0, gamma, g):
    """Return the vector (FLUID_MASS, KINETIC, POTENTIAL, ELASTIC, MOMENTUM...)
    summed over ``[0, n_owned)``; the gravitational potential is -m g . r
    (``g`` the gravity vector, D values)."""
    dim = pos.shape[1]
    out = np.zeros(MOMENTUM + dim)
    for i in range(n_owned):
        m = mass[i]
        out[FLUID_MASS] += m
        v2 = vel[i, 0] * vel[i, 0]
        g_dot_r = g[0] * pos[i, 0]
        for d in range(1, dim):
            v2 += vel[i, d] * vel[i, d]
            g_dot_r += g[d] * pos[i, d]
        for d in range(dim):
            out[MOMENTUM + d] += m * vel[i, d]
        out[KINETIC] += 0.5 * m * v2
        out[POTENTIAL] -= m * g_dot_r
        out[ELASTIC] += m * elastic_energy(rho[i], rho0, c0, gamma)
    return out


def fluid_totals(summed) -> dict:
    """The named quantities of a (summed) :func:`fluid_budget` vector:
    ``fluid_mass``, ``momentum`` (a view of its D components),
    ``kinetic_energy``, ``potential_energy``, ``elastic_energy``."""
    return {"fluid_mass": summed[FLUID_MASS], "momentum": summed[MOMENTUM:],
            "kinetic_energy": summed[KINETIC], "potential_energy": summed[POTENTIAL],
            "elastic_energy": summed[ELASTIC]}


def mark_leaving(dim):
    """Set ``keep[i]`` False for each of ``[0, n)`` that leaves the run: outside
    the box from ``lo`` to ``hi`` (D values each), or with a non-finite
    position, velocity or density (a particle that has blown up, in a run
    without the guard, would poison its neighbours' sums at the next step).
    Returns how many leave. Compiled per D (:func:`parsph.kernels.by_dimension`)."""

    @jit
    def mark_leaving_in_d(n, pos, vel, rho, lo, hi, keep):
        k = 0
        for i in range(n):
            # NaN fails every comparison; x - x == 0 only for finite x
            inside = True
            finite = rho[i] - rho[i] == 0.0
            for d in range(dim):
                x = pos[i, d]
                u = vel[i, d]
                inside = inside and x >= lo[d] and x <= hi[d]
                finite = finite and u - u == 0.0
            keep[i] = inside and finite
            if not keep[i]:
                k += 1
        return k

    return mark_leaving_in_d


mark_leaving = by_dimension(mark_leaving, lambda *args: args[1].shape[1])


@jit
def elastic_sum(n, rho, mass, eos):
    """sum over ``[0, n)`` of m e(rho), the stored compression energy (J) of the
    Tait law (``eos``: :class:`parsph.kernels.records.Tait`)."""
    total = 0.0
    for i in range(n):
        total += mass[i] * elastic_energy(rho[i], eos.rho0, eos.c0, eos.gamma)
    return total

"""Lennard-Jones penalty force of boundary particles on fluid particles.

Seed paper, section 2.2.3 (after Monaghan 1994): a boundary particle b acts on
a fluid particle i closer than r0 with a force per unit mass

    f(r) = D [ (r0 / r)^p1 - (r0 / r)^p2 ] r / r^2,   r < r0,   0 beyond,

r pointing from b to i. Its potential, zero at r0, is

    U(r) = D [ ((r0 / r)^p1 - 1) / p1 - ((r0 / r)^p2 - 1) / p2 ].

The wall particles near each fluid particle come from a Verlet list
(:mod:`parsph.kernels.neighbours`) built with radius r0 plus a skin; ``lj`` is
a :class:`parsph.kernels.records.LennardJones` (D, r0, p1, p2).
"""

import math

import numpy as np

from ...kernels import jit, jit_parallel, prange
from ...kernels.eos import power


@jit_parallel
def wall_forces(n_owned, pos, wall_pos, count, table, lj, acc):
    """Add the Lennard-Jones force of every listed wall particle within ``r0``
    to ``acc[:n_owned]``. Writes owned fluid entries only."""
    strength, r0, p1, p2 = lj.strength, lj.r0, lj.p1, lj.p2
    r02 = r0 * r0
    three = pos.shape[1] == 3
    for i in prange(n_owned):
        if count[i] == 0:
            continue
        xi = pos[i, 0]
        yi = pos[i, 1]
        zi = pos[i, 2] if three else 0.0
        fx = 0.0
        fy = 0.0
        fz = 0.0
        for a in range(count[i]):
            b = table[i, a]
            dx = xi - wall_pos[b, 0]
            dy = yi - wall_pos[b, 1]
            r2 = dx * dx + dy * dy
            dz = 0.0
            if three:
                dz = zi - wall_pos[b, 2]
                r2 += dz * dz
            if r2 >= r02 or r2 == 0.0:
                continue
            s = r0 / math.sqrt(r2)
            f = strength * (power(s, p1) - power(s, p2)) / r2
            fx += f * dx
            fy += f * dy
            fz += f * dz
        acc[i, 0] += fx
        acc[i, 1] += fy
        if three:
            acc[i, 2] += fz


@jit
def wall_potential(n_owned, pos, wall_pos, count, table, lj):
    """Lennard-Jones potential energy per unit mass of each owned fluid
    particle, summed over the listed wall particles within ``r0``."""
    strength, r0, p1, p2 = lj.strength, lj.r0, lj.p1, lj.p2
    r02 = r0 * r0
    out = np.zeros(n_owned)
    for i in range(n_owned):
        u = 0.0
        for a in range(count[i]):
            b = table[i, a]
            r2 = (pos[i, 0] - wall_pos[b, 0]) ** 2
            for d in range(1, pos.shape[1]):
                r2 += (pos[i, d] - wall_pos[b, d]) ** 2
            if r2 >= r02 or r2 == 0.0:
                continue
            s = r0 / math.sqrt(r2)
            u += strength * ((power(s, p1) - 1.0) / p1 - (power(s, p2) - 1.0) / p2)
        out[i] = u
    return out

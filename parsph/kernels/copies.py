"""Rows of the values a halo refresh sends: position, velocity and density.

A refresh (:mod:`parsph.parallel.halo`) sends, for the particles near a slab
edge, the values that change during a step; these two loops put them into a
message buffer and take them out again into the halo slots, without the
temporaries that indexing and stacking would make at every step.
"""

from . import jit

#: columns of a refresh row: x, y, vx, vy, rho
REFRESH_WIDTH = 5


@jit
def gather_refresh(index, pos, vel, rho, out):
    """``out[k] = (x, y, vx, vy, rho)`` of particle ``index[k]``."""
    for k in range(len(index)):
        i = index[k]
        out[k, 0] = pos[i, 0]
        out[k, 1] = pos[i, 1]
        out[k, 2] = vel[i, 0]
        out[k, 3] = vel[i, 1]
        out[k, 4] = rho[i]


@jit
def scatter_refresh(rows, start, pos, vel, rho):
    """Row k of ``rows`` into entry ``start + k``."""
    for k in range(rows.shape[0]):
        i = start + k
        pos[i, 0] = rows[k, 0]
        pos[i, 1] = rows[k, 1]
        vel[i, 0] = rows[k, 2]
        vel[i, 1] = rows[k, 3]
        rho[i] = rows[k, 4]

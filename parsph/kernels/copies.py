"""Rows of the values a halo refresh sends: position, velocity and density.

A refresh (:mod:`parsph.parallel.halo`) sends, for the particles near a slab
edge, the values that change during a step (the fields of
:func:`parsph.fields.refreshed`, in that order: position (D), velocity (D),
density; :func:`parsph.fields.refresh_width` = 2 D + 1 doubles); these two
loops put them into a message buffer and take them out again into the halo
slots, without the temporaries that indexing and stacking would make at
every step. D is the positions' second dimension.
"""

from . import jit


@jit
def gather_refresh(index, pos, vel, rho, out):
    """``out[k] = (position, velocity, density)`` of particle ``index[k]``."""
    dim = pos.shape[1]
    for k in range(len(index)):
        i = index[k]
        for d in range(dim):
            out[k, d] = pos[i, d]
            out[k, dim + d] = vel[i, d]
        out[k, 2 * dim] = rho[i]


@jit
def scatter_refresh(rows, start, pos, vel, rho):
    """Row k of ``rows`` into entry ``start + k``."""
    dim = pos.shape[1]
    for k in range(rows.shape[0]):
        i = start + k
        for d in range(dim):
            pos[i, d] = rows[k, d]
            vel[i, d] = rows[k, dim + d]
        rho[i] = rows[k, 2 * dim]

"""Connected groups of particles: union-find over pairs closer than a radius.

Used to tell the bulk of the water from detached spray (a particle belongs to
the bulk when a chain of neighbours, each closer than the radius to the next,
links it to the largest group).
"""

import numpy as np

from . import jit
from .cells import _distance2, cell_range


@jit
def _root(parent, i):
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


@jit
def cluster_labels(pos, n, grid, radius):
    """Label of each particle's group (the smallest index in the group); ``grid``
    (:class:`parsph.kernels.records.Grid`) bins ``pos[:n]``."""
    cell_start, cell_items = grid.start, grid.items
    origin, inv_cell, lo, shape = grid.origin, grid.inv_cell, grid.lo, grid.shape
    dim = pos.shape[1]
    nx = shape[0]
    ny = shape[1]
    parent = np.arange(n)
    r2max = radius * radius
    for i in range(n):
        xlo, xhi = cell_range(pos[i, 0], origin[0], inv_cell, lo[0], nx)
        ylo, yhi = cell_range(pos[i, 1], origin[1], inv_cell, lo[1], ny)
        zlo, zhi = (cell_range(pos[i, dim - 1], origin[dim - 1], inv_cell, lo[dim - 1],
                                       shape[dim - 1]) if dim == 3
                    else (0, 1))
        for cz in range(zlo, zhi):
            for cy in range(ylo, yhi):
                for cx in range(xlo, xhi):
                    c = (cz * ny + cy) * nx + cx
                    for a in range(cell_start[c], cell_start[c + 1]):
                        j = cell_items[a]
                        if j <= i:
                            continue
                        if _distance2(pos, i, pos, j) < r2max:
                            ri = _root(parent, i)
                            rj = _root(parent, j)
                            if ri != rj:
                                if ri < rj:
                                    parent[rj] = ri
                                else:
                                    parent[ri] = rj
    labels = np.empty(n, dtype=np.int64)
    for i in range(n):
        labels[i] = _root(parent, i)
    return labels

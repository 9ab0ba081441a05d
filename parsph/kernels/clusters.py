"""Connected groups of particles: union-find over pairs closer than a radius.

Used to tell the bulk of the water from detached spray (a particle belongs to
the bulk when a chain of neighbours, each closer than the radius to the next,
links it to the largest group).
"""

import numpy as np

from . import jit
from .cells import cell_range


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
    ox, oy, inv_cell = grid.ox, grid.oy, grid.inv_cell
    kx0, ky0, nx, ny = grid.kx0, grid.ky0, grid.nx, grid.ny
    parent = np.arange(n)
    r2max = radius * radius
    for i in range(n):
        xi = pos[i, 0]
        yi = pos[i, 1]
        xlo, xhi = cell_range(xi, ox, inv_cell, kx0, nx)
        ylo, yhi = cell_range(yi, oy, inv_cell, ky0, ny)
        for cy in range(ylo, yhi):
            for cx in range(xlo, xhi):
                c = cy * nx + cx
                for a in range(cell_start[c], cell_start[c + 1]):
                    j = cell_items[a]
                    if j <= i:
                        continue
                    dx = xi - pos[j, 0]
                    dy = yi - pos[j, 1]
                    if dx * dx + dy * dy < r2max:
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

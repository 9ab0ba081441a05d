"""Cell linked list for fixed-radius neighbour search.

Particles are binned into square cells of side ``cell_size`` (at least the
search radius), so every neighbour of a particle lies in the 3 x 3 block of
cells around its own. Cells belong to one lattice anchored at a fixed origin
for the whole run (the corner of the domain): cell (kx, ky) holds the points
with floor((x - ox) / cell_size) = kx, floor((y - oy) / cell_size) = ky, on
every rank alike. A grid covers the cells from (kx0, ky0), nx by ny of them,
numbered row by row, so the cells kx_lo..kx_hi of one row are one contiguous
run of ``cell_items``. Inside a cell the particles are ordered by global id:
the order in which neighbours are visited then depends only on where the
particles are, not on where they sit in the arrays or on which rank.
"""

import math

import numpy as np

from . import jit


@jit
def cell_index(coord, origin, inv_cell):
    """Lattice index floor((coord - origin) / cell_size) along one axis."""
    return int(math.floor((coord - origin) * inv_cell))


@jit
def grid_shape(pos, n, ox, oy, inv_cell):
    """First lattice cell and cell counts ``(kx0, ky0, nx, ny)`` covering ``pos[:n]``."""
    if n == 0:
        return 0, 0, 1, 1
    kx0 = kx1 = cell_index(pos[0, 0], ox, inv_cell)
    ky0 = ky1 = cell_index(pos[0, 1], oy, inv_cell)
    for i in range(1, n):
        kx = cell_index(pos[i, 0], ox, inv_cell)
        ky = cell_index(pos[i, 1], oy, inv_cell)
        kx0 = min(kx0, kx)
        kx1 = max(kx1, kx)
        ky0 = min(ky0, ky)
        ky1 = max(ky1, ky)
    return kx0, ky0, kx1 - kx0 + 1, ky1 - ky0 + 1


@jit
def build_cells(pos, n, ids, ox, oy, inv_cell, kx0, ky0, nx, ny):
    """Counting sort of ``pos[:n]`` into the grid; returns ``(cell_start, cell_items)``,
    items ascending by ``ids`` inside each cell."""
    ncell = nx * ny
    cell_of = np.empty(n, dtype=np.int64)
    counts = np.zeros(ncell + 1, dtype=np.int64)
    for i in range(n):
        cx = min(max(cell_index(pos[i, 0], ox, inv_cell) - kx0, 0), nx - 1)
        cy = min(max(cell_index(pos[i, 1], oy, inv_cell) - ky0, 0), ny - 1)
        c = cy * nx + cx
        cell_of[i] = c
        counts[c + 1] += 1
    for c in range(ncell):
        counts[c + 1] += counts[c]
    cell_start = counts.copy()
    fill = counts[:ncell].copy()
    items = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = cell_of[i]
        items[fill[c]] = i
        fill[c] += 1
    # insertion sort by id inside each cell: a cell holds a handful of particles
    for c in range(ncell):
        lo = cell_start[c]
        for a in range(lo + 1, cell_start[c + 1]):
            item = items[a]
            key = ids[item]
            b = a - 1
            while b >= lo and ids[items[b]] > key:
                items[b + 1] = items[b]
                b -= 1
            items[b + 1] = item
    return cell_start, items


@jit
def cell_range(coord, origin, inv_cell, k0, ncells):
    """First and one-past-last grid cell of the 3-cell block around ``coord``
    along one axis, clipped to the grid (empty when entirely outside it)."""
    return block_span(cell_index(coord, origin, inv_cell) - k0, ncells)


@jit
def block_span(c, ncells):
    """First and one-past-last grid cell of the 3-cell block around grid cell
    ``c`` (which may lie outside the grid) along one axis, clipped to the grid."""
    return max(c - 1, 0), min(c + 2, ncells)


@jit
def neighbours_bruteforce(pos_a, n_a, pos_b, n_b, radius):
    """Reference O(N^2) search: pairs (i < n_a, j < n_b) with |r_i - r_j| < radius,
    as an (M, 2) array in lexicographic order. Kept to test the fast search against."""
    r2max = radius * radius
    count = 0
    for i in range(n_a):
        for j in range(n_b):
            dx = pos_a[i, 0] - pos_b[j, 0]
            dy = pos_a[i, 1] - pos_b[j, 1]
            if dx * dx + dy * dy < r2max:
                count += 1
    out = np.empty((count, 2), dtype=np.int64)
    k = 0
    for i in range(n_a):
        for j in range(n_b):
            dx = pos_a[i, 0] - pos_b[j, 0]
            dy = pos_a[i, 1] - pos_b[j, 1]
            if dx * dx + dy * dy < r2max:
                out[k, 0] = i
                out[k, 1] = j
                k += 1
    return out

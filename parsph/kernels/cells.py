"""Cell linked list for fixed-radius neighbour search.

Particles are binned into square (cubic, in 3D) cells of side ``cell_size``
(at least the search radius), so every neighbour of a particle lies in the
3 x 3 (x 3) block of cells around its own. Cells belong to one lattice
anchored at a fixed origin for the whole run (the corner of the domain): cell
(kx, ky[, kz]) holds the points with floor((x - ox) / cell_size) = kx, and so
on along each axis, on every rank alike. A grid covers the cells from ``lo``,
``shape`` of them per axis, numbered x fastest, then y, then z, so the cells
kx_lo..kx_hi of one row are one contiguous run of ``cell_items``. Inside a cell the particles are ordered by global id:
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
def grid_shape(pos, n, origin, inv_cell, lo, shape):
    """First lattice cell ``lo`` and cell counts ``shape`` per axis (arrays of D,
    written) covering ``pos[:n]``; ``origin`` the lattice's (D values)."""
    dim = pos.shape[1]
    if n == 0:
        lo[:] = 0
        shape[:] = 1
        return
    for d in range(dim):
        k0 = k1 = cell_index(pos[0, d], origin[d], inv_cell)
        for i in range(1, n):
            k = cell_index(pos[i, d], origin[d], inv_cell)
            k0 = min(k0, k)
            k1 = max(k1, k)
        lo[d] = k0
        shape[d] = k1 - k0 + 1


@jit
def cell_number(pos, i, origin, inv_cell, lo, shape):
    """The grid cell that holds point ``pos[i]`` (clipped to the grid), numbered
    x fastest, then y, then z: ``(cz ny + cy) nx + cx``."""
    c = 0
    for d in range(pos.shape[1] - 1, -1, -1):
        k = min(max(cell_index(pos[i, d], origin[d], inv_cell) - lo[d], 0), shape[d] - 1)
        c = c * shape[d] + k
    return c


@jit
def build_cells(pos, n, ids, origin, inv_cell, lo, shape):
    """Counting sort of ``pos[:n]`` into the grid (``lo``, ``shape``: per axis,
    as :func:`grid_shape` gives them); returns ``(cell_start, cell_items)``,
    items ascending by ``ids`` inside each cell."""
    ncell = 1
    for d in range(pos.shape[1]):
        ncell *= shape[d]
    cell_of = np.empty(n, dtype=np.int64)
    counts = np.zeros(ncell + 1, dtype=np.int64)
    for i in range(n):
        c = cell_number(pos, i, origin, inv_cell, lo, shape)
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
    as an (M, 2) array in lexicographic order, in any D. Kept to test the fast
    search against."""
    r2max = radius * radius
    count = 0
    for i in range(n_a):
        for j in range(n_b):
            if _distance2(pos_a, i, pos_b, j) < r2max:
                count += 1
    out = np.empty((count, 2), dtype=np.int64)
    k = 0
    for i in range(n_a):
        for j in range(n_b):
            if _distance2(pos_a, i, pos_b, j) < r2max:
                out[k, 0] = i
                out[k, 1] = j
                k += 1
    return out


@jit
def _distance2(pos_a, i, pos_b, j):
    r2 = 0.0
    for d in range(pos_a.shape[1]):
        r2 += (pos_a[i, d] - pos_b[j, d]) ** 2
    return r2


@jit
def keep_apart(points, tol, keep):
    """``keep[k]`` (written) true for the points kept when, in order, a point
    closer than ``tol`` to a point kept before it is dropped: the wall
    particles that two walls place at their shared edge or corner count once.

    Kept points are chained per cell of a grid of cells no narrower than
    ``tol``, so the kept points near one lie in the 3^D cells around its own;
    the cells are widened until there are at most four per point (wall
    particles lie on surfaces: most cells are empty)."""
    n, dim = points.shape
    keep[:] = False
    if n == 0:
        return
    lower = np.empty(dim)
    extent = np.empty(dim)
    for d in range(dim):
        lower[d] = points[:, d].min()
        extent[d] = points[:, d].max() - lower[d]
    cell = tol
    while True:
        cells = 1.0
        for d in range(dim):
            cells *= math.floor(extent[d] / cell) + 1.0
        if cells <= 4.0 * n + 64.0:
            break
        cell *= 1.5
    shape = np.empty(dim, dtype=np.int64)
    for d in range(dim):
        shape[d] = int(math.floor(extent[d] / cell)) + 1
    head = np.full(int(cells), -1, dtype=np.int64)
    chain = np.full(n, -1, dtype=np.int64)
    key = np.empty(dim, dtype=np.int64)
    tol2 = tol * tol
    for k in range(n):
        for d in range(dim):
            key[d] = min(int(math.floor((points[k, d] - lower[d]) / cell)), shape[d] - 1)
        near = False
        for offset in range(3 ** dim):
            c = 0
            inside = True
            code = offset
            for d in range(dim - 1, -1, -1):
                kd = key[d] + (code % 3) - 1
                code //= 3
                if kd < 0 or kd >= shape[d]:
                    inside = False
                c = c * shape[d] + kd
            if not inside:
                continue
            j = head[c]
            while j >= 0:
                if _distance2(points, k, points, j) < tol2:
                    near = True
                    break
                j = chain[j]
            if near:
                break
        if not near:
            keep[k] = True
            c = 0
            for d in range(dim - 1, -1, -1):
                c = c * shape[d] + key[d]
            chain[k] = head[c]
            head[c] = k

"""Verlet neighbour lists, built through the cell list and kept for several steps.

A list holds, for each query particle, every source particle within
``radius = interaction radius + skin`` at build time. While no particle has
moved more than half the skin since then (or, all alike, from where a common
displacement took the build's positions), every pair now closer than the
interaction radius is still in the list, so the list can be reused; listed
pairs further apart than the interaction radius add nothing to the rates.

Rows are stored in a fixed-width table ``table[i, :count[i]]``. The sources
of a row come in cell order, and by global id within a cell (see
:mod:`parsph.kernels.cells`), so the order of every sum over neighbours is a
function of the particles' positions at build time only.
"""

import numpy as np

from . import jit, jit_parallel, prange
from .cells import block_span, cell_index


#: query particles per block of the parallel loop (each block has its own
#: candidate buffer)
BLOCK = 64


@jit_parallel
def build_lists(pos_q, n_q, ids_q, pos_s, ids_s, grid, radius, skip_same_id, count, table):
    """Fill ``count[:n_q]`` and ``table[:n_q]`` with the sources (indices into
    ``pos_s``, binned in ``grid``, a :class:`parsph.kernels.records.Grid`)
    within ``radius`` of each query particle; with ``skip_same_id`` a
    particle is not its own neighbour. ``count[i]`` is the true number found:
    where it exceeds the table's width the row was cut, and the caller must
    build again with a wider table.

    The candidates of a query are the sources of the 3 x 3 block of cells
    around its cell, row by row. Queries in the same cell share them, and a
    rebuild puts the owned fluid in cell order, so consecutive queries mostly
    do: the candidates are copied once per run of such queries into
    contiguous buffers, each query's distance tests run over those in one
    pass without branches (the compiler spreads it over SIMD lanes), and a
    second pass writes the kept ones. Sloshing tank at dx = 2.5 mm, 24 000
    particles, one core: 2.5 ms against 6.2 ms reading the candidates from
    the cells for every query; the same rows."""
    r2max = radius * radius
    width = table.shape[1]
    not_same = not skip_same_id
    cell_start, cell_items = grid.start, grid.items
    ox, oy, inv_cell = grid.ox, grid.oy, grid.inv_cell
    kx0, ky0, nx, ny = grid.kx0, grid.ky0, grid.nx, grid.ny
    fullest = 0
    for c in range(nx * ny):
        fullest = max(fullest, cell_start[c + 1] - cell_start[c])
    capacity = 9 * fullest   # candidates of any block of 3 x 3 cells
    n_blocks = (n_q + BLOCK - 1) // BLOCK
    for b in prange(n_blocks):
        cand_x = np.empty(capacity)
        cand_y = np.empty(capacity)
        cand_j = np.empty(capacity, dtype=np.int64)
        cand_id = np.empty(capacity, dtype=ids_s.dtype)
        kept = np.empty(capacity, dtype=np.int64)
        m = 0
        block_cx = block_cy = 0
        for i in range(b * BLOCK, min((b + 1) * BLOCK, n_q)):
            xi = pos_q[i, 0]
            yi = pos_q[i, 1]
            own = ids_q[i]
            cx = cell_index(xi, ox, inv_cell) - kx0
            cy = cell_index(yi, oy, inv_cell) - ky0
            if i == b * BLOCK or cx != block_cx or cy != block_cy:
                block_cx = cx
                block_cy = cy
                xlo, xhi = block_span(cx, nx)
                ylo, yhi = block_span(cy, ny)
                if xlo >= xhi:
                    # the query is left or right of the grid: its row span below would
                    # index outside this row (or outside the array)
                    ylo = yhi
                m = 0
                for row in range(ylo, yhi):
                    for a in range(cell_start[row * nx + xlo], cell_start[row * nx + xhi]):
                        j = cell_items[a]
                        cand_x[m] = pos_s[j, 0]
                        cand_y[m] = pos_s[j, 1]
                        cand_j[m] = j
                        cand_id[m] = ids_s[j]
                        m += 1
            for a in range(m):
                dx = xi - cand_x[a]
                dy = yi - cand_y[a]
                kept[a] = (dx * dx + dy * dy < r2max) & ((cand_id[a] != own) | not_same)
            k = 0
            for a in range(m):
                # every candidate written into the next free slot, the slot
                # taken only if it is kept (no branch on a coin toss)
                if k < width:
                    table[i, k] = cand_j[a]
                k += kept[a]
            count[i] = k


#: the entries of :func:`displacement_measures`' ``out``
DISPLACED, SPEED, FRAME_DISPLACED, FRAME_SPEED = range(4)
MEASURES_WIDTH = 4


@jit
def displacement_measures(pos, pos_ref, vel, n, shift_x, shift_y, frame_vx, frame_vy, out):
    """Raise ``out`` to the largest, over i < n, of: [DISPLACED] the squared
    displacement of ``pos[i]`` from ``pos_ref[i]``, [SPEED] the squared speed
    ``vel[i]``, and [FRAME_DISPLACED], [FRAME_SPEED] the same relative to a frame
    that moved by ``shift`` and moves at ``frame_v`` (with both 0, equal to the
    first two bit for bit)."""
    d0 = out[0]
    v0 = out[1]
    d1 = out[2]
    v1 = out[3]
    for i in range(n):
        dx = pos[i, 0] - pos_ref[i, 0]
        dy = pos[i, 1] - pos_ref[i, 1]
        d0 = max(d0, dx * dx + dy * dy)
        ux = vel[i, 0]
        uy = vel[i, 1]
        v0 = max(v0, ux * ux + uy * uy)
        dx -= shift_x
        dy -= shift_y
        d1 = max(d1, dx * dx + dy * dy)
        ux -= frame_vx
        uy -= frame_vy
        v1 = max(v1, ux * ux + uy * uy)
    out[0] = d0
    out[1] = v0
    out[2] = d1
    out[3] = v1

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

from . import by_dimension, jit, jit_parallel, prange
from .cells import block_span, cell_index


#: query particles per block of the parallel loop (each block has its own
#: candidate buffer)
BLOCK = 64


def build_lists(dim):
    """Fill ``count[:n_q]`` and ``table[:n_q]`` with the sources (indices into
    ``pos_s``, binned in ``grid``, a :class:`parsph.kernels.records.Grid`)
    within ``radius`` of each query particle; with ``skip_same_id`` a
    particle is not its own neighbour. ``count[i]`` is the true number found:
    where it exceeds the table's width the row was cut, and the caller must
    build again with a wider table.

    The candidates of a query are the sources of the 3 x 3 (x 3) block of
    cells around its cell, row by row (plane by plane); D is the length of
    ``grid.origin``. Queries in the same cell share them, and a
    rebuild puts the owned fluid in cell order, so consecutive queries mostly
    do: the candidates are copied once per run of such queries into
    contiguous buffers, each query's distance tests run over those in one
    pass without branches (the compiler spreads it over SIMD lanes), and a
    second pass writes the kept ones. Sloshing tank at dx = 2.5 mm, 24 000
    particles, one core: 2.5 ms against 6.2 ms reading the candidates from
    the cells for every query; the same rows.

    Compiled per D (:func:`parsph.kernels.by_dimension`): the z work exists only
    in the 3D code.
    """

    @jit_parallel
    def build_lists_in_d(pos_q, n_q, ids_q, pos_s, ids_s, grid, radius, skip_same_id, count,
                         table):
        r2max = radius * radius
        width = table.shape[1]
        not_same = not skip_same_id
        cell_start, cell_items = grid.start, grid.items
        inv_cell = grid.inv_cell
        ox, oy = grid.origin[0], grid.origin[1]
        kx0, ky0 = grid.lo[0], grid.lo[1]
        nx, ny = grid.shape[0], grid.shape[1]
        oz = grid.origin[dim - 1] if dim == 3 else 0.0
        kz0 = grid.lo[dim - 1] if dim == 3 else 0
        nz = grid.shape[dim - 1] if dim == 3 else 1
        fullest = 0
        for c in range(nx * ny * nz):
            fullest = max(fullest, cell_start[c + 1] - cell_start[c])
        # candidates of any block of 3 x 3 (x 3) cells
        capacity = (27 if dim == 3 else 9) * fullest
        n_blocks = (n_q + BLOCK - 1) // BLOCK
        for b in prange(n_blocks):
            cand_x = np.empty(capacity)
            cand_y = np.empty(capacity)
            cand_z = np.empty(capacity if dim == 3 else 0)
            cand_j = np.empty(capacity, dtype=np.int64)
            cand_id = np.empty(capacity, dtype=ids_s.dtype)
            kept = np.empty(capacity, dtype=np.int64)
            m = 0
            block_cx = block_cy = block_cz = 0
            for i in range(b * BLOCK, min((b + 1) * BLOCK, n_q)):
                xi = pos_q[i, 0]
                yi = pos_q[i, 1]
                zi = pos_q[i, dim - 1] if dim == 3 else 0.0
                own = ids_q[i]
                cx = cell_index(xi, ox, inv_cell) - kx0
                cy = cell_index(yi, oy, inv_cell) - ky0
                cz = cell_index(zi, oz, inv_cell) - kz0 if dim == 3 else 0
                if i == b * BLOCK or cx != block_cx or cy != block_cy or cz != block_cz:
                    block_cx = cx
                    block_cy = cy
                    block_cz = cz
                    xlo, xhi = block_span(cx, nx)
                    ylo, yhi = block_span(cy, ny)
                    zlo, zhi = block_span(cz, nz) if dim == 3 else (0, 1)
                    if xlo >= xhi:
                        # the query is left or right of the grid: its row span below would
                        # index outside this row (or outside the array)
                        ylo = yhi
                    m = 0
                    for plane in range(zlo, zhi):
                        for row in range(plane * ny + ylo, plane * ny + yhi):
                            for a in range(cell_start[row * nx + xlo], cell_start[row * nx + xhi]):
                                j = cell_items[a]
                                cand_x[m] = pos_s[j, 0]
                                cand_y[m] = pos_s[j, 1]
                                if dim == 3:
                                    cand_z[m] = pos_s[j, 2]
                                cand_j[m] = j
                                cand_id[m] = ids_s[j]
                                m += 1
                for a in range(m):
                    dx = xi - cand_x[a]
                    dy = yi - cand_y[a]
                    r2 = dx * dx + dy * dy
                    if dim == 3:
                        dz = zi - cand_z[a]
                        r2 += dz * dz
                    kept[a] = (r2 < r2max) & ((cand_id[a] != own) | not_same)
                k = 0
                for a in range(m):
                    # every candidate written into the next free slot, the slot
                    # taken only if it is kept (no branch on a coin toss)
                    if k < width:
                        table[i, k] = cand_j[a]
                    k += kept[a]
                count[i] = k

    return build_lists_in_d


build_lists = by_dimension(build_lists, lambda *args: len(args[5].origin))


@jit
def listed_among(n, count, table, chosen, count_out, table_out):
    """The rows of a list (``count, table``) for its first ``n`` queries, keeping
    only the sources j with ``chosen[j]``, in their order, into ``count_out``,
    ``table_out``: the pairs with one wall of a scene, for the force on it."""
    for i in range(n):
        k = 0
        for a in range(count[i]):
            j = table[i, a]
            if chosen[j]:
                table_out[i, k] = j
                k += 1
        count_out[i] = k


#: the entries of :func:`displacement_measures`' ``out``
DISPLACED, SPEED, FRAME_DISPLACED, FRAME_SPEED = range(4)
MEASURES_WIDTH = 4


def displacement_measures(dim):
    """Raise ``out`` to the largest, over i < n, of: [DISPLACED] the squared
    displacement of ``pos[i]`` from ``pos_ref[i]``, [SPEED] the squared speed
    ``vel[i]``, and [FRAME_DISPLACED], [FRAME_SPEED] the same relative to a frame
    that moved by ``shift`` and moves at ``frame_v`` (D values each; with both 0,
    equal to the first two bit for bit). Compiled per D (each square summed in
    the order of the components)."""

    @jit
    def displacement_measures_in_d(pos, pos_ref, vel, n, shift, frame_v, out):
        d0 = out[0]
        v0 = out[1]
        d1 = out[2]
        v1 = out[3]
        for i in range(n):
            dx = pos[i, 0] - pos_ref[i, 0]
            u = vel[i, 0]
            moved2 = dx * dx
            speed2 = u * u
            dx -= shift[0]
            u -= frame_v[0]
            frame_moved2 = dx * dx
            frame_speed2 = u * u
            for d in range(1, dim):
                dx = pos[i, d] - pos_ref[i, d]
                u = vel[i, d]
                moved2 += dx * dx
                speed2 += u * u
                dx -= shift[d]
                u -= frame_v[d]
                frame_moved2 += dx * dx
                frame_speed2 += u * u
            d0 = max(d0, moved2)
            v0 = max(v0, speed2)
            d1 = max(d1, frame_moved2)
            v1 = max(v1, frame_speed2)
        out[0] = d0
        out[1] = v0
        out[2] = d1
        out[3] = v1

    return displacement_measures_in_d


displacement_measures = by_dimension(displacement_measures, lambda *args: args[0].shape[1])

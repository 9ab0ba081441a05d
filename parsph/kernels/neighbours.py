"""Verlet neighbour lists, built through the cell list and kept for several steps.

A list holds, for each query particle, every source particle within
``radius = interaction radius + skin`` at build time. While no particle has
moved more than half the skin since then, every pair now closer than the
interaction radius is still in the list, so the list can be reused; the rate
kernels skip listed pairs that are further apart than the interaction radius.

Rows are stored in a fixed-width table ``table[i, :count[i]]``. The sources
of a row come in cell order, and by global id within a cell (see
:mod:`parsph.kernels.cells`), so the order of every sum over neighbours is a
function of the particles' positions at build time only.
"""

from . import jit, jit_parallel, prange
from .cells import cell_range


@jit_parallel
def build_lists(pos_q, n_q, ids_q, pos_s, ids_s, grid, radius, skip_same_id, count, table):
    """Fill ``count[:n_q]`` and ``table[:n_q]`` with the sources (indices into
    ``pos_s``, binned in ``grid``, a :class:`parsph.kernels.records.Grid`)
    within ``radius`` of each query particle; with ``skip_same_id`` a
    particle is not its own neighbour. ``count[i]`` is the true number found:
    where it exceeds the table's width the row was cut, and the caller must
    build again with a wider table."""
    r2max = radius * radius
    width = table.shape[1]
    not_same = not skip_same_id
    cell_start, cell_items = grid.start, grid.items
    ox, oy, inv_cell = grid.ox, grid.oy, grid.inv_cell
    kx0, ky0, nx, ny = grid.kx0, grid.ky0, grid.nx, grid.ny
    for i in prange(n_q):
        xi = pos_q[i, 0]
        yi = pos_q[i, 1]
        own = ids_q[i]
        k = 0
        xlo, xhi = cell_range(xi, ox, inv_cell, kx0, nx)
        ylo, yhi = cell_range(yi, oy, inv_cell, ky0, ny)
        if xlo >= xhi:
            # the query is left or right of the grid: its row span below would
            # index outside this row (or outside the array)
            ylo = yhi
        for cy in range(ylo, yhi):
            for a in range(cell_start[cy * nx + xlo], cell_start[cy * nx + xhi]):
                j = cell_items[a]
                dx = xi - pos_s[j, 0]
                dy = yi - pos_s[j, 1]
                # whether a candidate is kept is a coin toss for the branch
                # predictor: write every candidate into the next free slot (a
                # branch almost always taken), and move on only if it is kept
                if k < width:
                    table[i, k] = j
                k += (dx * dx + dy * dy < r2max) & ((ids_s[j] != own) | not_same)
        count[i] = k


@jit
def displacement_measures(pos, pos_ref, vel, n, shift_x, shift_y, frame_vx, frame_vy, out):
    """Raise ``out`` to the largest, over i < n, of: [0] the squared displacement
    of ``pos[i]`` from ``pos_ref[i]``, [1] the squared speed ``vel[i]``, and [2],
    [3] the same relative to a frame that moved by ``shift`` and moves at
    ``frame_v`` (with both 0, [2], [3] equal [0], [1] bit for bit)."""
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

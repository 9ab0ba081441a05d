"""Cell lists and Verlet neighbour lists over particle sets (Python side).

The arithmetic is in :mod:`parsph.kernels.cells` and
:mod:`parsph.kernels.neighbours`; this module owns the arrays and decides the
cell size. When to rebuild is decided for the whole run by
:class:`parsph.parallel.exchange.Exchange` (half the skin, reduced over ranks).
"""

from __future__ import annotations

import numpy as np

from .kernels import cells, neighbours
from .kernels.clusters import cluster_labels
from .kernels.records import Grid
from .particles import ParticleSet


class CellList:
    """A cell list over the first ``n`` entries of a position array, on the
    run's fixed lattice of cells anchored at ``origin``."""

    def __init__(self, pos: np.ndarray, n: int, ids: np.ndarray, cell_size: float, origin):
        dim = pos.shape[1]
        self.origin = tuple(float(o) for o in origin)
        if len(self.origin) != dim:
            raise ValueError(f"a lattice origin of {len(self.origin)} values for points "
                             f"in {dim} dimensions")
        self.inv_cell = 1.0 / cell_size
        self.lo = np.empty(dim, dtype=np.int64)
        self.shape = np.empty(dim, dtype=np.int64)
        cells.grid_shape(pos, n, self.origin, self.inv_cell, self.lo, self.shape)
        self.start, self.items = cells.build_cells(pos, n, ids, self.origin, self.inv_cell,
                                                   self.lo, self.shape)

    def record(self) -> Grid:
        """The cell list as the neighbour kernels take it."""
        return Grid(self.start, self.items, self.origin, self.inv_cell,
                    tuple(int(k) for k in self.lo), tuple(int(k) for k in self.shape))


class VerletList:
    """Neighbours of the first ``n_query`` particles of ``query`` (by default its
    owned ones) among all ``source`` entries, within ``radius + skin`` at build
    time, in a fixed-width table ``table[i, :count[i]]``."""

    def __init__(self, radius: float, skin: float, same_set: bool, origin, cell_size: float):
        self.radius = radius
        self.cell_size = max(cell_size, radius + skin)
        self.skin = skin
        self.same_set = same_set
        self.origin = origin
        self.count = np.zeros(0, dtype=np.int64)
        self.table = np.zeros((0, 16), dtype=np.int32)
        self.builds = 0

    def build(self, query: ParticleSet, source: ParticleSet, n_query=None) -> None:
        reach = self.radius + self.skin
        grid = CellList(source.pos, len(source), source.ids, self.cell_size, self.origin)
        n = query.n_owned if n_query is None else n_query
        if len(self.count) != n:
            self.count = np.zeros(n, dtype=np.int64)
        while True:
            if self.table.shape[0] != n:
                self.table = np.empty((n, self.table.shape[1]), dtype=np.int32)
            neighbours.build_lists(query.pos, n, query.ids, source.pos, source.ids, grid.record(),
                                   reach, self.same_set, self.count, self.table)
            longest = int(self.count.max(initial=0))
            if longest <= self.table.shape[1]:
                break
            self.table = np.empty((n, longest + 8), dtype=np.int32)
        self.builds += 1

    def spatial_order(self, pos: np.ndarray, ids: np.ndarray, n: int) -> np.ndarray:
        """A permutation of the first ``n`` particles by cell (row by row) and
        by id within a cell, the order neighbours are visited in."""
        return CellList(pos, n, ids, self.cell_size, self.origin).items


def linked_groups(pos: np.ndarray, radius: float) -> np.ndarray:
    """A label per point: points linked by chains of neighbours closer than
    ``radius`` share a label (a cell-list search)."""
    n = len(pos)
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    grid = CellList(pos, n, np.arange(n, dtype=np.int64), radius, (0.0,) * pos.shape[1])
    return cluster_labels(pos, n, grid.record(), radius)

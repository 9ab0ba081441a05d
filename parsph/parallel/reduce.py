"""Reductions over ranks: exact sums, minima and maxima of a few numbers."""

from __future__ import annotations

import numpy as np


def allreduce(comm, values, op: str) -> np.ndarray:
    """``op`` ('SUM', 'MIN' or 'MAX') of ``values`` over the ranks of ``comm``,
    as float64 (buffer-based, no pickling; every rank gets the result)."""
    from mpi4py import MPI
    buf = np.array(values, dtype=np.float64)
    comm.Allreduce(MPI.IN_PLACE, buf, op=getattr(MPI, op))
    return buf


def total(comm, values) -> np.ndarray:
    return allreduce(comm, values, "SUM")


def smallest(comm, values) -> np.ndarray:
    return allreduce(comm, values, "MIN")


def largest(comm, values) -> np.ndarray:
    return allreduce(comm, values, "MAX")


def combine(comm, sums=(), maxima=(), minima=()):
    """Sums, maxima and minima over the ranks of ``comm`` in one collective: an
    ``Allgather`` of the few numbers, reduced alike on every rank (sums in
    rank order). Returns three float64 arrays. One rank: no communication."""
    local = np.array([*sums, *maxima, *minima], dtype=np.float64)
    a, b = len(sums), len(sums) + len(maxima)
    size = comm.Get_size()
    if size == 1:
        return local[:a], local[a:b], local[b:]
    every = np.empty((size, len(local)))
    comm.Allgather(local, every)
    return every[:, :a].sum(axis=0), every[:, a:b].max(axis=0), every[:, b:].min(axis=0)

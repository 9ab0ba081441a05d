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

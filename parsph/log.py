"""Messages of a run: printed once, by rank 0."""

from __future__ import annotations


def rank_zero(comm, log=print):
    """``log`` on rank 0 of ``comm``, a function that does nothing elsewhere."""
    return log if comm.Get_rank() == 0 else (lambda *args, **kwargs: None)

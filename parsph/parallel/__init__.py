"""Parallel concepts, one home each.

- :mod:`.decomposition`: slabs along x and who owns what (balanced by count);
- :mod:`.migrate`: owned particles that left their slab move to their owner;
- :mod:`.halo`: read-only copies of the neighbours' particles near the slab
  edges, built at each neighbour-list rebuild and refreshed in between;
- :mod:`.exchange`: when to do which, for the time loop;
- :mod:`.reduce`: sums, minima and maxima over ranks.

A serial run is a run on one rank: its neighbours are ``MPI.PROC_NULL``, so
halo exchanges move nothing and migration finds nothing to move.
"""


import contextlib
import sys
import traceback


@contextlib.contextmanager
def abort_on_error(comm, passthrough=()):
    """Turn an exception on one rank into an abort of the whole job, with the
    traceback printed once (by the failing rank), instead of a hang of the
    ranks waiting for it. On one rank the exception propagates as usual, and so
    do the ``passthrough`` types, which every rank raises alike (a case error)."""
    try:
        yield
    except passthrough:
        raise
    except Exception:
        if comm.Get_size() == 1:
            raise
        sys.stderr.write(f"parsph: rank {comm.Get_rank()} failed; aborting all ranks\n")
        traceback.print_exc()
        sys.stderr.flush()
        comm.Abort(1)

"""Migration: owned particles whose x left this rank's slab go to their owner.

Two phases, as SWIFT's strays and LAMMPS's ``exchange()``: the counts each
rank sends to each other are exchanged first (``alltoall``), so receivers can
size their buffers, then the particle data (``Alltoallv``), every field of
the particle set.
"""

from __future__ import annotations

import numpy as np

from ..particles import ParticleSet


def _alltoallv(comm, data: np.ndarray, send_counts: np.ndarray, recv_counts: np.ndarray):
    """Exchange rows of ``data`` (sorted by destination) by counts of rows."""
    row = int(np.prod(data.shape[1:])) if data.ndim > 1 else 1
    out = np.empty((int(recv_counts.sum()),) + data.shape[1:], dtype=data.dtype)
    sc = send_counts * row
    rc = recv_counts * row
    sd = np.concatenate([[0], np.cumsum(sc)[:-1]])
    rd = np.concatenate([[0], np.cumsum(rc)[:-1]])
    comm.Alltoallv([np.ascontiguousarray(data), (sc, sd)], [out, (rc, rd)])
    return out


def migrate(particles: ParticleSet, decomposition) -> int:
    """Send every owned particle outside this slab to its owner and take in
    those that arrive; drops halo copies. Returns how many this rank sent."""
    comm = decomposition.cart
    n = particles.n_owned
    if decomposition.isolated:   # one rank owns everything: nothing to send
        if len(particles) > n:
            particles.keep_owned(np.ones(n, dtype=bool))
        return 0
    owner = decomposition.owner(particles.pos[:n, 0])
    leaving = owner != decomposition.rank
    sent = int(leaving.sum())
    order = np.argsort(owner, kind="stable")
    send_counts = np.bincount(owner, minlength=decomposition.size).astype(np.int64)
    send_counts[decomposition.rank] = 0
    recv_counts = np.array(comm.alltoall(send_counts.tolist()), dtype=np.int64)
    go = order[leaving[order]]
    stay = ~leaving
    for f in particles.FIELDS:
        arr = getattr(particles, f)[:n]
        arrived = _alltoallv(comm, arr[go], send_counts, recv_counts)
        setattr(particles, f, np.ascontiguousarray(np.concatenate([arr[stay], arrived])))
    particles.n_owned = len(particles.ids)
    particles.layout += 1
    return sent

"""Migration: owned particles whose x left this rank's slab go to their owner.

Two phases, as SWIFT's strays and LAMMPS's ``exchange()``: the counts each
rank sends to each other are shared first (one ``Allgather`` of the count
matrix, so every rank knows whether anything moves at all, and receivers can
size their buffers), then the particles, all fields packed into one row each
(:mod:`.rows`), in one ``Alltoallv``. Most rebuilds move nothing: then the
data phase is skipped on every rank alike.

This is the general path: the first build, after a rebalance, after particles
were removed. Between rebalances particles can only reach a neighbour slab,
and travel in the halo build's messages instead
(:meth:`parsph.parallel.halo.Halo.build_migrating`).
"""

from __future__ import annotations

import numpy as np

from ..particles import ParticleSet
from . import rows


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
    those that arrive (after the ones that stay, in the order sent); drops halo
    copies. Returns how many this rank sent."""
    if decomposition.isolated:   # one rank owns everything: nothing to send
        particles.drop_halo()
        return 0
    comm = decomposition.cart
    n, size, rank = particles.n_owned, decomposition.size, decomposition.rank
    owner = decomposition.owner(particles.pos[:n, 0])
    send = np.bincount(owner, minlength=size).astype(np.int64)
    send[rank] = 0
    moving = np.empty((size, size), dtype=np.int64)   # moving[src, dst]
    comm.Allgather(send, moving)
    if not moving.any():
        particles.drop_halo()
        return 0
    leaving = owner != rank
    go = np.flatnonzero(leaving)
    go = go[np.argsort(owner[go], kind="stable")]
    stay = np.flatnonzero(~leaving)
    arrived = rows.unpack(particles, _alltoallv(comm, rows.pack(particles, go),
                                                moving[rank], moving[:, rank].copy()))
    for f in particles.FIELDS:
        arr = getattr(particles, f)
        setattr(particles, f, np.concatenate([np.take(arr, stay, axis=0), arrived[f]]))
    particles.n_owned = len(particles.ids)
    particles.layout += 1
    return len(go)

"""Halo: read-only copies of the neighbour ranks' particles near the slab edges.

``build`` (LAMMPS's ``borders()``) chooses, after migration, the owned
particles within ``width`` of each slab edge, and sends them to the rank on
that side: counts first, then every field; what arrives is appended after the
owned particles, the left neighbour's first. ``refresh`` (``forward_comm()``)
then sends the current positions, velocities and densities of the same
particles into the same slots, before each evaluation of the rates. Exchanges
are paired ``Sendrecv`` calls on the Cartesian communicator, so a rank at the
end of the chain talks to ``MPI.PROC_NULL`` and nothing happens: no branch on
the number of ranks, and no traffic in a serial run.
"""

from __future__ import annotations

import time

import numpy as np

from ..particles import ParticleSet

class Halo:
    def __init__(self, decomposition, width: float):
        self.dec = decomposition
        self.width = width
        self.send_left = np.zeros(0, dtype=np.int64)
        self.send_right = np.zeros(0, dtype=np.int64)
        self.n_from_left = 0
        self.n_from_right = 0
        self.refresh_seconds = 0.0

    def _exchange(self, left_data: np.ndarray, right_data: np.ndarray, n_left: int,
                  n_right: int):
        """Send ``left_data`` left and ``right_data`` right; receive ``n_left``
        rows from the left and ``n_right`` from the right."""
        cart, dec = self.dec.cart, self.dec
        shape = left_data.shape[1:]
        from_left = np.empty((n_left,) + shape, dtype=left_data.dtype)
        from_right = np.empty((n_right,) + shape, dtype=left_data.dtype)
        # rightward shift: send to the right, receive from the left; then leftward
        cart.Sendrecv(np.ascontiguousarray(right_data), dest=dec.right, sendtag=11,
                      recvbuf=from_left, source=dec.left, recvtag=11)
        cart.Sendrecv(np.ascontiguousarray(left_data), dest=dec.left, sendtag=12,
                      recvbuf=from_right, source=dec.right, recvtag=12)
        return from_left, from_right

    def build(self, particles: ParticleSet) -> None:
        """Drop old halo copies and receive new ones (after migration)."""
        cart, dec = self.dec.cart, self.dec
        n = particles.n_owned
        x = particles.pos[:n, 0]
        self.send_left = np.flatnonzero(x < dec.lower + self.width)
        self.send_right = np.flatnonzero(x >= dec.upper - self.width)
        counts_in = np.zeros(2, dtype=np.int64)   # from left, from right
        cart.Sendrecv(np.array([len(self.send_right)]), dest=dec.right, sendtag=1,
                      recvbuf=counts_in[0:1], source=dec.left, recvtag=1)
        cart.Sendrecv(np.array([len(self.send_left)]), dest=dec.left, sendtag=2,
                      recvbuf=counts_in[1:2], source=dec.right, recvtag=2)
        self.n_from_left, self.n_from_right = int(counts_in[0]), int(counts_in[1])
        for f in particles.FIELDS:
            arr = getattr(particles, f)[:n]
            a, b = self._exchange(arr[self.send_left], arr[self.send_right],
                                  self.n_from_left, self.n_from_right)
            setattr(particles, f, np.ascontiguousarray(np.concatenate([arr, a, b])))
        particles.layout += 1

    def refresh(self, particles: ParticleSet) -> None:
        """Copy the owners' current positions, velocities and densities into the
        halo slots (the particles and their order are those of the last build)."""
        if self.dec.isolated:   # no neighbour on either side: nothing to copy
            return
        started = time.perf_counter()
        n = particles.n_owned
        lo, hi = n, n + self.n_from_left
        # one message each way: rows of (x, y, vx, vy, rho)
        def pack(index):
            return np.column_stack([particles.pos[index], particles.vel[index],
                                    particles.rho[index]])
        a, b = self._exchange(pack(self.send_left), pack(self.send_right),
                              self.n_from_left, self.n_from_right)
        for rows, sl in ((a, slice(lo, hi)), (b, slice(hi, len(particles)))):
            particles.pos[sl] = rows[:, 0:2]
            particles.vel[sl] = rows[:, 2:4]
            particles.rho[sl] = rows[:, 4]
        self.refresh_seconds += time.perf_counter() - started

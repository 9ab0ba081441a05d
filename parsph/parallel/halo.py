"""Halo: read-only copies of the neighbour ranks' particles near the slab edges.

``build`` (LAMMPS's ``borders()``) chooses, after migration, the owned
particles within ``width`` of each slab edge, and sends them to the rank on
that side, every field in one message (the receiver probes its length);
what arrives is appended after the owned particles, the left neighbour's
first. ``refresh`` (``forward_comm()``)
then sends the current positions, velocities and densities of the same
particles into the same slots, before each evaluation of the rates. An
exchange puts its messages to and from both sides in flight at once, on the
Cartesian communicator, so a rank at the end of the chain talks to
``MPI.PROC_NULL`` and nothing happens; a rank with no neighbour on either
side (a serial run) skips both, so a serial run has no halo traffic and no
halo work.
"""

from __future__ import annotations

import time

import numpy as np

from ..kernels.copies import REFRESH_WIDTH, gather_refresh, scatter_refresh
from ..particles import ParticleSet
from . import rows


class Halo:
    def __init__(self, decomposition, width: float):
        self.dec = decomposition
        self.width = width
        self.send_left = np.zeros(0, dtype=np.int64)
        self.send_right = np.zeros(0, dtype=np.int64)
        self.n_from_left = 0
        self.n_from_right = 0
        self.refresh_seconds = 0.0
        #: the particles' ``layout`` when this halo was built
        self.built_layout = None
        # a refresh's message buffers, sized at each build: out to each side, in from each
        self._buffers = tuple(np.empty((0, REFRESH_WIDTH)) for _ in range(4))

    def _exchange(self, to_left: np.ndarray, to_right: np.ndarray, from_left: np.ndarray,
                  from_right: np.ndarray) -> None:
        """Send ``to_left`` left and ``to_right`` right while receiving into
        ``from_left`` and ``from_right`` (all four messages in flight at once)."""
        cart, dec = self.dec.cart, self.dec
        from mpi4py import MPI
        MPI.Request.Waitall([
            cart.Irecv(from_left, source=dec.left, tag=11),
            cart.Irecv(from_right, source=dec.right, tag=12),
            cart.Isend(to_right, dest=dec.right, tag=11),
            cart.Isend(to_left, dest=dec.left, tag=12)])

    def _exchange_rows(self, to_left: np.ndarray, to_right: np.ndarray):
        """Send rows left and right; receive the rows from each side, however
        many (each message is probed for its length, so no counts go first)."""
        from mpi4py import MPI
        cart, dec = self.dec.cart, self.dec
        width = to_left.shape[1]
        sends = [cart.Isend(to_right, dest=dec.right, tag=13),
                 cart.Isend(to_left, dest=dec.left, tag=14)]
        received = []
        for source, tag in ((dec.left, 13), (dec.right, 14)):
            status = MPI.Status()
            cart.Probe(source=source, tag=tag, status=status)
            buf = np.empty((status.Get_count(MPI.DOUBLE) // width, width))
            cart.Recv(buf, source=source, tag=tag)
            received.append(buf)
        MPI.Request.Waitall(sends)
        return received

    def build(self, particles: ParticleSet) -> None:
        """Drop old halo copies and receive new ones (after migration): every
        field of the chosen particles in one message each way (:mod:`.rows`)."""
        dec = self.dec
        n = particles.n_owned
        if dec.isolated:   # no neighbour on either side: no copies to make
            particles.drop_halo()
            particles.layout += 1
            return
        x = particles.pos[:n, 0]
        self.send_left = np.flatnonzero(x < dec.lower + self.width)
        self.send_right = np.flatnonzero(x >= dec.upper - self.width)
        from_left, from_right = self._exchange_rows(rows.pack(particles, self.send_left),
                                                    rows.pack(particles, self.send_right))
        self.n_from_left, self.n_from_right = len(from_left), len(from_right)
        a, b = rows.unpack(particles, from_left), rows.unpack(particles, from_right)
        for f in particles.FIELDS:
            setattr(particles, f, np.concatenate([getattr(particles, f)[:n], a[f], b[f]]))
        particles.layout += 1
        self.built_layout = particles.layout
        self._buffers = (np.empty((len(self.send_left), REFRESH_WIDTH)),
                         np.empty((len(self.send_right), REFRESH_WIDTH)),
                         np.empty((self.n_from_left, REFRESH_WIDTH)),
                         np.empty((self.n_from_right, REFRESH_WIDTH)))

    def refresh(self, particles: ParticleSet) -> None:
        """Copy the owners' current positions, velocities and densities into the
        halo slots (the particles and their order are those of the last build)."""
        if self.dec.isolated:   # no neighbour on either side: nothing to copy
            return
        if particles.layout != self.built_layout:
            # the compiled copies below would write past arrays that changed size
            raise RuntimeError("halo refresh of particles added, removed or reordered "
                               "since the halo was built")
        started = time.perf_counter()
        n = particles.n_owned
        to_left, to_right, from_left, from_right = self._buffers
        pos, vel, rho = particles.pos, particles.vel, particles.rho
        # one message each way: rows of (x, y, vx, vy, rho)
        gather_refresh(self.send_left, pos, vel, rho, to_left)
        gather_refresh(self.send_right, pos, vel, rho, to_right)
        self._exchange(to_left, to_right, from_left, from_right)
        scatter_refresh(from_left, n, pos, vel, rho)
        scatter_refresh(from_right, n + self.n_from_left, pos, vel, rho)
        self.refresh_seconds += time.perf_counter() - started

"""When to rebalance, migrate and rebuild halos: the parallel side of the time loop.

Neighbour lists, halos and slab ownership are rebuilt together, at the start
of a step, when the lists could otherwise miss a pair before the step ends:
when the largest displacement since the last rebuild, plus what the fastest
particle can cover in one more step, exceeds half the skin (LAMMPS's
"neighbor every 1 check yes"), or when particles were added or removed. The
test is reduced over all ranks, so every rank, and a serial run of the same
case, rebuilds at the same steps: the neighbour order, and so every sum, is
then the same however many ranks there are.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..config import CaseError
from ..kernels import neighbours
from ..particles import ParticleSet
from .decomposition import SlabDecomposition
from .halo import Halo
from .migrate import migrate


class Exchange:
    """Decides, for the whole run, when to rebalance the slabs, migrate particles
    and rebuild the halos and lists, and does it; refreshes the halo in between."""

    #: rebalances the log describes (the rest only count, in the run's summary)
    LOGGED_REBALANCES = 3
    #: evaluations of the rates over which a rank's cost per particle is measured
    COST_WINDOW = 100

    def __init__(self, comm, fluid_halo: float, wall_halo: float, skin: float,
                 rebalance_threshold: float, log):
        from mpi4py import MPI
        self.MPI = MPI
        self.dec = SlabDecomposition(comm)
        self.fluid_halo = Halo(self.dec, fluid_halo)
        self.wall_halo = Halo(self.dec, wall_halo)
        self.skin = skin
        self.threshold = rebalance_threshold
        self.log = log
        self.pos_at_build = None
        self.layout_changed = True
        #: the largest displacement over all ranks since the last build, as the
        #: last rebuild decision saw it (inf: unknown)
        self.moved = math.inf
        self.walls_ready = False
        self.rebuilds = 0
        #: rebuilds whose migration travelled in the halo's messages
        self.builds_migrating = 0
        self.rebalances = 0
        self.migrated = 0
        self.seconds = 0.0
        self.imbalance_history = []
        #: this rank's seconds per particle-evaluation of the rates (NaN: not yet measured)
        self.cost = math.nan
        #: the evaluator's running totals when the cost was last measured, and
        #: how many windows have passed
        self.work_at = (0.0, 0.0, 0)
        self.windows = 0
        #: the load imbalance the last rebalance left (whole lattice columns move
        #: together, so an exact split may not exist: no move unless it can gain)
        self.reached = 1.0

    # ------------------------------------------------------------------ start
    def distribute(self, fluid: ParticleSet, walls: ParticleSet) -> None:
        """Every rank built the whole scene: balance on the fluid and keep this
        rank's share (no communication needed)."""
        self.dec.set_edges_from(fluid.pos[: fluid.n_owned, 0])
        for ps in (fluid, walls):
            ps.keep_owned(self.dec.owner(ps.pos[: ps.n_owned, 0]) == self.dec.rank)
        self._check_slabs()

    def _check_slabs(self) -> None:
        width = max(self.fluid_halo.width, self.wall_halo.width)
        narrow = self.dec.narrowest_slab()
        if narrow < width:
            raise CaseError(
                f"a slab is {narrow:.4g} m wide, narrower than the halo width {width:.4g} m: "
                f"too many ranks ({self.dec.size}) for this scene; use fewer")

    # ------------------------------------------------------------------ rebuilds
    def rebuild_due(self, fluid: ParticleSet, dt_next: float, moving_walls=None,
                    wall_speed=0.0, frame=None) -> bool:
        """Global: could a listed pair be missed before the end of the next step?
        The largest displacements and speeds are reduced over all ranks
        separately, so the answer is that of a serial run. With
        ``moving_walls``, their displacement and speed count too (a fluid-wall
        pair is safe while neither moved more than half the skin); ``frame``:
        see :meth:`measures`."""
        local = self.measures(fluid, moving_walls, wall_speed, frame)
        self.dec.cart.Allreduce(self.MPI.IN_PLACE, local, op=self.MPI.MAX)
        return self.due(local, dt_next)

    def measures(self, fluid: ParticleSet, moving_walls=None, wall_speed=0.0, frame=None):
        """This rank's [layout changed, largest displacement since the last
        build, largest speed, the same two in ``frame``, the frame's
        displacement since the last build] (fluid, and ``moving_walls`` if
        given), whose maxima over ranks :meth:`due` decides on.

        ``frame``: (displacement since the last build, velocity, the walls'
        fastest speed in it) of a frame that every wall moves with (the
        sloshing tank), or None. A pair is missed
        only if its two particles moved apart by more than the skin, and
        |d_i - d_j| <= |d_i - D| + |d_j - D| for any common D: the lists hold
        while every particle is within half the skin of where the last build
        found it, or of that place moved by the frame's D. Water that sways
        with its tank is then not counted as moving; water that runs against
        it is, in the fixed frame. ``wall_speed``: the walls' fastest speed."""
        if self.layout_changed or self.pos_at_build is None:
            return np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        (sx, sy), (ux, uy), frame_speed = (frame if frame is not None
                                           else ((0.0, 0.0), (0.0, 0.0), wall_speed))
        largest = np.zeros(4)   # squared: displacement, speed; the same in the frame
        neighbours.displacement_measures(fluid.pos, self.pos_at_build, fluid.vel,
                                         fluid.n_owned, sx, sy, ux, uy, largest)
        out = np.zeros(6)
        out[1:5] = np.sqrt(largest)
        if moving_walls is not None and len(moving_walls):
            walls = np.zeros(4)
            neighbours.displacement_measures(moving_walls.pos, self.walls_at_build,
                                             moving_walls.vel, len(moving_walls), sx, sy,
                                             ux, uy, walls)
            out[1] = max(out[1], math.sqrt(walls[0]))
            out[3] = max(out[3], math.sqrt(walls[2]))
            out[2] = max(out[2], wall_speed)
            out[4] = max(out[4], frame_speed)
        out[5] = math.hypot(sx, sy)
        return out

    def due(self, largest, dt_next: float) -> bool:
        """The rebuild decision from the maxima over ranks of :meth:`measures`
        (taken since: particles added or removed after them count too)."""
        if self.layout_changed or largest[0] > 0.0:
            self.moved = math.inf
            return True
        _, moved, speed, frame_moved, frame_speed, shift = largest.tolist()
        # how far any particle can be from where the last build found it, in
        # the fixed frame (the slabs do not move with the frame)
        self.moved = min(moved, frame_moved + shift)
        half = 0.5 * self.skin
        return (moved + 1.5 * speed * dt_next > half
                and frame_moved + 1.5 * frame_speed * dt_next > half)

    def _measure_cost(self, seconds: float, units: float, evaluations: int) -> None:
        """Update this rank's cost (seconds per particle-evaluation) from the
        evaluator's running totals, once a window of
        :attr:`COST_WINDOW` evaluations has passed (the same steps on every
        rank): a running average in which each new window weighs half, so that
        the machine's jitter does not move the slabs to and fro. The first
        window is left out: it holds the kernels' compilation or loading."""
        s0, u0, e0 = self.work_at
        if evaluations - e0 < self.COST_WINDOW:
            return
        self.work_at = (seconds, units, evaluations)
        self.windows += 1
        if units <= u0 or self.windows == 1:
            return
        window = (seconds - s0) / (units - u0)
        self.cost = window if not math.isfinite(self.cost) else 0.5 * (self.cost + window)

    def rebuild(self, fluid: ParticleSet, walls: ParticleSet, walls_move: bool,
                order=None, work=None) -> None:
        """Rebalance if needed, migrate, put the owned fluid in the order
        ``order(pos, ids, n_owned)`` gives (a permutation, e.g. the spatial
        order), and rebuild the halos. Fixed
        walls keep their halo until the slabs move.

        The load of a rank is its owned fluid count times its cost per
        particle, measured from ``work``: the running (seconds, particle-
        evaluations, evaluations) of the rates on this rank. Particles differ in
        cost (neighbours, walls, how they lie in memory), so equal counts are
        not equal work.

        Between rebalances a particle moves less than half the skin from one
        build to the next, so it can only have gone to a neighbour slab: then
        migration travels in the halo build's messages
        (:meth:`Halo.build_migrating`, one message each way instead of a count
        exchange, the particles, and the halo). Otherwise (the first build, a
        rebalance, particles removed, slabs too narrow) :func:`.migrate` sends
        them wherever they belong."""
        started = time.perf_counter()
        if work is not None:
            self._measure_cost(*work)
        counts, costs = self.dec.loads(fluid.n_owned, self.cost)
        known = costs[np.isfinite(costs)]
        costs = np.where(np.isfinite(costs), costs, known.mean() if len(known) else 1.0)
        loads = counts * costs
        imbalance = float(loads.max() / loads.mean()) if loads.mean() > 0 else 1.0
        self.imbalance_history.append(imbalance)
        rebalance = imbalance > 1.0 + self.threshold and imbalance > self.reached + self.threshold
        if rebalance:
            counts = self.dec.balance(fluid.pos[: fluid.n_owned, 0], counts, costs)
            # with the costs measured before the move: an estimate
            after = float((counts * costs).max() / loads.mean())
            self.reached = after
            self._check_slabs()
            self.rebalances += 1
        walls_changed = rebalance or walls_move or not self.walls_ready
        # every particle is still in its slab or a neighbour one, and not within
        # a halo width of that one's far edge
        wide = max(self.fluid_halo.width, self.wall_halo.width) + self.moved
        nearby = (not rebalance and self.walls_ready and not self.dec.isolated
                  and self.dec.narrowest_slab() > wide)
        if nearby:
            self.builds_migrating += 1
            self.migrated += self.fluid_halo.build_migrating(fluid, order)
            if walls_changed:
                self.migrated += self.wall_halo.build_migrating(walls)
        else:
            self.migrated += migrate(fluid, self.dec)
            if walls_changed:
                self.migrated += migrate(walls, self.dec)
            if order is not None:
                fluid.reorder_owned(order(fluid.pos, fluid.ids, fluid.n_owned))
            self.fluid_halo.build(fluid)
            if walls_changed:
                self.wall_halo.build(walls)
        if rebalance and self.rebalances <= self.LOGGED_REBALANCES:
            self.log(f"rebalanced slabs: load imbalance {imbalance:.3f} -> {after:.3f}, "
                     f"edges {np.array2string(self.dec.edges[1:-1], precision=4)}"
                     + ("; further rebalances are counted in the summary"
                        if self.rebalances == self.LOGGED_REBALANCES else ""))
        self.walls_ready = True
        self.pos_at_build = fluid.pos[: fluid.n_owned].copy()
        self.walls_at_build = walls.pos.copy()
        self.layout_changed = False
        self.moved = math.inf
        self.rebuilds += 1
        self.seconds += time.perf_counter() - started

    def build_positions(self, fluid: ParticleSet, walls: ParticleSet, walls_move: bool):
        """(fluid, walls) positions of the owned particles when the lists in use
        were built (the current ones where a rebuild is due anyway, or for walls
        that do not move): what a restart needs to rebuild the same lists."""
        n, nw = fluid.n_owned, walls.n_owned
        if self.layout_changed or self.pos_at_build is None or len(self.pos_at_build) != n:
            at_build = fluid.pos[:n]
        else:
            at_build = self.pos_at_build
        wall_at_build = self.walls_at_build[:nw] if walls_move else walls.pos[:nw]
        return at_build, wall_at_build

    def refresh(self, fluid: ParticleSet) -> None:
        self.fluid_halo.refresh(fluid)

    def start_refresh(self, fluid: ParticleSet):
        """The fluid halo's refresh put in flight (:meth:`Halo.start_refresh`)."""
        return self.fluid_halo.start_refresh(fluid)

    @property
    def comm_seconds(self) -> float:
        """Wall time in rebuilds (balance, migration, halo builds) and halo refreshes."""
        return self.seconds + self.fluid_halo.refresh_seconds

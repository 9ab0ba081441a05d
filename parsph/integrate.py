"""Rate evaluation, stable time step and the predictor-corrector sequence.

The per-particle arithmetic is in :mod:`parsph.kernels`; this module decides
what to call and in which order. One step (Monaghan 1989):

    rates at t^n            -> dt (stable limit, reduced over all ranks)
    predict to t^n + dt/2   -> refresh halo -> rates at the half step
    correct to t^n + dt
"""

from __future__ import annotations

import math

import numpy as np

from .kernels import cells, dummy, eos, neighbours, rates, stepping, walls as wall_kernels
from .particles import ParticleSet
from .scene import Parameters


class CellList:
    """A cell list over the first ``n`` entries of a position array, on the
    run's fixed lattice of cells anchored at ``origin``."""

    def __init__(self, pos: np.ndarray, n: int, ids: np.ndarray, cell_size: float, origin):
        self.ox, self.oy = origin
        self.inv_cell = 1.0 / cell_size
        self.kx0, self.ky0, self.nx, self.ny = cells.grid_shape(pos, n, self.ox, self.oy,
                                                               self.inv_cell)
        self.start, self.items = cells.build_cells(pos, n, ids, self.ox, self.oy, self.inv_cell,
                                                   self.kx0, self.ky0, self.nx, self.ny)

    def args(self):
        """Arguments in the order every neighbour kernel takes them."""
        return (self.start, self.items, self.ox, self.oy, self.inv_cell,
                self.kx0, self.ky0, self.nx, self.ny)


class VerletList:
    """Neighbours of the first ``n_query`` particles of ``query`` (by default its
    owned ones) among all ``source`` entries, within ``radius + skin`` at build
    time. When to rebuild is decided for the whole run by
    :class:`parsph.parallel.domain.Domain` (half the skin, reduced over ranks).
    """

    def __init__(self, radius: float, skin: float, same_set: bool, origin, cell_size: float):
        self.radius = radius
        self.cell_size = max(cell_size, radius + skin)
        self.skin = skin
        self.same_set = same_set
        self.origin = origin
        self.count = np.zeros(0, dtype=np.int64)
        self.table = np.zeros((0, 16), dtype=np.int64)
        self.builds = 0

    def build(self, query: ParticleSet, source: ParticleSet, n_query=None) -> None:
        reach = self.radius + self.skin
        grid = CellList(source.pos, len(source), source.ids, self.cell_size, self.origin)
        n = query.n_owned if n_query is None else n_query
        if len(self.count) != n:
            self.count = np.zeros(n, dtype=np.int64)
        while True:
            if self.table.shape[0] != n:
                self.table = np.empty((n, self.table.shape[1]), dtype=np.int64)
            neighbours.build_lists(query.pos, n, query.ids, source.pos, source.ids, *grid.args(),
                                   reach, self.same_set, self.count, self.table)
            longest = int(self.count.max(initial=0))
            if longest <= self.table.shape[1]:
                break
            self.table = np.empty((n, longest + 8), dtype=np.int64)
        self.builds += 1

    def spatial_order(self, particles: ParticleSet) -> np.ndarray:
        """A permutation of the owned particles by cell (row by row) and by id
        within a cell, the order neighbours are visited in."""
        n = particles.n_owned
        return CellList(particles.pos, n, particles.ids, self.cell_size, self.origin).items


class Rates:
    """Evaluates d rho/dt and dv/dt of the owned fluid particles.

    ``has_walls`` says whether the scene has walls at all (a rank may own none
    for a while): a scene without walls never calls a wall kernel.
    """

    def __init__(self, par: Parameters, walls: ParticleSet, skin: float, origin,
                 has_walls: bool):
        self.par = par
        self.gravity = (0.0, -par.gravity)
        self.walls = walls
        self.fluid_list = VerletList(par.support, skin, True, origin, par.support)
        self.dummy_walls = par.boundary == "dummy" and has_walls
        self.wall_list = None        # fluid -> walls
        self.wall_fluid_list = None  # walls -> fluid (dummy walls' pressure)
        if has_walls:
            # wall cells as large as the fluid's: the short Lennard-Jones reach on
            # its own would make a fine grid of mostly empty cells along long walls
            reach = par.support if self.dummy_walls else par.r0
            self.wall_list = VerletList(reach, skin, False, origin, par.support + skin)
        if self.dummy_walls:
            self.wall_fluid_list = VerletList(par.support, skin, False, origin, par.support + skin)
            self._wall_buffers()
        self.pressure = np.empty(0)
        self.state = np.empty((0, rates.STATE_WIDTH))
        self.drho_dt = np.empty(0)
        self.acc = np.empty((0, 2))
        self.mu_max = np.empty(0)

    def _wall_buffers(self) -> None:
        nw = len(self.walls)
        if self.dummy_walls and getattr(self, "wall_p", np.empty(0)).shape[0] != nw:
            self.wall_p = np.zeros(nw)
            self.wall_rho = np.full(nw, self.par.rho0)
            self.wall_p_over_rho2 = np.zeros(nw)
            self.wall_acc = np.zeros((nw, 2))
            # normals point into the water; a wall facing down is a ceiling
            self.wall_faces_down = self.walls.normal[:, 1] < -0.5

    def rebuild_lists(self, fluid: ParticleSet) -> None:
        """Neighbour lists for the current arrays (after migration and halo build)."""
        self.fluid_list.build(fluid, fluid)
        if self.wall_list is not None:
            self.wall_list.build(fluid, self.walls)
        if self.wall_fluid_list is not None:
            # every wall entry, halo copies included, gets its pressure here
            self.wall_fluid_list.build(self.walls, fluid, n_query=len(self.walls))
        self._wall_buffers()

    def _buffers(self, n_all: int, n_owned: int) -> None:
        if len(self.pressure) != n_all:
            self.pressure = np.empty(n_all)
            self.state = np.empty((n_all, rates.STATE_WIDTH))
        if len(self.drho_dt) != n_owned:
            self.drho_dt = np.empty(n_owned)
            self.acc = np.empty((n_owned, 2))
            self.mu_max = np.empty(n_owned)

    def sort(self, fluid: ParticleSet) -> None:
        """Put the owned particles in spatial order, so that neighbours sit close
        together in memory (the rate loop then reads few cache lines per particle)."""
        fluid.reorder_owned(self.fluid_list.spatial_order(fluid))

    def evaluate(self, fluid: ParticleSet) -> None:
        """Fill ``drho_dt``, ``acc`` and ``mu_max`` for ``fluid``'s owned particles;
        the halo copies (if any) must be fresh."""
        par = self.par
        n_all, n_owned = len(fluid), fluid.n_owned
        self._buffers(n_all, n_owned)
        eos.pack_state(n_all, fluid.pos, fluid.vel, fluid.mass, fluid.rho, par.rho0, par.c0,
                       par.gamma, self.state, self.pressure)
        fl = self.fluid_list
        rates.fluid_rates(n_owned, self.state, fl.count, fl.table, par.h, par.kernel,
                          par.alpha, par.beta, par.with_viscosity, par.delta, par.rho0, par.c0,
                          self.gravity[0], self.gravity[1], self.drho_dt, self.acc, self.mu_max)
        if self.dummy_walls:
            self._dummy_walls(fluid)
        elif self.wall_list is not None:
            wl = self.wall_list
            wall_kernels.wall_forces(n_owned, fluid.pos, self.walls.pos, wl.count,
                                     wl.table, par.strength, par.r0, par.p1, par.p2,
                                     self.acc)

    def _dummy_walls(self, fluid: ParticleSet) -> None:
        par, walls = self.par, self.walls
        wf, fw = self.wall_fluid_list, self.wall_list
        dummy.wall_pressure(len(walls), walls.pos, self.wall_acc, self.wall_faces_down,
                            self.state, self.pressure, wf.count, wf.table, par.h,
                            par.kernel, par.rho0, par.c0, par.gamma, self.gravity[0],
                            self.gravity[1], 0.5 * par.wall_spacing,
                            self.wall_p, self.wall_rho, self.wall_p_over_rho2)
        dummy.wall_rates(fluid.n_owned, self.state, walls.pos, walls.vel, self.wall_rho,
                         self.wall_p_over_rho2, par.wall_spacing ** 2, fw.count, fw.table,
                         par.h, par.kernel, par.alpha, par.beta, par.with_viscosity, par.c0,
                         self.drho_dt, self.acc, self.mu_max)

    def wall_potential(self, fluid: ParticleSet) -> float:
        """Lennard-Jones potential energy of the owned fluid particles, J."""
        if self.dummy_walls or self.wall_list is None or fluid.n_owned == 0:
            return 0.0
        par, wl = self.par, self.wall_list
        u = wall_kernels.wall_potential(fluid.n_owned, fluid.pos, self.walls.pos, wl.count,
                                        wl.table, par.strength, par.r0, par.p1, par.p2)
        return float(np.dot(u, fluid.mass[: fluid.n_owned]))


def stable_dt(par: Parameters, r: Rates, n_owned: int, cfl: float, force_factor: float) -> float:
    """Local stable step (Monaghan & Kos 1999):

        dt = min( cfl min_i h / (c_i + max_j |h v_ij . r_ij / (r_ij^2 + 0.01 h^2)|),
                  force_factor min_i sqrt(h / |a_i|) )

    ``inf`` when this rank owns no fluid (the global minimum is taken by the caller).
    """
    if n_owned == 0:
        return math.inf
    return stepping.stable_dt(n_owned, par.h, r.acc, r.state, r.mu_max, cfl, force_factor)[0]


def initial_dt_limit(par: Parameters, max_density: float, cfl: float, force_factor: float) -> float:
    """Stable step of the initial state, fluid at rest: the acoustic limit at the
    highest initial sound speed and the force limit of gravity."""
    c_max = par.c0 * (max_density / par.rho0) ** (0.5 * (par.gamma - 1.0))
    limit = cfl * par.h / c_max
    if par.gravity > 0.0:
        limit = min(limit, force_factor * math.sqrt(par.h / par.gravity))
    return limit


class PredictorCorrector:
    """Advances the owned fluid particles by one step of length dt.

    ``refresh_halo(fluid)`` is called whenever owned values have changed and
    the rates are about to read neighbours' values.
    """

    def __init__(self, rates_: Rates, refresh_halo, move_walls=None):
        self.rates = rates_
        self.refresh_halo = refresh_halo
        self.move_walls = move_walls
        self.step_start = None

    def start_step(self, fluid: ParticleSet, halo_fresh: bool = False) -> None:
        """Rates at t^n (they also set the step length); the caller has put any
        moving walls where they are at t^n (it needs them there to decide on a
        neighbour-list rebuild first)."""
        if not halo_fresh:
            self.refresh_halo(fluid)
        self.rates.evaluate(fluid)

    def finish_step(self, fluid: ParticleSet, dt: float, t: float = 0.0) -> None:
        """Predict, re-evaluate at the half step (walls where they are then), correct."""
        n = fluid.n_owned
        r = self.rates
        pos0 = fluid.pos[:n].copy()
        vel0 = fluid.vel[:n].copy()
        rho0 = fluid.rho[:n].copy()
        self.step_start = (pos0, vel0, rho0)
        stepping.predict(n, 0.5 * dt, pos0, vel0, rho0, r.acc, r.drho_dt,
                         fluid.pos, fluid.vel, fluid.rho)
        self.refresh_halo(fluid)
        if self.move_walls is not None:
            self.move_walls(t + 0.5 * dt)
        r.evaluate(fluid)
        stepping.correct(n, dt, pos0, vel0, rho0, r.acc, r.drho_dt,
                         fluid.pos, fluid.vel, fluid.rho)

    def undo_step(self, fluid: ParticleSet) -> None:
        """Put the owned fluid back where the last step started (the guard's
        last good state); nothing may have been added or removed since."""
        pos0, vel0, rho0 = self.step_start
        n = fluid.n_owned
        assert len(pos0) == n, "the owned particles changed since the step started"
        fluid.pos[:n], fluid.vel[:n], fluid.rho[:n] = pos0, vel0, rho0

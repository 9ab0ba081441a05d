"""Stable time step and the predictor-corrector sequence.

The per-particle arithmetic is in :mod:`parsph.kernels.stepping`; this module
decides what to call and in which order. One step (Monaghan 1989):

    rates at t^n            -> dt (stable limit, reduced over all ranks)
    predict to t^n + dt/2   -> refresh halo -> rates at the half step
    correct to t^n + dt
"""

from __future__ import annotations

import math


from .evaluate import RateEvaluator
from .kernels import stepping
from .particles import ParticleSet
from .scene import Parameters


def stable_dt(par: Parameters, r: RateEvaluator, n_owned: int, cfl: float,
              force_factor: float) -> float:
    """Local stable step (Monaghan & Kos 1999):

        dt = min( cfl min_i h / (c_i + max_j |h v_ij . r_ij / (r_ij^2 + 0.01 h^2)|),
                  force_factor min_i sqrt(h / |a_i|) )

    ``inf`` when this rank owns no fluid (the global minimum is taken by the caller).
    """
    if n_owned == 0:
        return math.inf
    return stepping.stable_dt(n_owned, par.h, r.acc, r.state, r.mu_max, cfl, force_factor)[0]


def next_on_grid(t: float, interval: float) -> int:
    """The index k + 1 of the first time (k + 1) interval after t on the grid of
    multiples of ``interval``; t within 1e-9 interval of a grid time counts as
    on it (the output times and the probe times)."""
    k = round(t / interval)
    if abs(t - k * interval) <= 1e-9 * interval:
        return k + 1
    return math.floor(t / interval) + 1


def initial_dt_limit(par: Parameters, max_density: float, cfl: float, force_factor: float) -> float:
    """Stable step of the initial state, fluid at rest: the acoustic limit at the
    highest initial sound speed and the force limit of gravity."""
    c_max = par.c0 * (max_density / par.rho0) ** (0.5 * (par.gamma - 1.0))
    limit = cfl * par.h / c_max
    if par.gravity > 0.0:
        limit = min(limit, force_factor * math.sqrt(par.h / par.gravity))
    return limit


class PredictorCorrector:
    """Advances the owned fluid particles (and the boundary method's own state,
    if it has one) by one step of length dt.

    ``refresh_halo(fluid)`` is called whenever owned values have changed and
    the rates are about to read neighbours' values; ``move_walls(t)`` (None in a
    scene without moving walls) puts the walls where they are at t.
    """

    def __init__(self, evaluator: RateEvaluator, refresh_halo, move_walls=None):
        self.evaluator = evaluator
        self.boundary = evaluator.boundary
        self.refresh_halo = refresh_halo
        self.move_walls = move_walls
        self.step_start = None

    def start_step(self, fluid: ParticleSet, halo_fresh: bool = False) -> None:
        """Rates at t^n (they also set the step length); the caller has put any
        moving walls where they are at t^n (it needs them there to decide on a
        neighbour-list rebuild first)."""
        if not halo_fresh:
            self.refresh_halo(fluid)
        self.evaluator.evaluate(fluid)

    def finish_step(self, fluid: ParticleSet, dt: float, t: float = 0.0) -> None:
        """Predict, re-evaluate at the half step (walls where they are then), correct."""
        n = fluid.n_owned
        ev = self.evaluator
        pos_start = fluid.pos[:n].copy()
        vel_start = fluid.vel[:n].copy()
        rho_start = fluid.rho[:n].copy()
        self.step_start = (pos_start, vel_start, rho_start)
        stepping.predict(n, 0.5 * dt, pos_start, vel_start, rho_start, ev.acc, ev.drho_dt,
                         fluid.pos, fluid.vel, fluid.rho)
        if self.boundary is not None:
            self.boundary.start_step()
            self.boundary.predict(0.5 * dt)
        self.refresh_halo(fluid)
        if self.move_walls is not None:
            self.move_walls(t + 0.5 * dt)
        ev.evaluate(fluid)
        stepping.correct(n, dt, pos_start, vel_start, rho_start, ev.acc, ev.drho_dt,
                         fluid.pos, fluid.vel, fluid.rho)
        if self.boundary is not None:
            self.boundary.correct(dt)

    def undo_step(self, fluid: ParticleSet) -> None:
        """Put the owned fluid (and the boundary's own state) back where the last
        step started (the guard's last good state); nothing may have been added
        or removed since."""
        pos_start, vel_start, rho_start = self.step_start
        n = fluid.n_owned
        assert len(pos_start) == n, "the owned particles changed since the step started"
        fluid.pos[:n], fluid.vel[:n], fluid.rho[:n] = pos_start, vel_start, rho_start
        if self.boundary is not None:
            self.boundary.undo()

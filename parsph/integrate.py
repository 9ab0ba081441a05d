"""Stable time step and the time schemes' sequences.

The per-particle arithmetic is in :mod:`parsph.kernels.stepping`; this module
decides what to call and in which order. One step of the predictor-corrector
(Monaghan 1989, the seed paper's; ``time.scheme: predictor_corrector``):

    rates at t^n            -> dt (stable limit, reduced over all ranks)
    predict to t^n + dt/2   -> refresh halo -> rates at the half step
    correct to t^n + dt

One step of the kick-drift-kick (velocity Verlet, ``kick_drift_kick``), one
evaluation of the rates per step instead of two:

    rates at t^n (carried from the last step)  -> dt
    kick and drift: r^(n+1), and v, rho predicted to t^(n+1) with the rates at t^n
    refresh halo -> rates at t^(n+1) -> kick: v^(n+1), rho^(n+1) by the trapezoidal rule
"""

from __future__ import annotations

import math

import numpy as np

from .evaluate import RateEvaluator
from .kernels import stepping
from .particles import ParticleSet
from .scene import Parameters


def stable_dt(par: Parameters, r: RateEvaluator, n_owned: int, cfl: float,
              force_factor: float) -> float:
    """Local stable step (Monaghan & Kos 1999):

        dt = min( cfl min_i h / (c_i + max_j |h v_ij . r_ij / (r_ij^2 + 0.01 h^2)|),
                  force_factor min_i sqrt(h / |a_i|),
                  0.125 h^2 / nu )     (the laminar term's limit, Morris et al. 1997)

    ``inf`` when this rank owns no fluid (the global minimum is taken by the caller).
    """
    if n_owned == 0:
        return math.inf
    local = stepping.stable_dt(n_owned, par.h, r.acc, r.state, r.mu_max, cfl, force_factor)[0]
    return min(local, par.viscous_dt_limit)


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
    return min(limit, par.viscous_dt_limit)


def make_stepper(scheme: str, evaluator: RateEvaluator, fluid: ParticleSet, start_refresh,
                 move_walls=None):
    """The stepper of ``time.scheme`` (``fluid`` gets what the scheme carries)."""
    if scheme == "kick_drift_kick":
        return KickDriftKick(evaluator, fluid, start_refresh, move_walls)
    return PredictorCorrector(evaluator, start_refresh, move_walls)


class StartState:
    """Copies of the owned values a step starts from, in buffers kept from step
    to step: a fresh copy of arrays this large pays for its memory's page
    faults at every step (four arrays of 12 000 particles: 389 us fresh, 36 us
    into kept buffers)."""

    def __init__(self):
        self.buffers = []

    def copy(self, *arrays) -> tuple:
        """Copies of ``arrays`` (views of the kept buffers, valid until the
        next call)."""
        if len(self.buffers) != len(arrays):
            self.buffers = [np.empty((0,) + a.shape[1:], dtype=a.dtype) for a in arrays]
        out = []
        for k, a in enumerate(arrays):
            buffer = self.buffers[k]
            if len(buffer) < len(a) or buffer.shape[1:] != a.shape[1:]:
                buffer = self.buffers[k] = np.empty((len(a),) + a.shape[1:], dtype=a.dtype)
            view = buffer[: len(a)]
            np.copyto(view, a)
            out.append(view)
        return tuple(out)


def restore_owned(fluid: ParticleSet, pos, vel, rho) -> None:
    """Put the owned fluid's state back to a step's start (nothing may have been
    added or removed since)."""
    n = fluid.n_owned
    assert len(pos) == n, "the owned particles changed since the step started"
    fluid.pos[:n], fluid.vel[:n], fluid.rho[:n] = pos, vel, rho


class PredictorCorrector:
    """Advances the owned fluid particles (and the boundary method's own state,
    if it has one) by one step of length dt.

    ``start_refresh(fluid)`` is called whenever owned values have changed and
    the rates are about to read neighbours' values (it puts the halo refresh in
    flight; the evaluation of the rates finishes it); ``move_walls(t)`` (None in a
    scene without moving walls) puts the walls where they are at t.
    """

    def __init__(self, evaluator: RateEvaluator, start_refresh, move_walls=None):
        self.evaluator = evaluator
        self.boundary = evaluator.boundary
        self.start_refresh = start_refresh
        self.move_walls = move_walls
        self.step_start = None
        self.start_state = StartState()

    def start_step(self, fluid: ParticleSet, halo_fresh: bool = False) -> None:
        """Rates at t^n (they also set the step length); the caller has put any
        moving walls where they are at t^n (it needs them there to decide on a
        neighbour-list rebuild first)."""
        self.evaluator.evaluate(fluid, None if halo_fresh else self.start_refresh(fluid))

    def finish_step(self, fluid: ParticleSet, dt: float, t: float = 0.0) -> None:
        """Predict, re-evaluate at the half step (walls where they are then), correct."""
        n = fluid.n_owned
        ev = self.evaluator
        self.step_start = self.start_state.copy(fluid.pos[:n], fluid.vel[:n], fluid.rho[:n])
        pos_start, vel_start, rho_start = self.step_start
        stepping.predict(n, 0.5 * dt, pos_start, vel_start, rho_start, ev.acc, ev.drho_dt,
                         fluid.pos, fluid.vel, fluid.rho)
        if self.boundary is not None:
            self.boundary.start_step()
            self.boundary.predict(0.5 * dt)
        refresh = self.start_refresh(fluid)
        if self.move_walls is not None:
            self.move_walls(t + 0.5 * dt)
        ev.evaluate(fluid, refresh)
        stepping.correct(n, dt, pos_start, vel_start, rho_start, ev.acc, ev.drho_dt,
                         fluid.pos, fluid.vel, fluid.rho)
        if self.boundary is not None:
            self.boundary.correct(dt)

    def settle(self, fluid: ParticleSet) -> None:
        """Halos and the boundary's wall values for the current state (after
        :meth:`undo_step`, before the state is written)."""
        self.start_step(fluid)

    def undo_step(self, fluid: ParticleSet) -> None:
        """Put the owned fluid (and the boundary's own state) back where the last
        step started (the guard's last good state); nothing may have been added
        or removed since."""
        restore_owned(fluid, *self.step_start)
        if self.boundary is not None:
            self.boundary.undo()


class KickDriftKick:
    """Advances the owned fluid particles by one velocity-Verlet step of length
    dt, with one evaluation of the rates (at the step's end; those at its start
    are carried from the step before in ``fluid.step_rates``, which travel with
    the particles through migration and reordering, and into the snapshots so
    that a restart continues bit for bit).

    The rates at t^(n+1) are evaluated at r^(n+1) with v and rho predicted by
    the rates at t^n; the trapezoidal kick that follows is second order, as the
    predictor-corrector is. Wall particles must carry no state of their own
    (the case refuses dynamic walls with this scheme).
    """

    def __init__(self, evaluator: RateEvaluator, fluid: ParticleSet, start_refresh,
                 move_walls=None):
        assert evaluator.boundary is None or not evaluator.boundary.info.wall_state
        self.evaluator = evaluator
        self.start_refresh = start_refresh
        self.move_walls = move_walls
        self.step_start = None
        self.start_state = StartState()
        #: the carried rates hold those of the current state (set on a restart)
        self.rates_valid = False
        #: ``fluid.layout`` when the evaluator's arrays last held the carried rates
        #: (None: they do not); they need copying back only after a layout change
        self.rates_layout = None
        if "step_rates" not in fluid.FIELDS:
            fluid.add_field("step_rates", np.zeros((len(fluid), stepping.RATES_WIDTH)))

    def start_step(self, fluid: ParticleSet, halo_fresh: bool = False) -> None:
        """Rates at t^n: evaluated on the first step, else those carried (put
        back where the stable step reads them if the particles moved in memory)."""
        ev, n = self.evaluator, fluid.n_owned
        if not self.rates_valid:
            ev.evaluate(fluid, None if halo_fresh else self.start_refresh(fluid))
            stepping.keep_rates(n, ev.acc, ev.drho_dt, ev.mu_max, ev.state, fluid.step_rates)
            self.rates_valid = True
            self.rates_layout = fluid.layout
            return
        if fluid.layout != self.rates_layout:   # reordered, migrated, or a restart
            ev.buffers_for(fluid)
            stepping.take_rates(n, fluid.step_rates, ev.acc, ev.drho_dt, ev.mu_max, ev.state)
            self.rates_layout = fluid.layout

    def finish_step(self, fluid: ParticleSet, dt: float, t: float = 0.0) -> None:
        """Kick and drift, evaluate at t^(n+1) (walls where they are then), kick."""
        n = fluid.n_owned
        ev = self.evaluator
        self.step_start = self.start_state.copy(fluid.pos[:n], fluid.vel[:n], fluid.rho[:n],
                                                fluid.step_rates[:n])
        pos_start, vel_start, rho_start, rates_start = self.step_start
        stepping.kick_drift(n, dt, pos_start, vel_start, rho_start, rates_start,
                            fluid.pos, fluid.vel, fluid.rho)
        refresh = self.start_refresh(fluid)
        if self.move_walls is not None:
            self.move_walls(t + dt)
        ev.evaluate(fluid, refresh)
        stepping.kick(n, dt, vel_start, rho_start, rates_start, ev.acc, ev.drho_dt,
                      fluid.vel, fluid.rho)
        stepping.keep_rates(n, ev.acc, ev.drho_dt, ev.mu_max, ev.state, fluid.step_rates)
        self.rates_layout = fluid.layout

    def settle(self, fluid: ParticleSet) -> None:
        """Halos and the boundary's wall values for the current state (the
        carried rates are left as they are)."""
        self.evaluator.evaluate(fluid, self.start_refresh(fluid))
        self.rates_layout = None

    def undo_step(self, fluid: ParticleSet) -> None:
        """Put the owned fluid and its carried rates back where the last step started."""
        pos_start, vel_start, rho_start, rates_start = self.step_start
        restore_owned(fluid, pos_start, vel_start, rho_start)
        fluid.step_rates[: fluid.n_owned] = rates_start
        self.rates_layout = None   # the evaluator holds the undone step's rates

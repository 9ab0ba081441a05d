"""Hooks: the parts of a run that act at named moments of the time loop, each
owning its own state (after LAMMPS's fixes and TrixiParticles' callbacks).

The loop (:meth:`parsph.simulation.Simulation.advance`) calls every hook of
the run, in the order of the run's list, at these moments:

- ``at_time(t)``: the particles are about to be read at time t (the rates
  evaluated there, or the state at the end of a step measured, checked,
  sampled or written): the walls are put where their motions have them;
- ``step_end(run, report)``: a step ended, its checks were reduced over the
  ranks (``report``: :class:`parsph.checks.StepReport`) and acted on (the
  outflow removed; a failed step stops the run before this): probes sample,
  snapshots are written when due, the progress line is redrawn.

The hooks of a run: :class:`WallMotion` (only in a scene with moving walls),
:class:`parsph.probes.Probes`, :class:`parsph.output.Snapshots` and
:class:`parsph.progress.Progress`. None of them changes the fluid's state; the
guard and the outflow, which can, are the loop's checks (:mod:`parsph.checks`).
"""

from __future__ import annotations

from .motion import move_walls


class Hook:
    """A hook does nothing at a moment it does not define."""

    def at_time(self, t: float) -> None:
        pass

    def step_end(self, run, report) -> None:
        pass


class WallMotion(Hook):
    """Puts the wall particles (owned and halo) where their prescribed motions
    have them at the time the loop is at (:func:`parsph.motion.move_walls`),
    once per time: the positions are the exact integral of the velocity,
    computed alike on every rank."""

    def __init__(self, walls, motions, with_acceleration: bool):
        self.walls = walls
        self.motions = motions
        self.with_acceleration = with_acceleration
        #: the time the walls are at (None: not where any time has them)
        self.time = None

    def at_time(self, t: float) -> None:
        if t != self.time:
            move_walls(self.walls, self.motions, t, self.with_acceleration)
            self.time = t

    def forget(self) -> None:
        """The walls were put elsewhere (a restart's build positions)."""
        self.time = None

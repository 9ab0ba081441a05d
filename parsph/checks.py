"""What follows every step: the guard, the outflow, the signals, and what the next
step decides on, in one collective.

Each rank inspects its own fluid (:meth:`parsph.guard.Guard.inspect`), marks
the particles that left the domain and measures how far the particles moved
since the neighbour lists were built (:class:`parsph.schedule.NeighbourSchedule`);
one collective then gives every rank the same :class:`StepReport`, so every
rank stops, removes outflow, rebuilds and checkpoints at the same step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernels import budgets
from .parallel.reduce import combine


@dataclass
class StepReport:
    """A step's checks, reduced over the ranks."""
    #: ranks that found the step failed (guard)
    trouble: int
    #: fluid particles that left the domain, and their mass
    outflow: int
    outflow_mass: float
    #: ranks that saw SIGTERM, SIGINT
    sigterm: int
    sigint: int
    #: the maxima of the neighbour schedule's measures (:data:`parsph.schedule.MEASURES`)
    measures: np.ndarray
    #: the smallest stable step of the state the step ended in (inf: not known)
    next_dt: float
    #: the step landed on an output time (or time.end)
    landed: bool = False


class StepChecks:
    """The guard and the outflow of one rank's fluid after a step; the domain is
    ``box`` (a (low, high) range per axis)."""

    def __init__(self, guard, box):
        self.guard = guard
        self.box = box
        self.box_lo = tuple(float(lo) for lo, _ in box)
        self.box_hi = tuple(float(hi) for _, hi in box)
        #: which owned particles stay after a step (outflow), reused step to step
        self.keep = np.empty(0, dtype=np.bool_)
        #: set by a signal handler: [SIGTERM seen, SIGINT seen] on this rank
        self.signals = [0, 0]
        #: this rank's finding of the last step (None: all well)
        self.finding = None
        self.out_local = 0

    def report(self, comm, fluid, t: float, pos_start, t_start: float, measures,
               local_dt: float) -> StepReport:
        """Inspect the owned fluid after the step from ``t_start`` (owned
        positions then: ``pos_start``) to t, and reduce this rank's findings,
        outflow, signals, neighbour ``measures`` and stable step (``local_dt``,
        inf when not wanted) over the ranks."""
        f = fluid
        n = f.n_owned
        self.finding = self.guard.inspect(f, t, pos_start, t_start)
        if len(self.keep) < n:
            self.keep = np.empty(n, dtype=np.bool_)
        keep, out_local, out_mass = self.keep[:n], 0, 0.0
        if self.finding is None:
            out_local = budgets.mark_leaving(n, f.pos, f.vel, f.rho, self.box_lo, self.box_hi,
                                             keep)
            if out_local:
                out_mass = float(f.mass[:n][~keep].sum())
        self.out_local = out_local
        sums, maxima, smallest = combine(
            comm, sums=[self.finding is not None, out_local, out_mass, *self.signals],
            maxima=measures, minima=[local_dt])
        trouble, out_count, out_mass, sigterm, sigint = sums
        return StepReport(int(trouble), int(out_count), float(out_mass), int(sigterm),
                          int(sigint), maxima, float(smallest[0]))

    def act(self, report: StepReport, fluid, fluid_total: int):
        """True when the run must stop at this step (the guard's finding, or too
        much outflow: :attr:`finding` names it on the ranks that can); else the
        outflow is removed from this rank's fluid and False returned."""
        limit = self.guard.outflow_limit(fluid_total)
        if report.trouble == 0 and self.guard.enabled and report.outflow > limit:
            self.finding = self.guard.outflow_finding(fluid, self.keep[: fluid.n_owned],
                                                      report.outflow, limit)
            report.trouble = 1
        if report.trouble:
            return True
        if self.out_local:
            fluid.keep_owned(self.keep[: fluid.n_owned])
        return False


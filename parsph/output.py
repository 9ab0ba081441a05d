"""Snapshots of a run into its HDF5 file: what is written, and when.

:class:`Snapshots` is one of the time loop's hooks (:mod:`parsph.hooks`): it
owns the writer, the output times (multiples of ``output.interval``, which a
step is shortened to land on, and ``time.end``) and the fields written; the
file's layout is :mod:`parsph.io.hdf5`'s. Fixed walls whose written fields
never change go once into ``/fixed``; what a restart needs besides the
particles goes with every snapshot (:func:`parsph.restart.run_state`).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from . import fields
from .config import CaseConfig, CaseError
from .hooks import Hook
from .io import SnapshotWriter
from .kernels import budgets
from .parallel.reduce import total
from .particles import Kind
from .restart import run_state


def budget(comm, par, fluid, boundary, damped: float = 0.0) -> dict:
    """Mass, momentum and energies over all ranks (collective); ``damped`` this
    rank's share of the energy the damping zones took out so far, whose total
    is ``damped_energy`` (not part of ``total_energy``, the water's and the
    walls')."""
    f = fluid
    local = budgets.fluid_budget(f.n_owned, f.pos, f.vel, f.rho, f.mass, par.rho0, par.c0,
                                 par.gamma, par.gravity_vector)
    walls = boundary.energy(f) if boundary is not None else 0.0
    # one reduction: the fluid's vector, then the walls' energy, the count and
    # the damped energy
    tot = total(comm, np.append(local, [walls, f.n_owned, damped]))
    width = budgets.width(par.dim)
    out = budgets.fluid_totals(tot[:width])
    wall_energy, count, damped_energy = tot[width:]
    out["damped_energy"] = damped_energy
    out["wall_energy"] = wall_energy
    out["total_energy"] = (out["kinetic_energy"] + out["potential_energy"]
                           + out["elastic_energy"] + wall_energy)
    out["fluid_count"] = int(count)
    return out


def output_path(case: CaseConfig, override=None, overwrite: bool = False) -> Path:
    """Where the run writes; refuses a missing directory, a directory in place
    of the file, and an existing file unless ``overwrite`` or output.overwrite."""
    path = Path(override or case.output.path or f"{case.name}.h5")
    key = "--output" if override else ("output.path" if case.output.path else
                                       "output.path (default <name>.h5)")
    try:
        path.exists()
    except OSError as err:
        raise CaseError(f"{key} = {_cut(str(path))!r}: cannot be used as a file name "
                        f"({err.strerror})") from None
    if not path.parent.exists() and str(path.parent) not in ("", "."):
        raise CaseError(f"{key} = {_cut(str(path))!r}: directory {_cut(str(path.parent))!r} "
                        f"does not exist")
    if path.is_dir():
        raise CaseError(f"{key} = {_cut(str(path))!r}: is a directory; name a file, e.g. "
                        f"{_cut(str(path / 'run.h5'))!r}")
    if path.exists() and not (overwrite or case.output.overwrite):
        raise CaseError(f"{key} = {_cut(str(path))!r}: the file exists; pass --overwrite (or "
                        f"set output.overwrite: true) to replace it, or choose another path")
    if not os.access(path.parent if str(path.parent) else ".", os.W_OK):
        raise CaseError(f"{key} = {_cut(str(path))!r}: directory "
                        f"{_cut(str(path.parent))!r} is not writable")
    return path


def output_target(case, restart, output, overwrite):
    """(append, path): whether the run continues the restart's own file, and
    the file it writes; refuses what cannot be written or continued."""
    append = restart is not None and (
        output is None or Path(output).resolve() == Path(restart.path).resolve())
    if not append:
        return False, output_path(case, output, overwrite)
    if restart.later:
        raise CaseError(f"--from {restart.index}: {restart.path} has {restart.later} "
                        f"later snapshots; continue into a new file with --output")
    if restart.time >= case.time.end * (1.0 - 1e-12):
        raise CaseError(f"time.end = {case.time.end:g}: the run in {restart.path} is "
                        f"already at t = {restart.time:.6g} s; set a later time.end")
    return True, Path(restart.path)


def _cut(text: str, limit: int = 80) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."



class Snapshots(Hook):
    """The run's snapshots: the next output time, and the writes."""

    def __init__(self, run, fixed_walls_once: bool):
        self.run = run
        self.interval = run.case.output.interval
        self.t_end = run.case.time.end
        self.single = run.case.output.precision == "single"
        #: the index k of the next output time k interval
        self.next_output = 1
        self.fixed_walls_once = fixed_walls_once
        self.writer = None
        self.last_time = None

    # ------------------------------------------------------------------ times
    def next_time(self) -> float:
        """The next time a step must land on: the next output time k interval,
        or time.end if that comes first. A time.end that is an output time up to
        rounding (0.15 against 3 x 0.05) is taken as that output time, so that a
        run stopped there and continued lands where an uninterrupted run does."""
        t_out = self.next_output * self.interval
        if t_out <= self.t_end or abs(t_out - self.t_end) <= 1e-9 * self.interval:
            return t_out
        return self.t_end

    def step_end(self, run, report) -> None:
        if report.landed and self.next_time() == self.next_output * self.interval:
            self.next_output += 1   # before the write: a restart from it aims at the next
            self.write()

    # ------------------------------------------------------------------ files
    def open(self, run_attrs: dict) -> None:
        """A new file: the case, parameters, walls, static and fixed fields."""
        run = self.run
        self.writer = SnapshotWriter(run.path, run.comm, run.case_yaml, run.case.name,
                                     run.par.as_attrs(), self.wall_attrs(), run_attrs=run_attrs)
        self.writer.write_group("static", self.static_fields(), {})
        if self.fixed_walls_once:
            fixed = self.wall_rows(fixed=True)
            fixed.pop("rows")
            self.writer.write_group("fixed", fixed, {})

    def append(self, after: int, t: float) -> None:
        """Continue a file (a restart) after its snapshot ``after``, taken at t."""
        run = self.run
        self.writer = SnapshotWriter(run.path, run.comm, run.case_yaml, run.case.name,
                                     {}, append_after=after)
        self.last_time = t

    def write(self) -> dict:
        """The state now as the next snapshot (collective); returns its budget."""
        run = self.run
        if run.walls_motion is not None:
            run.walls_motion.at_time(run.t)
        b = budget(run.comm, run.par, run.fluid, run.boundary, run.damped)
        attrs = dict(b) | run_state(run)
        if run.walls_motion is not None:
            attrs["wall_shift"] = run.lines.shifts(run.t)
            if run.lines.any_turning:   # turned walls: their lines themselves
                attrs["wall_start"], attrs["wall_end"] = run.lines.at(run.t)
                attrs["wall_normal"] = run.lines.normals_at(run.t)
                if run.lines.dim == 3:   # the rectangles' turned edges
                    attrs["wall_edges"] = run.lines.edges_at(t=run.t)
        data = self.snapshot_fields()
        if self.single:
            # float32 snapshots; what a restart needs, in full, in /restart
            full = {k: data[k] for k in fields.FULL_PRECISION if k in data}
            data = {k: (v.astype(np.float32) if v.dtype == np.float64 else v)
                    for k, v in data.items()
                    if k not in (fields.BUILD_POSITION, fields.STEP_RATES.dataset)}
            self.writer.write(run.t, run.step, data, attrs)
            self.writer.write_group("restart", full, dict(
                attrs, time=run.t, step=run.step, snapshot=f"{self.writer.count - 1:06d}"))
        else:
            self.writer.write(run.t, run.step, data, attrs)
        self.write_probes()
        run.summary.snapshots += 1
        self.last_time = run.t
        return b

    def write_probes(self) -> None:
        probes = self.run.probes
        if probes.active:
            self.writer.write_probes(probes.tables(), probes.descriptions())

    @property
    def last_index(self) -> int:
        """The index of the last snapshot written."""
        return self.writer.count - 1

    def written_now(self) -> int:
        """The index of a snapshot of the state now (written unless the last one is)."""
        if self.last_time != self.run.t:
            self.write()
        return self.last_index

    def mark(self, attrs: dict) -> int:
        """Mark the last snapshot (a checkpoint, the last good state); its index."""
        self.writer.mark(self.last_index, attrs)
        return self.last_index

    # ------------------------------------------------------------------ fields
    def wall_attrs(self) -> dict:
        """The wall lines as set up, for the file's ``/walls`` (the post-processing
        finds the walls there, and their shift in each snapshot)."""
        ln = self.run.lines
        out = {"start": ln.starts, "end": ln.ends, "normal": ln.normals,
               "name": list(ln.names), "motion": ln.motion,
               "crossing_depth": self.run.guard.crossing_depth}
        if ln.dim == 3:   # a rectangle's two edges from its corner ("end" is the far corner)
            out["edges"] = ln.edges
        return out

    def snapshot_fields(self) -> dict:
        """This rank's owned particles, fluid then walls, as written: the
        datasets of the registry's fields (:mod:`parsph.fields`; the masses go
        once into ``/static``), the pressure, the build positions and, where
        the scheme carries them, the rates."""
        run = self.run
        f, w = run.fluid, run.walls
        n = f.n_owned
        walls = self.wall_rows(fixed=False)
        out = {field.dataset: np.concatenate([getattr(f, field.name)[:n], walls[field.dataset]])
               for field in fields.BASE if field.dataset is not None and not field.static}
        out[fields.PRESSURE] = np.concatenate([run.evaluator.fluid_pressure(f),
                                               walls[fields.PRESSURE]])
        fluid_build, wall_build = run.schedule.build_positions(f, w)
        out[fields.BUILD_POSITION] = np.concatenate([fluid_build, wall_build[walls["rows"]]])
        if fields.STEP_RATES.name in f.FIELDS:   # carried by the scheme from step to step
            out[fields.STEP_RATES.dataset] = np.concatenate([
                f.step_rates[:n], run.scheme.carried_rows(w, walls["rows"])])
        return out

    def wall_rows(self, fixed: bool) -> dict:
        """The owned wall particles written in the snapshots (``fixed`` False: all,
        or only the moving ones when fixed walls are written once) or written
        once (``fixed`` True): their ``rows``, and the datasets of the
        registry's fields with the density and pressure the boundary method
        gives them."""
        run = self.run
        w = run.walls
        nw = w.n_owned
        if run.boundary is not None:
            wall_rho, wall_p = run.boundary.wall_fields()
        else:
            wall_rho, wall_p = w.rho[:nw], np.zeros(nw)
        is_fixed = w.kind[:nw] == Kind.FIXED_WALL
        if fixed:
            rows = np.flatnonzero(is_fixed) if self.fixed_walls_once else np.zeros(0, int)
        else:
            rows = np.flatnonzero(~is_fixed) if self.fixed_walls_once else np.arange(nw)
        out = {field.dataset: getattr(w, field.name)[:nw][rows] for field in fields.BASE
               if field.dataset is not None and not field.static}
        out[fields.BY_NAME["rho"].dataset] = np.asarray(wall_rho)[rows]
        out[fields.PRESSURE] = np.asarray(wall_p)[rows]
        out["rows"] = rows
        return out

    def static_fields(self) -> dict:
        """What does not change during the run, written once (``/static``)."""
        f, w = self.run.fluid, self.run.walls
        n, nw = f.n_owned, w.n_owned
        return {field.dataset: np.concatenate([getattr(f, field.name)[:n],
                                               getattr(w, field.name)[:nw]])
                for field in fields.BASE if field.static or field.name == "ids"}

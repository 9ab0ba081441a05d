"""The time loop: the one module that ties scene, stepper, guard, output and ranks
together.

One step (:meth:`Simulation.advance`), after LAMMPS's ``Verlet::run``: walls
where they are now; rebuild lists and halos (with migration) if due, else
refresh the halo; rates at t^n and the stable step (reduced over ranks); the
rest of the predictor-corrector; the guard and the outflow; a snapshot when
one is due; progress.
"""

from __future__ import annotations

import gc
import math
import os
import signal
import time
from pathlib import Path

import numpy as np

from . import config as cfg
from .config import CaseConfig, CaseError
from .evaluate import RateEvaluator
from .guard import Guard, GuardStop, pick
from .integrate import initial_dt_limit, make_stepper, next_on_grid, stable_dt
from .io import SnapshotWriter, parallel_hdf5_available, read_probes
from .kernels import budgets
from .log import rank_zero
from .motion import common_motion, fastest_wall, move_walls
from .parallel.exchange import Exchange
from .parallel.reduce import combine, largest, smallest, total
from .particles import Kind, ParticleSet
from .probes import Probes
from .progress import Progress, want_progress
from .restart import copy_start
from .scene import build_scene
from .summary import Summary


class Interrupted(RuntimeError):
    """A run stopped by SIGTERM or SIGINT after a checkpoint was written; raised
    alike on every rank."""

    def __init__(self, message: str, summary, signum: int):
        super().__init__(message)
        self.summary = summary
        self.signum = signum


def world():
    """The default communicator (a serial run is a run on one rank)."""
    from mpi4py import MPI
    return MPI.COMM_WORLD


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


class Simulation:
    """Builds the scene of a validated case and runs it to ``time.end``.

    All validation that can refuse the case (geometry, a fixed step past the
    stable limit, the output path) happens in the constructor, before any file
    is touched.
    """

    def __init__(self, case: CaseConfig, comm=None, output=None, progress_stream=None,
                 log=print, overwrite: bool = False, restart=None):
        """``restart``: a :class:`parsph.restart.RestartState` to continue from
        (into its own file, or into ``output``)."""
        self.case = case
        self.comm = comm if comm is not None else world()
        self.rank = self.comm.Get_rank()
        self.log = rank_zero(self.comm, log)
        self.restart = restart
        scene = build_scene(case)
        if restart is not None:
            scene.fluid = _fluid_from(restart)
        self.par, self.fluid, self.walls = scene.par, scene.fluid, scene.walls
        self.lines, self.box = scene.lines, scene.box
        par = self.par
        self.t_end, self.interval = case.time.end, case.output.interval
        self.cfl, self.force_factor = case.time.cfl, case.time.force_factor
        self.fixed_dt = None if case.time.dt == cfg.AUTO else float(case.time.dt)
        limit = initial_dt_limit(par, float(self.fluid.rho.max(initial=par.rho0)),
                                 self.cfl, self.force_factor)
        self.initial_limit = limit
        if self.fixed_dt is not None and self.fixed_dt > limit:
            raise CaseError(
                f"time.dt = {self.fixed_dt:g}: above the stable limit {limit:.3g} s "
                f"(min of {self.cfl:g} h / c0 and {self.force_factor:g} sqrt(h / g), "
                f"h = {par.h:g} m, c0 = {par.c0:.4g} m/s); "
                f"use time.dt <= {limit:.3g} or --set time.dt=auto")
        self.append = restart is not None and (
            output is None or Path(output).resolve() == Path(restart.path).resolve())
        if self.append:
            self.path = Path(restart.path)
            if restart.later:
                raise CaseError(f"--from {restart.index}: {restart.path} has {restart.later} "
                                f"later snapshots; continue into a new file with --output")
            if restart.time >= self.t_end * (1.0 - 1e-12):
                raise CaseError(f"time.end = {self.t_end:g}: the run in {restart.path} is "
                                f"already at t = {restart.time:.6g} s; set a later time.end")
        else:
            self.path = output_path(case, output, overwrite)
        skin = case.particles.skin * par.h
        fluid_halo, wall_halo = scene.method.halo_widths(par, skin)
        self.exchange = Exchange(self.comm, fluid_halo=fluid_halo, wall_halo=wall_halo,
                                 skin=skin, rebalance_threshold=case.parallel.rebalance,
                                 log=self.log)
        self.exchange.distribute(self.fluid, self.walls)
        origin = (self.box[0][0], self.box[1][0])
        self.boundary = (scene.method(par, self.walls, skin, origin) if len(self.lines)
                         else None)
        self.evaluator = RateEvaluator(par, self.boundary, skin, origin)
        if restart is not None:
            self._check_walls_match(restart)
        self.guard = Guard(case.guard, par, limit, self.lines, scene.method.crossing_depth(par),
                           scene.method.crossing_text(par))
        self.probes = Probes(case.probes, par, self.comm,
                             dict(zip(case.motions, self.lines.motions)))
        self.walls_move = self.lines.any_moving
        #: the motion all walls ride (a sloshing tank), in whose frame the lists
        #: measure displacements, and its displacement when they were last built
        self.frame_motion = common_motion(self.lines)
        self.frame_at_build = np.zeros(2)
        #: the time of the last neighbour-list build
        self.build_time = 0.0
        # fixed walls whose written fields never change go once into /fixed
        self.fixed_walls_once = not scene.method.wall_fields_vary
        self.wall_acceleration = scene.method.uses_wall_acceleration
        # a scene without moving walls never calls into wall motion
        self.stepper = make_stepper(case.time.scheme, self.evaluator, self.fluid,
                                    start_refresh=self.exchange.start_refresh,
                                    move_walls=self._move_walls if self.walls_move else None)
        #: the scheme carries rates from step to step (they go into the snapshots)
        self.carries_rates = "step_rates" in self.fluid.FIELDS
        self.progress = Progress(self.t_end, self.rank == 0 and want_progress(
            case.output.progress, progress_stream), stream=progress_stream)
        self.writer = None
        self.t = 0.0
        self.step = 0
        self.dt = self.fixed_dt or limit
        self.next_output = 1
        self.fixed_ratio = 0.0
        self.last_snapshot_time = None
        self.summary = Summary(output=str(self.path))
        #: set by a signal handler: [SIGTERM seen, SIGINT seen] on this rank
        self.signals = [0, 0]
        #: the maxima over ranks of the neighbour-list measures and the minimum
        #: stable step, for the next step, reduced with a step's checks (None: not known)
        self.next_measures = None
        self.next_dt = None
        #: the time the walls were last put at (moving walls)
        self.walls_time = None
        #: which owned particles stay after a step (outflow), reused step to step
        self.keep = np.empty(0, dtype=np.bool_)
        self.pending_signal = None

    # ------------------------------------------------------------------ loop
    def run(self) -> Summary:
        self._begin()
        # what exists now lives for the whole run: kept out of the collector's
        # sight, the loop's collections look at the loop's own objects only (a
        # full collection of everything took 55-83 ms here, a pause every other
        # rank waits for; the loop's were 1.7 ms at most)
        gc.freeze()
        try:
            while self.t < self.t_end * (1.0 - 1e-12):
                self.advance()
        finally:
            gc.unfreeze()
        self.progress.close()
        if self.t != self.last_snapshot_time:
            self._write_snapshot()
        return self._finish()

    def advance(self) -> None:
        """One step of the predictor-corrector, its checks and its output."""
        s = self.summary
        if self.walls_move:
            self._move_walls(self.t)
        if self.next_measures is not None:   # reduced with the last step's checks
            rebuilt = self.exchange.due(self.next_measures, self.dt)
        else:
            rebuilt = self.exchange.rebuild_due(self.fluid, self.dt, *self._list_motion(self.t))
        self.next_measures = None
        if rebuilt:
            self._rebuild()
        self.stepper.start_step(self.fluid, halo_fresh=rebuilt)
        dt, landing = self._step_length()
        t_before = self.t
        self.stepper.finish_step(self.fluid, dt, self.t)
        self.t = self._output_time() if landing else self.t + dt
        self.step += 1
        if not landing:  # steps shortened to land on an output time do not count
            s.dt_min = min(s.dt_min, dt)
        s.dt_max = max(s.dt_max, dt)
        self.dt = dt
        self._check_step(t_before)
        if self.step == 1:
            s.first_step_seconds = time.perf_counter() - self.started
        if self.probes.due(self.t):
            self.probes.sample(self.fluid, self.t)
        if landing and self._output_time() == self.next_output * self.interval:
            self.next_output += 1   # before the write: a restart from it aims at the next
            self._write_snapshot()
        self.progress.update(self.t, self.step, dt)
        if self.pending_signal is not None:
            self._checkpoint(self.pending_signal)

    def _output_time(self) -> float:
        """The next time a step must land on: the next output time k interval,
        or time.end if that comes first. A time.end that is an output time up to
        rounding (0.15 against 3 x 0.05) is taken as that output time, so that a
        run stopped there and continued lands where an uninterrupted run does."""
        t_out = self.next_output * self.interval
        if t_out <= self.t_end or abs(t_out - self.t_end) <= 1e-9 * self.interval:
            return t_out
        return self.t_end

    def _step_length(self):
        """The step's length (the stable step reduced over ranks, or the fixed
        one), shortened to land on the next output time; stops the run when the
        automatic step falls below the guard's floor."""
        dt = self.fixed_dt
        if dt is not None:
            # a fixed step is not adapted: watch how close the flow takes it
            # to the limit (the largest ratio over ranks is taken at the end)
            self.fixed_ratio = max(self.fixed_ratio, dt / self._local_dt())
        else:
            if self.next_dt is not None:   # reduced with the last step's checks
                dt = self.next_dt
            else:
                dt = float(smallest(self.comm, [self._local_dt()])[0])
            if not math.isfinite(dt):  # no fluid left anywhere
                dt = self._output_time() - self.t
        t_target = self._output_time()
        landing = self.t + dt >= t_target * (1.0 - 1e-12)
        if landing:
            dt = t_target - self.t
        elif self.fixed_dt is None and self.guard.enabled and dt < self.guard.dt_floor:
            self._stop(self.guard.dt_finding(self.fluid, self.evaluator, self.par, self.cfl,
                                             self.force_factor, dt),
                       self.t, undo=False)
        return dt, landing

    def _local_dt(self) -> float:
        """This rank's stable step from the evaluator's rates (inf when it owns no fluid)."""
        return stable_dt(self.par, self.evaluator, self.fluid.n_owned, self.cfl,
                         self.force_factor)

    def _begin(self) -> None:
        """Build lists and halos, open the output, write the initial snapshot (or,
        on a restart, take up the state and counters of the snapshot continued)."""
        s = self.summary
        if self.restart is not None:
            self._resume()
        else:
            self._rebuild()   # lists and halos exist before anything reads them
            s.particles = int(total(self.comm, [self.fluid.n_owned + self.walls.n_owned])[0])
            s.fluid_particles = int(total(self.comm, [self.fluid.n_owned])[0])
            start_budget = self.budget()
            s.mass_initial = start_budget["fluid_mass"]
            s.energy_initial = start_budget["total_energy"]
            self.writer = SnapshotWriter(
                self.path, self.comm, cfg.to_yaml(self.case), self.case.name,
                self.par.as_attrs(), self._wall_attrs(),
                run_attrs={"initial_fluid_count": s.fluid_particles,
                           "initial_particles": s.particles,
                           "initial_fluid_mass": s.mass_initial,
                           "initial_energy": s.energy_initial})
            self.writer.write_group("static", self.static_fields(), {})
            if self.fixed_walls_once:
                fixed = self._wall_rows(fixed=True)
                fixed.pop("rows")
                self.writer.write_group("fixed", fixed, {})
            if self.probes.due(self.t):
                self.probes.sample(self.fluid, self.t)
            self._write_snapshot()
        if not parallel_hdf5_available():
            self.log("note: h5py has no MPI support; snapshots are gathered and written by rank 0")
        self.started = time.perf_counter()
        self.cpu_started = time.process_time()

    def _resume(self) -> None:
        """Continue from the restart snapshot: its time, step, counters and next
        output; the neighbour lists rebuilt from the positions they were built
        from in the run continued (so the sums run in the same order), then the
        particles put where they are."""
        r, s = self.restart, self.summary
        a = r.attrs
        self.t, self.step = r.time, r.step
        self.dt = float(a["dt_last"])
        self.next_output = int(a["next_output"])
        if float(a.get("output_interval", self.interval)) != self.interval:
            # output.interval changed: the first output time after t on the new grid
            self.next_output = next_on_grid(self.t, self.interval)
        self.fixed_ratio = float(a["fixed_ratio"])
        s.removed, s.mass_removed = int(a["removed_count"]), float(a["removed_mass"])
        s.dt_min, s.dt_max = float(a["dt_min"]), float(a["dt_max"])
        s.fluid_particles = int(r.run["initial_fluid_count"])
        s.particles = int(r.run["initial_particles"])
        s.mass_initial = float(r.run["initial_fluid_mass"])
        s.energy_initial = float(r.run["initial_energy"])
        s.snapshots = r.index + 1
        f, w = self.fluid, self.walls
        f.pos[: f.n_owned] = r.fields["build_position"][r.rows(f.ids[: f.n_owned])]
        if self.carries_rates:
            if "step_rates" not in r.fields:
                raise CaseError(f"--restart {r.path}: snapshot {r.name} lacks 'step_rates', "
                                f"which a restart of time.scheme = {self.case.time.scheme!r} "
                                f"needs; the file is left as it was")
            f.step_rates[: f.n_owned] = r.fields["step_rates"][r.rows(f.ids[: f.n_owned])]
            self.stepper.rates_valid = True
        if self.walls_move:
            w.pos[: w.n_owned] = r.fields["build_position"][r.rows(w.ids[: w.n_owned])]
            self.walls_time = None   # not where any time has them
        self._rebuild()
        f.pos[: f.n_owned] = r.fields["position"][r.rows(f.ids[: f.n_owned])]
        if self.walls_move:
            self._move_walls(self.t)
        self.exchange.layout_changed = bool(a["layout_changed"])
        if "build_time" in a:
            self._built_at(float(a["build_time"]))
        elif self.frame_motion is not None:
            # a file from before the lists measured in the walls' frame: the
            # frame's displacement since that build is not known, rebuild first
            self.exchange.layout_changed = True
        if not self.append and self.rank == 0:
            copy_start(r.path, self.path, r.name, cfg.to_yaml(self.case))
        self.comm.Barrier()
        self.writer = SnapshotWriter(self.path, self.comm, cfg.to_yaml(self.case),
                                     self.case.name, {}, append_after=r.index)
        self.last_snapshot_time = self.t
        if self.probes.active:
            self.probes.resume(read_probes(self.path) if self.rank == 0 else {}, self.t)

    def _check_walls_match(self, r) -> None:
        """The walls rebuilt from the case are those of the file (same ids and
        kinds); the boundary method takes the densities it keeps as state."""
        w = self.walls
        nw = w.n_owned
        rows = r.rows(w.ids[:nw])
        ok = (rows < len(r.fields["id"])).all() and (r.fields["id"][np.minimum(
            rows, len(r.fields["id"]) - 1)] == w.ids[:nw]).all()
        if not ok or not (r.fields["kind"][rows] == w.kind[:nw]).all():
            raise CaseError(f"--restart {r.path}: its wall particles are not those of its "
                            f"case (a file of another parsph version?); the file is left as it was")
        if self.boundary is not None:
            self.boundary.restore(r.fields["density"][rows])

    # ------------------------------------------------------------------ walls and ranks
    def _move_walls(self, t: float) -> None:
        if t != self.walls_time:
            move_walls(self.walls, self.lines.motions, t, self.wall_acceleration)
            self.walls_time = t

    def _rebuild(self) -> None:
        """Migrate, re-sort, rebuild halos, then the neighbour lists."""
        ev = self.evaluator
        self.exchange.rebuild(self.fluid, self.walls, walls_move=self.walls_move,
                              order=ev.spatial_order,
                              work=(ev.seconds, ev.units, ev.evaluations))
        self.evaluator.rebuild_lists(self.fluid)
        self._built_at(self.t)

    def _built_at(self, t: float) -> None:
        self.build_time = t
        if self.frame_motion is not None:
            self.frame_at_build = self.frame_motion.displacement(t)

    def _list_motion(self, t: float):
        """What the neighbour-list measures take besides the fluid at t
        (:meth:`Exchange.measures`): the moving walls (or None), their fastest
        speed and the frame of the motion all walls ride (or None)."""
        if not self.walls_move:
            return None, 0.0, None
        motions = self.lines.motions
        if self.frame_motion is None:
            return self.walls, fastest_wall(motions, t), None
        velocity = self.frame_motion.velocity(t)
        frame = (self.frame_motion.displacement(t) - self.frame_at_build, velocity,
                 fastest_wall(motions, t, velocity))
        return self.walls, fastest_wall(motions, t), frame

    # ------------------------------------------------------------------ budgets and output
    def budget(self) -> dict:
        """Mass, momentum and energies over all ranks (collective)."""
        par, f = self.par, self.fluid
        local = budgets.fluid_budget(f.n_owned, f.pos, f.vel, f.rho, f.mass, par.rho0, par.c0,
                                     par.gamma, 0.0, -par.gravity)
        walls = self.boundary.energy(f) if self.boundary is not None else 0.0
        tot = total(self.comm, np.append(local, [walls, f.n_owned]))
        energy = tot[3] + tot[4] + tot[5] + tot[6]
        return {"fluid_mass": tot[0], "momentum": tot[1:3], "kinetic_energy": tot[3],
                "potential_energy": tot[4], "elastic_energy": tot[5], "wall_energy": tot[6],
                "total_energy": energy, "fluid_count": int(tot[7])}

    def _wall_attrs(self) -> dict:
        """The wall lines as set up, for the file's ``/walls`` (the post-processing
        finds the walls there, and their shift in each snapshot)."""
        ln = self.lines
        return {"start": ln.starts, "end": ln.ends, "normal": ln.normals,
                "name": list(ln.names), "motion": ln.motion,
                "crossing_depth": self.guard.crossing_depth}

    def snapshot_fields(self) -> dict:
        """This rank's owned particles, fluid then walls, as written."""
        f, w = self.fluid, self.walls
        n = f.n_owned
        walls = self._wall_rows(fixed=False)
        fluid_build, wall_build = self.exchange.build_positions(f, w, self.walls_move)
        return {
            "position": np.concatenate([f.pos[:n], walls["position"]]),
            "velocity": np.concatenate([f.vel[:n], walls["velocity"]]),
            "density": np.concatenate([f.rho[:n], walls["density"]]),
            "pressure": np.concatenate([self.evaluator.fluid_pressure(f), walls["pressure"]]),
            "kind": np.concatenate([f.kind[:n], walls["kind"]]),
            "id": np.concatenate([f.ids[:n], walls["id"]]),
            "build_position": np.concatenate([fluid_build, wall_build[walls["rows"]]]),
        } | ({"step_rates": np.concatenate([f.step_rates[:n], np.zeros(
            (len(walls["rows"]), f.step_rates.shape[1]))])} if self.carries_rates else {})

    def _wall_rows(self, fixed: bool) -> dict:
        """The owned wall particles written in the snapshots (``fixed`` False: all,
        or only the moving ones when fixed walls are written once) or written
        once (``fixed`` True)."""
        w = self.walls
        nw = w.n_owned
        if self.boundary is not None:
            wall_rho, wall_p = self.boundary.wall_fields()
        else:
            wall_rho, wall_p = w.rho[:nw], np.zeros(nw)
        is_fixed = w.kind[:nw] == Kind.FIXED_WALL
        if fixed:
            rows = np.flatnonzero(is_fixed) if self.fixed_walls_once else np.zeros(0, int)
        else:
            rows = np.flatnonzero(~is_fixed) if self.fixed_walls_once else np.arange(nw)
        return {"rows": rows, "position": w.pos[:nw][rows], "velocity": w.vel[:nw][rows],
                "density": np.asarray(wall_rho)[rows], "pressure": np.asarray(wall_p)[rows],
                "kind": w.kind[:nw][rows], "id": w.ids[:nw][rows]}

    def static_fields(self) -> dict:
        """What does not change during the run, written once (``/static``)."""
        f, w = self.fluid, self.walls
        n, nw = f.n_owned, w.n_owned
        return {"id": np.concatenate([f.ids[:n], w.ids[:nw]]),
                "mass": np.concatenate([f.mass[:n], w.mass[:nw]])}

    def _write_snapshot(self) -> dict:
        if self.walls_move:
            self._move_walls(self.t)
        b = self.budget()
        attrs = dict(b)
        s = self.summary
        attrs.update(removed_count=s.removed, removed_mass=s.mass_removed,
                     # what a restart from here needs besides the particles
                     dt_last=self.dt, next_output=self.next_output,
                     output_interval=self.interval,
                     layout_changed=int(self.exchange.layout_changed),
                     build_time=self.build_time,
                     dt_min=s.dt_min, dt_max=s.dt_max, fixed_ratio=self.fixed_ratio)
        if self.walls_move:
            attrs["wall_shift"] = self.lines.shifts(self.t)
        fields = self.snapshot_fields()
        if self.case.output.precision == "single":
            # float32 snapshots; what a restart needs, in full, in /restart
            full = {k: fields[k] for k in ("id", "position", "velocity", "density",
                                           "build_position", "step_rates") if k in fields}
            fields = {k: (v.astype(np.float32) if v.dtype == np.float64 else v)
                      for k, v in fields.items() if k not in ("build_position", "step_rates")}
            self.writer.write(self.t, self.step, fields, attrs)
            self.writer.write_group("restart", full, dict(
                attrs, time=self.t, step=self.step, snapshot=f"{self.writer.count - 1:06d}"))
        else:
            self.writer.write(self.t, self.step, fields, attrs)
        self._write_probes()
        self.summary.snapshots += 1
        self.last_snapshot_time = self.t
        return b

    def _write_probes(self) -> None:
        if self.probes.active:
            self.writer.write_probes(self.probes.tables(), self.probes.descriptions())

    # ------------------------------------------------------------------ after a step
    def _check_step(self, t_before: float) -> None:
        """Guard and outflow after the step that ended at ``self.t``, and what the
        next step decides on, in one collective: the sums over ranks of [trouble
        found, particles outside, their mass, signals seen], the maxima of the
        neighbour-list measures (:meth:`Exchange.measures`) and, where the
        scheme ends a step with the rates the next one starts from, the
        smallest stable step. Then either the whole job stops at the last good
        state, or the outflow is removed."""
        f = self.fluid
        n = f.n_owned
        finding = self.guard.inspect(f, self.t, self.stepper.step_start[0], t_before)
        (x0, x1), (y0, y1) = self.box
        if len(self.keep) < n:
            self.keep = np.empty(n, dtype=np.bool_)
        keep, out_local, out_mass = self.keep[:n], 0, 0.0
        if finding is None:
            out_local = budgets.mark_leaving(n, f.pos, f.vel, f.rho, x0, x1, y0, y1, keep)
            if out_local:
                out_mass = float(f.mass[:n][~keep].sum())
        if self.walls_move:   # where the next step starts them
            self._move_walls(self.t)
        measures = self.exchange.measures(f, *self._list_motion(self.t))
        ahead = self.carries_rates and self.fixed_dt is None
        sums, maxima, smallest_dt = combine(
            self.comm, sums=[finding is not None, out_local, out_mass, *self.signals],
            maxima=measures, minima=[self._local_dt() if ahead else math.inf])
        trouble, out_count, out_mass, sigterm, sigint = sums
        self.next_measures = maxima
        # particles removed below would have counted in the stable step
        self.next_dt = float(smallest_dt[0]) if ahead and out_count == 0 else None
        limit = self.guard.outflow_limit(self.summary.fluid_particles)
        if trouble == 0 and self.guard.enabled and out_count > limit:
            finding = self.guard.outflow_finding(f, keep, int(out_count), limit)
            trouble = 1
        if trouble:
            self._stop(finding, t_before, undo=True)
        if out_count:
            self.summary.removed += int(out_count)
            self.summary.mass_removed += out_mass
            if out_local:
                f.keep_owned(keep)
            self.exchange.layout_changed = True
        if sigint or sigterm:   # acted on at the end of the step (after its snapshot)
            self.pending_signal = signal.SIGINT if sigint else signal.SIGTERM

    def _checkpoint(self, signum) -> None:
        """Every rank, on a signal: write the state at the end of this step as a
        snapshot marked ``checkpoint``, the summary, and raise :class:`Interrupted`."""
        if self.last_snapshot_time != self.t:
            self._write_snapshot()
        index = self.writer.count - 1
        self.writer.mark(index, {"checkpoint": 1})
        self.progress.close()
        self._finish()
        name = signal.Signals(signum).name
        message = (f"stopped by {name} at t = {self.t:.6g} s (step {self.step}); snapshot "
                   f"{index:06d} of {self.path} is a checkpoint; continue with: parsph "
                   f"--restart {self.path}")
        raise Interrupted(message, self.summary, int(signum))

    def _stop(self, finding, t_failed: float, undo: bool) -> None:
        """Every rank: report the step that failed (from ``t_failed``), write the
        state it started from as the last good one, and raise :class:`GuardStop`."""
        if finding is not None:
            finding.rank = self.rank
        chosen = pick(self.comm.allgather(finding))
        failed_step = self.step if undo else self.step + 1
        if undo:
            self.stepper.undo_step(self.fluid)
            self.t = t_failed
            self.step -= 1
            if self.walls_move:
                self._move_walls(self.t)
            self.stepper.settle(self.fluid)   # halos and wall values of the restored state
        where = f" on rank {chosen.rank}" if self.comm.Get_size() > 1 else ""
        message = f"step {failed_step} from t = {t_failed:.6g} s{where}: {chosen.text}"
        if self.last_snapshot_time != self.t:
            self._write_snapshot()
        index = self.writer.count - 1
        message += (f"; the last good state (t = {self.t:.6g} s, step {self.step}) is "
                    f"snapshot {index:06d} of {self.path}, marked last_good")
        self.writer.mark(index, {"last_good": 1, "guard_message": message})
        s = self.summary
        s.stopped_by_guard, s.guard_message = True, message
        self.progress.close()
        self._finish()
        raise GuardStop(message, s)

    def _finish(self) -> Summary:
        """Budgets, parallel and guard figures of the run so far, into the summary
        and the file."""
        s = self.summary
        s.wall_seconds = time.perf_counter() - self.started
        # on a shared machine the CPU time is the steadier measure of cost
        s.cpu_seconds = time.process_time() - self.cpu_started
        s.steps = self.step
        end_budget = self.budget()
        s.mass_final = end_budget["fluid_mass"]
        s.energy_final = end_budget["total_energy"]
        s.momentum_final = tuple(float(v) for v in end_budget["momentum"])
        s.dt_min = min(s.dt_min, s.dt_max)
        s.record_parallel(self.comm, self.exchange)
        if self.fixed_dt is not None:
            s.fixed_dt_ratio = float(largest(self.comm, [self.fixed_ratio])[0])
        s.record_guard(self.comm, self.guard)
        self._write_probes()
        self.writer.write_summary(s.as_attrs())
        return s


def _cut(text: str, limit: int = 80) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _fluid_from(r) -> ParticleSet:
    """The fluid particles of a restart snapshot (sorted by id)."""
    F = r.fields
    fluid = F["kind"] == Kind.FLUID
    return ParticleSet(F["position"][fluid], F["velocity"][fluid], F["density"][fluid],
                       F["mass"][fluid], F["id"][fluid], F["kind"][fluid])

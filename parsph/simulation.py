"""The time loop: the one module that ties scene, integrator, output and ranks together."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import config as cfg
from .config import CaseConfig, CaseError
from .guard import Guard, GuardStop, pick
from .integrate import PredictorCorrector, Rates, initial_dt_limit, stable_dt
from .io import SnapshotWriter, parallel_hdf5_available
from .parallel.domain import Domain
from .kernels import budgets, eos
from .kernels.rates import STATE_WIDTH
from .particles import ParticleSet
from .motion import make_motion
from .progress import Progress, want_progress
from .scene import Parameters, build_fluid, build_walls, domain_box, resolve_parameters


def world():
    """The default communicator (a serial run is a run on one rank)."""
    from mpi4py import MPI
    return MPI.COMM_WORLD


@dataclass
class Summary:
    steps: int = 0
    wall_seconds: float = 0.0
    cpu_seconds: float = 0.0
    first_step_seconds: float = 0.0
    particles: int = 0
    fluid_particles: int = 0
    dt_min: float = math.inf
    dt_max: float = 0.0
    removed: int = 0
    mass_removed: float = 0.0
    mass_initial: float = 0.0
    mass_final: float = 0.0
    energy_initial: float = 0.0
    energy_final: float = 0.0
    momentum_final: tuple = (0.0, 0.0)
    snapshots: int = 0
    output: str = ""
    ranks: int = 1
    rebuilds: int = 0
    rebalances: int = 0
    migrated: int = 0
    comm_seconds: float = 0.0
    imbalance_mean: float = 1.0
    imbalance_max: float = 1.0
    largest_density_deviation: float = math.nan
    largest_speed: float = math.nan
    closest_wall_approach: float = math.nan
    stopped_by_guard: bool = False
    fixed_dt_ratio: float = math.nan
    guard_message: str = ""

    @property
    def particle_steps_per_second(self) -> float:
        """Fluid particle-steps per second of the loop, compile time excluded
        (the first step, which compiles or loads the kernels, is left out)."""
        loop = self.wall_seconds - self.first_step_seconds
        return self.fluid_particles * max(self.steps - 1, 0) / loop if loop > 0 else 0.0

    def as_attrs(self) -> dict:
        out = dict(self.__dict__)
        out["momentum_final"] = np.asarray(self.momentum_final)
        out["particle_steps_per_second"] = self.particle_steps_per_second
        return out

    def lines(self) -> list:
        lost = (f"{self.removed} fluid particles left the domain "
                f"({self.mass_removed:.6g} kg, {100 * self.mass_removed / self.mass_initial:.3g}% "
                f"of the water)") if self.mass_initial > 0 else "no water"
        de = self.energy_final - self.energy_initial
        return [
            f"steps {self.steps}, wall time {self.wall_seconds:.2f} s, CPU time of rank 0 "
            f"{self.cpu_seconds:.2f} s "
            f"(first step, with kernel compilation or loading: {self.first_step_seconds:.2f} s)",
            f"{self.fluid_particles} fluid + {self.particles - self.fluid_particles} wall particles, "
            f"{self.particle_steps_per_second / 1e6:.3f} million fluid particle-steps/s, "
            f"dt {self.dt_min:.3g} to {self.dt_max:.3g} s",
            f"mass lost through outflow: {lost}; mass kept "
            f"{self.mass_final:.9g} of {self.mass_initial:.9g} kg",
            f"energy {self.energy_initial:.6g} -> {self.energy_final:.6g} J "
            f"(change {de:+.4g} J); final momentum ({self.momentum_final[0]:.4g}, "
            f"{self.momentum_final[1]:.4g}) kg m/s",
            f"largest |rho/rho0 - 1| {self.largest_density_deviation:.3g}, largest speed "
            f"{self.largest_speed:.4g} m/s, closest approach of the fluid to a wall line "
            f"{self.closest_wall_approach:.3g} m",
            *([f"the fixed time step reached {self.fixed_dt_ratio:.3g} times the stable "
               f"estimate of the flow" + (" (above 1: consider time.dt: auto)"
                                          if self.fixed_dt_ratio > 1 else "")]
              if math.isfinite(self.fixed_dt_ratio) else []),
            f"{self.snapshots} snapshots in {self.output}"
            + (" (the last one is the last good state)" if self.stopped_by_guard else ""),
        ] + ([f"{self.ranks} ranks: {self.rebuilds} neighbour-list rebuilds, "
              f"{self.rebalances} rebalances, {self.migrated} particles migrated; "
              f"communication {self.comm_seconds:.2f} s "
              f"({100 * self.comm_seconds / max(self.wall_seconds, 1e-9):.1f}% of the wall time, "
              f"rank 0); load imbalance (max/mean fluid per rank) mean "
              f"{self.imbalance_mean:.3f}, max {self.imbalance_max:.3f}"]
             if self.ranks > 1 else [])


def output_path(case: CaseConfig, override=None) -> Path:
    path = Path(override or case.output.path or f"{case.name}.h5")
    if not path.parent.exists() and str(path.parent) not in ("", "."):
        raise CaseError(f"output.path = {str(path)!r}: directory {str(path.parent)!r} does not exist")
    return path


class Simulation:
    """Builds the scene of a validated case and runs it to ``time.end``.

    All validation that can refuse the case (geometry, a fixed step past the
    stable limit, the output path) happens in the constructor, before any file
    is touched.
    """

    def __init__(self, case: CaseConfig, comm=None, output=None, progress_stream=None,
                 log=print):
        self.case = case
        self.comm = comm if comm is not None else world()
        self.rank = self.comm.Get_rank()
        self.log = log if self.rank == 0 else (lambda *a, **k: None)
        self.par: Parameters = resolve_parameters(case)
        self.fluid: ParticleSet = build_fluid(case, self.par)
        self.walls: ParticleSet = build_walls(case, self.par, len(self.fluid), self.fluid)
        self.box = domain_box(case, self.par)
        self.fixed_dt = None if case.time.dt == cfg.AUTO else float(case.time.dt)
        limit = initial_dt_limit(self.par, float(self.fluid.rho.max(initial=self.par.rho0)),
                                 case.time.cfl, case.time.force_factor)
        self.initial_limit = limit
        if self.fixed_dt is not None and self.fixed_dt > limit:
            raise CaseError(
                f"time.dt = {self.fixed_dt:g}: above the stable limit {limit:.3g} s "
                f"(min of {case.time.cfl:g} h / c0 and {case.time.force_factor:g} sqrt(h / g), "
                f"h = {self.par.h:g} m, c0 = {self.par.c0:.4g} m/s); "
                f"use time.dt <= {limit:.3g} or --set time.dt=auto")
        self.path = output_path(case, output)
        skin = case.particles.skin * self.par.h
        par = self.par
        wall_reach = par.support if par.boundary == "dummy" else par.r0
        # dummy walls in the halo need all the fluid within 2h of themselves
        fluid_halo = par.support + skin + (par.support if par.boundary == "dummy" else 0.0)
        self.domain = Domain(self.comm, fluid_halo=fluid_halo, wall_halo=wall_reach + skin,
                             skin=skin, rebalance_threshold=case.parallel.rebalance,
                             log=self.log)
        self.domain.distribute(self.fluid, self.walls)
        self.motions = [make_motion(case.motions[name]) for name in case.motions]
        self.guard = Guard(case, self.par, limit, self.motions)
        self.walls_move = any(w.motion for w in case.walls)
        self.rates = Rates(self.par, self.walls, skin=skin,
                           origin=(self.box[0][0], self.box[1][0]), has_walls=bool(case.walls))
        # a scene without moving walls never calls into wall motion
        self.stepper = PredictorCorrector(self.rates, refresh_halo=self.domain.refresh,
                                          move_walls=self._move_walls if self.walls_move
                                          else None)
        self.progress = Progress(case.time.end, self.rank == 0 and want_progress(
            case.output.progress, progress_stream), stream=progress_stream)
        self.writer = None
        self.t = 0.0
        self.step = 0
        self.last_snapshot_time = None
        self.summary = Summary(output=str(self.path))

    # ------------------------------------------------------------------ walls
    def _move_walls(self, t: float) -> None:
        """Put every moving wall entry (owned and halo) where its motion has it at t:
        the exact integral of the prescribed velocity, computed alike on every rank."""
        w = self.walls
        for k, motion in enumerate(self.motions):
            mine = w.motion == k
            w.pos[mine] = w.origin[mine] + motion.displacement(t)
            w.vel[mine] = motion.velocity(t)
            if self.rates.dummy_walls:
                self.rates.wall_acc[mine] = motion.acceleration(t)

    def _wall_speed(self, t: float) -> float:
        return max((float(np.linalg.norm(m.velocity(t))) for m in self.motions), default=0.0)

    # ------------------------------------------------------------------ ranks
    def _rebuild(self) -> None:
        """Migrate, re-sort, rebuild halos, then the neighbour lists."""
        self.domain.rebuild(self.fluid, self.walls, walls_move=self.walls_move,
                            arrange=self.rates.sort)
        self.rates.rebuild_lists(self.fluid)

    def _sum(self, values) -> np.ndarray:
        return _allreduce(self.comm, values, "SUM")

    # ------------------------------------------------------------------ budgets
    def budget(self) -> dict:
        par, f = self.par, self.fluid
        local = budgets.fluid_budget(f.n_owned, f.pos, f.vel, f.rho, f.mass, par.rho0, par.c0,
                                     par.gamma, 0.0, -par.gravity)
        lj = self.rates.wall_potential(f)
        tot = self._sum(np.append(local, [lj, f.n_owned]))
        energy = tot[3] + tot[4] + tot[5] + tot[6]
        return {"fluid_mass": tot[0], "momentum": tot[1:3], "kinetic_energy": tot[3],
                "potential_energy": tot[4], "elastic_energy": tot[5], "wall_energy": tot[6],
                "total_energy": energy, "fluid_count": int(tot[7])}

    # ------------------------------------------------------------------ output
    def _write_snapshot(self) -> None:
        if self.walls_move:
            self._move_walls(self.t)
        f, w, par = self.fluid, self.walls, self.par
        n, nw = f.n_owned, w.n_owned
        pressure = np.empty(n)
        eos.pack_state(n, f.pos, f.vel, f.mass, f.rho, par.rho0, par.c0, par.gamma,
                       np.empty((n, STATE_WIDTH)), pressure)
        wall_rho, wall_p = w.rho[:nw], np.zeros(nw)
        if self.rates.dummy_walls:   # as in the last evaluation of the rates
            wall_rho, wall_p = self.rates.wall_rho[:nw], self.rates.wall_p[:nw]
        fields = {
            "position": np.concatenate([f.pos[:n], w.pos[:nw]]),
            "velocity": np.concatenate([f.vel[:n], w.vel[:nw]]),
            "density": np.concatenate([f.rho[:n], wall_rho]),
            "pressure": np.concatenate([pressure, wall_p]),
            "mass": np.concatenate([f.mass[:n], w.mass[:nw]]),
            "kind": np.concatenate([f.kind[:n], w.kind[:nw]]),
            "id": np.concatenate([f.ids[:n], w.ids[:nw]]),
        }
        b = self.budget()
        attrs = {k: v for k, v in b.items()}
        attrs["removed_count"] = self.summary.removed
        attrs["removed_mass"] = self.summary.mass_removed
        self.writer.write(self.t, self.step, fields, attrs)
        self.summary.snapshots += 1
        self.last_snapshot_time = self.t
        return b

    # ------------------------------------------------------------------ after a step
    def _check_step(self, t_before: float) -> None:
        """Guard and outflow after the step that ended at ``self.t``: one sum over
        ranks of [trouble found, particles outside, their mass]; then either the
        whole job stops at the last good state, or the outflow is removed."""
        f = self.fluid
        n = f.n_owned
        finding = self.guard.inspect(f, self.t)
        (x0, x1), (y0, y1) = self.box
        keep, out_mass = None, 0.0
        if finding is None and budgets.count_outside(f.pos, n, x0, x1, y0, y1):
            p = f.pos[:n]
            keep = (p[:, 0] >= x0) & (p[:, 0] <= x1) & (p[:, 1] >= y0) & (p[:, 1] <= y1)
            out_mass = float(f.mass[:n][~keep].sum())
        out_local = 0 if keep is None else int(n - keep.sum())
        trouble, out_count, out_mass = self._sum([finding is not None, out_local, out_mass])
        limit = self.guard.outflow_limit(self.summary.fluid_particles)
        if trouble == 0 and self.guard.enabled and out_count > limit:
            finding = self.guard.outflow_finding(f, self.box, int(out_count), limit)
            trouble = 1
        if trouble:
            self._stop(finding, t_before, undo=True)
        if out_count:
            self.summary.removed += int(out_count)
            self.summary.mass_removed += out_mass
            if keep is not None:
                f.keep_owned(keep)
            self.domain.layout_changed = True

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
            self.stepper.start_step(self.fluid)   # halos and wall values of the restored state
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

    # ------------------------------------------------------------------ loop
    def run(self) -> Summary:
        case, s = self.case, self.summary
        self.writer = SnapshotWriter(self.path, self.comm, cfg.to_yaml(case), case.name,
                                     self.par.as_attrs())
        if not parallel_hdf5_available():
            self.log("note: h5py has no MPI support; snapshots are gathered and written by rank 0")
        self._rebuild()   # lists and halos exist before anything reads them
        s.particles = int(self._sum([self.fluid.n_owned + self.walls.n_owned])[0])
        s.fluid_particles = int(self._sum([self.fluid.n_owned])[0])
        start_budget = self._write_snapshot()
        s.mass_initial = start_budget["fluid_mass"]
        s.energy_initial = start_budget["total_energy"]
        interval = case.output.interval
        next_out = 1
        t_end = case.time.end
        self.started = time.perf_counter()
        self.cpu_started = time.process_time()
        self.fixed_ratio = 0.0
        dt = self.fixed_dt or self.initial_limit
        while self.t < t_end * (1.0 - 1e-12):
            if self.walls_move:
                self._move_walls(self.t)
            rebuilt = self.domain.rebuild_due(self.fluid, dt, self.walls if self.walls_move
                                              else None, self._wall_speed(self.t))
            if rebuilt:
                self._rebuild()
            self.stepper.start_step(self.fluid, halo_fresh=rebuilt)
            local = stable_dt(self.par, self.rates, self.fluid.n_owned, case.time.cfl,
                              case.time.force_factor)   # inf when this rank owns no fluid
            dt = self.fixed_dt
            if dt is not None:
                # a fixed step is not adapted: watch how close the flow takes it
                # to the limit (the largest ratio over ranks is taken at the end)
                self.fixed_ratio = max(self.fixed_ratio, dt / local)
            else:
                dt = float(_allreduce(self.comm, [local], "MIN")[0])
                if not math.isfinite(dt):  # no fluid left anywhere
                    dt = min(next_out * interval, t_end) - self.t
            t_target = min(next_out * interval, t_end)
            landing = self.t + dt >= t_target * (1.0 - 1e-12)
            if landing:
                dt = t_target - self.t
            elif self.fixed_dt is None and self.guard.enabled and dt < self.guard.dt_floor:
                self._stop(self.guard.dt_finding(self.fluid, self.rates, self.par, case.time.cfl,
                                                 case.time.force_factor, dt),
                           self.t, undo=False)
            t_before = self.t
            self.stepper.finish_step(self.fluid, dt, self.t)
            self.t = t_target if landing else self.t + dt
            self.step += 1
            if not landing:  # steps shortened to land on an output time do not count
                s.dt_min = min(s.dt_min, dt)
            s.dt_max = max(s.dt_max, dt)
            self._check_step(t_before)
            if self.step == 1:
                s.first_step_seconds = time.perf_counter() - self.started
            if landing and t_target == next_out * interval:
                self._write_snapshot()
                next_out += 1
            self.progress.update(self.t, self.step, dt)
        self.progress.close()
        if self.t != self.last_snapshot_time:
            self._write_snapshot()
        return self._finish()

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
        d = self.domain
        s.ranks = self.comm.Get_size()
        s.rebuilds, s.rebalances = d.rebuilds, d.rebalances
        s.migrated = int(self._sum([d.migrated])[0])
        s.comm_seconds = d.comm_seconds
        s.imbalance_mean = float(np.mean(d.imbalance_history))
        s.imbalance_max = float(np.max(d.imbalance_history))
        if self.fixed_dt is not None:
            s.fixed_dt_ratio = float(_allreduce(self.comm, [self.fixed_ratio], "MAX")[0])
        g = self.guard
        if g.enabled:
            dev, speed, approach = _allreduce(
                self.comm, [g.largest_deviation, g.largest_speed, -g.closest_approach], "MAX")
            s.largest_density_deviation, s.largest_speed = dev, speed
            s.closest_wall_approach = -approach if g.check_walls else math.nan
        self.writer.write_summary(s.as_attrs())
        return s


def _allreduce(comm, values, op: str) -> np.ndarray:
    """Exact SUM, MIN or MAX of ``values`` over ranks (buffer-based, no pickling)."""
    from mpi4py import MPI
    buf = np.array(values, dtype=np.float64)
    comm.Allreduce(MPI.IN_PLACE, buf, op=getattr(MPI, op))
    return buf

"""HDF5 output: one file per run, one group per snapshot.

Layout::

    /                      attrs: parsph_version, case (resolved YAML), case_name
    /parameters            attrs: derived numbers (h, c0, r0, D, ...)
    /walls                 attrs: the wall lines as set up: start (W, 2), end (W, 2),
                           normal (W, 2) into the water, name (W), motion (W) (-1:
                           fixed), crossing_depth (m behind a line that is through it)
    /static                id, mass: what does not change during the run, once
    /fixed                 fixed wall particles whose fields never change (Lennard-Jones
                           walls): id, position, velocity, density, pressure, kind, once;
                           readers append them to every snapshot
    /restart               (single precision only) the full-precision state of the
                           latest snapshot, for a restart
    /snapshots/NNNNNN      attrs: time, step, and the budgets at that time;
                           wall_shift (W, D), the walls' displacement, when walls move;
                           wall_start, wall_end, wall_normal (W, D) when some turn
                           (3D: wall_edges (W, 2, 3), the rectangles' turned edges)
        position (N, 2)  velocity (N, 2)  density (N)  pressure (N)
        kind (N) int8    id (N) int64     build_position (N, 2)
        step_rates (N, 5)  (time.scheme kick_drift_kick: the rates carried to the
                           next step, for a restart; for walls the d rho/dt
                           that dynamic walls carry, zeros else)
                           (mass is in /static; readers put it back by id)
    /probes                time (K,) and one dataset (K,) per probe (attrs: kind,
                           at or x, unit), rewritten with every snapshot
    /summary               attrs: written once the run has ended (or was
                           stopped by the guard: ``stopped_by_guard``,
                           ``guard_message``; the snapshot of the last good
                           state then has ``last_good = 1``)

Every rank writes its own particles into a contiguous slice of each dataset,
the offsets given by an exclusive scan of the counts, collectively through
h5py's ``mpio`` driver. A serial run is the same on one rank. When h5py was
built without MPI, the slices are gathered and written by rank 0 instead.

The file is closed after each snapshot, so a snapshot once written stays
complete and readable even if the run is killed later. Rank 0 then rewrites
the XDMF index beside it (:mod:`parsph.io.xdmf`).
"""

from __future__ import annotations

import contextlib
import shutil
from pathlib import Path

import h5py
import numpy as np

from .. import __version__, fields
from . import xdmf

SNAPSHOT_FIELDS = fields.SNAPSHOT_DATASETS
#: Written with every snapshot for a restart: where each particle was when the
#: neighbour lists in use were built (the next steps' sums run in that order).
RESTART_FIELDS = (fields.BUILD_POSITION,)


class OutputError(RuntimeError):
    """The output file could not be written (a full disk, a vanished directory):
    the snapshots written before are complete; ``complete`` is their count."""

    def __init__(self, message: str, complete: int):
        super().__init__(message)
        self.complete = complete


def _failure(path, what: str, err: OSError, complete: int) -> OutputError:
    detail = " ".join(str(err).split())
    for known in ("No space left on device", "Disk quota exceeded", "Read-only file system",
                  "Permission denied"):
        if known in detail:
            detail = known
            break
    else:
        # HDF5 says only that the write failed: say why when the disk is full
        try:
            free = shutil.disk_usage(Path(path).resolve().parent).free
        except OSError:
            free = None
        if free is not None and free < 2**20:
            detail = f"No space left on device: {free // 1024} KiB free; HDF5: {detail}"
    return OutputError(f"cannot write {what} of {path} ({detail[:200]})", complete)


def parallel_hdf5_available() -> bool:
    return bool(h5py.get_config().mpi)


class SnapshotWriter:
    """Writes the run's file; every rank of ``comm`` calls every method."""

    def __init__(self, path, comm, case_yaml: str, case_name: str, parameters: dict,
                 walls: dict = None, run_attrs: dict = None, append_after: int = None):
        """A new file, or with ``append_after`` = k an existing one continued
        after its snapshot k (later, incomplete snapshots are dropped; the case
        is updated to ``case_yaml``)."""
        self.path = str(path)
        self.comm = comm
        self.collective = parallel_hdf5_available()
        self.count = 0
        #: what the XDMF index lists (kept here, so that it is written without
        #: opening the file while other ranks may be writing it)
        self.entries = []
        self.grids = []   # the entries' grids in the index, each made once
        self.fixed = {}   # {field: (shape, dtype)} of /fixed, for the index
        if append_after is not None:
            self.count = append_after + 1
            if comm.Get_rank() == 0:
                self.entries = [e for e in xdmf.read_entries(self.path)
                                if int(e[0]) <= append_after]
                self.fixed = xdmf.read_fixed(self.path)
                self.grids = [xdmf.snapshot_grid(Path(self.path).name, e)
                              for e in self.entries]
            comm.Barrier()
            with self._open("a") as f:
                if f is not None:
                    f.attrs["case"] = case_yaml
                    for name in sorted(f["snapshots"]):
                        if int(name) > append_after:
                            del f["snapshots"][name]
                    if "summary" in f:
                        del f["summary"]
            return
        with self._open("w") as f:
            if f is not None:
                f.attrs["parsph_version"] = __version__
                f.attrs["case"] = case_yaml
                f.attrs["case_name"] = case_name
                f.attrs["ranks"] = comm.Get_size()
                for k, v in (run_attrs or {}).items():
                    f.attrs[k] = v
                grp = f.create_group("parameters")
                for k, v in parameters.items():
                    grp.attrs[k] = v
                grp = f.create_group("walls")
                for k, v in (walls or {}).items():
                    grp.attrs[k] = v
                f.create_group("snapshots")

    def _open(self, mode):
        if self.collective:
            return h5py.File(self.path, mode, driver="mpio", comm=self.comm)
        if self.comm.Get_rank() == 0:
            return h5py.File(self.path, mode)
        return _NoFile()

    def write(self, time: float, step: int, fields: dict, attrs: dict) -> None:
        """Write one snapshot of this rank's owned particles (``fields`` holds
        every name in :data:`SNAPSHOT_FIELDS` and :data:`RESTART_FIELDS`); the
        snapshot is marked ``complete`` once all of it is written. Raises
        :class:`OutputError` when the file cannot be written."""
        name = f"snapshots/{self.count:06d}"
        with self._writing(f"snapshot {self.count:06d}"):
            total = self._write_group(name, fields, dict(attrs, time=time, step=step))
            if self.comm.Get_rank() == 0:
                shapes = {k: ((total,) + np.shape(fields[k])[1:], np.asarray(fields[k]).dtype)
                          for k in fields}
                self.entries.append(xdmf.entry(name.split("/")[-1], time, shapes))
                self.grids.append(xdmf.snapshot_grid(Path(self.path).name, self.entries[-1]))
                xdmf.write_xdmf(self.path, entries=self.entries, fixed=self.fixed,
                                grids=self.grids)
        self.count += 1

    @contextlib.contextmanager
    def _writing(self, what: str):
        """Turn an OSError while writing ``what`` into an :class:`OutputError`."""
        try:
            yield
        except OSError as err:
            raise _failure(self.path, what, err, self.count) from None

    def write_group(self, name: str, fields: dict, attrs: dict) -> None:
        """Write (or replace) group ``name`` with this rank's rows of ``fields``
        (``/static``, written once; ``/restart``, the latest full-precision state
        of a run written in single precision)."""
        with self._writing(f"/{name}"):
            total = self._write_group(name, fields, attrs, replace=True)
        if name == "fixed" and total:
            self.fixed = {k: ((total,) + np.shape(v)[1:], np.asarray(v).dtype)
                          for k, v in fields.items()}

    def _write_group(self, name: str, fields: dict, attrs: dict, replace: bool = False) -> int:
        """Every rank's rows of ``fields`` into contiguous slices of the group's
        datasets; returns the total number of rows."""
        comm = self.comm
        n_local = len(next(iter(fields.values())))
        counts = comm.allgather(n_local)
        offset = sum(counts[: comm.Get_rank()])
        total = sum(counts)
        if not self.collective:
            gathered = {k: comm.gather(np.asarray(fields[k]), root=0) for k in fields}
            if comm.Get_rank() == 0:
                fields = {k: np.concatenate(v) for k, v in gathered.items()}
                offset, n_local = 0, total
        with self._open("a") as f:
            if f is not None:
                if replace and name in f:
                    del f[name]
                grp = f.create_group(name)
                for k, v in attrs.items():
                    grp.attrs[k] = v
                # h5py skips the write of an empty selection, so a collective write
                # would wait for ever on a rank that owns nothing: then every rank
                # writes independently
                collective = self.collective and min(counts) > 0
                for k in fields:
                    data = np.asarray(fields[k])
                    dset = grp.create_dataset(k, shape=(total,) + data.shape[1:], dtype=data.dtype)
                    if collective:
                        with dset.collective:
                            dset[offset:offset + n_local] = data
                    elif n_local:
                        dset[offset:offset + n_local] = data
                grp.attrs["complete"] = 1
        return total

    def mark(self, index: int, attrs: dict) -> None:
        """Add attributes to snapshot ``index`` (0-based) already written."""
        with self._writing(f"the marks of snapshot {index:06d}"), self._open("a") as f:
            if f is not None:
                grp = f[f"snapshots/{index:06d}"]
                for k, v in attrs.items():
                    grp.attrs[k] = v

    def write_probes(self, tables: dict, descriptions: dict) -> None:
        """Replace ``/probes``: ``time`` (K,) and one dataset (K,) per probe, its
        kind, place and unit as attributes (every rank calls it with the same
        tables; rank 0 writes the values)."""
        with self._writing("the probes"):
            with self._open("a") as f:
                if f is None:
                    return
                if "probes" in f:
                    del f["probes"]
                grp = f.create_group("probes")
                for name, values in tables.items():
                    dset = grp.create_dataset(name, shape=values.shape, dtype=values.dtype)
                    for k, v in descriptions.get(name, {"unit": "s"}).items():
                        dset.attrs[k] = v
                    if self.comm.Get_rank() == 0 or not self.collective:
                        dset[...] = values

    def write_summary(self, attrs: dict) -> None:
        with self._writing("the summary"), self._open("a") as f:
            if f is not None:
                grp = f.require_group("summary")
                for k, v in attrs.items():
                    grp.attrs[k] = v


class _NoFile:
    """Stands in for the file on ranks that do not write (gather mode)."""

    def __enter__(self):
        return None

    def __exit__(self, *exc):
        return False


# --------------------------------------------------------------------------- reading

def snapshot_names(path, complete_only: bool = False) -> list:
    """Names of the snapshots in a file, in order; with ``complete_only`` those
    whose writing finished (a run killed while writing leaves one that did not)."""
    with h5py.File(path, "r") as f:
        names = sorted(f["snapshots"].keys())
        if complete_only:
            names = [n for n in names if f["snapshots"][n].attrs.get("complete", 0) == 1]
        return names


def read_snapshot(path, name_or_index=-1, sort_by_id: bool = True) -> dict:
    """One snapshot as a dict of arrays plus ``time``, ``step`` and its attributes.

    Rows are sorted by particle id unless ``sort_by_id`` is False, so files written
    by any number of ranks read back the same.
    """
    with h5py.File(path, "r") as f:
        snaps = f["snapshots"]
        name = name_or_index if isinstance(name_or_index, str) else sorted(snaps)[name_or_index]
        grp = snaps[name]
        out = group_rows(f, grp, SNAPSHOT_FIELDS + RESTART_FIELDS)
        fields = list(out)
        out.update({k: grp.attrs[k] for k in grp.attrs})
        out["name"] = name
    if sort_by_id:
        order = np.argsort(out["id"], kind="stable")
        for k in fields:
            out[k] = out[k][order]
    return out


def group_rows(f, group, names) -> dict:
    """The datasets ``names`` of a snapshot-like ``group`` of the open file ``f``,
    rows as stored, with what was written once put back: the fixed walls of
    ``/fixed`` appended (their ``build_position`` is their position), and the
    masses from ``/static`` by id."""
    out = {k: group[k][...] for k in names if k in group}
    if "fixed" in f:
        fixed = f["fixed"]
        n_fixed = len(fixed["position"])
        for k in list(out):
            if k in fixed or k == "build_position":
                extra = fixed[k if k in fixed else "position"][...]
            else:   # a field fixed walls do not have (the time scheme's rates): zeros
                extra = np.zeros((n_fixed,) + out[k].shape[1:])
            out[k] = np.concatenate([out[k], extra.astype(out[k].dtype)])
    if "mass" in names and "mass" not in out:
        static = static_fields(f)
        if static:
            out["mass"] = static["mass"][np.searchsorted(static["id"], out["id"])]
    return out


def static_fields(f) -> dict:
    """``/static`` of an open file, sorted by id ({} when there is none)."""
    if "static" not in f:
        return {}
    data = {k: f["static"][k][...] for k in f["static"]}
    order = np.argsort(data["id"], kind="stable")
    return {k: v[order] for k, v in data.items()}


def read_probes(path) -> dict:
    """{'time': (K,), name: (K,)} of a file's ``/probes`` (empty if it has none)."""
    with h5py.File(path, "r") as f:
        if "probes" not in f:
            return {}
        return {k: f["probes"][k][...] for k in f["probes"]}


def read_probe_kinds(path) -> dict:
    """{name: kind} of a file's probes ('pressure', 'elevation', 'force'; empty
    if it has none)."""
    with h5py.File(path, "r") as f:
        if "probes" not in f:
            return {}
        return {k: str(v.attrs["kind"]) for k, v in f["probes"].items() if "kind" in v.attrs}


def read_times(path) -> np.ndarray:
    with h5py.File(path, "r") as f:
        return np.array([f["snapshots"][n].attrs["time"] for n in sorted(f["snapshots"])])


def read_attrs(path, group: str = "/") -> dict:
    with h5py.File(path, "r") as f:
        return dict(f[group].attrs)

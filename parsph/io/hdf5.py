"""HDF5 output: one file per run, one group per snapshot.

Layout::

    /                      attrs: parsph_version, case (resolved YAML), case_name
    /parameters            attrs: derived numbers (h, c0, r0, D, ...)
    /walls                 attrs: the wall lines as set up: start (W, 2), end (W, 2),
                           normal (W, 2) into the water, name (W), motion (W) (-1:
                           fixed), crossing_depth (m behind a line that is through it)
    /snapshots/NNNNNN      attrs: time, step, and the budgets at that time;
                           wall_shift (W, 2), the walls' displacement, when walls move
        position (N, 2)  velocity (N, 2)  density (N)  pressure (N)
        mass (N)         kind (N) int8    id (N) int64
    /summary               attrs: written once the run has ended (or was
                           stopped by the guard: ``stopped_by_guard``,
                           ``guard_message``; the snapshot of the last good
                           state then has ``last_good = 1``)

Every rank writes its own particles into a contiguous slice of each dataset,
the offsets given by an exclusive scan of the counts, collectively through
h5py's ``mpio`` driver. A serial run is the same on one rank. When h5py was
built without MPI, the slices are gathered and written by rank 0 instead.

The file is closed after each snapshot, so a snapshot once written stays
complete and readable even if the run is killed later.
"""

from __future__ import annotations

import h5py
import numpy as np

from .. import __version__

SNAPSHOT_FIELDS = ("position", "velocity", "density", "pressure", "mass", "kind", "id")


def parallel_hdf5_available() -> bool:
    return bool(h5py.get_config().mpi)


class SnapshotWriter:
    """Writes the run's file; every rank of ``comm`` calls every method."""

    def __init__(self, path, comm, case_yaml: str, case_name: str, parameters: dict,
                 walls: dict = None):
        self.path = str(path)
        self.comm = comm
        self.collective = parallel_hdf5_available()
        self.count = 0
        with self._open("w") as f:
            if f is not None:
                f.attrs["parsph_version"] = __version__
                f.attrs["case"] = case_yaml
                f.attrs["case_name"] = case_name
                f.attrs["ranks"] = comm.Get_size()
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
        every name in :data:`SNAPSHOT_FIELDS`)."""
        comm = self.comm
        n_local = len(fields["id"])
        counts = comm.allgather(n_local)
        offset = sum(counts[: comm.Get_rank()])
        total = sum(counts)
        if not self.collective:
            gathered = {k: comm.gather(np.asarray(fields[k]), root=0) for k in SNAPSHOT_FIELDS}
            if comm.Get_rank() == 0:
                fields = {k: np.concatenate(v) for k, v in gathered.items()}
                offset, n_local = 0, total
        name = f"snapshots/{self.count:06d}"
        with self._open("a") as f:
            if f is not None:
                grp = f.create_group(name)
                grp.attrs["time"] = time
                grp.attrs["step"] = step
                for k, v in attrs.items():
                    grp.attrs[k] = v
                # h5py skips the write of an empty selection, so a collective write
                # would wait for ever on a rank that owns nothing: then every rank
                # writes independently
                collective = self.collective and min(counts) > 0
                for k in SNAPSHOT_FIELDS:
                    data = np.asarray(fields[k])
                    dset = grp.create_dataset(k, shape=(total,) + data.shape[1:], dtype=data.dtype)
                    if collective:
                        with dset.collective:
                            dset[offset:offset + n_local] = data
                    elif n_local:
                        dset[offset:offset + n_local] = data
        self.count += 1

    def mark(self, index: int, attrs: dict) -> None:
        """Add attributes to snapshot ``index`` (0-based) already written."""
        with self._open("a") as f:
            if f is not None:
                grp = f[f"snapshots/{index:06d}"]
                for k, v in attrs.items():
                    grp.attrs[k] = v

    def write_summary(self, attrs: dict) -> None:
        with self._open("a") as f:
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

def snapshot_names(path) -> list:
    with h5py.File(path, "r") as f:
        return sorted(f["snapshots"].keys())


def read_snapshot(path, name_or_index=-1, sort_by_id: bool = True) -> dict:
    """One snapshot as a dict of arrays plus ``time``, ``step`` and its attributes.

    Rows are sorted by particle id unless ``sort_by_id`` is False, so files written
    by any number of ranks read back the same.
    """
    with h5py.File(path, "r") as f:
        snaps = f["snapshots"]
        name = name_or_index if isinstance(name_or_index, str) else sorted(snaps)[name_or_index]
        grp = snaps[name]
        out = {k: grp[k][...] for k in SNAPSHOT_FIELDS}
        out.update({k: grp.attrs[k] for k in grp.attrs})
        out["name"] = name
    if sort_by_id:
        order = np.argsort(out["id"], kind="stable")
        for k in SNAPSHOT_FIELDS:
            out[k] = out[k][order]
    return out


def read_times(path) -> np.ndarray:
    with h5py.File(path, "r") as f:
        return np.array([f["snapshots"][n].attrs["time"] for n in sorted(f["snapshots"])])


def read_attrs(path, group: str = "/") -> dict:
    with h5py.File(path, "r") as f:
        return dict(f[group].attrs)

"""Reading and writing parsph output files (HDF5, and the XDMF index beside them)."""

from .hdf5 import (RESTART_FIELDS, SNAPSHOT_FIELDS, OutputError, SnapshotWriter,
                   parallel_hdf5_available, read_attrs, read_probe_kinds, read_probes,
                   read_snapshot, read_times, snapshot_names)

__all__ = ["OutputError", "RESTART_FIELDS", "SNAPSHOT_FIELDS", "SnapshotWriter",
           "parallel_hdf5_available", "read_attrs", "read_probe_kinds", "read_probes",
           "read_snapshot", "read_times", "snapshot_names"]

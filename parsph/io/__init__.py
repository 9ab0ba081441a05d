"""Reading and writing parsph output files (HDF5)."""

from .hdf5 import (SNAPSHOT_FIELDS, SnapshotWriter, parallel_hdf5_available, read_attrs,
                   read_snapshot, read_times, snapshot_names)

__all__ = ["SNAPSHOT_FIELDS", "SnapshotWriter", "parallel_hdf5_available", "read_attrs",
           "read_snapshot", "read_times", "snapshot_names"]

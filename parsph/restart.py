"""Restart: continue a run from a snapshot of its own file, with nothing else.

Every snapshot holds what the next steps depend on: the particle states, the
positions at which the neighbour lists in use were built (``build_position``:
the pair sums run in the order those lists give, so the continued run rebuilds
them from there), with the kick-drift-kick scheme the rates each particle
carries into the next step (``step_rates``), the length of the last step (it enters the next rebuild
decision), whether a rebuild is due, the next output time, and the run's
counters. The case is in the file's root attributes. A continued run then
gives the same particle states, bit for bit, as the run that was not
interrupted, on any number of ranks.

Only ``time.end``, ``output.*``, ``guard.*`` and ``parallel.*`` may change on a
restart; anything else is refused, as is a file that is not a parsph output
or lacks what a restart needs, before the file is touched.
"""

from __future__ import annotations

from dataclasses import dataclass

import h5py
import numpy as np

from .config import CaseError, apply_override, changed_keys, parse_case, parse_yaml
from .io.hdf5 import group_rows

#: Keys (dotted prefixes) a restart may change.
MAY_CHANGE = ("time.end", "output.", "guard.", "parallel.")

#: Snapshot attributes a restart reads (besides time and step).
STATE_ATTRS = ("dt_last", "next_output", "layout_changed", "removed_count", "removed_mass",
               "dt_min", "dt_max", "fixed_ratio")
#: Root attributes of the run as first started.
RUN_ATTRS = ("initial_fluid_count", "initial_particles", "initial_fluid_mass",
             "initial_energy")


@dataclass
class RestartState:
    """One snapshot of a run, read back for continuing it (arrays sorted by id)."""
    path: str
    index: int
    name: str
    time: float
    step: int
    fields: dict
    attrs: dict
    run: dict
    later: int   # complete snapshots after this one in the file

    def rows(self, ids: np.ndarray) -> np.ndarray:
        """Row of each of ``ids`` in :attr:`fields`."""
        return np.searchsorted(self.fields["id"], ids)


def _refuse(path, text) -> CaseError:
    return CaseError(f"--restart {path}: {text}; the file is left as it was")


def read_case(path):
    """The case stored in a run's file, as raw data (a mapping)."""
    try:
        with h5py.File(path, "r") as f:
            text = f.attrs.get("case")
    except (OSError, ValueError) as err:
        raise _refuse(path, f"cannot be read as HDF5 ({err})") from None
    if text is None:
        raise _refuse(path, "not a parsph output file (no case stored)")
    if isinstance(text, bytes):
        text = text.decode()
    return parse_yaml(text, f"--restart {path}: the stored case")


def restart_case(path, overrides=()):
    """(stored case, case to continue with): the stored one with ``overrides``;
    refuses a change to any key but those of :data:`MAY_CHANGE`."""
    raw = read_case(path)
    before = parse_case(raw)
    for assignment in overrides:
        apply_override(raw, assignment)
    after = parse_case(raw)
    bad = [k for k in changed_keys(before, after)
           if not any(k == p or (p.endswith(".") and k.startswith(p)) for p in MAY_CHANGE)]
    if bad:
        raise _refuse(path, f"{bad[0]} may not change on a restart (only time.end, output.*, "
                            "guard.* and parallel.* may)")
    return before, after


def read_state(path, index=None) -> RestartState:
    """The snapshot to continue from: the last complete one, or ``index``."""
    try:
        with h5py.File(path, "r") as f:
            if "snapshots" not in f:
                raise _refuse(path, "not a parsph output file (no /snapshots)")
            snaps = f["snapshots"]
            names = sorted(snaps)
            complete = [n for n in names if snaps[n].attrs.get("complete", 0) == 1]
            if not complete:
                raise _refuse(path, "no complete snapshot to continue from")
            if index is None:
                name = complete[-1]
            else:
                name = f"{index:06d}"
                if name not in complete:
                    raise _refuse(path, f"--from {index}: no complete snapshot {name} "
                                        f"(complete: {complete[0]} to {complete[-1]})")
            grp = snaps[name]
            state = grp
            if "build_position" not in grp and "restart" in f:
                # written in single precision: the full state of the last snapshot
                if f["restart"].attrs.get("snapshot") != name:
                    raise _refuse(path, f"snapshot {name} was written in single precision; "
                                        f"only the last one, {f['restart'].attrs.get('snapshot')}"
                                        ", can be continued (its full state is in /restart)")
                state = f["restart"]
            missing = [k for k in ("id", "position", "velocity", "density", "build_position")
                       if k not in state]
            missing += [k for k in ("kind",) if k not in grp]
            missing += [k for k in STATE_ATTRS if k not in grp.attrs]
            missing += [k for k in RUN_ATTRS if k not in f.attrs]
            if missing:
                raise _refuse(path, f"snapshot {name} lacks {missing[0]!r}, which a restart "
                                    "needs (written by an older parsph?)")
            fields = group_rows(f, state, ("id", "position", "velocity", "density",
                                           "build_position", "step_rates", "mass"))
            if "mass" not in fields:
                raise _refuse(path, "no particle masses (/static) in the file")
            # kinds by id, from the snapshot (a /restart group has none)
            kinds = group_rows(f, grp, ("id", "kind"))
            by_id = np.argsort(kinds["id"], kind="stable")
            fields["kind"] = kinds["kind"][by_id][np.searchsorted(kinds["id"][by_id],
                                                                 fields["id"])]
            attrs = {k: grp.attrs[k] for k in grp.attrs}
            run = {k: f.attrs[k] for k in RUN_ATTRS}
            later = sum(1 for n in complete if n > name)
    except (OSError, ValueError, KeyError) as err:
        raise _refuse(path, f"cannot be read ({err}); truncated or corrupt?") from None
    order = np.argsort(fields["id"], kind="stable")
    fields = {k: v[order] for k, v in fields.items()}
    return RestartState(str(path), int(name), name, float(attrs["time"]), int(attrs["step"]),
                        fields, attrs, run, later)


def copy_start(source, target, name: str, case_yaml: str) -> None:
    """A new output file ``target`` holding ``source``'s metadata and its snapshot
    ``name`` (so the continued run's file can itself be continued)."""
    with h5py.File(source, "r") as src, h5py.File(target, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v
        dst.attrs["case"] = case_yaml
        for group in ("parameters", "walls", "static", "fixed", "restart"):
            if group in src:
                src.copy(src[group], dst, group)
        dst.create_group("snapshots")
        src.copy(src["snapshots"][name], dst["snapshots"], name)

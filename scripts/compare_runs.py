"""Compare two parsph output files snapshot by snapshot, bit for bit.

    python scripts/compare_runs.py A.h5 B.h5 [--fields position velocity ...]

For every snapshot time both files have (a continued run's file may start at
a later snapshot, or hold a checkpoint between output times), every field is compared as
bytes after sorting the rows by particle id (so files written by any number of
ranks compare alike; -0.0 and 0.0 count as different). Prints one line per
snapshot: identical, or the largest absolute and relative difference of each
field that differs. Exit status 0 when all compared snapshots are identical,
1 when some differ, 2 when the files have no snapshot time in common.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from parsph.io import SNAPSHOT_FIELDS, read_snapshot, read_times, snapshot_names


def field_difference(a: np.ndarray, b: np.ndarray):
    """None when ``a`` and ``b`` hold the same bytes; else (largest absolute
    difference, largest difference relative to the field's largest magnitude)."""
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    if a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes():
        return None
    if a.shape != b.shape:
        return (np.inf, np.inf)
    diff = np.abs(a.astype(np.float64) - b.astype(np.float64))
    scale = max(float(np.abs(a).max(initial=0.0)), 1e-300)
    largest = float(np.nanmax(diff)) if diff.size else 0.0
    return largest, largest / scale


def compare(path_a, path_b, fields=SNAPSHOT_FIELDS):
    """Per snapshot in both: (name, time, {field: difference or None})."""
    times_b = dict(zip(read_times(path_b), snapshot_names(path_b)))
    pairs = [(n, times_b[t]) for t, n in zip(read_times(path_a), snapshot_names(path_a))
             if t in times_b]
    if not pairs:
        raise ValueError(f"{path_a} and {path_b} have no snapshot time in common")
    out = []
    for name_a, name_b in pairs:
        a, b = read_snapshot(path_a, name_a), read_snapshot(path_b, name_b)
        diffs = {k: field_difference(a[k], b[k]) for k in fields}
        out.append((name_a, float(a["time"]), diffs))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--fields", nargs="+", default=list(SNAPSHOT_FIELDS))
    args = ap.parse_args(argv)
    try:
        rows = compare(args.a, args.b, args.fields)
    except ValueError as err:
        print(f"compare_runs: {err}", file=sys.stderr)
        return 2
    same = True
    for index, t, diffs in rows:
        differ = {k: d for k, d in diffs.items() if d is not None}
        if not differ:
            print(f"{index} t = {t:.6g} s: identical")
            continue
        same = False
        text = ", ".join(f"{k} {d[0]:.3g} (rel {d[1]:.3g})" for k, d in differ.items())
        print(f"{index} t = {t:.6g} s: {text}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

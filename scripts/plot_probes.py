#!/usr/bin/env python
"""Plot the probes of a run: pressure probes in one panel, surface probes in another.

    python scripts/plot_probes.py RUN.h5 [--out RUN_probes.png] [--csv RUN_probes.csv]

Reads ``/probes`` (sampled during the run, see the case's ``probes`` section)
and writes a PNG, and with ``--csv`` the table (time and one column per probe).
"""

import argparse
import sys
from pathlib import Path

import h5py
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.io import read_probes  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("h5")
    ap.add_argument("--out", help="PNG (default: RUN_probes.png)")
    ap.add_argument("--csv", help="also write the samples as CSV")
    args = ap.parse_args(argv)
    try:
        tables = read_probes(args.h5)
        with h5py.File(args.h5, "r") as f:
            kinds = {k: f["probes"][k].attrs.get("kind", "") for k in f.get("probes", {})}
    except OSError as err:
        print(f"plot_probes: {args.h5}: cannot be read ({err})", file=sys.stderr)
        return 2
    if not tables:
        print(f"plot_probes: {args.h5} has no probes (add a 'probes' section to the case)",
              file=sys.stderr)
        return 2
    t = tables["time"]
    names = [k for k in tables if k != "time"]
    if args.csv:
        np.savetxt(args.csv, np.column_stack([t] + [tables[k] for k in names]), delimiter=",",
                   header=",".join(["t_s"] + names), comments="")
        print(args.csv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = [("pressure", "pressure (kPa)", 1e-3), ("elevation", "surface height (m)", 1.0)]
    groups = [g for g in groups if any(kinds[n] == g[0] for n in names)]
    fig, axes = plt.subplots(len(groups), 1, figsize=(8, 3.2 * len(groups)), squeeze=False,
                             sharex=True)
    for ax, (kind, label, scale) in zip(axes[:, 0], groups):
        for n in names:
            if kinds[n] == kind:
                ax.plot(t, tables[n] * scale, label=n, lw=1)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(f"probes of {Path(args.h5).name} ({len(t)} samples)", fontsize=10)
    fig.tight_layout()
    out = args.out or str(Path(args.h5).with_suffix("")) + "_probes.png"
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python
"""Dam-break surge front against Martin & Moyce (1952).

    python scripts/dam_break_front.py RUN.h5 [--csv front.csv] [--plot front.png]
    python scripts/dam_break_front.py --run [--set KEY=VALUE ...] [--plot front.png]

Reads every snapshot of a dam-break output file (or first runs
cases/dam_break.yaml with output every 5 ms), tracks the surge front, and
prints the RMS error in Z = x / a against the experiment up to T = 3.3, raw
and after the best time shift. The front is the largest x of the fluid that is
linked to the bulk by chains of neighbours closer than 2h: isolated spray
particles and detached drops are not counted.
"""

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# from parsph.measure, under the names this script has always given them
from parsph.measure import T_MAX, front_history  # noqa: E402, F401
from parsph.measure import dam_break_front as evaluate  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", nargs="?", help="dam-break output file")
    ap.add_argument("--run", action="store_true", help="run cases/dam_break.yaml first")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--csv", help="write t, x_front, T, Z to this CSV")
    ap.add_argument("--plot", help="write a PNG of Z(T) against the experiment")
    args = ap.parse_args()
    path = args.file
    if args.run:
        path = path or str(Path(tempfile.mkdtemp()) / "dam_break.h5")
        cmd = [sys.executable, "-m", "parsph", str(ROOT / "cases" / "dam_break.yaml"),
               "--output", path, "--set", "output.interval=0.005"]
        for o in args.overrides:
            cmd += ["--set", o]
        subprocess.run(cmd, check=True)
    if not path:
        ap.error("give an output file or --run")
    res = evaluate(path)
    scale = np.sqrt(res["gravity"] / res["width"])
    print(f"{path}: front RMS error in Z up to T = {T_MAX}: raw {res['raw']:.3f}, "
          f"after best shift {res['shift']:+.3f} in T: {res['shifted']:.3f}")
    if args.csv:
        data = np.column_stack([res["t"], res["x"], res["t"] * scale, res["x"] / res["width"]])
        np.savetxt(args.csv, data, delimiter=",", header="t_s,x_front_m,T,Z", comments="")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        T, Z = res["t"] * scale, res["x"] / res["width"]
        ax.plot(T, Z, "-", label=f"parsph (raw RMS {res['raw']:.2f})")
        ax.plot(T + res["shift"], Z, "--",
                label=f"parsph shifted {res['shift']:+.2f} (RMS {res['shifted']:.2f})")
        ax.plot(res["ref"]["T"], res["ref"]["Z"], "ko", ms=4, label="Martin & Moyce 1952")
        ax.set_xlabel("T = t sqrt(g/a)")
        ax.set_ylabel("Z = x_front / a")
        ax.set_xlim(0, 3.5)
        ax.set_ylim(1, 6)
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)


if __name__ == "__main__":
    main()

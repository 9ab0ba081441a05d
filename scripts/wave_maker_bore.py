#!/usr/bin/env python
"""Wave maker: the bore ahead of the moving plate against the shallow-water piston solution.

    python scripts/wave_maker_bore.py RUN.h5 [--t0 0.12 --t1 0.3]

A piston pushed at constant speed U into still water of depth h0 drives a bore
of height h1 and speed W with W (h1 - h0) = h1 U and W^2 = g h1 (h1 + h0) / (2 h0)
(Stoker, Water Waves, 1957); for U = 0.8 m/s, h0 = 0.05 m: h1 = 0.118 m,
W = 1.39 m/s. Measured: the bore front is the largest x, on the flat floor,
where the surface stands above 1.5 h0; h1 is the median surface height between
3 cm ahead of the plate and 3 cm behind the front, averaged over [t0, t1];
W is the slope of a straight-line fit of the front's position over [t0, t1].
The default window, 0.2 to 0.3 s, is while the plate still moves and after
the bore has formed (it steepens over the first 0.15 s).
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.io import read_attrs, read_snapshot, snapshot_names  # noqa: E402
# from parsph.measure, under the names this script has always given them
from parsph.measure import piston_bore  # noqa: E402
from parsph.measure import wave_maker_bore as measure  # noqa: E402


def runup(path, toe=0.5, angle_deg=5.0):
    """Largest run-up on the slope: the height above the still floor of the
    furthest point reached by water attached to the bulk, (x_max - toe) tan(angle),
    and when it was reached."""
    from parsph.analysis import surge_front
    par = read_attrs(path, "parameters")
    best = (-np.inf, 0.0)
    for name in snapshot_names(path):
        snap = read_snapshot(path, name, sort_by_id=False)
        x = surge_front(snap, 2.0 * par["h"])
        best = max(best, (x, float(snap["time"])))
    return (best[0] - toe) * math.tan(math.radians(angle_deg)), best[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--t0", type=float, default=0.2)
    ap.add_argument("--t1", type=float, default=0.3)
    args = ap.parse_args()
    res = measure(args.file, t0=args.t0, t1=args.t1)
    h1, W = piston_bore(0.8, 0.05)
    print(f"bore height h1 = {res['h1']:.4f} m (theory {h1:.4f}, error "
          f"{100 * (res['h1'] / h1 - 1):+.1f}%); bore speed W = {res['W']:.3f} m/s "
          f"(theory {W:.3f}, error {100 * (res['W'] / W - 1):+.1f}%)")
    height, when = runup(args.file)
    print(f"largest run-up on the slope: {height:.4f} m above the floor, at t = {when:.2f} s")


if __name__ == "__main__":
    main()

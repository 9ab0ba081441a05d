#!/usr/bin/env python
"""Gravity waves from a hump: left/right symmetry and crest speed.

    python scripts/gravity_wave_crests.py RUN.h5 [--t 0.55] [--centre 1.5]

At time t the crest of each wave is the highest point of the free surface on
its side of the centre (more than 0.1 m away from it, to pass over what is left
of the hump). Prints the crests' heights and distances from the centre, their
asymmetry, and the crest speed from the crests' distances at t and at the
earliest snapshot after 0.2 s, against the long-wave speeds sqrt(g h) and
sqrt(g (h + a)), a the crest height above the still depth h.
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.analysis import surface_profile  # noqa: E402
from parsph.io import read_attrs, read_snapshot, read_times, snapshot_names  # noqa: E402


def crests(path, t, centre=1.5, gap=0.1):
    par = read_attrs(path, "parameters")
    times = read_times(path)
    snap = read_snapshot(path, snapshot_names(path)[int(np.argmin(np.abs(times - t)))])
    bins, top = surface_profile(snap, 0.0, 2 * centre, par["dx"], 2.0 * par["h"])
    x = bins + 0.5 * par["dx"]
    left = (x < centre - gap) & np.isfinite(top)
    right = (x > centre + gap) & np.isfinite(top)
    kl = np.flatnonzero(left)[np.argmax(top[left])]
    kr = np.flatnonzero(right)[np.argmax(top[right])]
    return {"time": float(snap["time"]), "left_height": float(top[kl]),
            "right_height": float(top[kr]), "left_distance": float(centre - x[kl]),
            "right_distance": float(x[kr] - centre)}


def analyse(path, t=0.55, centre=1.5, depth=0.15, g=9.81):
    late = crests(path, t, centre)
    times = read_times(path)
    early_t = float(times[times >= 0.2][0])
    early = crests(path, early_t, centre)
    dt = late["time"] - early["time"]
    speed_l = (late["left_distance"] - early["left_distance"]) / dt
    speed_r = (late["right_distance"] - early["right_distance"]) / dt
    a = 0.5 * (late["left_height"] + late["right_height"]) - depth
    return {**late, "height_asymmetry": late["left_height"] - late["right_height"],
            "position_asymmetry": late["left_distance"] - late["right_distance"],
            "speed_left": speed_l, "speed_right": speed_r, "amplitude": a,
            "sqrt_gh": math.sqrt(g * depth), "sqrt_g_h_a": math.sqrt(g * (depth + a)),
            "from_time": early["time"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--t", type=float, default=0.55)
    ap.add_argument("--centre", type=float, default=1.5)
    args = ap.parse_args()
    r = analyse(args.file, args.t, args.centre)
    print(f"t = {r['time']:.3f} s: crests {r['left_height']:.4f} m at {r['left_distance']:.4f} m "
          f"left and {r['right_height']:.4f} m at {r['right_distance']:.4f} m right of the centre; "
          f"asymmetry {1000 * r['height_asymmetry']:+.2f} mm in height, "
          f"{1000 * r['position_asymmetry']:+.2f} mm in position")
    print(f"crest speed from t = {r['from_time']:.2f} s: left {r['speed_left']:.3f}, right "
          f"{r['speed_right']:.3f} m/s; sqrt(g h) = {r['sqrt_gh']:.3f}, "
          f"sqrt(g (h + a)) = {r['sqrt_g_h_a']:.3f} m/s (a = {r['amplitude']:.4f} m)")


if __name__ == "__main__":
    main()

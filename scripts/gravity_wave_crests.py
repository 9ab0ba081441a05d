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
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

# from parsph.measure, under the names this script has always given them
from parsph.measure import crests  # noqa: E402, F401
from parsph.measure import gravity_wave_crests as analyse  # noqa: E402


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

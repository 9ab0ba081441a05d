#!/usr/bin/env python
"""Still water: how far particles moved and how close the pressure is to rho0 g (H - y).

    python scripts/still_water_check.py RUN.h5 [--settle 0.5]

For every snapshot prints the largest displacement (in dx) of all fluid
particles and of the bulk (those that start deeper than the kernel support 2h
below the free surface, where the kernel is not cut by the surface), the relative L2 error of the
pressure against rho0 g (H - y), and the bottom-row pressure against the
hydrostatic value at that row's height. H is the initial water level (the top
of the particles' volume, which mass conservation keeps).
"""

import argparse
import sys
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

# from parsph.measure, under the names this script has always given them
from parsph.measure import still_water_check as check  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--settle", type=float, default=0.5,
                    help="pressure errors are summarised from this time on (s)")
    args = ap.parse_args()
    rows, settled = check(args.file, args.settle)
    print(f"{'t (s)':>6} {'max disp/dx':>11} {'bulk':>9} {'p L2':>7} {'bottom p':>9} "
          f"{'lowest y':>9}")
    for r in rows:
        print(f"{r['time']:6.2f} {r['max_disp']:11.3f} {r['max_disp_bulk']:9.3f} "
              f"{r['l2']:7.4f} {r['bottom_error']:+9.4f} {r['lowest_fluid_y']:9.5f}")
    worst = max(abs(r["bottom_error"]) for r in settled)
    print(f"largest displacement {max(r['max_disp'] for r in rows):.3f} dx "
          f"(bulk, deeper than 2h: {max(r['max_disp_bulk'] for r in rows):.3f} dx); "
          f"after {args.settle:g} s: bottom pressure within {100 * worst:.2f}% of rho0 g h, "
          f"pressure L2 error <= {100 * max(r['l2'] for r in settled):.2f}%")


if __name__ == "__main__":
    main()

#!/usr/bin/env python
"""Write the XDMF index of a parsph output file, so ParaView or VisIt can open it.

    python scripts/xdmf.py RUN.h5 [--out RUN.xdmf]

Every run writes RUN.xdmf beside RUN.h5 as it goes; this writes it for a file
whose index is missing (copied without it, or written by an older parsph).
The index refers to the datasets in RUN.h5 by file name: keep both in one
directory. Open RUN.xdmf in ParaView (choose the "Xdmf Reader"), then e.g.
Point Gaussian to draw the particles coloured by pressure.
"""

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from parsph.io.xdmf import read_entries, write_xdmf  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("h5", help="a parsph output file")
    ap.add_argument("--out", help="the XDMF file (default: beside RUN.h5, .xdmf)")
    args = ap.parse_args(argv)
    try:
        entries = read_entries(args.h5)
    except (OSError, KeyError) as err:
        print(f"xdmf: {args.h5}: not a readable parsph output file ({err})", file=sys.stderr)
        return 2
    out = write_xdmf(args.h5, args.out)
    if args.out and Path(args.out).resolve().parent != Path(args.h5).resolve().parent:
        print(f"xdmf: note: {out} refers to {Path(args.h5).name} by name; keep them together",
              file=sys.stderr)
    print(f"{out}: {len(entries)} snapshots")
    return 0


if __name__ == "__main__":
    sys.exit(main())

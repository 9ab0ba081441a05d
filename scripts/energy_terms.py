#!/usr/bin/env python
"""Run a case and say where its energy went: the work of each term of the rates.

    python scripts/energy_terms.py CASE.yaml [--set KEY=VALUE ...] [--every N] [--output RUN.h5]
    mpirun -n 2 python scripts/energy_terms.py CASE.yaml ...

Prints, in J (per metre of width in 2D), the work on the fluid of the damping
zones, the walls, the viscosity, the density diffusion and the pressure sums
(:mod:`parsph.energy_terms`), their sum against the run's energy change, and
the run time. Every ``--every``-th step is sampled (default 5; five extra
evaluations each).
"""

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from parsph.config import CaseError, load_case  # noqa: E402
from parsph.energy_terms import TERMS, EnergyTerms  # noqa: E402
from parsph.simulation import Simulation  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--every", type=int, default=5, help="sample every N-th step (default 5)")
    ap.add_argument("--output", default="energy_terms.h5", help="the run's file (replaced)")
    args = ap.parse_args(argv)
    if args.every < 1:
        ap.error(f"--every {args.every}: must be a whole number >= 1")
    try:
        case = load_case(args.case, args.set)
    except CaseError as err:
        print(f"energy_terms: {err}", file=sys.stderr)
        return 2
    sim = Simulation(case, output=args.output, overwrite=True, log=lambda *a, **k: None)
    terms = EnergyTerms(sim, args.every)
    sim.hooks.append(terms)
    started = time.perf_counter()
    summary = sim.run()
    seconds = time.perf_counter() - started
    if sim.rank == 0:
        change = summary.energy_final - summary.energy_initial
        print(f"{case.name}: energy {summary.energy_initial:.6g} -> {summary.energy_final:.6g} J "
              f"(change {change:+.4g} J) over {sim.t:g} s, {terms.samples} samples, "
              f"{seconds:.1f} s")
        for name in TERMS:
            share = terms.energy[name] / change if change else float("nan")
            print(f"  {name:10s} {terms.energy[name]:+12.4g} J  ({share:6.1%} of the change)")
        total = sum(terms.energy.values())
        print(f"  {'sum':10s} {total:+12.4g} J  (the change {change:+.4g} J)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

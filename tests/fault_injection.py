"""``parsph`` with a fault planted in the state, for the guard's end-to-end tests.

    python tests/fault_injection.py FIELD:STEP:ID:VALUE [...] -- CASE --set ...

After step STEP the fluid particle ID (on the rank that owns it) has its FIELD
(``velocity``, ``position`` or ``density``) set to VALUE, as if the step had
produced it; then the guard and the outflow look at the step as usual. Several
faults may be planted; under mpirun each rank plants the ones it owns. The exit
status is the command line's.
"""

import sys

import numpy as np

from parsph import cli
from parsph.simulation import Simulation

FIELDS = {"velocity": "vel", "position": "pos", "density": "rho"}


def plant(faults):
    original = Simulation._check_step

    def check_step(self, t_before):
        f = self.fluid
        for field, step, ident, value in faults:
            if self.step == step:
                hit = np.flatnonzero(f.ids[:f.n_owned] == ident)
                if len(hit):
                    getattr(f, FIELDS[field])[hit[0]] = value
        return original(self, t_before)

    Simulation._check_step = check_step


def parse(spec):
    field, step, ident, value = spec.split(":")
    if field not in FIELDS:
        raise SystemExit(f"fault field {field!r}: one of {sorted(FIELDS)}")
    return field, int(step), int(ident), float(value)


if __name__ == "__main__":
    split = sys.argv.index("--")
    plant([parse(s) for s in sys.argv[1:split]])
    sys.exit(cli.main(sys.argv[split + 1:]))

"""parsph: parallel weakly compressible SPH for free-surface water waves."""

__version__ = "0.1.0"


def run(case_file, overrides=(), output=None, log=None):
    """Run a case file in this process (on the ranks of MPI.COMM_WORLD), as
    ``parsph CASE --set ... --output ...`` does; returns the run's
    :class:`parsph.summary.Summary`. ``log`` receives the run's messages
    (default: none are printed)."""
    from .config import load_case
    from .simulation import Simulation
    case = load_case(case_file, list(overrides))
    return Simulation(case, output=output, log=log or (lambda *a, **k: None)).run()

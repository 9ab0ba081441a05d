"""parsph: parallel weakly compressible SPH for free-surface water waves."""

__version__ = "0.1.0"

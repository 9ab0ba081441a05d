"""The boundary methods parsph offers: name, module, one line of description,
and the default wall-particle spacing in units of dx.

Kept apart from the methods themselves (which import the kernels) so that the
case schema (:mod:`parsph.config`) can list the choices without importing numba.
"""

from dataclasses import dataclass


@dataclass(frozen=True)
class MethodInfo:
    name: str
    module: str
    doc: str
    spacing_in_dx: float
    #: the wall particles take part in the SPH sums (they can carry a no-slip drag)
    in_sums: bool = True


METHODS = {m.name: m for m in (
    MethodInfo("lennard_jones", "lennard_jones",
               "one row of repulsive wall particles (the seed paper)", 0.5, in_sums=False),
    MethodInfo("dummy", "dummy",
               "layers of wall particles in the SPH sums, pressure extrapolated from the "
               "fluid (Adami et al. 2012)", 1.0),
    MethodInfo("dynamic", "dynamic",
               "layers of wall particles whose density follows the continuity equation "
               "(the dynamic boundary condition of Crespo et al. 2007, DualSPHysics' default)",
               1.0),
)}

DEFAULT = "lennard_jones"


def describe() -> str:
    """The choices as one line each, for the schema's documentation."""
    return "; ".join(f"'{m.name}': {m.doc}" for m in METHODS.values())

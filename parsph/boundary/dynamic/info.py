"""Dynamic walls in the case schema (no numba)."""

from __future__ import annotations

from .. import layered
from ..info import MethodInfo

INFO = MethodInfo("dynamic", "layers of wall particles whose density follows the continuity "
                  "equation (the dynamic boundary condition of Crespo et al. 2007, "
                  "DualSPHysics' default)", 1.0,
                  keys=(layered.LAYERS,), parameters=layered.parameters)

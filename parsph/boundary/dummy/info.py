"""Dummy walls in the case schema (no numba)."""

from __future__ import annotations

from .. import layered
from ..info import MethodInfo

INFO = MethodInfo("dummy", "layers of wall particles in the SPH sums, pressure extrapolated "
                  "from the fluid (Adami et al. 2012)", 1.0,
                  keys=(layered.LAYERS,), parameters=layered.parameters)

"""What the methods with layers of wall particles (dummy and dynamic walls)
share in the case schema: the ``layers`` key and the ``wall_layers`` parameter
(no numba)."""

from __future__ import annotations

import math

from .info import Key

LAYERS = Key("layers", "number", "auto",
             "layers of wall particles behind each wall (methods with layers); 'auto' = "
             "enough to fill 2h",
             {"ge": 1, "le": 10, "auto": True, "integer": True})


def parameters(boundary, spacing: float, support: float, v_char: float) -> dict:
    """``wall_layers``: as many layers as fill the kernel support 2h behind a wall."""
    layers = boundary.layers
    return {"wall_layers": int(math.ceil(support / spacing - 1e-9)) if layers == "auto"
            else int(layers)}

"""Lennard-Jones walls: the seed paper's boundary (section 2.2.3, after Monaghan
1994). One row of boundary particles on each wall line, at the wall spacing
(ends included), that push fluid particles closer than r0 away with

    f(r) = D [ (r0 / r)^p1 - (r0 / r)^p2 ] r / r^2

per unit mass (:mod:`parsph.boundary.lennard_jones.kernels`). The wall particles take no
part in the SPH sums; the fluid next to a wall sees a truncated kernel.
"""

from __future__ import annotations

import numpy as np

from ...geometry import line_points
from ...kernels.records import LennardJones
from ...neighbour_lists import VerletList
from ..base import BoundaryMethod
from . import kernels
from .info import INFO


class LennardJonesWalls(BoundaryMethod):
    info = INFO

    @classmethod
    def wall_points(cls, lines, par) -> list:
        return [line_points(lines, k, par.wall_spacing) for k in range(len(lines))]

    @classmethod
    def halo_widths(cls, par, skin: float):
        return par.support + skin, par.wall["r0"] + skin

    def __init__(self, par, walls, skin, origin):
        super().__init__(par, walls, skin, origin)
        w = par.wall
        self.force = LennardJones(w["strength"], w["r0"], w["p1"], w["p2"])
        # wall cells as large as the fluid's: the short reach r0 on its own would
        # make a fine grid of mostly empty cells along long walls
        self.fluid_to_walls = VerletList(w["r0"], skin, False, origin, par.support + skin)

    def rebuild_lists(self, fluid) -> None:
        self.fluid_to_walls.build(fluid, self.walls)

    def add_rates(self, fluid, ev) -> None:
        near = self.fluid_to_walls
        kernels.wall_forces(fluid.n_owned, fluid.pos, self.walls.pos, near.count, near.table,
                            self.force, ev.acc)

    def add_share(self, fluid, ev, count, table, acc) -> None:
        kernels.wall_forces(fluid.n_owned, fluid.pos, self.walls.pos, count, table, self.force,
                            acc)

    def energy(self, fluid) -> float:
        """Lennard-Jones potential energy of the owned fluid particles, J."""
        if fluid.n_owned == 0:
            return 0.0
        near = self.fluid_to_walls
        u = kernels.wall_potential(fluid.n_owned, fluid.pos, self.walls.pos, near.count,
                                   near.table, self.force)
        return float(np.dot(u, fluid.mass[: fluid.n_owned]))


METHOD = LennardJonesWalls

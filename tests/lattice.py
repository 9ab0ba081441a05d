"""A square lattice of fluid particles and the rates the pair loop gives on it
(for checks of single terms against the formulas they stand for)."""

import numpy as np

from parsph.kernels import records
from parsph.kernels.pairs import FLUID_PAIRS, NO_NORMALS, pair_rates
from parsph.kernels.records import PairMode, Rates
from parsph.kernels.smoothing import SUPPORT, normalisation
from parsph.kernels.state import pack_fluid, width
from parsph.neighbour_lists import VerletList
from parsph.particles import ParticleSet


def lattice(n: int, dx: float, dim: int = 2) -> np.ndarray:
    """Positions (n^D, D) of an n x n (x n) lattice of spacing dx from the origin."""
    xs = dx * (np.arange(n) + 0.5)
    axes = np.meshgrid(*([xs] * dim), indexing="ij")
    return np.column_stack([a.ravel() for a in axes])


def lattice_rates(pos, vel, rho, mass, kernel, h, eos, visc, flow, mode=FLUID_PAIRS):
    """(d rho/dt, dv/dt) of every particle, from the fluid pair sums alone (no walls)."""
    m = len(pos)
    fluid = ParticleSet(pos, vel, rho, mass, np.arange(m), np.zeros(m, dtype=np.int8))
    dim = pos.shape[1]
    near = VerletList(SUPPORT * h, 0.0, True, (0.0,) * dim, SUPPORT * h)
    near.build(fluid, fluid)
    kern = records.Smoothing(kernel, h, 1.0 / h, normalisation(h, kernel, dim) / (h * h),
                             SUPPORT * h, 0.01 * h * h)
    state, pressure = np.empty((m, width(pos.shape[1]))), np.empty(m)
    pack_fluid(0, m, fluid.pos, fluid.vel, fluid.mass, fluid.rho, eos, state, pressure)
    drho, acc, mu = np.zeros(m), np.zeros((m, dim)), np.zeros(m)
    pair_rates(m, state, state, near.count, near.table, kern, visc, flow,
               PairMode(mode, False, NO_NORMALS), Rates(drho, acc, mu))
    return drho, acc

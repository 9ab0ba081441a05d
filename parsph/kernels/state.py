"""The packed per-particle state that every pair loop reads: one home for its layout.

Each row is one particle (owned or halo copy, fluid or wall), eight doubles
in 2D (one cache line), ten in 3D:

    X, Y      position, m
    VX, VY    velocity, m/s
    MASS      mass, kg
    RHO       density, kg/m^3
    P_RHO2    P / rho^2, from the Tait law (:mod:`parsph.kernels.eos`)
    SOUND     local sound speed c, m/s
    Z, VZ     in 3D only: the third position and velocity components

The z columns come last so that every 2D column keeps its place and the 2D
kernels are compiled as they were before z existed.

Rows are filled by :func:`pack_fluid` (fluid, the Tait law) and by the
boundary methods for their wall particles (:mod:`parsph.boundary`); the pair
loop (:mod:`parsph.kernels.pairs`), the stable step and the guard read the
columns by these names only (``position_columns(D)``, ``velocity_columns(D)``
for whole-array copies).
"""

from . import jit_parallel, prange
from .eos import power, tait

X, Y, VX, VY, MASS, RHO, P_RHO2, SOUND, Z, VZ = range(10)


def width(dim: int) -> int:
    """Doubles per row in D dimensions."""
    return 8 + 2 * (dim - 2)


def position_columns(dim: int) -> list:
    """The position columns in D dimensions, for ``rows[:, cols] = pos`` (a
    slice where they are contiguous: a copy without an index array)."""
    return slice(X, Y + 1) if dim == 2 else [X, Y, Z]


def velocity_columns(dim: int) -> list:
    return slice(VX, VY + 1) if dim == 2 else [VX, VY, VZ]


@jit_parallel
def pack_fluid(start, stop, pos, vel, mass, rho, eos, state, pressure):
    """Rows ``[start, stop)`` of ``state`` and ``pressure`` from the Tait law
    P = B ((rho / rho0)^gamma - 1) (:func:`parsph.kernels.eos.tait`),
    c = c0 (rho / rho0)^((gamma - 1) / 2); ``eos`` is a
    :class:`parsph.kernels.records.Tait`."""
    half = 0.5 * (eos.gamma - 1.0)
    inv_rho0 = 1.0 / eos.rho0
    for i in prange(start, stop):
        r = rho[i]
        ratio = r * inv_rho0
        p = tait(ratio, eos)
        pressure[i] = p
        state[i, X] = pos[i, 0]
        state[i, Y] = pos[i, 1]
        state[i, VX] = vel[i, 0]
        state[i, VY] = vel[i, 1]
        if pos.shape[1] == 3:
            state[i, Z] = pos[i, 2]
            state[i, VZ] = vel[i, 2]
        state[i, MASS] = mass[i]
        state[i, RHO] = r
        state[i, P_RHO2] = p / (r * r)
        state[i, SOUND] = eos.c0 * power(ratio, half)

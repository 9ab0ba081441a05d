"""The packed per-particle state that every pair loop reads: one home for its layout.

Each row is one particle (owned or halo copy, fluid or wall), eight doubles,
one cache line:

    X, Y      position, m
    VX, VY    velocity, m/s
    MASS      mass, kg
    RHO       density, kg/m^3
    P_RHO2    P / rho^2, from the Tait law (:mod:`parsph.kernels.eos`)
    SOUND     local sound speed c, m/s

Rows are filled by :func:`pack_fluid` (fluid, the Tait law) and by the
boundary methods for their wall particles (:mod:`parsph.boundary`); the pair
loop (:mod:`parsph.kernels.pairs`), the stable step and the guard read the
columns by these names only. Two-dimensional: X, Y and VX, VY are the only
vector columns.
"""

from . import jit_parallel, prange
from .eos import power, tait

X, Y, VX, VY, MASS, RHO, P_RHO2, SOUND = range(8)
WIDTH = 8
#: the vector columns as slices, for whole-array copies (``rows[:, POSITION] = pos``)
POSITION = slice(X, Y + 1)
VELOCITY = slice(VX, VY + 1)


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
        state[i, MASS] = mass[i]
        state[i, RHO] = r
        state[i, P_RHO2] = p / (r * r)
        state[i, SOUND] = eos.c0 * power(ratio, half)

"""Tait equation of state for weakly compressible water (Monaghan 1994).

    P = B [ (rho / rho0)^gamma - 1 ],   B = rho0 c0^2 / gamma

with local sound speed c = c0 (rho / rho0)^((gamma - 1) / 2).
"""

from . import jit, jit_parallel, prange


@jit
def tait_b(rho0, c0, gamma):
    """Stiffness B = rho0 c0^2 / gamma."""
    return rho0 * c0 * c0 / gamma


@jit
def power(x, e):
    """x**e, by repeated multiplication when e is a small whole number (gamma = 7
    is), which is several times faster than the general pow."""
    k = int(e)
    if k == e and 0 <= k <= 16:
        out = 1.0
        for _ in range(k):
            out *= x
        return out
    return x ** e


@jit_parallel
def pack_state(n, pos, vel, mass, rho, rho0, c0, gamma, state, pressure):
    """Fill the packed state rows (x, y, vx, vy, m, rho, P / rho^2, c) of
    ``[0, n)`` (see :mod:`parsph.kernels.rates`) and ``pressure``, from the Tait law."""
    b = tait_b(rho0, c0, gamma)
    half = 0.5 * (gamma - 1.0)
    inv_rho0 = 1.0 / rho0
    for i in prange(n):
        r = rho[i]
        ratio = r * inv_rho0
        p = b * (power(ratio, gamma) - 1.0)
        pressure[i] = p
        state[i, 0] = pos[i, 0]
        state[i, 1] = pos[i, 1]
        state[i, 2] = vel[i, 0]
        state[i, 3] = vel[i, 1]
        state[i, 4] = mass[i]
        state[i, 5] = r
        state[i, 6] = p / (r * r)
        state[i, 7] = c0 * power(ratio, half)


@jit
def density_from_pressure(p, rho0, c0, gamma):
    """Inverse Tait: rho = rho0 (1 + P / B)^(1 / gamma)."""
    return rho0 * (1.0 + p / tait_b(rho0, c0, gamma)) ** (1.0 / gamma)


@jit
def elastic_energy(rho, rho0, c0, gamma):
    """Stored compression energy per unit mass, e(rho) = int_rho0^rho P / r^2 dr.

    For the Tait law: e = B [ (rho^(g-1) - rho0^(g-1)) / ((g-1) rho0^g) + 1/rho - 1/rho0 ].
    With de/dt = (P / rho^2) d rho/dt it closes the energy budget of the
    continuity and pressure terms.
    """
    b = tait_b(rho0, c0, gamma)
    g1 = gamma - 1.0
    return b * ((rho ** g1 - rho0 ** g1) / (g1 * rho0 ** gamma) + 1.0 / rho - 1.0 / rho0)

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


@jit
def tait(ratio, eos):
    """Tait's law, written once: P = B (ratio^gamma - 1) of the density ratio
    ``ratio`` = rho / rho0 (``eos``: a :class:`parsph.kernels.records.Tait`).
    Every pressure of the fluid and the dynamic walls is this function's, so the
    rows the pair loop reads (:func:`parsph.kernels.state.pack_fluid`) and the
    pressures written or probed (:func:`tait_pressure`) have the same bits."""
    return eos.b * (power(ratio, eos.gamma) - 1.0)


@jit_parallel
def tait_pressure(n, rho, eos, pressure):
    """P = B ((rho / rho0)^gamma - 1) of ``rho[:n]`` into ``pressure``
    (:func:`tait`); ``eos`` is a :class:`parsph.kernels.records.Tait`."""
    inv_rho0 = 1.0 / eos.rho0
    for i in prange(n):
        pressure[i] = tait(rho[i] * inv_rho0, eos)


@jit
def density_from_pressure(p, rho0, c0, gamma):
    """Inverse Tait: rho = rho0 (1 + P / B)^(1 / gamma)."""
    return rho0 * (1.0 + p / tait_b(rho0, c0, gamma)) ** (1.0 / gamma)


@jit
def densities_from_pressures(p, rho0, c0, gamma, rho):
    """:func:`density_from_pressure` of every ``p``, into ``rho``."""
    for i in range(len(p)):
        rho[i] = density_from_pressure(p[i], rho0, c0, gamma)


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

"""The density diffusion term (delta-SPH, Molteni & Colagrossi 2009, with the
hydrostatic correction of Fourtakas et al. 2019) against the formula it stands
for: D = delta h c0 lap(rho - rho_H), where rho_H is the hydrostatic density
along the vertical only. Water at rest under a level surface is left alone;
under a surface that is not level (a bore's front, a wave), whose hydrostatic
density varies along x, the term diffuses that density along x."""

import math

import numpy as np

from lattice import lattice, lattice_rates
from parsph.kernels import records
from parsph.kernels.pairs import STANDARD
from parsph.kernels.smoothing import CUBIC_SPLINE, SUPPORT

RHO0, C0, G, DELTA = 1000.0, 10.0, 9.81, 0.1
DX, H = 0.005, 1.3 * 0.005
K = 2 * math.pi / 0.2          # the surface's wavenumber, 1/m


def diffusion_rates(amplitude, with_top=False):
    """d rho/dt on a square lattice at rest, 0.3 m deep, whose densities are the
    hydrostatic ones (linearised Tait law) under the surface
    eta(x) = 0.3 + amplitude cos(K x); returns (x, d rho/dt) of the particles
    further than 2h from the lattice's edges (``with_top``: but for the top
    edge, the free surface, where the kernel is cut)."""
    n = 60
    pos = lattice(n, DX)
    eta = 0.3 + amplitude * np.cos(K * pos[:, 0])
    rho = RHO0 * (1.0 + G * (eta - pos[:, 1]) / (C0 * C0))
    m = len(pos)
    eos = records.Tait(RHO0, C0, 7.0, RHO0 * C0 * C0 / 7.0)
    visc = records.Viscosity(0.0, 0.0, False, 0.0, 0.0)
    flow = records.Flow((0.0, -G), 2.0 * DELTA * H * C0, RHO0 / (C0 * C0), STANDARD, RHO0, 0.0)
    drho, _ = lattice_rates(pos, np.zeros_like(pos), rho, np.full(m, RHO0 * DX * DX),
                            CUBIC_SPLINE, H, eos, visc, flow)
    edge = SUPPORT * H
    inner = ((pos > edge) & (pos < n * DX - edge)).all(axis=1)
    if with_top:
        inner = (pos[:, 0] > edge) & (pos[:, 0] < n * DX - edge) & (pos[:, 1] > edge)
    return pos[inner, 0], drho[inner]


def test_diffusion_leaves_water_under_a_level_surface_alone():
    # up to the free surface, where the kernel is cut and a sum of the vertical
    # density differences alone would not vanish: rounding only, against the
    # rate a 2 cm surface wave gives (below)
    _, drho = diffusion_rates(0.0, with_top=True)
    scale = DELTA * H * C0 * RHO0 * G / C0 ** 2 * 0.02 * K * K
    assert np.abs(drho).max() < 1e-9 * scale


def test_diffusion_is_delta_h_c0_times_the_laplacian_of_the_surface_density():
    amplitude = 0.02
    x, drho = diffusion_rates(amplitude)
    # rho - rho_H varies with x only: rho0 g eta(x) / c0^2, whose Laplacian is
    # -rho0 g amplitude K^2 cos(K x) / c0^2
    exact = -DELTA * H * C0 * RHO0 * G / C0 ** 2 * amplitude * K * K * np.cos(K * x)
    peak = DELTA * H * C0 * RHO0 * G / C0 ** 2 * amplitude * K * K
    err = np.abs(drho - exact).max() / peak
    print(f"largest error {err:.4f} of the peak rate {peak:.4g} kg/m^3/s")
    # the SPH Laplacian's error on a lattice is O((K h)^2), K h = 0.20 here
    assert err < 0.05
    # so, as a pressure rate (c0^2 D), the hydrostatic pressure rho0 g eta
    # diffuses along x with the coefficient delta h c0

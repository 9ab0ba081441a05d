"""Rates of change of the fluid particles: continuity and momentum (gathers).

For each owned fluid particle i, summing over fluid neighbours j within 2h
(seed paper, section 2.2.2; Monaghan 1992):

    d rho_i / dt = sum_j m_j (v_i - v_j) . grad_i W_ij
    d v_i / dt   = - sum_j m_j (P_i / rho_i^2 + P_j / rho_j^2 + Pi_ij) grad_i W_ij + g

with Monaghan's artificial viscosity, for v_ij . r_ij < 0,

    Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij,
    mu_ij = h v_ij . r_ij / (r_ij^2 + 0.01 h^2),

bars (c_ij, rho_ij) being pair means. Each loop iteration writes only its own
particle i < n_owned; neighbours (owned or halo copies) are read only.
"""

import math

from . import jit_parallel, prange
from .smoothing import SUPPORT, gradient_factor, normalisation_2d


@jit_parallel
def fluid_rates(n_owned, pos, vel, rho, p_over_rho2, sound_speed, mass,
                count, table, h, alpha, beta, with_viscosity, gx, gy,
                drho_dt, acc, mu_max):
    """Continuity and momentum rates of ``[0, n_owned)``; also, per particle,
    ``mu_max[i] = max_j |h v_ij . r_ij / (r_ij^2 + 0.01 h^2)|`` for the
    viscous time-step limit (Monaghan & Kos 1999). ``p_over_rho2`` is P / rho^2
    of every particle (owned and halo); ``count, table`` is the Verlet
    list (:mod:`parsph.kernels.neighbours`) of the owned particles."""
    radius2 = (SUPPORT * h) ** 2
    eta2 = 0.01 * h * h
    inv_h = 1.0 / h
    grad_norm = normalisation_2d(h) * inv_h * inv_h
    for i in prange(n_owned):
        xi = pos[i, 0]
        yi = pos[i, 1]
        uxi = vel[i, 0]
        uyi = vel[i, 1]
        rhoi = rho[i]
        pi_term = p_over_rho2[i]
        ci = sound_speed[i]
        sum_rho = 0.0
        ax = 0.0
        ay = 0.0
        mu_i = 0.0
        for a in range(count[i]):
            j = table[i, a]
            dx = xi - pos[j, 0]
            dy = yi - pos[j, 1]
            r2 = dx * dx + dy * dy
            if r2 >= radius2:
                continue
            r = math.sqrt(r2)
            # grad_i W_ij = (dW/dr / r) r_ij
            f = gradient_factor(r, inv_h, grad_norm)
            dux = uxi - vel[j, 0]
            duy = uyi - vel[j, 1]
            vdotr = dux * dx + duy * dy
            mj = mass[j]
            sum_rho += mj * f * vdotr
            coef = pi_term + p_over_rho2[j]
            mu = h * vdotr / (r2 + eta2)
            if abs(mu) > mu_i:
                mu_i = abs(mu)
            if with_viscosity and vdotr < 0.0:
                cbar = 0.5 * (ci + sound_speed[j])
                coef += 2.0 * (-alpha * cbar * mu + beta * mu * mu) / (rhoi + rho[j])
            ax -= mj * coef * f * dx
            ay -= mj * coef * f * dy
        drho_dt[i] = sum_rho
        acc[i, 0] = ax + gx
        acc[i, 1] = ay + gy
        mu_max[i] = mu_i

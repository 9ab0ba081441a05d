"""Rates of change of the fluid particles: continuity and momentum (gathers).

For each owned fluid particle i, summing over fluid neighbours j within 2h
(seed paper, section 2.2.2; Monaghan 1992):

    d rho_i / dt = sum_j m_j (v_i - v_j) . grad_i W_ij  [+ D_i]
    d v_i / dt   = - sum_j m_j (P_i / rho_i^2 + P_j / rho_j^2 + Pi_ij) grad_i W_ij + g

with Monaghan's artificial viscosity, for v_ij . r_ij < 0,

    Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij,
    mu_ij = h v_ij . r_ij / (r_ij^2 + 0.01 h^2),

bars (c_ij, rho_ij) being pair means. The optional density diffusion D_i is
the delta-SPH term of Molteni & Colagrossi (2009) with the hydrostatic part
taken out as Fourtakas et al. (2019) do, so still water is left alone:

    D_i = 2 delta h c0 sum_j (rho_j - rho_i - rho^H_ji) (r_j - r_i) . grad_i W_ij / r_ij^2 V_j,
    rho^H_ji = rho0 g . (r_j - r_i) / c0^2   (linearised Tait law).

Each loop iteration writes only its own particle i < n_owned; neighbours
(owned or halo copies) are read only.
"""

import math

from . import jit_parallel, prange
from .smoothing import WENDLAND_C2, normalisation_2d


# columns of the packed per-particle state the pair loops read (one cache line)
X, Y, VX, VY, MASS, RHO, P_RHO2, SOUND = range(8)
STATE_WIDTH = 8


@jit_parallel
def fluid_rates(n_owned, state, count, table, h, kernel, alpha, beta, with_viscosity,
                delta, rho0, c0, gx, gy, drho_dt, acc, mu_max):
    """Continuity and momentum rates of ``[0, n_owned)``; also, per particle,
    ``mu_max[i] = max_j |h v_ij . r_ij / (r_ij^2 + 0.01 h^2)|`` over j within 2h,
    for the viscous time-step limit (Monaghan & Kos 1999).

    ``state[k]`` = (x, y, vx, vy, m, rho, P / rho^2, c) of every particle, owned
    and halo (see :func:`parsph.kernels.eos.pack_state`); ``count, table`` is
    the Verlet list of the owned particles (:mod:`parsph.kernels.neighbours`);
    ``kernel`` an id of :mod:`parsph.kernels.smoothing`; ``delta = 0`` switches
    the density diffusion off and ``with_viscosity = False`` the viscosity.

    The cubic-spline pair terms are written without branches on q (listed pairs
    beyond 2h get f = 0), which the branch predictor cannot guess in a flow.
    """
    eta2 = 0.01 * h * h
    inv_h = 1.0 / h
    grad_norm = normalisation_2d(h, kernel) * inv_h * inv_h
    diffusion = 2.0 * delta * h * c0
    hydro = rho0 / (c0 * c0)
    wendland = kernel == WENDLAND_C2
    for i in prange(n_owned):
        xi = state[i, X]
        yi = state[i, Y]
        uxi = state[i, VX]
        uyi = state[i, VY]
        rhoi = state[i, RHO]
        pi_term = state[i, P_RHO2]
        ci = state[i, SOUND]
        sum_rho = 0.0
        sum_diff = 0.0
        ax = 0.0
        ay = 0.0
        mu_i = 0.0
        for a in range(count[i]):
            j = table[i, a]
            dx = xi - state[j, X]
            dy = yi - state[j, Y]
            r2 = dx * dx + dy * dy
            q = math.sqrt(r2) * inv_h
            # grad_i W_ij = f r_ij, zero beyond 2h
            t = max(2.0 - q, 0.0)
            if wendland:
                t2 = 0.5 * t
                f = -5.0 * grad_norm * t2 * t2 * t2
            else:
                u = max(1.0 - q, 0.0)
                # (dW/dq) / q of the cubic spline, both pieces at once
                f = grad_norm * (2.0 * u * u - 0.5 * t * t) / max(q, 1e-12)
            vdotr = (uxi - state[j, VX]) * dx + (uyi - state[j, VY]) * dy
            mj = state[j, MASS]
            rhoj = state[j, RHO]
            sum_rho += mj * f * vdotr
            if diffusion > 0.0:
                # (r_j - r_i) . grad_i W_ij / r^2 = -f
                excess = rhoj - rhoi + hydro * (gx * dx + gy * dy)
                sum_diff -= excess * f * mj / rhoj
            mu = h * vdotr / (r2 + eta2)
            if t > 0.0:
                mu_i = max(mu_i, abs(mu))
            coef = pi_term + state[j, P_RHO2]
            if with_viscosity:
                m_neg = min(mu, 0.0)   # only approaching pairs are damped
                coef += (-alpha * (ci + state[j, SOUND]) * m_neg
                         + 2.0 * beta * m_neg * m_neg) / (rhoi + rhoj)
            coef *= mj * f
            ax -= coef * dx
            ay -= coef * dy
        drho_dt[i] = sum_rho + diffusion * sum_diff
        acc[i, 0] = ax + gx
        acc[i, 1] = ay + gy
        mu_max[i] = mu_i

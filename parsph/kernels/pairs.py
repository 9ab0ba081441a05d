"""The SPH pair sums, written once: continuity and momentum (gathers).

For each owned particle i of the set ``own``, summing over its listed
neighbours j of the set ``other`` within 2h (seed paper, section 2.2.2;
Monaghan 1992):

    d rho_i / dt = sum_j m_j (v_i - v_j) . grad_i W_ij  [+ D_i]
    d v_i / dt   = - sum_j m_j (P_i / rho_i^2 + P_j / rho_j^2 + Pi_ij) grad_i W_ij  [+ g]

with Monaghan's artificial viscosity, for v_ij . r_ij < 0,

    Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij,
    mu_ij = h v_ij . r_ij / (r_ij^2 + 0.01 h^2),

bars (c_ij, rho_ij) being pair means. The optional density diffusion D_i is
the delta-SPH term of Molteni & Colagrossi (2009) with the hydrostatic part
taken out as Fourtakas et al. (2019) do, so still water is left alone:

    D_i = 2 delta h c0 sum_j (rho_j - rho_i - rho^H_ji) (r_j - r_i) . grad_i W_ij / r_ij^2 V_j,
    rho^H_ji = rho0 g . (r_j - r_i) / c0^2   (linearised Tait law).

The same loop serves fluid neighbours (``FLUID_PAIRS``: the sums start from
zero, gravity and diffusion are added) and wall particles that take part in
the sums (``WALL_PAIRS``: dummy and dynamic walls, added to what is there),
with the wall rows packed in the same layout (:mod:`parsph.kernels.state`).
``no_tension`` lets only a positive P_i / rho_i^2 of the fluid particle enter
(a wall cannot pull water; dummy walls).

Each iteration writes only its own particle i < n_owned; neighbours (owned or
halo copies) are read only. Two-dimensional (the kernel normalisation, and x,
y only).
"""

import math

from . import jit_parallel, prange
from .smoothing import WENDLAND_C2
from .state import MASS, P_RHO2, RHO, SOUND, VX, VY, X, Y

FLUID_PAIRS = 0
WALL_PAIRS = 1


@jit_parallel
def pair_rates(n_owned, own, other, count, table, kern, visc, flow, mode, no_tension,
               drho_dt, acc, mu_max):
    """Continuity and momentum rates of ``own[0, n_owned)`` from the listed rows
    of ``other`` (``count, table``: :mod:`parsph.kernels.neighbours`); also, per
    particle, ``mu_max[i] = max_j |h v_ij . r_ij / (r_ij^2 + 0.01 h^2)|`` over j
    within 2h, for the viscous time-step limit (Monaghan & Kos 1999).

    ``kern``, ``visc``, ``flow``: :mod:`parsph.kernels.records`. With ``mode``
    FLUID_PAIRS the rates are set (gravity and diffusion included), with
    WALL_PAIRS they are added to.

    The cubic-spline pair terms are written without branches on q (listed pairs
    beyond 2h get f = 0), which the branch predictor cannot guess in a flow.
    """
    h = kern.h
    eta2 = kern.eta2
    inv_h = kern.inv_h
    grad_norm = kern.grad_norm
    wendland = kern.kind == WENDLAND_C2
    adding = mode == WALL_PAIRS
    diffusion = 0.0 if adding else flow.diffusion
    hydro = flow.hydro
    gx = flow.gx
    gy = flow.gy
    alpha = visc.alpha
    beta = visc.beta
    with_viscosity = visc.on
    for i in prange(n_owned):
        if adding and count[i] == 0:
            continue
        xi = own[i, X]
        yi = own[i, Y]
        uxi = own[i, VX]
        uyi = own[i, VY]
        rhoi = own[i, RHO]
        pi_term = own[i, P_RHO2]
        if no_tension:
            pi_term = max(pi_term, 0.0)
        ci = own[i, SOUND]
        sum_rho = 0.0
        sum_diff = 0.0
        ax = 0.0
        ay = 0.0
        mu_i = 0.0
        for a in range(count[i]):
            j = table[i, a]
            dx = xi - other[j, X]
            dy = yi - other[j, Y]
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
            vdotr = (uxi - other[j, VX]) * dx + (uyi - other[j, VY]) * dy
            mj = other[j, MASS]
            rhoj = other[j, RHO]
            sum_rho += mj * f * vdotr
            if diffusion > 0.0:
                # (r_j - r_i) . grad_i W_ij / r^2 = -f
                excess = rhoj - rhoi + hydro * (gx * dx + gy * dy)
                sum_diff -= excess * f * mj / rhoj
            mu = h * vdotr / (r2 + eta2)
            if t > 0.0:
                mu_i = max(mu_i, abs(mu))
            coef = pi_term + other[j, P_RHO2]
            if with_viscosity:
                m_neg = min(mu, 0.0)   # only approaching pairs are damped
                coef += (-alpha * (ci + other[j, SOUND]) * m_neg
                         + 2.0 * beta * m_neg * m_neg) / (rhoi + rhoj)
            coef *= mj * f
            ax -= coef * dx
            ay -= coef * dy
        if adding:
            drho_dt[i] += sum_rho
            acc[i, 0] += ax
            acc[i, 1] += ay
            mu_max[i] = max(mu_max[i], mu_i)
        else:
            drho_dt[i] = sum_rho + diffusion * sum_diff
            acc[i, 0] = ax + gx
            acc[i, 1] = ay + gy
            mu_max[i] = mu_i

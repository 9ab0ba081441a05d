"""Dummy-particle walls (Adami, Hu & Adams 2012, J. Comput. Phys. 231, 7057).

An option beside the seed paper's Lennard-Jones walls: layers of wall
particles fill the kernel support behind each wall and take part in the SPH
sums, so particles next to a wall see a complete neighbourhood. Each wall
particle w gets its pressure from the fluid around it (Adami et al., eq. 27):

    P_w = [ sum_f P_f W_wf + (g - a_w) . sum_f rho_f (r_w - r_f) W_wf ] / sum_f W_wf

and its density from the inverse Tait law. A negative P_w is set to zero: a
wall cannot pull water. Unclipped, the thin, fast front of a dam break (whose
pressure dips below zero) was pulled into the floor, beyond the first layer of
wall particles, at dx = 5 mm and 2 cm; clipped, the front stays above the wall
line, and still water (whose wall pressures are positive below the surface) is
unchanged to the digits the still-water check prints. For the same reason the
fluid particle's own pressure enters the wall terms of the momentum sum only
when positive: the water jet that an impulsively started plate throws up its
face is below zero pressure, and it was drawn into the plate (through the
first layer within 20 ms at every resolution); sloshing walls at dx = 2 cm
did the same.

Above the water line a wall borders air, not water: a wall particle none of
whose fluid neighbours is at least as high as itself (less half a spacing,
"high" measured against gravity) is dry, and takes no part in the sums (zero
mass). Walls facing down (ceilings) are always wet. Without this, the wall
particles above a free surface act on the water at the contact line like
water with negative pressure and pull it up the wall. The fluid then feels the walls through the same continuity
and momentum sums as it feels other fluid particles, with the wall's
prescribed velocity; hydrostatic water next to a wall is then in balance.
"""

import math

from . import jit_parallel, prange
from .eos import power
from .rates import P_RHO2, RHO, SOUND, VX, VY, X, Y
from .smoothing import SUPPORT, gradient_factor, kernel_value, normalisation_2d


@jit_parallel
def wall_pressure(n_walls, wall_pos, wall_acc, wall_faces_down, state, pressure, count, table,
                  h, kernel, rho0, c0, gamma, gx, gy, wet_tolerance, wall_p, wall_rho,
                  wall_p_over_rho2):
    """Fill the pressure, density and P / rho^2 of the wall particles from the
    listed fluid neighbours (``count, table``: walls -> fluid; ``state`` their
    packed rows); ``wall_acc`` is each wall particle's prescribed acceleration."""
    radius2 = (SUPPORT * h) ** 2
    b = rho0 * c0 * c0 / gamma
    inv_gamma = 1.0 / gamma
    g = math.sqrt(gx * gx + gy * gy)
    upx = -gx / g if g > 0.0 else 0.0
    upy = -gy / g if g > 0.0 else 0.0
    for w in prange(n_walls):
        xw = wall_pos[w, 0]
        yw = wall_pos[w, 1]
        wet = g == 0.0 or wall_faces_down[w]
        sum_w = 0.0
        sum_p = 0.0
        sum_rx = 0.0
        sum_ry = 0.0
        for a in range(count[w]):
            f = table[w, a]
            dx = xw - state[f, X]
            dy = yw - state[f, Y]
            r2 = dx * dx + dy * dy
            if r2 >= radius2:
                continue
            wgt = kernel_value(math.sqrt(r2), h, kernel)
            sum_w += wgt
            sum_p += pressure[f] * wgt
            rho_f = state[f, RHO]
            sum_rx += rho_f * dx * wgt
            sum_ry += rho_f * dy * wgt
            # (r_f - r_w) . up >= -tolerance: this neighbour is not below the wall particle
            if -(dx * upx + dy * upy) >= -wet_tolerance:
                wet = True
        if not wet:
            wall_p[w] = 0.0
            wall_rho[w] = 0.0
            wall_p_over_rho2[w] = 0.0
            continue
        p = 0.0
        if sum_w > 0.0:
            p = (sum_p + (gx - wall_acc[w, 0]) * sum_rx + (gy - wall_acc[w, 1]) * sum_ry) / sum_w
        p = max(p, 0.0)
        r = rho0 * power(1.0 + p / b, inv_gamma)
        wall_p[w] = p
        wall_rho[w] = r
        wall_p_over_rho2[w] = p / (r * r)


@jit_parallel
def wall_rates(n_owned, state, wall_pos, wall_vel,
               wall_rho, wall_p_over_rho2, wall_volume, count, table, h, kernel, alpha, beta,
               with_viscosity, c0, drho_dt, acc, mu_max):
    """Add the wall particles' share of the continuity and momentum sums
    (same terms as :func:`parsph.kernels.rates.fluid_rates`, with m_w = rho_w V_w
    and the wall's sound speed taken as c0) to the owned fluid particles."""
    radius2 = (SUPPORT * h) ** 2
    eta2 = 0.01 * h * h
    inv_h = 1.0 / h
    grad_norm = normalisation_2d(h, kernel) * inv_h * inv_h
    for i in prange(n_owned):
        if count[i] == 0:
            continue
        xi = state[i, X]
        yi = state[i, Y]
        uxi = state[i, VX]
        uyi = state[i, VY]
        rhoi = state[i, RHO]
        # no tension across a wall: a fluid particle below zero pressure would
        # otherwise be drawn into the wall by its own P / rho^2
        pi_term = max(state[i, P_RHO2], 0.0)
        ci = state[i, SOUND]
        sum_rho = 0.0
        ax = 0.0
        ay = 0.0
        mu_i = mu_max[i]
        for a in range(count[i]):
            w = table[i, a]
            dx = xi - wall_pos[w, 0]
            dy = yi - wall_pos[w, 1]
            r2 = dx * dx + dy * dy
            if r2 >= radius2 or r2 == 0.0:
                continue
            f = gradient_factor(math.sqrt(r2), inv_h, grad_norm, kernel)
            dux = uxi - wall_vel[w, 0]
            duy = uyi - wall_vel[w, 1]
            vdotr = dux * dx + duy * dy
            mw = wall_rho[w] * wall_volume
            sum_rho += mw * f * vdotr
            coef = pi_term + wall_p_over_rho2[w]
            mu = h * vdotr / (r2 + eta2)
            if abs(mu) > mu_i:
                mu_i = abs(mu)
            if with_viscosity and vdotr < 0.0:
                coef += 2.0 * (-alpha * 0.5 * (ci + c0) * mu + beta * mu * mu) / (rhoi + wall_rho[w])
            ax -= mw * coef * f * dx
            ay -= mw * coef * f * dy
        drho_dt[i] += sum_rho
        acc[i, 0] += ax
        acc[i, 1] += ay
        mu_max[i] = mu_i

"""The SPH pair sums, written once: continuity and momentum (gathers).

For each owned particle i of the set ``own``, summing over its listed
neighbours j of the set ``other`` within 2h (seed paper, section 2.2.2;
Monaghan 1992):

    d rho_i / dt = sum_j m_j (v_i - v_j) . grad_i W_ij  [+ D_i]
    d v_i / dt   = - sum_j m_j (P_i / rho_i^2 + P_j / rho_j^2 + Pi_ij) grad_i W_ij  [+ g]

with Monaghan's artificial viscosity, for v_ij . r_ij < 0,

    Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij,
    mu_ij = h v_ij . r_ij / (r_ij^2 + 0.01 h^2),

bars (c_ij, rho_ij) being pair means, and, optionally, the laminar viscous
term of Morris et al. (1997) with kinematic viscosity nu (mu = rho nu):

    d v_i / dt += sum_j m_j nu (rho_i + rho_j) / (rho_i rho_j)
                  r_ij . grad_i W_ij / (r_ij^2 + 0.01 h^2) v_ij,

which with wall particles (``WALL_PAIRS``) takes the walls' viscosity
``wall_nu`` (0: free slip). The optional density diffusion D_i is
the delta-SPH term of Molteni & Colagrossi (2009) with the hydrostatic part
taken out as Fourtakas et al. (2019) do, so still water is left alone:

    D_i = 2 delta h c0 sum_j (rho_j - rho_i - rho^H_ji) (r_j - r_i) . grad_i W_ij / r_ij^2 V_j,
    rho^H_ji = rho0 g . (r_j - r_i) / c0^2   (linearised Tait law).

With ``flow.formulation`` RIEMANN the pair terms are those of the
weakly compressible SPH of Zhang, Hu & Adams (2017, J. Comput. Phys. 335,
605-620): along the line of each pair a linearised Riemann problem between
i (left) and j (right), with U_L = v_i . e_ij, U_R = v_j . e_ij, e_ij =
(r_j - r_i) / r_ij, gives

    U* = (U_L + U_R) / 2 + (P_L - P_R) / (2 rho_ij c_ij),
    P* = (P_L + P_R) / 2 + rho_ij beta (U_L - U_R) / 2,
    beta = min(eta max(U_L - U_R, 0), c_ij)   (their low-dissipation limiter, eta = 3),

and the sums

    d rho_i / dt = 2 rho_i sum_j V_j (v_i - v*_ij) . grad_i W_ij,
    d v_i / dt   = - 2 sum_j m_j P* / (rho_i rho_j) grad_i W_ij  [+ g],

V_j = m_j / rho_j: the Riemann solver's dissipation takes the place of the
artificial viscosity (alpha, beta unused). In U*, as in the diffusion term
above, the hydrostatic part of P_L - P_R (rho0 g . (r_i - r_j)) is taken out,
so that still water is left alone where the kernel is cut (at the free
surface); without it U* diffuses the hydrostatic pressure like the
uncorrected delta-SPH term does. Wall particles in the sums (dummy, dynamic)
enter with their own pressure and velocity, as in the standard sums; in the
damping, as Zhang et al. do for a wall, the approach is the fluid particle's
along the wall's normal n: U_L - U_R = -2 (v_i - v_w) . n (n into the water,
``how.normal``), the mirror state's. Along e_ij, wall particles ahead of water
running along a wall would brake it: the front of the wall-impact case's dam
break arrived at t sqrt(g / H) = 2.76 instead of 2.45-2.50.

The same loop serves fluid neighbours (``FLUID_PAIRS``: the sums start from
zero, gravity and diffusion are added) and wall particles that take part in
the sums (``WALL_PAIRS``: dummy and dynamic walls, added to what is there),
with the wall rows packed in the same layout (:mod:`parsph.kernels.state`).
``no_tension`` lets only a positive P_i / rho_i^2 of the fluid particle enter
(a wall cannot pull water; dummy walls); in the Riemann sums only a positive
P_i enters P*, while the pressure jump in U* takes P_i as it is (clipped
there, it raised the density of water in tension next to a wall: sensor 2's
impact peak at H / 60 read 2.20 instead of 1.95).

Each iteration writes only its own particle i < n_owned; neighbours (owned or
halo copies) are read only.

Two or three dimensions: D is the length of the gravity vector ``flow.g``;
each D and formulation has its own compiled loop (:func:`_variants`), with the
z terms in only for D = 3 and the Riemann terms only in the Riemann loop. The
kernel's normalisation for D is in ``kern.grad_norm``.
"""

import math

import numpy as np

from . import by_dimension, jit_simd, prange
from .smoothing import gradient_factor
from .state import MASS, P_RHO2, RHO, SOUND, VX, VY, VZ, X, Y, Z

FLUID_PAIRS = 0
WALL_PAIRS = 1

#: ``flow.formulation``: the seed paper's sums with Monaghan's viscosity, or the
#: Riemann solver's (Zhang, Hu & Adams 2017)
STANDARD = 0
RIEMANN = 1

#: ``how.normal`` when the neighbours are not wall particles (never indexed:
#: one empty array serves any D, numba's type being that of any (n, D) array)
NO_NORMALS = np.zeros((0, 3))


#: particles per block of the parallel loop (each block has its own scratch)
BLOCK = 64
#: columns of the scratch rows: one neighbour's values relative to i (z last, in
#: 3D only); in the Riemann loop, then the neighbour's wall normal (D columns)
_DX, _DY, _DVX, _DVY, _MJ, _RHOJ, _PJ, _CJ, _DZ, _DVZ, _NX = range(11)


def pair_rates(dim, formulation=STANDARD):
    """Continuity and momentum rates of ``own[0, n_owned)`` from the listed rows
    of ``other`` (``count, table``: :mod:`parsph.kernels.neighbours`) into ``out``
    (a :class:`parsph.kernels.records.Rates`: ``drho_dt``, ``acc``); also, per
    particle, ``out.mu_max[i] = max_j |h v_ij . r_ij / (r_ij^2 + 0.01 h^2)|`` over
    j within 2h, for the viscous time-step limit (Monaghan & Kos 1999).

    ``kern``, ``visc``, ``flow``: :mod:`parsph.kernels.records`; ``how`` a
    :class:`parsph.kernels.records.PairMode`: with ``how.mode`` FLUID_PAIRS the
    rates are set (gravity and diffusion included), with WALL_PAIRS they are
    added to; ``how.no_tension`` (see the module's text).

    Two passes per particle, so that the arithmetic vectorises: the listed
    neighbours are copied, in list order, into contiguous scratch columns (one
    scratch per block of particles), then one loop over those columns takes
    the pair terms and their sums, which ``jit_simd`` lets the compiler split
    over SIMD lanes. The lanes and their order depend on the list alone, so
    every rank sums a particle alike. The skin's pairs (listed, but beyond 2h)
    add exact zeros: copying every listed neighbour without a test was 5-10%
    faster than keeping only those within 2h, though the loop then takes a
    third more terms (sloshing tank at dx = 2.5 mm, one core).

    Compiled per D (:func:`parsph.kernels.by_dimension`: numba takes the closure's
    ``dim`` as a constant), so the z terms exist only in the 3D loop and the 2D
    loop is, instruction for instruction, what it was before z existed (a D
    read from the arguments left branches in that changed the 2D sums' last
    bits under the loop's fast-math licence). The formulation is a closure
    constant too: the RIEMANN terms are not compiled into the STANDARD loop.
    """
    riemann = formulation == RIEMANN

    @jit_simd
    def pair_rates_in_d(n_owned, own, other, count, table, kern, visc, flow, how, out):
        drho_dt = out.drho_dt
        acc = out.acc
        mu_max = out.mu_max
        no_tension = how.no_tension
        h = kern.h
        eta2 = kern.eta2
        inv_h = kern.inv_h
        grad_norm = kern.grad_norm
        kind = kern.kind
        adding = how.mode == WALL_PAIRS
        diffusion = 0.0 if adding else flow.diffusion
        hydro = flow.hydro
        gx = flow.g[0]
        gy = flow.g[1]
        gz = flow.g[dim - 1] if dim == 3 else 0.0
        alpha = visc.alpha
        beta = visc.beta
        with_viscosity = visc.on and not riemann
        rho0 = flow.rho0
        limiter = flow.limiter
        normals = how.normal
        # Riemann damping of the approach to a wall along its normal (module's text)
        against_walls = riemann and adding and normals.shape[0] > 0
        nu = visc.wall_nu if adding else visc.nu
        laminar = nu > 0.0
        width = max(table.shape[1], 1)
        # particles in blocks, each with its own scratch (one allocation per block)
        n_blocks = (n_owned + BLOCK - 1) // BLOCK
        for b in prange(n_blocks):
            s = np.empty((_NX + dim if riemann else 8 + 2 * (dim - 2), width))
            for i in range(b * BLOCK, min((b + 1) * BLOCK, n_owned)):
                if adding and count[i] == 0:
                    continue
                xi = own[i, X]
                yi = own[i, Y]
                uxi = own[i, VX]
                uyi = own[i, VY]
                zi = own[i, Z] if dim == 3 else 0.0
                uzi = own[i, VZ] if dim == 3 else 0.0
                rhoi = own[i, RHO]
                pi_term = own[i, P_RHO2]
                # the Riemann solver's pressure jump takes the pressure as it is
                p_jump = pi_term * rhoi * rhoi if riemann else 0.0
                if no_tension:
                    pi_term = max(pi_term, 0.0)
                ci = own[i, SOUND]
                p_i = pi_term * rhoi * rhoi if riemann else 0.0
                # every listed neighbour, the skin's pairs too: beyond 2h the kernel
                # gradient f is exactly 0 and so is every term they add; keeping
                # only those within 2h made each copy wait on the last one's test
                k = count[i]
                for a in range(k):
                    j = table[i, a]
                    s[_DX, a] = xi - other[j, X]
                    s[_DY, a] = yi - other[j, Y]
                    s[_DVX, a] = uxi - other[j, VX]
                    s[_DVY, a] = uyi - other[j, VY]
                    if dim == 3:
                        s[_DZ, a] = zi - other[j, Z]
                        s[_DVZ, a] = uzi - other[j, VZ]
                    s[_MJ, a] = other[j, MASS]
                    s[_RHOJ, a] = other[j, RHO]
                    s[_PJ, a] = other[j, P_RHO2]
                    s[_CJ, a] = other[j, SOUND]
                    if against_walls:
                        for c in range(dim):
                            s[_NX + c, a] = normals[j, c]
                sum_rho = 0.0
                sum_diff = 0.0
                ax = 0.0
                ay = 0.0
                az = 0.0
                nu_i = nu / rhoi
                for a in range(k):
                    dx = s[_DX, a]
                    dy = s[_DY, a]
                    dz = s[_DZ, a] if dim == 3 else 0.0
                    r2 = dx * dx + dy * dy
                    if dim == 3:
                        r2 += dz * dz
                    r = math.sqrt(r2)
                    # grad_i W_ij = f r_ij (f = 0 from q = 2 on: the skin adds nothing)
                    f = gradient_factor(r, inv_h, grad_norm, kind)
                    # within the support (2h), for the mu filter below
                    t = max(2.0 - r * inv_h, 0.0)
                    vdotr = s[_DVX, a] * dx + s[_DVY, a] * dy
                    if dim == 3:
                        vdotr += s[_DVZ, a] * dz
                    mj = s[_MJ, a]
                    rhoj = s[_RHOJ, a]
                    if riemann:
                        # a dry dummy wall particle has m_j = rho_j = 0: V_j = 0
                        vol_j = mj / max(rhoj, 1e-6 * rhoi)
                        rho_ij = 0.5 * (rhoi + rhoj)
                        c_ij = 0.5 * (ci + s[_CJ, a])
                        g_dot_r = gx * dx + gy * dy
                        if dim == 3:
                            g_dot_r += gz * dz
                        p_j = s[_PJ, a] * rhoj * rhoj
                        # P_L - P_R less its hydrostatic part rho0 g . (r_i - r_j)
                        dp = p_jump - p_j - rho0 * g_dot_r
                        # (v_i - v*) . grad_i W = f r (U_R - U_L) / 2 + f r dp / (2 rho c)
                        # with (U_R - U_L) r = v_ij . r_ij; times 2 rho_i V_j (rho_i: below)
                        sum_rho += vol_j * f * (vdotr + r * dp / (rho_ij * c_ij))
                        # U_L - U_R, the pair's rate of approach (> 0: closing): along
                        # e_ij between fluid particles, twice the approach along the
                        # wall's normal n (into the water) against a wall particle
                        if against_walls:
                            dvn = s[_DVX, a] * s[_NX, a] + s[_DVY, a] * s[_NX + 1, a]
                            if dim == 3:
                                dvn += s[_DVZ, a] * s[_NX + 2, a]
                            closing = max(-2.0 * dvn, 0.0)
                        else:
                            closing = max(-vdotr / max(r, 1e-9 * h), 0.0)
                        damping = rho_ij * min(limiter * closing, c_ij) * closing
                        # 2 m_j P* / (rho_i rho_j) = V_j (P_L + P_R + damping) / rho_i
                        coef = vol_j * f * (p_i + p_j + damping) / rhoi
                        ax -= coef * dx
                        ay -= coef * dy
                        if dim == 3:
                            az -= coef * dz
                    else:
                        sum_rho += mj * f * vdotr
                    if diffusion > 0.0:
                        # (r_j - r_i) . grad_i W_ij / r^2 = -f
                        g_dot_r = gx * dx + gy * dy
                        if dim == 3:
                            g_dot_r += gz * dz
                        excess = rhoj - rhoi + hydro * g_dot_r
                        sum_diff -= excess * f * mj / rhoj
                    mu = h * vdotr / (r2 + eta2)
                    if not riemann:
                        coef = pi_term + s[_PJ, a]
                        if with_viscosity:
                            m_neg = min(mu, 0.0)   # only approaching pairs are damped
                            coef += (-alpha * (ci + s[_CJ, a]) * m_neg
                                     + 2.0 * beta * m_neg * m_neg) / (rhoi + rhoj)
                        coef *= mj * f
                        ax -= coef * dx
                        ay -= coef * dy
                        if dim == 3:
                            az -= coef * dz
                    if laminar:
                        # nu (rho_i + rho_j) / (rho_i rho_j) = nu / rho_j + nu / rho_i; a
                        # dry dummy wall particle has m_j = rho_j = 0 (the floor keeps 0 / 0 out)
                        lam = mj * f * r2 / (r2 + eta2) * (nu_i + nu / max(rhoj, 1e-6 * rhoi))
                        ax += lam * s[_DVX, a]
                        ay += lam * s[_DVY, a]
                        if dim == 3:
                            az += lam * s[_DVZ, a]
                    # |mu| kept for the maximum below: a max in this loop would stop
                    # the compiler from vectorising it
                    s[_DX, a] = abs(mu) if t > 0.0 else 0.0
                mu_i = 0.0
                for a in range(k):
                    mu_i = max(mu_i, s[_DX, a])
                if riemann:
                    sum_rho *= rhoi
                if adding:
                    drho_dt[i] += sum_rho
                    acc[i, 0] += ax
                    acc[i, 1] += ay
                    if dim == 3:
                        acc[i, 2] += az
                    mu_max[i] = max(mu_max[i], mu_i)
                else:
                    drho_dt[i] = sum_rho + diffusion * sum_diff
                    acc[i, 0] = ax + gx
                    acc[i, 1] = ay + gy
                    if dim == 3:
                        acc[i, 2] = az + gz
                    mu_max[i] = mu_i

    return pair_rates_in_d


def _variants(factory):
    """The pair loop for each D and formulation (``flow.g``'s length and
    ``flow.formulation``: args[7]), each compiled at its first call."""
    per_formulation = {form: by_dimension(lambda dim, form=form: factory(dim, form),
                                          lambda *args: len(args[7].g))
                       for form in (STANDARD, RIEMANN)}

    def call(*args):
        return per_formulation[args[7].formulation](*args)

    call.__doc__ = factory.__doc__
    call.__name__ = factory.__name__
    return call


#: the pair loop, compiled per D and formulation
pair_rates = _variants(pair_rates)

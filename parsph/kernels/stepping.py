"""Per-particle updates of the predictor-corrector scheme (Monaghan 1989).

For every state variable phi (density, velocity, position) with rate F:

    predictor  phi^(n+1/2) = phi^n + dt/2 F(phi^n)          (positions use v^n)
    corrector  phi^(n+1/2) = phi^n + dt/2 F(phi^(n+1/2))    (positions use the
                                                              corrected v^(n+1/2))
    final      phi^(n+1)   = 2 phi^(n+1/2) - phi^n = phi^n + dt F(phi^(n+1/2))

which is second order in time. The stage sequencing lives in
``parsph.integrate``; these kernels only update owned particles, in any D
(the positions' second dimension): each component is updated alone, so the
loop over them changes no bit.
"""

import math

from . import jit, jit_parallel, prange
from .state import SOUND


@jit_parallel
def predict(n_owned, half_dt, pos0, vel0, rho_start, acc, drho_dt, pos, vel, rho):
    """Half step from the state at t^n (``pos0, vel0, rho_start``) with the rates at t^n."""
    dim = pos.shape[1]
    for i in prange(n_owned):
        for d in range(dim):
            pos[i, d] = pos0[i, d] + half_dt * vel0[i, d]
            vel[i, d] = vel0[i, d] + half_dt * acc[i, d]
        rho[i] = rho_start[i] + half_dt * drho_dt[i]


@jit_parallel
def correct(n_owned, dt, pos0, vel0, rho_start, acc, drho_dt, pos, vel, rho):
    """Full step from t^n with the rates at the half step:
    v^(n+1) = v^n + dt a^(n+1/2), r^(n+1) = r^n + dt (v^n + dt/2 a^(n+1/2))."""
    half_dt = 0.5 * dt
    dim = pos.shape[1]
    for i in prange(n_owned):
        for d in range(dim):
            v_half = vel0[i, d] + half_dt * acc[i, d]
            pos[i, d] = pos0[i, d] + dt * v_half
            vel[i, d] = vel0[i, d] + dt * acc[i, d]
        rho[i] = rho_start[i] + dt * drho_dt[i]


@jit
def stable_dt(n_owned, h, acc, state, mu_max, cfl, force_factor):
    """min over owned i of cfl h / (c_i + mu_max_i) and force_factor sqrt(h / |a_i|);
    c_i is the SOUND column of the packed ``state``. Returns ``(dt, i)``, i the
    first particle that sets it (-1 when there is none)."""
    dt = math.inf
    which = -1
    for i in range(n_owned):
        dt_cv = cfl * h / (state[i, SOUND] + mu_max[i])
        if dt_cv < dt:
            dt = dt_cv
            which = i
        a2 = acc[i, 0] * acc[i, 0]
        for d in range(1, acc.shape[1]):
            a2 += acc[i, d] * acc[i, d]
        if a2 > 0.0:
            dt_f = force_factor * math.sqrt(h / math.sqrt(a2))
            if dt_f < dt:
                dt = dt_f
                which = i
    return dt, which


@jit_parallel
def advance_density(n, step, rho_start, drho_dt, floor, rho):
    """rho = max(rho_start + step drho_dt, floor) for ``[0, n)``: a scalar that a
    boundary method integrates with the fluid (the density of dynamic walls),
    in the predictor (step dt/2), the corrector (step dt) and the kick-drift
    (step dt, with the rates carried from t^n)."""
    for i in prange(n):
        rho[i] = max(rho_start[i] + step * drho_dt[i], floor)


@jit_parallel
def trapezoid_density(n, half_dt, rho_start, rate_start, rate_end, floor, rho):
    """rho = max(rho_start + dt/2 (rate_start + rate_end), floor) for ``[0, n)``:
    the closing kick of such a scalar (``half_dt`` = dt/2), as :func:`kick` does
    for the fluid's density."""
    for i in prange(n):
        rho[i] = max(rho_start[i] + half_dt * (rate_start[i] + rate_end[i]), floor)


# ---------------------------------------------------------------- kick-drift-kick
#: Columns of the rates a kick-drift-kick step carries from one step to the next
#: (one row per owned fluid particle; they travel with the particle): the
#: acceleration's D components first, then these, counted from D.
RATE_DRHO, RATE_MU, RATE_SOUND = range(3)
RATES_FIXED = 3


def rates_width(dim: int) -> int:
    """Doubles a particle carries in D dimensions."""
    return dim + RATES_FIXED


@jit_parallel
def kick_drift(n_owned, dt, pos0, vel0, rho_start, rates, pos, vel, rho):
    """First half of a velocity-Verlet step with the rates at t^n (``rates``):

        r^(n+1) = r^n + dt (v^n + dt/2 a^n)

    and the velocity and density at which the rates at t^(n+1) are evaluated,
    predicted as v^n + dt a^n and rho^n + dt (d rho/dt)^n."""
    half_dt = 0.5 * dt
    dim = pos.shape[1]
    for i in prange(n_owned):
        for d in range(dim):
            a = rates[i, d]
            pos[i, d] = pos0[i, d] + dt * (vel0[i, d] + half_dt * a)
            vel[i, d] = vel0[i, d] + dt * a
        rho[i] = rho_start[i] + dt * rates[i, dim + RATE_DRHO]


@jit_parallel
def kick(n_owned, dt, vel0, rho_start, rates, acc, drho_dt, vel, rho):
    """Second half: v^(n+1) = v^n + dt/2 (a^n + a^(n+1)), and the density alike
    (the trapezoidal rule); ``rates`` holds those at t^n, ``acc`` and
    ``drho_dt`` those just evaluated."""
    half_dt = 0.5 * dt
    dim = vel.shape[1]
    for i in prange(n_owned):
        for d in range(dim):
            vel[i, d] = vel0[i, d] + half_dt * (rates[i, d] + acc[i, d])
        rho[i] = rho_start[i] + half_dt * (rates[i, dim + RATE_DRHO] + drho_dt[i])


@jit_parallel
def keep_rates(n_owned, acc, drho_dt, mu_max, state, rates):
    """The evaluator's rates (and the sound speed and viscous rate the stable
    step needs) into the rows the particles carry to the next step."""
    dim = acc.shape[1]
    for i in prange(n_owned):
        for d in range(dim):
            rates[i, d] = acc[i, d]
        rates[i, dim + RATE_DRHO] = drho_dt[i]
        rates[i, dim + RATE_MU] = mu_max[i]
        rates[i, dim + RATE_SOUND] = state[i, SOUND]


@jit_parallel
def take_rates(n_owned, rates, acc, drho_dt, mu_max, state):
    """The carried rows back into the evaluator's arrays (after the particles
    were reordered or migrated), so that the stable step reads them there."""
    dim = acc.shape[1]
    for i in prange(n_owned):
        for d in range(dim):
            acc[i, d] = rates[i, d]
        drho_dt[i] = rates[i, dim + RATE_DRHO]
        mu_max[i] = rates[i, dim + RATE_MU]
        state[i, SOUND] = rates[i, dim + RATE_SOUND]

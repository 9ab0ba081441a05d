"""The Riemann formulation of the pair sums (Zhang, Hu & Adams 2017) against
its formulas written out pair by pair in the paper's own variables (the
left and right states along e_ij, U*, P*), for fluid neighbours and for wall
particles (whose damping takes the approach along the wall's normal); still
water under a level surface is left alone; and the case file's rules."""

import numpy as np
import pytest

from lattice import lattice
from parsph.config import CaseError, parse_case
from parsph.kernels import records
from parsph.kernels.pairs import (FLUID_PAIRS, NO_NORMALS, RIEMANN, STANDARD, WALL_PAIRS,
                                  pair_rates)
from parsph.kernels.records import PairMode, Rates
from parsph.kernels.smoothing import (CUBIC_SPLINE, SUPPORT, WENDLAND_C2, gradient_factor,
                                      normalisation)
from parsph.kernels.state import MASS, P_RHO2, RHO, SOUND, pack_fluid, width
from parsph.neighbour_lists import VerletList
from parsph.particles import ParticleSet
from parsph.scene import resolve_parameters

RHO0, C0, G, ETA = 1000.0, 20.0, 9.81, 3.0
DX = 0.01
H = 1.3 * DX


TAIT = records.Tait(RHO0, C0, 7.0, RHO0 * C0 * C0 / 7.0)


def smoothing(kernel, dim):
    return records.Smoothing(kernel, H, 1.0 / H, normalisation(H, kernel, dim) / (H * H),
                             SUPPORT * H, 0.01 * H * H)


def packed(pos, vel, rho, mass):
    m = len(pos)
    state, pressure = np.empty((m, width(pos.shape[1]))), np.empty(m)
    pack_fluid(0, m, pos, vel, mass, rho, TAIT, state, pressure)
    return state


def neighbours(query, source, same_set):
    dim = query.pos.shape[1]
    near = VerletList(SUPPORT * H, 0.0, same_set, (-1.0,) * dim, SUPPORT * H)
    near.build(query, source)
    return near.count, near.table


def particle_set(pos, vel, rho, mass, first_id=0, normal=None):
    m = len(pos)
    extra = {"normal": normal} if normal is not None else None
    return ParticleSet(pos, vel, rho, mass, np.arange(first_id, first_id + m),
                       np.zeros(m, dtype=np.int8), extra=extra)


def reference(own, other, pos_i, vel_i, pos_j, vel_j, g, kern, normal=None, no_tension=False):
    """d rho/dt and dv/dt (without g) of every ``own`` particle from every
    ``other`` one within 2h: Zhang, Hu & Adams (2017), eqs. of the linearised
    Riemann solver, with the hydrostatic part of P_L - P_R taken out and, against
    wall particles (``normal`` given), U_L - U_R = -2 (v_i - v_w) . n in P*;
    ``no_tension``: only a positive P_i in P*."""
    dim = pos_i.shape[1]
    drho, acc = np.zeros(len(own)), np.zeros((len(own), dim))
    capped = 0   # pairs whose damping speed beta is the sound speed (the limiter's cap)
    for i in range(len(own)):
        rho_i, p_i, c_i = own[i, RHO], own[i, P_RHO2] * own[i, RHO] ** 2, own[i, SOUND]
        # the pressure jump with the pressure as it is, P* with only a positive one
        p_jump = p_i
        if no_tension:
            p_i = max(p_i, 0.0)
        for j in range(len(other)):
            r_ij = pos_i[i] - pos_j[j]
            r = np.linalg.norm(r_ij)
            if r == 0.0 or r >= SUPPORT * H:
                continue
            grad = gradient_factor(r, kern.inv_h, kern.grad_norm, kern.kind) * r_ij
            e = -r_ij / r                       # from i towards j
            u_left, u_right = vel_i[i] @ e, vel_j[j] @ e
            rho_j, m_j = other[j, RHO], other[j, MASS]
            if m_j == 0.0:
                continue   # a dry dummy wall particle: no volume, no part in the sums
            p_j, c_j = other[j, P_RHO2] * rho_j ** 2, other[j, SOUND]
            rho_bar, c_bar = 0.5 * (rho_i + rho_j), 0.5 * (c_i + c_j)
            dp = p_jump - p_j - RHO0 * (np.asarray(g) @ r_ij)
            u_star = 0.5 * (u_left + u_right) + dp / (2.0 * rho_bar * c_bar)
            jump = u_left - u_right if normal is None else -2.0 * (vel_i[i] - vel_j[j]) @ normal[j]
            beta = min(ETA * max(jump, 0.0), c_bar)
            capped += beta == c_bar
            p_star = 0.5 * (p_i + p_j) + 0.5 * rho_bar * beta * jump
            v_star = u_star * e + (0.5 * (vel_i[i] + vel_j[j]) - 0.5 * (u_left + u_right) * e)
            drho[i] += 2.0 * rho_i * m_j / rho_j * (vel_i[i] - v_star) @ grad
            acc[i] -= 2.0 * m_j * p_star / (rho_i * rho_j) * grad
    return drho, acc, capped


def rates(own, other, count, table, kern, how=None, form=RIEMANN, eta=ETA, alpha=0.0):
    """(d rho/dt, dv/dt) of every ``own`` row from the pair loop; gravity along
    the last axis; ``how`` the neighbours' :class:`PairMode` (default: fluid)."""
    m, dim = len(own), 2 if own.shape[1] == width(2) else 3
    g = (0.0,) * (dim - 1) + (-G,)
    flow = records.Flow(g, 0.0, RHO0 / C0 ** 2, form, RHO0, eta)
    visc = records.Viscosity(alpha, 0.0, alpha > 0.0, 0.0, 0.0)
    drho, acc, mu = np.zeros(m), np.zeros((m, dim)), np.zeros(m)
    pair_rates(m, own, other, count, table, kern, visc, flow,
               how or PairMode(FLUID_PAIRS, False, NO_NORMALS), Rates(drho, acc, mu))
    return drho, acc


def cloud(dim, n, seed, shift=0.0, speed=0.5):
    """A jittered lattice of n^D particles with random velocities (std ``speed``)
    and densities."""
    rng = np.random.default_rng(seed)
    pos = lattice(n, DX, dim) + rng.uniform(-0.2, 0.2, (n ** dim, dim)) * DX
    pos[:, -1] += shift
    vel = rng.normal(0.0, speed, pos.shape)
    rho = RHO0 * (1.0 + rng.uniform(-0.01, 0.02, len(pos)))
    return pos, vel, rho, rho * DX ** dim


@pytest.mark.parametrize("dim,kernel,speed", [(2, CUBIC_SPLINE, 0.5), (2, WENDLAND_C2, 0.5),
                                              (3, WENDLAND_C2, 0.5), (2, CUBIC_SPLINE, 5.0)])
def test_fluid_pairs_are_the_riemann_solvers(dim, kernel, speed):
    # at 5 m/s pairs close faster than c / eta: beta is capped at the sound speed
    pos, vel, rho, mass = cloud(dim, 7 if dim == 2 else 5, seed=dim + kernel, speed=speed)
    state = packed(pos, vel, rho, mass)
    fluid = particle_set(pos, vel, rho, mass)
    count, table = neighbours(fluid, fluid, True)
    kern = smoothing(kernel, dim)
    g = (0.0,) * (dim - 1) + (-G,)
    # an artificial viscosity given to the loop is not used by this formulation
    drho, acc = rates(state, state, count, table, kern, alpha=0.5)
    want_drho, want_acc, capped = reference(state, state, pos, vel, pos, vel, g, kern)
    assert (capped > 0) == (speed > 1.0)
    scale_rho, scale_acc = np.abs(want_drho).max(), np.abs(want_acc).max()
    np.testing.assert_allclose(drho, want_drho, rtol=0, atol=1e-12 * scale_rho)
    np.testing.assert_allclose(acc - np.array(g), want_acc, rtol=0, atol=1e-12 * scale_acc)
    # the standard sums (no viscosity) differ by far more than that tolerance
    drho_s, acc_s = rates(state, state, count, table, kern, form=STANDARD)
    assert np.abs(drho_s - drho).max() > 0.01 * scale_rho
    assert np.abs(acc_s - acc).max() > 0.01 * scale_acc


@pytest.mark.parametrize("dim", [2, 3])
def test_wall_pairs_damp_the_approach_along_the_normal(dim):
    pos, vel, rho, mass = cloud(dim, 5, seed=10 + dim, shift=0.004)
    # three layers of wall particles below y (z) = 0, moving along the wall
    wall_pos, wall_vel, wall_rho, wall_mass = cloud(dim, 5, seed=20 + dim)
    wall_pos = wall_pos[wall_pos[:, -1] < 3 * DX]
    wall_pos[:, -1] -= 3 * DX
    k = len(wall_pos)
    wall_vel = np.tile(np.r_[0.3, np.zeros(dim - 1)], (k, 1))
    wall_rho, wall_mass = wall_rho[:k], wall_mass[:k]
    normal = np.tile(np.r_[np.zeros(dim - 1), 1.0], (k, 1))
    fluid = particle_set(pos, vel, rho, mass)
    walls = particle_set(wall_pos, wall_vel, wall_rho, wall_mass, first_id=len(pos),
                         normal=normal)
    state, rows = packed(pos, vel, rho, mass), packed(wall_pos, wall_vel, wall_rho, wall_mass)
    # dry dummy wall particles (above the water line) have no mass, density or pressure
    dry = slice(0, 3)
    rows[dry, MASS] = rows[dry, RHO] = rows[dry, P_RHO2] = 0.0
    count, table = neighbours(fluid, walls, False)
    assert (count[pos[:, -1] < 1.5 * DX] > 0).all()   # the first rows see the wall
    kern = smoothing(WENDLAND_C2, dim)
    g = (0.0,) * (dim - 1) + (-G,)
    for no_tension in (False, True):
        drho, acc = rates(state, rows, count, table, kern,
                          PairMode(WALL_PAIRS, no_tension, walls.normal))
        want_drho, want_acc, _ = reference(state, rows, pos, vel, wall_pos, wall_vel, g, kern,
                                           normal=normal, no_tension=no_tension)
        assert np.isfinite(drho).all() and np.isfinite(acc).all()
        np.testing.assert_allclose(drho, want_drho, rtol=0,
                                   atol=1e-12 * np.abs(want_drho).max())
        np.testing.assert_allclose(acc, want_acc, rtol=0, atol=1e-12 * np.abs(want_acc).max())
    # a particle sliding along the wall is not braked by it: only the pressures
    sliding = vel.copy()
    sliding[:, -1] = 0.0
    state = packed(pos, sliding, rho, mass)
    how = PairMode(WALL_PAIRS, False, walls.normal)
    _, acc = rates(state, rows, count, table, kern, how)
    _, acc_undamped = rates(state, rows, count, table, kern, how, eta=0.0)
    np.testing.assert_array_equal(acc, acc_undamped)


def hydrostatic_lattice(dim, n):
    """A lattice n dx deep at rest whose pressures are hydrostatic, rho0 g (n dx - y)."""
    pos = lattice(n, DX, dim)
    pressure = RHO0 * G * (n * DX - pos[:, -1])
    rho = RHO0 * (1.0 + 7.0 * pressure / (RHO0 * C0 * C0)) ** (1.0 / 7.0)
    return pos, rho


@pytest.mark.parametrize("dim,n", [(2, 30), (3, 14)])
def test_still_water_is_left_alone_up_to_the_surface(dim, n):
    pos, rho = hydrostatic_lattice(dim, n)
    vel = np.zeros_like(pos)
    mass = rho * DX ** dim
    state = packed(pos, vel, rho, mass)
    fluid = particle_set(pos, vel, rho, mass)
    count, table = neighbours(fluid, fluid, True)
    drho, acc = rates(state, state, count, table, smoothing(CUBIC_SPLINE, dim))
    edge = SUPPORT * H
    side = ((pos[:, :-1] > edge) & (pos[:, :-1] < n * DX - edge)).all(axis=1)
    # to the free surface, where the kernel is cut: the hydrostatic pressure
    # difference is not diffused (rounding only, against what one hydrostatic
    # pressure step would give: rho g dx / c0 per kernel gradient)
    scale = RHO0 * G * DX / C0 / H
    assert np.abs(drho[side & (pos[:, -1] > edge)]).max() < 1e-9 * scale
    # away from every edge the pressures balance gravity (the lattice's kernel sums)
    inner = side & (pos[:, -1] > edge) & (pos[:, -1] < n * DX - edge)
    assert np.abs(acc[inner]).max() < 0.01 * G


CASE = {
    "name": "t", "time": {"end": 0.1},
    "particles": {"dx": 0.02},
    "physics": {"formulation": "riemann"},
    "walls": [{"start": [0, 0], "end": [1, 0]}],
    "fluid": [{"x": [0.1, 0.5], "y": [0.0, 0.2]}],
}


def case_with(**physics):
    return {**CASE, "physics": {**CASE["physics"], **physics}}


def test_riemann_case_without_artificial_viscosity():
    case = parse_case(case_with())
    assert case.physics.formulation == "riemann"
    assert parse_case(case_with(alpha=0.0)).physics.alpha == 0.0
    # the defaults, which a resolved case (a restart's, --check's) states, are
    # accepted and not used
    resolved = parse_case(case_with(alpha=0.01, beta=0.0))
    assert not resolve_parameters(resolved).with_viscosity


@pytest.mark.parametrize("key", ["alpha", "beta"])
def test_an_artificial_viscosity_with_the_riemann_solver_is_refused(key):
    with pytest.raises(CaseError, match=rf"^physics\.{key} = 0\.05: not used with "
                                        r"physics\.formulation = 'riemann'"):
        parse_case(case_with(**{key: 0.05}))


def test_a_riemann_limiter_without_the_riemann_solver_is_refused():
    assert parse_case(case_with(formulation="standard", riemann_limiter=3.0))
    with pytest.raises(CaseError, match=r"^physics\.riemann_limiter = 10: used only with "
                                        r"physics\.formulation = 'riemann'"):
        parse_case(case_with(formulation="standard", riemann_limiter=10.0))


def test_an_unknown_formulation_is_refused():
    with pytest.raises(CaseError, match=r"physics\.formulation = roe: allowed values are 'standard', 'riemann'"):
        parse_case(case_with(formulation="roe"))

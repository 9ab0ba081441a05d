"""Budgets and kernels against what they must equal: outflow bookkeeping, the
Tait law, the Lennard-Jones force, momentum conservation of the pair sums,
snapshot energies from the arrays, and moving walls where their motion has them."""

import math

import numpy as np
import pytest

from conftest import CASES, run_cli
from parsph import launch
from parsph.io import read_attrs, read_snapshot, snapshot_names

SHORT_FLOOR = ["particles.dx=0.02", "walls.0.end=[0.6,0]", "domain.x=[-0.05,0.6]",
               "time.end=0.6", "output.interval=0.05", "guard.outflow_per_step=0.05"]


def sets(values):
    out = []
    for v in values:
        out += ["--set", v]
    return out


def check_outflow(path):
    names = snapshot_names(path)
    first = read_snapshot(path, names[0])
    m0, n0 = first["fluid_mass"], int(first["fluid_count"])
    removed_any = 0
    for name in names:
        s = read_snapshot(path, name)
        fluid = s["kind"] == 0
        kept_mass = math.fsum(s["mass"][fluid])
        assert int(fluid.sum()) + int(s["removed_count"]) == n0, name
        assert kept_mass + s["removed_mass"] == pytest.approx(m0, rel=1e-12), name
        assert s["fluid_mass"] == pytest.approx(kept_mass, rel=1e-12)
        removed_any = max(removed_any, int(s["removed_count"]))
    assert removed_any > 20   # water did leave past the short floor
    return removed_any


def test_outflow_accounting_serial_and_two_ranks(tmp_path):
    serial = tmp_path / "serial.h5"
    r = run_cli(CASES / "dam_break.yaml", "--output", serial, *sets(SHORT_FLOOR))
    assert r.returncode == 0, r.stderr
    n_serial = check_outflow(serial)
    two = tmp_path / "two.h5"
    r = launch.run(["-m", "parsph", CASES / "dam_break.yaml", "--output", two,
                    *sets(SHORT_FLOOR)], ranks=2, timeout=300)
    assert r.returncode == 0, r.stderr
    assert check_outflow(two) == n_serial
    assert read_attrs(two, "summary")["removed"] == read_attrs(serial, "summary")["removed"]


def test_tait_law_against_its_formula():
    from parsph.kernels.eos import density_from_pressure, tait_pressure
    from parsph.kernels.records import Tait
    rho0, c0, gamma = 1000.0, 24.26, 7.0
    eos = Tait(rho0, c0, gamma, rho0 * c0 * c0 / gamma)
    rho = np.linspace(950.0, 1050.0, 11)
    p = np.empty_like(rho)
    tait_pressure(len(rho), rho, eos, p)
    expected = rho0 * c0 ** 2 / gamma * ((rho / rho0) ** gamma - 1.0)
    assert np.allclose(p, expected, rtol=1e-13, atol=1e-9)
    back = np.array([density_from_pressure(x, rho0, c0, gamma) for x in p])
    assert np.allclose(back, rho, rtol=1e-13)


def test_lennard_jones_force_against_the_papers_formula():
    # f = D [(r0/r)^p1 - (r0/r)^p2] r / r^2 for r < r0, 0 beyond (seed paper 2.2.3)
    from parsph.boundary.lennard_jones.kernels import wall_forces
    from parsph.kernels.records import LennardJones
    lj = LennardJones(2.0, 0.01, 4.0, 2.0)
    fluid = np.array([[0.0, 0.004], [0.003, 0.005], [0.0, 0.02]])
    wall = np.array([[0.0, 0.0]])
    count = np.array([1, 1, 1])
    table = np.zeros((3, 1), dtype=np.int64)
    acc = np.zeros((3, 2))
    wall_forces(3, fluid, wall, count, table, lj, acc)
    for i, r in enumerate(fluid):
        d = np.linalg.norm(r)
        expect = (lj.strength * ((lj.r0 / d) ** 4 - (lj.r0 / d) ** 2) * r / d ** 2
                  if d < lj.r0 else np.zeros(2))
        assert np.allclose(acc[i], expect, rtol=1e-13, atol=0.0), i


def test_pair_sums_conserve_momentum():
    # a free blob (no walls, no gravity): sum_i m_i a_i = 0 to rounding, since
    # the pressure and viscous pair terms are antisymmetric
    from parsph.config import load_case
    from parsph.evaluate import RateEvaluator
    from parsph.scene import build_scene
    case = load_case(CASES / "dam_break.yaml", ["particles.dx=0.02", "walls=[]",
                                                "domain.x=[-1,1]", "domain.y=[-1,1]"])
    scene = build_scene(case)
    f = scene.fluid
    rng = np.random.default_rng(1)
    f.pos += rng.normal(0.0, 0.1 * scene.par.dx, f.pos.shape)    # not a lattice
    f.vel[:] = rng.normal(0.0, 0.5, f.vel.shape)                  # viscosity acts
    f.rho *= 1.0 + 0.01 * rng.standard_normal(len(f.rho))
    ev = RateEvaluator(scene.par, None, 0.3 * scene.par.h, (-1.0, -1.0))
    ev.rebuild_lists(f)
    ev.evaluate(f)
    internal = ev.acc - np.array([0.0, -scene.par.gravity])   # the pair terms alone
    force = (f.mass[:, None] * internal).sum(axis=0)
    scale = np.abs(f.mass[:, None] * internal).sum()
    assert scale > 1.0 and np.abs(force).max() < 1e-12 * scale, (force, scale)


def test_snapshot_energies_from_the_arrays(tmp_path):
    out = tmp_path / "db.h5"
    r = run_cli(CASES / "dam_break.yaml", "--output", out, "--set", "particles.dx=0.02",
                "--set", "time.end=0.3", "--set", "output.interval=0.1",
                "--set", "boundary.method=dummy")
    assert r.returncode == 0, r.stderr
    g = read_attrs(out, "parameters")["gravity"]
    for name in snapshot_names(out):
        s = read_snapshot(out, name)
        fluid = s["kind"] == 0
        m, v, y = s["mass"][fluid], s["velocity"][fluid], s["position"][fluid, 1]
        assert s["kinetic_energy"] == pytest.approx(0.5 * np.sum(m * (v ** 2).sum(axis=1)),
                                                    rel=1e-12)
        assert s["potential_energy"] == pytest.approx(np.sum(m * g * y), rel=1e-12)
        assert s["momentum"] == pytest.approx((m[:, None] * v).sum(axis=0), rel=1e-12,
                                              abs=1e-12)


def test_moving_walls_are_where_their_motion_has_them(tmp_path):
    from parsph.motion import SineMotion
    out = tmp_path / "slosh.h5"
    r = run_cli(CASES / "sloshing.yaml", "--output", out, "--set", "particles.dx=0.02",
                "--set", "time.end=0.3", "--set", "output.interval=0.05")
    assert r.returncode == 0, r.stderr
    motion = SineMotion((1.0, 0.0), 2.0, 0.0)   # the case's tank motion
    first = read_snapshot(out, 0)
    moving = first["kind"] == 2
    assert moving.sum() > 100
    for name in snapshot_names(out):
        s = read_snapshot(out, name)
        t = float(s["time"])
        assert np.allclose(s["position"][moving], first["position"][moving]
                           + motion.displacement(t), rtol=0, atol=1e-13)
        assert np.allclose(s["velocity"][moving], motion.velocity(t), rtol=0, atol=1e-13)
        assert np.allclose(s["wall_shift"], motion.displacement(t), rtol=0, atol=1e-13)

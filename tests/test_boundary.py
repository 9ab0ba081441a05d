"""Boundary methods: the registry and the seam, and the dynamic boundary
condition (Crespo et al. 2007) against hydrostatics and walls that hold."""

import re

import numpy as np
import pytest

from conftest import CASES, ROOT, run_cli
from parsph.analysis import penetrations
from parsph.boundary import METHODS, method_class
from parsph.config import BoundaryConfig, load_case
from parsph.io import read_attrs, read_snapshot, snapshot_names
from parsph.scene import build_scene


def test_schema_offers_what_the_registry_has():
    import dataclasses
    field = {f.name: f for f in dataclasses.fields(BoundaryConfig)}["method"]
    assert tuple(field.metadata["choices"]) == tuple(METHODS)
    for name in METHODS:
        assert method_class(name).info.name == name


def test_no_module_outside_the_boundary_package_names_a_method():
    # the seam: adding a method means adding a module, not editing the loop
    names = "|".join(METHODS)
    pattern = re.compile(rf"[\"']({names})[\"']")
    package = ROOT / "parsph"
    offenders = [str(p.relative_to(ROOT)) for p in package.rglob("*.py")
                 if "boundary" not in p.relative_to(package).parts
                 and pattern.search(p.read_text())]
    assert offenders == []


@pytest.mark.parametrize("method", list(METHODS))
def test_every_method_builds_the_dam_break(method):
    scene = build_scene(load_case(CASES / "dam_break.yaml",
                                  ["particles.dx=0.02", f"boundary.method={method}"]))
    walls = scene.walls
    assert len(walls) > 0 and np.isfinite(walls.pos).all()
    assert set(np.unique(walls.kind)) == {1}
    fluid_halo, wall_halo = scene.method.halo_widths(scene.par, 0.3 * scene.par.h)
    assert fluid_halo >= scene.par.support and wall_halo > 0
    # wall particles lie on the line or behind it, never on the water side
    x, y = walls.pos.T
    assert ((y <= 1e-12) | (x <= 1e-12)).all()


def test_dynamic_walls_start_hydrostatic_under_water():
    scene = build_scene(load_case(CASES / "still_water.yaml",
                                  ["particles.dx=0.02", "boundary.method=dynamic"]))
    par, walls = scene.par, scene.walls
    rho, y = walls.rho, walls.pos[:, 1]
    assert rho.min() == par.rho0   # above the water: rest density
    # a floor particle half a spacing below the floor, under 0.3 m of water
    floor = (y < 0) & (walls.pos[:, 0] > 0.1) & (walls.pos[:, 0] < 0.9)
    depth = 0.3 - y[floor]
    b = par.rho0 * par.c0 ** 2 / par.gamma
    expected = par.rho0 * (1.0 + par.rho0 * par.gravity * depth / b) ** (1.0 / par.gamma)
    assert np.allclose(rho[floor], expected, rtol=1e-12)


@pytest.mark.parametrize("method,scheme,bottom,l2,moved", [
    ("dynamic", "predictor_corrector", 0.03, 0.04, 0.3),
    ("dynamic", "kick_drift_kick", 0.03, 0.04, 0.3),
    ("dynamic_deficit", "kick_drift_kick", 0.03, 0.04, 0.3),
    ("mdbc", "predictor_corrector", 0.015, 0.025, 0.1),
])
def test_layered_walls_hold_still_water(tmp_path, method, scheme, bottom, l2, moved):
    # hydrostatics is the reference: pressure against rho0 g (H - y) after the
    # first 0.5 s; measured at dx = 2 cm over 2 s, dynamic walls: bottom-row
    # pressure within 2.0%, L2 2.9%, interior particles (2h from every wall and
    # the surface) moved 0.18 dx, none below the floor line (the
    # predictor-corrector; the kick-drift-kick step, which advances the wall
    # densities alike: 1.99%, 2.8%, 0.18 dx; with the dry deficit, the walls above
    # the water below rho0: DEFICIT_STILL); mDBC walls: 0.70%, 1.44%, 0.026 dx
    from parsph.analysis import hydrostatic_errors
    out = tmp_path / "still.h5"
    deficit = method == "dynamic_deficit"
    method = "dynamic" if deficit else method
    r = run_cli(CASES / "still_water.yaml", "--output", out, "--set", "particles.dx=0.02",
                "--set", f"boundary.method={method}", "--set", f"time.scheme={scheme}",
                "--set", f"boundary.dry_deficit={str(deficit).lower()}")
    assert r.returncode == 0, r.stderr
    par = read_attrs(out, "parameters")
    first = read_snapshot(out, 0)
    for name in snapshot_names(out):
        snap = read_snapshot(out, name)
        fluid = snap["kind"] == 0
        assert snap["position"][fluid, 1].min() > 0.0
        wall_density = snap["density"][~fluid]
        if method == "mdbc":   # dry wall particles (above the water) have none
            wall_density = wall_density[wall_density > 0.0]
        if deficit:
            # those more than 2h + dx above the water start below rho0 and stay
            # there; those under the water (2h below its top) are at or above rho0
            wall_y = snap["position"][~fluid, 1]
            dry = wall_y > 0.3 + 2 * par["h"] + par["dx"]
            start = first["density"][~fluid][dry]
            # the fourth layer lies beyond 2h of any water, and the top 2h of each
            # side wall is by its free end: no deficit there
            assert (start <= par["rho0"]).all() and (start < par["rho0"]).sum() >= 6
            np.testing.assert_array_equal(wall_density[dry], first["density"][~fluid][dry])
            # (not held at rho0: the deepest layer, next to no water, drifts a
            # hair under it; it acts with rho0)
            wall_density = wall_density[wall_y < 0.3 - 2 * par["h"]] * (1 + 1e-6)
        assert wall_density.min() >= par["rho0"]   # never below rest density
        if snap["time"] >= 0.5:
            err = hydrostatic_errors(snap, par["rho0"], par["gravity"], 0.3, par["dx"])
            assert abs(err["bottom_error"]) < bottom and err["l2"] < l2, (name, err)
    last = read_snapshot(out, -1)
    fluid = first["kind"] == 0
    x, y = first["position"][fluid].T
    h = par["h"]
    inner = (x > 2 * h) & (x < 1 - 2 * h) & (y < 0.3 - 2 * h)
    shift = np.linalg.norm(last["position"][fluid] - first["position"][fluid], axis=1)
    assert shift[inner].max() < moved * par["dx"]


@pytest.mark.parametrize("case,sets", [
    ("dam_break", ["particles.dx=0.02"]),
    ("dam_break", ["particles.dx=0.02", "boundary.dry_deficit=true"]),
    ("wave_maker", ["particles.dx=0.01", "time.end=0.32"]),   # the moving plate
])
def test_dynamic_walls_hold_the_water(tmp_path, case, sets):
    # with the guard's wall check off, count from the snapshots the fluid behind
    # each wall line, the plate where its motion has it
    out = tmp_path / "run.h5"
    args = [CASES / f"{case}.yaml", "--output", out, "--set", "boundary.method=dynamic",
            "--set", "guard.wall_crossing=false"]
    for s in sets:
        args += ["--set", s]
    r = run_cli(*args)
    assert r.returncode == 0, r.stderr
    names = snapshot_names(out)
    assert len(names) > 10
    assert [penetrations(out, n) for n in names] == [0] * len(names)
    if case == "wave_maker":
        last = read_snapshot(out, -1)
        assert last["wall_shift"][0][0] == pytest.approx(0.8 * 0.3)   # the plate moved


def test_dry_deficit_starts_only_dry_walls_below_rest_density():
    # still water 0.3 m deep in a tank 0.5 m high, dx = 2 cm, Wendland h = 2 dx:
    # the walls under the water start where they start without the deficit
    # (the water there gives them a full share); a first-layer particle of a
    # side wall well above the water lacks the share a half-plane of water on
    # the fluid's lattice would give it, rho0 dx^2 sum_a sum_{b >= 1}
    # W(dx sqrt(a^2 + b^2)) (rows of water b spacings in front of it), the
    # second layer the rows b >= 2
    from parsph.kernels.smoothing import kernel_value
    sets = ["particles.dx=0.02", "boundary.method=dynamic"]
    plain = build_scene(load_case(CASES / "still_water.yaml", sets))
    dry = build_scene(load_case(CASES / "still_water.yaml", sets + ["boundary.dry_deficit=true"]))
    par = dry.par
    assert dry.par.wall["dry_deficit"] and not plain.par.wall["dry_deficit"]
    assert np.array_equal(plain.walls.ids, dry.walls.ids)
    x, y = dry.walls.pos.T
    h, dx = par.h, par.dx
    under = (y < 0.3 - 2 * h) & ((x > 0.1) & (x < 0.9) | (y > 0.0))
    assert under.sum() > 100
    assert np.array_equal(dry.walls.rho[under], plain.walls.rho[under])
    above = (y > 0.3 + 2 * h) & (y < 0.5 - 2 * h)

    def rows_from(first):
        return par.rho0 * dx ** 2 * sum(kernel_value(dx * np.hypot(a, b), h, par.kernel, 2)
                                        for a in range(-5, 6) for b in range(first, 6))
    for layer in (0, 1):
        side = above & np.isclose(np.abs(x - 0.5), 0.5 + (layer + 0.5) * dx)
        assert side.sum() >= 4
        deficit = plain.walls.rho[side] - dry.walls.rho[side]
        np.testing.assert_allclose(deficit, rows_from(layer + 1), rtol=1e-12)
    assert rows_from(1) == pytest.approx(0.3146 * par.rho0, rel=1e-3)
    assert (dry.walls.rho >= par.rho0 - rows_from(1) * (1 + 1e-12)).all()


def test_dry_deficit_leaves_an_obstacles_edges_alone():
    # SPHERIC Test 2 in 3D (dx = 4 cm, h = 6 cm): the box's faces are dry at
    # the start. On its front face (x = 0.8245 m, 0.403 m wide, 0.161 m high)
    # the first layer keeps its deficit only farther than 2h from the face's
    # convex edges (its sides and its top: water leaves the face there), and
    # by its foot, where it meets the floor (a corner, as in a tank); every
    # particle of the box's top, no wider than 4h, is within 2h of an edge
    plain = build_scene(load_case(CASES / "dam_break_3d.yaml", []))
    dry = build_scene(load_case(CASES / "dam_break_3d.yaml", ["boundary.dry_deficit=true"]))
    names = list(dry.lines.names)
    deficit = plain.walls.rho - dry.walls.rho
    x, y, z = dry.walls.pos.T
    support = dry.par.support
    front = (dry.walls.wall == names.index("box (x_max)")) & np.isclose(x, 0.8245 - 0.5 * 0.04) \
        & (z > 0.0)
    inner = front & (y > 0.2985 + support) & (y < 0.7015 - support) & (z < 0.161 - support)
    assert inner.sum() >= 2 and (front & ~inner).sum() >= 10
    assert (deficit[inner] > 0.1 * dry.par.rho0).all()
    assert (deficit[front & ~inner] == 0.0).all()
    box = np.isin(dry.walls.wall, [k for k, n in enumerate(names) if n.startswith("box")])
    top = box & np.isclose(z, z[box].max())   # the first layer under the top
    assert top.sum() > 10 and (deficit[top] == 0.0).all()
    # the tank's dry floor ahead of the water keeps it
    floor = (dry.walls.wall == names.index("tank (bottom)")) & np.isclose(z, -0.02) \
        & (x > 1.2) & (x < 1.8) & (y > 0.2) & (y < 0.8)
    assert floor.sum() > 20 and (deficit[floor] > 0.1 * dry.par.rho0).all()


def test_dry_deficit_is_for_dynamic_walls_only():
    # the wall-impact case sets it; another method ignores it, as methods ignore
    # each other's keys, and its walls start as they always did
    sets = ["particles.dx=0.02", "boundary.method=dummy"]
    with_key = build_scene(load_case(CASES / "wall_impact.yaml", sets))
    without = build_scene(load_case(CASES / "wall_impact.yaml",
                                    sets + ["boundary.dry_deficit=false"]))
    assert load_case(CASES / "wall_impact.yaml", []).boundary.dry_deficit
    assert not with_key.par.wall["dry_deficit"]
    assert np.array_equal(with_key.walls.rho, without.walls.rho)

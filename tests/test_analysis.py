"""The measurement tools of parsph.analysis on synthetic snapshots whose answers
are known by construction (the validation numbers depend on them)."""

import numpy as np
import pytest

from parsph.analysis import (behind, displacement, front_errors, hydrostatic_errors,
                             pressure_noise, read_reference, surface_elevation, surface_profile,
                             surge_front, wall_displacement)
from parsph.kernels.smoothing import CUBIC_SPLINE
from parsph.particles import Kind

DX = 0.01


def snapshot(pos, kind=None, **fields):
    pos = np.asarray(pos, dtype=float)
    n = len(pos)
    snap = {"position": pos, "kind": np.full(n, Kind.FLUID) if kind is None else kind,
            "id": np.arange(n)}
    snap.update(fields)
    return snap


def block(x0, x1, y0, y1, dx=DX):
    xs = np.arange(x0 + 0.5 * dx, x1, dx)
    ys = np.arange(y0 + 0.5 * dx, y1, dx)
    return np.array([(x, y) for y in ys for x in xs])


def test_surge_front_ignores_detached_spray():
    water = block(0.0, 0.4, 0.0, 0.1)
    spray = np.array([[0.9, 0.02], [0.91, 0.02]])         # further than 1.5 dx from the bulk
    walls = np.array([[2.0, 0.0]])
    pos = np.vstack([water, spray, walls])
    kind = np.array([Kind.FLUID] * (len(water) + 2) + [Kind.FIXED_WALL])
    assert surge_front(snapshot(pos, kind), 1.5 * DX) == pytest.approx(0.395)
    # the spray joins the bulk once the chain of neighbours reaches it
    bridge = np.column_stack([np.arange(0.405, 0.9, DX), np.full(50, 0.02)])
    pos = np.vstack([water, bridge, spray])
    assert surge_front(snapshot(pos), 1.5 * DX) == pytest.approx(0.91)


def test_front_errors_of_the_reference_itself_and_of_a_delayed_copy():
    ref = read_reference()
    a, g = 0.25, 9.81
    T = np.linspace(0.0, 4.0, 401)
    Z = np.interp(T, ref["T"], ref["Z"])
    t = T / np.sqrt(g / a)
    raw, shift, shifted = front_errors(t, Z * a, a, g, ref["T"], ref["Z"])
    assert raw < 1e-12 and shift == pytest.approx(0.0, abs=1e-12) and shifted < 1e-12
    # the same front 0.3 later in T: the best shift is -0.3 (the simulation made
    # earlier), and the shifted error vanishes where the delayed copy is defined
    late = np.interp(T - 0.3, ref["T"], ref["Z"], left=1.0)
    raw, shift, shifted = front_errors(t, late * a, a, g, ref["T"], ref["Z"])
    assert raw > 0.05
    assert shift == pytest.approx(-0.3, abs=1e-9)
    assert shifted < 1e-3


def test_hydrostatic_errors_of_the_exact_and_of_a_scaled_pressure():
    rho0, g, depth = 1000.0, 9.81, 0.3
    pos = block(0.0, 0.5, 0.0, depth)
    exact = rho0 * g * (depth - pos[:, 1])
    e = hydrostatic_errors(snapshot(pos, pressure=exact), rho0, g, depth, DX)
    assert e["l2"] < 1e-15 and abs(e["bottom_error"]) < 1e-15
    assert e["bottom_exact"] == pytest.approx(rho0 * g * (depth - 0.5 * DX))
    e = hydrostatic_errors(snapshot(pos, pressure=1.1 * exact), rho0, g, depth, DX)
    assert e["l2"] == pytest.approx(0.1) and e["bottom_error"] == pytest.approx(0.1)


def test_surface_elevation_and_profile_of_a_sloping_surface():
    # a surface y = 0.1 + 0.2 x, each column of particles up to below it
    cols = []
    for x in np.arange(0.005, 0.5, DX):
        top = 0.1 + 0.2 * x
        cols += [(x, y) for y in np.arange(0.005, top, DX)]
    pos = np.array(cols)
    snap = snapshot(pos)
    for x in (0.105, 0.255, 0.405):
        assert 0.1 + 0.2 * x - DX <= surface_elevation(snap, x, 0.5 * DX, 1.5 * DX) \
            <= 0.1 + 0.2 * x
    assert np.isnan(surface_elevation(snap, 0.8, 0.5 * DX, 1.5 * DX))
    edges, top = surface_profile(snap, 0.0, 0.6, 0.05, 1.5 * DX)
    assert len(edges) == 12 and np.isnan(top[10:]).all()
    right = edges[:10] + 0.05       # the highest column of a bin is at its right
    assert (np.abs(top[:10] - (0.1 + 0.2 * right)) <= DX).all()


def test_behind_a_wall_line_within_its_length():
    starts, ends = np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]])
    normals = np.array([[0.0, 1.0]])
    pos = np.array([[0.5, 0.01], [0.5, -0.001], [0.5, -0.02], [1.5, -0.5]])
    assert behind(pos, starts, ends, normals).tolist() == [False, True, True, False]
    assert behind(pos, starts, ends, normals, depth=0.01).tolist() == [False, False, True, False]


def test_displacements_by_id():
    first = snapshot([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    later = snapshot([[0.0, 0.5], [1.0, 0.0], [2.3, 0.4]])
    assert displacement(first, later) == pytest.approx([0.5, 0.0, 0.5])
    kind = np.array([Kind.FLUID, Kind.MOVING_WALL, Kind.MOVING_WALL])
    first["kind"] = later["kind"] = kind
    assert wall_displacement(later, first) == pytest.approx([0.15, 0.2])
    first["kind"] = np.full(3, Kind.FIXED_WALL)
    assert (wall_displacement(later, first) == 0).all()


def test_pressure_noise_sees_particle_to_particle_noise_not_a_smooth_field():
    pos = block(0.0, 0.4, 0.0, 0.3)
    n = len(pos)
    rho = np.full(n, 1000.0)
    common = dict(mass=1000.0 * DX * DX * np.ones(n), density=rho)
    h = 1.3 * DX
    smooth = 1000.0 * 9.81 * (0.3 - pos[:, 1])          # hydrostatic, 2943 Pa at the floor
    assert pressure_noise(snapshot(pos, pressure=smooth, **common), h, CUBIC_SPLINE) < 15.0
    # +-100 Pa alternating from particle to particle (a checkerboard): the kernel
    # average of the 3 x 3 neighbourhood nearly cancels it, the particle keeps its own
    ix = np.round(pos[:, 0] / DX - 0.5).astype(int)
    iy = np.round(pos[:, 1] / DX - 0.5).astype(int)
    checker = 100.0 * (-1.0) ** (ix + iy)
    noisy = pressure_noise(snapshot(pos, pressure=smooth + checker, **common), h, CUBIC_SPLINE)
    assert 90.0 < noisy < 115.0
    assert pressure_noise(snapshot(pos[:0], pressure=smooth[:0], mass=common["mass"][:0],
                                   density=rho[:0]), h, CUBIC_SPLINE) == 0.0

"""The run guard: each check stops a run with a message naming the step, time,
particle, quantity and limit, and leaves the last good state in the file."""

import math
import re

import h5py
import numpy as np
import pytest

from conftest import CASES, run_cli
from parsph.io import read_attrs, read_snapshot, snapshot_names
from parsph.kernels import health as kernels
from parsph.kernels import stepping

# ------------------------------------------------------------------ kernels


def _fluid(n=5):
    pos = np.column_stack([np.linspace(0.1, 0.5, n), np.full(n, 0.1)])
    return pos, np.zeros((n, 2)), np.full(n, 1000.0)


@pytest.mark.parametrize("field,row,value", [
    ("pos", (2, 0), math.nan), ("vel", (3, 1), math.inf), ("rho", (4,), -math.inf)])
def test_scan_finds_non_finite_values(field, row, value):
    pos, vel, rho = _fluid()
    {"pos": pos, "vel": vel, "rho": rho}[field][row] = value
    code, i, *_ = kernels.scan_fluid(len(rho), pos, vel, rho, 1000.0, 0.1, 10.0)
    assert code == kernels.NOT_FINITE and i == row[0]


def test_scan_finds_the_fastest_and_the_densest():
    pos, vel, rho = _fluid()
    vel[1] = (3.0, 4.0)
    rho[3] = 1150.0
    rho[2] = 880.0
    code, i, value, dev, speed = kernels.scan_fluid(5, pos, vel, rho, 1000.0, 0.1, 4.9)
    assert (code, i, value) == (kernels.TOO_FAST, 1, 5.0)
    code, i, value, dev, speed = kernels.scan_fluid(5, pos, vel, rho, 1000.0, 0.1, 6.0)
    assert (code, i) == (kernels.DENSITY, 3) and value == pytest.approx(0.15)
    code, i, value, dev, speed = kernels.scan_fluid(5, pos, vel, rho, 1000.0, 0.2, 6.0)
    assert code == kernels.OK and dev == pytest.approx(0.15) and speed == 5.0
    # only owned entries are looked at
    rho[4] = math.nan
    assert kernels.scan_fluid(4, pos, vel, rho, 1000.0, 0.2, 6.0)[0] == kernels.OK


def _passage(n, p0, p1, starts_then, ends_then, starts, ends, normals, depth, closed=None):
    """The guard's call in 2D: segments from start to end, their one edge end - start
    (``closed``: every end closed unless given)."""
    closed = np.ones((len(starts), 2, 2)) if closed is None else closed
    return kernels.wall_passage(n, p0, p1, starts_then, starts, (ends - starts)[:, None, :],
                                normals, closed, depth)


def test_wall_clearance_signed_and_within_length():
    floor = (np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]]))
    pos = np.array([[0.5, 0.02], [0.3, -0.001], [1.5, -0.5]])   # the last is past the end
    def clearance(n, p):
        # each point where it started, no crossing depth: the clearance alone
        starts, ends, normals = floor
        return _passage(n, p, p, starts, ends, starts, ends, normals, math.inf)[:3]
    d, i, w = clearance(3, pos)
    assert (i, w) == (1, 0) and d == pytest.approx(-0.001)
    d, i, w = clearance(1, pos)
    assert d == pytest.approx(0.02)
    d, i, w = clearance(1, pos[2:])
    assert (d, i, w) == (math.inf, -1, -1)


# a tank's left wall, 0.5 m high, water on the right (normal +x), and its floor
TANK = (np.array([[0.0, 0.0], [0.0, 0.0]]), np.array([[0.0, 0.5], [1.0, 0.0]]),
        np.array([[1.0, 0.0], [0.0, 1.0]]))


@pytest.mark.parametrize("start,end,depth,crossed", [
    ((0.01, 0.2), (-0.002, 0.2), 0.0, 0.002),     # through the wall
    ((0.01, 0.2), (-0.002, 0.2), 0.003, 0.0),     # within the allowed depth
    ((0.01, 0.2), (-0.004, 0.2), 0.003, 0.004),   # past it
    ((0.002, 0.002), (-0.003, -0.003), 0.002, 0.003),   # out through the corner
    ((-0.01, 0.51), (-0.01, 0.49), 0.0, 0.0),     # spilled water falling outside
    ((-0.01, 0.3), (-0.02, 0.2), 0.0, 0.0),       # ... and further down
    ((0.01, 0.52), (-0.01, 0.49), 0.0, 0.0),      # over the top and down in one step
])
def test_wall_passage_tells_a_crossing_from_spill_over(start, end, depth, crossed):
    starts, ends, normals = TANK
    p0, p1 = np.array([start]), np.array([end])
    *_, found, i, w = _passage(1, p0, p1, starts, ends, starts, ends, normals, depth)
    assert found == pytest.approx(crossed)
    assert (i >= 0) == (crossed > 0)
    if crossed:
        assert w in (0, 1)


def test_wall_passage_leaves_a_free_end_open():
    # the tank's left wall meets the floor at its foot and ends free at its top,
    # 0.5 m: water going over the top 0.5 mm above it, or landing on the wall's
    # top 0.5 mm below it (within the crossing depth), has not gone through the
    # wall; water going out 0.5 mm beside the floor (the corner), or 5 mm below
    # the top, has
    from parsph.geometry import WallLines
    starts, ends, normals = TANK
    lines = WallLines(starts=starts, ends=ends, normals=normals, names=("left", "floor"),
                      motion=np.array([-1, -1]), motions=())
    closed = lines.closed_sides(0.003)
    assert closed[0, 0].tolist() == [1.0, -1.0]    # the left wall: foot, top
    assert closed[1, 0].tolist() == [1.0, -1.0]    # the floor: the corner, its far end
    over = (np.array([[0.01, 0.5005]]), np.array([[-0.004, 0.5005]]))
    onto = (np.array([[0.01, 0.4995]]), np.array([[-0.004, 0.4995]]))
    below = (np.array([[0.01, 0.495]]), np.array([[-0.004, 0.495]]))
    beside = (np.array([[0.01, -0.0005]]), np.array([[-0.004, -0.0005]]))
    for (p0, p1), free in ((over, 0.0), (onto, 0.0), (below, 0.004), (beside, 0.004)):
        *_, found, i, w = _passage(1, p0, p1, starts, ends, starts, ends, normals, 0.003,
                                   closed)
        assert found == pytest.approx(free)
    # with every end closed (a lid on the wall) the first counts too
    *_, found, i, w = _passage(1, *over, starts, ends, starts, ends, normals, 0.003)
    assert found == pytest.approx(0.004)


def test_wall_passage_goes_round_an_obstacles_edge():
    # a block on the floor, 0.4-0.6 m long and 0.1 m high: its left face meets
    # its top at a convex edge (0: neither extended nor cut), the floor at a
    # corner (1). Water on the top 2 mm above it that moves 5 mm past the left
    # face's plane stays outside the block and is no crossing; water that goes
    # through the left face 2 mm below the edge, or through the top 2 mm in
    # from the edge, is
    from parsph.geometry import WallLines
    starts = np.array([[0.4, 0.0], [0.4, 0.1], [0.0, 0.0]])
    ends = np.array([[0.4, 0.1], [0.6, 0.1], [1.0, 0.0]])
    normals = np.array([[-1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    lines = WallLines(starts=starts, ends=ends, normals=normals,
                      names=("left face", "top", "floor"), motion=np.array([-1, -1, -1]),
                      motions=())
    closed = lines.closed_sides(0.003)
    assert closed[0, 0].tolist() == [1.0, 0.0]     # the left face: foot, edge
    assert closed[1, 0].tolist() == [0.0, -1.0]    # the top: the edge, its free far end
    outside = (np.array([[0.398, 0.102]]), np.array([[0.405, 0.102]]))
    through_face = (np.array([[0.398, 0.098]]), np.array([[0.405, 0.098]]))
    through_top = (np.array([[0.402, 0.102]]), np.array([[0.402, 0.095]]))
    for (p0, p1), crossed in ((outside, 0.0), (through_face, 0.005), (through_top, 0.005)):
        *_, found, i, w = _passage(1, p0, p1, starts, ends, starts, ends, normals, 0.003,
                                   closed)
        assert found == pytest.approx(crossed)
    # closed as a tank's corner, the left face would have caught the first
    *_, found, i, w = _passage(1, *outside, starts, ends, starts, ends, normals, 0.003)
    assert found == pytest.approx(0.005)


def test_wall_passage_in_the_frame_of_a_moving_wall():
    # a plate at x = 0 moves right by 3 mm in the step: water 1 mm in front of it
    # that moves 1 mm is overtaken (1 mm behind the plate at the end); water that
    # moves 4 mm stays in front
    starts, ends, normals = (a[:1] for a in TANK)
    shift = np.array([0.003, 0.0])
    p0 = np.array([[0.001, 0.2], [0.001, 0.3]])
    p1 = np.array([[0.002, 0.2], [0.005, 0.3]])
    clear, _, _, found, i, w = _passage(2, p0, p1, starts, ends, starts + shift,
                                                    ends + shift, normals, 0.0)
    assert (i, w) == (0, 0) and found == pytest.approx(0.001)
    assert clear == pytest.approx(-0.001)
    # seen from the fixed frame the same particle did not cross x = 0
    *_, i, _ = _passage(2, p0, p1, starts, ends, starts, ends, normals, 0.0)
    assert i == -1


def _passage_by_definition(n, p0, p1, starts_then, starts, ends, normals, depth):
    """_passage's answer taken literally, wall by wall and particle by particle."""
    best, best_at, crossed, cross_at = math.inf, (-1, -1), 0.0, (-1, -1)
    for w in range(len(starts)):
        for i in range(n):
            t = ends[w] - starts[w]
            d0 = np.dot(p0[i] - starts_then[w], normals[w])
            if d0 < -depth:
                continue
            along, d = np.dot(p1[i] - starts[w], t), np.dot(p1[i] - starts[w], normals[w])
            if 0.0 <= along <= np.dot(t, t) and d < best:
                best, best_at = d, (i, w)
            if d < -depth:
                s = (d0 + depth) / (d0 - d)
                along0 = np.dot(p0[i] - starts_then[w], t)
                at = along0 + s * (along - along0)
                reach = depth * math.sqrt(np.dot(t, t))
                if -reach <= at <= np.dot(t, t) + reach and -d > crossed:
                    crossed, cross_at = -d, (i, w)
    return best, best_at, crossed, cross_at


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_wall_passage_matches_its_definition(seed):
    # a tank (left wall, floor, right wall) moving right in the step; particles
    # inside, near and behind its walls, some of them out through the walls
    rng = np.random.default_rng(seed)
    starts = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]])
    ends = np.array([[0.0, 0.5], [1.0, 0.0], [1.0, 0.5]])
    normals = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    moved = (starts + (0.002, 0.0), ends + (0.002, 0.0))
    n = 400
    p0 = rng.uniform([-0.05, -0.05], [1.05, 0.6], size=(n, 2))
    p1 = p0 + rng.normal(0.0, 0.004, size=(n, 2))
    p0[:20] = np.column_stack([rng.uniform(0.0, 0.003, 20), rng.uniform(0.05, 0.45, 20)])
    p1[:20] = p0[:20] - rng.uniform(0.004, 0.02, 20)[:, None] * (1.0, 0.0)
    p0[20:40] = np.column_stack([rng.uniform(0.05, 0.95, 20), rng.uniform(0.0, 0.003, 20)])
    p1[20:40] = p0[20:40] - rng.uniform(0.004, 0.02, 20)[:, None] * (0.0, 1.0)
    # past the floor's end, below its line: the deepest, but not within the floor
    p0[40], p1[40] = (1.2, -0.0005), (1.2, -0.04)
    # over the top of the left wall and down behind it in one step: no crossing
    p0[41], p1[41] = (0.0025, 0.52), (-0.03, 0.49)
    depth = 0.001
    got = _passage(n, p0, p1, starts, ends, *moved, normals, depth)
    best, best_at, crossed, cross_at = _passage_by_definition(n, p0, p1, starts, *moved,
                                                              normals, depth)
    assert got[0] == best and (got[1], got[2]) == best_at
    assert got[3] == crossed > 0.0 and (got[4], got[5]) == cross_at


def test_scan_matches_its_definition():
    rng = np.random.default_rng(4)
    n = 500
    pos = rng.uniform(0, 1, size=(n, 2))
    vel = rng.normal(0, 1, size=(n, 2))
    rho = rng.normal(1000.0, 30.0, n)
    speed = np.sqrt(vel[:, 0] ** 2 + vel[:, 1] ** 2)
    dev = np.abs(rho / 1000.0 - 1.0)
    code, i, value, worst_dev, worst_speed = kernels.scan_fluid(n, pos, vel, rho, 1000.0,
                                                                10.0, 100.0)
    assert code == kernels.OK and worst_speed == speed.max() and worst_dev == dev.max()
    code, i, value, *_ = kernels.scan_fluid(n, pos, vel, rho, 1000.0, 10.0, 1.0)
    assert (code, i, value) == (kernels.TOO_FAST, int(np.argmax(speed)), speed.max())
    code, i, value, *_ = kernels.scan_fluid(n, pos, vel, rho, 1000.0, 0.01, 100.0)
    assert (code, i, value) == (kernels.DENSITY, int(np.argmax(dev)), dev.max())
    vel[[77, 300], 1] = math.nan
    assert kernels.scan_fluid(n, pos, vel, rho, 1000.0, 10.0, 100.0)[:2] == (
        kernels.NOT_FINITE, 77)


def test_stable_step_names_the_particle_that_sets_it():
    rng = np.random.default_rng(1)
    n = 50
    acc = rng.normal(size=(n, 2)) * 50
    state = np.zeros((n, 8))
    state[:, 7] = 20 + rng.random(n)
    mu = rng.random(n)
    dt, i = stepping.stable_dt(n, 0.01, acc, state, mu, 0.25, 0.25)
    per_particle = np.minimum(0.25 * 0.01 / (state[:, 7] + mu),
                              0.25 * np.sqrt(0.01 / np.hypot(acc[:, 0], acc[:, 1])))
    assert i == int(np.argmin(per_particle))
    assert dt == pytest.approx(per_particle.min(), rel=1e-15)


# ------------------------------------------------------------------ runs

DAM = CASES / "dam_break.yaml"
QUICK = ("particles.dx=0.02", "time.end=0.3", "output.interval=0.02")


def run_guarded(tmp_path, *overrides, faults=None):
    out = tmp_path / "run.h5"
    args = [DAM, "--output", out, "--overwrite"]
    for o in QUICK + overrides:
        args += ["--set", o]
    return run_cli(*args, faults=faults), out


def assert_stopped(r, out, *phrases):
    """Exit 3, one message with step, time, particle id and the phrases, the
    last snapshot marked last_good at the time the message names."""
    assert r.returncode == 3, r.stdout + r.stderr
    lines = [ln for ln in r.stderr.splitlines() if "stopped by the guard" in ln]
    assert len(lines) == 1, r.stderr
    msg = lines[0]
    assert "Traceback" not in r.stderr
    m = re.search(r"step (\d+) from t = (\S+) s", msg)
    assert m, msg
    for phrase in phrases:
        assert phrase in msg, msg
    last = read_snapshot(out, -1)
    assert last["last_good"] == 1 and last["guard_message"] in msg
    good = re.search(r"last good state \(t = (\S+) s, step (\d+)\)", msg)
    assert float(good.group(1)) == pytest.approx(last["time"], rel=1e-5, abs=1e-12)
    assert int(good.group(2)) == last["step"] == int(m.group(1)) - 1
    for key in ("position", "velocity", "density", "pressure"):
        assert np.isfinite(last[key]).all()
    summary = read_attrs(out, "summary")
    assert summary["stopped_by_guard"] and summary["guard_message"] in msg
    # only the last snapshot is marked
    with h5py.File(out, "r") as f:
        marked = [n for n in f["snapshots"] if "last_good" in f["snapshots"][n].attrs]
    assert marked == [snapshot_names(out)[-1]]
    return msg, last


def test_density_band(tmp_path):
    r, out = run_guarded(tmp_path, "guard.density_band=0.02")
    msg, last = assert_stopped(r, out, "density", "guard.density_band = 0.02", "fluid particle ")
    value = float(re.search(r"\|rho/rho0 - 1\| = (\S+)", msg).group(1))
    assert value > 0.02
    # the last good state is within the band
    fluid = last["kind"] == 0
    assert np.abs(last["density"][fluid] / 1000.0 - 1.0).max() <= 0.02


def test_speed_limit(tmp_path):
    r, out = run_guarded(tmp_path, "guard.max_speed=1.0")
    msg, last = assert_stopped(r, out, "speed", "guard.max_speed = 1 m/s")
    fluid = last["kind"] == 0
    assert np.linalg.norm(last["velocity"][fluid], axis=1).max() <= 1.0


def test_speed_limit_by_default_is_c0(tmp_path):
    # guard.max_speed: auto is c0; with a sound-speed factor of 1.5 (c0 = 1.5
    # sqrt(2 g 0.3) = 3.639 m/s) the dam-break front outruns it (the density band
    # widened so that it does not stop the run first)
    r, out = run_guarded(tmp_path, "physics.sound_speed_factor=1.5",
                         "guard.density_band=0.9", "time.end=0.6")
    msg, last = assert_stopped(r, out, "speed", "guard.max_speed = 3.639 m/s = c0")
    fluid = last["kind"] == 0
    assert np.linalg.norm(last["velocity"][fluid], axis=1).max() <= 3.639


def test_wall_crossing(tmp_path):
    # a Lennard-Jones wall a thousand times too weak lets water through the floor
    r, out = run_guarded(tmp_path, "boundary.strength=0.005")
    msg, last = assert_stopped(r, out, "went through wall '", "guard.wall_crossing")
    assert "through wall 'floor'" in msg or "through wall 'left wall'" in msg
    fluid = last["position"][last["kind"] == 0]
    assert fluid[:, 1].min() >= 0.0 and fluid[:, 0].min() >= 0.0


WEIR = """
name: weir
time: {end: 0.8, dt: auto}
particles: {dx: 0.01}
walls:
  - {name: floor, start: [0.0, 0.0], end: [1.5, 0.0]}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.5]}
  - {name: weir, start: [0.7, 0.0], end: [0.7, 0.06]}
fluid:
  - {name: column, x: [0.0, 0.3], y: [0.0, 0.3]}
domain: {x: [-0.05, 1.5], y: [-0.05, .inf]}
output: {interval: 0.05}
"""


def test_water_over_a_weir_is_not_a_wall_crossing(tmp_case, tmp_path):
    # the surge goes over a 6 cm weir and runs on along the floor behind it,
    # behind the weir's line and within its height: it went round the weir's
    # end, not through it (the guard once stopped this run at t = 0.54 s)
    out = tmp_path / "weir.h5"
    r = run_cli(tmp_case(WEIR), "--output", out)
    assert r.returncode == 0, r.stderr
    names = snapshot_names(out)
    def beyond(snap):
        return int((snap["position"][snap["kind"] == 0, 0] > 0.72).sum())
    beyond = [beyond(read_snapshot(out, n)) for n in names]
    assert beyond[0] == 0
    assert max(beyond) > 20
    last = read_snapshot(out, -1)
    fluid = last["kind"] == 0
    assert (last["position"][fluid, 1] >= 0.0).all()    # none through the floor
    assert last["removed_mass"] + last["mass"][fluid].sum() == pytest.approx(
        read_snapshot(out, 0)["mass"][read_snapshot(out, 0)["kind"] == 0].sum(), rel=1e-12)


def test_outflow_burst(tmp_path):
    r, out = run_guarded(tmp_path, "domain.x=[-0.05,0.6]", "guard.outflow_per_step=0.001")
    assert_stopped(r, out, "left the domain in one step", "guard.outflow_per_step = 0.001",
                   "the fastest, particle ")


def test_dt_floor(tmp_path):
    r, out = run_guarded(tmp_path, "guard.dt_floor=0.00025")
    msg, last = assert_stopped(r, out, "the time step fell to", "guard.dt_floor = 0.00025 s",
                               "set by fluid particle ")


def test_dt_floor_by_default(tmp_path):
    # guard.dt_floor: auto is 1/100 of the starting step (2.64e-4 s here); a
    # Lennard-Jones wall 10^5 times too stiff throws the first layer of water back
    # so hard that the force limit takes the step below it (the density band and
    # the speed limit widened so that they do not stop the run first)
    r, out = run_guarded(tmp_path, "boundary.strength=1e6", "guard.density_band=0.99",
                         "guard.max_speed=1e9")
    msg, last = assert_stopped(r, out, "the time step fell to",
                               "guard.dt_floor = 2.64e-06 s = 1/100 of the starting step")
    fell_to = float(re.search(r"fell to (\S+) s", msg).group(1))
    assert fell_to < 2.64e-6


def test_non_finite_value_stops_the_run(tmp_path):
    # a velocity that turns NaN in step 10 (planted, as no stable setting of the
    # model produces one before the density band trips)
    r, out = run_guarded(tmp_path, faults=["velocity:10:30:nan"])
    msg, last = assert_stopped(r, out, "step 10 from t = ", "fluid particle 30 at",
                               "has a non-finite value: velocity (nan, nan)")
    assert last["step"] == 9 and 30 in last["id"]


def test_guard_off_removes_a_blown_up_particle(tmp_path):
    # without the guard a non-finite particle leaves the run as outflow, counted,
    # before it can spread NaN through its neighbours' sums
    r, out = run_guarded(tmp_path, "guard.enabled=false",
                         faults=["velocity:10:30:nan", "density:20:31:inf"])
    assert r.returncode == 0, r.stderr
    first, last = read_snapshot(out, 0), read_snapshot(out, -1)
    assert last["time"] == pytest.approx(0.3)
    assert last["removed_count"] == 2
    assert 30 not in last["id"] and 31 not in last["id"]
    for key in ("position", "velocity", "density"):
        assert np.isfinite(last[key]).all(), key
    fluid = first["kind"] == 0
    lost = first["mass"][np.isin(first["id"], [30, 31])].sum()
    kept = last["mass"][last["kind"] == 0].sum()
    assert kept + lost == pytest.approx(first["mass"][fluid].sum(), rel=1e-12)
    assert last["removed_mass"] == pytest.approx(lost, rel=1e-12)


def test_guard_off_runs_to_the_end(tmp_path):
    r, out = run_guarded(tmp_path, "guard.enabled=false", "guard.density_band=0.001")
    assert r.returncode == 0, r.stderr
    assert read_snapshot(out, -1)["time"] == pytest.approx(0.3)


def test_clean_run_reports_its_extremes(tmp_path):
    r, out = run_guarded(tmp_path)
    assert r.returncode == 0, r.stderr
    s = read_attrs(out, "summary")
    assert not s["stopped_by_guard"]
    assert 0.0 < s["largest_density_deviation"] < 0.1
    # the fluid starts dx/2 = 0.01 m from the walls and comes no closer than r0 / 2
    assert 0.0025 < s["closest_wall_approach"] <= 0.01
    assert 1.0 < s["largest_speed"] < 5.0
    assert "closest approach of the fluid to a wall line" in r.stdout


def test_fixed_step_reports_how_close_the_flow_took_it_to_the_limit(tmp_path):
    # 0.95 of the initial limit is accepted, but as the water speeds up the
    # viscous and force limits shrink below it
    r, out = run_guarded(tmp_path, "time.dt=0.00025")
    assert r.returncode == 0, r.stderr
    ratio = read_attrs(out, "summary")["fixed_dt_ratio"]
    # the README's figure: the flow takes the ratio to 1.33 (1.3288 measured; the
    # bound at step 1 would be 0.947): a window of +-2% around it
    assert 1.30 < ratio < 1.36
    assert "the fixed time step reached" in r.stdout
    r, out = run_guarded(tmp_path)
    assert math.isnan(read_attrs(out, "summary")["fixed_dt_ratio"])


def _guard_for(boundary):
    from parsph.config import load_case
    from parsph.guard import Guard
    from parsph.scene import build_scene
    case = load_case(DAM, ["particles.dx=0.02", f"boundary.method={boundary}"])
    scene = build_scene(case)
    par = scene.par
    return Guard(case.guard, par, 1e-4, scene.lines, scene.method.crossing_depth(par),
                 scene.method.crossing_text(par)), par


@pytest.mark.parametrize("boundary,depth,crossed", [
    ("lennard_jones", 0.001, True), ("lennard_jones", -0.001, False),
    ("dummy", 0.004, False), ("dummy", 0.011, False), ("dummy", 0.016, True),
    ("dynamic", 0.004, False), ("dynamic", 0.011, False), ("dynamic", 0.016, True)])
def test_wall_crossing_depth(boundary, depth, crossed):
    # Lennard-Jones particles sit on the wall line; the first layer of dummy or
    # dynamic walls sits half a spacing (0.01 m here) behind it, and fluid may
    # touch the line, or sit in the first layer, between two of its particles;
    # a quarter spacing beyond the layer (0.015 m) it is through
    from parsph.particles import ParticleSet
    guard, par = _guard_for(boundary)
    pos = np.array([[0.5, 0.1], [0.8, -depth]])
    start = np.array([[0.5, 0.1], [0.8, 0.002]])     # particle 8 came from the water side
    fluid = ParticleSet(pos, np.zeros_like(pos), np.full(2, 1000.0), np.ones(2),
                        np.array([7, 8]), np.zeros(2, dtype=np.int8))
    found = guard.inspect(fluid, 0.0, start, 0.0)
    assert (found is not None) == crossed
    if crossed:
        assert "fluid particle 8" in found.text and "through wall 'floor'" in found.text
    assert guard.closest_approach == pytest.approx(-depth)


def test_dummy_walls_hold_the_dam_break_front(tmp_path):
    # with negative wall pressures clipped the thin front is not pulled into the
    # floor (unclipped, this run was stopped at t = 0.39 s, a particle 1 cm deep)
    # with the guard's wall check off, count from every snapshot the fluid
    # beyond the first layer of wall particles (the guard's own check would make
    # this follow from exit 0)
    r, out = run_guarded(tmp_path, "boundary.method=dummy", "time.end=0.6",
                         "guard.wall_crossing=false")
    assert r.returncode == 0, r.stderr
    assert_no_fluid_beyond_the_first_layer(out)
    s = read_attrs(out, "summary")
    assert s["largest_density_deviation"] < 0.1   # 0.08 measured at this coarse dx


@pytest.mark.slow
def test_dummy_walls_hold_the_column_corner_at_5mm(tmp_path):
    # the column's top corner slides down the left wall; at the free surface the
    # second and third wall layers saw no water as high as themselves and were
    # dry, and a corner particle that reached the first layer (between two of its
    # particles) went on through: the guard stopped this run at t = 0.138 s
    # (particle 2760, 2.5 mm behind the line). Wetness carried along the normal
    # from the first layer holds it, and so does a wet tolerance of 3/4 spacing
    # (was 1/2): with both the deepest approach is 0.45 mm behind the line
    # (0.09 dx), bounded here at 0.3 dx, well before the first layer
    dx = 0.005
    out = tmp_path / "run.h5"
    r = run_cli(DAM, "--output", out, "--set", "boundary.method=dummy",
                "--set", "time.end=0.3", "--set", "output.interval=0.05")
    assert r.returncode == 0, r.stderr
    assert len(snapshot_names(out)) == 7           # t = 0, 0.05, ..., 0.3
    s = read_attrs(out, "summary")
    assert -0.3 * dx < s["closest_wall_approach"] < 0.5 * dx


def test_dummy_walls_hold_a_moving_plate(tmp_path):
    # the jet an impulsive plate throws up its face is below zero pressure: with
    # no tension across the wall it is not drawn into the plate
    out = tmp_path / "wm.h5"
    r = run_cli(CASES / "wave_maker.yaml", "--output", out, "--set", "particles.dx=0.01",
                "--set", "time.end=0.32", "--set", "boundary.method=dummy",
                "--set", "guard.wall_crossing=false")
    assert r.returncode == 0, r.stderr
    assert_no_fluid_beyond_the_first_layer(out)   # the plate where its motion has it


@pytest.mark.slow
def test_dummy_walls_wave_maker_at_5mm(tmp_path):
    # wall particles count as wet with water less than a wet tolerance below
    # them; with a whole spacing the plate was wet above the water and a particle
    # of the jet up its face fell to 0.69 rho0 at t = 0.05 s (guard stop); with
    # 3/4 of a spacing the largest deviation over the run is 0.20
    out = tmp_path / "wm.h5"
    r = run_cli(CASES / "wave_maker.yaml", "--output", out, "--set", "particles.dx=0.005",
                "--set", "boundary.method=dummy")
    assert r.returncode == 0, r.stderr
    assert read_attrs(out, "summary")["largest_density_deviation"] < 0.25


def assert_no_fluid_beyond_the_first_layer(out):
    from parsph.analysis import penetrations
    depth = read_attrs(out, "walls")["crossing_depth"]
    assert depth > 0
    names = snapshot_names(out)
    assert len(names) > 10
    assert [penetrations(out, n, depth) for n in names] == [0] * len(names)

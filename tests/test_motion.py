"""Wall motions: the position is the exact integral of the velocity."""

import numpy as np
import pytest

from parsph.motion import ConstantMotion, SineMotion


@pytest.mark.parametrize("motion", [
    ConstantMotion([0.8, 0.0], start=0.05, duration=0.3),
    ConstantMotion([0.8, 0.0], start=0.05, duration=0.3, ramp=0.1),
    SineMotion([1.0, 0.0], frequency=2.0, ramp=0.0),
    SineMotion([0.5, 0.2], frequency=1.3, ramp=0.4),
], ids=["constant", "constant-ramp", "sine", "sine-ramp"])
def test_displacement_integrates_velocity(motion):
    t = np.linspace(0.0, 1.5, 30001)
    v = np.array([motion.velocity(s) for s in t])
    # trapezoidal integral of the velocity against the closed form
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:, 0] + v[:-1, 0]) * np.diff(t))])
    exact = np.array([motion.displacement(s)[0] for s in t])
    np.testing.assert_allclose(exact, integral, atol=2e-5)
    assert np.all(motion.displacement(0.0) == 0.0)


def test_sine_acceleration_and_values():
    m = SineMotion([1.0, 0.0], frequency=2.0, ramp=0.0)
    w = 4 * np.pi
    assert m.velocity(0.125)[0] == pytest.approx(1.0)             # sin(pi / 2)
    assert m.displacement(0.25)[0] == pytest.approx(2.0 / w)      # (1 - cos(pi)) / w
    eps = 1e-6
    for t in (0.1, 0.33, 0.9):
        fd = (m.velocity(t + eps)[0] - m.velocity(t - eps)[0]) / (2 * eps)
        assert m.acceleration(t)[0] == pytest.approx(fd, rel=1e-6)
    ramped = SineMotion([1.0, 0.0], frequency=2.0, ramp=0.5)
    assert ramped.velocity(0.125)[0] == pytest.approx(0.25)       # a quarter of the way up


def test_constant_motion_stops():
    m = ConstantMotion([0.8, 0.0], start=0.0, duration=0.3)
    assert m.velocity(0.2)[0] == 0.8 and m.velocity(0.31)[0] == 0.0
    assert m.displacement(1.0)[0] == pytest.approx(0.24)


def test_constant_ramp():
    m = ConstantMotion([2.5, 0.0], start=0.0, duration=0.3, ramp=0.1)
    assert m.velocity(0.05)[0] == pytest.approx(1.25) and m.velocity(0.2)[0] == 2.5
    assert m.acceleration(0.05)[0] == pytest.approx(25.0) and m.acceleration(0.2)[0] == 0.0
    # the ramp costs half of its length in distance: 2.5 (0.3 - 0.05)
    assert m.displacement(1.0)[0] == pytest.approx(0.625)
    eps = 1e-7
    for t in (0.03, 0.15):
        fd = (m.displacement(t + eps)[0] - m.displacement(t - eps)[0]) / (2 * eps)
        assert m.velocity(t)[0] == pytest.approx(fd, rel=1e-6)


@pytest.mark.parametrize("motion", [
    ConstantMotion([0.3, 0.4], start=0.05, duration=0.3, ramp=0.1),
    SineMotion([0.5, 0.2], frequency=1.3, ramp=0.4),
    SineMotion([0.0, 0.3, 0.4], frequency=2.0, ramp=0.0),
], ids=["constant", "sine", "sine-3d"])
def test_top_speed_is_the_largest_speed_reached(motion):
    t = np.linspace(0.0, 3.0, 60001)
    reached = max(np.linalg.norm(motion.velocity(s)) for s in t)
    assert reached <= motion.top_speed * (1 + 1e-12)
    assert reached == pytest.approx(motion.top_speed, rel=1e-6)


def test_sound_speed_from_the_depth_or_the_fastest_wall():
    """c0 = factor max(sqrt(2 g depth), U): the wave maker's 0.8 m/s plate is
    slower than sqrt(2 g 0.05 m) = 0.99 m/s (c0 as the seed paper's), a 2.5 m/s
    plate sets c0 = 25 m/s."""
    from conftest import ROOT
    from parsph.config import load_case
    from parsph.scene import resolve_parameters, sound_speed
    case = ROOT / "cases" / "wave_maker.yaml"
    paper = resolve_parameters(load_case(case))
    assert paper.c0 == pytest.approx(10 * np.sqrt(2 * 9.81 * 0.05))
    fast = load_case(case, ["motions.plate.velocity=[2.5, 0]"])
    assert resolve_parameters(fast).c0 == pytest.approx(25.0)
    assert sound_speed(fast)[2] == "the fastest wall's speed"
    tank = load_case(ROOT / "cases" / "sloshing.yaml", ["motions.tank.amplitude=[4.0, 0]"])
    assert resolve_parameters(tank).c0 == pytest.approx(tank.physics.sound_speed_factor * 4.0)

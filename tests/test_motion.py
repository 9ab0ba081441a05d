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

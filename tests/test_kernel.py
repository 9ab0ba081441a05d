"""The cubic spline: normalisation, gradient, and the moments SPH relies on."""

import math

import numpy as np
import pytest

from parsph.kernels.smoothing import (SUPPORT, gradient_factor, kernel_derivative, kernel_value,
                                      normalisation_2d)


@pytest.mark.parametrize("h", [0.0065, 1.0, 3.7])
def test_integrates_to_one(h):
    # radial quadrature: int W dA = 2 pi int_0^2h W(r) r dr (midpoint rule, 20000 panels)
    r = (np.arange(20000) + 0.5) * SUPPORT * h / 20000
    w = np.array([kernel_value(x, h) for x in r])
    total = 2 * math.pi * np.sum(w * r) * (SUPPORT * h / 20000)
    assert total == pytest.approx(1.0, abs=1e-7)


def test_lattice_sum_is_one():
    # the discrete sum over a square lattice, dx = h / 1.3, as the solver sees it
    h, dx = 1.3, 1.0
    k = np.arange(-4, 5)
    xs, ys = np.meshgrid(k * dx, k * dx)
    total = sum(kernel_value(math.hypot(x, y), h) for x, y in zip(xs.ravel(), ys.ravel()))
    assert total * dx * dx == pytest.approx(1.0, abs=5e-3)


def test_derivative_matches_finite_difference():
    h = 0.01
    for r in np.linspace(0.01 * h, 1.99 * h, 97):
        eps = 1e-7 * h
        fd = (kernel_value(r + eps, h) - kernel_value(r - eps, h)) / (2 * eps)
        assert kernel_derivative(r, h) == pytest.approx(fd, rel=1e-5, abs=1e-6 * abs(fd) + 1e-3)
    # continuity of W and dW/dr at q = 1, vanishing at q = 2
    assert kernel_value(h * (1 - 1e-12), h) == pytest.approx(kernel_value(h * (1 + 1e-12), h))
    assert kernel_derivative(h * (1 - 1e-12), h) == pytest.approx(
        kernel_derivative(h * (1 + 1e-12), h), rel=1e-9)
    assert kernel_value(2 * h, h) == 0.0 and kernel_derivative(2 * h, h) == 0.0


def test_gradient_factor_is_derivative_over_r():
    h = 0.02
    inv_h, norm = 1 / h, normalisation_2d(h) / h ** 2
    for r in np.linspace(0.05 * h, 1.95 * h, 40):
        assert gradient_factor(r, inv_h, norm) * r == pytest.approx(kernel_derivative(r, h),
                                                                    rel=1e-12)


def test_gradient_moments():
    # sum_j V_j grad_i W_ij = 0, and the linear consistency of the gradient
    # sum_j V_j (r_j - r_i) (x) grad_i W_ij = I (integration by parts of int x (x) grad W)
    h, dx = 1.3, 0.05
    k = np.arange(-60, 61)
    xs, ys = np.meshgrid(k * dx, k * dx)
    rx, ry = -xs.ravel(), -ys.ravel()       # r_i - r_j with r_i at the origin
    r = np.hypot(rx, ry)
    ok = (r > 0) & (r < SUPPORT * h)
    f = np.array([kernel_derivative(x, h) / x for x in r[ok]])
    gx, gy = f * rx[ok], f * ry[ok]
    v = dx * dx
    assert abs(np.sum(gx) * v) < 1e-10 and abs(np.sum(gy) * v) < 1e-10
    m = np.array([[np.sum(-rx[ok] * gx), np.sum(-rx[ok] * gy)],
                  [np.sum(-ry[ok] * gx), np.sum(-ry[ok] * gy)]]) * v
    np.testing.assert_allclose(m, np.eye(2), atol=2e-3)

"""The cubic spline: normalisation, gradient, and the moments SPH relies on."""

import math

import numpy as np
import pytest

from parsph.kernels.smoothing import (CUBIC_SPLINE, SUPPORT, WENDLAND_C2, gradient_factor,
                                      kernel_derivative, kernel_value, normalisation)

KERNELS = pytest.mark.parametrize("kernel", [CUBIC_SPLINE, WENDLAND_C2],
                                  ids=["cubic_spline", "wendland_c2"])


@KERNELS
@pytest.mark.parametrize("h", [0.0065, 1.0, 3.7])
def test_integrates_to_one(h, kernel):
    # radial quadrature: int W dA = 2 pi int_0^2h W(r) r dr (midpoint rule, 20000 panels)
    r = (np.arange(20000) + 0.5) * SUPPORT * h / 20000
    w = np.array([kernel_value(x, h, kernel) for x in r])
    total = 2 * math.pi * np.sum(w * r) * (SUPPORT * h / 20000)
    assert total == pytest.approx(1.0, abs=1e-7)


@KERNELS
@pytest.mark.parametrize("h", [0.0065, 1.0])
def test_integrates_to_one_in_3d(h, kernel):
    # int W dV = 4 pi int_0^2h W(r) r^2 dr (midpoint rule, 20000 panels)
    r = (np.arange(20000) + 0.5) * SUPPORT * h / 20000
    w = np.array([kernel_value(x, h, kernel, 3) for x in r])
    total = 4 * math.pi * np.sum(w * r * r) * (SUPPORT * h / 20000)
    assert total == pytest.approx(1.0, abs=1e-7)


def test_cubic_spline_integrates_to_one_in_1d():
    h = 0.3
    x = (np.arange(20000) + 0.5) * SUPPORT * h / 20000
    w = np.array([kernel_value(v, h, CUBIC_SPLINE, 1) for v in x])
    assert 2 * np.sum(w) * (SUPPORT * h / 20000) == pytest.approx(1.0, abs=1e-7)


@KERNELS
def test_lattice_sum_is_one(kernel):
    # the discrete sum over a square lattice at each kernel's usual h / dx
    # (Wendland C2 wants a wider stencil: at h = 1.3 dx its sum is 1.0105)
    h, dx = (1.3 if kernel == CUBIC_SPLINE else 2.0), 1.0
    k = np.arange(-4, 5)
    xs, ys = np.meshgrid(k * dx, k * dx)
    total = sum(kernel_value(math.hypot(x, y), h, kernel) for x, y in zip(xs.ravel(), ys.ravel()))
    assert total * dx * dx == pytest.approx(1.0, abs=5e-3)


@KERNELS
def test_derivative_matches_finite_difference(kernel):
    h = 0.01
    for r in np.linspace(0.01 * h, 1.99 * h, 97):
        eps = 1e-7 * h
        fd = (kernel_value(r + eps, h, kernel) - kernel_value(r - eps, h, kernel)) / (2 * eps)
        assert kernel_derivative(r, h, kernel) == pytest.approx(fd, rel=1e-5, abs=1e-3)
    # continuity of W and dW/dr at q = 1, vanishing at q = 2
    below, above = h * (1 - 1e-12), h * (1 + 1e-12)
    assert kernel_value(below, h, kernel) == pytest.approx(kernel_value(above, h, kernel))
    assert kernel_derivative(below, h, kernel) == pytest.approx(
        kernel_derivative(above, h, kernel), rel=1e-9)
    assert kernel_value(2 * h, h, kernel) == 0.0 and kernel_derivative(2 * h, h, kernel) == 0.0


@KERNELS
def test_gradient_factor_is_derivative_over_r(kernel):
    h = 0.02
    inv_h, norm = 1 / h, normalisation(h, kernel, 2) / h ** 2
    for r in np.linspace(0.05 * h, 1.95 * h, 40):
        assert gradient_factor(r, inv_h, norm, kernel) * r == pytest.approx(
            kernel_derivative(r, h, kernel), rel=1e-12)


@KERNELS
def test_gradient_moments(kernel):
    # sum_j V_j grad_i W_ij = 0, and the linear consistency of the gradient
    # sum_j V_j (r_j - r_i) (x) grad_i W_ij = I (integration by parts of int x (x) grad W)
    h, dx = 1.3, 0.05
    k = np.arange(-60, 61)
    xs, ys = np.meshgrid(k * dx, k * dx)
    rx, ry = -xs.ravel(), -ys.ravel()       # r_i - r_j with r_i at the origin
    r = np.hypot(rx, ry)
    ok = (r > 0) & (r < SUPPORT * h)
    f = np.array([kernel_derivative(x, h, kernel) / x for x in r[ok]])
    gx, gy = f * rx[ok], f * ry[ok]
    v = dx * dx
    assert abs(np.sum(gx) * v) < 1e-10 and abs(np.sum(gy) * v) < 1e-10
    m = np.array([[np.sum(-rx[ok] * gx), np.sum(-rx[ok] * gy)],
                  [np.sum(-ry[ok] * gx), np.sum(-ry[ok] * gy)]]) * v
    np.testing.assert_allclose(m, np.eye(2), atol=2e-3)

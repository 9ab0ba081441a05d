"""Cubic-spline smoothing kernel (Monaghan & Lattanzio 1985).

With ``q = r / h`` and support ``2h``:

    W(q) = alpha_d * { 2/3 - q^2 + q^3/2        0 <= q < 1
                       (2 - q)^3 / 6            1 <= q < 2
                       0                        q >= 2 }

alpha_d = 1/h, 15/(7 pi h^2), 3/(2 pi h^3) in 1, 2, 3 dimensions, as in the
seed paper (Liu & Liu's form of the kernel). parsph is two-dimensional.
"""

import math

from . import jit

SUPPORT = 2.0  # kernel radius in units of h


@jit
def normalisation_2d(h):
    """alpha_d for the 2D cubic spline: 15 / (7 pi h^2)."""
    return 15.0 / (7.0 * math.pi * h * h)


@jit
def kernel_value(r, h):
    """W(r, h) of the 2D cubic spline."""
    q = r / h
    a = normalisation_2d(h)
    if q < 1.0:
        return a * (2.0 / 3.0 - q * q + 0.5 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return a * t * t * t / 6.0
    return 0.0


@jit
def kernel_derivative(r, h):
    """dW/dr of the 2D cubic spline (negative inside the support)."""
    return r * gradient_factor(r, 1.0 / h, normalisation_2d(h) / (h * h))


@jit
def gradient_factor(r, inv_h, grad_norm):
    """(dW/dr) / r, so that grad_i W_ij = gradient_factor * (r_i - r_j).

    ``inv_h = 1/h`` and ``grad_norm = alpha_d / h^2`` are passed in precomputed:
    this is the innermost function of every pair loop, and it then needs no
    division inside the core (q < 1) and one outside it.
    """
    q = r * inv_h
    if q < 1.0:
        return grad_norm * (-2.0 + 1.5 * q)
    if q < 2.0:
        t = 2.0 - q
        return -0.5 * grad_norm * t * t / q
    return 0.0

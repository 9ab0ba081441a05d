"""Smoothing kernels, both with support 2h, selected by an integer id.

Cubic spline (Monaghan & Lattanzio 1985; the seed paper's kernel), q = r / h:

    W(q) = alpha_d * { 2/3 - q^2 + q^3/2        0 <= q < 1
                       (2 - q)^3 / 6            1 <= q < 2 }

alpha_d = 1/h, 15/(7 pi h^2), 3/(2 pi h^3) in 1, 2, 3 dimensions, as in the
seed paper (Liu & Liu's form of the kernel).

Wendland C2 (Wendland 1995; in 2D as in Dehnen & Aly 2012), an option:

    W(q) = 7 / (4 pi h^2) (1 - q/2)^4 (1 + 2q),   0 <= q < 2

whose gradient factor (dW/dr)/r = -35 / (4 pi h^4) (1 - q/2)^3 needs no
division. parsph is two-dimensional.
"""

import math

from . import jit

SUPPORT = 2.0  # kernel radius in units of h
CUBIC_SPLINE = 0
WENDLAND_C2 = 1
KERNELS = {"cubic_spline": CUBIC_SPLINE, "wendland_c2": WENDLAND_C2}


@jit
def normalisation_2d(h, kernel=CUBIC_SPLINE):
    """alpha_d in 2D: 15 / (7 pi h^2) (cubic spline), 7 / (4 pi h^2) (Wendland C2)."""
    if kernel == WENDLAND_C2:
        return 7.0 / (4.0 * math.pi * h * h)
    return 15.0 / (7.0 * math.pi * h * h)


@jit
def kernel_value(r, h, kernel=CUBIC_SPLINE):
    """W(r, h) in 2D."""
    q = r / h
    a = normalisation_2d(h, kernel)
    if q >= 2.0:
        return 0.0
    if kernel == WENDLAND_C2:
        t = 1.0 - 0.5 * q
        return a * t * t * t * t * (1.0 + 2.0 * q)
    if q < 1.0:
        return a * (2.0 / 3.0 - q * q + 0.5 * q * q * q)
    t = 2.0 - q
    return a * t * t * t / 6.0


@jit
def kernel_derivative(r, h, kernel=CUBIC_SPLINE):
    """dW/dr in 2D (negative inside the support)."""
    return r * gradient_factor(r, 1.0 / h, normalisation_2d(h, kernel) / (h * h), kernel)


@jit
def gradient_factor(r, inv_h, grad_norm, kernel=CUBIC_SPLINE):
    """(dW/dr) / r, so that grad_i W_ij = gradient_factor * (r_i - r_j).

    ``inv_h = 1/h`` and ``grad_norm = alpha_d / h^2`` are passed in precomputed:
    this is the innermost function of every pair loop.
    """
    q = r * inv_h
    if q >= 2.0:
        return 0.0
    if kernel == WENDLAND_C2:
        t = 1.0 - 0.5 * q
        return -5.0 * grad_norm * t * t * t
    if q < 1.0:
        return grad_norm * (-2.0 + 1.5 * q)
    t = 2.0 - q
    return -0.5 * grad_norm * t * t / q


@jit
def kernel_values(r, h, kernel, out):
    """W(r_k, h) for every distance of ``r`` into ``out`` (2D)."""
    for k in range(r.shape[0]):
        out[k] = kernel_value(r[k], h, kernel)

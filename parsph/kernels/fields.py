"""Kernel averages of a field over neighbours, for measurements on snapshots."""

import math

from . import jit_parallel, prange
from .smoothing import kernel_value


@jit_parallel
def shepard_average(n, pos, values, volume, count, table, h, kernel, out):
    """Shepard-normalised kernel average of ``values`` around each of the first
    ``n`` points, the point itself included:

        <f>_i = sum_j V_j W_ij f_j / sum_j V_j W_ij    (j = i and its listed neighbours)

    ``volume`` = m / rho; ``table[i, :count[i]]`` lists the neighbours."""
    dim = pos.shape[1]
    w_self = kernel_value(0.0, h, kernel, dim)
    for i in prange(n):
        num = volume[i] * w_self * values[i]
        den = volume[i] * w_self
        for k in range(count[i]):
            j = table[i, k]
            r2 = 0.0
            for d in range(dim):
                r2 += (pos[i, d] - pos[j, d]) ** 2
            w = volume[j] * kernel_value(math.sqrt(r2), h, kernel, dim)
            num += w * values[j]
            den += w
        out[i] = num / den

"""Numba kernels: plain functions on arrays and scalars.

Nothing in this package knows about configuration, MPI or HDF5. numba is
imported here and only here (through :data:`jit`), so compile options live in
one place.
"""

import numba

#: The one decorator every kernel uses. ``cache=True`` keeps compiled code in
#: ``__pycache__`` between runs; ``error_model="numpy"`` lets divisions skip
#: the Python zero-division check in hot loops.
jit = numba.njit(cache=True, error_model="numpy", fastmath=False)

#: The same for the per-particle loops, which are parallel over owned
#: particles (each iteration writes only its own particle: gathers).
jit_parallel = numba.njit(cache=True, error_model="numpy", fastmath=False, parallel=True)

#: The pair loops: as ``jit_parallel``, and floating-point sums may be
#: reassociated (and products fused), which lets LLVM split a particle's sum
#: over its neighbours across SIMD lanes. The split depends only on the number
#: of terms and their order, both fixed by the neighbour list, so the result is
#: still a function of the particles' positions: serial = N ranks, bit for bit.
#: No other fast-math licence (NaN and infinity keep their meaning).
jit_simd = numba.njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"},
                      parallel=True)

#: Small formulas that pair loops call in their innermost loop: inlined by numba
#: itself (``inline="always"``, before compilation), so that the formula is
#: compiled as part of its caller, under the caller's floating-point licence.
#: A pair loop (``jit_simd``) then gives the bits it gave with the formula
#: written out in its body. A formula compiled apart (``jit``) keeps its strict
#: flags when LLVM inlines it later: the Wendland C2 gradient -5 grad_norm (t/2)^3,
#: which the loop's licence lets LLVM reassociate, then changed the rates' last
#: bits. Called from Python or from a strict kernel, such a function is strict.
jit_inline = numba.njit(cache=True, error_model="numpy", fastmath=False, inline="always")

prange = numba.prange


def by_dimension(factory, dim_of):
    """One kernel source, compiled for each D: ``factory(dim)`` returns the kernel
    for D = dim, in which numba takes ``dim`` (a closure variable) as a constant,
    so that loops over the components unroll and what is written for D = 3 only
    is not compiled into the 2D code. Returns a function that calls the kernel
    for ``dim_of(*args)`` (each D compiled, or loaded from the cache, at its
    first call); its docstring is the factory's."""
    compiled = {dim: factory(dim) for dim in (2, 3)}

    def call(*args):
        return compiled[dim_of(*args)](*args)

    call.__doc__ = factory.__doc__
    call.__name__ = factory.__name__
    return call

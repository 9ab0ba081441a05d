"""Lennard-Jones walls (the seed paper): ``info.py`` for the schema, ``method.py``
the method, ``kernels.py`` its numba kernels."""

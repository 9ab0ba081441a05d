"""Dummy-particle walls (Adami et al. 2012): ``info.py`` for the schema,
``method.py`` the method, ``kernels.py`` its numba kernels."""

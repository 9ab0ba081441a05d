"""Dynamic walls (Crespo et al. 2007): ``info.py`` for the schema, ``method.py``
the method (its kernels are the pair sums the fluid uses)."""

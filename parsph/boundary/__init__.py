"""Boundary methods: how walls act on the water.

Each method is one module with one class behind the same small interface
(:class:`parsph.boundary.base.BoundaryMethod`): which wall particles to build,
the halo reach it needs, the depth behind a wall line that counts as through
it, the rates it adds, its share of the energy and the fields it writes. The
rest of the code never names a method; the names and the case schema's
choices come from :mod:`parsph.boundary.catalogue`.
"""

from importlib import import_module

from .catalogue import DEFAULT, METHODS


def method_class(name: str):
    """The class of the boundary method ``name`` (a key of ``METHODS``)."""
    return import_module(f"{__name__}.{METHODS[name].module}").METHOD


__all__ = ["DEFAULT", "METHODS", "method_class"]

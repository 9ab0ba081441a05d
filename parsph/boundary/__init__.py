"""Boundary methods: how walls act on the water.

Each method is one folder, ``parsph/boundary/<name>/``:

- ``info.py``: its :class:`parsph.boundary.info.MethodInfo` (no numba): a line
  of description, the default wall spacing, its keys of the case's
  ``boundary`` section, how its parameters follow from them, and what values
  it refuses;
- ``method.py``: its class behind the small interface of
  :class:`parsph.boundary.base.BoundaryMethod` (which wall particles to build
  and the fields they carry, the halo reach it needs, the depth behind a wall
  line that counts as through it, the rates it adds, the scalars the time
  scheme advances for it, its share of the energy and the fields it writes),
  as ``METHOD``;
- ``kernels.py``: its numba kernels, if it has its own.

Methods are registered by name in :mod:`parsph.boundary.catalogue`. The rest
of the code never names a method; the case schema's choices and keys come
from the catalogue.
"""

from importlib import import_module

from .catalogue import DEFAULT, METHODS


def method_class(name: str):
    """The class of the boundary method ``name`` (a key of ``METHODS``)."""
    return import_module(f"{__name__}.{METHODS[name].name}.method").METHOD


__all__ = ["DEFAULT", "METHODS", "method_class"]

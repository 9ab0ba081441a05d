"""Particle arrays.

Every array of a :class:`ParticleSet` holds the particles this rank owns in
``[0, n_owned)`` and read-only halo copies of other ranks' particles after
them. Kernels write owned entries only; the one exception is the halo
refresh's copy into the halo slots (:mod:`parsph.kernels.copies`).
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from . import fields


class Kind(IntEnum):
    """Particle kinds, as stored in the output's ``kind`` dataset (int8)."""
    FLUID = 0
    FIXED_WALL = 1
    MOVING_WALL = 2


FLUID, FIXED_WALL, MOVING_WALL = Kind.FLUID, Kind.FIXED_WALL, Kind.MOVING_WALL


class ParticleSet:
    """The fields of :data:`parsph.fields.BASE`: positions (N, D), velocities
    (N, D), densities, masses, global ids and kinds, and any ``extra``
    per-particle arrays (walls carry their ``normal``), which travel with the
    particles through every selection and reordering. ``dim`` (D) is taken
    from the positions (2 for an empty flat array)."""

    BASE_FIELDS = tuple(f.name for f in fields.BASE)

    def __init__(self, pos, vel, rho, mass, ids, kind, n_owned=None, extra=None, dim=None):
        pos = np.asarray(pos)
        self.dim = int(dim if dim is not None else (pos.shape[1] if pos.ndim == 2 else 2))
        for field, values in zip(fields.BASE, (pos, vel, rho, mass, ids, kind)):
            values = np.ascontiguousarray(values, dtype=field.dtype)
            setattr(self, field.name, values.reshape((-1,) + field.shape(self.dim)))
        self.FIELDS = self.BASE_FIELDS + tuple(extra or ())
        for name, values in (extra or {}).items():
            field = fields.BY_NAME.get(name)   # a registered field takes its type and shape
            if field is None:
                setattr(self, name, np.ascontiguousarray(values))
            else:
                setattr(self, name, np.ascontiguousarray(values, dtype=field.dtype).reshape(
                    (-1,) + field.shape(self.dim)))
        self.n_owned = len(self.ids) if n_owned is None else int(n_owned)
        #: bumped whenever entries are added, removed or reordered, so that
        #: neighbour lists indexing these arrays know they are out of date
        self.layout = 0

    def add_field(self, name: str, values) -> None:
        """A further per-particle array (one row per entry, owned and halo), which
        travels with the particles from now on."""
        assert len(values) == len(self.ids) and name not in self.FIELDS
        self.FIELDS = self.FIELDS + (name,)
        setattr(self, name, np.ascontiguousarray(values))

    def __len__(self) -> int:
        return len(self.ids)

    @property
    def n_halo(self) -> int:
        return len(self.ids) - self.n_owned

    def select(self, index) -> "ParticleSet":
        """A new set of the given entries (all treated as owned)."""
        extra = {f: getattr(self, f)[index] for f in self.FIELDS[len(self.BASE_FIELDS):]}
        return ParticleSet(*(getattr(self, f)[index] for f in self.BASE_FIELDS), extra=extra,
                           dim=self.dim)

    def reorder_owned(self, order: np.ndarray) -> None:
        """Permute the owned particles into ``order`` (a permutation of
        ``range(n_owned)``); halo copies stay where they are."""
        n = self.n_owned
        for f in self.FIELDS:
            arr = getattr(self, f)
            # np.take, not arr[order]: ten times faster on rows of 2-D arrays
            arr[:n] = np.take(arr[:n], order, axis=0)
        self.layout += 1

    def drop_halo(self) -> None:
        """Drop the halo copies, keeping the owned particles as they are."""
        if len(self.ids) > self.n_owned:
            for f in self.FIELDS:
                setattr(self, f, getattr(self, f)[: self.n_owned])
            self.layout += 1

    def keep_owned(self, keep: np.ndarray) -> None:
        """Drop the owned particles where ``keep`` is False, and all halo copies."""
        for f in self.FIELDS:
            setattr(self, f, np.compress(keep, getattr(self, f)[: self.n_owned], axis=0))
        self.n_owned = len(self.ids)
        self.layout += 1

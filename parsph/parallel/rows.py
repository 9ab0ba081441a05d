"""Particles as rows of doubles: every field of a particle set in one message.

Migration and the halo build send whole particles (all fields of the set, its
extras included). Sending each field as its own message costs one MPI call,
and its latency, per field; packing the chosen particles into one float64
matrix costs a few numpy copies of those particles only. Eight-byte fields
(float64, int64) travel as their bit patterns (``view``), narrower ones (the
int8 kind) as exact small floats, so every value arrives unchanged.
"""

from __future__ import annotations

import math

import numpy as np

from ..particles import ParticleSet


def _layout(particles: ParticleSet):
    """(field, array, doubles per particle) of each field, in order."""
    out = []
    for f in particles.FIELDS:
        arr = getattr(particles, f)
        out.append((f, arr, math.prod(arr.shape[1:])))
    return out


def row_width(particles: ParticleSet) -> int:
    """Doubles per particle row."""
    return sum(w for _, _, w in _layout(particles))


def pack(particles: ParticleSet, index: np.ndarray) -> np.ndarray:
    """Rows (len(index), :func:`row_width`) of the particles at ``index``."""
    k = len(index)
    parts = []
    for _, arr, w in _layout(particles):
        part = np.take(arr, index, axis=0).reshape(k, w)   # far faster than arr[index]
        parts.append(part.view(np.float64) if arr.dtype.itemsize == 8 else part)
    return np.concatenate(parts, axis=1, dtype=np.float64)


def unpack(particles: ParticleSet, rows: np.ndarray) -> dict:
    """The fields of ``rows`` (made by :func:`pack` on a set with the same
    fields), each shaped and typed as ``particles``' own."""
    out = {}
    c = 0
    k = len(rows)
    for f, arr, w in _layout(particles):
        part = rows[:, c:c + w]
        if arr.dtype.itemsize == 8:
            values = np.ascontiguousarray(part).view(arr.dtype)
        else:
            values = part.astype(arr.dtype)
        out[f] = values.reshape((k,) + arr.shape[1:])
        c += w
    return out

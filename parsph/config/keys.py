"""The field helpers a case schema is written with, and what they all share.

A section of the schema is a frozen dataclass whose fields are made by the
helpers below (:func:`number`, :func:`text`, :func:`flag`, :func:`interval`,
:func:`point`, and :func:`section`, :func:`named`, :func:`items` for what
nests); each field's metadata says its kind, its meaning and what values are
allowed, and :mod:`parsph.config.engine` validates data against it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import field

AUTO = "auto"


class CaseError(ValueError):
    """A case file or override that cannot be run; the message names the key."""



def _spec(default, kind, doc, **rules):
    meta = {"kind": kind, "doc": doc, **rules}
    if isinstance(default, (list, dict)):
        return field(default_factory=lambda: default, metadata=meta)
    if default is dataclasses.MISSING:
        return field(metadata=meta)
    return field(default=default, metadata=meta)


def number(default=dataclasses.MISSING, doc="", *, gt=None, ge=None, lt=None, le=None,
           auto=False, integer=False):
    """A real number (or ``auto`` where allowed) with optional bounds; a default of
    None makes the number optional."""
    return _spec(default, "number", doc, gt=gt, ge=ge, lt=lt, le=le, auto=auto, integer=integer,
                 nullable=default is None)


def text(default=dataclasses.MISSING, doc="", *, choices=None):
    return _spec(default, "text", doc, choices=choices)


def flag(default, doc="", *, auto=False):
    """true or false (YAML's yes/no/on/off included), or ``auto`` where allowed."""
    return _spec(default, "flag", doc, auto=auto)


def interval(default=dataclasses.MISSING, doc="", *, optional=False, flat=False):
    """An ordered pair [low, high] of reals, low < high (infinite ends allowed);
    with ``flat``, low = high (finite) is allowed too."""
    return _spec(default, "interval", doc, optional=optional, flat=flat)


def point(default=dataclasses.MISSING, doc="", *, optional=False):
    """A point [x, y] or [x, y, z] (or a vector), finite; that it has the case's
    dimension is a rule of the whole case (:mod:`parsph.config.rules`)."""
    return _spec(default, "point", doc, optional=optional)


def choices(default, doc="", *, allowed):
    """A list of names, each one of ``allowed``, none twice (one name alone
    may be given without the list)."""
    return _spec(default, "choices", doc, choices=allowed)


def section(cls, doc=""):
    return field(default_factory=cls, metadata={"kind": "section", "doc": doc, "cls": cls})


def named(cls, doc=""):
    """A mapping of user-chosen names to entries, each validated as ``cls``."""
    return field(default_factory=dict, metadata={"kind": "named", "doc": doc, "cls": cls})


def items(cls, doc="", *, min_items=0):
    """A list of mappings, each validated as ``cls``."""
    return field(default_factory=list,
                 metadata={"kind": "items", "doc": doc, "cls": cls, "min_items": min_items})

"""Case files: YAML validated into frozen dataclasses.

Every key a case may hold is a field of :mod:`parsph.config.schema`, with its
default, its unit and what values are allowed. Anything else is an error that
names the dotted key (``physics.alpha``, ``walls[1].end``), the value given
and what is allowed. Errors are :class:`CaseError` (a ``ValueError``) and are
raised before any output is touched.

    keys     the key helpers the schema is written with; CaseError, AUTO
    schema   the dataclasses, TimeConfig ... CaseConfig (the boundary section
             assembled from the boundary methods' keys)
    engine   YAML loading, dataclasses built from data (generic over any schema
             of the helpers), --set overrides, plain data and YAML back out
    rules    the rules across keys (the boundary methods' own included), wall
             resolution, geometry; parse_case, load_case

Every name is importable from here.
"""

from .rules import check_geometry, load_case, parse_case, wall_spacing
from .engine import (apply_override, changed_keys, describe_keys, flat_keys, load_raw,
                     parse_yaml, to_dict, to_yaml)
from .keys import AUTO, CaseError, flag, interval, items, named, number, point, section, text
from .schema import (SCHEMES, BoundaryConfig, CaseConfig, DomainConfig, ElevationProbeConfig,
                     FluidBlockConfig, GuardConfig, MotionConfig, OutputConfig,
                     ParallelConfig, ParticleConfig, PhysicsConfig, PressureProbeConfig,
                     ProbesConfig, TimeConfig, WallConfig, describe_schema)

__all__ = [
    "AUTO", "CaseError", "flag", "interval", "items", "named", "number", "point", "section",
    "text",
    "SCHEMES", "BoundaryConfig", "CaseConfig", "DomainConfig", "ElevationProbeConfig",
    "FluidBlockConfig", "GuardConfig", "MotionConfig", "OutputConfig", "ParallelConfig",
    "ParticleConfig", "PhysicsConfig", "PressureProbeConfig", "ProbesConfig", "TimeConfig",
    "WallConfig", "describe_schema",
    "apply_override", "changed_keys", "describe_keys", "flat_keys", "load_raw", "parse_yaml",
    "to_dict", "to_yaml",
    "check_geometry", "load_case", "parse_case", "wall_spacing",
]

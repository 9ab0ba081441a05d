"""The rules across keys, and the case as a whole: walls resolved, names and
motions that must exist, what the boundary method allows, geometry that can be
built; :func:`parse_case` and :func:`load_case` put them after the engine.
"""

from __future__ import annotations

import dataclasses
import math
import re

from ..boundary.catalogue import METHODS, key_errors
from .engine import _build, _show, apply_override, load_raw
from .keys import AUTO, CaseError
from .schema import CaseConfig

def _resolve_walls(case: CaseConfig) -> CaseConfig:
    """Walls given by angle and length get their end; motions must exist."""
    walls = []
    for k, w in enumerate(case.walls):
        given = (w.angle is not None, w.length is not None)
        if w.end is None:
            if not all(given):
                raise CaseError(f"walls[{k}].end: missing; give end, or angle and length")
            a = math.radians(w.angle)
            # the resolved case holds the end point only
            w = dataclasses.replace(w, end=(w.start[0] + w.length * math.cos(a),
                                            w.start[1] + w.length * math.sin(a)),
                                    angle=None, length=None)
        elif any(given):
            raise CaseError(f"walls[{k}].end = {list(w.end)}: give end, or angle and length, "
                            "not both")
        if w.motion and w.motion not in case.motions:
            allowed = ", ".join(case.motions) or "none are defined"
            raise CaseError(f"walls[{k}].motion = {w.motion!r}: no such entry in motions "
                            f"({allowed})")
        walls.append(w)
    seen = {}
    for kind in ("pressure", "elevation"):
        for k, probe in enumerate(getattr(case.probes, kind)):
            if not re.fullmatch(r"[A-Za-z0-9_.+-]+", probe.name):
                raise CaseError(f"probes.{kind}[{k}].name = {_show(probe.name)}: letters, "
                                "digits, '_', '.', '+' or '-' only")
            if probe.name in seen or probe.name == "time":
                raise CaseError(f"probes.{kind}[{k}].name = {probe.name!r}: already used "
                                f"({seen.get(probe.name, 'probes.time')}); names must differ")
            seen[probe.name] = f"probes.{kind}[{k}]"
            if probe.motion and probe.motion not in case.motions:
                allowed = ", ".join(case.motions) or "none are defined"
                raise CaseError(f"probes.{kind}[{k}].motion = {probe.motion!r}: no such entry "
                                f"in motions ({allowed})")
    for name, m in case.motions.items():
        if m.kind == "constant" and m.ramp > m.duration:
            raise CaseError(f"motions.{name}.ramp = {m.ramp:g}: longer than motions.{name}."
                            f"duration = {m.duration:g}; the ramp is part of the motion")
    return dataclasses.replace(case, walls=walls)


def parse_case(data: dict) -> CaseConfig:
    """Validate a raw mapping into a :class:`CaseConfig` (types, ranges, geometry)."""
    case = _resolve_walls(_build(CaseConfig, data, ""))
    refusal = key_errors(case.boundary)   # the methods' rules on their own keys
    if refusal:
        raise CaseError(refusal)
    check_geometry(case)
    _check_method(case)
    return case


def _check_method(case: CaseConfig) -> None:
    """What the boundary method allows of the other keys: no-slip walls."""
    method = METHODS[case.boundary.method]
    if case.boundary.slip == "no_slip":
        if not method.in_sums:
            allowed = ", ".join(m.name for m in METHODS.values() if m.in_sums)
            raise CaseError(f"boundary.slip = 'no_slip': not with boundary.method = "
                            f"{method.name!r} (its walls are a force, not particles in the "
                            f"sums); use boundary.method = one of {allowed}, or "
                            f"boundary.slip = 'free'")
        if case.physics.viscosity == 0.0:
            raise CaseError("boundary.slip = 'no_slip': needs physics.viscosity > 0 (the "
                            "laminar term carries the walls' drag; water: 1.0e-6 m^2/s)")


def load_case(path, overrides=()) -> CaseConfig:
    data = load_raw(path)
    for assignment in overrides:
        apply_override(data, assignment)
    return parse_case(data)



def _label(kind, index, item):
    return f"{kind}[{index}]" + (f" ({item.name})" if item.name else "")


def wall_spacing(case: CaseConfig) -> float:
    """Spacing of wall particles along a wall."""
    if case.boundary.spacing != AUTO:
        return case.boundary.spacing
    return case.particles.dx * METHODS[case.boundary.method].spacing_in_dx


def check_geometry(case: CaseConfig) -> None:
    """Refuse scenes that cannot be built: dx larger than the water, water outside
    or across the walls, walls shorter than their particle spacing."""
    dx = case.particles.dx
    spacing = wall_spacing(case)
    if spacing > dx:
        raise CaseError(f"boundary.spacing = {spacing:g}: must be <= particles.dx = {dx:g}, "
                        "or the water leaks between wall particles")
    for k, block in enumerate(case.fluid):
        for axis in ("x", "y"):
            lo, hi = getattr(block, axis)
            if not (math.isfinite(lo) and math.isfinite(hi)):
                raise CaseError(f"fluid[{k}].{axis} = [{lo:g}, {hi:g}]: must be finite")
            if hi - lo < dx:
                raise CaseError(f"particles.dx = {dx:g}: larger than {_label('fluid', k, block)}, "
                                f"whose {axis} extent is {hi - lo:g} m; use dx <= {hi - lo:g}")
    for k, block in enumerate(case.fluid):
        if block.hump_height > 0.0:
            if block.hump_x is None:
                raise CaseError(f"fluid[{k}].hump_x: missing; a hump needs its [start, end]")
            if block.hump_x[0] < block.x[0] or block.hump_x[1] > block.x[1]:
                raise CaseError(f"fluid[{k}].hump_x = {list(block.hump_x)}: must lie within "
                                f"fluid[{k}].x = {list(block.x)}")
    for k, wall in enumerate(case.walls):
        length = math.dist(wall.start, wall.end)
        if length < spacing:
            raise CaseError(f"walls[{k}].end = {list(wall.end)}: wall is {length:g} m long, "
                            f"shorter than the wall-particle spacing {spacing:g} m")
    if case.walls:
        wx = (min(min(w.start[0], w.end[0]) for w in case.walls),
              max(max(w.start[0], w.end[0]) for w in case.walls))
        wy_min = min(min(w.start[1], w.end[1]) for w in case.walls)
        for k, block in enumerate(case.fluid):
            if block.x[0] < wx[0] or block.x[1] > wx[1] or block.y[0] < wy_min:
                raise CaseError(
                    f"fluid[{k}] = x {list(block.x)}, y {list(block.y)}: water outside the walls, "
                    f"which span x [{wx[0]:g}, {wx[1]:g}] and start at y = {wy_min:g}")
    dom = case.domain
    for k, block in enumerate(case.fluid):
        for axis in ("x", "y"):
            rng = getattr(dom, axis)
            lo, hi = getattr(block, axis)
            if rng is not None and (lo < rng[0] or hi > rng[1]):
                raise CaseError(f"domain.{axis} = [{rng[0]:g}, {rng[1]:g}]: does not contain "
                                f"{_label('fluid', k, block)} ({axis} from {lo:g} to {hi:g})")

"""Case files: YAML validated into frozen dataclasses.

Every key a case may hold is a field below, with its default, its unit and
what values are allowed. Anything else is an error that names the dotted key
(``physics.alpha``, ``walls[1].end``), the value given and what is allowed.
Errors are :class:`CaseError` (a ``ValueError``) and are raised before any
output is touched.
"""

from __future__ import annotations

import dataclasses
import math
import re
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .boundary.catalogue import DEFAULT as DEFAULT_METHOD
from .boundary.catalogue import METHODS
from .boundary.catalogue import describe as describe_methods

AUTO = "auto"
#: time schemes (:mod:`parsph.integrate`)
SCHEMES = ("predictor_corrector", "kick_drift_kick")


class CaseError(ValueError):
    """A case file or override that cannot be run; the message names the key."""


# --------------------------------------------------------------------------- fields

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


def interval(default=dataclasses.MISSING, doc="", *, optional=False):
    """An ordered pair [low, high] of reals, low < high (infinite ends allowed)."""
    return _spec(default, "interval", doc, optional=optional)


def point(default=dataclasses.MISSING, doc="", *, optional=False):
    """A point [x, y] (or a vector), finite."""
    return _spec(default, "point", doc, optional=optional)


def section(cls, doc=""):
    return field(default_factory=cls, metadata={"kind": "section", "doc": doc, "cls": cls})


def named(cls, doc=""):
    """A mapping of user-chosen names to entries, each validated as ``cls``."""
    return field(default_factory=dict, metadata={"kind": "named", "doc": doc, "cls": cls})


def items(cls, doc="", *, min_items=0):
    """A list of mappings, each validated as ``cls``."""
    return field(default_factory=list,
                 metadata={"kind": "items", "doc": doc, "cls": cls, "min_items": min_items})


# --------------------------------------------------------------------------- schema

@dataclass(frozen=True)
class TimeConfig:
    end: float = number(1.0, "simulated end time, s", gt=0.0)
    dt: typing.Union[float, str] = number(
        AUTO, "time step, s, or 'auto' for the stable step taken each step", gt=0.0, auto=True)
    cfl: float = number(0.25, "Courant number of the acoustic-viscous limit dt <= cfl h / (c + h mu)",
                        gt=0.0, le=1.0)
    force_factor: float = number(0.25, "factor of the force limit dt <= force_factor sqrt(h / |a|)",
                                 gt=0.0, le=1.0)
    scheme: str = text(
        "predictor_corrector", "time integration: 'predictor_corrector' (the seed paper, "
        "Monaghan 1989: two evaluations of the rates per step) or 'kick_drift_kick' "
        "(velocity Verlet: one evaluation per step; not with boundary.method = dynamic)",
        choices=SCHEMES)


@dataclass(frozen=True)
class ParticleConfig:
    dx: float = number(dataclasses.MISSING, "initial fluid particle spacing, m", gt=0.0)
    h_factor: float = number(1.3, "smoothing length h = h_factor dx", ge=0.5, le=3.0)
    kernel: str = text("cubic_spline", "smoothing kernel, support 2h",
                       choices=("cubic_spline", "wendland_c2"))
    wall_clearance: typing.Union[float, str] = number(
        AUTO, "no water particle is created closer than this to a wall line, m; 'auto' = dx / 2",
        gt=0.0, auto=True)
    skin: float = number(0.3, "Verlet-list skin in units of h (lists are rebuilt when a particle "
                         "has moved half of it); 0 rebuilds them at every evaluation", ge=0.0,
                         le=2.0)


@dataclass(frozen=True)
class PhysicsConfig:
    gravity: float = number(9.81, "gravitational acceleration, m/s^2, acting along -y", ge=0.0)
    rho0: float = number(1000.0, "reference density, kg/m^3", gt=0.0)
    gamma: float = number(7.0, "Tait exponent", gt=1.0)
    sound_speed_factor: float = number(
        10.0, "c0 = sound_speed_factor sqrt(2 g depth)", gt=0.0)
    depth: typing.Union[float, str] = number(
        AUTO, "water depth in c0 and D, m; 'auto' = height of the water's top above the lowest wall",
        gt=0.0, auto=True)
    alpha: float = number(0.01, "Monaghan artificial viscosity, linear term", ge=0.0)
    viscosity: float = number(
        0.0, "kinematic viscosity of the laminar viscous term (Morris et al. 1997), m^2/s; "
        "0 = off (inviscid, the seed paper); water at 20 C: 1.0e-6", ge=0.0)
    beta: float = number(0.0, "Monaghan artificial viscosity, quadratic term", ge=0.0)
    density_diffusion: float = number(
        0.0, "delta of the delta-SPH density diffusion (Molteni & Colagrossi 2009, hydrostatic "
        "part removed as Fourtakas et al. 2019); 0 = off, 0.1 is usual", ge=0.0, le=1.0)


@dataclass(frozen=True)
class BoundaryConfig:
    method: str = text(DEFAULT_METHOD, describe_methods(), choices=tuple(METHODS))
    spacing: typing.Union[float, str] = number(
        AUTO, "wall-particle spacing, m; 'auto' = " + ", ".join(
            f"{m.spacing_in_dx:g} dx ({m.name})" for m in METHODS.values()),
        gt=0.0, auto=True)
    layers: typing.Union[float, str] = number(
        AUTO, "layers of wall particles behind each wall (methods with layers); 'auto' = "
        "enough to fill 2h",
        ge=1, le=10, auto=True, integer=True)
    r0: typing.Union[float, str] = number(
        AUTO, "Lennard-Jones cut-off, m; 'auto' = the wall-particle spacing", gt=0.0, auto=True)
    strength: typing.Union[float, str] = number(
        AUTO, "Lennard-Jones D, m^2/s^2; 'auto' = 2 g depth (the paper's D ~ v^2)",
        gt=0.0, auto=True)
    p1: float = number(4.0, "Lennard-Jones repulsive exponent", gt=0.0)
    slip: str = text("free", "the laminar viscous term at the walls: 'free' (free slip, no "
                     "wall drag) or 'no_slip' (the wall particles' velocity, the wall's, enters "
                     "the term; dummy and dynamic walls, with physics.viscosity > 0)",
                     choices=("free", "no_slip"))
    p2: float = number(2.0, "Lennard-Jones attractive exponent (p2 < p1)", gt=0.0)


@dataclass(frozen=True)
class WallConfig:
    start: tuple = point(doc="first end of the wall, [x, y] m")
    end: typing.Optional[tuple] = point(
        None, "second end of the wall, [x, y] m (or give angle and length)", optional=True)
    angle: typing.Optional[float] = number(
        None, "direction from start, degrees anticlockwise from +x (with length)",
        ge=-360.0, le=360.0)
    length: typing.Optional[float] = number(None, "length from start, m (with angle)", gt=0.0)
    side: str = text("auto", "side of the wall the water is on, looking from start to end: "
                     "'left', 'right', or 'auto' (towards the middle of the water)",
                     choices=("auto", "left", "right"))
    motion: str = text("", "name of an entry of 'motions' that moves this wall; empty = fixed")
    name: str = text("", "label for messages and output")


@dataclass(frozen=True)
class MotionConfig:
    kind: str = text(dataclasses.MISSING, "'constant' (velocity for a duration, then rest) or "
                     "'sine' (amplitude sin(2 pi frequency t))", choices=("constant", "sine"))
    velocity: tuple = point((0.0, 0.0), "constant: the velocity [u, v], m/s")
    start: float = number(0.0, "constant: when the motion starts, s", ge=0.0)
    duration: float = number(1e30, "constant: how long it lasts, s", gt=0.0)
    amplitude: tuple = point((0.0, 0.0), "sine: velocity amplitude [A_u, A_v], m/s")
    frequency: float = number(1.0, "sine: frequency f, Hz", gt=0.0)
    ramp: float = number(0.0, "sine: the amplitude grows linearly over this time; constant: "
                         "the velocity does (a smooth start instead of an impulsive one), "
                         "s; 0 = off", ge=0.0)


@dataclass(frozen=True)
class FluidBlockConfig:
    x: tuple = interval(doc="[x_min, x_max] of the water block, m")
    y: tuple = interval(doc="[y_min, y_max] of the water block, m")
    hump_height: float = number(0.0, "height of a half-sine hump on the block's top, m", ge=0.0)
    hump_x: typing.Optional[tuple] = interval(None, "[start, end] of the hump, m", optional=True)
    name: str = text("", "label for messages")


@dataclass(frozen=True)
class DomainConfig:
    x: typing.Optional[tuple] = interval(
        None, "[x_min, x_max], m; fluid leaving it is removed; default: walls and water plus 2h",
        optional=True)
    y: typing.Optional[tuple] = interval(
        None, "[y_min, y_max], m; default: from 2h below the lowest wall, open above",
        optional=True)


@dataclass(frozen=True)
class OutputConfig:
    interval: float = number(0.01, "simulated time between snapshots, s", gt=0.0)
    path: str = text("", "HDF5 output file; default: <case name>.h5 in the working directory")
    progress: typing.Union[bool, str] = flag(
        AUTO, "progress line on the terminal: true, false or 'auto' (when stderr is a terminal)",
        auto=True)
    overwrite: bool = flag(False, "replace an existing output file (otherwise the run is "
                           "refused before any work; also --overwrite)")
    precision: str = text("double", "snapshot fields in 'double' (float64) or 'single' "
                          "(float32; the latest state is also kept in double in /restart, "
                          "so the run can be continued from its last snapshot)",
                          choices=("double", "single"))


@dataclass(frozen=True)
class ParallelConfig:
    rebalance: float = number(
        0.01, "move the slab edges when the busiest rank has more than (1 + rebalance) "
        "times the mean work (its fluid particles times its measured seconds per particle; "
        "ranks wait for the busiest at every step, and moving the edges costs little)",
        gt=0.0)


@dataclass(frozen=True)
class GuardConfig:
    enabled: bool = flag(True, "check the fluid after every step and stop the run, with the last "
                         "good state written, when one of the checks below fails")
    density_band: float = number(
        0.3, "stop when a fluid density leaves rho0 (1 +- density_band); weakly compressible "
        "flow stays within about 0.01; 0.3 is DualSPHysics' valid range for water, "
        "700 to 1300 kg/m^3", gt=0.0, lt=1.0)
    max_speed: typing.Union[float, str] = number(
        AUTO, "stop when a fluid particle is faster than this, m/s; 'auto' = c0 (Mach 1)",
        gt=0.0, auto=True)
    dt_floor: typing.Union[float, str] = number(
        AUTO, "stop when the automatic time step falls below this, s; 'auto' = 1/100 of the "
        "stable step at the start", gt=0.0, auto=True)
    outflow_per_step: float = number(
        0.01, "stop when more than this fraction of the initial fluid particles leaves the "
        "domain in one step", gt=0.0, le=1.0)
    wall_crossing: bool = flag(True, "stop when a fluid particle goes through a wall in a "
                               "step: across its line (a row of particles on the line), or "
                               "beyond its first layer of particles (walls of layers); water "
                               "going round a wall's end is not stopped")


@dataclass(frozen=True)
class PressureProbeConfig:
    name: str = text(dataclasses.MISSING, "probe name (its dataset in /probes)")
    at: tuple = point(doc="where, [x, y] m; on a wall, the pressure a sensor there reads")
    motion: str = text("", "name of an entry of 'motions' the probe rides with (at is then "
                       "where it starts); empty = fixed")


@dataclass(frozen=True)
class ElevationProbeConfig:
    name: str = text(dataclasses.MISSING, "probe name (its dataset in /probes)")
    x: float = number(dataclasses.MISSING, "where the free-surface height is measured, m")
    motion: str = text("", "name of an entry of 'motions' the probe rides with (x is then "
                       "where it starts); empty = fixed")


@dataclass(frozen=True)
class ProbesConfig:
    interval: float = number(0.0, "simulated time between samples, s; 0 = every step "
                             "(sampled at the first step end at or past each time)", ge=0.0)
    pressure: list = items(PressureProbeConfig, "SPH-interpolated pressure at points")
    elevation: list = items(ElevationProbeConfig, "free-surface height at x")


@dataclass(frozen=True)
class CaseConfig:
    name: str = text("case", "case name")
    time: TimeConfig = section(TimeConfig)
    particles: ParticleConfig = section(ParticleConfig)
    physics: PhysicsConfig = section(PhysicsConfig)
    boundary: BoundaryConfig = section(BoundaryConfig)
    walls: list = items(WallConfig, "straight walls of boundary particles")
    motions: dict = named(MotionConfig, "prescribed wall motions, by name")
    fluid: list = items(FluidBlockConfig, "rectangular blocks of water", min_items=1)
    domain: DomainConfig = section(DomainConfig)
    output: OutputConfig = section(OutputConfig)
    parallel: ParallelConfig = section(ParallelConfig)
    guard: GuardConfig = section(GuardConfig)
    probes: ProbesConfig = section(ProbesConfig, "pressure and surface probes sampled during "
                                   "the run")


# --------------------------------------------------------------------------- parsing

def _show(value, limit: int = 80):
    """A value as one short line of YAML (cut to ``limit`` characters)."""
    try:
        text = yaml.safe_dump(value, default_flow_style=True, width=1000)
    except (RecursionError, yaml.YAMLError):
        text = repr(value)
    text = " ".join(text.strip().removesuffix("...").strip().split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


class _UniqueKeyLoader(yaml.SafeLoader):
    """YAML's safe loader, refusing a key given twice in one mapping (the plain
    loader keeps the last silently)."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                continue   # an unhashable key: the base class reports it
            if key in seen:
                raise _DuplicateKey(key, key_node.start_mark.line + 1, seen[key])
            seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep)


class _DuplicateKey(Exception):
    def __init__(self, key, line, first):
        super().__init__(key)
        self.key, self.line, self.first = key, line, first


def parse_yaml(text: str, where: str):
    """YAML text into data; every way it can fail is a :class:`CaseError` naming ``where``."""
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)
    except _DuplicateKey as dup:
        raise CaseError(f"{where}: key {_show(dup.key)!s} given twice (lines {dup.first} and "
                        f"{dup.line}); give each key once") from None
    except RecursionError:
        raise CaseError(f"{where}: nested too deeply to be a case file") from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        at = f" at line {mark.line + 1}" if mark is not None else ""
        raise CaseError(f"{where}: not valid YAML{at} ({getattr(err, 'problem', err)})") from None


_DECIMAL = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def _real(value, where):
    if isinstance(value, str) and _DECIMAL.match(value.strip()):
        value = float(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CaseError(f"{where} = {_show(value)}: expected a number")
    try:
        return float(value)
    except OverflowError:
        raise CaseError(f"{where} = {_show(value)}: must be finite") from None


def _parse_number(meta, value, where):
    if meta["auto"] and value == AUTO:
        return AUTO
    if value is None and meta.get("nullable"):
        return None
    if isinstance(value, str) and _DECIMAL.match(value.strip()):
        value = float(value)  # YAML 1.1 reads 1e-4 (no dot) as text
    if isinstance(value, str) or isinstance(value, bool) or not isinstance(value, (int, float)):
        allowed = "a number or 'auto'" if meta["auto"] else "a number"
        raise CaseError(f"{where} = {_show(value)}: expected {allowed}")
    try:
        v = float(value)
    except OverflowError:
        raise CaseError(f"{where} = {_show(value)}: must be finite") from None
    if math.isnan(v):
        raise CaseError(f"{where} = nan: expected a number")
    if meta["integer"]:
        if v != int(v):
            raise CaseError(f"{where} = {_show(value)}: expected a whole number")
        v = int(v)
    for key, ok, words in (("gt", lambda b: v > b, "> "), ("ge", lambda b: v >= b, ">= "),
                           ("lt", lambda b: v < b, "< "), ("le", lambda b: v <= b, "<= ")):
        bound = meta[key]
        if bound is not None and not ok(bound):
            raise CaseError(f"{where} = {_show(value)}: must be {words}{bound:g}"
                            + (" or 'auto'" if meta["auto"] else ""))
    if math.isinf(v):
        raise CaseError(f"{where} = {_show(value)}: must be finite")
    return v


def _parse_field(meta, value, where):
    kind = meta["kind"]
    if kind == "number":
        return _parse_number(meta, value, where)
    if kind == "text":
        if not isinstance(value, str):
            raise CaseError(f"{where} = {_show(value)}: expected text")
        if meta["choices"] and value not in meta["choices"]:
            raise CaseError(f"{where} = {_show(value)}: allowed values are "
                            + ", ".join(repr(c) for c in meta["choices"]))
        return value
    if kind == "flag":
        if meta["auto"] and value == AUTO:
            return AUTO
        if not isinstance(value, bool):
            allowed = "true, false or 'auto'" if meta["auto"] else "true or false"
            raise CaseError(f"{where} = {_show(value)}: expected {allowed}")
        return value
    if kind in ("interval", "point"):
        if value is None and meta.get("optional"):
            return None
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            shape = "[low, high]" if kind == "interval" else "[x, y]"
            raise CaseError(f"{where} = {_show(value)}: expected a pair {shape}")
        a = _real(value[0], f"{where}[0]")
        b = _real(value[1], f"{where}[1]")
        if kind == "point" and not (math.isfinite(a) and math.isfinite(b)):
            raise CaseError(f"{where} = {_show(value)}: coordinates must be finite")
        if kind == "interval" and not a < b:
            raise CaseError(f"{where} = {_show(value)}: expected [low, high] with low < high")
        return (a, b)
    if kind == "section":
        return _build(meta["cls"], value, where)
    if kind == "named":
        if not isinstance(value, dict):
            raise CaseError(f"{where} = {_show(value)}: expected a mapping of names to entries")
        return {str(k): _build(meta["cls"], v, f"{where}.{k}") for k, v in value.items()}
    if kind == "items":
        if not isinstance(value, list):
            raise CaseError(f"{where} = {_show(value)}: expected a list")
        if len(value) < meta["min_items"]:
            raise CaseError(f"{where}: needs at least {meta['min_items']} entry")
        return [_build(meta["cls"], v, f"{where}[{k}]") for k, v in enumerate(value)]
    raise AssertionError(kind)


def _build(cls, data, where):
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise CaseError(f"{where or 'case'} = {_show(data)}: expected a mapping of keys")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in data:
        if key not in fields:
            path = f"{where}.{key}" if where else str(key)
            raise CaseError(f"{path}: unknown key; allowed keys here: {', '.join(fields)}")
    values = {}
    for name, f in fields.items():
        path = f"{where}.{name}" if where else name
        if name in data:
            values[name] = _parse_field(f.metadata, data[name], path)
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise CaseError(f"{path}: required key is missing ({f.metadata['doc']})")
        elif f.metadata["kind"] == "section":
            values[name] = _build(f.metadata["cls"], {}, path)
        elif f.metadata["kind"] == "items" and f.metadata["min_items"]:
            raise CaseError(f"{path}: required key is missing ({f.metadata['doc']})")
    return cls(**values)


def apply_override(data: dict, assignment: str) -> None:
    """Apply ``KEY=VALUE`` (dotted key, YAML value) to the raw case mapping."""
    if "=" not in assignment:
        raise CaseError(f"--set {assignment}: expected KEY=VALUE, e.g. --set time.dt=auto")
    key, raw = assignment.split("=", 1)
    key = key.strip()
    value = parse_yaml(raw, f"--set {key}") if raw.strip() else None
    parts = key.split(".")
    if not key or any(not p for p in parts):
        raise CaseError(f"--set {assignment}: empty key")
    node = data
    for depth, part in enumerate(parts[:-1]):
        here = ".".join(parts[: depth + 1])
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise CaseError(f"--set {key}: {here} is not an entry of the list")
            node = node[int(part)]
        else:
            nxt = node.setdefault(part, {})
            if nxt is None:
                nxt = node[part] = {}
            if not isinstance(nxt, (dict, list)):
                raise CaseError(f"--set {key}: {here} is a value, not a section")
            node = nxt
    last = parts[-1]
    if isinstance(node, list):
        if not last.isdigit() or int(last) >= len(node):
            raise CaseError(f"--set {key}: {key} is not an entry of the list")
        node[int(last)] = value
    else:
        node[last] = value


def load_raw(path) -> dict:
    """Read a case file into a mapping; unreadable or malformed files are CaseErrors."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise CaseError(f"{path}: cannot read the case file ({err.strerror})") from None
    try:
        source = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise CaseError(f"{path}: not UTF-8 text (byte {err.start} is 0x{raw[err.start]:02x}); "
                        "a case file is YAML written in UTF-8") from None
    data = parse_yaml(source, str(path))
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise CaseError(f"{path}: a case file is a mapping of keys, got {_show(data)}")
    return data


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
    check_geometry(case)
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
    if case.time.scheme == "kick_drift_kick" and method.wall_state:
        allowed = ", ".join(m.name for m in METHODS.values() if not m.wall_state)
        raise CaseError(f"time.scheme = 'kick_drift_kick': not with boundary.method = "
                        f"{method.name!r} (its wall densities are advanced by the "
                        f"predictor-corrector); use time.scheme = 'predictor_corrector', or "
                        f"boundary.method = one of {allowed}")
    return case


def load_case(path, overrides=()) -> CaseConfig:
    data = load_raw(path)
    for assignment in overrides:
        apply_override(data, assignment)
    return parse_case(data)


def to_dict(case) -> dict:
    """The resolved case as plain data (defaults filled in), for the output file."""
    def plain(v):
        if dataclasses.is_dataclass(v):
            return {f.name: plain(getattr(v, f.name)) for f in dataclasses.fields(v)}
        if isinstance(v, (list, tuple)):
            return [plain(x) for x in v]
        if isinstance(v, dict):
            return {k: plain(x) for k, x in v.items()}
        return v
    return plain(case)


def flat_keys(data, prefix="") -> dict:
    """A plain case mapping as {dotted key: value} (list entries by index)."""
    out = {}
    if isinstance(data, dict):
        for k, v in data.items():
            out.update(flat_keys(v, f"{prefix}{k}."))
    elif isinstance(data, list) and any(isinstance(v, (dict, list)) for v in data):
        out[prefix[:-1] + ".len"] = len(data)
        for k, v in enumerate(data):
            out.update(flat_keys(v, f"{prefix}{k}."))
    else:
        out[prefix[:-1]] = data
    return out


def changed_keys(before: CaseConfig, after: CaseConfig) -> list:
    """Dotted keys whose resolved values differ between two cases."""
    a, b = flat_keys(to_dict(before)), flat_keys(to_dict(after))
    return sorted(k for k in set(a) | set(b) if a.get(k, None) != b.get(k, None))


def to_yaml(case) -> str:
    return yaml.safe_dump(to_dict(case), sort_keys=False)


# --------------------------------------------------------------------------- geometry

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
    if case.boundary.p1 <= case.boundary.p2:
        raise CaseError(f"boundary.p1 = {case.boundary.p1:g}: must be > boundary.p2 = "
                        f"{case.boundary.p2:g} (repulsion must win at short range)")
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


def describe_schema() -> str:
    """All keys with their defaults and meaning, for ``parsph --keys``."""
    lines = []

    def walk(cls, prefix):
        for f in dataclasses.fields(cls):
            meta = f.metadata
            key = f"{prefix}{f.name}"
            if meta["kind"] == "section":
                walk(meta["cls"], key + ".")
            elif meta["kind"] == "items":
                lines.append(f"{key}: list of entries ({meta['doc']}), each with:")
                walk(meta["cls"], key + "[i].")
            elif meta["kind"] == "named":
                lines.append(f"{key}: mapping of names to entries ({meta['doc']}), each with:")
                walk(meta["cls"], key + ".NAME.")
            else:
                if f.default is not dataclasses.MISSING:
                    default = _show(f.default)
                else:
                    default = "(required)"
                lines.append(f"  {key} = {default}    {meta['doc']}")

    walk(CaseConfig, "")
    return "\n".join(lines)

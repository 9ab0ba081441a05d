"""The parse engine: YAML text into data, data into the schema's dataclasses.

Generic over any dataclass built with the helpers of
:mod:`parsph.config.keys`: it reads a field's kind and rules from its
metadata and knows no particular section. Every way data can fail is a
:class:`CaseError` that names the dotted key (``physics.alpha``,
``walls[1].end``), the value given and what is allowed.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import yaml

from .keys import AUTO, CaseError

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
    if kind == "point":
        if value is None and meta.get("optional"):
            return None
        if not isinstance(value, (list, tuple)) or len(value) not in (2, 3):
            raise CaseError(f"{where} = {_show(value)}: expected [x, y] (2D) or [x, y, z] (3D)")
        out = tuple(_real(v, f"{where}[{k}]") for k, v in enumerate(value))
        if not all(math.isfinite(v) for v in out):
            raise CaseError(f"{where} = {_show(value)}: coordinates must be finite")
        return out
    if kind == "interval":
        if value is None and meta.get("optional"):
            return None
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            raise CaseError(f"{where} = {_show(value)}: expected a pair [low, high]")
        a = _real(value[0], f"{where}[0]")
        b = _real(value[1], f"{where}[1]")
        if meta.get("flat") and a == b:
            if not math.isfinite(a):
                raise CaseError(f"{where} = {_show(value)}: must be finite")
            return (a, b)
        if not a < b:
            relation = "low <= high" if meta.get("flat") else "low < high"
            raise CaseError(f"{where} = {_show(value)}: expected [low, high] with {relation}")
        return (a, b)
    if kind == "choices":
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise CaseError(f"{where} = {_show(value)}: expected a list of names")
        for v in value:
            if v not in meta["choices"]:
                raise CaseError(f"{where} = {_show(value)}: {v!r} is not one of "
                                + ", ".join(repr(c) for c in meta["choices"]))
        if len(set(value)) != len(value):
            raise CaseError(f"{where} = {_show(value)}: a name is given twice")
        return tuple(value)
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


def changed_keys(before, after) -> list:
    """Dotted keys whose resolved values differ between two cases."""
    a, b = flat_keys(to_dict(before)), flat_keys(to_dict(after))
    return sorted(k for k in set(a) | set(b) if a.get(k, None) != b.get(k, None))


def to_yaml(case) -> str:
    return yaml.safe_dump(to_dict(case), sort_keys=False)



def describe_keys(cls) -> str:
    """All keys of the schema ``cls`` (a dataclass built with the field helpers,
    its sections, lists and mappings of entries walked into) with their defaults
    and meaning, one a line."""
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

    walk(cls, "")
    return "\n".join(lines)

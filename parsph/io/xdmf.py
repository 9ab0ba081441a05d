"""XDMF index of a run's HDF5 file, for ParaView and VisIt.

``RUN.xdmf`` beside ``RUN.h5`` describes a temporal collection of point
clouds, one per complete snapshot: the particles as a Polyvertex topology,
their positions as XY (2D) or XYZ (3D) geometry, and every field of the
snapshot as a point attribute (vectors as 2- or 3-component vectors, the rest
as scalars; the restart
data are left out). Fixed walls written once (``/fixed``) are a grid of
their own beside the temporal collection. The data
stay in the HDF5 file: the XDMF text only points to its datasets, by the file
name relative to the XDMF file. The run rewrites it after every snapshot, so
a running or stopped run can be opened; ``scripts/xdmf.py RUN.h5`` writes it
for an existing file.
"""

from __future__ import annotations

import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

import h5py
import numpy as np

_NUMBER = {"f": "Float", "i": "Int", "u": "UInt"}
#: not listed as attributes: the geometry itself, and the restart data
SKIP = ("position", "build_position", "step_rates")
#: XDMF's geometry type for points of D coordinates
_GEOMETRY = {2: "XY", 3: "XYZ"}


def _item(h5_name: str, path: str, shape, dtype) -> str:
    dims = " ".join(str(d) for d in shape)
    kind = _NUMBER.get(dtype.kind, "Float")
    if dtype.itemsize == 1 and kind in ("Int", "UInt"):
        kind = "Char" if kind == "Int" else "UChar"
    return (f'<DataItem Dimensions="{dims}" NumberType="{kind}" '
            f'Precision="{dtype.itemsize}" Format="HDF">{h5_name}:{path}</DataItem>')


def entry(key: str, time: float, fields: dict) -> tuple:
    """What the index needs of one snapshot: its name, time and {field: (shape,
    dtype)} (``position`` among them)."""
    return key, float(time), {k: (tuple(v[0]), np.dtype(v[1])) for k, v in fields.items()}


def read_entries(h5_path) -> list:
    """The entries of the complete snapshots of a file."""
    out = []
    with h5py.File(h5_path, "r") as f:
        snaps = f["snapshots"]
        for key in sorted(snaps):
            grp = snaps[key]
            if grp.attrs.get("complete", 0) != 1 or "position" not in grp:
                continue
            out.append(entry(key, grp.attrs["time"],
                             {k: (grp[k].shape, grp[k].dtype) for k in grp}))
    return out


def _grid(h5_name: str, label: str, group: str, fields: dict, time=None) -> str:
    n = fields["position"][0][0]
    lines = [f'    <Grid Name="{label}" GridType="Uniform">']
    if time is not None:
        lines.append(f'      <Time Value="{time!r}"/>')
    lines += [f'      <Topology TopologyType="Polyvertex" NumberOfElements="{n}"/>',
              f'      <Geometry GeometryType="{_GEOMETRY[fields["position"][0][1]]}">',
              f'        {_item(h5_name, f"{group}/position", *fields["position"])}',
              '      </Geometry>']
    for field in sorted(fields):
        shape, dtype = fields[field]
        if field in SKIP or len(shape) not in (1, 2) or shape[0] != n:
            continue
        kind = "Vector" if len(shape) == 2 else "Scalar"
        lines += [f'      <Attribute Name={quoteattr(field)} AttributeType="{kind}" '
                  f'Center="Node">',
                  f'        {_item(h5_name, f"{group}/{field}", shape, dtype)}',
                  '      </Attribute>']
    lines.append("    </Grid>")
    return "\n".join(lines)


def snapshot_grid(h5_name: str, entry: tuple) -> str:
    """The index's grid of one snapshot (an :func:`entry`) of the file named ``h5_name``."""
    key, time, fields = entry
    return _grid(h5_name, f"snapshot {key}", f"/snapshots/{key}", fields, time)


def xdmf_text(h5_name: str, entries: list, fixed: dict = None, grids: list = None) -> str:
    """The XDMF document for snapshot ``entries`` of the file named ``h5_name``;
    ``fixed`` ({field: (shape, dtype)} of ``/fixed``), when the fixed walls are
    written once, adds them as a grid of their own. ``grids``: the entries'
    :func:`snapshot_grid` texts, where kept (a running index makes one per
    snapshot; remaking every grid at every snapshot grew with the square of
    the snapshots)."""
    if grids is None:
        grids = [snapshot_grid(h5_name, e) for e in entries]
    body = "\n".join(grids)
    walls = ("\n" + _grid(h5_name, "fixed walls", "/fixed", fixed)) if fixed else ""
    return ('<?xml version="1.0" ?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n'
            '<Xdmf Version="2.0">\n  <Domain>\n'
            '  <Grid Name="particles" GridType="Collection" CollectionType="Temporal">\n'
            f"{body}\n  </Grid>{walls}\n  </Domain>\n</Xdmf>\n")


def read_fixed(h5_path) -> dict:
    """{field: (shape, dtype)} of a file's ``/fixed`` ({} without one)."""
    with h5py.File(h5_path, "r") as f:
        if "fixed" not in f or f["fixed"]["id"].shape[0] == 0:
            return {}
        return {k: (f["fixed"][k].shape, f["fixed"][k].dtype) for k in f["fixed"]}


def xdmf_path(h5_path) -> Path:
    return Path(h5_path).with_suffix(".xdmf")


def write_xdmf(h5_path, out=None, entries=None, fixed=None, grids=None) -> Path:
    """Write (atomically: a reader never sees half a file) the XDMF index of
    ``h5_path``, from ``entries`` and ``fixed`` (default: read from the file)
    and, if given, the entries' ``grids`` (:func:`xdmf_text`); returns its path
    (default: beside it, ``.xdmf``)."""
    out = Path(out) if out is not None else xdmf_path(h5_path)
    if entries is None:
        entries = read_entries(h5_path)
        fixed = read_fixed(h5_path)
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(xdmf_text(Path(h5_path).name, entries, fixed, grids))
    os.replace(tmp, out)
    return out

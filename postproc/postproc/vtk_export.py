"""Export snapshots to VTK: one ``.vtp`` (PolyData, binary appended) per snapshot plus a
``.pvd`` time series (``particles.pvd``) that ParaView opens as one animated data set.

Points are (x, 0, z) so the flume lies in ParaView's x-z plane; every point gets a
vertex cell so that ParaView draws it.  Point arrays: ``velocity`` (vx, 0, vz),
``pressure``, ``density``, ``type``, ``id`` and any other snapshot field (``gx``, ...),
each when the snapshot has what it needs.  A snapshot without ``p`` gets the pressure
from ``rho`` with the run's equation of state (Eq. 11 / Eq. 12).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Sequence
from xml.sax.saxutils import quoteattr

import numpy as np

from .physics import pressure_from_density
from .runconf import EosParams
from .snapshot import TYPE_CODES, Snapshot, read_snapshot, snapshot_index

PVD_NAME = "particles.pvd"
_SKIP = {"x", "z", "vx", "vz", "rho", "p", "type", "id"}


def parse_types(spec: str) -> tuple[int, ...]:
    """``"fluid,boundary"`` -> (0, 1); names: fluid, boundary, inlet, outlet."""
    out: list[int] = []
    for word in (w.strip() for w in spec.split(",")):
        if not word:
            continue
        if word not in TYPE_CODES:
            raise ValueError(f"unknown particle type {word!r} (expected a comma-separated list of "
                             f"{', '.join(TYPE_CODES)})")
        out.append(TYPE_CODES[word])
    if not out:
        raise ValueError("empty list of particle types")
    return tuple(sorted(set(out)))


@dataclass(frozen=True)
class PointData:
    """The arrays written for one snapshot (after type selection)."""

    points: np.ndarray  # (n, 3) float64
    arrays: dict[str, np.ndarray]  # name -> (n,) or (n, 3)


def snapshot_point_data(snap: Snapshot, types: Sequence[int] | None,
                        eos: EosParams | None) -> PointData:
    """Select particles of the given types and assemble the VTK point arrays.

    ``eos`` is needed only when the snapshot has ``rho`` but no ``p``; without it the
    pressure array is left out (never invented).
    """
    where = snap.path.name if snap.path is not None else "snapshot"
    for req in ("x", "z"):
        if not snap.has(req):
            raise KeyError(f"{where}: VTK export needs field {req!r}")
    if types is not None and tuple(sorted(types)) != (0, 1, 2, 3):
        if not snap.has("type"):
            raise KeyError(f"{where}: cannot select particle types: no 'type' field")
        sel: np.ndarray | slice = np.isin(snap["type"], np.asarray(types, dtype=np.uint8))
    else:
        sel = slice(None)
    x, z = snap["x"][sel], snap["z"][sel]
    pts = np.column_stack([x, np.zeros_like(x), z]).astype(np.float64)
    arrays: dict[str, np.ndarray] = {}
    if snap.has("vx") and snap.has("vz"):
        vx = snap["vx"][sel]
        arrays["velocity"] = np.column_stack([vx, np.zeros_like(vx), snap["vz"][sel]]).astype(np.float32)
    if snap.has("p"):
        arrays["pressure"] = np.array(snap["p"][sel], dtype=np.float32)
    elif snap.has("rho") and eos is not None:
        arrays["pressure"] = pressure_from_density(snap["rho"][sel], eos)  # Eq. 11 / 12
    if snap.has("rho"):
        arrays["density"] = np.array(snap["rho"][sel], dtype=np.float32)
    if snap.has("type"):
        arrays["type"] = np.array(snap["type"][sel], dtype=np.uint8)
    if snap.has("id"):
        arrays["id"] = np.array(snap["id"][sel], dtype=np.uint32)
    for name, values in snap.fields.items():
        if name not in _SKIP:
            arrays[name] = np.array(values[sel])
    return PointData(points=pts, arrays=arrays)


def write_vtp(path: Path, data: PointData) -> None:
    """Write PolyData with vertex cells via vtkXMLPolyDataWriter (binary, appended)."""
    # imported lazily: vtk is slow to import and only this command needs it
    from vtkmodules.util import numpy_support as ns
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    n = len(data.points)
    poly = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(data.points), deep=True))
    poly.SetPoints(pts)
    verts = vtkCellArray()
    offsets = ns.numpy_to_vtkIdTypeArray(np.arange(n + 1, dtype=np.int64), deep=True)
    conn = ns.numpy_to_vtkIdTypeArray(np.arange(n, dtype=np.int64), deep=True)
    verts.SetData(offsets, conn)
    poly.SetVerts(verts)
    pd = poly.GetPointData()
    for name, values in data.arrays.items():
        arr = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
        arr.SetName(name)
        pd.AddArray(arr)
    if "velocity" in data.arrays:
        pd.SetActiveVectors("velocity")
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(poly)
    writer.SetDataModeToAppended()
    writer.EncodeAppendedDataOff()  # raw binary appended data
    writer.SetHeaderTypeToUInt64()  # block sizes beyond 4 GiB stay representable
    if writer.Write() != 1:
        raise OSError(f"{path}: vtkXMLPolyDataWriter failed")


def write_pvd(path: Path, entries: Iterable[tuple[float, str]]) -> None:
    """Write a ParaView collection file listing (time, relative file name) pairs."""
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for t, fname in entries:
        lines.append(f'    <DataSet timestep="{float(t)!r}" group="" part="0" file={quoteattr(fname)}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("\n".join(lines), encoding="utf-8")
    os.replace(tmp, path)


def export_case(snapshots: Sequence[Path], out_dir: Path, types: Sequence[int] | None,
                eos: EosParams | None, progress: Callable[[str], None] | None = None) -> Path:
    """Export every snapshot to OUT_DIR/snap_NNNNN.vtp and write OUT_DIR/particles.pvd."""
    out_dir.mkdir(parents=True, exist_ok=True)
    entries: list[tuple[float, str]] = []
    for k, path in enumerate(snapshots):
        snap = read_snapshot(path)
        if not snap.has("p") and snap.has("rho") and eos is None:
            raise ValueError(f"{path.name}: has no 'p' field; computing it from rho needs run.conf")
        idx = snapshot_index(path)
        fname = f"snap_{idx if idx is not None else k:05d}.vtp"
        write_vtp(out_dir / fname, snapshot_point_data(snap, types, eos))
        entries.append((snap.time, fname))
        if progress is not None:
            progress(f"{path.name} -> {fname} (t = {snap.time:g} s)")
    pvd = out_dir / PVD_NAME
    write_pvd(pvd, entries)
    return pvd

"""Reader and writer of the particle file / snapshot format WCFSNAP version 1 (docs/formats.md section 1)."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MAGIC = b"WCFSNAP\0"
VERSION = 1
HEADER = np.dtype(
    [
        ("magic", "S8"),
        ("version", "<u4"),
        ("ndim", "<u4"),
        ("n", "<u8"),
        ("n_fluid", "<u8"),
        ("n_boundary", "<u8"),
        ("n_inlet", "<u8"),
        ("n_outlet", "<u8"),
        ("time", "<f8"),
        ("step", "<u8"),
        ("file_bytes", "<u8"),
        ("nfields", "<u4"),
        ("reserved", "<u4"),
    ]
)
ENTRY = np.dtype([("name", "S16"), ("dtype", "<u4"), ("components", "<u4"), ("offset", "<u8")])
assert HEADER.itemsize == 88 and ENTRY.itemsize == 32

DTYPE_CODES = {1: np.dtype("<u1"), 2: np.dtype("<u4"), 3: np.dtype("<f4"), 4: np.dtype("<f8")}
#: dtype of each field of version 1 (formats.md section 1).
FIELD_DTYPES = {
    "id": np.dtype("<u4"),
    "type": np.dtype("<u1"),
    "x": np.dtype("<f8"),
    "z": np.dtype("<f8"),
    "vx": np.dtype("<f4"),
    "vz": np.dtype("<f4"),
    # f64 in particles.bin: the engine carries rho - rho0, and a float rho near 1000 would
    # quantise that by 6e-5 kg/m^3 at t = 0 (formats.md section 1; snapshots carry f32)
    "rho": np.dtype("<f8"),
    "p": np.dtype("<f4"),
    "gx": np.dtype("<f4"),
    "gz": np.dtype("<f4"),
}
_CODE_OF = {v: k for k, v in DTYPE_CODES.items()}


@dataclass
class Snapshot:
    """A particle file in memory: header values and the field arrays by name."""

    fields: dict[str, np.ndarray]
    time: float = 0.0
    step: int = 0

    @property
    def n(self) -> int:
        return int(self.fields["type"].size)

    def count(self, ptype: int) -> int:
        return int(np.count_nonzero(self.fields["type"] == ptype))


def _pad8(n: int) -> int:
    return (n + 7) // 8 * 8


def encode(snap: Snapshot) -> bytes:
    """Serialise ``snap`` (fields in the given order) to WCFSNAP bytes."""
    names = list(snap.fields)
    if "type" not in snap.fields:
        raise ValueError("a particle file needs the type field")
    n = snap.n
    arrays = []
    for name in names:
        if name not in FIELD_DTYPES:
            raise ValueError(f"unknown field {name!r}")
        a = np.ascontiguousarray(snap.fields[name], dtype=FIELD_DTYPES[name])
        if a.shape != (n,):
            raise ValueError(f"field {name!r} has shape {a.shape}, expected ({n},)")
        arrays.append(a)
    table = np.zeros(len(names), ENTRY)
    offset = HEADER.itemsize + ENTRY.itemsize * len(names)  # a multiple of 8
    for k, (name, a) in enumerate(zip(names, arrays)):
        table[k] = (name.encode("ascii"), _CODE_OF[a.dtype], 1, offset)
        offset += _pad8(a.nbytes)
    t = snap.fields["type"]
    header = np.zeros(1, HEADER)
    header[0] = (
        MAGIC, VERSION, 2, n,
        int(np.count_nonzero(t == 0)), int(np.count_nonzero(t == 1)),
        int(np.count_nonzero(t == 2)), int(np.count_nonzero(t == 3)),
        snap.time, snap.step, offset, len(names), 0,
    )
    out = [header.tobytes(), table.tobytes()]
    for a in arrays:
        b = a.tobytes()
        out.append(b + b"\0" * (_pad8(len(b)) - len(b)))
    data = b"".join(out)
    assert len(data) == offset
    return data


def write_snapshot(path: str | Path, snap: Snapshot) -> None:
    """Write ``snap`` to ``path`` (via a temporary name and a rename, so a present file is complete)."""
    p = Path(path)
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_bytes(encode(snap))
    os.replace(tmp, p)


def decode(data: bytes) -> Snapshot:
    """Parse WCFSNAP bytes, checking magic, version, sizes, offsets and the per-type counts."""
    if len(data) < HEADER.itemsize:
        raise ValueError("file shorter than the header")
    h = np.frombuffer(data, HEADER, count=1)[0]
    if bytes(h["magic"]).ljust(8, b"\0") != MAGIC:
        raise ValueError("bad magic (not a WCFSNAP file)")
    if int(h["version"]) != VERSION or int(h["ndim"]) != 2:
        raise ValueError(f"unsupported version {int(h['version'])} / ndim {int(h['ndim'])}")
    if int(h["file_bytes"]) != len(data):
        raise ValueError(f"file is {len(data)} bytes, header says {int(h['file_bytes'])} (truncated?)")
    n, nf = int(h["n"]), int(h["nfields"])
    end_table = HEADER.itemsize + nf * ENTRY.itemsize
    if end_table > len(data):
        raise ValueError("field table runs past the end of the file")
    table = np.frombuffer(data, ENTRY, count=nf, offset=HEADER.itemsize)
    fields: dict[str, np.ndarray] = {}
    for e in table:
        name = bytes(e["name"]).rstrip(b"\0").decode("ascii")
        code, comps, off = int(e["dtype"]), int(e["components"]), int(e["offset"])
        if code not in DTYPE_CODES or comps != 1 or off % 8:
            raise ValueError(f"bad field table entry for {name!r}")
        dt = DTYPE_CODES[code]
        if off + n * dt.itemsize > len(data):
            raise ValueError(f"field {name!r} runs past the end of the file")
        fields[name] = np.frombuffer(data, dt, count=n, offset=off).copy()
    snap = Snapshot(fields=fields, time=float(h["time"]), step=int(h["step"]))
    if "type" in fields:
        counts = [snap.count(k) for k in range(4)]
        stated = [int(h[k]) for k in ("n_fluid", "n_boundary", "n_inlet", "n_outlet")]
        if counts != stated or sum(stated) != n:
            raise ValueError(f"per-type counts {stated} do not match the type field {counts}")
    return snap


def read_snapshot(path: str | Path) -> Snapshot:
    """Read a WCFSNAP file."""
    return decode(Path(path).read_bytes())

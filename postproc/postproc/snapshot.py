"""Reader and writer of the particle / snapshot format ``WCFSNAP`` version 1.

The format is fixed in docs/formats.md section 1: a 88-byte header, a field table of
32-byte entries and structure-of-arrays data, all little-endian.  The reader maps the
file into memory and returns read-only numpy views; it validates everything the header
claims against the file before handing out a single array.
"""

from __future__ import annotations

import math
import mmap
import os
import re
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np

MAGIC = b"WCFSNAP\0"
VERSION = 1
HEADER_BYTES = 88
ENTRY_BYTES = 32
NAME_BYTES = 16

# header layout (docs/formats.md section 1): magic, version, ndim, n, n_fluid, n_boundary,
# n_inlet, n_outlet, time, step, file_bytes, nfields, reserved
_HEADER = struct.Struct("<8sIIQQQQQdQQII")
_ENTRY = struct.Struct("<16sIIQ")
assert _HEADER.size == HEADER_BYTES and _ENTRY.size == ENTRY_BYTES

#: dtype code -> numpy dtype (little-endian)
DTYPE_CODES: dict[int, np.dtype] = {
    1: np.dtype("u1"),
    2: np.dtype("<u4"),
    3: np.dtype("<f4"),
    4: np.dtype("<f8"),
}
_CODE_OF_DTYPE = {dt: code for code, dt in DTYPE_CODES.items()}

#: dtypes of the fields named in docs/formats.md
STANDARD_FIELDS: dict[str, np.dtype] = {
    "id": DTYPE_CODES[2],
    "type": DTYPE_CODES[1],
    "x": DTYPE_CODES[4],
    "z": DTYPE_CODES[4],
    "vx": DTYPE_CODES[3],
    "vz": DTYPE_CODES[3],
    "rho": DTYPE_CODES[3],
    "p": DTYPE_CODES[3],
    "gx": DTYPE_CODES[3],
    "gz": DTYPE_CODES[3],
}

#: other dtypes a standard field may have: gencase writes rho in float64 in particles.bin (the
#: engine carries rho - rho0 and starts it from there); snapshots carry float32.
ALTERNATE_DTYPES: dict[str, tuple[np.dtype, ...]] = {"rho": (DTYPE_CODES[4],)}

#: particle type codes
TYPE_CODES: dict[str, int] = {"fluid": 0, "boundary": 1, "inlet": 2, "outlet": 3}
TYPE_NAMES: tuple[str, ...] = ("fluid", "boundary", "inlet", "outlet")

_SNAP_RE = re.compile(r"^snap_(\d+)\.bin$")


class SnapshotError(ValueError):
    """A snapshot file is malformed; the message names the file and what is wrong."""


@dataclass(frozen=True)
class Counts:
    """Number of particles of each type."""

    fluid: int
    boundary: int
    inlet: int
    outlet: int

    @property
    def total(self) -> int:
        return self.fluid + self.boundary + self.inlet + self.outlet

    def as_tuple(self) -> tuple[int, int, int, int]:
        return (self.fluid, self.boundary, self.inlet, self.outlet)


@dataclass(frozen=True)
class Snapshot:
    """One particle state: header values and the fields as read-only arrays of length n."""

    path: Path | None
    time: float
    step: int
    n: int
    counts: Counts
    fields: dict[str, np.ndarray] = field(repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.fields[name]
        except KeyError:
            where = self.path.name if self.path is not None else "snapshot"
            raise KeyError(f"{where}: no field {name!r} (has {sorted(self.fields)})") from None

    def has(self, name: str) -> bool:
        return name in self.fields


def _pad8(nbytes: int) -> int:
    return (nbytes + 7) // 8 * 8


def read_snapshot(path: str | os.PathLike[str]) -> Snapshot:
    """Map a ``WCFSNAP`` v1 file and return its header and read-only field views.

    Raises :class:`SnapshotError` naming the file and the problem for a truncated file,
    a wrong magic/version/ndim, field table entries pointing outside the file, unknown
    dtype codes, misaligned or overlapping arrays, or inconsistent particle counts.
    """
    p = Path(path)
    name = p.name

    def fail(msg: str) -> SnapshotError:
        return SnapshotError(f"{name}: {msg}")

    try:
        actual = p.stat().st_size
    except OSError as e:
        raise SnapshotError(f"{name}: cannot open: {e.strerror}") from None
    if actual < HEADER_BYTES:
        raise fail(f"truncated: the header needs {HEADER_BYTES} bytes, file has {actual}")
    with open(p, "rb") as fh:
        buf: mmap.mmap | bytes = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)
    (magic, version, ndim, n, nf, nb, ni, no, time, step, file_bytes, nfields,
     reserved) = _HEADER.unpack_from(buf, 0)
    if magic != MAGIC:
        raise fail(f"wrong magic: expected {MAGIC!r}, found {magic!r} (not a WCFSNAP file)")
    if version != VERSION:
        raise fail(f"unsupported version {version} (this reader knows version {VERSION})")
    if ndim != 2:
        raise fail(f"ndim is {ndim}, expected 2")
    if file_bytes != actual:
        if actual < file_bytes:
            raise fail(f"truncated: header says {file_bytes} bytes, file has {actual}")
        raise fail(f"file has {actual} bytes, header says {file_bytes} (trailing data)")
    if reserved != 0:
        raise fail(f"reserved header word is {reserved}, expected 0")
    if not math.isfinite(time):
        raise fail(f"time is {time}, expected a finite number of seconds")
    if n > actual:  # as the engine: n particles need at least n bytes (a corrupt n is not believed)
        raise fail(f"n = {n} particles cannot fit in a file of {actual} bytes")
    counts = Counts(nf, nb, ni, no)
    if counts.total != n:
        raise fail(f"n = {n} but counts by type sum to {counts.total} "
                   f"(fluid {nf}, boundary {nb}, inlet {ni}, outlet {no})")
    if n > 0 and nfields == 0:
        raise fail(f"n = {n} particles but no field")
    table_end = HEADER_BYTES + nfields * ENTRY_BYTES
    if table_end > file_bytes:
        raise fail(f"field table of {nfields} entries ends at byte {table_end}, "
                   f"beyond the end of the file ({file_bytes} bytes)")

    fields: dict[str, np.ndarray] = {}
    prev_end = table_end
    for k in range(nfields):
        raw_name, code, comps, offset = _ENTRY.unpack_from(buf, HEADER_BYTES + k * ENTRY_BYTES)
        fname = _decode_name(raw_name, lambda m: fail(f"field table entry {k}: {m}"))
        where = f"field {k} ({fname!r})"
        if fname in fields:
            raise fail(f"{where}: duplicate field name")
        if code not in DTYPE_CODES:
            raise fail(f"{where}: unknown dtype code {code} (known: 1 u8, 2 u32, 3 f32, 4 f64)")
        dt = DTYPE_CODES[code]
        if fname in STANDARD_FIELDS and STANDARD_FIELDS[fname] != dt \
                and dt not in ALTERNATE_DTYPES.get(fname, ()):
            raise fail(f"{where}: dtype code {code} ({dt}), formats.md says "
                       f"{_CODE_OF_DTYPE[STANDARD_FIELDS[fname]]} ({STANDARD_FIELDS[fname]})")
        if comps != 1:
            raise fail(f"{where}: components = {comps}, version 1 allows only 1")
        if offset % 8 != 0:
            raise fail(f"{where}: offset {offset} is not a multiple of 8")
        if offset < prev_end:
            raise fail(f"{where}: offset {offset} overlaps the header/table or the "
                       f"previous array (which ends at byte {prev_end})")
        nbytes = n * comps * dt.itemsize
        if offset + nbytes > file_bytes:
            raise fail(f"{where}: array of {nbytes} bytes at offset {offset} ends at byte "
                       f"{offset + nbytes}, beyond the end of the file ({file_bytes} bytes)")
        arr = np.frombuffer(buf, dtype=dt, count=n * comps, offset=offset)
        fields[fname] = arr
        prev_end = offset + nbytes

    if "type" in fields:
        t = fields["type"]
        if n and int(t.max()) > 3:
            bad = int(np.flatnonzero(t > 3)[0])
            raise fail(f"particle {bad} has type {int(t[bad])}, expected 0..3")
        by_type = tuple(int(c) for c in np.bincount(t, minlength=4)[:4])
        if by_type != counts.as_tuple():
            raise fail(f"header counts (fluid, boundary, inlet, outlet) = {counts.as_tuple()} "
                       f"but the type field gives {by_type}")
    return Snapshot(path=p, time=float(time), step=int(step), n=int(n), counts=counts,
                    fields=fields)


def _decode_name(raw: bytes, fail) -> str:  # type: ignore[no-untyped-def]
    nul = raw.find(b"\0")
    body = raw if nul < 0 else raw[:nul]
    if nul >= 0 and raw[nul:].strip(b"\0"):
        raise fail(f"name {raw!r} has bytes after its terminating NUL")
    if not body:
        raise fail("empty field name")
    try:
        return body.decode("ascii")
    except UnicodeDecodeError:
        raise fail(f"field name {raw!r} is not ASCII") from None


def write_snapshot(
    path: str | os.PathLike[str],
    fields: Mapping[str, np.ndarray],
    *,
    time: float = 0.0,
    step: int = 0,
    counts: Counts | None = None,
    particle_file: bool = False,
) -> Path:
    """Write a ``WCFSNAP`` v1 file (for tests and tools), atomically (temp name + rename).

    Fields with a standard name (formats.md) are converted to its dtype; other fields keep
    their dtype, which must be u8, u32, f32 or f64.  ``particle_file``: the layout of gencase's
    ``particles.bin``, ``rho`` in float64 (the engine starts rho - rho0 from it).  Counts by type are taken from the
    ``type`` field when present; otherwise ``counts`` must be given.
    """
    p = Path(path)
    arrays: list[tuple[str, np.ndarray]] = []
    n: int | None = None
    for fname, values in fields.items():
        raw = fname.encode("ascii")
        if not 0 < len(raw) <= NAME_BYTES:
            raise ValueError(f"field name {fname!r} must be 1..{NAME_BYTES} ASCII bytes")
        dt = STANDARD_FIELDS.get(fname)
        a = np.asarray(values)
        if particle_file and fname == "rho":
            dt = DTYPE_CODES[4]
        if dt is None:
            dt = a.dtype.newbyteorder("<") if a.dtype.byteorder == ">" else a.dtype
            if dt not in _CODE_OF_DTYPE:
                raise ValueError(f"field {fname!r}: dtype {a.dtype} is not u8/u32/f32/f64")
        a = np.ascontiguousarray(a, dtype=dt).reshape(-1)
        if n is None:
            n = a.size
        elif a.size != n:
            raise ValueError(f"field {fname!r} has {a.size} values, expected {n}")
        arrays.append((fname, a))
    n = n or 0
    if counts is None:
        if "type" not in fields:
            raise ValueError("counts must be given when there is no 'type' field")
        c = np.bincount(np.asarray(fields["type"], dtype=np.int64), minlength=4)
        counts = Counts(*(int(v) for v in c[:4]))
    if counts.total != n:
        raise ValueError(f"counts sum to {counts.total}, fields have {n} particles")

    offset = HEADER_BYTES + ENTRY_BYTES * len(arrays)
    offset = _pad8(offset)
    table = bytearray()
    layout: list[tuple[int, np.ndarray]] = []
    for fname, a in arrays:
        table += _ENTRY.pack(fname.encode("ascii"), _CODE_OF_DTYPE[a.dtype], 1, offset)
        layout.append((offset, a))
        offset = _pad8(offset + a.nbytes)
    file_bytes = offset
    header = _HEADER.pack(MAGIC, VERSION, 2, n, *counts.as_tuple(), float(time), int(step),
                          file_bytes, len(arrays), 0)
    out = bytearray(file_bytes)
    out[:HEADER_BYTES] = header
    out[HEADER_BYTES:HEADER_BYTES + len(table)] = table
    for off, a in layout:
        out[off:off + a.nbytes] = a.tobytes()
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_bytes(bytes(out))
    os.replace(tmp, p)
    return p


def snapshot_index(path: Path) -> int | None:
    """Index N of a file named ``snap_NNNNN.bin``, else None."""
    m = _SNAP_RE.match(path.name)
    return int(m.group(1)) if m else None


def list_snapshots(case_dir: str | os.PathLike[str]) -> list[Path]:
    """Snapshots ``CASE_DIR/out/snap_NNNNN.bin`` sorted by index N (numerically)."""
    out = Path(case_dir) / "out"
    if not out.is_dir():
        raise FileNotFoundError(f"{out}: no such directory (has the engine run?)")
    found = [(idx, q) for q in out.iterdir()
             if (idx := snapshot_index(q)) is not None and q.is_file()]
    return [q for _, q in sorted(found)]

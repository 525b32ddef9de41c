"""Snapshot reader/writer (docs/formats.md section 1) and its error messages."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from postproc.snapshot import (Counts, SnapshotError, list_snapshots, read_snapshot,
                               write_snapshot)


def hand_made_file(path: Path) -> dict[str, np.ndarray]:
    """Build a 3-particle file byte by byte from formats.md (independent of write_snapshot)."""
    fields = {"id": np.array([7, 8, 9], "<u4"), "type": np.array([0, 1, 0], "u1"),
              "x": np.array([0.5, 1.5, 2.5], "<f8"), "rho": np.array([1000, 1001, 999], "<f4")}
    codes = {"id": 2, "type": 1, "x": 4, "rho": 3}
    table_end = 88 + 32 * len(fields)
    off = table_end
    table, data = b"", b""
    for name, a in fields.items():
        table += struct.pack("<16sIIQ", name.encode(), codes[name], 1, off)
        raw = a.tobytes() + b"\0" * (-a.nbytes % 8)
        data += raw
        off += len(raw)
    header = (b"WCFSNAP\0" + struct.pack("<II", 1, 2) + struct.pack("<5Q", 3, 2, 1, 0, 0)
              + struct.pack("<d", 1.25) + struct.pack("<QQ", 42, off) + struct.pack("<II", 4, 0))
    assert len(header) == 88
    path.write_bytes(header + table + data)
    return fields


def test_reads_hand_made_file(tmp_path: Path) -> None:
    f = tmp_path / "snap_00000.bin"
    fields = hand_made_file(f)
    s = read_snapshot(f)
    assert (s.time, s.step, s.n) == (1.25, 42, 3)
    assert s.counts == Counts(2, 1, 0, 0)
    assert list(s.fields) == ["id", "type", "x", "rho"]
    for name, a in fields.items():
        np.testing.assert_array_equal(s[name], a)
        assert s[name].dtype == a.dtype


def test_fields_are_read_only_views(tmp_path: Path) -> None:
    f = tmp_path / "a.bin"
    hand_made_file(f)
    s = read_snapshot(f)
    with pytest.raises(ValueError):
        s["x"][0] = 3.0
    assert not s["x"].flags.writeable


def test_write_then_read_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    n = 101  # odd: u8 and f32 arrays need padding to 8 bytes
    fields = {"id": np.arange(n), "type": rng.integers(0, 4, n), "x": rng.random(n),
              "z": rng.random(n), "vx": rng.random(n), "vz": rng.random(n), "rho": rng.random(n),
              "p": rng.random(n), "gx": rng.random(n), "gz": rng.random(n)}
    f = write_snapshot(tmp_path / "s.bin", fields, time=0.5, step=7)
    s = read_snapshot(f)
    assert s.n == n and s.time == 0.5 and s.step == 7
    assert s.counts.as_tuple() == tuple(np.bincount(fields["type"], minlength=4))
    expect = {"id": "<u4", "type": "u1", "x": "<f8", "z": "<f8"}
    for name, a in fields.items():
        assert s[name].dtype == np.dtype(expect.get(name, "<f4"))
        np.testing.assert_array_equal(s[name], a.astype(expect.get(name, "<f4")))
    raw = f.read_bytes()
    assert len(raw) == struct.unpack_from("<Q", raw, 72)[0]
    offsets = [struct.unpack_from("<Q", raw, 88 + 32 * k + 24)[0] for k in range(len(fields))]
    assert offsets[0] == 88 + 32 * len(fields)
    assert all(o % 8 == 0 for o in offsets)


def test_particle_file_keeps_density_in_double(tmp_path: Path) -> None:
    """particles.bin carries rho in float64 (formats.md: the engine starts rho - rho0 from it);
    the reader accepts it, and a float64 rho one micro-kg/m^3 above rho0 survives the round trip."""
    rho = np.array([1000.000001, 1000.5, 999.25])
    fields = {"type": np.zeros(3, np.uint8), "x": np.zeros(3), "rho": rho}
    s = read_snapshot(write_snapshot(tmp_path / "p.bin", fields, particle_file=True))
    assert s["rho"].dtype == np.float64
    np.testing.assert_array_equal(s["rho"], rho)
    assert s["rho"][0] - 1000.0 == pytest.approx(1e-6, rel=1e-6)
    # the default (snapshot) layout rounds it to float32, where the micro-step is lost
    s32 = read_snapshot(write_snapshot(tmp_path / "s.bin", fields))
    assert s32["rho"].dtype == np.float32 and s32["rho"][0] == np.float32(1000.0)


def _patch(path: Path, offset: int, fmt: str, value: object) -> None:
    raw = bytearray(path.read_bytes())
    struct.pack_into(fmt, raw, offset, value)
    path.write_bytes(bytes(raw))


@pytest.fixture
def good(tmp_path: Path) -> Path:
    f = tmp_path / "snap_00003.bin"
    hand_made_file(f)
    return f


def test_truncated_file_message(good: Path) -> None:
    raw = good.read_bytes()
    good.write_bytes(raw[:150])
    with pytest.raises(SnapshotError,
                       match=rf"^snap_00003\.bin: truncated: header says {len(raw)} bytes, file has 150$"):
        read_snapshot(good)


def test_shorter_than_header(good: Path) -> None:
    good.write_bytes(good.read_bytes()[:40])
    with pytest.raises(SnapshotError, match=r"snap_00003\.bin: truncated: the header needs 88 bytes, file has 40"):
        read_snapshot(good)


def test_trailing_bytes(good: Path) -> None:
    good.write_bytes(good.read_bytes() + b"\0" * 8)
    with pytest.raises(SnapshotError, match="trailing data"):
        read_snapshot(good)


@pytest.mark.parametrize("offset, fmt, value, message", [
    (0, "<8s", b"WCFSNAQ\0", r"wrong magic"),
    (8, "<I", 2, r"unsupported version 2 \(this reader knows version 1\)"),
    (12, "<I", 3, r"ndim is 3, expected 2"),
    (16, "<Q", 4, r"n = 4 but counts by type sum to 3"),
    (24, "<Q", 3, r"n = 3 but counts by type sum to 4"),
    (84, "<I", 1, r"reserved header word is 1"),
    (80, "<I", 400, r"field table of 400 entries ends at byte"),
    (88 + 32 * 0 + 16, "<I", 9, r"field 0 \('id'\): unknown dtype code 9"),
    (88 + 32 * 2 + 16, "<I", 3, r"field 2 \('x'\): dtype code 3 \(float32\), formats.md says 4"),
    (88 + 32 * 1 + 20, "<I", 2, r"field 1 \('type'\): components = 2"),
    (88 + 32 * 2 + 24, "<Q", 228, r"field 2 \('x'\): offset 228 is not a multiple of 8"),
    (88 + 32 * 3 + 24, "<Q", 4000, r"field 3 \('rho'\): array of 12 bytes at offset 4000 ends at byte 4012, beyond the end"),
    (88 + 32 * 2 + 24, "<Q", 224, r"field 2 \('x'\): offset 224 overlaps"),
    (88 + 32 * 1, "<16s", b"id", r"field 1 \('id'\): duplicate field name"),
    (88 + 32 * 1, "<16s", b"ty\0pe", r"field table entry 1: name .* bytes after its terminating NUL"),
    (88 + 32 * 1, "<16s", b"", r"field table entry 1: empty field name"),
])
def test_corrupt_header_or_table(good: Path, offset: int, fmt: str, value: object, message: str) -> None:
    _patch(good, offset, fmt, value)
    with pytest.raises(SnapshotError, match=r"^snap_00003\.bin: " + message):
        read_snapshot(good)


def test_type_field_must_match_counts(good: Path) -> None:
    _patch(good, 24, "<Q", 1)  # fluid 1, boundary 2: sums to n but type field says (2, 1)
    _patch(good, 32, "<Q", 2)
    with pytest.raises(SnapshotError, match=r"header counts .* = \(1, 2, 0, 0\) but the type field gives \(2, 1, 0, 0\)"):
        read_snapshot(good)


def test_type_code_out_of_range(tmp_path: Path) -> None:
    f = write_snapshot(tmp_path / "t.bin", {"type": np.array([0, 1], np.uint8)}, counts=Counts(1, 1, 0, 0))
    raw = bytearray(f.read_bytes())
    off = struct.unpack_from("<Q", raw, 88 + 24)[0]
    raw[off + 1] = 5
    f.write_bytes(bytes(raw))
    with pytest.raises(SnapshotError, match=r"particle 1 has type 5, expected 0..3"):
        read_snapshot(f)


def test_missing_file_names_it(tmp_path: Path) -> None:
    with pytest.raises(SnapshotError, match=r"nope\.bin: cannot open"):
        read_snapshot(tmp_path / "nope.bin")


def test_writer_rejects_inconsistent_input(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="has 2 values, expected 3"):
        write_snapshot(tmp_path / "a.bin", {"x": np.zeros(3), "z": np.zeros(2)}, counts=Counts(3, 0, 0, 0))
    with pytest.raises(ValueError, match="counts must be given"):
        write_snapshot(tmp_path / "a.bin", {"x": np.zeros(3)})
    with pytest.raises(ValueError, match="dtype int16"):
        write_snapshot(tmp_path / "a.bin", {"q": np.zeros(3, np.int16)}, counts=Counts(3, 0, 0, 0))


def test_list_snapshots_sorted_by_index(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    for idx in (10, 2, 0, 100000):
        write_snapshot(out / f"snap_{idx:05d}.bin", {"type": np.zeros(1, np.uint8)})
    (out / "snap_00001.bin.tmp").write_bytes(b"partial")  # engine's temporary name: ignored
    (out / "run.log").write_text("log")
    assert [p.name for p in list_snapshots(tmp_path)] == [
        "snap_00000.bin", "snap_00002.bin", "snap_00010.bin", "snap_100000.bin"]


def test_list_snapshots_without_out_dir(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="no such directory"):
        list_snapshots(tmp_path)

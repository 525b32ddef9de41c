"""Fuzz targets of the Python readers (docs/fuzzing.md), shared by the atheris runner
(tests/fuzz/run_atheris.py) and the regression replay (tests/fuzz/test_fuzz_regressions.py).

Each ``check_<target>(data)`` feeds one input to one reader and returns ``"accepted"`` or
``"rejected"``. A reader must reject bad input with its documented error type (CaseError,
CurrentProfileError, SnapshotError, RunConfError); input it accepts must satisfy the invariants of
docs/formats.md (finite values, consistent counts and sizes). A violated invariant raises
:class:`InvariantViolation`; any other exception (OverflowError, IndexError, ...) is a bug too and
propagates.
"""
from __future__ import annotations

import math
import os
import re
import sys
import tempfile
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[2]
for _pkg in ("gencase", "postproc"):
    if str(ROOT / _pkg) not in sys.path:
        sys.path.insert(0, str(ROOT / _pkg))

import numpy as np  # noqa: E402

from gencase.errors import CaseError  # noqa: E402
from gencase.resolve import Resolved, resolve  # noqa: E402
from gencase.theory.currents import CurrentProfileError, read_current_csv, validate_table  # noqa: E402
from gencase.xmlcase import load_case  # noqa: E402
from postproc.runconf import EosParams, KernelParams, RunConfError, read_run_conf  # noqa: E402
from postproc.snapshot import STANDARD_FIELDS, SnapshotError, read_snapshot  # noqa: E402

ACCEPTED, REJECTED = "accepted", "rejected"

#: a number as the engine's readers accept it (strtod, decimal, finite)
NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


class InvariantViolation(AssertionError):
    """Nonsense accepted: the reader returned, but the result breaks a documented invariant."""


def require(cond: bool, what: str) -> None:
    if not cond:
        raise InvariantViolation(what)


def _scratch_dir() -> Path:
    """A per-process scratch folder, in memory (/dev/shm) when there is one: a disk-backed /tmp
    makes file-based targets tens of times slower. Under $WCF_FUZZ_SCRATCH when set (scripts/fuzz
    sets it and removes it afterwards: libFuzzer ends the process without running atexit)."""
    base = os.environ.get("WCF_FUZZ_SCRATCH")
    if base:
        Path(base).mkdir(parents=True, exist_ok=True)
    elif os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK):
        base = "/dev/shm"
    return Path(tempfile.mkdtemp(prefix="wcf-fuzz-", dir=base))


_SCRATCH: Path | None = None


def scratch() -> Path:
    global _SCRATCH
    if _SCRATCH is None:
        _SCRATCH = _scratch_dir()
        # a valid current table next to the case file, for <current kind="table" file="prof.csv">
        (_SCRATCH / "prof.csv").write_text("z,U\n-1.0,0.0\n-0.5,0.1\n0.0,0.2\n")
    return _SCRATCH


def cleanup() -> None:
    """Remove the scratch folder (the runner calls it at exit)."""
    global _SCRATCH
    if _SCRATCH is not None:
        for p in _SCRATCH.iterdir():
            p.unlink()
        _SCRATCH.rmdir()
        _SCRATCH = None


def _finite(*values: float) -> bool:
    return all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)


# ---------------------------------------------------------------- gencase: case XML + resolve
def check_case_xml(data: bytes) -> str:
    """gencase.xmlcase.load_case (size cap, UTF-8, no DTD/entities, XSD) and gencase.resolve."""
    path = scratch() / "case.xml"
    path.write_bytes(data)
    try:
        r = resolve(load_case(path))
    except CaseError as e:
        require(str(path) in str(e) or "--set" in str(e), f"CaseError does not name the file: {e}")
        return REJECTED
    _check_resolved(r)
    return ACCEPTED


def _check_resolved(r: Resolved) -> None:
    cfg = r.config
    p, g = cfg.particles, cfg.geometry
    require(_finite(r.c0, r.h, r.surface, r.still_water_level, r.mass, r.rho_min, r.rho_max,
                    r.absorption_strip, r.absorption_tau, r.outlet_strip_end,
                    r.outlet_absorption_tau, *r.domain), "resolve: non-finite derived value")
    require(r.c0 > 0 and r.h > 0 and r.mass > 0 and p.dp > 0, "resolve: non-positive c0/h/mass/dp")
    require(r.domain[0] < r.domain[1] and r.domain[2] < r.domain[3], "resolve: empty domain box")
    require(1 <= r.n_layers <= 1000 and r.nx_fluid >= 1 and r.nz_fluid >= 1 and r.nx_tank >= 1,
            "resolve: layer/cell counts")
    require(0 < r.n_particles_estimate <= 5_000_000, "resolve: particle estimate out of bounds")
    require(0 < r.rho_min < cfg.constants.rho0 < r.rho_max, "resolve: density window")
    require(abs(r.nx_tank * p.dp - g.length) <= 1e-6 * max(1.0, g.length) * max(1, r.nx_tank),
            "resolve: length is not nx_tank dp")
    require(0 < cfg.run.dt_out <= cfg.run.t_end, "resolve: run control")
    if r.damping_x0 is not None:
        require(r.damping_x1 is not None and _finite(r.damping_x0, r.damping_x1)
                and r.damping_x0 < r.damping_x1, "resolve: damping zone")
    for gauge in cfg.gauges:
        require(_finite(gauge.x) and 0 <= gauge.x <= g.length, "resolve: gauge x")
    cur = cfg.current
    if cur.kind == "table":
        require(len(cur.table_z) == len(cur.table_u) >= 2 and _finite(*cur.table_z, *cur.table_u),
                "resolve: table current")
        require(all(a < b for a, b in zip(cur.table_z, cur.table_z[1:])), "resolve: table z order")


# ---------------------------------------------------------------- gencase: current CSV
def check_current_csv(data: bytes) -> str:
    """gencase.theory.currents.read_current_csv and validate_table (depth 1 m)."""
    path = scratch() / "current.csv"
    path.write_bytes(data)
    try:
        zs, us = read_current_csv(path)
    except CurrentProfileError as e:
        require(str(path) in str(e), f"CurrentProfileError does not name the file: {e}")
        return REJECTED
    require(len(zs) == len(us), "csv: column lengths differ")
    require(_finite(*zs, *us), "csv: non-finite value accepted")
    require(all(a < b for a, b in zip(zs, zs[1:])), "csv: z not strictly increasing")
    try:
        z, u = validate_table(zs, us, 1.0, source=str(path))
    except CurrentProfileError:
        return REJECTED
    require(z[0] == -1.0 and z[-1] == 0.0 and len(z) >= 2, "csv: table does not span [-d, 0]")
    return ACCEPTED


# ---------------------------------------------------------------- postproc: snapshot
def check_snapshot(data: bytes) -> str:
    """postproc.snapshot.read_snapshot (WCFSNAP v1, formats.md section 1)."""
    path = scratch() / "snap.bin"
    path.write_bytes(data)
    try:
        s = read_snapshot(path)
    except SnapshotError as e:
        require(path.name in str(e), f"SnapshotError does not name the file: {e}")
        return REJECTED
    require(len(data) >= 88 and s.n == int.from_bytes(data[16:24], "little"), "snapshot: n")
    require(math.isfinite(s.time), f"snapshot: non-finite time {s.time} accepted")
    require(s.counts.total == s.n and min(s.counts.as_tuple()) >= 0, "snapshot: counts")
    for name, arr in s.fields.items():
        require(arr.ndim == 1 and arr.size == s.n, f"snapshot: field {name} has {arr.size} values")
        if name in STANDARD_FIELDS:
            require(arr.dtype == STANDARD_FIELDS[name], f"snapshot: field {name} dtype {arr.dtype}")
    if "type" in s.fields:
        t = s.fields["type"]
        require(s.n == 0 or int(t.max()) <= 3, "snapshot: type > 3")
        require(tuple(int(c) for c in np.bincount(t, minlength=4)[:4]) == s.counts.as_tuple(),
                "snapshot: type counts")
    return ACCEPTED


# ---------------------------------------------------------------- postproc: run.conf
def check_runconf(data: bytes) -> str:
    """postproc.runconf.read_run_conf and the typed getters postproc uses."""
    path = scratch() / "run.conf"
    path.write_bytes(data)
    try:
        conf = read_run_conf(path)
    except RunConfError:
        return REJECTED
    for key, (value, line) in conf.entries.items():
        require(bool(key) and "=" not in key and "#" not in key and "#" not in value,
                f"runconf: key {key!r} / value {value!r}")
        require(key == key.strip() and value == value.strip(), "runconf: untrimmed key/value")
        require(1 <= line <= data.count(b"\n") + 1, "runconf: line number beyond the file")
        raw_line = data.split(b"\n")[line - 1].decode("utf-8")
        require(key in raw_line, f"runconf: key {key!r} is not on its line {line}")
        try:
            v = conf.get_float(key)
        except RunConfError:
            continue
        require(math.isfinite(v), f"runconf: {key} = {v} is not finite")
        require(NUMBER.fullmatch(value) is not None,
                f"runconf: {key} = {value!r} accepted as {v}, but the engine rejects it")
    outcome = ACCEPTED
    for build in (EosParams.from_conf, KernelParams.from_conf):
        try:
            params = build(conf)
        except RunConfError:
            outcome = REJECTED
            continue
        values = [getattr(params, f) for f in params.__dataclass_fields__ if f != "eos"]
        require(_finite(*values), f"runconf: {type(params).__name__} has a non-finite value")
    return outcome


TARGETS: dict[str, Callable[[bytes], str]] = {
    "case_xml": check_case_xml,
    "current_csv": check_current_csv,
    "snapshot_py": check_snapshot,
    "runconf_py": check_runconf,
}

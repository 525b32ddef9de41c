"""Reader of the engine's in-run probes ``CASE_DIR/out/probes.csv`` (docs/formats.md section 3).

Header ``time`` then per probe ``NAME_eta`` or ``NAME_u,NAME_w``; one row per probe time; ``nan`` where a
probe is dry. :func:`read_probes_csv` returns a DataFrame in the column convention of postproc's gauge
CSVs (``time``, ``eta:NAME``, ``u:NAME``, ``w:NAME``), so probe and snapshot gauges compare column by
column. Errors name the file and line.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pandas as pd

#: where the engine writes the probe series, relative to the case directory
PROBES_CSV = Path("out") / "probes.csv"


class ProbesError(ValueError):
    """A malformed probes.csv (the message names the file and line)."""


def probe_columns(header: list[str], where: str) -> list[str]:
    """Gauge-CSV column names for the probe columns of a probes.csv header (after ``time``)."""
    if not header or header[0] != "time":
        raise ProbesError(f"{where}:1: expected the first column 'time', got {header[:1]}")
    out: list[str] = []
    cols = header[1:]
    i = 0
    while i < len(cols):
        c = cols[i]
        if c.endswith("_eta") and len(c) > 4:
            out.append(f"eta:{c[:-4]}")
            i += 1
        elif c.endswith("_u") and len(c) > 2 and i + 1 < len(cols) and cols[i + 1] == c[:-2] + "_w":
            out += [f"u:{c[:-2]}", f"w:{c[:-2]}"]
            i += 2
        else:
            raise ProbesError(f"{where}:1: column {i + 2} {c!r}: expected NAME_eta or NAME_u followed by NAME_w")
    if len(set(out)) != len(out):
        raise ProbesError(f"{where}:1: a probe is listed twice")
    return out


def read_probes_csv(path: str | os.PathLike[str]) -> pd.DataFrame:
    """out/probes.csv as a DataFrame (time, eta:NAME | u:NAME, w:NAME ...); ProbesError when malformed,
    FileNotFoundError when absent."""
    p = Path(path)
    text = p.read_text(encoding="utf-8")
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if not lines:
        raise ProbesError(f"{p}:1: empty file (expected a header line)")
    names = ["time"] + probe_columns(lines[0].split(","), str(p))
    rows = np.empty((len(lines) - 1, len(names)))
    for k, line in enumerate(lines[1:], 2):
        fields = line.split(",")
        if len(fields) != len(names):
            raise ProbesError(f"{p}:{k}: expected {len(names)} values, got {len(fields)}")
        try:
            values = [float(v) for v in fields]
        except ValueError:
            raise ProbesError(f"{p}:{k}: expected numbers (or nan)") from None
        if not math.isfinite(values[0]) or any(math.isinf(v) for v in values):
            raise ProbesError(f"{p}:{k}: time must be finite, values finite or nan")
        rows[k - 2] = values
    if len(rows) > 1 and not np.all(np.diff(rows[:, 0]) > 0):
        k = int(np.argmax(~(np.diff(rows[:, 0]) > 0))) + 3
        raise ProbesError(f"{p}:{k}: times must increase")
    return pd.DataFrame(rows, columns=names)


def case_probes(case_dir: str | os.PathLike[str]) -> pd.DataFrame | None:
    """read_probes_csv of CASE_DIR/out/probes.csv, or None when the case has none."""
    path = Path(case_dir) / PROBES_CSV
    return read_probes_csv(path) if path.exists() else None

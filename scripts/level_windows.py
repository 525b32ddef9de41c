#!/usr/bin/env python3
"""Mean water level along the flume by time window, from a gauge CSV of `postproc gauges`
(columns time, eta:NAME, ...): one row per surface gauge, one column per window, in mm.

  scripts/level_windows.py GAUGES.csv [--windows 1-5,5-10,10-15,15-22.6]

Used for the level tilt under a current (docs/validation.md, "The mean level along the flume
under a sheared current").
"""
from __future__ import annotations

import argparse
import sys
from typing import Sequence

import pandas as pd


def parse_windows(text: str) -> list[tuple[float, float]]:
    """'1-5,5-10' -> [(1, 5), (5, 10)]: windows [a, b) in seconds."""
    out = []
    for part in text.split(","):
        a, b = (float(v) for v in part.split("-"))
        if not b > a:
            raise ValueError(f"window {part!r}: the end must be after the start")
        out.append((a, b))
    return out


def window_means_mm(df: pd.DataFrame, windows: Sequence[tuple[float, float]]) -> pd.DataFrame:
    """Mean of every eta column over each window [a, b), in mm; rows: the gauges."""
    cols = [c for c in df.columns if c.startswith("eta:")]
    rows = {c[4:]: [1000.0 * df.loc[(df.time >= a) & (df.time < b), c].mean() for a, b in windows]
            for c in cols}
    return pd.DataFrame.from_dict(rows, orient="index", columns=[f"{a:g}-{b:g} s" for a, b in windows])


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("csv", help="gauge CSV of postproc gauges")
    p.add_argument("--windows", default="1-5,5-10,10-15,15-22.6", help="time windows a-b [s], comma-separated")
    a = p.parse_args(argv)
    try:
        table = window_means_mm(pd.read_csv(a.csv), parse_windows(a.windows))
    except (OSError, ValueError, KeyError) as e:
        print(f"level_windows: error: {a.csv}: {e}", file=sys.stderr)
        return 2
    print(table.to_string(float_format=lambda v: f"{v:+.2f}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())

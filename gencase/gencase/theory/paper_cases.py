"""The reference paper's 12 test cases (Tables 1 and 5) as WaveSpec/CurrentSpec, read from
/work/shared/reference/paper_cases.csv (or a given path). Focused groups: x_f = 5.5 m, t_f = 16 s
(Section 4.2); JONSWAP gamma = 3.3; power law n = 1/3."""
from __future__ import annotations

import csv
import pathlib
from dataclasses import dataclass

from .spec import CurrentSpec, WaveSpec

DEFAULT_CSV = pathlib.Path("/work/shared/reference/paper_cases.csv")


@dataclass(frozen=True)
class PaperCase:
    test: str
    name: str
    wave: WaveSpec
    current: CurrentSpec
    depth: float
    domain: float
    damping: float | None
    duration: float
    dp: float


def load_paper_cases(path: pathlib.Path | str = DEFAULT_CSV) -> list[PaperCase]:
    """Parse the cases CSV ('#' comment lines skipped)."""
    p = pathlib.Path(path)
    lines = [ln for ln in p.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    out: list[PaperCase] = []
    for lineno, row in enumerate(csv.DictReader(lines), start=2):
        wk = row["wave"]
        if wk == "stokes2":
            wave = WaveSpec(kind="regular", order=2, height=float(row["height_m"]), period=float(row["period_s"]))
        elif wk == "jonswap":
            wave = WaveSpec(kind="irregular", hs=float(row["height_m"]), tp=float(row["period_s"]), gamma=3.3)
        elif wk == "focused":
            wave = WaveSpec(kind="focused", focus_amplitude=float(row["height_m"]), tp=float(row["period_s"]),
                            gamma=3.3, x_focus=5.5, t_focus=16.0)
        elif wk == "none":
            wave = WaveSpec()
        else:
            raise ValueError(f"{p}: row {lineno}: unknown wave {wk!r}")
        ck = row["current"]
        us = float(row["Us_mps"] or 0.0)
        if ck == "none":
            cur = CurrentSpec()
        elif ck in ("uniform", "linear"):
            cur = CurrentSpec(kind=ck, surface_velocity=us)  # type: ignore[arg-type]
        elif ck.startswith("power_"):
            num, den = ck.split("_", 1)[1].split("/")
            cur = CurrentSpec(kind="power", surface_velocity=us, exponent=float(num) / float(den))
        else:
            raise ValueError(f"{p}: row {lineno}: unknown current {ck!r}")
        out.append(PaperCase(test=row["test"], name=row["name"], wave=wave, current=cur,
                             depth=float(row["depth_m"]), domain=float(row["domain_m"]),
                             damping=float(row["damping_m"]) if row["damping_m"] else None,
                             duration=float(row["duration_s"]), dp=float(row["dp_m"])))
    return out

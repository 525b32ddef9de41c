"""RMSE of u and w at the velocity gauge (x_f, z = 2/3 d) over eta's window [t_f - 2 T_p, t_f + 2 T_p]
(postproc.rmse.rmse_series: over max |theory| in the window) of every point folder found under the
given roots, from its compare/vel_series.csv and case.json: the time-series measure that
`postproc compare` writes as rmse_vx_gauge / rmse_vz_gauge since 2026-12-24, for runs made before it.
    usage: python3 gauge_rmse.py ROOT [ROOT ...] > gauge_rmse.csv
"""
from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import pandas as pd

from postproc.rmse import rmse_series


def gauge_rmse(point: Path) -> tuple[float, float]:
    doc = json.loads((point / "case.json").read_text(encoding="utf-8"))
    tf, tp = float(doc["waves"]["t_focus"]), float(doc["waves"]["tp"])
    v = pd.read_csv(point / "compare" / "vel_series.csv")
    w = v[(v["time"] >= tf - 2 * tp - 1e-9) & (v["time"] <= tf + 2 * tp + 1e-9)]
    return rmse_series(w["u"], w["u_theory"]), rmse_series(w["w"], w["w_theory"])


def main(roots: list[str]) -> None:
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(["folder", "point", "rmse_u_gauge", "rmse_w_gauge", "rmse_u_profile", "rmse_w_profile"])
    for root in roots:
        for vs in sorted(Path(root).rglob("compare/vel_series.csv")):
            point = vs.parent.parent
            u, w = gauge_rmse(point)
            prof = {r["quantity"]: r["this_code"] for r in csv.DictReader(open(point / "compare" / "rmse.csv"))}
            out.writerow([str(point.parent), point.name, f"{u:.5g}", f"{w:.5g}", prof.get("rmse_vx", ""),
                          prof.get("rmse_vz", "")])


if __name__ == "__main__":
    main(sys.argv[1:])

"""Merge the six device calls' tradeoff CSVs (unpacked under ARCHIVES/<call><a|b|c>/tradeoff/) into
one CSV per case here, with the call each row came from, plus rmse_level_removed.csv (postproc
compare's Eq. 33 less the window's mean level, from each point's compare/rmse.csv); print the
recommendation (scripts/tradeoff.py recommend: cheapest within 10 % of the best mean RMSE) at
dp 0.05 with particles x steps as the cost (the runs shared the card, so wall times do not compare).
    usage: python3 merge.py ARCHIVES
"""
from __future__ import annotations

import csv
import glob
import importlib.util
import sys
from pathlib import Path

here = Path(__file__).resolve().parent
spec = importlib.util.spec_from_file_location("tradeoff", here.parents[3] / "scripts" / "tradeoff.py")
tr = importlib.util.module_from_spec(spec)
sys.modules["tradeoff"] = tr
spec.loader.exec_module(tr)


def main(archives: Path) -> None:
    by: dict[str, list[dict]] = {"test03": [], "test12": []}
    level: list[dict] = []
    seen: set[tuple[str, str]] = set()
    header: list[str] = []
    for f in sorted(glob.glob(str(archives / "*" / "tradeoff" / "csv" / "*.csv"))):
        call = Path(f).parts[-4][0]
        for r in csv.DictReader(open(f, newline="")):
            header = list(r)
            key = (r["case"], r["point"])
            if key in seen:  # the exact inlet of test 12 ran twice (calls 2 and 4): identical
                print(f"repeat in call {call}: {key[0]} {key[1]} rmse_eta {r['rmse_eta']}")
                continue
            seen.add(key)
            by[r["case"]].append({**r, "call": call})
            rm = archives / Path(f).parts[-4] / "tradeoff" / f"{r['case']}_{r['point']}" / "compare" / "rmse.csv"
            for q in csv.DictReader(open(rm, newline="")):
                if q["quantity"] == "rmse_eta_level_removed":
                    level.append({"case": r["case"], "point": r["point"], "call": call,
                                  "rmse_eta_level_removed": q["this_code"]})
    for case, rows in by.items():
        with open(here / f"{case}.csv", "w", newline="") as fo:
            w = csv.DictWriter(fo, fieldnames=header + ["call"])
            w.writeheader()
            w.writerows(rows)
        rows = tr.with_particle_steps(rows)
        at05 = [r for r in rows if r["dp"] == "0.05"]
        rec = tr.recommend(at05, cost="particle_steps")
        best = min(float(r["rmse_mean"]) for r in at05)
        print(f"{case}: dp 0.05, best mean RMSE {best:.4f}; recommended {rec['point']} "
              f"(mean {float(rec['rmse_mean']):.4f}, {float(rec['particle_steps']):.3g} particle-steps)")
        for r in sorted(rows, key=lambda r: float(r["rmse_mean"])):
            print(f"  {r['point']:58s} mean {float(r['rmse_mean']):.4f} eta {float(r['rmse_eta']):.4f} "
                  f"u {float(r['rmse_u']):.4f} w {float(r['rmse_w']):.4f} work {float(r['particle_steps']):.3g}")
    with open(here / "rmse_level_removed.csv", "w", newline="") as fo:
        w = csv.DictWriter(fo, fieldnames=["case", "point", "call", "rmse_eta_level_removed"])
        w.writeheader()
        w.writerows(level)


if __name__ == "__main__":
    main(Path(sys.argv[1]))

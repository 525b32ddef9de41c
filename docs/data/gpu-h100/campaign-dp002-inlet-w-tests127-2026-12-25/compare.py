"""Tests 1, 2, 7 at dp 0.02 with the inlet's w from continuity (this folder, 22.1 s) against their last runs
with w = 0 (../campaign-dp002-2026-12-14-s16/, the paper cases' `zero`, engine 625ac54, 22.5 s): every quantity
the two rmse.csv files share, continuity / zero and the ratio. Run from this folder: python3 compare.py"""
import csv
from pathlib import Path

here = Path(__file__).resolve().parent
zero_dir = here.parent / "campaign-dp002-2026-12-14-s16"
CASES = ("test01_regular_wave", "test02_irregular_wave", "test07_focused_uniform_following")


def rmse(path: Path) -> dict[str, float]:
    with open(path, newline="") as f:
        return {r["quantity"]: float(r["this_code"]) for r in csv.DictReader(f)}


print("case, quantity, continuity, zero, continuity/zero")
for case in CASES:
    c = rmse(here / f"{case}-rmse.csv")
    z = rmse(zero_dir / case / "rmse.csv")
    for q in c:
        if q in z:
            print(f"{case}, {q}, {c[q]:.4f}, {z[q]:.4f}, {c[q] / z[q]:.2f}")
        else:
            print(f"{case}, {q}, {c[q]:.4f}, -, -")

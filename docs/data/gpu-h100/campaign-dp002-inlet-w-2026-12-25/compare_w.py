"""The inlet buffer's w, continuity against zero, on the paper's focused-wave-on-current cases at
dp 0.02 (one H100, 2026-12-25): per case and quantity, both values, the paper's, and continuity /
zero - 1. Run from this folder: python3 compare_w.py"""
import csv
from pathlib import Path

here = Path(__file__).resolve().parent
QUANTITIES = ("rmse_eta", "rmse_eta_level_removed", "rmse_vx", "rmse_vz", "rmse_vx_gauge", "rmse_vz_gauge")


def load(rule: str) -> dict[tuple[str, str], tuple[float, str]]:
    with open(here / rule / "summary.csv", newline="") as f:
        return {(r["case"], r["quantity"]): (float(r["this_code"]), r["paper"]) for r in csv.DictReader(f)
                if r["quantity"] in QUANTITIES}


cont, zero = load("continuity"), load("zero")
print("case                              quantity                continuity  zero     paper   cont/zero-1")
for case in sorted({c for c, _ in cont}):
    for q in QUANTITIES:
        if (case, q) not in cont:
            continue
        c, paper = cont[(case, q)]
        z = zero.get((case, q))
        rel = f"{c / z[0] - 1:+.0%}" if z else ""
        print(f"{case:33s} {q:23s} {c:.4f}      {z[0] if z else float('nan'):.4f}   {paper or '':7s} {rel}")

"""The inlet's w from continuity at dp 0.02 after the fix of 94f98b0 (the inlet's inactive particles move with w;
this folder, NVIDIA H200, 22.1 s) against the same points before it (continuity, engine of 3e870de/761aac7, H100)
and with the paper's w = 0 (H100). Per case: RMSE eta, eta without the level, the profiles' u and w (the paper's
Eqs. 33-35) and the velocity gauge's u and w over time, after / before / zero and after/zero - 1.
Run from this folder: python3 compare.py"""
import csv
from pathlib import Path

here = Path(__file__).resolve().parent
data = here.parent.parent
h100 = data / "gpu-h100"
trade = data / "tradeoff"
Q = ("rmse_eta", "rmse_eta_level_removed", "rmse_vx", "rmse_vz", "rmse_vx_gauge", "rmse_vz_gauge")
TRADE_Q = {"rmse_eta": "rmse_eta", "rmse_vx": "rmse_u", "rmse_vz": "rmse_w",
           "rmse_vx_gauge": "rmse_u_gauge", "rmse_vz_gauge": "rmse_w_gauge"}


def rmse_csv(path: Path) -> dict[str, float]:
    with open(path, newline="") as f:
        return {r["quantity"]: float(r["this_code"]) for r in csv.DictReader(f)}


def summary(path: Path) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            out.setdefault(r["case"], {})[r["quantity"]] = float(r["this_code"])
    return out


def trade_row(path: Path, point: str) -> dict[str, float]:
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["point"] == point:
                return {q: float(r[c]) for q, c in TRADE_Q.items() if r.get(c)}
    raise KeyError(f"{path}: no point {point}")


def gauge_rows(path: Path) -> dict[str, dict[str, float]]:
    with open(path, newline="") as f:
        return {r["point"]: {"rmse_vx_gauge": float(r["rmse_u_gauge"]), "rmse_vz_gauge": float(r["rmse_w_gauge"])}
                for r in csv.DictReader(f)}


after = summary(here / "campaign-summary.csv")
before = summary(h100 / "campaign-dp002-inlet-w-2026-12-25" / "continuity" / "summary.csv")
zero = summary(h100 / "campaign-dp002-inlet-w-2026-12-25" / "zero" / "summary.csv")
t07 = "test07_focused_uniform_following"
before[t07] = rmse_csv(h100 / "campaign-dp002-inlet-w-tests127-2026-12-25" / f"{t07}-rmse.csv")
zero[t07] = rmse_csv(h100 / "campaign-dp002-2026-12-14-s16" / t07 / "rmse.csv")

cont_pt = "dp0.02_c109.6_morris_h3_damp11_cfl0.2_wcontinuity_te22.1"
cont_dir = trade / "gpu-h100-2026-12-24-continuity"
gauges = gauge_rows(cont_dir / "gauge_rmse.csv")
for case in ("test03", "test12"):
    after[case] = trade_row(here / f"trade-{case}.csv", cont_pt)
    before[case] = trade_row(cont_dir / f"{case}.csv", cont_pt) | gauges[f"{case}_{cont_pt}"]
zero_pt = "dp0.02_c109.6_morris_h3_damp11_cfl0.2_te22.1"
zero["test03"] = trade_row(trade / "gpu-h100-2026-12-24" / "test03-dp.csv", zero_pt)
zero["test12"] = trade_row(cont_dir / "test12.csv", "dp0.02_c109.6_morris_h3_damp11_cfl0.2_wzero_te22.1")
zero["test03"] |= gauges[f"test03_{zero_pt}"]
zero["test12"] |= gauges["test12_dp0.02_c109.6_morris_h3_damp11_cfl0.2_wzero_te22.1"]
# eta without the mean level: the points' rmse.csv here, the earlier folders' rmse_level_removed.csv
LR = "rmse_eta_level_removed"
for case in ("test03", "test12"):
    after[case][LR] = rmse_csv(here / f"trade-{case}-rmse.csv")[LR]
with open(cont_dir / "rmse_level_removed.csv", newline="") as f:
    for r in csv.DictReader(f):
        if r["point"] == cont_pt:
            before[r["case"]][LR] = float(r[LR])
        elif r["point"] == "dp0.02_c109.6_morris_h3_damp11_cfl0.2_wzero_te22.1":
            zero[r["case"]][LR] = float(r[LR])
with open(trade / "gpu-h100-2026-12-24" / "rmse_level_removed.csv", newline="") as f:
    zero["test03"][LR] = next(float(r[LR]) for r in csv.DictReader(f) if r["point"] == f"test03_{zero_pt}")


def fmt(d: dict[str, float], q: str) -> str:
    return f"{d[q]:.4f}" if q in d else "  -   "


print("case                              quantity                after   before  zero    after/zero-1")
for case in ("test03", "test12", *sorted(c for c in after if "_" in c)):
    for q in Q:
        if q not in after[case]:
            continue
        a, b, z = after[case], before.get(case, {}), zero.get(case, {})
        rel = f"{a[q] / z[q] - 1:+.0%}" if q in z else ""
        print(f"{case:33s} {q:23s} {fmt(a, q)}  {fmt(b, q)}  {fmt(z, q)}  {rel}")

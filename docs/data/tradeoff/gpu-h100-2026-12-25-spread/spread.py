"""Run-to-run spread at the defaults' deciding points: CFL 0.19 / 0.20 / 0.21 (the GPU run is
deterministic, so a CFL change of 5 % stands in for a rerun), Morris and Tait, tests 3 and 12,
dp 0.05, inlet w from continuity. The CFL 0.2 rows come from the thirty-first session's
folder (../gpu-h100-2026-12-24-continuity: test03.csv / test12.csv for eta, gauge_rmse.csv for
the gauge u and w). Prints per point eta, gauge u, gauge w and their mean, then per setting the
mean and the range over the three CFLs, and Tait against Morris at each CFL.
Run from this folder: python3 spread.py"""
import csv
from pathlib import Path

here = Path(__file__).resolve().parent
prev = here.parent / "gpu-h100-2026-12-24-continuity"


def rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def point_key(case: str, eos: str, cfl: str) -> str:
    return f"{case}_dp0.05_c109.6_{eos}_h3_damp11_cfl{cfl}_wcontinuity_te22.1"


table: dict[tuple[str, str, str], tuple[float, float, float]] = {}
for case in ("test03", "test12"):
    for eos in ("morris", "tait"):
        for r in rows(here / f"{case}_{eos}.csv"):
            table[(case, eos, r["cfl"])] = (float(r["rmse_eta"]), float(r["rmse_u_gauge"]), float(r["rmse_w_gauge"]))
    eta20 = {r["point"]: float(r["rmse_eta"]) for r in rows(prev / f"{case}.csv")}
    gauge = {r["point"]: (float(r["rmse_u_gauge"]), float(r["rmse_w_gauge"])) for r in rows(prev / "gauge_rmse.csv")}
    for eos in ("morris", "tait"):
        k = point_key(case, eos, "0.2")
        table[(case, eos, "0.2")] = (eta20[k.removeprefix(case + "_")], *gauge[k])

print("case   eos     cfl   eta      u_g      w_g      mean")
for (case, eos, cfl), v in sorted(table.items()):
    print(f"{case} {eos:7s} {cfl:5s} {v[0]:.4f}   {v[1]:.4f}   {v[2]:.4f}   {sum(v) / 3:.4f}")
print("\nper setting over CFL 0.19/0.2/0.21: mean, range/mean (eta; gauge mean)")
for case in ("test03", "test12"):
    for eos in ("morris", "tait"):
        e = [table[(case, eos, c)][0] for c in ("0.19", "0.2", "0.21")]
        m = [sum(table[(case, eos, c)]) / 3 for c in ("0.19", "0.2", "0.21")]
        print(f"{case} {eos:7s} eta {sum(e) / 3:.4f} ({(max(e) - min(e)) / (sum(e) / 3):.0%})   "
              f"gauge mean {sum(m) / 3:.4f} ({(max(m) - min(m)) / (sum(m) / 3):.0%})")
print("\nTait / Morris - 1 at each CFL (eta; gauge mean)")
for case in ("test03", "test12"):
    for c in ("0.19", "0.2", "0.21"):
        t, m = table[(case, "tait", c)], table[(case, "morris", c)]
        print(f"{case} cfl {c:5s} eta {t[0] / m[0] - 1:+.0%}   gauge mean {sum(t) / sum(m) - 1:+.0%}")

"""Run-to-run spread at the default CFL: CFL 0.29 / 0.30 / 0.31 (the GPU run is deterministic, so a
CFL change of about 3 % stands in for a rerun), Morris and Tait, tests 3 and 12, dp 0.05, inlet w
from continuity. Prints per point eta, gauge u, gauge w and their mean (the "gauge mean" of
../gpu-h100-2026-12-25-spread/spread.py), then per setting the mean and range over the three CFLs,
and Tait against Morris at each CFL and over the triple.
Run from this folder: python3 spread.py"""
import csv
from pathlib import Path

here = Path(__file__).resolve().parent
CFLS = ("0.29", "0.3", "0.31")


def rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


table: dict[tuple[str, str, str], tuple[float, float, float]] = {}
for case in ("test03", "test12"):
    for eos in ("morris", "tait"):
        for r in rows(here / f"{case}_{eos}.csv"):
            table[(case, eos, r["cfl"])] = (float(r["rmse_eta"]), float(r["rmse_u_gauge"]), float(r["rmse_w_gauge"]))

print("case   eos     cfl   eta      u_g      w_g      mean")
for (case, eos, cfl), v in sorted(table.items()):
    print(f"{case} {eos:7s} {cfl:5s} {v[0]:.4f}   {v[1]:.4f}   {v[2]:.4f}   {sum(v) / 3:.4f}")
print("\nper setting over CFL " + " / ".join(CFLS) + ": mean, range/mean (eta; gauge mean)")
means: dict[tuple[str, str], float] = {}
for case in ("test03", "test12"):
    for eos in ("morris", "tait"):
        e = [table[(case, eos, c)][0] for c in CFLS]
        m = [sum(table[(case, eos, c)]) / 3 for c in CFLS]
        means[(case, eos)] = sum(m) / 3
        print(f"{case} {eos:7s} eta {sum(e) / 3:.4f} ({(max(e) - min(e)) / (sum(e) / 3):.0%})   "
              f"gauge mean {sum(m) / 3:.4f} ({(max(m) - min(m)) / (sum(m) / 3):.0%})")
print("\nTait / Morris - 1 at each CFL (eta; gauge mean), and over the triple (gauge mean)")
for case in ("test03", "test12"):
    for c in CFLS:
        t, m = table[(case, "tait", c)], table[(case, "morris", c)]
        print(f"{case} cfl {c:5s} eta {t[0] / m[0] - 1:+.0%}   gauge mean {sum(t) / sum(m) - 1:+.0%}")
    print(f"{case} triple     gauge mean {means[(case, 'tait')] / means[(case, 'morris')] - 1:+.0%}")

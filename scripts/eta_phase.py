"""Phase and amplitude of measured surface elevation against the case's theory, gauge by gauge.

For each eta column of a gauge CSV (postproc gauges --eta X ...; columns eta:xX or eta:NAME with a
gauge x in case.json), over a time window: the time shift s and amplitude ratio a that best fit
eta_sph(t) - mean ~ a (eta_th(t + s) - mean) (least squares over s on a 2.5-ms grid in +-0.3 s),
the mean-level offset, RMSE/max|eta_th| as measured, and what is left after removing shift,
amplitude and offset. s > 0: the SPH wave leads the theory (arrives early). Tells a wave that
travels at the wrong speed (s growing with x) from one that decays (a falling with x) from one
born wrong at the inlet (s, a off already next to it).

--target stream-function (regular waves without current) measures against the fully nonlinear
steady wave of the same height and period (gencase.theory.stream_function) instead of the
case's theory, its crest where the case theory's is at the inlet (x = 0): the target whose
phase speed has the amplitude dispersion the second-order wave lacks.

  .venv/bin/python scripts/eta_phase.py CASE_DIR GAUGES.csv T0 T1 [--target stream-function]
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "postproc"), str(ROOT / "gencase")]

from postproc.reference import load_reference, stream_function_eta  # noqa: E402

SHIFTS = np.arange(-0.3, 0.3 + 1e-9, 0.0025)


@dataclass(frozen=True)
class Fit:
    x: float
    lead_s: float      # s of eta_th(t + s): > 0 the measured wave is early
    amplitude: float   # a
    offset: float      # mean(eta) - mean(eta_th) [m]
    rmse: float        # RMSE / max|eta_th| as measured
    rmse_left: float   # the same after shift, amplitude and offset


def fit(t: np.ndarray, eta: np.ndarray, theory) -> tuple[float, float, float]:
    """(lead s, amplitude a, normalised residual) minimising |eta - mean - a (th(t+s) - mean)|."""
    scale = float(np.max(np.abs(theory(t))))
    e = eta - eta.mean()
    best = (np.inf, 0.0, 1.0)
    for s in SHIFTS:
        th = theory(t + s)
        th = th - th.mean()
        a = float(np.dot(e, th) / np.dot(th, th))
        r = float(np.sqrt(np.mean((e - a * th) ** 2)) / scale)
        if r < best[0]:
            best = (r, float(s), a)
    return best[1], best[2], best[0]


def gauge_x(column: str, case_dir: Path) -> float:
    name = column.split(":", 1)[1]
    if name.startswith("x"):
        return float(name[1:])
    for g in json.loads((case_dir / "case.json").read_text())["gauges"]:
        if g["name"] == name:
            return float(g["x"])
    raise ValueError(f"{column}: no gauge of that name in {case_dir / 'case.json'}")


def stream_function_target(case_dir: Path):
    """eta(x, t) of the stream-function wave of the case's regular wave, its crest at the case
    theory's at x = 0 (postproc.reference.stream_function_eta)."""
    target = stream_function_eta(case_dir)
    if target is None:
        doc = json.loads((case_dir / "case.json").read_text())
        raise ValueError(f"{case_dir}: --target stream-function needs a regular wave without current "
                         f"(this case: waves {doc['waves']['kind']}, current {doc['current']['kind']})")
    return target


def fits(case_dir: Path, gauges: Path, t0: float, t1: float, target: str = "case") -> list[Fit]:
    ref = load_reference(case_dir)
    eta_th = ref.eta if target == "case" else stream_function_target(case_dir)
    g = pd.read_csv(gauges)
    m = (g["time"] >= t0) & (g["time"] <= t1)
    t = g["time"][m].to_numpy()
    out = []
    for c in (c for c in g.columns if c.startswith("eta:")):
        x = gauge_x(c, case_dir)
        eta = g[c][m].to_numpy()
        th = eta_th(x, t)
        lead, amp, left = fit(t, eta, lambda tt, x=x: eta_th(x, tt))
        out.append(Fit(x, lead, amp, float(eta.mean() - th.mean()),
                       float(np.sqrt(np.mean((eta - th) ** 2)) / np.max(np.abs(th))), left))
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("case_dir", type=Path)
    p.add_argument("gauges", type=Path, help="gauge CSV of postproc gauges")
    p.add_argument("t0", type=float)
    p.add_argument("t1", type=float)
    p.add_argument("--target", choices=("case", "stream-function"), default="case",
                   help="theory to measure against: the case's (default) or the stream-function wave")
    a = p.parse_args(argv)
    print("x_m,lead_s,amplitude_ratio,offset_mm,rmse,rmse_left")
    for f in fits(a.case_dir, a.gauges, a.t0, a.t1, a.target):
        print(f"{f.x:g},{f.lead_s:+.4f},{f.amplitude:.3f},{1000 * f.offset:+.2f},{f.rmse:.4f},{f.rmse_left:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

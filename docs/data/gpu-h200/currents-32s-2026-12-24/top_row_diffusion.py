"""The linear shear's top-row deficit against a viscous layer under a stress-free surface
(docs/validation.md section 4, bullet "The paper's 32 s, measured").

With v = u - U_c and v_t = nu v_zz under a surface where u_z = 0, a uniform shear S loses
    v(xi, t) = -S [2 sqrt(nu t / pi) exp(-xi^2 / 4 nu t) - xi erfc(xi / 2 sqrt(nu t))]
at depth xi below it. For each run: the top row's measured quarter means at x = 5.5 m
(compare/current_windows.csv), the model's with nu = alpha h c0 / 8, and with one nu_eff fitted to
the last quarter; then nu_eff = nu0 + k alpha h c0 / 8 through the two alphas of 5a.
Run from this folder: python3 top_row_diffusion.py (numpy, scipy, pandas).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import brentq
from scipy.special import erfc

T_END = 32.0


def deficit(nu: float, t: np.ndarray, xi: float, shear: float) -> np.ndarray:
    s = np.sqrt(nu * t)
    return -shear * (2 * s / np.sqrt(np.pi) * np.exp(-xi ** 2 / (4 * s * s)) - xi * erfc(xi / (2 * s)))


def window_mean(nu: float, t0: float, t1: float, xi: float, shear: float) -> float:
    t = np.linspace(max(t0, 1e-6), t1, 400)
    return float(np.mean(deficit(nu, t, xi, shear)))


def conf(folder: Path) -> dict[str, str]:
    return dict(l.split(" = ", 1) for l in (folder / "run.conf").read_text().splitlines() if " = " in l)


fits = {}
for name in ("test05a_alpha0.0025", "test05a_alpha0.001", "test05b_alpha0.0025", "test05b_alpha0.001"):
    d = Path(name)
    c = conf(d)
    nu_av = float(c["visc_alpha"]) * float(c["h"]) * float(c["c0"]) / 8
    us = abs(json.loads((d / "case.json").read_text())["current"]["surface_velocity"])
    w = pd.read_csv(d / "compare" / "current_windows.csv")
    t0col = w.columns[0]
    top = w[w.z == w.z.max()].sort_values(t0col)
    bed = w[w.z == w.z.min()].sort_values(t0col)
    shear = (top.u_target.iloc[0] - bed.u_target.iloc[0]) / (top.z.iloc[0] - bed.z.iloc[0])
    xi = float(c["still_water_level"]) - top.z.iloc[0]
    edges = list(top[t0col]) + [T_END]
    meas = 100 * (top.u_mean.values - top.u_target.values) / us
    model = lambda nu: [100 * window_mean(nu, edges[i], edges[i + 1], xi, shear) / us for i in range(4)]
    nu_eff = brentq(lambda nu: model(nu)[3] - meas[3], 1e-8, 1e-1)
    fits[name] = (nu_av, nu_eff)
    print(f"{name}: S = {shear:+.4f} 1/s, xi = {xi:.3f} m, alpha h c0 / 8 = {nu_av:.3e} m2/s")
    print("  measured     " + " / ".join(f"{v:+.1f}" for v in meas) + " % of U_s")
    print("  model, nu_AV " + " / ".join(f"{v:+.1f}" for v in model(nu_av)))
    print(f"  model, nu_eff = {nu_eff:.2e} ({nu_eff / nu_av:.2f} nu_AV) " + " / ".join(f"{v:+.1f}" for v in model(nu_eff)))
(a1, e1), (a2, e2) = fits["test05a_alpha0.0025"], fits["test05a_alpha0.001"]
k = (e1 - e2) / (a1 - a2)
print(f"5a: nu_eff = {e2 - k * a2:.2e} + {k:.2f} alpha h c0 / 8  m2/s")

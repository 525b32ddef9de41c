"""Figures and a data file for the foundation validation (called by scripts/validate-foundation)."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from postproc.gauges import surface_profile  # noqa: E402
from postproc.physics import pressure_from_density  # noqa: E402
from postproc.runconf import EosParams, KernelParams, read_run_conf  # noqa: E402
from postproc.snapshot import list_snapshots, read_snapshot  # noqa: E402

out, docs = Path(sys.argv[1]), Path(sys.argv[2])
root = Path(__file__).resolve().parents[1]
G = 9.81

# still water: history of max |v| and the surface, final bed pressure
still = out / "still"
conf = read_run_conf(still / "run.conf")
params = KernelParams.from_conf(conf)
d = params.still_water_level
rows = []
for p in list_snapshots(still):
    s = read_snapshot(p)
    f = s["type"] == 0
    eta = surface_profile(s, np.linspace(0.1, 1.9, 19), params)
    rows.append((s.time, float(np.hypot(s["vx"][f], s["vz"][f]).max()) / math.sqrt(G * d),
                 float(np.abs(eta).max()) / params.dp))
hist = pd.DataFrame(rows, columns=["time", "vmax_over_sqrt_gd", "max_abs_eta_over_dp"])
s = read_snapshot(list_snapshots(still)[-1])
f = (s["type"] == 0) & (s["x"] > 0.2) & (s["x"] < 1.8) & (s["z"] < d - 0.1)
p_fluid = pressure_from_density(s["rho"][f].astype(float), EosParams.from_conf(conf))
slope, p_bed = np.polyfit(s["z"][f], p_fluid, 1)
hist.to_csv(docs / "data" / "still_water_history.csv", index=False, float_format="%.6g")

# dam break front
dam = out / "dam"
a, dp = 0.3, float(read_run_conf(dam / "run.conf").get_float("dp"))
front = []
for p in list_snapshots(dam):
    s = read_snapshot(p)
    x = s["x"][s["type"] == 0]
    front.append((s.time * math.sqrt(2 * G / a), (x.max() + dp / 2) / a))
front = pd.DataFrame(front, columns=["T", "Z"])
front.to_csv(docs / "data" / "dam_break_front_sph.csv", index=False, float_format="%.6g")
exp = pd.read_csv(root / "tests" / "data" / "dam_break_front.csv", comment="#")

fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
ax[0].plot(hist["time"], hist["vmax_over_sqrt_gd"], label="max |v| / sqrt(g d)")
ax[0].plot(hist["time"], hist["max_abs_eta_over_dp"], label="max |eta| / dp")
ax[0].axhline(0.01, color="k", ls=":", lw=0.8)
ax[0].set_xlabel("t [s]"); ax[0].set_yscale("log"); ax[0].legend(); ax[0].set_title("still water, dp 0.02 m")
ax[1].plot(front["T"], front["Z"], "-", label="SPH (this code), dp = a/30")
for src, mk in (("koshizuka_oka", "o"), ("martin_moyce", "s")):
    e = exp[exp["source"] == src]
    ax[1].plot(e["T"], e["Z"], mk, mfc="none", label=src.replace("_", " & ").title())
ax[1].set_xlim(0, 3.5); ax[1].set_ylim(0.9, 4.5)
ax[1].set_xlabel("T = t sqrt(2g/a)"); ax[1].set_ylabel("Z = x_front / a"); ax[1].legend()
ax[1].set_title("dam break, n^2 = 2")
fig.tight_layout()
fig.savefig(docs / "figures" / "foundation.png", dpi=110)

ko = exp[(exp["source"] == "koshizuka_oka") & (exp["T"] >= 0.75) & (exp["T"] <= 3.0)]
rel = np.abs(np.interp(ko["T"], front["T"], front["Z"]) - ko["Z"]) / ko["Z"]
print(f"still water at t = {hist['time'].iloc[-1]:.2f} s: max|v|/sqrt(gd) = {hist['vmax_over_sqrt_gd'].iloc[-1]:.4f}, "
      f"bed pressure {p_bed:.1f} Pa vs rho0 g d = {1000 * G * d:.1f} Pa ({p_bed / (1000 * G * d) - 1:+.2%}), "
      f"max|eta| = {hist['max_abs_eta_over_dp'].iloc[-1]:.3f} dp")
print(f"dam break: max |Z_sph - Z_KO| / Z_KO over T in [0.75, 3] = {rel.max():.1%}")

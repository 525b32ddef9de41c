"""Data files and figures of the flume validation (called by scripts/validate-flume).

Step 1 measures (snapshots -> docs/data/flume_*.csv); step 2 plots only from those CSV files."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from postproc.compare import current_error, mean_current_profile, mid_domain  # noqa: E402
from postproc.gauges import surface_profile  # noqa: E402
from postproc.reference import load_reference  # noqa: E402
from postproc.rmse import rmse_eta  # noqa: E402
from postproc.runconf import KernelParams, read_run_conf  # noqa: E402
from postproc.snapshot import list_snapshots, read_snapshot  # noqa: E402

out, docs = Path(sys.argv[1]), Path(sys.argv[2])
data, figs = docs / "data", docs / "figures"
data.mkdir(exist_ok=True)
figs.mkdir(exist_ok=True)
WINDOW = (2.0, 8.0)

# 1. measure
rows = []
currents = sorted(p for p in out.glob("test0[456]*") if (p / "out").is_dir())
for case in currents:
    doc = json.loads((case / "case.json").read_text())
    params = KernelParams.from_conf(read_run_conf(case / "run.conf"))
    t1 = min(WINDOW[1], read_snapshot(list_snapshots(case)[-1]).time)
    prof = mean_current_profile(case, load_reference(case), 5.5, WINDOW[0], t1, params)
    prof.to_csv(data / f"flume_current_{case.name}.csv", index=False, float_format="%.6g")
    us = doc["current"]["surface_velocity"]
    rows.append({"case": case.name, "dp": params.dp, "window": f"{WINDOW[0]}-{t1}",
                 "max_err_over_Us": current_error(prof, us),
                 "depth_mean_err": float(prof.u_mean.mean() / prof.u_target.mean() - 1)})
pd.DataFrame(rows).to_csv(data / "flume_current_summary.csv", index=False, float_format="%.4g")

wave = out / "regular_linear_wave"
if (wave / "out").is_dir():
    params = KernelParams.from_conf(read_run_conf(wave / "run.conf"))
    ref = load_reference(wave)
    x = mid_domain(json.loads((wave / "case.json").read_text()))
    snaps = [read_snapshot(p) for p in list_snapshots(wave)]
    t = np.array([s.time for s in snaps])
    eta = np.array([surface_profile(s, [x], params)[0] for s in snaps])
    pd.DataFrame({"time": t, "eta": eta, "eta_theory": ref.eta(x, t)}).to_csv(
        data / "flume_regular_wave_eta.csv", index=False, float_format="%.6g")

# 2. plot from the data files
summary = pd.read_csv(data / "flume_current_summary.csv")
if len(summary):
    fig, axes = plt.subplots(1, len(summary), figsize=(2.4 * len(summary), 3.6), sharey=True)
    for ax, row in zip(np.atleast_1d(axes), summary.itertuples()):
        p = pd.read_csv(data / f"flume_current_{row.case}.csv")
        ax.errorbar(p.u_mean, p.z, xerr=p.u_std, fmt="o", ms=3, capsize=2, label="SPH mean ± std")
        ax.plot(p.u_target, p.z, "k-", label="target")
        ax.set_title(f"{row.case[:7]}\nmax err {row.max_err_over_Us:.1%} of |U_s|", fontsize=8)
        ax.set_xlabel("u [m/s]")
    np.atleast_1d(axes)[0].set_ylabel("z above bed [m]")
    np.atleast_1d(axes)[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(figs / "flume_currents.png", dpi=110)
wf = data / "flume_regular_wave_eta.csv"
if wf.exists():
    w = pd.read_csv(wf)
    sel = w[(w.time >= 8.0)]
    err = rmse_eta(sel.eta, sel.eta_theory)
    fig, ax = plt.subplots(figsize=(8, 3))
    ax.plot(w.time, w.eta_theory, "k-", lw=1, label="linear theory (Eq. 14)")
    ax.plot(w.time, w.eta, "C0-", lw=1, label=f"SPH, RMSE(eta) over 8-16 s = {err:.3f} (Eq. 33)")
    ax.set_xlabel("t [s]"); ax.set_ylabel("eta [m]"); ax.legend(fontsize=8)
    ax.set_title("regular linear wave H = 0.1 m, T = 2 s, d = 0.66 m, x = 6 m")
    fig.tight_layout()
    fig.savefig(figs / "flume_regular_wave.png", dpi=110)
    print(f"regular wave: RMSE(eta) at x = 6 m over 8-16 s = {err:.4f}")
print(summary.to_string(index=False))

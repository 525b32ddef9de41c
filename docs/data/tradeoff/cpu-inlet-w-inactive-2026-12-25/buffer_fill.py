"""How full the inlet buffer is, snapshot by snapshot: the active inlet particles (type 2) against the lattice
count under the imposed surface (the rows (j + 1/2) dp below the nearest section's zs, column by column, the
buffer's buffer_layers columns), and eta at the innermost section. Prints per snapshot t, eta_inner, N, N_lattice,
N / N_lattice, then the mean and range of the ratio, the ratio's regression on eta_inner over the RMSE window,
and the ratio at the snapshots of the highest crests. usage: python3 buffer_fill.py CASE_DIR [T0 [T1]]
(the window of the summary, default 10 s to the end)
(PYTHONPATH=postproc:gencase)"""
import sys
from pathlib import Path

import numpy as np

from gencase.inlet import read_inlet
from postproc.runconf import read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot

case = Path(sys.argv[1])
t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
t1 = float(sys.argv[3]) if len(sys.argv) > 3 else float("inf")
rc = read_run_conf(case / "run.conf")
dp, nb, xi = rc.get_float("dp"), int(rc.get_float("buffer_layers")), rc.get_float("inlet_x")
h, dat = read_inlet(case / "inlet.dat")
ns, nh = int(h["n_sections"]), int(h["n_heights"])
xsec = np.array([float(v) for v in h["x_sections"].split(",")])
cols_x = xi - (np.arange(nb) + 0.5) * dp
nearest = np.array([int(np.argmin(np.abs(x - xi - xsec))) for x in cols_x])
rows = []
for f in list_snapshots(case):
    s = read_snapshot(f)
    zs = np.array([np.interp(s.time, dat[:, 0], dat[:, 1 + k * (nh + 1)]) for k in range(ns)])
    lattice = sum(int(np.floor(zs[k] / dp + 0.5)) for k in nearest)
    n = int((s.fields["type"] == 2).sum())
    rows.append((s.time, zs[-1] - float(h["still_water_level"]), n, lattice))
a = np.array(rows)
r = a[:, 2] / a[:, 3]
print("t, eta_inner, N, N_lattice, ratio")
for (t, e, n, l), q in zip(a, r):
    print(f"{t:.2f}, {e:+.4f}, {int(n)}, {int(l)}, {q:.4f}")
w = (a[:, 0] >= t0) & (a[:, 0] <= t1 + 1e-9)
slope = np.polyfit(a[w, 1], r[w], 1)[0]
top = w & (a[:, 1] >= np.quantile(a[w, 1], 0.95))
print(f"summary: ratio mean {r.mean():.4f}, min {r.min():.4f}, max {r.max():.4f}; {t0:g}-{a[w, 0].max():g} s: mean {r[w].mean():.4f}, "
      f"d ratio / d eta_inner {slope:+.3f} 1/m; at the highest 5 % of inner-section crests (eta >= "
      f"{np.quantile(a[w, 1], 0.95):+.4f} m) mean ratio {r[top].mean():.4f}")

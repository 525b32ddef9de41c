import sys
from pathlib import Path
import numpy as np
from gencase.inlet import read_inlet
from postproc.runconf import read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot
case = Path(sys.argv[1]); t_want = float(sys.argv[2])
rc = read_run_conf(case / "run.conf"); dp = rc.get_float("dp"); xi = rc.get_float("inlet_x"); nb = int(rc.get_float("buffer_layers"))
h, dat = read_inlet(case / "inlet.dat"); ns, nh = int(h["n_sections"]), int(h["n_heights"])
print("x_sections", h["x_sections"])
f = min(list_snapshots(case), key=lambda f: abs(read_snapshot(f).time - t_want))
s = read_snapshot(f)
zs = [np.interp(s.time, dat[:, 0], dat[:, 1 + k * (nh + 1)]) for k in range(ns)]
print("t", s.time, "zs", np.round(zs, 3))
typ, x, z = s.fields["type"], s.fields["x"], s.fields["z"]
m = typ == 2
zz = np.round(z[m] / (dp * 1e-3)) * dp * 1e-3
rows = np.unique(zz)
print("n active inlet", m.sum(), "rows", len(rows))
for r in rows[::1]:
    xr = np.sort(x[m][zz == r])
    sp = np.diff(xr)
    print(f"z {r:.3f} n {len(xr)} xmin {xr.min():+.3f} xmax {xr.max():+.3f} spacing/dp mean {sp.mean()/dp if len(sp) else 0:.3f} min {sp.min()/dp if len(sp) else 0:.3f}")

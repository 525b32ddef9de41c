"""Mean u, w of the fluid in the first 0.15 m past the inlet (0.4 < z < 1.2 m) against the theory, per snapshot.
    PYTHONPATH=postproc:gencase python3 inlet_column.py CASE CASE.xml T0 [T1]   (docs/stability.md, the inlet interface)"""
import sys, numpy as np
from pathlib import Path
from postproc.snapshot import read_snapshot, list_snapshots
from gencase.cli import load
from gencase.theory.kinematics import build_field
case, res = load(sys.argv[2], []); cfg = res.config
F = build_field(cfg.waves, cfg.current, res.still_water_level, cfg.constants.g)
c = Path(sys.argv[1]); t0 = float(sys.argv[3]); t1 = float(sys.argv[4]) if len(sys.argv) > 4 else float('inf')
for p in list_snapshots(c):
    s = read_snapshot(p)
    if s.time < t0 or s.time > t1 + 1e-9: continue
    f = (s["type"] == 0) & (s['x'] > 0) & (s['x'] < 0.15)
    x, z, vx, vz = s['x'][f], s['z'][f], s['vx'][f], s['vz'][f]
    zt = z - res.still_water_level  # the theory's frame: z = 0 at the still surface
    wt = F.w(x, zt, np.full(x.size, s.time)); ut = F.u(x, zt, np.full(x.size, s.time))
    mid = (z > 0.4) & (z < 1.2)
    print(f"t={s.time:5.2f} mean w {vz[mid].mean():+.3f} (th {wt[mid].mean():+.3f})  mean u {vx[mid].mean():+.3f} (th {ut[mid].mean():+.3f})  top z-1.5 {z.max()-1.5:+.3f} (eta th {float(F.eta(np.array([0.07]), np.array([s.time]))[0]):+.3f}) n {f.sum()}")

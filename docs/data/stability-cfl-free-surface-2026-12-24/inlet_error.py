"""rms of (u, w) - theory in x bins from the inlet, per snapshot from T0, and the mean over them.
    PYTHONPATH=postproc:gencase python3 inlet_error.py CASE CASE.xml T0 [T1]   (docs/stability.md, the inlet interface)"""
import sys, numpy as np
from pathlib import Path
from postproc.snapshot import read_snapshot, list_snapshots
from gencase.cli import load
from gencase.theory.kinematics import build_field
case, res = load(sys.argv[2], [])
cfg = res.config
F = build_field(cfg.waves, cfg.current, res.still_water_level, cfg.constants.g)
bins = [(0, 0.2), (0.2, 0.4), (0.4, 0.8), (1, 1.4), (3, 3.4)]
c = Path(sys.argv[1]); t0 = float(sys.argv[3]); t1 = float(sys.argv[4]) if len(sys.argv) > 4 else float('inf')
print("t  " + "  ".join(f"[{a},{b}] rms du,dw / rms u_th" for a, b in bins))
acc = {k: [] for k in bins}
for p in list_snapshots(c):
    s = read_snapshot(p)
    if s.time < t0 or s.time > t1 + 1e-9: continue
    f = s["type"] == 0; x = s['x'][f]; z = s['z'][f]; vx = s['vx'][f]; vz = s['vz'][f]
    row = []
    for (a, b) in bins:
        m = (x > a) & (x < b)
        zt = z[m] - res.still_water_level  # the theory's frame: z = 0 at the still surface
        ut = F.u(x[m], zt, np.full(m.sum(), s.time)); wt = F.w(x[m], zt, np.full(m.sum(), s.time))
        du = np.sqrt(np.mean((vx[m] - ut) ** 2)); dw = np.sqrt(np.mean((vz[m] - wt) ** 2)); ur = np.sqrt(np.mean(ut ** 2 + wt ** 2))
        acc[(a, b)].append((du, dw, ur))
        row.append(f"{du:.3f},{dw:.3f}/{ur:.3f}")
    print(f"{s.time:5.2f} " + "   ".join(row))
print("mean " + "   ".join(f"{np.mean([r[0] for r in acc[k]]):.3f},{np.mean([r[1] for r in acc[k]]):.3f}/{np.mean([r[2] for r in acc[k]]):.3f}" for k in bins))

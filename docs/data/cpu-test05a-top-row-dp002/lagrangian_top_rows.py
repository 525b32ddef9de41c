"""Lagrangian: mean vx of fluid particles by their starting row (z0), in 0.5 < x < 3.5, minus the target at
their current mean z; and the surface level (highest particle per 0.1 m column, mean)."""
import sys, numpy as np
sys.path[:0] = ["/work/main/gencase", "/work/main/postproc"]
from postproc.snapshot import read_snapshot, list_snapshots
case = sys.argv[1]
snaps = list_snapshots(case)
f = read_snapshot(snaps[0]).fields
fl = f["type"] == 0
z0 = dict(zip(f["id"][fl], f["z"][fl]))
rows = sorted({round(float(v), 4) for v in f["z"][fl]})[-8:]
print("top rows z0:", rows)
for p in snaps[::4]:
    g = read_snapshot(p).fields
    m = (g["type"] == 0) & (g["x"] > 0.5) & (g["x"] < 3.5)
    ids, z, vx, x = g["id"][m], g["z"][m], g["vx"][m], g["x"][m]
    zz = np.array([z0.get(i, np.nan) for i in ids])
    out = []
    for r in rows:
        sel = np.abs(zz - r) < 1e-3
        out.append(f"{1000*(vx[sel].mean() - 0.1*z[sel].mean()):+5.1f}")
    top = [z[(x >= a) & (x < a + 0.1)].max() for a in np.arange(0.5, 3.4, 0.1)]
    print(f"{read_snapshot(p).time:5.2f} " + " ".join(out) + f"   top particle mean z {np.mean(top):.4f}")

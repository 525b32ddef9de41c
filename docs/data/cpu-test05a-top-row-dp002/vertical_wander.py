"""Vertical wandering of fluid particles by their starting height: rms |z(t) - z(0)| and the share that
moved more than dp/2 from their starting row, for bands of starting height."""
import sys, numpy as np
sys.path[:0] = ["/work/main/gencase", "/work/main/postproc"]
from postproc.snapshot import read_snapshot, list_snapshots
case = sys.argv[1]; dp = 0.02
snaps = list_snapshots(case)
s0 = read_snapshot(snaps[0])
f = s0.fields
fl = f["type"] == 0
ids0 = f["id"][fl]; z0 = dict(zip(ids0, f["z"][fl])); x0 = dict(zip(ids0, f["x"][fl]))
bands = [(0.5, 1.0), (1.0, 1.2), (1.2, 1.3), (1.3, 1.4), (1.4, 1.45), (1.45, 1.52)]
print("t     " + "  ".join(f"z0 {a:.2f}-{b:.2f}" for a, b in bands) + "   (rms dz / share > dp/2)")
for p in snaps[::4]:
    s = read_snapshot(p); g = s.fields
    m = g["type"] == 0
    ids, z, x = g["id"][m], g["z"][m], g["x"][m]
    keep = np.array([i in z0 for i in ids])
    ids, z, x = ids[keep], z[keep], x[keep]
    zs = np.array([z0[i] for i in ids]); xs = np.array([x0[i] for i in ids])
    inner = (x > 0.5) & (x < 3.5)
    out = []
    for a, b in bands:
        sel = inner & (zs >= a) & (zs < b)
        dz = z[sel] - zs[sel]
        out.append(f"{np.sqrt(np.mean(dz**2))*1000:5.1f}mm/{np.mean(np.abs(dz) > dp/2):4.2f}" if sel.any() else "   -   ")
    print(f"{s.time:5.2f} " + "  ".join(out))

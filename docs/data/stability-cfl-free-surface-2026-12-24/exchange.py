"""Where fluid enters and leaves through the inlet interface, by height (ids of consecutive snapshots), and how
    fast the fluid in x < 0.15 m, 0.4 < z < 1.2 m rises (its displacement between snapshots).
    PYTHONPATH=postproc python3 exchange.py CASE T0 T1   (docs/stability.md, the inlet interface)"""
import sys, numpy as np
from postproc.snapshot import read_snapshot, list_snapshots
case = sys.argv[1]; t0, t1 = float(sys.argv[2]), float(sys.argv[3])
snaps = [read_snapshot(p) for p in list_snapshots(case)]
snaps = [s for s in snaps if t0 - 0.3 <= s.time <= t1]
bins = np.arange(0, 1.8, 0.15)
ent = np.zeros(len(bins) - 1); ext = np.zeros(len(bins) - 1)
rise = []
for a, b in zip(snaps[:-1], snaps[1:]):
    if a.time < t0: continue
    fa = {int(i): k for k, i in enumerate(a['id']) if a['type'][k] == 0 and a['x'][k] < 0.3}
    fb = {int(i): k for k, i in enumerate(b['id']) if b['type'][k] == 0 and b['x'][k] < 0.3}
    ida = set(int(i) for i in a['id'][a['type'] == 0])
    for i, k in fb.items():
        if i not in ida:
            ent += np.histogram([b['z'][k]], bins)[0]
    idb = set(int(i) for i in b['id'][b['type'] == 0])
    for i, k in fa.items():
        if i not in idb:
            ext += np.histogram([a['z'][k]], bins)[0]
    # vertical displacement of particles that stay fluid in x<0.15 and 0.4<z<1.2
    for i, k in fa.items():
        if a['x'][k] < 0.15 and 0.4 < a['z'][k] < 1.2 and i in fb:
            rise.append(b['z'][fb[i]] - a['z'][k])
dt = snaps[1].time - snaps[0].time
print(f"{case}: {t0}-{t1} s; z bin: entries, exits (particles)")
for lo, hi, e, x in zip(bins[:-1], bins[1:], ent, ext):
    print(f"  z {lo:4.2f}-{hi:4.2f}: in {int(e):4d} out {int(x):4d} net {int(e-x):+4d}")
r = np.array(rise)
print(f"mean dz over {dt:.2f} s of fluid in x<0.15, 0.4<z<1.2: {r.mean():+.4f} m (=> {r.mean()/dt:+.3f} m/s), n {r.size}")

"""Crest per gauge (from level csv) and fast fluid particles per snapshot for a kept stability case."""
import sys, numpy as np
from pathlib import Path
from postproc.snapshot import read_snapshot, list_snapshots
case = Path(sys.argv[1]); d = 1.5; cphase = 3.4
worst = (0, None)
first_fast = None
top = (-1, None)
for p in list_snapshots(case):
    s = read_snapshot(p)
    f = s["type"] == 0
    x, z, vx, vz = s["x"][f], s["z"][f], s["vx"][f], s["vz"][f]
    sp = np.hypot(vx, vz)
    nf = int((sp > cphase).sum())
    if nf and first_fast is None:
        i = np.argmax(sp); first_fast = (s.time, nf, float(x[i]), float(z[i]), float(sp[i]))
    if sp.max() > worst[0]:
        i = np.argmax(sp); worst = (float(sp.max()), (s.time, float(x[i]), float(z[i]), nf))
    if z.max() - d > top[0]:
        i = np.argmax(z); top = (float(z.max() - d), (s.time, float(x[i])))
print("first snapshot with particles faster than 3.4 m/s:", first_fast)
print("fastest fluid particle (speed, (t, x, z, n_fast)):", worst)
print("highest fluid particle above still level (m, (t, x)):", top)

"""Vertical wander of the fluid particles in 0.5 < x < 3.5 m by band of starting height: rms z(t) - z(0) and
the share that moved more than dp/2 from their starting row. usage: .venv/bin/python vertical_wander.py
CASE_DIR (from the repository root)."""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
sys.path[:0] = [str(ROOT / "gencase"), str(ROOT / "postproc")]
from postproc.runconf import read_run_conf  # noqa: E402
from postproc.snapshot import list_snapshots, read_snapshot  # noqa: E402

case = Path(sys.argv[1])
dp = read_run_conf(case / "run.conf").get_float("dp")
snaps = list_snapshots(case)
f = read_snapshot(snaps[0]).fields
fl = f["type"] == 0
z0 = dict(zip(f["id"][fl], f["z"][fl]))
bands = [(0.5, 1.0), (1.0, 1.2), (1.2, 1.3), (1.3, 1.4), (1.4, 1.45), (1.45, 1.52)]
print("t     " + "  ".join(f"z0 {a:.2f}-{b:.2f}" for a, b in bands) + "   (rms dz / share > dp/2)")
for p in snaps[::4]:
    s = read_snapshot(p)
    g = s.fields
    m = (g["type"] == 0) & (g["x"] > 0.5) & (g["x"] < 3.5) & np.isin(g["id"], list(z0))
    z = g["z"][m]
    zs = np.array([z0[i] for i in g["id"][m]])
    out = []
    for a, b in bands:
        sel = (zs >= a) & (zs < b)
        dz = z[sel] - zs[sel]
        out.append(f"{np.sqrt(np.mean(dz**2)) * 1000:5.1f}mm/{np.mean(np.abs(dz) > dp / 2):4.2f}" if sel.any() else "   -   ")
    print(f"{s.time:5.2f} " + "  ".join(out))

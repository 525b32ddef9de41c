"""Lagrangian: mean vx of the fluid particles of each of the top eight starting rows (z0), in 0.5 < x < 3.5 m,
minus the target current at their mean height now [mm/s]; and the mean of the highest particle per 0.1 m
column. usage: .venv/bin/python lagrangian_top_rows.py CASE_DIR (from the repository root)."""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
sys.path[:0] = [str(ROOT / "gencase"), str(ROOT / "postproc")]
from postproc.reference import load_reference  # noqa: E402
from postproc.snapshot import list_snapshots, read_snapshot  # noqa: E402

case = Path(sys.argv[1])
ref = load_reference(case)
snaps = list_snapshots(case)
f = read_snapshot(snaps[0]).fields
fl = f["type"] == 0
z0 = dict(zip(f["id"][fl], f["z"][fl]))
rows = sorted({round(float(v), 4) for v in f["z"][fl]})[-8:]
print("top rows z0:", rows)
for p in snaps[::4]:
    s = read_snapshot(p)
    g = s.fields
    m = (g["type"] == 0) & (g["x"] > 0.5) & (g["x"] < 3.5)
    ids, z, vx, x = g["id"][m], g["z"][m], g["vx"][m], g["x"][m]
    zz = np.array([z0.get(i, np.nan) for i in ids])
    out = []
    for r in rows:
        sel = np.abs(zz - r) < 1e-3
        target = float(ref.field.current_u(np.array([z[sel].mean() - ref.depth]))[0])
        out.append(f"{1000 * (vx[sel].mean() - target):+5.1f}")
    top = [z[(x >= a) & (x < a + 0.1)].max() for a in np.arange(0.5, 3.4, 0.1)]
    print(f"{s.time:5.2f} " + " ".join(out) + f"   top particle mean z {np.mean(top):.4f}")

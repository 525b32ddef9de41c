"""Per-snapshot fluid statistics of a long run: n_fluid, lowest z, highest z, fastest |v|, rho range,
finiteness. usage: .venv/bin/python docs/data/stability-long-dp006-2026-12-24/snapstats.py CASE_DIR OUT.csv
(test 12's: CASE_DIR the stability tool's case folder after the run; OUT test12_snapshots_320s.csv)"""
import sys, glob, csv
import numpy as np
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "postproc"))
from postproc.snapshot import read_snapshot
rows = []
for f in sorted(glob.glob(sys.argv[1] + "/out/snap_*.bin")):
    s = read_snapshot(f); F = s.fields; m = F["type"] == 0
    v = np.hypot(F["vx"][m], F["vz"][m])
    fin = all(np.isfinite(a).all() for a in F.values() if a.dtype.kind == "f")
    rows.append(dict(t=round(s.time, 4), n_fluid=int(m.sum()), z_min=float(F["z"][m].min()), z_max=float(F["z"][m].max()),
                     v_max=float(v.max()), rho_min=float(F["rho"][m].min()), rho_max=float(F["rho"][m].max()), finite=fin))
with open(sys.argv[2], "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0])); w.writeheader(); w.writerows(rows)
print(len(rows), "snapshots; all finite:", all(r["finite"] for r in rows))
for k in ("n_fluid", "z_min", "z_max", "v_max", "rho_min", "rho_max"):
    a = [r[k] for r in rows]; print(f"{k}: min {min(a):.6g} max {max(a):.6g}")

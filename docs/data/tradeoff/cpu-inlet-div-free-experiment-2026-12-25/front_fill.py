"""How full the front of the inlet buffer is (the part next to the interface, whose particles enter the
fluid): per snapshot the active inlet particles (type 2) with x in [x_i - F dp, x_i] against the lattice count
there (the rows (j + 1/2) dp below the nearest section's zs, per column), F columns (default buffer_layers / 2),
and the same for the whole buffer (x in [x_i - W, x_i]). Prints a summary over the window T0-T1 (default 10 s to
the end): mean ratio and the mean at the highest 5 % of the innermost section's crests.
usage: python3 front_fill.py CASE_DIR [T0 [T1 [F]]]   (PYTHONPATH=postproc:gencase; the buffer's layout is
../cpu-inlet-w-inactive-2026-12-25/buffer_fill.py's)"""
import sys
from pathlib import Path

import numpy as np

from postproc.snapshot import list_snapshots, read_snapshot

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "cpu-inlet-w-inactive-2026-12-25"))
from buffer_fill import BufferLayout  # noqa: E402

case = Path(sys.argv[1])
t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
t1 = float(sys.argv[3]) if len(sys.argv) > 3 else float("inf")
b = BufferLayout(case)
dp, nb, xi = b.dp, b.nb, b.xi
F = int(sys.argv[4]) if len(sys.argv) > 4 else nb // 2
rows = []
for f in list_snapshots(case):
    s = read_snapshot(f)
    if s.time < t0 - 1e-9 or s.time > t1 + 1e-9:
        continue
    zs = b.surfaces(s.time)
    lat = b.column_lattice(zs)
    typ, x = s.fields["type"], s.fields["x"]
    inl = typ == 2
    n_front = int((inl & (x >= xi - F * dp) & (x <= xi)).sum())
    n_all = int((inl & (x >= xi - nb * dp) & (x <= xi)).sum())
    rows.append((s.time, zs[-1] - b.still, n_front / sum(lat[:F]), n_all / sum(lat)))
a = np.array(rows)
top = a[:, 1] >= np.quantile(a[:, 1], 0.95)
low = a[:, 1] <= np.quantile(a[:, 1], 0.05)
print(f"{case.name}: {t0:g}-{a[:, 0].max():g} s, {len(a)} snapshots, front {F} columns / whole buffer {nb}")
print(f"  front: mean {a[:, 2].mean():.4f}, at the highest 5 % of crests (eta_inner >= {np.quantile(a[:, 1], 0.95):+.3f} m) "
      f"{a[top, 2].mean():.4f}, at the lowest 5 % of troughs {a[low, 2].mean():.4f}, min {a[:, 2].min():.4f}")
print(f"  whole: mean {a[:, 3].mean():.4f}, at the crests {a[top, 3].mean():.4f}, at the troughs {a[low, 3].mean():.4f}, "
      f"min {a[:, 3].min():.4f}")

"""Order of the inlet buffer and of the particles at its interface, snapshot by snapshot.

Per snapshot: the active inlet-buffer particles (type 2), the number of distinct heights among
them, their smallest nearest-neighbour distance; and over every non-wall particle within 2 dp of
the interface (x in [-2 dp, 2 dp], buffer and fluid), the smallest nearest-neighbour distance and
the number of particles closer than 0.5 dp to another (the lattice rule keeps buffer sites
>= 0.75 dp apart; a pair far closer is a clump). Distances over dp. Then over all snapshots: how
many had a pair closer than 0.1 dp and 0.5 dp at the interface, and the smallest distance seen.
usage: python3 interface_order.py DP SNAPSHOT_OR_CASE_DIR... (PYTHONPATH=postproc)"""
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from postproc.snapshot import list_snapshots, read_snapshot


def nn_dist(p: np.ndarray) -> np.ndarray:
    if len(p) < 2:
        return np.full(len(p), np.inf)
    d, _ = cKDTree(p).query(p, k=2)
    return d[:, 1]


def main() -> None:
    dp = float(sys.argv[1])
    files: list[Path] = []
    for a in sys.argv[2:]:
        p = Path(a)
        files += list_snapshots(p) if p.is_dir() else [p]
    print("t, buffer particles, distinct heights, buffer nn_min/dp, interface nn_min/dp, interface n(nn < 0.5 dp)")
    mins = []
    for f in files:
        s = read_snapshot(f)
        x, z, ty = s.fields["x"], s.fields["z"], s.fields["type"]
        b = ty == 2
        rows = len(np.unique(np.round(z[b] / dp, 3)))
        m = (ty != 1) & (x >= -2 * dp) & (x < 2 * dp)
        d = nn_dist(np.c_[x[m], z[m]]) / dp
        mins.append(float(d.min()))
        print(f"{s.time:.2f}, {b.sum()}, {rows}, {nn_dist(np.c_[x[b], z[b]]).min() / dp:.3f}, "
              f"{d.min():.3f}, {(d < 0.5).sum()}")
    a = np.array(mins)
    print(f"summary: {len(a)} snapshots; interface pair < 0.1 dp in {(a < 0.1).sum()}, < 0.5 dp in {(a < 0.5).sum()}; "
          f"smallest {a.min():.4f} dp")


if __name__ == "__main__":
    main()

"""How full the inlet buffer is, snapshot by snapshot: the active inlet particles (type 2) against the lattice
count under the imposed surface (the rows (j + 1/2) dp below the nearest section's zs, column by column, the
buffer's buffer_layers columns), and eta at the innermost section. Prints per snapshot t, eta_inner, N, N_lattice,
N / N_lattice, then the mean and range of the ratio, the ratio's regression on eta_inner over the RMSE window,
and the ratio at the snapshots of the highest crests. usage: python3 buffer_fill.py CASE_DIR [T0 [T1]]
(the window of the summary, default 10 s to the end)
(PYTHONPATH=postproc:gencase)"""
import sys
from pathlib import Path

import numpy as np

from gencase.inlet import read_inlet
from postproc.runconf import read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot


class BufferLayout:
    """The inlet buffer of a case folder: dp, buffer_layers, the interface, the inlet series and, per buffer
    column (x = x_i - (c + 1/2) dp, c = 0 next to the interface), the section nearest to it."""

    def __init__(self, case: Path) -> None:
        rc = read_run_conf(case / "run.conf")
        self.dp, self.nb, self.xi = rc.get_float("dp"), int(rc.get_float("buffer_layers")), rc.get_float("inlet_x")
        self.header, self.dat = read_inlet(case / "inlet.dat")
        self.ns, self.nh = int(self.header["n_sections"]), int(self.header["n_heights"])
        self.still = float(self.header["still_water_level"])
        xsec = np.array([float(v) for v in self.header["x_sections"].split(",")])
        cols_x = self.xi - (np.arange(self.nb) + 0.5) * self.dp
        self.nearest = np.array([int(np.argmin(np.abs(x - self.xi - xsec))) for x in cols_x])

    def surfaces(self, t: float) -> np.ndarray:
        """The imposed surface zs of every section at t."""
        return np.array([np.interp(t, self.dat[:, 0], self.dat[:, 1 + k * (self.nh + 1)]) for k in range(self.ns)])

    def column_lattice(self, zs: np.ndarray) -> list[int]:
        """Lattice sites (rows (j + 1/2) dp below its section's zs) of each column."""
        return [int(np.floor(zs[k] / self.dp + 0.5)) for k in self.nearest]


def main() -> None:
    case = Path(sys.argv[1])
    t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
    t1 = float(sys.argv[3]) if len(sys.argv) > 3 else float("inf")
    b = BufferLayout(case)
    rows = []
    for f in list_snapshots(case):
        s = read_snapshot(f)
        zs = b.surfaces(s.time)
        n = int((s.fields["type"] == 2).sum())
        rows.append((s.time, zs[-1] - b.still, n, sum(b.column_lattice(zs))))
    a = np.array(rows)
    r = a[:, 2] / a[:, 3]
    print("t, eta_inner, N, N_lattice, ratio")
    for (t, e, n, l), q in zip(a, r):
        print(f"{t:.2f}, {e:+.4f}, {int(n)}, {int(l)}, {q:.4f}")
    w = (a[:, 0] >= t0) & (a[:, 0] <= t1 + 1e-9)
    slope = np.polyfit(a[w, 1], r[w], 1)[0]
    top = w & (a[:, 1] >= np.quantile(a[w, 1], 0.95))
    print(f"summary: ratio mean {r.mean():.4f}, min {r.min():.4f}, max {r.max():.4f}; {t0:g}-{a[w, 0].max():g} s: mean {r[w].mean():.4f}, "
          f"d ratio / d eta_inner {slope:+.3f} 1/m; at the highest 5 % of inner-section crests (eta >= "
          f"{np.quantile(a[w, 1], 0.95):+.4f} m) mean ratio {r[top].mean():.4f}")


if __name__ == "__main__":
    main()

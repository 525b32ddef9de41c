"""Signs of breaking in a kept case folder, from its snapshots (docs/stability.md, the steepness ladders).

    PYTHONPATH=postproc python3 scripts/fast_particles.py CASE [--cphase 3.4] [--depth 1.5]

Prints the first snapshot with fluid particles faster than the linear phase speed (3.4 m/s for
T_p = 3 s in 1.5 m: a crest whose particles outrun it is breaking), the fastest fluid particle and
the highest one above the still level over all snapshots.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from postproc.snapshot import list_snapshots, read_snapshot


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", type=Path, help="a case folder with out/ snapshots")
    ap.add_argument("--cphase", type=float, default=3.4, help="speed that counts as fast [m/s] (default 3.4)")
    ap.add_argument("--depth", type=float, default=1.5, help="still water depth [m] (default 1.5)")
    a = ap.parse_args()
    first_fast = None
    worst: tuple[float, tuple[float, float, float, int] | None] = (0.0, None)
    top: tuple[float, tuple[float, float] | None] = (-1.0, None)
    for p in list_snapshots(a.case):
        s = read_snapshot(p)
        f = s["type"] == 0
        x, z, vx, vz = s["x"][f], s["z"][f], s["vx"][f], s["vz"][f]
        sp = np.hypot(vx, vz)
        nf = int((sp > a.cphase).sum())
        i = int(np.argmax(sp))
        if nf and first_fast is None:
            first_fast = (s.time, nf, float(x[i]), float(z[i]), float(sp[i]))
        if sp[i] > worst[0]:
            worst = (float(sp[i]), (s.time, float(x[i]), float(z[i]), nf))
        k = int(np.argmax(z))
        if z[k] - a.depth > top[0]:
            top = (float(z[k] - a.depth), (s.time, float(x[k])))
    print(f"first snapshot with particles faster than {a.cphase:g} m/s (t, n_fast, x, z, speed):", first_fast)
    print("fastest fluid particle (speed, (t, x, z, n_fast)):", worst)
    print("highest fluid particle above still level (m, (t, x)):", top)


if __name__ == "__main__":
    main()

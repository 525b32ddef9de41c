"""Onset of the free-surface noise in hand-made case folders (docs/stability.md, "The free surface sets the
CFL limit"): per case, c0 and CFL from run.conf, the first snapshot whose fastest fluid particle exceeds
V m/s (time, step from out/log.csv, where), the fastest over the run, and the engine's last line.

    PYTHONPATH=postproc python3 noise_onset.py [--v 0.5] CASE...
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from postproc.snapshot import list_snapshots, read_snapshot


def conf(case: Path) -> dict[str, str]:
    kv = (l.split("=", 1) for l in (case / "run.conf").read_text().splitlines() if "=" in l and not l.startswith("#"))
    return {k.strip(): v.strip() for k, v in kv}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--v", type=float, default=0.5)
    ap.add_argument("cases", nargs="+", type=Path)
    a = ap.parse_args()
    print("case,dp,c0,cfl,t_onset_s,step_onset,x_onset,z_onset,v_max,t_v_max,t_end_reached,failed")
    for c in a.cases:
        k = conf(c)
        log = pd.read_csv(c / "out" / "log.csv", comment="#")
        onset, vmax = None, (0.0, None)
        for p in list_snapshots(c):
            s = read_snapshot(p)
            f = s["type"] == 0
            sp = np.hypot(s["vx"][f], s["vz"][f])
            i = int(np.argmax(sp))
            if onset is None and sp[i] > a.v:
                onset = (s.time, int(np.interp(s.time, log["time"], log["step"])), float(s["x"][f][i]), float(s["z"][f][i]))
            if sp[i] > vmax[0]:
                vmax = (float(sp[i]), s.time)
        failed = (c / "out" / "failure.bin").exists()
        o = onset or ("", "", "", "")
        print(f"{c.name},{k['dp']},{k['c0']},{k['cfl']},{o[0] if o[0] == '' else f'{o[0]:.3f}'},{o[1]},"
              f"{o[2] if o[2] == '' else f'{o[2]:.2f}'},{o[3] if o[3] == '' else f'{o[3]:.2f}'},{vmax[0]:.3f},"
              f"{vmax[1]:.2f},{float(log['time'].iloc[-1]):.3f},{failed}")


if __name__ == "__main__":
    main()

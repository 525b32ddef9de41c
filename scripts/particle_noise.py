"""Spurious motion of a still tank: rms speed and rms w of the interior fluid particles per snapshot.

A closed tank of still water should stay still; whatever velocity its particles carry is the solver's
own noise (docs/validation.md, "Nor the current at all: still water makes them"). This prints, for
each snapshot of a run, the rms |v| and rms w of the fluid particles farther than 2h from the side
walls and the bed and below z = d - 2h (raw particle velocities, no interpolation), one CSV row each:

  run,time_s,rms_speed_mps,rms_w_mps

  python3 scripts/particle_noise.py CASE_DIR [CASE_DIR ...] [--name NAME ...]

NAME defaults to the case folder's name. The tank's length, depth and h come from the case's
case.json (written by gencase).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "postproc")]

from postproc.snapshot import list_snapshots, read_snapshot  # noqa: E402

FLUID = 0


def interior_mask(x: np.ndarray, z: np.ndarray, length: float, depth: float, margin: float) -> np.ndarray:
    """Particles at least `margin` from the walls x = 0, x = length, the bed z = 0 and the surface z = depth."""
    return (x > margin) & (x < length - margin) & (z > margin) & (z < depth - margin)


def rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(a * a))) if a.size else 0.0


def noise_rows(case_dir: Path, name: str) -> list[str]:
    info = json.loads((case_dir / "case.json").read_text())
    try:
        flume, derived = info["flume"], info["derived"]
        length, depth, h = float(flume["length"]), float(flume["depth"]), float(derived["h"])
    except (KeyError, TypeError) as e:
        raise SystemExit(f"{case_dir / 'case.json'}: no tank length/depth/h ({e})") from None
    rows = []
    for path in list_snapshots(case_dir):
        s = read_snapshot(path)
        fluid = s["type"] == FLUID
        m = fluid & interior_mask(s["x"], s["z"], length, depth, 2.0 * h)
        vx, vz = s["vx"][m].astype(np.float64), s["vz"][m].astype(np.float64)
        rows.append(f"{name},{s.time:.3f},{rms(np.hypot(vx, vz)):.6g},{rms(vz):.6g}")
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cases", nargs="+", type=Path, help="case folders with snapshots")
    ap.add_argument("--name", nargs="*", default=None, help="a run name per case (default: folder names)")
    a = ap.parse_args(argv)
    names = a.name or [c.name for c in a.cases]
    if len(names) != len(a.cases):
        ap.error(f"--name gives {len(names)} names for {len(a.cases)} cases")
    print("run,time_s,rms_speed_mps,rms_w_mps")
    for c, n in zip(a.cases, names):
        for r in noise_rows(c, n):
            print(r)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

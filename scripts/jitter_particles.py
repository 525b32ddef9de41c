"""Break the lattice of a generated case: move each fluid particle by a random offset of at most a dp.

gencase puts the fluid on a square lattice. A sheared current started from it grows a slow band
that rises from the bed (docs/validation.md §4, "Sheared currents"); this experiment tool tells
what is the lattice's doing by starting the same case from a perturbed one. It rewrites
CASE_DIR/particles.bin in place (atomically): every fluid particle (type 0) moves by independent
uniform offsets in [-a dp, a dp] in x and z (a fresh draw where the new z would leave
[dp/4, still level - dp/4]), its vx re-set to the case's current U_c at the new height
(the current file run.conf names; unchanged where the case has none); density, boundaries and buffers are untouched.

  .venv/bin/python scripts/jitter_particles.py CASE_DIR --amplitude 0.03 [--seed 1]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "postproc")]

from postproc.runconf import read_run_conf  # noqa: E402
from postproc.snapshot import read_snapshot, write_snapshot  # noqa: E402

FLUID = 0


def jitter(x: np.ndarray, z: np.ndarray, dp: float, amplitude: float, z_top: float,
           rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """New (x, z): each moved by uniform offsets within +-amplitude*dp, z kept in [dp/4, z_top - dp/4]."""
    if not 0.0 < amplitude <= 0.25:
        raise ValueError(f"amplitude must be in (0, 0.25] dp, got {amplitude}")
    a = amplitude * dp
    nx = x + rng.uniform(-a, a, x.size)
    nz = z.copy()
    todo = np.ones(z.size, bool)
    for _ in range(100):
        if not todo.any():
            break
        trial = z[todo] + rng.uniform(-a, a, int(todo.sum()))
        ok = (trial >= dp / 4) & (trial <= z_top - dp / 4)
        idx = np.flatnonzero(todo)
        nz[idx[ok]] = trial[ok]
        todo[idx[ok]] = False
    return nx, nz


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="jitter_particles",
        description="Move every fluid particle of a generated case by uniform random offsets of at most "
        "AMPLITUDE dp in x and z (in place; vx re-set to the current at the new height).")
    ap.add_argument("case_dir", type=Path)
    ap.add_argument("--amplitude", type=float, required=True, help="largest offset as a fraction of dp (0 < a <= 0.25)")
    ap.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    args = ap.parse_args(argv)
    case = args.case_dir
    try:
        conf = read_run_conf(case / "run.conf")
        dp = conf.get_float("dp")
        level = conf.get_float("still_water_level")
        path = case / conf.get_str("particles_file")
        snap = read_snapshot(path)
        fields = {k: np.array(v) for k, v in snap.fields.items()}
        fluid = fields["type"] == FLUID
        x, z = jitter(fields["x"][fluid], fields["z"][fluid], dp, args.amplitude, level,
                      np.random.default_rng(args.seed))
        current_file = conf.get_str("current_file") if conf.has("current_file") else "none"
        if current_file != "none":
            table = np.loadtxt(case / current_file, comments="#", ndmin=2)
            fields["vx"][fluid] = np.interp(np.minimum(z, level), table[:, 0], table[:, 1])
    except (OSError, ValueError, KeyError) as e:
        print(f"jitter_particles: {e}", file=sys.stderr)
        return 2
    fields["x"][fluid] = x
    fields["z"][fluid] = z
    write_snapshot(path, fields, time=snap.time, step=snap.step, particle_file=True)
    print(f"jitter_particles: {int(fluid.sum())} fluid particles of {path} moved by up to "
          f"{args.amplitude} dp (seed {args.seed})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

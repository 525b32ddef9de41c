"""What a viscous water column does to a case's current profile: the reference for a flume's drift.

A weakly compressible SPH flume with artificial viscosity is a viscous fluid, nu = alpha h c0 / 8
(2-D, Monaghan's estimate for the Wendland kernel). Away from its ends a current in it evolves as
the 1-D column

    du/dt = nu d2u/dz2 + G(t),   du/dz = 0 at the free surface,   u = 0 (no-slip) or du/dz = 0
    (free-slip) at the bed,      G(t) such that the flux int_0^d u dz stays what the inlet feeds,

from u(z, 0) = U_c(z), the case's target, which the theory holds fixed. This script integrates
that column (finite volumes, explicit) for a case directory: nu from run.conf (alpha h c0 / 8, or
--nu), U_c from the current file run.conf names (current.dat), and prints u - U_c [mm/s] at chosen heights and times. Compare with
the SPH's row means (postproc residual --x0 3 --x1 8 ..., averaged over x): where they agree the
profile's error is the numerical viscosity, not the inlet or the boundaries (docs/validation.md,
"The sheared currents' profile").

  .venv/bin/python scripts/current_relax.py CASE_DIR --times 2 4 8 [--bed free-slip|no-slip]
      [--nu NU] [--z 0.05 0.15 ...] [--out FILE.csv]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "gencase"), str(ROOT / "postproc")]

from gencase.theory.report import artificial_viscosity_nu  # noqa: E402
from postproc.runconf import read_run_conf  # noqa: E402

BEDS = ("free-slip", "no-slip")


def relax(u0: np.ndarray, depth: float, nu: float, times: list[float], bed: str) -> list[np.ndarray]:
    """The column's u at each of `times` (ascending, s) from u0 on n equal cells over (0, depth).

    Cell-centred finite volumes, explicit Euler at 0.2 dz^2/nu; the stress-free surface and the
    bed by ghost cells (no-slip: u_ghost = -u_0; free-slip: u_ghost = u_0); after each step the
    uniform G that restores the initial flux.
    """
    if bed not in BEDS:
        raise ValueError(f"bed must be one of {BEDS}, got {bed!r}")
    if nu <= 0.0:
        raise ValueError(f"nu must be > 0, got {nu}")
    u = np.asarray(u0, dtype=np.float64).copy()
    n = u.size
    dz = depth / n
    flux = u.sum() * dz
    dt_max = 0.2 * dz * dz / nu
    t = 0.0
    out: list[np.ndarray] = []
    for t_next in times:
        if t_next < t:
            raise ValueError("times must be ascending")
        steps = int(np.ceil((t_next - t) / dt_max))
        dt = (t_next - t) / steps if steps else 0.0
        for _ in range(steps):
            ghost_bed = -u[0] if bed == "no-slip" else u[0]
            lap = np.empty(n)
            lap[1:-1] = u[2:] - 2.0 * u[1:-1] + u[:-2]
            lap[0] = u[1] - 2.0 * u[0] + ghost_bed
            lap[-1] = u[-2] - u[-1]  # stress-free surface: ghost equal to the top cell
            u += dt * nu * lap / (dz * dz)
            u += (flux - u.sum() * dz) / depth
        t = t_next
        out.append(u.copy())
    return out


def read_current(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """current.dat's (z above the bed, u) columns (docs/formats.md)."""
    data = np.loadtxt(path, comments="#", ndmin=2)
    return data[:, 0], data[:, 1]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="current_relax",
        description="A case's current profile in a viscous 1-D water column (nu = alpha h c0 / 8 "
        "from run.conf, or --nu), its flux held: u - U_c [mm/s] at heights and times.",
    )
    ap.add_argument("case_dir", type=Path)
    ap.add_argument("--times", type=float, nargs="+", required=True, help="instants [s]")
    ap.add_argument("--bed", choices=BEDS, default="free-slip", help="bed condition (default free-slip)")
    ap.add_argument("--nu", type=float, help="kinematic viscosity [m^2/s] (default alpha h c0 / 8)")
    ap.add_argument("--z", type=float, nargs="+", help="heights above the bed [m] (default every 0.1 m from 0.05)")
    ap.add_argument("--cells", type=int, default=300, help="cells over the depth (default 300)")
    ap.add_argument("--out", type=Path, help="also write time,z,du_mm_s rows to this CSV")
    args = ap.parse_args(argv)
    case = args.case_dir
    try:
        conf = read_run_conf(case / "run.conf")
        current_file = conf.get_str("current_file") if conf.has("current_file") else "none"
        if current_file == "none":
            raise ValueError(f"{case / 'run.conf'}: the case has no current (current_file = none)")
        zc, uc = read_current(case / current_file)
        depth = conf.get_float("still_water_level")
        nu = args.nu if args.nu is not None else artificial_viscosity_nu(
            conf.get_float("visc_alpha"), conf.get_float("h"), conf.get_float("c0"))
    except (OSError, ValueError) as e:
        print(f"current_relax: {e}", file=sys.stderr)
        return 2
    zcell = (np.arange(args.cells) + 0.5) * depth / args.cells
    u0 = np.interp(zcell, zc, uc)
    times = sorted(args.times)
    profiles = relax(u0, depth, nu, times, args.bed)
    heights = args.z or list(np.arange(0.05, depth, 0.1))
    rows = [(t, z, 1000.0 * (np.interp(z, zcell, u) - np.interp(z, zcell, u0)))
            for t, u in zip(times, profiles) for z in heights]
    table = pd.DataFrame(rows, columns=["time", "z", "du_mm_s"])
    print(f"# {case}: nu = {nu:.3e} m^2/s, bed {args.bed}, depth {depth} m; u - U_c [mm/s]")
    wide = table.pivot(index="time", columns="z", values="du_mm_s").round(1)
    wide.columns = [f"{c:.2f}" for c in wide.columns]
    print(wide.to_string())
    if args.out:
        table.to_csv(args.out, index=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())

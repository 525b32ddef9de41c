#!/usr/bin/env python3
"""Momentum budget by particle row: the time-mean x-acceleration of the fluid particles in a box,
split into the pressure and viscous parts of the paper's Eq. (5) from fluid-like and from boundary
neighbours, from the snapshots in a time window (docs/validation.md, "The bed lattice pushes the
first rows").

  scripts/row_momentum.py CASE_DIR --window 0.5 1.0 [--x0 3 --x1 8] [--dz 0.05] [--rows 10]

Each term is re-evaluated from a snapshot's positions, velocities, densities and pressures with
the engine's pair formulas (Wendland kernel, Eq. 6 viscosity with run.conf's alpha and
visc_boundary_factor, the pressures less run.conf's hydrostatic reference where it has one; no wall
guard, which acts along the wall normal; the reference's own gradient is vertical). Their sum is printed beside
the observed rate of change of the row mean u between the window's first and last snapshots, so the
budget checks itself. Accelerations oscillate acoustically from step to step: write the snapshots
densely (run.dt_out a few time steps) so that the mean over the window means something.
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "postproc"))
from postproc.physics import hydrostatic_reference_pressure, wendland_2d_grad_factor  # noqa: E402
from postproc.runconf import read_run_conf  # noqa: E402
from postproc.snapshot import TYPE_CODES, list_snapshots, read_snapshot  # noqa: E402

TERMS = ("p_fluid", "p_bnd", "v_fluid", "v_bnd")
FLUID, BOUNDARY = TYPE_CODES["fluid"], TYPE_CODES["boundary"]


@dataclass(frozen=True)
class PairParams:
    h: float
    c0: float
    alpha: float
    visc_boundary_factor: float
    mass_fluid: float
    mass_boundary: float
    # the engine's hydrostatic pressure reference (top, blend, rho0 g); None: off (or an older run.conf)
    reference: tuple[float, float, float] | None = None


def read_params(case: Path) -> PairParams:
    conf = read_run_conf(case / "run.conf")
    ref = None
    if conf.has("pressure_reference_top") and conf.get_str("pressure_reference_top") != "none":
        ref = (conf.get_float("pressure_reference_top"), conf.get_float("pressure_reference_blend"),
               conf.get_float("rho0") * conf.get_float("gravity"))
    return PairParams(*(conf.get_float(k) for k in ("h", "c0", "visc_alpha", "visc_boundary_factor",
                                                    "mass_fluid", "mass_boundary")), reference=ref)


def x_accelerations(x: np.ndarray, z: np.ndarray, vx: np.ndarray, vz: np.ndarray, rho: np.ndarray,
                    p: np.ndarray, ptype: np.ndarray, sel: np.ndarray, prm: PairParams) -> np.ndarray:
    """x-acceleration of each particle of `sel` by term (rows TERMS), Eq. (5):
    -sum_b m_b ((p_a + p_b)/(rho_a rho_b) + Pi_ab) grad_a W_ab, grad_a W_ab = F(r) (r_a - r_b),
    with Pi_ab of Eq. (6) (approaching pairs, c_ab = c0) times visc_boundary_factor for boundary b,
    and p less the hydrostatic reference P_ref(z) where the run has one."""
    h = prm.h
    if prm.reference is not None:
        p = p - hydrostatic_reference_pressure(z, *prm.reference)
    eta2 = 0.01 * h * h
    bnd = ptype == BOUNDARY
    tree = cKDTree(np.c_[x, z])
    out = np.zeros((len(TERMS), len(sel)))
    for n, (a, nbrs) in enumerate(zip(sel, tree.query_ball_point(np.c_[x[sel], z[sel]], 2.0 * h))):
        b = np.array([i for i in nbrs if i != a], dtype=int)
        dx, dz = x[a] - x[b], z[a] - z[b]
        r2 = dx * dx + dz * dz
        f = wendland_2d_grad_factor(np.sqrt(r2), h)
        isb = bnd[b]
        mass = np.where(isb, prm.mass_boundary, prm.mass_fluid)
        press = mass * (p[a] + p[b]) / (rho[a] * rho[b]) * f * dx
        vr = (vx[a] - vx[b]) * dx + (vz[a] - vz[b]) * dz
        pi = np.where(vr < 0.0, -prm.alpha * prm.c0 * (h * vr / (r2 + eta2)) / (0.5 * (rho[a] + rho[b])), 0.0)
        visc = mass * pi * np.where(isb, prm.visc_boundary_factor, 1.0) * f * dx
        out[:, n] = (-press[~isb].sum(), -press[isb].sum(), -visc[~isb].sum(), -visc[isb].sum())
    return out


@dataclass
class Budget:
    z: np.ndarray          # row centres [m]
    terms: np.ndarray      # (len(TERMS), rows) mean x-acceleration [m/s^2]
    observed: np.ndarray   # (rows,) d(row mean u)/dt between the first and last snapshot [m/s^2]
    snapshots: int


def row_budget(case: Path, t0: float, t1: float, x0: float, x1: float, dz: float, rows: int) -> Budget:
    prm = read_params(case)
    acc = np.zeros((len(TERMS), rows))
    count = np.zeros(rows)
    first = last = None
    used = 0
    for path in list_snapshots(case):
        s = read_snapshot(path)
        if not t0 - 1e-9 <= s.time <= t1 + 1e-9:
            continue
        f = {k: np.asarray(s.fields[k], float) for k in ("x", "z", "vx", "vz", "rho", "p", "type")}
        row = np.floor(f["z"] / dz).astype(int)
        sel = np.where((f["type"] == FLUID) & (f["x"] > x0) & (f["x"] < x1) & (row >= 0) & (row < rows))[0]
        a = x_accelerations(f["x"], f["z"], f["vx"], f["vz"], f["rho"], f["p"], f["type"], sel, prm)
        for k in range(len(TERMS)):
            acc[k] += np.bincount(row[sel], weights=a[k], minlength=rows)
        count += np.bincount(row[sel], minlength=rows)
        u = np.bincount(row[sel], weights=f["vx"][sel], minlength=rows) / np.maximum(
            np.bincount(row[sel], minlength=rows), 1)
        first = first or (s.time, u)
        last = (s.time, u)
        used += 1
    if used < 2:
        raise SystemExit(f"row_momentum: error: {case}: fewer than 2 snapshots in [{t0}, {t1}] s")
    observed = (last[1] - first[1]) / (last[0] - first[0])
    return Budget((np.arange(rows) + 0.5) * dz, acc / np.maximum(count, 1), observed, used)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("case_dir", type=Path)
    p.add_argument("--window", type=float, nargs=2, required=True, metavar=("T0", "T1"),
                   help="time window [s]: every snapshot in it is used")
    p.add_argument("--x0", type=float, default=3.0, help="box start along the flume [m] (default 3)")
    p.add_argument("--x1", type=float, default=8.0, help="box end [m] (default 8)")
    p.add_argument("--dz", type=float, default=0.05, help="row height [m] (default 0.05; use dp)")
    p.add_argument("--rows", type=int, default=10, help="rows from the bed z = 0 up (default 10)")
    a = p.parse_args(argv)
    b = row_budget(a.case_dir, a.window[0], a.window[1], a.x0, a.x1, a.dz, a.rows)
    print(f"{a.case_dir}: {b.snapshots} snapshots in [{a.window[0]:g}, {a.window[1]:g}] s, "
          f"x in [{a.x0:g}, {a.x1:g}] m; mean x-acceleration per row [mm/s^2]")
    print("z [m]  " + "  ".join(f"{t:>8s}" for t in TERMS) + "       sum  observed")
    for r in range(a.rows):
        v = 1000.0 * b.terms[:, r]
        print(f"{b.z[r]:5.3f}  " + "  ".join(f"{x:8.2f}" for x in v) + f"  {v.sum():8.2f}  {1000 * b.observed[r]:8.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The residual velocity field: SPH minus theory on a grid over the flume, at chosen instants.

Where a profile RMSE (Eqs. 34-35) says only that u or w at x_f is off at one instant, the residual
map shows what is off: a spurious wave (residual columns that travel at a wave speed), a mean-level
or current error (a residual that is uniform along the flume), or cells of a secondary circulation
(depth-coherent columns that stay put or drift with the current) (docs/postproc.md "Residual maps",
docs/validation.md §4). Velocities are measured as the velocity gauges measure them
(:func:`postproc.gauges.velocity_at_points`), the theory is the case's own
(:func:`postproc.reference.load_reference`), and only points at least h below the theoretical
surface d + eta(x, t) are kept (as the profiles of :mod:`postproc.compare`).
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

from .compare import nearest_snapshot
from .gauges import velocity_at_points
from .reference import CaseReference
from .runconf import KernelParams
from .snapshot import read_snapshot


def grid_points(x0: float, x1: float, dx: float, z0: float, z1: float, dz: float) -> np.ndarray:
    """(n, 2) points of the grid x0, x0 + dx, ... <= x1 by z0, z0 + dz, ... <= z1 (engine frame)."""
    if not (dx > 0 and dz > 0 and x1 >= x0 and z1 >= z0):
        raise ValueError(f"residual grid: expected dx, dz > 0 and x1 >= x0, z1 >= z0 "
                         f"(got x {x0}..{x1} step {dx}, z {z0}..{z1} step {dz})")
    xs = np.arange(x0, x1 + 1e-9 * dx, dx)
    zs = np.arange(z0, z1 + 1e-9 * dz, dz)
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    return np.column_stack([X.ravel(), Z.ravel()])


def residual_at(snapshot: Path, ref: CaseReference, params: KernelParams,
                points: np.ndarray) -> pd.DataFrame:
    """u, w of the SPH snapshot and of the theory at the points submerged by at least h, and their
    differences du = u - u_theory, dw = w - w_theory (one row per point; the snapshot's time)."""
    snap = read_snapshot(snapshot)
    t = float(snap.time)
    x, z = points[:, 0], points[:, 1]
    wet = z <= ref.depth + ref.eta(x, t) - params.h
    pts = points[wet]
    u, w = velocity_at_points(snap, pts, params)
    ut = ref.u(pts[:, 0], pts[:, 1], t)
    wt = ref.w(pts[:, 0], pts[:, 1], t)
    return pd.DataFrame({"time": t, "x": pts[:, 0], "z": pts[:, 1], "u": u, "u_theory": ut,
                         "w": w, "w_theory": wt, "du": u - ut, "dw": w - wt})


def residual_field(case_dir: Path, ref: CaseReference, params: KernelParams, times: Sequence[float],
                   points: np.ndarray) -> pd.DataFrame:
    """The residual at the snapshot nearest each requested time (rows of all of them)."""
    frames = [residual_at(nearest_snapshot(case_dir, t), ref, params, points) for t in times]
    return pd.concat(frames, ignore_index=True)


def residual_summary(df: pd.DataFrame) -> pd.DataFrame:
    """Per snapshot time: points, rms and largest |du|, |dw| and the mean du, dw (one row a time)."""
    g = df.groupby("time")
    return pd.DataFrame({
        "points": g.size(),
        "du_mean": g["du"].mean(), "du_rms": g["du"].apply(lambda v: float(np.sqrt(np.mean(v ** 2)))),
        "du_max": g["du"].apply(lambda v: float(np.abs(v).max())),
        "dw_mean": g["dw"].mean(), "dw_rms": g["dw"].apply(lambda v: float(np.sqrt(np.mean(v ** 2)))),
        "dw_max": g["dw"].apply(lambda v: float(np.abs(v).max())),
    }).reset_index()

"""Numerical flume against theory: the comparisons of the paper's Sections 4-5.

For a case directory (gencase + engine output) this module measures, with the gauges of
:mod:`postproc.gauges` and the theory of :mod:`postproc.reference`:

* the surface-elevation time series at a gauge against theory over a window, and its RMSE (Eq. 33);
* horizontal and vertical velocity profiles over depth at an instant, and their RMSE (Eqs. 34-35);
* the mean current profile over a time window with its standard deviation, against the target U_c(z).

What the paper measured for each kind of case (:func:`paper_protocol`):
- focused groups: eta at x_f over [t_f - 2 T_p, t_f + 2 T_p] (10-22 s); u(z) at x_f, t_f (16 s) and
  w(z) at x_f, t_f - 0.5 s (15.5 s), "where these values are close to maximum";
- regular waves: eta at mid-domain over the second half of the run (30-60 s for the paper's 60 s);
- irregular waves: eta at mid-domain over the last three quarters of the run (10-40 s of 40 s).
Mid-domain is half of the region before the damping zone (the paper's 5.5 m and 6 m).

Profile heights (the paper leaves them open): 40 points evenly from dp above the bed to h below the
theory's instantaneous surface d + eta(x, t). The RMSE of a profile is normalised by the maximum of
|theory| at those heights over every snapshot time of the run (the paper's "over all time").
Mean-current error: max over heights 0.05 d .. 0.95 d of |mean u - U_c| / |U_s|.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .gauges import SurfaceMethod, surface_profile, velocity_at_points
from .reference import CaseReference, load_reference
from .rmse import rmse_eta, rmse_profile
from .runconf import KernelParams, read_run_conf
from .snapshot import list_snapshots, read_snapshot

N_PROFILE_POINTS = 40


@dataclass(frozen=True)
class Protocol:
    """Where and when a case is compared with theory."""

    eta_x: float
    eta_window: tuple[float, float]
    profile_x: float | None = None
    u_time: float | None = None
    w_time: float | None = None


def case_document(case_dir: Path) -> dict:
    return json.loads((Path(case_dir) / "case.json").read_text(encoding="utf-8"))


def mid_domain(doc: dict) -> float:
    """Half of the measured region: the flume before its damping zone (or the whole flume)."""
    flume = doc["flume"]
    end = flume["damping"]["x0"] if flume.get("damping") else flume["length"]
    return 0.5 * (flume.get("x_inlet", 0.0) + end)


def paper_protocol(doc: dict) -> Protocol:
    """The paper's measurement protocol for the case's kind of sea (see the module docstring)."""
    waves, t_end = doc["waves"], float(doc["config"]["run"]["t_end"])
    kind = waves["kind"]
    if kind == "focused":
        tf, tp, xf = waves["t_focus"], waves["tp"], waves["x_focus"]
        return Protocol(eta_x=xf, eta_window=(tf - 2 * tp, tf + 2 * tp), profile_x=xf,
                        u_time=tf, w_time=tf - 0.5)
    if kind == "regular":
        return Protocol(eta_x=mid_domain(doc), eta_window=(0.5 * t_end, t_end))
    if kind == "irregular":
        return Protocol(eta_x=mid_domain(doc), eta_window=(0.25 * t_end, t_end))
    raise ValueError(f"case {doc.get('case_name')!r} has no waves to compare with theory")


def _snapshots(case_dir: Path) -> list[Path]:
    snaps = list_snapshots(case_dir)
    if not snaps:
        raise ValueError(f"{case_dir}/out: no snapshots")
    return snaps


def eta_series(case_dir: Path, ref: CaseReference, x: float, params: KernelParams,
               method: SurfaceMethod = SurfaceMethod()) -> pd.DataFrame:
    """Measured and theoretical eta at x for every snapshot: columns time, eta, eta_theory."""
    rows = []
    for path in _snapshots(case_dir):
        s = read_snapshot(path)
        rows.append((s.time, float(surface_profile(s, [x], params, method)[0])))
    df = pd.DataFrame(rows, columns=["time", "eta"])
    df["eta_theory"] = ref.eta(x, df["time"].to_numpy())
    return df


def window(df: pd.DataFrame, t0: float, t1: float) -> pd.DataFrame:
    sel = df[(df["time"] >= t0 - 1e-9) & (df["time"] <= t1 + 1e-9)]
    if len(sel) < 2:
        raise ValueError(f"fewer than 2 snapshots in the window [{t0}, {t1}] s")
    return sel


def nearest_snapshot(case_dir: Path, t: float) -> Path:
    snaps = _snapshots(case_dir)
    times = [read_snapshot(p).time for p in snaps]
    i = int(np.argmin(np.abs(np.asarray(times) - t)))
    if abs(times[i] - t) > 0.1:
        raise ValueError(f"no snapshot within 0.1 s of t = {t} s (nearest {times[i]} s)")
    return snaps[i]


def profile_heights(ref: CaseReference, x: float, t: float, params: KernelParams) -> np.ndarray:
    top = ref.depth + float(ref.eta(x, t)) - params.h
    return np.linspace(params.dp, top, N_PROFILE_POINTS)


def velocity_profile_vs_theory(case_dir: Path, ref: CaseReference, x: float, t: float,
                               component: str, params: KernelParams) -> tuple[pd.DataFrame, float]:
    """Measured and theoretical u or w over depth at the snapshot nearest t; and the normaliser
    max_{j,t} |theory| over all snapshot times of the run (Eqs. 34-35)."""
    snap = read_snapshot(nearest_snapshot(case_dir, t))
    zs = profile_heights(ref, x, snap.time, params)
    u, w = velocity_at_points(snap, np.column_stack([np.full_like(zs, x), zs]), params)
    theory_fn = ref.u if component == "u" else ref.w
    measured = u if component == "u" else w
    times = np.array([read_snapshot(p).time for p in _snapshots(case_dir)])
    all_t = theory_fn(x, zs[None, :], times[:, None])
    df = pd.DataFrame({"z": zs, component: measured, f"{component}_theory": theory_fn(x, zs, snap.time)})
    df.attrs["time"] = snap.time
    return df, float(np.abs(all_t).max())


def mean_current_profile(case_dir: Path, ref: CaseReference, x: float, t0: float, t1: float,
                         params: KernelParams, n: int = 20) -> pd.DataFrame:
    """Mean and standard deviation of u over snapshots in [t0, t1] at heights 0.05 d .. 0.95 d,
    beside the target U_c(z) (the paper's Figs. 13-15)."""
    zs = np.linspace(0.05 * ref.depth, 0.95 * ref.depth, n)
    pts = np.column_stack([np.full_like(zs, x), zs])
    samples = []
    for path in _snapshots(case_dir):
        s = read_snapshot(path)
        if t0 - 1e-9 <= s.time <= t1 + 1e-9:
            samples.append(velocity_at_points(s, pts, params)[0])
    if len(samples) < 2:
        raise ValueError(f"fewer than 2 snapshots in [{t0}, {t1}] s")
    u = np.asarray(samples)
    target = np.asarray(ref.field.current_u(zs - ref.depth), dtype=float)
    return pd.DataFrame({"z": zs, "u_mean": u.mean(axis=0), "u_std": u.std(axis=0), "u_target": target})


def current_error(profile: pd.DataFrame, surface_velocity: float) -> float:
    """max_j |mean u - U_c| / |U_s| (the issue's 5 % and 3 % criteria)."""
    return float(np.abs(profile["u_mean"] - profile["u_target"]).max() / abs(surface_velocity))


def compare_case(case_dir: str | Path, protocol: Protocol | None = None,
                 method: SurfaceMethod = SurfaceMethod()) -> dict:
    """Every RMSE of the paper's tables for one case: {'rmse_eta', 'rmse_vx', 'rmse_vz'} plus the
    series and profiles (DataFrames) they came from."""
    case_dir = Path(case_dir)
    doc = case_document(case_dir)
    protocol = protocol or paper_protocol(doc)
    params = KernelParams.from_conf(read_run_conf(case_dir / "run.conf"))
    ref = load_reference(case_dir)
    series = eta_series(case_dir, ref, protocol.eta_x, params, method)
    w = window(series, *protocol.eta_window)
    out: dict = {"protocol": protocol, "eta_series": series,
                 "rmse_eta": rmse_eta(w["eta"], w["eta_theory"])}
    if protocol.profile_x is not None:
        for comp, t in (("u", protocol.u_time), ("w", protocol.w_time)):
            prof, norm = velocity_profile_vs_theory(case_dir, ref, protocol.profile_x, t, comp, params)
            out[f"{comp}_profile"] = prof
            out[f"rmse_v{'x' if comp == 'u' else 'z'}"] = rmse_profile(prof[comp], prof[f"{comp}_theory"], norm)
    return out

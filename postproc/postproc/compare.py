"""Numerical flume against theory: the comparisons of the paper's Sections 4-5.

For a case directory (gencase + engine output) this module measures, with the gauges of
:mod:`postproc.gauges` and the theory of :mod:`postproc.reference`:

* the surface-elevation time series at a gauge against theory over a window, and its RMSE (Eq. 33);
* horizontal and vertical velocity profiles over depth at an instant, and their RMSE (Eqs. 34-35);
* the velocity gauge's u and w time series over eta's window, and their RMSE (Eqs. 34-35's
  normalisation over the window; not in the paper);
* the mean current profile over a time window with its standard deviation, against the target U_c(z).

What the paper measured for each kind of case (:func:`paper_protocol`):
- focused groups: eta at x_f over [t_f - 2 T_p, t_f + 2 T_p] (10-22 s); u(z) at x_f, t_f (16 s) and
  w(z) at x_f, t_f - 0.5 s (15.5 s), "where these values are close to maximum";
- regular waves: eta at mid-domain over the second half of the run (30-60 s for the paper's 60 s);
- irregular waves: eta at mid-domain over the last three quarters of the run (10-40 s of 40 s).
Mid-domain is half of the region before the damping zone (the paper's 5.5 m and 6 m).

Profile heights (the paper leaves them open): 40 points evenly from dp above the bed to h below the
theory's instantaneous surface d + eta(x, t). The RMSE of a profile is normalised by the maximum of
|theory| at those heights over every time of the eta series (the paper's "over all time").

The eta and velocity-gauge series come from the engine's in-run probes when the case has probes at
those points (:func:`probe_series`; the same method, equal to round-off), else from the snapshots.
Mean-current error: max over heights 0.05 d .. 0.95 d of |mean u - U_c| / |U_s|.

Besides the RMSE, :func:`compare_case` returns every data set the paper's figures draw (written as CSV
by ``postproc compare``, drawn by :mod:`postproc.figures`, docs/postproc.md "Figures"):
- the velocity time series at the velocity gauge VG (x = eta_x, z/d = -0.5 for the regular wave, -1/3
  otherwise: Figs. 8-10 (c, d));
- the surface profile eta(x) at t_f from x_inlet + 0.2 m to the end of the measured region less 0.2 m
  (the paper's 0.2-10.8 m, Figs. 10, 18-23 (b));
- the inlet's u(z) at t = 0 and t_f - 1.75 s (the paper's 14.25 s, Fig. 17), measured on the fluid
  2h downstream of the inlet interface (full kernel support, no buffer particle in it).
For a current-only case :func:`compare_current_case` gives the mean current profile with its standard
deviation over the whole run at mid-domain (Figs. 13, 16), over the run's four quarters (Fig. 14), and
at five sections x_inlet + 0.2 m, 3/11, 1/2, 8/11 of the region, its end less 0.2 m (Fig. 15).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .gauges import (PAPER_SETTINGS_FRACTION, FluidCloud, SurfaceMethod, load_case_gauges, surface_profile,
                     surface_profiles, velocity_at_points)
from .probes import case_probes
from .reference import CaseReference, load_reference, stream_function_eta
from .rmse import eta_level_offset, rmse_eta, rmse_eta_level_removed, rmse_profile, rmse_series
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
    vg_z: float | None = None            # velocity gauge height (engine frame) at x = eta_x
    eta_profile_time: float | None = None
    eta_profile_range: tuple[float, float] | None = None
    inlet_times: tuple[float, ...] = ()


@dataclass(frozen=True)
class CurrentProtocol:
    """Where and when a current-only case is compared with its target profile (paper Section 4.4)."""

    x_mid: float
    window: tuple[float, float]
    windows: tuple[tuple[float, float], ...]
    sections: tuple[float, ...]


def case_document(case_dir: Path) -> dict:
    return json.loads((Path(case_dir) / "case.json").read_text(encoding="utf-8"))


def mid_domain(doc: dict) -> float:
    """Half of the measured region: the flume before its damping zone (or the whole flume)."""
    flume = doc["flume"]
    end = flume["damping"]["x0"] if flume.get("damping") else flume["length"]
    return 0.5 * (_x_start(flume) + end)


def measured_region(doc: dict) -> tuple[float, float]:
    """(start, end) of the flume before its damping zone (the paper's 0-11 m or 0-12 m)."""
    flume = doc["flume"]
    end = flume["damping"]["x0"] if flume.get("damping") else flume["length"]
    return _x_start(flume), float(end)


def _x_start(flume: dict) -> float:
    """The inlet interface of a flume; 0 (the left wall) for a tank, whose case.json has x_inlet null."""
    x = flume.get("x_inlet")
    return 0.0 if x is None else float(x)


def paper_protocol(doc: dict) -> Protocol:
    """The paper's measurement protocol for the case's kind of sea (see the module docstring)."""
    waves, t_end = doc["waves"], float(doc["config"]["run"]["t_end"])
    depth = float(doc["flume"]["depth"])
    kind = waves["kind"]
    x0, x1 = measured_region(doc)
    if kind == "focused":
        tf, tp, xf = waves["t_focus"], waves["tp"], waves["x_focus"]
        return Protocol(eta_x=xf, eta_window=(tf - 2 * tp, tf + 2 * tp), profile_x=xf,
                        u_time=tf, w_time=tf - 0.5, vg_z=depth * (1 - 1 / 3), eta_profile_time=tf,
                        eta_profile_range=(x0 + 0.2, x1 - 0.2), inlet_times=(0.0, tf - 1.75))
    if kind == "regular":
        return Protocol(eta_x=mid_domain(doc), eta_window=(0.5 * t_end, t_end), vg_z=0.5 * depth)
    if kind == "irregular":
        return Protocol(eta_x=mid_domain(doc), eta_window=(0.25 * t_end, t_end), vg_z=depth * (1 - 1 / 3))
    raise ValueError(f"case {doc.get('case_name')!r} has no waves to compare with theory")


def current_protocol(doc: dict) -> CurrentProtocol:
    """Paper Section 4.4: the whole run at mid-domain, its four quarters, five sections along the flume."""
    t_end = float(doc["config"]["run"]["t_end"])
    x0, x1 = measured_region(doc)
    span = x1 - x0
    quarters = tuple((t_end * k / 4, t_end * (k + 1) / 4) for k in range(4))
    sections = (x0 + 0.2, x0 + span * 3 / 11, x0 + span / 2, x0 + span * 8 / 11, x1 - 0.2)
    return CurrentProtocol(x_mid=mid_domain(doc), window=(0.0, t_end), windows=quarters, sections=sections)


def _snapshots(case_dir: Path) -> list[Path]:
    snaps = list_snapshots(case_dir)
    if not snaps:
        raise ValueError(f"{case_dir}/out: no snapshots")
    return snaps


def eta_series(case_dir: Path, ref: CaseReference, x: float, params: KernelParams,
               method: SurfaceMethod = SurfaceMethod()) -> pd.DataFrame:
    """Measured and theoretical eta at x for every snapshot: columns time, eta, eta_theory."""
    return gauge_series(case_dir, ref, x, None, params, method)[0]


def gauge_series(case_dir: Path, ref: CaseReference, x: float, vg_z: float | None, params: KernelParams,
                 method: SurfaceMethod = SurfaceMethod(),
                 alt_fraction: float | None = None) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """One pass over the snapshots: eta at x (time, eta, eta_theory; with alt_fraction also eta_alt,
    the same mass sums read at that threshold) and, with vg_z, the velocity gauge at (x, vg_z)
    (time, u, u_theory, w, w_theory; first-order corrected interpolation)."""
    fractions = [method.fraction] + ([alt_fraction] if alt_fraction is not None else [])
    rows, vel = [], []
    for path in _snapshots(case_dir):
        s = read_snapshot(path)
        cloud = FluidCloud.from_snapshot(s, params)
        rows.append((s.time, *surface_profiles(cloud, [x], params, fractions, method.dz_over_dp)[:, 0]))
        if vg_z is not None:
            u, w = velocity_at_points(cloud, np.array([[x, vg_z]]), params)
            vel.append((s.time, float(u[0]), float(w[0])))
    df = pd.DataFrame(rows, columns=["time", "eta"] + (["eta_alt"] if alt_fraction is not None else []))
    v = pd.DataFrame(vel, columns=["time", "u", "w"]) if vg_z is not None else None
    return _with_theory(ref, x, vg_z, df, v)


def _with_theory(ref: CaseReference, x: float, vg_z: float | None, eta: pd.DataFrame,
                 vel: pd.DataFrame | None) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """The measured series (time, eta[, eta_alt]) and (time, u, w) with the theory's columns: eta_theory
    at x; u_theory, w_theory at (x, vg_z), the velocity frame as time, u, u_theory, w, w_theory."""
    eta["eta_theory"] = ref.eta(x, eta["time"].to_numpy())
    if vel is None:
        return eta, None
    t = vel["time"].to_numpy()
    vel.insert(2, "u_theory", ref.u(x, vg_z, t))
    vel["w_theory"] = ref.w(x, vg_z, t)
    vel.attrs.update(x=x, z=vg_z)
    return eta, vel


def probe_series(case_dir: Path, ref: CaseReference, x: float, vg_z: float | None,
                 method: SurfaceMethod = SurfaceMethod()) -> tuple[pd.DataFrame, pd.DataFrame | None] | None:
    """gauge_series from the engine's in-run probes (out/probes.csv) instead of the snapshots, when the
    case has them: an eta gauge at x and, with vg_z, a velocity gauge at (x, vg_z) (case.json's gauges,
    to 1e-9 m), sampled by the engine with postproc's default surface method (the engine's probes use
    it; another --fraction or step needs the snapshots). The probes equal the snapshot gauges of the
    same steps to round-off (docs/engine.md "Probes"), at the probe rate. None when not available."""
    if method != SurfaceMethod():
        return None
    probes = case_probes(case_dir)
    if probes is None or len(probes) < 2:
        return None
    near = (lambda a, b: a is not None and b is not None and abs(a - b) <= 1e-9)
    gauges = load_case_gauges(case_dir)
    eta = next((g for g in gauges if g.kind == "eta" and near(g.x, x) and f"eta:{g.name}" in probes), None)
    vel = None
    if vg_z is not None:
        vel = next((g for g in gauges if g.kind == "velocity" and near(g.x, x) and near(g.z, vg_z)
                    and f"u:{g.name}" in probes), None)
        if vel is None:
            return None
    if eta is None:
        return None
    df = pd.DataFrame({"time": probes["time"], "eta": probes[f"eta:{eta.name}"]})
    v = (pd.DataFrame({"time": probes["time"], "u": probes[f"u:{vel.name}"], "w": probes[f"w:{vel.name}"]})
         if vel is not None else None)
    return _with_theory(ref, x, vg_z, df, v)


def eta_profile_vs_theory(case_dir: Path, ref: CaseReference, x0: float, x1: float, t: float,
                          params: KernelParams, method: SurfaceMethod = SurfaceMethod(),
                          n: int = 200) -> pd.DataFrame:
    """Surface profile eta(x) at the snapshot nearest t beside theory: columns x, eta, eta_theory."""
    snap = read_snapshot(nearest_snapshot(case_dir, t))
    xs = np.linspace(x0, x1, n)
    df = pd.DataFrame({"x": xs, "eta": surface_profile(snap, xs, params, method),
                       "eta_theory": ref.eta(xs, snap.time)})
    df.attrs["time"] = snap.time
    return df


def inlet_profiles(case_dir: Path, ref: CaseReference, x: float, times: tuple[float, ...],
                   params: KernelParams) -> pd.DataFrame:
    """Measured and theoretical u(z) at x for the snapshots nearest each time (long format: time,
    z, u, u_theory; ``time`` is the snapshot's)."""
    parts = []
    for t in times:
        snap = read_snapshot(nearest_snapshot(case_dir, t))
        zs = profile_heights(ref, x, snap.time, params)
        u, _ = velocity_at_points(snap, np.column_stack([np.full_like(zs, x), zs]), params)
        parts.append(pd.DataFrame({"time": snap.time, "z": zs, "u": u,
                                   "u_theory": ref.u(x, zs, snap.time)}))
    return pd.concat(parts, ignore_index=True)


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
                               component: str, params: KernelParams,
                               times: np.ndarray | None = None) -> tuple[pd.DataFrame, float]:
    """Measured and theoretical u or w over depth at the snapshot nearest t; and the normaliser
    max_{j,t} |theory| over all times of the run (Eqs. 34-35): ``times`` (compare_case: those of the
    eta series, the snapshots' or the probes'), by default the snapshot times."""
    snap = read_snapshot(nearest_snapshot(case_dir, t))
    zs = profile_heights(ref, x, snap.time, params)
    u, w = velocity_at_points(snap, np.column_stack([np.full_like(zs, x), zs]), params)
    theory_fn = ref.u if component == "u" else ref.w
    measured = u if component == "u" else w
    if times is None:
        times = np.array([read_snapshot(p).time for p in _snapshots(case_dir)])
    all_t = theory_fn(x, zs[None, :], np.asarray(times)[:, None])
    df = pd.DataFrame({"z": zs, component: measured, f"{component}_theory": theory_fn(x, zs, snap.time)})
    df.attrs["time"] = snap.time
    return df, float(np.abs(all_t).max())


def current_heights(ref: CaseReference, n: int = 20) -> np.ndarray:
    """Heights of a mean-current profile: n points 0.05 d .. 0.95 d (engine frame)."""
    return np.linspace(0.05 * ref.depth, 0.95 * ref.depth, n)


def sample_u(case_dir: Path, xs: tuple[float, ...], zs: np.ndarray, t0: float, t1: float,
             params: KernelParams) -> tuple[np.ndarray, np.ndarray]:
    """u at every (x, z) for the snapshots in [t0, t1]: (times (T,), u (T, len(xs), len(zs)))."""
    pts = np.array([(x, z) for x in xs for z in zs])
    times, samples = [], []
    for path in _snapshots(case_dir):
        s = read_snapshot(path)
        if t0 - 1e-9 <= s.time <= t1 + 1e-9:
            times.append(s.time)
            samples.append(velocity_at_points(s, pts, params)[0].reshape(len(xs), len(zs)))
    if len(samples) < 2:
        raise ValueError(f"fewer than 2 snapshots in [{t0}, {t1}] s")
    return np.asarray(times), np.asarray(samples)


def _profile_stats(u: np.ndarray, zs: np.ndarray, target: np.ndarray) -> pd.DataFrame:
    """u: (T, len(zs)) samples -> z, u_mean, u_std (population), u_target."""
    return pd.DataFrame({"z": zs, "u_mean": u.mean(axis=0), "u_std": u.std(axis=0), "u_target": target})


def mean_current_profile(case_dir: Path, ref: CaseReference, x: float, t0: float, t1: float,
                         params: KernelParams, n: int = 20) -> pd.DataFrame:
    """Mean and standard deviation of u over snapshots in [t0, t1] at heights 0.05 d .. 0.95 d,
    beside the target U_c(z) (the paper's Figs. 13-15)."""
    zs = current_heights(ref, n)
    _, u = sample_u(case_dir, (x,), zs, t0, t1, params)
    target = np.asarray(ref.field.current_u(zs - ref.depth), dtype=float)
    return _profile_stats(u[:, 0, :], zs, target)


def compare_current_case(case_dir: str | Path, protocol: CurrentProtocol | None = None,
                         n: int = 20) -> dict:
    """A current-only case against its target profile (paper Section 4.4) in one pass over the
    snapshots: {'protocol', 'current_profile' (whole run, mid-domain), 'current_windows' (long: t0, t1,
    z, ...), 'current_sections' (long: x, z, ...), 'current_err' (of the whole-run profile)}."""
    case_dir = Path(case_dir)
    doc = case_document(case_dir)
    protocol = protocol or current_protocol(doc)
    params = KernelParams.from_conf(read_run_conf(case_dir / "run.conf"))
    ref = load_reference(case_dir)
    us = float(doc["current"].get("surface_velocity", 0.0))
    if doc["current"].get("kind", "none") == "none" or us == 0.0:
        raise ValueError(f"case {doc.get('case_name')!r} has no current to compare with a target profile")
    zs = current_heights(ref, n)
    target = np.asarray(ref.field.current_u(zs - ref.depth), dtype=float)
    xs = tuple(dict.fromkeys((protocol.x_mid, *protocol.sections)))
    times, u = sample_u(case_dir, xs, zs, *protocol.window, params)
    mid = _profile_stats(u[:, 0, :], zs, target)
    wins = []
    for t0, t1 in protocol.windows:
        sel = (times >= t0 - 1e-9) & (times <= t1 + 1e-9)
        if sel.sum() < 2:
            raise ValueError(f"fewer than 2 snapshots in the window [{t0}, {t1}] s")
        wins.append(_profile_stats(u[sel, 0, :], zs, target).assign(t0=t0, t1=t1))
    secs = [_profile_stats(u[:, xs.index(x), :], zs, target).assign(x=x) for x in protocol.sections]
    order = ["t0", "t1", "z", "u_mean", "u_std", "u_target"]
    return {"protocol": protocol, "current_profile": mid,
            "current_windows": pd.concat(wins, ignore_index=True)[order],
            "current_sections": pd.concat(secs, ignore_index=True)[["x"] + order[2:]],
            "current_err": current_error(mid, us)}


def current_error(profile: pd.DataFrame, surface_velocity: float) -> float:
    """max_j |mean u - U_c| / |U_s| (the issue's 5 % and 3 % criteria)."""
    return float(np.abs(profile["u_mean"] - profile["u_target"]).max() / abs(surface_velocity))


def compare_case(case_dir: str | Path, protocol: Protocol | None = None,
                 method: SurfaceMethod = SurfaceMethod(),
                 alt_fraction: float | None = PAPER_SETTINGS_FRACTION) -> dict:
    """Every RMSE of the paper's tables for one case: {'rmse_eta', 'rmse_vx', 'rmse_vz'} plus the
    series and profiles (DataFrames) they came from. alt_fraction (None or method's own: not
    computed): RMSE(eta) and the level offset also with the surface read at that threshold
    ('rmse_eta_alt_threshold', 'eta_level_offset_alt_threshold_m'; docs/postproc.md), from the same
    mass sums."""
    case_dir = Path(case_dir)
    doc = case_document(case_dir)
    protocol = protocol or paper_protocol(doc)
    params = KernelParams.from_conf(read_run_conf(case_dir / "run.conf"))
    ref = load_reference(case_dir)
    if alt_fraction is not None and alt_fraction == method.fraction:
        alt_fraction = None
    # the series from the in-run probes where the case has them (no alternative threshold then: the
    # engine reads one); else from the snapshots
    from_probes = probe_series(case_dir, ref, protocol.eta_x, protocol.vg_z, method)
    if from_probes is not None:
        series, vel = from_probes
        alt_fraction = None
    else:
        series, vel = gauge_series(case_dir, ref, protocol.eta_x, protocol.vg_z, params, method, alt_fraction)
    # a regular wave on still water is also measured against the fully nonlinear wave of the same
    # H and T: the paper's second-order target lacks its amplitude dispersion (docs/validation.md)
    sf = stream_function_eta(case_dir)
    if sf is not None:
        series["eta_stream_function"] = sf(protocol.eta_x, series["time"].to_numpy())
    w = window(series, *protocol.eta_window)
    out: dict = {"protocol": protocol, "eta_series": series,
                 "series_source": "probes" if from_probes is not None else "snapshots",
                 "rmse_eta": rmse_eta(w["eta"], w["eta_theory"]),
                 "rmse_eta_level_removed": rmse_eta_level_removed(w["eta"], w["eta_theory"]),
                 "eta_level_offset_m": eta_level_offset(w["eta"], w["eta_theory"])}
    if sf is not None:
        out["rmse_eta_stream_function"] = rmse_eta(w["eta"], w["eta_stream_function"])
    if alt_fraction is not None:
        out["alt_threshold"] = alt_fraction
        out["rmse_eta_alt_threshold"] = rmse_eta(w["eta_alt"], w["eta_theory"])
        out["eta_level_offset_alt_threshold_m"] = eta_level_offset(w["eta_alt"], w["eta_theory"])
    if vel is not None:
        out["vel_series"] = vel
        wv = window(vel, *protocol.eta_window)  # the velocity gauge over eta's window
        out["rmse_vx_gauge"] = rmse_series(wv["u"], wv["u_theory"])
        out["rmse_vz_gauge"] = rmse_series(wv["w"], wv["w_theory"])
    if protocol.eta_profile_time is not None and protocol.eta_profile_range is not None:
        out["eta_profile"] = eta_profile_vs_theory(case_dir, ref, *protocol.eta_profile_range,
                                                   protocol.eta_profile_time, params, method)
    if protocol.inlet_times:
        x_in = float(doc["flume"].get("x_inlet", 0.0)) + 2 * params.h
        out["inlet_profile"] = inlet_profiles(case_dir, ref, x_in, protocol.inlet_times, params)
        out["inlet_x"] = x_in
    if protocol.profile_x is not None:
        for comp, t in (("u", protocol.u_time), ("w", protocol.w_time)):
            prof, norm = velocity_profile_vs_theory(case_dir, ref, protocol.profile_x, t, comp, params,
                                                    series["time"].to_numpy())
            out[f"{comp}_profile"] = prof
            out[f"rmse_v{'x' if comp == 'u' else 'z'}"] = rmse_profile(prof[comp], prof[f"{comp}_theory"], norm)
    return out

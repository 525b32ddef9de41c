"""Numerical gauges: surface elevation and velocity from a particle snapshot.

All gauges work in the engine frame (bed at z = 0, still surface at z = d, see
docs/formats.md) on the *fluid* particles (type 0) only, with the quintic Wendland
kernel (Eq. 3) and the run's smoothing length h.  The methods are documented in
docs/postproc.md; in short:

* surface elevation at x: walk up the vertical line at x in steps of ``dz`` and evaluate
  the kernel mass sum  sigma(z) = sum_b m_b W(r - r_b, h)  (Eq. 2 with A = 1, i.e. the SPH
  density estimate, particle masses from run.conf).  Starting from the first height where
  sigma >= fraction * rho0 (inside the water), the surface is the first height above it
  where sigma falls below fraction * rho0, interpolated linearly between the two steps.
  eta = z_surface - d.  The default fraction 0.52 (CALIBRATED_FRACTION) reads the level of the
  engine's still water once its particles have moved (disordered surface layer) to 0.001 dp at
  dp = 0.02 m; 0.5 (LATTICE_FRACTION) is exact on a perfect or randomly jittered lattice, where 0.52
  reads 0.055 dp low. Calibration: docs/postproc.md, tests/postproc/calibrate_surface_gauge.py.
* velocity at (x, z): first-order corrected kernel interpolation (the kernel-weighted linear fit
  of :func:`velocity_at_points`), falling back to the Shepard average
  v(x, z) = sum_b V_b v_b W / sum_b V_b W  with V_b = m_b / rho_b where the fit is singular;
  NaN when no fluid particle lies within 2h.

Neighbour search uses scipy's cKDTree (O(N log N)), never an all-pairs loop.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np
import pandas as pd
from scipy.spatial import cKDTree

from .physics import wendland_2d
from .runconf import KernelParams
from .snapshot import Snapshot, read_snapshot

#: query points evaluated per batch (bounds the memory of the neighbour lists)
_BATCH_POINTS = 20000


#: threshold fraction unbiased on the engine's disordered still water (docs/postproc.md, calibration)
CALIBRATED_FRACTION = 0.52
#: threshold fraction exact on a perfect (or randomly jittered) particle lattice
LATTICE_FRACTION = 0.5
#: threshold fraction unbiased on the still tank at the paper's depth and speed of sound (1.5 m,
#: c0 109.6 m/s, dp 0.02 m: docs/postproc.md "At the paper's settings"); postproc compare also
#: reports RMSE(eta) read at it (rmse_eta_alt_threshold)
PAPER_SETTINGS_FRACTION = 0.505


@dataclass(frozen=True)
class SurfaceMethod:
    """Parameters of the kernel mass-sum surface detection.

    fraction: the surface is where sum_b m_b W falls below ``fraction * rho0``.
    dz_over_dp: step along the vertical line, as a fraction of dp.
    """

    fraction: float = CALIBRATED_FRACTION
    dz_over_dp: float = 0.125

    def __post_init__(self) -> None:
        if not 0.0 < self.fraction < 1.0:
            raise ValueError(f"surface fraction must be in (0, 1), got {self.fraction}")
        if not 0.0 < self.dz_over_dp <= 0.5:
            raise ValueError(f"dz_over_dp must be in (0, 0.5], got {self.dz_over_dp}")


@dataclass(frozen=True)
class FluidCloud:
    """The fluid particles of one snapshot with a k-d tree over their positions."""

    x: np.ndarray
    z: np.ndarray
    vx: np.ndarray | None
    vz: np.ndarray | None
    rho: np.ndarray | None
    mass: float
    tree: cKDTree | None  # None when there is no fluid particle

    @staticmethod
    def from_snapshot(snap: Snapshot, params: KernelParams) -> "FluidCloud":
        sel = snap["type"] == 0 if snap.has("type") else slice(None)

        def pick(name: str) -> np.ndarray | None:
            return np.asarray(snap[name][sel], dtype=np.float64) if snap.has(name) else None

        x, z = pick("x"), pick("z")
        if x is None or z is None:
            raise KeyError(f"{_where(snap)}: gauges need fields x and z")
        tree = cKDTree(np.column_stack([x, z])) if x.size else None
        return FluidCloud(x=x, z=z, vx=pick("vx"), vz=pick("vz"), rho=pick("rho"),
                          mass=params.mass_fluid, tree=tree)


def _where(snap: Snapshot) -> str:
    return snap.path.name if snap.path is not None else "snapshot"


def _cloud(source: Snapshot | FluidCloud, params: KernelParams) -> FluidCloud:
    return source if isinstance(source, FluidCloud) else FluidCloud.from_snapshot(source, params)


def _pairs(cloud: FluidCloud, points: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(point index, particle index, distance) for all pairs closer than 2h."""
    if cloud.tree is None or len(points) == 0:
        e = np.zeros(0, dtype=np.intp)
        return e, e, np.zeros(0)
    qt = cKDTree(points)
    m = qt.sparse_distance_matrix(cloud.tree, 2.0 * h, output_type="ndarray")
    return m["i"].astype(np.intp), m["j"].astype(np.intp), m["v"]


def kernel_mass_sum(source: Snapshot | FluidCloud, points: np.ndarray,
                    params: KernelParams) -> np.ndarray:
    """sigma(r) = sum_b m_b W(r - r_b, h) over fluid particles at each point (N x 2 array)."""
    cloud = _cloud(source, params)
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    out = np.zeros(len(pts))
    for s in range(0, len(pts), _BATCH_POINTS):
        chunk = pts[s:s + _BATCH_POINTS]
        i, _, r = _pairs(cloud, chunk, params.h)
        out[s:s + len(chunk)] = np.bincount(i, weights=cloud.mass * wendland_2d(r, params.h),
                                            minlength=len(chunk))
    return out


def _first_downcrossing(zs: np.ndarray, sigma: np.ndarray, threshold: float) -> float:
    """Height where sigma first falls below threshold after first reaching it (NaN if never wet)."""
    wet = sigma >= threshold
    if not wet.any():
        return math.nan
    k0 = int(np.argmax(wet))
    dry_after = np.flatnonzero(~wet[k0:])
    if dry_after.size == 0:
        return math.nan  # cannot happen when the column extends 2h above the top particle
    k = k0 + int(dry_after[0])
    s0, s1 = sigma[k - 1], sigma[k]
    frac = (s0 - threshold) / (s0 - s1)  # linear interpolation between the two steps
    return float(zs[k - 1] + frac * (zs[k] - zs[k - 1]))


def _surface_columns(cloud: FluidCloud, xq: np.ndarray, params: KernelParams,
                     method: SurfaceMethod) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The vertical lines of :func:`surface_profile`: (heights, sigma at them, points per line)."""
    h, dz = params.h, method.dz_over_dp * params.dp
    order = np.argsort(cloud.x, kind="stable")
    xs_sorted, zs_sorted = cloud.x[order], cloud.z[order]
    lo_idx = np.searchsorted(xs_sorted, xq - 2 * h, side="right")
    hi_idx = np.searchsorted(xs_sorted, xq + 2 * h, side="left")
    columns: list[np.ndarray] = []
    for a, b in zip(lo_idx, hi_idx):
        if b <= a:
            columns.append(np.zeros(0))
            continue
        zc = zs_sorted[a:b]
        zlo, zhi = float(zc.min()), float(zc.max()) + 2 * h
        nz = int(math.ceil((zhi - zlo) / dz)) + 1
        columns.append(zlo + dz * np.arange(nz))
    counts = np.array([c.size for c in columns], dtype=np.intp)
    if counts.sum() == 0:
        return np.zeros(0), np.zeros(0), counts
    zall = np.concatenate(columns)
    sigma = kernel_mass_sum(cloud, np.column_stack([np.repeat(xq, counts), zall]), params)
    return zall, sigma, counts


def surface_profiles(source: Snapshot | FluidCloud, xs: Sequence[float] | np.ndarray,
                     params: KernelParams, fractions: Sequence[float],
                     dz_over_dp: float = SurfaceMethod.dz_over_dp) -> np.ndarray:
    """eta(x) for several threshold fractions from one evaluation of the mass sum: (len(fractions),
    len(xs)); NaN where dry. What the calibration of the fraction uses (docs/postproc.md)."""
    for f in fractions:
        SurfaceMethod(fraction=f, dz_over_dp=dz_over_dp)  # validates
    cloud = _cloud(source, params)
    xq = np.atleast_1d(np.asarray(xs, dtype=np.float64))
    eta = np.full((len(fractions), xq.size), math.nan)
    if cloud.tree is None:
        return eta
    zall, sigma, counts = _surface_columns(cloud, xq, params, SurfaceMethod(dz_over_dp=dz_over_dp))
    starts = np.concatenate([[0], np.cumsum(counts)])
    for i, f in enumerate(fractions):
        threshold = f * params.rho0
        for k in range(xq.size):
            if counts[k]:
                sl = slice(starts[k], starts[k + 1])
                eta[i, k] = _first_downcrossing(zall[sl], sigma[sl], threshold) - params.still_water_level
    return eta


def surface_profile(source: Snapshot | FluidCloud, xs: Sequence[float] | np.ndarray,
                    params: KernelParams, method: SurfaceMethod = SurfaceMethod()) -> np.ndarray:
    """Surface elevation eta(x) = z_surface(x) - d at each x (vectorised); NaN where dry.

    For each x the vertical line runs from the lowest fluid particle within 2h of the
    line to 2h above the highest one, in steps of ``method.dz_over_dp * dp``.
    """
    return surface_profiles(source, xs, params, [method.fraction], method.dz_over_dp)[0]


def surface_elevation(source: Snapshot | FluidCloud, x: float, params: KernelParams,
                      method: SurfaceMethod = SurfaceMethod()) -> float:
    """Surface elevation eta = z_surface - d at one x (NaN where there is no water)."""
    return float(surface_profile(source, [x], params, method)[0])


#: below this determinant of the normalised linear-fit matrix the velocity gauge falls back to Shepard
LINEAR_FIT_DET_MIN = 1e-3


def velocity_at_points(source: Snapshot | FluidCloud, points: np.ndarray,
                       params: KernelParams, correction: str = "linear") -> tuple[np.ndarray, np.ndarray]:
    """Kernel-interpolated (u, w) at each point (N x 2 array of x, z); NaN where no fluid within 2h.

    correction = "shepard": v(r) = sum_b V_b v_b W / sum_b V_b W,  V_b = m_b / rho_b (Eq. 2 normalised;
    exact for a constant field, biased by a gradient where the support is one-sided, near the bed and
    the surface).
    correction = "linear" (default): first-order corrected interpolation, the kernel-weighted least
    squares fit of v(r) ~ v0 + (r_b - r) . grad v over the neighbours, i.e. solve
        sum_b V_b W [1, d_b] [1, d_b]^T (v0, grad v) = sum_b V_b W [1, d_b] v_b,  d_b = (r_b - r)/h,
    and report v0. Exact for any linear field wherever the neighbours span two dimensions, so a
    sheared current is read without bias next to the bed. Where the normalised matrix has
    det < LINEAR_FIT_DET_MIN (too few or collinear neighbours) the point falls back to Shepard.
    """
    if correction not in ("linear", "shepard"):
        raise ValueError(f"correction must be 'linear' or 'shepard', got {correction!r}")
    cloud = _cloud(source, params)
    if cloud.vx is None or cloud.vz is None or cloud.rho is None:
        raise KeyError("velocity gauges need fields vx, vz and rho")
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    u = np.full(len(pts), math.nan)
    w = np.full(len(pts), math.nan)
    for s in range(0, len(pts), _BATCH_POINTS):
        chunk = pts[s:s + _BATCH_POINTS]
        n = len(chunk)
        i, j, r = _pairs(cloud, chunk, params.h)
        vw = cloud.mass / cloud.rho[j] * wendland_2d(r, params.h)

        def total(weights: np.ndarray) -> np.ndarray:
            return np.bincount(i, weights=weights, minlength=n)

        den = total(vw)
        ok = den > 0
        su, sw = total(vw * cloud.vx[j]), total(vw * cloud.vz[j])
        us, ws = np.full(n, math.nan), np.full(n, math.nan)
        us[ok], ws[ok] = su[ok] / den[ok], sw[ok] / den[ok]
        if correction == "linear" and ok.any():
            dx = (cloud.x[j] - chunk[i, 0]) / params.h
            dz = (cloud.z[j] - chunk[i, 1]) / params.h
            m = np.empty((n, 3, 3))
            basis = (np.ones_like(dx), dx, dz)
            for a in range(3):
                for b in range(a, 3):
                    m[:, a, b] = m[:, b, a] = total(vw * basis[a] * basis[b])
            rhs = np.stack([np.stack([total(vw * bas * f) for bas in basis], axis=1)
                            for f in (cloud.vx[j], cloud.vz[j])], axis=2)  # (n, 3, 2)
            with np.errstate(invalid="ignore", divide="ignore"):
                norm = np.where(ok, den, 1.0)[:, None, None]
                fit = ok & (np.abs(np.linalg.det(m / norm)) >= LINEAR_FIT_DET_MIN)
            if fit.any():
                sol = np.linalg.solve(m[fit], rhs[fit])  # (k, 3, 2): value and gradient per field
                us[fit], ws[fit] = sol[:, 0, 0], sol[:, 0, 1]
        u[s:s + n], w[s:s + n] = us, ws
    return u, w


def velocity_at(source: Snapshot | FluidCloud, x: float, z: float,
                params: KernelParams, correction: str = "linear") -> tuple[float, float]:
    """Horizontal and vertical velocity (u, w) at (x, z) in the engine frame."""
    u, w = velocity_at_points(source, np.array([[x, z]]), params, correction)
    return float(u[0]), float(w[0])


def velocity_profile(source: Snapshot | FluidCloud, x: float, zs: Sequence[float] | np.ndarray,
                     params: KernelParams, correction: str = "linear") -> tuple[np.ndarray, np.ndarray]:
    """Velocity profiles u(z), w(z) on the vertical line at x."""
    zq = np.atleast_1d(np.asarray(zs, dtype=np.float64))
    return velocity_at_points(source, np.column_stack([np.full(zq.shape, float(x)), zq]), params,
                              correction)


# ---------------------------------------------------------------- time series


@dataclass(frozen=True)
class Gauge:
    """A gauge: ``kind`` "eta" (surface elevation at x) or "velocity" (u, w at (x, z))."""

    name: str
    kind: str
    x: float
    z: float | None = None

    def __post_init__(self) -> None:
        if self.kind not in ("eta", "velocity"):
            raise ValueError(f"gauge {self.name!r}: kind must be 'eta' or 'velocity', got {self.kind!r}")
        if self.kind == "velocity" and self.z is None:
            raise ValueError(f"gauge {self.name!r}: a velocity gauge needs z")

    @property
    def columns(self) -> tuple[str, ...]:
        """CSV column names of this gauge: ``eta:NAME`` or ``u:NAME``, ``w:NAME``."""
        return (f"eta:{self.name}",) if self.kind == "eta" else (f"u:{self.name}", f"w:{self.name}")


def eta_gauge(x: float) -> Gauge:
    """A surface-elevation gauge named after its position (``x5.5``)."""
    return Gauge(name=f"x{x:g}", kind="eta", x=x)


def velocity_gauge(x: float, z: float) -> Gauge:
    """A velocity gauge named after its position (``x5.5_z0.3``)."""
    return Gauge(name=f"x{x:g}_z{z:g}", kind="velocity", x=x, z=z)


def load_case_gauges(case_dir: str | os.PathLike[str]) -> list[Gauge]:
    """Gauges listed under key "gauges" of CASE_DIR/case.json; [] if the file or key is absent."""
    path = Path(case_dir) / "case.json"
    if not path.exists():
        return []
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}:{e.lineno}: invalid JSON: {e.msg}") from None
    items = doc.get("gauges", []) if isinstance(doc, dict) else []
    if not isinstance(items, list):
        raise ValueError(f"{path}: key 'gauges' must be a list")
    gauges: list[Gauge] = []
    for k, g in enumerate(items):
        where = f"{path}: gauges[{k}]"
        if not isinstance(g, dict):
            raise ValueError(f"{where}: expected an object with name, kind, x[, z]")
        try:
            name, kind, x = str(g["name"]), str(g["kind"]), float(g["x"])
            z = float(g["z"]) if g.get("z") is not None else None
        except KeyError as e:
            raise ValueError(f"{where}: missing key {e.args[0]!r}") from None
        except (TypeError, ValueError):
            raise ValueError(f"{where}: x and z must be numbers") from None
        try:
            gauges.append(Gauge(name=name, kind=kind, x=x, z=z))
        except ValueError as e:
            raise ValueError(f"{where}: {e}") from None
    names = [g.name for g in gauges]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError(f"{path}: duplicate gauge names {sorted(dup)}")
    return gauges


def gauge_snapshot(snap: Snapshot, gauges: Sequence[Gauge], params: KernelParams,
                   method: SurfaceMethod = SurfaceMethod()) -> dict[str, float]:
    """All gauge readings of one snapshot, keyed by CSV column name."""
    cloud = FluidCloud.from_snapshot(snap, params)
    row: dict[str, float] = {"time": snap.time, "step": float(snap.step)}
    etas = [g for g in gauges if g.kind == "eta"]
    vels = [g for g in gauges if g.kind == "velocity"]
    if etas:
        values = surface_profile(cloud, [g.x for g in etas], params, method)
        row.update({g.columns[0]: float(v) for g, v in zip(etas, values)})
    if vels:
        u, w = velocity_at_points(cloud, np.array([[g.x, g.z] for g in vels]), params)
        for g, ui, wi in zip(vels, u, w):
            row[g.columns[0]], row[g.columns[1]] = float(ui), float(wi)
    return row


def gauge_time_series(paths: Iterable[Path], gauges: Sequence[Gauge], params: KernelParams,
                      method: SurfaceMethod = SurfaceMethod()) -> pd.DataFrame:
    """Gauge every snapshot in ``paths``: one row per snapshot (time, step, gauge columns)."""
    rows = [gauge_snapshot(read_snapshot(p), gauges, params, method) for p in paths]
    columns = ["time", "step"] + [c for g in gauges for c in g.columns]
    df = pd.DataFrame(rows, columns=columns)
    df["step"] = df["step"].astype("int64")
    return df


def method_metadata(params: KernelParams, method: SurfaceMethod, gauges: Sequence[Gauge]) -> dict:
    """Description of how the gauges were measured (written beside the CSV)."""
    return {
        "frame": "engine: bed at z = 0, still-water level at z = d; eta = z_surface - d",
        "kernel": "quintic Wendland (Eq. 3), support 2h",
        "particles": "fluid (type 0) only",
        "eta_method": (f"kernel mass sum sum_b m_b W < {method.fraction} * rho0 going up a vertical "
                       f"line in steps of {method.dz_over_dp} dp, linear interpolation"),
        "velocity_method": ("first-order corrected kernel interpolation (kernel-weighted linear fit, "
                            "V_b = m_b / rho_b; Shepard where the fit is singular)"),
        "surface_method": asdict(method),
        "params": asdict(params),
        "gauges": [asdict(g) for g in gauges],
    }

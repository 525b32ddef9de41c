"""Inlet series (what the engine reads at the inlet buffer) and the current-profile file.

- inlet_section_centres(): x of the vertical sections of the inlet buffer (centres of equal parts of
  x in [-n_layers dp, 0], x = 0 the inlet interface).
- model_heights(): the heights of an inlet model (open_boundary.inlet_model): "heights" (n heights,
  default_heights' rule) or "exact" (exact_heights(): theory at every buffer particle row, a dense
  piecewise-linear table of at most MAX_HEIGHTS heights, the engine's limit); resolve_model() turns
  the default "auto" into one of them (exact for power-law and table currents).
- default_heights(): heights (engine frame, m above the bed) at which u is imposed; the engine fits
  the exact parabola through three of them at every instant (paper Section 3.1, Fig. 6).
- reconstruct(): that profile-from-heights rule (1: constant, 2: straight line, 3: exact parabola,
  >= 4: piecewise linear, held constant outside the end heights), used for the error study.
- sample_interval(): the time step of the series (linear interpolation in time; rule below).
- strip_mean_surface(): the theory surface averaged over a level strip with the engine's triangular
  weight: the absorbing inlet's target and, for a strip ahead of the outlet, the outlet's
  (engine/src/physics/absorbing_boundary.h).
- write_inlet_files(): writes `inlet.dat` (format wcf-inlet 2, or 1 without a strip) and
  `current.dat` (wcf-current 1), both described in docs/formats.md sections 4 and 5. Everything is validated and computed before
  anything is written; files appear complete (temporary name, then rename).

Sampling rule: linear interpolation of a sinusoid of angular frequency omega sampled every dt errs by
at most 1 - cos(omega dt/2) ~ (omega dt)^2/8 of its amplitude, so dt = sqrt(8 eps)/omega_max with
eps = 1e-4 (0.01 % of the amplitude of the fastest mode, the Stokes second harmonic included), capped
at dt_max = 0.01 s; a series with no waves is constant and gets two rows.
"""
from __future__ import annotations

import math
import os
import pathlib
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .theory.currents import CurrentProfile
from .theory.kinematics import WaveField

FloatArray = NDArray[np.float64]

INLET_FORMAT = "wcf-inlet 2"  # with the strip column; "wcf-inlet 1" without (still read by the engine)
INLET_FORMAT_NO_STRIP = "wcf-inlet 1"
#: Gauss-Legendre points on each half of the strip's triangular weight (16: exact for polynomials
#: of degree 31 in x on each half, i.e. to round-off for a wave of length >= the strip)
STRIP_GAUSS_POINTS = 16
CURRENT_FORMAT = "wcf-current 1"
INTERP_EPS = 1e-4
DT_MAX = 0.01
#: default heights of the 3-height parabola, as fractions of the depth above the bed; chosen by
#: minimising the worst (over the paper's 12 cases) maximum error over the particle column
#: z in [-d + dp/2, 0] (docs/theory.md; optimise_fractions(metric="max", bed_offset=0.01) gives
#: 0.029, 0.616, 0.963, rounded here to 0.01)
DEFAULT_FRACTIONS_3 = (0.03, 0.62, 0.96)
#: the engine's limit on heights per section (engine/src/physics/inlet_profile.h)
MAX_HEIGHTS = 32
#: fewest heights of the "exact" model: the engine interpolates piecewise linearly from 4 heights on
MIN_EXACT_HEIGHTS = 4
CURRENT_PROFILE_TOL = 1e-4  # linear interpolation of current.dat errs by < tol * max|U|


class InletError(ValueError):
    """Bad input for the inlet series."""


# ------------------------------------------------------------------ geometry and heights
def inlet_section_centres(n_layers: int = 8, dp: float = 0.02, n_sections: int = 3) -> list[float]:
    """Centres of n_sections equal parts of the inlet buffer x in [-n_layers dp, 0] (x = 0 is the
    inlet interface, the start of the fluid domain), from the back of the buffer to the front."""
    if n_layers < 1 or n_sections < 1 or not (dp > 0.0):
        raise InletError(f"need n_layers >= 1, n_sections >= 1, dp > 0 (got {n_layers}, {n_sections}, {dp})")
    width = n_layers * dp
    return [-width + (j + 0.5) * width / n_sections for j in range(n_sections)]


def default_n_heights(field: WaveField) -> int:
    """1 where the column is uniform in z (no waves on no or uniform current), else 3."""
    if field.n_modes == 0 and field.current.kind in ("none", "uniform"):
        return 1
    return 3


def heights_for(n: int, depth: float) -> list[float]:
    """Default heights (engine frame, m above the bed) for n heights."""
    if n < 1:
        raise InletError(f"number of heights must be >= 1, got {n}")
    if n == 1:
        fr: Sequence[float] = (0.5,)
    elif n == 3:
        fr = DEFAULT_FRACTIONS_3
    else:  # Chebyshev nodes of the column
        fr = [0.5 * (1.0 - math.cos(math.pi * (j + 0.5) / n)) for j in range(n)]
    return [f * depth for f in fr]


def exact_heights(depth: float, dp: float, max_heights: int = MAX_HEIGHTS) -> list[float]:
    """Heights of the "exact" inlet model: n = min(max_heights, max(4, round(d/dp))) heights evenly
    spaced over the particle column [dp/2, d - dp/2] (engine frame). For d/dp <= max_heights these
    are the rows of the buffer particles at rest, so the engine's piecewise-linear profile equals the
    theory at every buffer particle (of the still column); beyond, a dense table whose error
    column_error() measures (docs/theory.md)."""
    if not (depth > 0.0 and dp > 0.0 and dp < depth):
        raise InletError(f"exact heights need 0 < dp < depth, got dp = {dp}, depth = {depth}")
    if max_heights < MIN_EXACT_HEIGHTS:
        raise InletError(f"max_heights must be >= {MIN_EXACT_HEIGHTS}, got {max_heights}")
    n = min(max_heights, max(MIN_EXACT_HEIGHTS, int(round(depth / dp))))
    lo, hi = 0.5 * dp, depth - 0.5 * dp
    if hi - lo < 1e-9 * depth:  # d/dp ~ 1: spread over the open column instead
        lo, hi = depth / (n + 1), depth * n / (n + 1)
    return [float(v) for v in np.linspace(lo, hi, n)]


# current kinds whose profile a parabola through three heights cannot hold (docs/theory.md: the
# power law's parabola error is 9.3 % max / 4.2 % RMS against < 1e-4 for uniform and linear)
EXACT_FOR_CURRENTS = ("power", "table")


def resolve_model(model: str, current_kind: str) -> str:
    """open_boundary.inlet_model with "auto" resolved: "exact" for a current in EXACT_FOR_CURRENTS,
    "heights" otherwise (waves alone, uniform and linear currents: the parabola is exact or within
    0.8 %, docs/theory.md). "heights" and "exact" are returned as given."""
    if model == "auto":
        return "exact" if current_kind in EXACT_FOR_CURRENTS else "heights"
    return model


def model_heights(model: str, n_heights: int, depth: float, dp: float) -> list[float]:
    """Heights for open_boundary.inlet_model: "heights" -> heights_for(n_heights, depth) (1 at mid
    depth, 3 at DEFAULT_FRACTIONS_3, else Chebyshev nodes); "exact" -> exact_heights(depth, dp)."""
    if model == "exact":
        return exact_heights(depth, dp)
    if model == "heights":
        if n_heights > MAX_HEIGHTS:
            raise InletError(f"at most {MAX_HEIGHTS} heights (the engine's limit), got {n_heights}")
        return heights_for(n_heights, depth)
    raise InletError(f"inlet model must be 'heights' or 'exact', got {model!r}")


def default_heights(field: WaveField, n: int | None = None) -> list[float]:
    """Heights for the field: default_n_heights() of them unless n is given."""
    return heights_for(default_n_heights(field) if n is None else n, field.depth)


def reconstruct(heights: ArrayLike, values: ArrayLike, z: ArrayLike) -> FloatArray:
    """The engine's profile from the imposed heights: values has shape (n_heights, ...) and the result
    (len(z), ...). 1 height: constant; 2: straight line; 3: the exact parabola through the three
    points (extrapolated outside); >= 4: piecewise linear, constant beyond the end heights."""
    h = np.asarray(heights, dtype=float)
    v = np.asarray(values, dtype=float)
    zz = np.atleast_1d(np.asarray(z, dtype=float))
    n = h.size
    if n == 1:
        return np.broadcast_to(v[0], (zz.size,) + v.shape[1:]).copy()
    if n <= 3:
        basis = np.ones((zz.size, n))
        for j in range(n):
            for i in range(n):
                if i != j:
                    basis[:, j] *= (zz - h[i]) / (h[j] - h[i])
        return np.tensordot(basis, v, axes=(1, 0))
    out = np.empty((zz.size,) + v.shape[1:])
    flat = v.reshape(n, -1)
    res = np.stack([np.interp(zz, h, flat[:, c]) for c in range(flat.shape[1])], axis=1)
    out[...] = res.reshape(out.shape)
    return out


def _check_heights(heights: Sequence[float], depth: float) -> FloatArray:
    h = np.asarray(list(heights), dtype=float)
    if h.ndim != 1 or h.size < 1:
        raise InletError("heights: need at least one height")
    if not np.all(np.isfinite(h)) or np.any(h <= 0.0) or np.any(h >= depth):
        raise InletError(f"heights must lie strictly between the bed (0) and the still surface "
                         f"({depth}) in the engine frame, got {h.tolist()}")
    if np.any(np.diff(h) <= 0.0):
        raise InletError(f"heights must increase strictly, got {h.tolist()}")
    return h


# ------------------------------------------------------------------ time series
def sample_interval(field: WaveField, t_end: float, eps: float = INTERP_EPS, dt_max: float = DT_MAX) -> float:
    """Time step of the series: sqrt(8 eps)/omega_max (module docstring), capped at dt_max, adjusted
    down so that t_end is an integer number of steps. No waves: t_end (two rows)."""
    if field.n_modes == 0:
        return float(t_end)
    dt = min(dt_max, math.sqrt(8.0 * eps) / float(np.max(field.mode_omega)))
    n = math.ceil(t_end / dt - 1e-9)
    return float(t_end / n)


@dataclass(frozen=True)
class InletSeries:
    """Time series at the inlet sections (engine frame heights)."""

    t: FloatArray  # (nt,)
    x_sections: FloatArray  # (ns,)
    heights: FloatArray  # (nh,) engine frame, m above the bed
    z_surface: FloatArray  # (ns, nt) engine frame, d + eta
    u: FloatArray  # (ns, nh, nt) total horizontal velocity
    strip_width: float = 0.0  # [m]; 0: no strip column (format 1)
    z_strip: FloatArray | None = None  # (nt,) engine frame, d + strip-averaged eta
    outlet_strip_end: float | None = None  # [m]; None: no outlet-strip column
    z_outlet_strip: FloatArray | None = None  # (nt,) d + eta averaged over the outlet's strip


def strip_weight(q: ArrayLike, width: float) -> FloatArray:
    """The engine's triangular weight [1/m] of the level strip at distance q from the interface
    (physics/absorbing_boundary.h strip_weight): peak 2/width at the centre, integral 1."""
    qq = np.asarray(q, dtype=float)
    half = 0.5 * width
    r = np.where(qq < half, qq, width - qq)
    return np.where((qq > 0.0) & (qq < width), r / (half * half), 0.0)


def strip_mean_surface(field: WaveField, t: ArrayLike, width: float, x_start: float = 0.0,
                       n_gauss: int = STRIP_GAUSS_POINTS) -> FloatArray:
    """eta averaged over the strip x in [x_start, x_start + width] (x = 0 the inlet interface; the
    inlet's strip starts there, the outlet's ends at outlet_strip_end) with the triangular weight,
    at times t: Gauss-Legendre on each half, where the weight is linear."""
    if not (width > 0.0 and math.isfinite(width)):
        raise InletError(f"strip width must be positive, got {width!r}")
    g, wg = np.polynomial.legendre.leggauss(n_gauss)
    half = 0.5 * width
    xq = np.concatenate([0.5 * half * (g + 1.0), half + 0.5 * half * (g + 1.0)])
    wq = np.concatenate([wg, wg]) * 0.5 * half * strip_weight(xq, width)
    tt = np.asarray(t, dtype=float)
    eta = field.eta(x_start + xq[:, None], tt.reshape(1, -1))
    return (wq @ eta).reshape(tt.shape)


def compute_inlet_series(field: WaveField, x_sections: Sequence[float], heights: Sequence[float],
                         t_end: float, dt: float | None = None, strip_width: float = 0.0,
                         outlet_strip_end: float | None = None) -> InletSeries:
    """Evaluate eta and u at the sections and heights for t in [0, t_end]; with strip_width > 0
    also the strip-averaged surface (strip_mean_surface) of the inlet's strip and, given
    outlet_strip_end, of the outlet's [outlet_strip_end - strip_width, outlet_strip_end]."""
    if not (t_end > 0.0 and math.isfinite(t_end)):
        raise InletError(f"t_end must be positive, got {t_end!r}")
    xs = np.asarray(list(x_sections), dtype=float)
    if xs.ndim != 1 or xs.size < 1 or not np.all(np.isfinite(xs)):
        raise InletError(f"x_sections must be a non-empty list of finite numbers, got {list(x_sections)}")
    h = _check_heights(heights, field.depth)
    step = sample_interval(field, t_end) if dt is None else float(dt)
    if not (step > 0.0):
        raise InletError(f"dt must be positive, got {dt!r}")
    nt = int(round(t_end / step)) + 1
    t = np.linspace(0.0, t_end, nt)
    zt = h - field.depth  # theory frame
    eta = field.eta(xs[:, None], t[None, :])
    u = field.u(xs[:, None, None], zt[None, :, None], t[None, None, :])
    z_strip = field.depth + strip_mean_surface(field, t, strip_width) if strip_width > 0.0 else None
    z_out = None
    if outlet_strip_end is not None:
        if not strip_width > 0.0:
            raise InletError("an outlet strip needs strip_width > 0")
        z_out = field.depth + strip_mean_surface(field, t, strip_width, outlet_strip_end - strip_width)
    return InletSeries(t=t, x_sections=xs, heights=h, z_surface=field.depth + eta, u=u,
                       strip_width=float(strip_width), z_strip=z_strip,
                       outlet_strip_end=None if z_out is None else float(outlet_strip_end), z_outlet_strip=z_out)


# ------------------------------------------------------------------ current profile points
def current_profile_points(profile: CurrentProfile, tol: float = CURRENT_PROFILE_TOL,
                           max_points: int = 4097) -> tuple[FloatArray, FloatArray]:
    """Points (z theory frame, U) such that linear interpolation between them errs by less than
    tol * max|U| everywhere (checked at interval midpoints and quarter points, refined by bisection)."""
    d = profile.depth
    if profile.kind in ("none", "uniform"):
        z = np.array([-d, 0.0])
        return z, profile.U(z)
    scale = max(abs(profile.range()[0]), abs(profile.range()[1]), 1e-12)
    z = np.linspace(-d, 0.0, 9)
    while True:
        u = profile.U(z)
        bad = np.zeros(z.size - 1, dtype=bool)
        for frac in (0.25, 0.5, 0.75):
            zm = z[:-1] + frac * np.diff(z)
            lin = u[:-1] + frac * np.diff(u)
            bad |= np.abs(profile.U(zm) - lin) > tol * scale
        if not bad.any() or z.size >= max_points:
            return z, u
        mids = 0.5 * (z[:-1] + z[1:])[bad]
        z = np.sort(np.concatenate([z, mids]))


# ------------------------------------------------------------------ writing
def _atomic_write(path: pathlib.Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _fmt_list(v: Sequence[float]) -> str:
    return ", ".join(f"{x:.10g}" for x in v)


def format_inlet(series: InletSeries, depth: float) -> str:
    """Text of inlet.dat (docs/formats.md section 4)."""
    ns, nh = series.x_sections.size, series.heights.size
    cols = ["t"]
    units = ["s"]
    for i in range(ns):
        cols.append(f"zs_{i}")
        units.append("m")
        for j in range(nh):
            cols.append(f"u_{i}_{j}")
            units.append("m/s")
    strip = series.z_strip is not None
    if strip:
        cols.append("zs_strip")
        units.append("m")
    out_strip = strip and series.z_outlet_strip is not None
    if out_strip:
        cols.append("zs_outlet_strip")
        units.append("m")
    head = [
        f"# format = {INLET_FORMAT if strip else INLET_FORMAT_NO_STRIP}",
        f"# still_water_level = {depth:.10g}",
        f"# n_sections = {ns}",
        f"# x_sections = {_fmt_list(series.x_sections)}",
        f"# n_heights = {nh}",
        f"# heights = {_fmt_list(series.heights)}",
        f"# n_rows = {series.t.size}",
        f"# t_end = {series.t[-1]:.10g}",
        *([f"# strip_width = {series.strip_width:.10g}"] if strip else []),
        *([f"# outlet_strip_end = {series.outlet_strip_end:.10g}"] if out_strip else []),
        f"# columns = {' '.join(cols)}",
        f"# units = {' '.join(units)}",
    ]
    data = np.empty((series.t.size, len(cols)))
    data[:, 0] = series.t
    c = 1
    for i in range(ns):
        data[:, c] = series.z_surface[i]
        c += 1
        for j in range(nh):
            data[:, c] = series.u[i, j]
            c += 1
    if strip:
        data[:, c] = series.z_strip
        c += 1
    if out_strip:
        data[:, c] = series.z_outlet_strip
    body = "\n".join(" ".join(f"{v:.9e}" for v in row) for row in data)
    return "\n".join(head) + "\n" + body + "\n"


def format_current(profile: CurrentProfile) -> str:
    """Text of current.dat (docs/formats.md section 5), heights in the engine frame."""
    z, u = current_profile_points(profile)
    s = z + profile.depth
    s[0], s[-1] = 0.0, profile.depth
    head = [
        f"# format = {CURRENT_FORMAT}",
        f"# still_water_level = {profile.depth:.10g}",
        f"# kind = {profile.kind}",
        f"# n_points = {z.size}",
        "# columns = z u",
        "# units = m m/s",
    ]
    body = "\n".join(f"{a:.12e} {b:.12e}" for a, b in zip(s, u))
    return "\n".join(head) + "\n" + body + "\n"


def write_inlet_files(outdir: pathlib.Path, field: WaveField, *, x_sections: Sequence[float],
                      heights: Sequence[float] | None, t_end: float, dt: float | None = None,
                      strip_width: float = 0.0, outlet_strip_end: float | None = None,
                      inlet_name: str = "inlet.dat", current_name: str = "current.dat") -> dict[str, pathlib.Path]:
    """Compute and write the inlet series and the current profile into outdir. heights=None picks
    default_heights(field); strip_width > 0 adds the absorbing inlet's target (format 2), and
    outlet_strip_end that of an outlet strip ahead of the outlet.
    Returns {'inlet': path, 'current': path}. Nothing is written on error."""
    out = pathlib.Path(outdir)
    if not out.is_dir():
        raise InletError(f"{out}: output directory does not exist")
    h = default_heights(field) if heights is None else list(heights)
    series = compute_inlet_series(field, x_sections, h, t_end, dt, strip_width, outlet_strip_end)
    finite = np.all(np.isfinite(series.u)) and np.all(np.isfinite(series.z_surface))
    for extra in (series.z_strip, series.z_outlet_strip):
        finite = finite and (extra is None or bool(np.all(np.isfinite(extra))))
    if not finite:
        raise InletError("inlet series contains non-finite values")  # pragma: no cover
    inlet_text = format_inlet(series, field.depth)
    current_text = format_current(field.current)
    paths = {"inlet": out / inlet_name, "current": out / current_name}
    _atomic_write(paths["inlet"], inlet_text)
    _atomic_write(paths["current"], current_text)
    return paths


def read_inlet(path: pathlib.Path) -> tuple[dict[str, str], FloatArray]:
    """Parse inlet.dat or current.dat: (header dict, data array). For tests and postproc."""
    p = pathlib.Path(path)
    header: dict[str, str] = {}
    rows: list[list[float]] = []
    for lineno, line in enumerate(p.read_text().splitlines(), start=1):
        if line.startswith("#"):
            key, sep, val = line[1:].partition("=")
            if not sep:
                raise InletError(f"{p}:{lineno}: header line without '='")
            header[key.strip()] = val.strip()
        elif line.strip():
            rows.append([float(v) for v in line.split()])
    return header, np.asarray(rows)


# ------------------------------------------------------------------ accuracy of the imposed profile
@dataclass(frozen=True)
class ColumnError:
    """Error of the reconstructed profile against the exact u(z) over the inlet column z in [-d, 0]
    (all sections, all sampled times), as fractions of max |u_exact| over the same set."""

    max_error: float
    rms_error: float
    max_abs_u: float


class _ColumnSampler:
    """Exact u on a column at fixed x for many times, evaluated as structure(z) @ cos(theta)."""

    def __init__(self, field: WaveField, xs: Sequence[float], t: FloatArray):
        self.field = field
        self.cos = [np.cos(field.mode_k * x - field.mode_omega * t[:, None] + field.mode_phase) for x in xs]

    def u(self, z_theory: FloatArray) -> list[FloatArray]:
        uh, _ = self.field.structure(z_theory)
        cur = self.field.current.U(np.minimum(z_theory, 0.0))[:, None]
        return [cur + uh @ c.T for c in self.cos]  # each (nz, nt)


def column_error(field: WaveField, heights: Sequence[float], x_sections: Sequence[float], t_end: float,
                 dt: float = 0.02, nz: int = 151, bed_offset: float = 0.0,
                 _sampler: _ColumnSampler | None = None) -> ColumnError:
    """Max and RMS error of reconstruct(heights) against the exact u(z, t) over z in
    [-d + bed_offset, 0] (bed_offset = dp/2: the column the particle centres occupy)."""
    d = field.depth
    t = np.arange(0.0, t_end + 0.5 * dt, dt)
    sampler = _sampler or _ColumnSampler(field, x_sections, t)
    zg = np.linspace(-d + bed_offset, 0.0, nz)
    h = np.asarray(heights, dtype=float)
    exact = sampler.u(zg)
    at_h = sampler.u(h - d)
    errs = [reconstruct(h, uh, zg + d) - ex for ex, uh in zip(exact, at_h)]
    umax = max(float(np.max(np.abs(ex))) for ex in exact)
    if umax == 0.0:
        return ColumnError(0.0, 0.0, 0.0)
    e = np.stack(errs)
    return ColumnError(float(np.max(np.abs(e)) / umax), float(np.sqrt(np.mean(e**2)) / umax), umax)


def optimise_fractions(fields: Sequence[tuple[WaveField, float]], metric: str = "max", x: float = -0.08,
                       dt: float = 0.05, bed_offset: float = 0.0, bounds: tuple[float, float] = (0.02, 0.98),
                       start: Sequence[float] = (0.067, 0.5, 0.933)) -> tuple[list[float], float]:
    """Fractions (s/d) of three heights, within `bounds`, minimising the worst `metric` ('max' or
    'rms' error) over the given (field, t_end) cases: Nelder-Mead from the Chebyshev nodes, sampled at
    one section x every dt. Returns (fractions, worst error)."""
    from scipy.optimize import minimize

    samplers = [(_ColumnSampler(f, [x], np.arange(0.0, te + 0.5 * dt, dt)), f, te) for f, te in fields]
    lo, hi = bounds

    def cost(p: FloatArray) -> float:
        fr = np.sort(p)
        if fr[0] < lo or fr[-1] > hi or np.any(np.diff(fr) < 1e-3):
            return 10.0
        errs = [column_error(f, fr * f.depth, [x], te, dt, bed_offset=bed_offset, _sampler=s) for s, f, te in samplers]
        return max(e.max_error if metric == "max" else e.rms_error for e in errs)

    res = minimize(cost, np.clip(np.asarray(start, float), lo, hi), method="Nelder-Mead",
                   options={"xatol": 1e-4, "fatol": 1e-7, "maxiter": 400})
    return [float(v) for v in np.sort(res.x)], float(res.fun)


def paper_error_table(csv_path: str | None = None, dt: float = 0.02) -> str:
    """Markdown table of column_error() for the paper's 12 cases at the three inlet sections
    (8 layers of dp): the default 3 heights over the particle column [-d + dp/2, 0] and over the full
    column [-d, 0], and the Chebyshev nodes over the particle column."""
    from .theory.kinematics import build_field
    from .theory.paper_cases import DEFAULT_CSV, load_paper_cases

    cases = load_paper_cases(csv_path or DEFAULT_CSV)
    cheb = (0.5 * (1 - math.cos(math.pi / 6)), 0.5, 0.5 * (1 + math.cos(math.pi / 6)))
    rows = ["| test | case | max | RMS | max, full column | RMS, full column | max, Chebyshev | "
            "RMS, Chebyshev | max abs u [m/s] |",
            "|---|---|---|---|---|---|---|---|---|"]
    for c in cases:
        f = build_field(c.wave, c.current, c.depth)
        xs = inlet_section_centres(8, c.dp)
        t = np.arange(0.0, c.duration + 0.5 * dt, dt)
        sampler = _ColumnSampler(f, xs, t)
        h3 = heights_for(3, c.depth)
        e3 = column_error(f, h3, xs, c.duration, dt, bed_offset=0.5 * c.dp, _sampler=sampler)
        ef = column_error(f, h3, xs, c.duration, dt, _sampler=sampler)
        ec = column_error(f, [v * c.depth for v in cheb], xs, c.duration, dt, bed_offset=0.5 * c.dp,
                          _sampler=sampler)
        rows.append(f"| {c.test} | {c.name} | {e3.max_error:.4f} | {e3.rms_error:.4f} | {ef.max_error:.4f} | "
                    f"{ef.rms_error:.4f} | {ec.max_error:.4f} | {ec.rms_error:.4f} | {e3.max_abs_u:.4f} |")
    return "\n".join(rows)


#: the inlet models of the speed-accuracy study (scripts/tradeoff.py): label -> (model, n_heights)
STUDY_MODELS: tuple[tuple[str, str, int], ...] = (
    ("1 height", "heights", 1), ("3 heights", "heights", 3), ("5 heights", "heights", 5),
    ("exact", "exact", 0))


def model_error_table(dps: Sequence[float] = (0.06, 0.02), csv_path: str | None = None,
                      dt: float = 0.02) -> str:
    """Markdown table of column_error() (particle column [-d + dp/2, 0], the measure of
    paper_error_table) of each inlet model of STUDY_MODELS for the paper's 12 cases at each dp."""
    from .theory.kinematics import build_field
    from .theory.paper_cases import DEFAULT_CSV, load_paper_cases

    cases = load_paper_cases(csv_path or DEFAULT_CSV)
    head = ["test", "case"] + [f"{lab}, dp {dp:g}: max / RMS" for dp in dps for lab, _, _ in STUDY_MODELS]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in cases:
        f = build_field(c.wave, c.current, c.depth)
        cells = [str(c.test), c.name]
        for dp in dps:
            xs = inlet_section_centres(8, dp)
            t = np.arange(0.0, c.duration + 0.5 * dt, dt)
            sampler = _ColumnSampler(f, xs, t)
            for _, model, n in STUDY_MODELS:
                h = model_heights(model, n, c.depth, dp)
                e = column_error(f, h, xs, c.duration, dt, bed_offset=0.5 * dp, _sampler=sampler)
                cells.append(f"{e.max_error:.4f} / {e.rms_error:.4f}")
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)


if __name__ == "__main__":  # python -m gencase.inlet [models]: regenerate the tables of docs/theory.md
    import sys

    print(model_error_table() if sys.argv[1:] == ["models"] else paper_error_table())

"""Range and cross-field checks, and the derived quantities of a case (h, c0, layer counts, domain box).

Every check raises :class:`~gencase.errors.CaseError` at the origin of the offending value (the XML
element and line, or the --set option that gave it).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Optional

from gencase import config as C
from gencase.errors import CaseError
from gencase.inlet import resolve_model
from gencase.pressure_reference import PressureReference, reference_for
from gencase.xmlcase import ParsedCase

REL_TOL = 1e-6  # lengths must be whole multiples of dp within this relative tolerance
MAX_OUTPUTS = 1_000_000
MAX_PROBE_ROWS = 10_000_000
MAX_INLET_SECTIONS = 16  # the engine's kMaxInletSections (engine/src/physics/inlet_profile.h)
COEFH_RANGE = (0.5, 4.0)  # h = coefh sqrt(2) dp: a kernel support 2h of 1.4 to 11 dp
_NAME = re.compile(r"^[A-Za-z0-9_.\-]{1,64}$")


@dataclass(frozen=True)
class Resolved:
    """A checked case with all derived quantities (engine frame: bed at z = 0)."""

    config: C.CaseConfig
    c0: float  # speed of sound [m/s]
    h: float  # smoothing length coefh*sqrt(2)*dp [m]
    n_layers: int  # boundary particle layers
    surface: float  # initial free surface z for the hydrostatic density: d, or the column height
    still_water_level: float  # d in the engine frame (the column height for a dam break)
    nx_fluid: int  # fluid cells along x (L/dp; a/dp for a dam break)
    nz_fluid: int  # fluid cells along z (d/dp; column height/dp for a dam break)
    nx_tank: int  # cells between the walls / between inlet and outlet (L/dp)
    n_wall_rows: int  # wall rows above the bed: ceil(height/dp) (tank, dam break); 0 for a flume
    n_buffer: int  # buffer layers at the inlet and the outlet (flume), else 0
    mass: float  # rho0*dp^2 [kg/m]
    domain: tuple[float, float, float, float]  # xmin, xmax, zmin, zmax
    rho_min: float
    rho_max: float
    damping_x0: Optional[float]
    damping_x1: Optional[float]
    n_particles_estimate: int
    # absorbing (Flather) open boundaries, written to run.conf (none/0 for a tank)
    outlet_absorption: str = "none"
    inlet_absorption: str = "none"
    absorption_strip: float = 0.0  # [m]
    absorption_tau: float = 0.0  # [s]
    outlet_strip_end: float = 0.0  # [m]
    outlet_absorption_tau: float = 0.0  # [s]
    inlet_model: str = "heights"  # open_boundary.inlet_model with "auto" resolved (inlet.resolve_model)
    # physics.pressure_reference resolved (gencase.pressure_reference): None = off
    pressure_reference: Optional[PressureReference] = None


def whole_multiple(value: float, dp: float) -> Optional[int]:
    """value/dp as an int when it is whole within REL_TOL (relative), else None."""
    ratio = value / dp
    if not math.isfinite(ratio):  # dp so small (or value so large) that the ratio overflows
        return None
    n = round(ratio)
    if n >= 1 and abs(ratio - n) <= REL_TOL * max(1.0, abs(ratio)):
        return n
    return None


def _require(case: ParsedCase, key: str, ok: bool, message: str) -> None:
    if not ok:
        raise CaseError(message, case.origin(key))


def _given(case: ParsedCase, key: str) -> bool:
    return key in case.origins


def _check_required(case: ParsedCase) -> None:
    for section, fname in C.REQUIRED:
        key = f"{section}.{fname}"
        _require(case, key, _given(case, key), f"missing required attribute {fname}")
    g = case.config.geometry
    needed = ("column_width", "column_height") if g.kind == "dambreak" else ("depth",)
    for fname in needed:
        key = f"geometry.{fname}"
        _require(case, key, _given(case, key), f"missing required attribute {fname} for kind {g.kind}")
    if g.kind == "dambreak":
        _require(case, "geometry.depth", not _given(case, "geometry.depth"),
                 "depth is not used by kind dambreak (the column height sets the water level)")
    else:
        for fname in ("column_width", "column_height"):
            key = f"geometry.{fname}"
            _require(case, key, not _given(case, key), f"{fname} is only used by kind dambreak")


def _check_constants_physics(case: ParsedCase) -> None:
    c, p, ph = case.config.constants, case.config.particles, case.config.physics
    _require(case, "constants.g", c.g > 0, "g must be > 0")
    _require(case, "constants.rho0", c.rho0 > 0, "rho0 must be > 0")
    if c.c0 is not None:
        _require(case, "constants.c0", c.c0 > 0, "c0 must be > 0")
        if _given(case, "constants.c0_coef") and case.origins["constants.c0_coef"].where == \
                case.origins["constants.c0"].where:
            raise CaseError("give either c0 or c0_coef, not both", case.origin("constants.c0"))
    _require(case, "constants.c0_coef", c.c0_coef > 0, "c0_coef must be > 0")
    _require(case, "particles.dp", p.dp > 0, "dp must be > 0")
    lo, hi = COEFH_RANGE
    _require(case, "particles.coefh", lo <= p.coefh <= hi,
             f"coefh must be in [{lo}, {hi}] (h = coefh*sqrt(2)*dp; a kernel support 2h of 1.4 to 11 dp)")
    if p.boundary_layers is not None:
        _require(case, "particles.boundary_layers", 1 <= p.boundary_layers <= 100,
                 "boundary_layers must be between 1 and 100")
    _require(case, "particles.seed", 0 <= p.seed < 2**32, "seed must be between 0 and 2^32 - 1")
    _require(case, "particles.start", p.start == "lattice" or case.config.geometry.kind != "dambreak",
             "start=\"packed\" is for a flume or a tank: a dam-break column has free sides to mirror")
    _require(case, "physics.visc_alpha", ph.visc_alpha >= 0, "visc_alpha must be >= 0")
    _require(case, "physics.visc_boundary_factor", ph.visc_boundary_factor >= 0,
             "visc_boundary_factor must be >= 0")
    _require(case, "physics.delta", ph.delta >= 0, "delta must be >= 0")
    _require(case, "physics.tait_gamma", ph.tait_gamma >= 1, "tait_gamma must be >= 1")
    _require(case, "physics.cfl", 0 < ph.cfl <= 1, "cfl must be in (0, 1]")
    _require(case, "physics.mdbc_det_min", ph.mdbc_det_min >= 0, "mdbc_det_min must be >= 0")
    _require(case, "physics.wall_guard", 0 <= ph.wall_guard <= 10,
             "wall_guard must be between 0 (off) and 10")


#: CFL above which gencase warns: the free surface goes unstable from about 0.85 (the still tank and
#: the focused wave at dp 0.1, 0.05 and 0.02, docs/stability.md "The free surface sets the CFL limit")
CFL_WARN = 0.7


def numerical_warnings(case: ParsedCase) -> list[str]:
    """Settings that gencase accepts but that are known to spoil a run, each prefixed by where it was
    given (printed by `gencase` on stderr and listed by `gencase inspect`)."""
    out: list[str] = []
    cfl = case.config.physics.cfl
    if cfl > CFL_WARN:
        out.append(f"{case.origin('physics.cfl').prefix()}: cfl = {cfl:g} > {CFL_WARN:g}: the free surface "
                   "grows noise from about 0.85 (a still tank moves at 0.3 m/s, the run may end on a density "
                   "fault or finish as noise; docs/stability.md); the default 0.3 has the margin")
    return out


def _dp_text(case: ParsedCase) -> str:
    """``dp = 0.02``, naming the --set option when dp came from the command line."""
    dp = case.config.particles.dp
    where = case.origin("particles.dp").where
    return f"dp = {dp} (from {where})" if where.startswith("--set") else f"dp = {dp}"


def _check_geometry(case: ParsedCase) -> tuple[int, int, int]:
    """Check the geometry; return (nx_tank, nx_fluid, nz_fluid)."""
    g, dp = case.config.geometry, case.config.particles.dp
    dpt = _dp_text(case)
    _require(case, "geometry.length", g.length > 0, "length must be > 0")
    _require(case, "geometry.height", g.height > 0, "height must be > 0")
    for key, value in (("geometry.length", g.length), ("geometry.height", g.height)):
        _require(case, key, value / dp <= C.MAX_PARTICLES,
                 f"{key.split('.')[1]} {value} is more than {C.MAX_PARTICLES} particle spacings ({dpt})")
    nx = whole_multiple(g.length, dp)
    _require(case, "geometry.length", nx is not None,
             f"length {g.length} is not a whole multiple of {dpt} (length/dp = {g.length / dp:.9g})")
    assert nx is not None
    if g.kind == "dambreak":
        _require(case, "geometry.column_width", 0 < g.column_width <= g.length,
                 "column_width must be > 0 and <= length")
        _require(case, "geometry.column_height", 0 < g.column_height <= g.height,
                 "column_height must be > 0 and <= height")
        na = whole_multiple(g.column_width, dp)
        _require(case, "geometry.column_width", na is not None,
                 f"column_width {g.column_width} is not a whole multiple of {dpt}")
        nh = whole_multiple(g.column_height, dp)
        _require(case, "geometry.column_height", nh is not None,
                 f"column_height {g.column_height} is not a whole multiple of {dpt}")
        assert na is not None and nh is not None
        return nx, na, nh
    _require(case, "geometry.depth", g.depth > 0, "depth must be > 0")
    _require(case, "geometry.depth", g.depth <= g.height, "depth must be <= height")
    nd = whole_multiple(g.depth, dp)
    _require(case, "geometry.depth", nd is not None,
             f"depth {g.depth} is not representable with {dpt}: depth/dp = {g.depth / dp:.9g} "
             "must be an integer")
    assert nd is not None
    return nx, nx, nd


def _check_sea(case: ParsedCase) -> None:
    w, cur, g = case.config.waves, case.config.current, case.config.geometry
    if w.kind != "none":
        _require(case, "waves.kind", g.kind == "flume", "waves need geometry kind flume (an inlet)")
    if w.kind == "regular":
        _require(case, "waves.order", w.order in (1, 2), "order must be 1 or 2")
        _require(case, "waves.height", w.height > 0, "height must be > 0 for regular waves")
        _require(case, "waves.period", w.period > 0, "period must be > 0 for regular waves")
    elif w.kind == "irregular":
        _require(case, "waves.hs", w.hs > 0, "hs must be > 0 for irregular waves")
        _require(case, "waves.tp", w.tp > 0, "tp must be > 0 for irregular waves")
    elif w.kind == "focused":
        _require(case, "waves.focus_amplitude", w.focus_amplitude > 0,
                 "focus_amplitude must be > 0 for focused waves")
        _require(case, "waves.tp", w.tp > 0, "tp must be > 0 for focused waves")
    if w.kind in ("irregular", "focused"):
        _require(case, "waves.gamma", w.gamma >= 1, "gamma must be >= 1")
        _require(case, "waves.f_min_over_fp", 0 < w.f_min_over_fp < w.f_max_over_fp,
                 "need 0 < f_min_over_fp < f_max_over_fp")
        _require(case, "waves.n_components", 1 <= w.n_components <= 10000,
                 "n_components must be between 1 and 10000")
    if cur.kind != "none":
        _require(case, "current.kind", g.kind == "flume", "a current needs geometry kind flume")
    if cur.kind == "power":
        _require(case, "current.exponent", cur.exponent > 0, "exponent must be > 0")
    if cur.kind == "table":
        _require(case, "current.table_z", len(cur.table_z) == len(cur.table_u) >= 2,
                 "a table current needs at least 2 <point z= u=/> elements")
        zs = cur.table_z
        _require(case, "current.table_z", all(a < b for a, b in zip(zs, zs[1:])),
                 "point z values must increase")
        _require(case, "current.table_u", all(math.isfinite(v) for v in cur.table_u),
                 "point u values must be finite")
        d = g.depth
        _require(case, "current.table_z", zs[0] >= -d - 1e-9 and zs[-1] <= 1e-9,
                 f"point z values must lie in [-d, 0] = [{-d}, 0] (theory frame)")


def _check_open_damping_run(case: ParsedCase, length: float) -> tuple[Optional[float], Optional[float]]:
    ob, dmp, run = case.config.open_boundary, case.config.damping, case.config.run
    _require(case, "open_boundary.buffer_layers", 1 <= ob.buffer_layers <= 100,
             "buffer_layers must be between 1 and 100")
    from gencase.inlet import MAX_HEIGHTS

    _require(case, "open_boundary.inlet_heights", 1 <= ob.inlet_heights <= MAX_HEIGHTS,
             f"inlet_heights must be between 1 and {MAX_HEIGHTS} (the engine's limit, "
             "engine/src/physics/inlet_profile.h)")
    _require(case, "open_boundary.inlet_sections", 1 <= ob.inlet_sections <= MAX_INLET_SECTIONS,
             f"inlet_sections must be between 1 and {MAX_INLET_SECTIONS} (the engine's limit, "
             "kMaxInletSections in engine/src/physics/inlet_profile.h)")
    x0: Optional[float] = None
    x1: Optional[float] = None
    if dmp.enabled:
        if dmp.length is not None:
            _require(case, "damping.length", dmp.x0 is None and dmp.x1 is None,
                     "give either length or x0 and x1, not both")
            _require(case, "damping.length", 0 < dmp.length <= length, "length must be in (0, L]")
            x0, x1 = length - dmp.length, length
        else:
            _require(case, "damping", dmp.x0 is not None and dmp.x1 is not None,
                     "damping needs x0 and x1, or length")
            assert dmp.x0 is not None and dmp.x1 is not None
            _require(case, "damping.x1", dmp.x0 < dmp.x1, "x0 must be < x1")
            x0, x1 = dmp.x0, dmp.x1
        _require(case, "damping.beta", dmp.beta >= 0, "beta must be >= 0")
    _require(case, "run.t_end", run.t_end > 0, "t_end must be > 0")
    _require(case, "run.dt_out", 0 < run.dt_out <= run.t_end, "dt_out must be > 0 and <= t_end")
    _require(case, "run.dt_out", run.t_end / run.dt_out <= MAX_OUTPUTS,
             f"t_end/dt_out gives more than {MAX_OUTPUTS} snapshots")
    fields = run.output_fields
    unknown = [f for f in fields if f not in C.SNAPSHOT_FIELDS]
    _require(case, "run.output_fields", not unknown,
             f"unknown field(s) {', '.join(unknown)}; known: {', '.join(C.SNAPSHOT_FIELDS)}")
    _require(case, "run.output_fields", len(set(fields)) == len(fields), "a field is listed twice")
    missing = [f for f in ("id", "type", "x", "z") if f not in fields]
    _require(case, "run.output_fields", not missing, f"output_fields must include {', '.join(missing)}")
    if case.config.physics.boundary != "mdbc":
        _require(case, "run.output_fields", "gx" not in fields and "gz" not in fields,
                 "gx, gz exist only with boundary mdbc")
    _require(case, "run.rho_min_ratio", 0 < run.rho_min_ratio < 1, "rho_min_ratio must be in (0, 1)")
    _require(case, "run.rho_max_ratio", run.rho_max_ratio > 1, "rho_max_ratio must be > 1")
    _require(case, "run.threads", 0 <= run.threads <= 4096, "threads must be between 0 and 4096")
    _require(case, "run.probe_dt", 0 <= run.probe_dt <= run.t_end, "probe_dt must be >= 0 and <= t_end")
    if run.probe_dt > 0:
        _require(case, "run.probe_dt", run.t_end / run.probe_dt <= MAX_PROBE_ROWS,
                 f"t_end/probe_dt gives more than {MAX_PROBE_ROWS} probe rows")
        _require(case, "run.probe_dt", len(case.config.gauges) > 0,
                 "probe_dt > 0 samples the gauges in the run, but the case has no <gauges>")
    return x0, x1


def _check_gauges(case: ParsedCase, length: float, height: float) -> None:
    names: set[str] = set()
    _require(case, "gauges", len(case.config.gauges) <= C.MAX_GAUGES, f"at most {C.MAX_GAUGES} gauges")
    for i, gauge in enumerate(case.config.gauges):
        key = f"gauges.{i}"
        _require(case, key, gauge.name not in names, f"gauge name {gauge.name!r} is used twice")
        names.add(gauge.name)
        _require(case, key, 0 <= gauge.x <= length, f"gauge x = {gauge.x} is outside the fluid [0, {length}]")
        if gauge.kind == "velocity":
            _require(case, key, gauge.z is not None, "a velocity gauge needs z (engine frame, bed at 0)")
        if gauge.z is not None:
            _require(case, key, 0 <= gauge.z <= height, f"gauge z = {gauge.z} is outside [0, {height}]")


def wave_period(w: C.WaveSpec) -> float:
    """The period that characterises a sea state [s]: the regular wave's period, else the peak period."""
    return float(w.period if w.kind == "regular" else w.tp)


def _absorption(case: ParsedCase, damping_x0: Optional[float]) -> tuple[str, str, float, float, float, float]:
    """Resolved (outlet, inlet, strip, tau, outlet strip end, outlet tau) of the absorbing open boundaries (docs/engine.md
    "Absorbing open boundaries"). A tank has none. "auto": the outlet is flather when the case has
    waves or a current; the inlet is flather when it has a current and no waves (with waves its target
    is the theory averaged over the strip, inlet.dat format 2, but measured on test 8 it does not
    cure the mass balance: docs/engine.md "Defaults"). Strip default: the depth rounded up to an even multiple of dp (at least
    4 dp; an even multiple makes the triangular weight sum exactly per lattice row); tau default:
    0.1 of the long-wave transit time L / sqrt(g d). The outlet's strip: next to the outlet, except
    for waves on a current with a vertical-only damping zone (damping_x0: its start, None without
    one), where it ends at the zone's start and its low pass is the wave period (the outlet then
    sees the working section's level: at dp 0.02 on tests 9 and 10 the fluid balance closed from
    +73 / -108 kg/m to -18 / -4 kg/m and RMSE(eta) fell from 0.098 / 0.118 to 0.055 / 0.061,
    docs/validation.md)."""
    cfg = case.config
    ob, g = cfg.open_boundary, cfg.geometry
    if g.kind != "flume":
        return "none", "none", 0.0, 0.0, 0.0, 0.0
    waves, current = cfg.waves.kind != "none", cfg.current.kind != "none"

    def pick(v: str, auto_on: bool) -> str:
        return ("flather" if auto_on else "none") if v == "auto" else v

    dp, d, length = cfg.particles.dp, g.depth, g.length
    if ob.absorption_strip is None:
        strip = 2.0 * dp * max(2, math.ceil(d / (2.0 * dp) - REL_TOL))
    else:
        strip = ob.absorption_strip
        _require(case, "open_boundary.absorption_strip", strip >= 2.0 * dp * (1.0 - REL_TOL),
                 f"absorption_strip must be >= 2 dp = {2.0 * dp}")
    outlet_abs = pick(ob.outlet_absorption, waves or current)
    ahead = (outlet_abs == "flather" and waves and current and damping_x0 is not None
             and cfg.damping.components == "z" and 2.0 * strip <= damping_x0 < length)
    if ob.outlet_strip_end is not None:
        end = ob.outlet_strip_end
    else:
        end = damping_x0 if ahead else length
    _require(case, "open_boundary.outlet_strip_end", end <= length,
             f"outlet_strip_end = {end}: the outlet's strip must end at or before the outlet (length {length})")
    _require(case, "open_boundary.absorption_strip", 2.0 * strip <= end,
             f"absorption_strip = {strip}: the inlet and outlet strips overlap (2 strip > {end}, "
             "where the outlet's strip ends)")
    if ob.absorption_tau is None:
        tau = 0.1 * length / math.sqrt(cfg.constants.g * d)
    else:
        tau = ob.absorption_tau
        _require(case, "open_boundary.absorption_tau", tau >= 0, "absorption_tau must be >= 0")
    if ob.outlet_absorption_tau is not None:
        tau_out = ob.outlet_absorption_tau
    else:
        tau_out = wave_period(cfg.waves) if (ahead and ob.outlet_strip_end is None) else tau
    _require(case, "open_boundary.outlet_absorption_tau", tau_out >= 0, "outlet_absorption_tau must be >= 0")
    return (outlet_abs, pick(ob.inlet_absorption, current and not waves), strip, tau, end, tau_out)


def resolve(case: ParsedCase) -> Resolved:
    """Check the case and derive every quantity the writers need."""
    cfg = case.config
    _require(case, "case", bool(_NAME.match(cfg.name)), "name must be 1-64 of A-Z a-z 0-9 _ . -")
    _check_required(case)
    _check_constants_physics(case)
    nx_tank, nx_fluid, nz_fluid = _check_geometry(case)
    _check_sea(case)
    g, p, con = cfg.geometry, cfg.particles, cfg.constants
    x0, x1 = _check_open_damping_run(case, g.length)
    _check_gauges(case, g.length, g.height)

    dp = p.dp
    h = p.coefh * math.sqrt(2.0) * dp  # paper, below Eq. 3
    n_layers = p.boundary_layers if p.boundary_layers is not None else math.ceil(2.0 * h / dp - 1e-9)
    surface = g.column_height if g.kind == "dambreak" else g.depth
    c0 = con.c0 if con.c0 is not None else con.c0_coef * math.sqrt(con.g * surface)
    flume = g.kind == "flume"
    n_buffer = cfg.open_boundary.buffer_layers if flume else 0
    n_wall_rows = 0 if flume else math.ceil(g.height / dp - REL_TOL)
    extent = (n_buffer if flume else n_layers) * dp  # boundary/buffer extent beyond x = 0 and x = L
    domain = (
        -extent - 2.0 * h,
        g.length + extent + 2.0 * h,
        -n_layers * dp - 2.0 * h,
        2.0 * g.height + 2.0 * h,
    )
    if flume:
        estimate = nx_fluid * nz_fluid + 2 * n_buffer * nz_fluid + n_layers * (nx_tank + 2 * n_buffer)
    else:
        estimate = nx_fluid * nz_fluid + n_layers * (nx_tank + 2 * n_layers) + 2 * n_layers * n_wall_rows
    _require(case, "particles.dp", estimate <= C.MAX_PARTICLES,
             f"dp = {dp} gives about {estimate} particles; at most {C.MAX_PARTICLES}")
    outlet_abs, inlet_abs, strip, tau, strip_end, tau_out = _absorption(case, x0 if cfg.damping.enabled else None)
    # Every derived number goes into run.conf, whose reader (the engine) rejects non-finite values:
    # a product of large finite inputs that overflows is an error here, at the input that caused it.
    derived = (
        ("constants.c0" if con.c0 is not None else "constants.c0_coef", "c0", c0),
        ("constants.rho0", "mass = rho0*dp^2", con.rho0 * dp * dp),
        ("run.rho_max_ratio", "rho_max = rho_max_ratio*rho0", cfg.run.rho_max_ratio * con.rho0),
        ("geometry.height", "the domain box", domain[3]),
        ("open_boundary.absorption_tau", "absorption_tau", tau),
        ("open_boundary.absorption_strip", "absorption_strip", strip),
        ("open_boundary.outlet_absorption_tau", "outlet_absorption_tau", tau_out),
    )
    for key, what, value in derived:
        _require(case, key, math.isfinite(value) and value >= 0, f"{what} = {value} is not a finite number")
    try:
        reference = reference_for(cfg.physics.pressure_reference, g.kind, surface, h, cfg.waves, cfg.current)
    except ValueError as e:
        raise CaseError(str(e), case.origin("physics.pressure_reference")) from None
    return Resolved(
        config=cfg,
        c0=c0,
        h=h,
        n_layers=n_layers,
        surface=surface,
        still_water_level=surface,
        nx_fluid=nx_fluid,
        nz_fluid=nz_fluid,
        nx_tank=nx_tank,
        n_wall_rows=n_wall_rows,
        n_buffer=n_buffer,
        mass=con.rho0 * dp * dp,
        domain=domain,
        rho_min=cfg.run.rho_min_ratio * con.rho0,
        rho_max=cfg.run.rho_max_ratio * con.rho0,
        damping_x0=x0,
        damping_x1=x1,
        n_particles_estimate=estimate,
        outlet_absorption=outlet_abs,
        inlet_absorption=inlet_abs,
        absorption_strip=strip,
        absorption_tau=tau,
        outlet_strip_end=strip_end,
        outlet_absorption_tau=tau_out,
        inlet_model=resolve_model(cfg.open_boundary.inlet_model, cfg.current.kind),
        pressure_reference=reference,
    )

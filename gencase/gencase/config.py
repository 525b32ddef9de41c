"""Case configuration: the single home of every gencase default.

A case XML file (see docs/case-format.md) is read into a :class:`CaseConfig`. Each XML section maps to
one dataclass below and each XML attribute to the dataclass field of the same name; ``--set
section.field=VALUE`` addresses the same names. The wave and current sections map to
:class:`gencase.theory.spec.WaveSpec` and :class:`gencase.theory.spec.CurrentSpec`, which hold their own
defaults. The XSD schema carries types only, never defaults.

``None`` in a field means "derived" (documented per field); the derived value is computed in
:mod:`gencase.resolve`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Optional

from gencase.theory.spec import CurrentSpec, WaveSpec

EosKind = Literal["morris", "tait"]
DiffusionKind = Literal["fourtakas", "none"]
BoundaryKind = Literal["mdbc", "dbc"]
GeometryKind = Literal["tank", "flume", "dambreak"]
DampingComponents = Literal["xz", "z", "x"]
Absorption = Literal["auto", "flather", "none"]
InletModel = Literal["auto", "heights", "exact"]
InletVerticalVelocity = Literal["zero", "continuity"]
PressureReferenceMode = Literal["auto", "on", "off", "surface"]
GaugeKind = Literal["eta", "velocity"]
StartKind = Literal["lattice", "packed"]

#: Field names of the particle format (docs/formats.md section 1); valid entries of run.output_fields.
SNAPSHOT_FIELDS: tuple[str, ...] = ("id", "type", "x", "z", "vx", "vz", "rho", "p", "gx", "gz")

#: Hard limits that keep generation bounded whatever the input (not user defaults).
MAX_PARTICLES = 5_000_000
MAX_GAUGES = 10_000


@dataclass(frozen=True)
class ConstantsConfig:
    """Physical constants. ``c0`` wins over ``c0_coef`` when given; otherwise c0 = c0_coef * sqrt(g * d_ref)
    with d_ref the still-water depth (the column height for a dam break)."""

    g: float = 9.81  # gravity [m/s^2], acting in -z
    rho0: float = 1000.0  # reference density [kg/m^3] (the paper's value, below Eq. 11)
    c0: Optional[float] = None  # speed of sound [m/s]; None: derived from c0_coef
    c0_coef: float = 28.6  # coefficient of sqrt(g d_ref): the paper's 109.6 m/s at d = 1.5 m (docs/tradeoff.md "Defaults")


@dataclass(frozen=True)
class ParticlesConfig:
    """Resolution. h = coefh * sqrt(2) * dp (the paper, below Eq. 3)."""

    dp: float = 0.0  # particle spacing [m]; required (> 0)
    coefh: float = 1.5  # the paper's value
    boundary_layers: Optional[int] = None  # None: ceil(2 h / dp), full kernel support (5 for coefh 1.5)
    # the fluid's start: "lattice" (cell centres) or "packed" (jittered, then packed to an even
    # non-lattice arrangement, gencase.packing; flume and tank only; an experiment, measured worse
    # than the lattice on the validation cases: docs/validation.md "The packed start")
    start: StartKind = "lattice"
    seed: int = 1  # random seed of the packed start's jitter (the same seed, the same particles)


@dataclass(frozen=True)
class PhysicsConfig:
    """Solver options (paper section 2)."""

    visc_alpha: float = 0.01  # artificial viscosity alpha (Eq. 6)
    visc_boundary_factor: float = 1.0  # alpha multiplier for fluid-boundary pairs (0: free-slip bed)
    density_diffusion: DiffusionKind = "fourtakas"  # Eqs. 9-10
    delta: float = 0.1  # density diffusion delta (Eq. 9)
    eos: EosKind = "morris"  # Eq. 12 (morris) or Eq. 11 (tait)
    tait_gamma: float = 7.0  # Tait exponent (Eq. 11)
    cfl: float = 0.3  # CFL number (the paper's 0.2, section 2.1, costs 1.5x the steps: docs/tradeoff.md "Defaults")
    boundary: BoundaryKind = "mdbc"  # modified dynamic boundary condition (paper section 2.2)
    mdbc_det_min: float = 1e-3  # below this determinant mDBC falls back to Shepard (first order above)
    # mDBC boundary densities at both half steps; false: once per step, from the state at t^n
    # (one ghost gather fewer, measured worse in RMSE(eta): docs/engine.md "Step structure")
    mdbc_corrector: bool = True
    wall_guard: float = 0.1  # kappa: push-back K = kappa c0^2/dp^2 on fluid inside an mDBC wall (0: off)
    # the still water's hydrostatic pressure taken out of Eq. 5's pair sum (gencase.pressure_reference):
    # "auto" on for a flume with a sheared current, off otherwise; "on"; "off" (the paper's Eq. 5 as written);
    # "surface": on and carried through the still surface (a current without waves only)
    pressure_reference: PressureReferenceMode = "auto"


@dataclass(frozen=True)
class GeometryConfig:
    """The 2-D domain. Engine frame: bed interface at z = 0; x = 0 at the left wall (tank, dam break) or at
    the inlet interface (flume). ``length``: tank length between wall interfaces, or flume fluid length
    between the inlet and outlet interfaces. ``height``: wall top (tank, dam break) or top of the region
    of interest (flume, used for the domain box)."""

    kind: GeometryKind = "tank"
    length: float = 0.0  # [m]; required
    depth: float = 0.0  # still-water depth d [m]; required for tank and flume (unused for dambreak)
    height: float = 0.0  # [m]; required
    column_width: float = 0.0  # dam break only: water column width a [m] from the left wall
    column_height: float = 0.0  # dam break only: water column height [m]


@dataclass(frozen=True)
class OpenBoundaryConfig:
    """Flume inlet/outlet buffers (paper section 3.1). Engine treatment comes in a later issue."""

    buffer_layers: int = 8  # layers of buffer particles at the inlet and the outlet (the paper's 8)
    inlet_heights: int = 3  # heights per inlet section where velocity is imposed (parabolic fit); 1..32
    # "heights": u imposed at inlet_heights heights (1 constant, 3 parabola, >= 4 piecewise linear);
    # "exact": theory at every buffer particle row, approximated by a dense piecewise-linear table
    # (gencase.inlet.exact_heights: min(32, d/dp) heights on the particle rows); inlet_heights ignored;
    # "auto": exact for a current a parabola cannot hold (power law, table), else heights
    # (gencase.inlet.resolve_model)
    inlet_model: InletModel = "auto"
    inlet_sections: int = 3  # vertical sections of the inlet buffer (the paper's 3)
    # vz of the inlet buffer: "continuity": w(z) = -int_0^z du/dx dz' from the imposed u of the
    # two innermost sections (engine physics/inlet_profile.h inlet_w_continuity; at dp 0.05 the
    # gauge's mean RMSE 5 and 17 % lower on tests 3 and 12: docs/tradeoff.md), or "zero" (the
    # paper's, after Verbrugge et al. 2019; the paper cases say so)
    inlet_vertical_velocity: InletVerticalVelocity = "continuity"
    # Absorbing (Flather) open boundaries, docs/engine.md "Absorbing open boundaries". "auto": outlet
    # flather with waves or a current; inlet flather with a current and no waves; else none.
    outlet_absorption: Absorption = "auto"
    inlet_absorption: Absorption = "auto"
    absorption_strip: Optional[float] = None  # [m]; None: the depth, rounded up to an even multiple of dp
    absorption_tau: Optional[float] = None  # [s]; None: 0.1 * length / sqrt(g d) (long-wave transit)
    # the outlet's strip: its downstream end [m] (None: the outlet, x = length; ahead of the outlet
    # its target is the theory averaged over it, inlet.dat column zs_outlet_strip) and its
    # low-pass time constant [s] (None: absorption_tau)
    outlet_strip_end: Optional[float] = None
    outlet_absorption_tau: Optional[float] = None


@dataclass(frozen=True)
class DampingConfig:
    """Damping zone, Eqs. 31-32. Active when the XML has a <damping> element. The zone is [x0, x1];
    ``length`` instead places it at the end of the fluid domain: x0 = L - length, x1 = L."""

    enabled: bool = False
    x0: Optional[float] = None  # [m]
    x1: Optional[float] = None  # [m]
    length: Optional[float] = None  # [m]; alternative to x0/x1
    beta: float = 10.0  # reduction coefficient (Eq. 32); the paper uses 10 for waves, 300 with a current
    components: DampingComponents = "xz"  # velocity components damped; "z" = the paper's current-safe zone


@dataclass(frozen=True)
class RunConfig:
    """Run control."""

    t_end: float = 0.0  # end time [s]; required (> 0)
    dt_out: float = 0.0  # snapshot interval [s]; required (> 0, <= t_end)
    output_fields: tuple[str, ...] = ("id", "type", "x", "z", "vx", "vz", "rho", "p")
    rho_min_ratio: float = 0.7  # instability: fluid density below rho_min_ratio * rho0 (DualSPHysics 700)
    rho_max_ratio: float = 1.3  # instability: fluid density above rho_max_ratio * rho0 (DualSPHysics 1300)
    threads: int = 0  # OpenMP threads (0 = all cores)
    probe_dt: float = 0.0  # in-run probe interval [s]: the engine samples the gauges into out/probes.csv; 0 = none


@dataclass(frozen=True)
class GaugeConfig:
    """A gauge: measured by postproc from snapshots and, with run.probe_dt > 0, sampled by the engine
    (CASE_DIR/probes.csv, out/probes.csv). x, z in the engine frame; z required for kind velocity."""

    name: str
    x: float
    kind: GaugeKind = "eta"
    z: Optional[float] = None


@dataclass(frozen=True)
class CaseConfig:
    """The whole case as written (before derivation)."""

    name: str
    constants: ConstantsConfig = field(default_factory=ConstantsConfig)
    particles: ParticlesConfig = field(default_factory=ParticlesConfig)
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)
    geometry: GeometryConfig = field(default_factory=GeometryConfig)
    waves: WaveSpec = field(default_factory=WaveSpec)
    current: CurrentSpec = field(default_factory=CurrentSpec)
    open_boundary: OpenBoundaryConfig = field(default_factory=OpenBoundaryConfig)
    damping: DampingConfig = field(default_factory=DampingConfig)
    run: RunConfig = field(default_factory=RunConfig)
    gauges: tuple[GaugeConfig, ...] = ()
    description: str = ""


#: Section name (XML element under <case>, prefix of --set names) -> CaseConfig attribute holding it.
SECTIONS: tuple[str, ...] = (
    "constants",
    "particles",
    "physics",
    "geometry",
    "waves",
    "current",
    "open_boundary",
    "damping",
    "run",
)

#: Fields that the XML must give (section, field) - unless noted per geometry kind in resolve.
REQUIRED: tuple[tuple[str, str], ...] = (
    ("particles", "dp"),
    ("geometry", "kind"),
    ("geometry", "length"),
    ("geometry", "height"),
    ("run", "t_end"),
    ("run", "dt_out"),
)

"""What a case asks of the sea: the wave and current specifications.

These two frozen dataclasses are the single home of the wave and current defaults (documented in
docs/case-format.md). gencase's XML reader fills them; the theory module turns them into a wave field.
Heights and periods in SI units; the theory frame has z from -d at the bed to 0 at the still surface.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

WaveKind = Literal["none", "regular", "irregular", "focused"]
SpectrumKind = Literal["jonswap", "pm"]
CurrentKind = Literal["none", "uniform", "linear", "power", "table"]


@dataclass(frozen=True)
class WaveSpec:
    kind: WaveKind = "none"
    # regular waves (Eqs. 14-17)
    order: int = 1  # 1: linear (Eqs. 14-15), 2: Stokes second order (Eqs. 16-17)
    height: float = 0.0  # H [m]
    period: float = 0.0  # T [s]
    phase: float = 0.0  # initial phase at x = 0, t = 0 [rad]
    # irregular (Eq. 19) and focused (Eqs. 20-21) groups
    spectrum: SpectrumKind = "jonswap"
    hs: float = 0.0  # significant wave height, irregular [m]
    tp: float = 0.0  # peak period [s]
    gamma: float = 3.3  # JONSWAP peak enhancement
    focus_amplitude: float = 0.0  # A_f, focused [m]
    x_focus: float = 0.0  # x_f [m], from the inlet
    t_focus: float = 0.0  # t_f [s]
    focus: Literal["crest", "trough"] = "crest"
    f_min_over_fp: float = 0.5  # frequency band [f_min, f_max] as multiples of the peak frequency
    f_max_over_fp: float = 3.0
    n_components: int = 100  # components uniformly spaced over the band (delta f = band / n)
    seed: int = 1  # random phases of irregular waves


@dataclass(frozen=True)
class CurrentSpec:
    kind: CurrentKind = "none"
    surface_velocity: float = 0.0  # U_s [m/s], + following the waves (+x), - opposing
    exponent: float = 1.0 / 3.0  # power law (Eq. 30)
    table_z: tuple[float, ...] = ()  # tabulated profile: z in the theory frame (-d..0), increasing
    table_u: tuple[float, ...] = ()  # U(z) [m/s]

"""Wave components (frequency, amplitude, phase, current-modified wavenumber) from a WaveSpec.

- regular:    one component, a = H/2, phase = WaveSpec.phase (Eqs. 14-15; order 2: Eqs. 16-17)
- irregular:  spectrum discretised (spectra.py), a_i from Eq. 19 normalised to 4 sqrt(m0) = H_s,
              random phases from the seed
- focused:    a_i from Eq. 21, phases from Eq. 20, phi_i = -k_i x_f + omega_i t_f (+ pi for a
              trough-focused group), with the current-modified k_i (Section 3.2.2)
The wavenumber comes from Eq. 18 (no current), Eq. 24 (uniform), Eq. 25 (linear shear) or the
Rayleigh solver (power law, tabulated profile).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import dispersion, rayleigh, spectra
from .currents import CurrentProfile
from .spec import WaveSpec

FloatArray = NDArray[np.float64]


class WaveSpecError(ValueError):
    """A wave specification that cannot be realised."""


@dataclass(frozen=True)
class WaveComponents:
    """The linear (first-order) components of a sea state; arrays of equal length N."""

    f: FloatArray  # frequency [Hz]
    omega: FloatArray  # angular frequency [rad/s]
    k: FloatArray  # current-modified wavenumber [1/m]
    amplitude: FloatArray  # a_i [m]
    phase: FloatArray  # phi_i [rad] at x = 0, t = 0
    df: float  # bin width [Hz] (0 for regular waves)

    @property
    def n(self) -> int:
        return int(self.f.size)

    @property
    def wavelength(self) -> FloatArray:
        return 2.0 * math.pi / self.k


def wavenumbers(omega: FloatArray, profile: CurrentProfile, g: float) -> FloatArray:
    """Current-modified wavenumbers of the given angular frequencies on the profile."""
    d = profile.depth
    if omega.size == 0:
        return np.zeros(0)
    if profile.kind == "none":
        return np.atleast_1d(dispersion.k_linear(omega, d, g))  # Eq. 18
    if profile.kind == "uniform":
        return np.atleast_1d(dispersion.k_uniform(omega, d, profile.surface_velocity, g))  # Eq. 24
    if profile.kind == "linear":
        return np.atleast_1d(dispersion.k_linear_shear(omega, d, profile.surface_velocity, g))  # Eq. 25
    return np.atleast_1d(rayleigh.rayleigh_wavenumber(omega, profile, g))  # Section 3.2.3


def _check_positive(name: str, value: float, kind: str) -> None:
    if not (value > 0.0 and math.isfinite(value)):
        raise WaveSpecError(f"{kind} waves need a positive, finite {name}, got {value!r}")


def wave_components(wave: WaveSpec, profile: CurrentProfile, g: float = 9.81) -> WaveComponents:
    """Build the components of `wave` on the current `profile` (depth from the profile)."""
    empty = np.zeros(0)
    if wave.kind == "none":
        return WaveComponents(empty, empty, empty, empty, empty, 0.0)
    if wave.order not in (1, 2):
        raise WaveSpecError(f"wave order must be 1 or 2, got {wave.order}")
    if wave.order == 2 and wave.kind != "regular":
        raise WaveSpecError("order 2 (Stokes, Eqs. 16-17) applies to regular waves only")
    if wave.kind == "regular":
        _check_positive("height", wave.height, "regular")
        _check_positive("period", wave.period, "regular")
        f = np.array([1.0 / wave.period])
        omega = 2.0 * math.pi * f
        k = wavenumbers(omega, profile, g)
        return WaveComponents(f, omega, k, np.array([0.5 * wave.height]), np.array([float(wave.phase)]), 0.0)
    if wave.kind == "irregular":
        _check_positive("hs", wave.hs, "irregular")
        f, df, s = spectra.discretise(wave)
        omega = 2.0 * math.pi * f
        k = wavenumbers(omega, profile, g)
        a = spectra.irregular_amplitudes(s, df, wave.hs)  # Eq. 19
        phase = spectra.random_phases(f.size, wave.seed)
        return WaveComponents(f, omega, k, a, phase, df)
    if wave.kind == "focused":
        _check_positive("focus_amplitude", wave.focus_amplitude, "focused")
        if wave.focus not in ("crest", "trough"):
            raise WaveSpecError(f"focus must be 'crest' or 'trough', got {wave.focus!r}")
        f, df, s = spectra.discretise(wave)
        omega = 2.0 * math.pi * f
        k = wavenumbers(omega, profile, g)
        a = spectra.focused_amplitudes(s, df, wave.focus_amplitude)  # Eq. 21
        phase = -k * wave.x_focus + omega * wave.t_focus  # Eq. 20
        if wave.focus == "trough":
            phase = phase + math.pi
        return WaveComponents(f, omega, k, a, phase, df)
    raise WaveSpecError(f"wave kind {wave.kind!r} unknown; expected none, regular, irregular or focused")

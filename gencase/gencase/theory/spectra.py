"""Wave spectra and their discretisation into linear components (Eqs. 19 and 21).

Spectral shapes (frequency f in Hz, peak frequency f_p = 1/T_p):
  Pierson-Moskowitz  S(f) ~ f^-5 exp(-5/4 (f_p/f)^4)
  JONSWAP            S(f) ~ f^-5 exp(-5/4 (f_p/f)^4) gamma^exp(-(f - f_p)^2 / (2 sigma^2 f_p^2)),
                     sigma = 0.07 for f <= f_p, 0.09 for f > f_p (Hasselmann et al. 1973)
The absolute level is irrelevant: irregular seas are scaled so that 4 sqrt(m0) = H_s holds for the
discrete set (m0 = sum S_i df = sum a_i^2 / 2), focused groups are scaled by Eq. 21.

Discretisation: the band [f_min, f_max] = [f_min_over_fp, f_max_over_fp] * f_p is cut into
n_components equal bins of width df = (f_max - f_min)/n; component i sits at the bin centre
f_i = f_min + (i - 1/2) df. The irregular series repeats after 1/df seconds (report.py warns when the
case lasts longer).
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .spec import WaveSpec

FloatArray = NDArray[np.float64]

#: components whose spectral density is below this fraction of the peak density count as "empty"
EMPTY_FRACTION = 1e-12


class SpectrumError(ValueError):
    """A spectrum specification that yields no usable components."""


def spectrum_shape(f: ArrayLike, fp: float, kind: str, gamma: float = 3.3) -> FloatArray:
    """Unnormalised spectral density S(f) of the given kind ('jonswap' or 'pm')."""
    fa = np.asarray(f, dtype=float)
    out = np.zeros_like(fa)
    pos = fa > 0.0
    x = fa[pos]
    base = x**-5.0 * np.exp(-1.25 * (fp / x) ** 4)
    if kind == "pm":
        out[pos] = base
    elif kind == "jonswap":
        sigma = np.where(x <= fp, 0.07, 0.09)
        out[pos] = base * gamma ** np.exp(-((x - fp) ** 2) / (2.0 * sigma**2 * fp**2))
    else:
        raise SpectrumError(f"spectrum {kind!r} unknown; expected 'jonswap' or 'pm'")
    return out


def discretise(wave: WaveSpec) -> tuple[FloatArray, float, FloatArray]:
    """Frequencies f_i [Hz], bin width df [Hz] and unnormalised S(f_i) for a spectral WaveSpec.
    Raises SpectrumError on an invalid band or when no component carries energy."""
    if not (wave.tp > 0.0 and math.isfinite(wave.tp)):
        raise SpectrumError(f"peak period tp must be positive, got {wave.tp!r}")
    if wave.n_components < 1:
        raise SpectrumError(f"n_components must be >= 1, got {wave.n_components}")
    if not (0.0 <= wave.f_min_over_fp < wave.f_max_over_fp):
        raise SpectrumError(
            f"frequency band must satisfy 0 <= f_min_over_fp < f_max_over_fp, got "
            f"[{wave.f_min_over_fp}, {wave.f_max_over_fp}]")
    if wave.spectrum == "jonswap" and not (wave.gamma >= 1.0):
        raise SpectrumError(f"JONSWAP gamma must be >= 1, got {wave.gamma!r}")
    fp = 1.0 / wave.tp
    fmin, fmax = wave.f_min_over_fp * fp, wave.f_max_over_fp * fp
    df = (fmax - fmin) / wave.n_components
    f = fmin + (np.arange(wave.n_components) + 0.5) * df
    s = spectrum_shape(f, fp, wave.spectrum, wave.gamma)
    peak = float(spectrum_shape(np.array([fp]), fp, wave.spectrum, wave.gamma)[0])
    if not np.any(s > EMPTY_FRACTION * peak):
        raise SpectrumError(
            f"no spectral energy in the band [{fmin:.6g}, {fmax:.6g}] Hz (f_p = {fp:.6g} Hz): every "
            f"component is below {EMPTY_FRACTION:g} of the peak density; widen the band around f_p")
    return f, df, s


def irregular_amplitudes(s: FloatArray, df: float, hs: float) -> FloatArray:
    """Eq. 19, a_i = sqrt(2 S_i df), with S scaled so that 4 sqrt(m0) = H_s for the discrete set."""
    m0_shape = float(np.sum(s) * df)
    scale = (hs / 4.0) ** 2 / m0_shape
    return np.sqrt(2.0 * s * scale * df)


def focused_amplitudes(s: FloatArray, df: float, a_f: float) -> FloatArray:
    """Eq. 21, a_i = A_f S_i df / sum(S_i df)."""
    return a_f * s * df / float(np.sum(s * df))


def random_phases(n: int, seed: int) -> FloatArray:
    """Phases uniform in [0, 2 pi) from numpy's PCG64 generator seeded with `seed` (reproducible)."""
    return np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, size=n)

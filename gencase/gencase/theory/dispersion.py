"""Closed-form dispersion relations (solved for k at given omega) and their group velocities.

- Eq. 18, linear waves without current:       omega^2 = g k tanh(kd)
- Eq. 24, uniform current U (Jonsson 1990):   (omega - k U)^2 = g k tanh(kd)
- Eq. 25, linear shear U = U_s + Omega_s z,
  Omega_s = U_s/d (Nwogu 2009):              (omega - k U_s)^2 = (g k - Omega_s (omega - k U_s)) tanh(kd)

Waves travel in +x with omega > 0 and k > 0; the intrinsic frequency at the surface,
sigma = omega - k U_s, must be positive (the wave is not swept backwards). Of the two roots an
opposing current admits, the long-wave one (positive absolute group velocity) is returned; when
no root exists the current blocks the wave and BlockingError is raised.
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

FloatArray = NDArray[np.float64]


class DispersionError(ValueError):
    """No admissible wavenumber for a wave component."""


class BlockingError(DispersionError):
    """An opposing current stops the wave: no propagating root (U + c_g -> 0)."""


class CriticalLayerError(DispersionError):
    """The phase speed of the wave falls inside the range of the current (critical layer)."""


def _residual(k: float, omega: float, d: float, g: float, us: float, omega_s: float) -> float:
    """Eq. 25 residual; with omega_s = 0 it is Eq. 24, with us = 0 as well Eq. 18."""
    sigma = omega - k * us
    return sigma * sigma - (g * k - omega_s * sigma) * math.tanh(k * d)


def _solve_one(omega: float, d: float, g: float, us: float, omega_s: float, what: str) -> float:
    if not (omega > 0.0 and math.isfinite(omega)):
        raise DispersionError(f"angular frequency must be positive and finite, got {omega!r}")
    if not (d > 0.0 and math.isfinite(d)):
        raise DispersionError(f"depth must be positive and finite, got {d!r}")
    k_ref = max(omega * omega / g, omega / math.sqrt(g * d))
    k_hi = 1e3 * k_ref
    if us > 0.0:  # following current: sigma > 0 requires k < omega/U_s
        k_hi = min(k_hi, omega / us * (1.0 - 1e-14))
    grid = np.geomspace(1e-4 * k_ref, k_hi, 4000)
    sigma = omega - grid * us
    f = sigma * sigma - (g * grid - omega_s * sigma) * np.tanh(grid * d)
    neg = np.nonzero(f <= 0.0)[0]
    if neg.size == 0:
        raise BlockingError(
            f"{what}: the opposing current U_s = {us} m/s blocks the wave component of frequency "
            f"f = {omega / (2 * math.pi):.6g} Hz (no propagating root of the dispersion relation; "
            f"U + c_g -> 0)")
    j = int(neg[0])
    if j == 0:
        raise DispersionError(f"{what}: no bracket for f = {omega / (2 * math.pi):.6g} Hz (internal)")
    if f[j] == 0.0:
        return float(grid[j])
    return float(brentq(_residual, grid[j - 1], grid[j], args=(omega, d, g, us, omega_s),
                        xtol=1e-300, rtol=8.9e-16, maxiter=200))


def _vectorise(omega: ArrayLike, d: float, g: float, us: float, omega_s: float, what: str) -> FloatArray:
    om = np.atleast_1d(np.asarray(omega, dtype=float))
    out = np.array([_solve_one(float(w), d, g, us, omega_s, what) for w in om.ravel()])
    return out.reshape(om.shape) if np.ndim(omega) else out.reshape(())


def k_linear(omega: ArrayLike, d: float, g: float = 9.81) -> FloatArray:
    """Wavenumber from the linear dispersion relation, Eq. 18."""
    return _vectorise(omega, d, g, 0.0, 0.0, "Eq. 18")


def k_uniform(omega: ArrayLike, d: float, u: float, g: float = 9.81) -> FloatArray:
    """Current-modified wavenumber for a uniform current u (Doppler shift), Eq. 24."""
    return _vectorise(omega, d, g, u, 0.0, "Eq. 24 (uniform current)")


def k_linear_shear(omega: ArrayLike, d: float, us: float, g: float = 9.81) -> FloatArray:
    """Current-modified wavenumber for U = U_s + (U_s/d) z, Eq. 25 (Nwogu 2009)."""
    return _vectorise(omega, d, g, us, us / d, "Eq. 25 (linearly sheared current)")


def group_velocity(k: ArrayLike, omega: ArrayLike, d: float, us: float = 0.0, omega_s: float = 0.0,
                   g: float = 9.81) -> FloatArray:
    """Absolute group velocity d omega/dk of Eq. 25 (Eq. 24 with omega_s = 0, Eq. 18 with us = 0 too),
    by implicit differentiation of the residual: c_g = -(df/dk)/(df/domega)."""
    k = np.asarray(k, dtype=float)
    om = np.asarray(omega, dtype=float)
    sigma = om - k * us
    th = np.tanh(k * d)
    sech2 = 1.0 / np.cosh(np.minimum(k * d, 350.0)) ** 2
    f_k = -2.0 * sigma * us - (g + omega_s * us) * th - (g * k - omega_s * sigma) * d * sech2
    f_w = 2.0 * sigma + omega_s * th
    return -f_k / f_w


def phase_speed(k: ArrayLike, omega: ArrayLike) -> FloatArray:
    """Absolute phase speed c = omega/k."""
    return np.asarray(omega, dtype=float) / np.asarray(k, dtype=float)

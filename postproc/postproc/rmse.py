"""Non-dimensional RMSE of the paper, Eqs. 33-35 (Yang et al. 2023, Sections 4.1-4.2).

Eq. 33, a surface-elevation time series at a fixed x over samples i = 1..n:
    RMSE(eta(x)) = sqrt( mean_i (eta_meas_i - eta_theory_i)^2 ) / max_i eta_theory_i
(the maximum of the theory over the same samples, signed, as written in the paper).

Eqs. 34-35, a velocity profile over depth j = 1..n at a fixed time t:
    RMSE(v(t)) = sqrt( mean_j (v_meas_j - v_theory_j)^2 ) / max_{j,t} |v_theory(z_j, t)|
normalised by the maximum of |theory| over the profile's heights *and over all time* (the paper:
"the RMSE values computed for time t are normalized by the maximum value over all time").

Samples where the measurement is NaN (no fluid at a gauge) are an error, not silently dropped.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def _checked(measured: ArrayLike, theory: ArrayLike, what: str) -> tuple[np.ndarray, np.ndarray]:
    m = np.asarray(measured, dtype=float)
    t = np.asarray(theory, dtype=float)
    if m.shape != t.shape or m.ndim != 1 or m.size == 0:
        raise ValueError(f"{what}: measured and theory must be equal-length 1-D series "
                         f"(got {m.shape} and {t.shape})")
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{what}: the theory has non-finite values")
    bad = ~np.isfinite(m)
    if bad.any():
        raise ValueError(f"{what}: {int(bad.sum())} of {m.size} measured samples are not finite "
                         f"(first at index {int(np.argmax(bad))})")
    return m, t


def rmse_eta(measured: ArrayLike, theory: ArrayLike) -> float:
    """Eq. 33: RMSE of a surface-elevation time series over the maximum of the theory."""
    m, t = _checked(measured, theory, "RMSE(eta), Eq. 33")
    peak = float(t.max())
    if not peak > 0:
        raise ValueError("RMSE(eta), Eq. 33: the theory's maximum over the window is not positive")
    return float(np.sqrt(np.mean((m - t) ** 2)) / peak)


def eta_level_offset(measured: ArrayLike, theory: ArrayLike) -> float:
    """Mean of (measured - theory) over the window [m]: the mean water level the series stands at
    against the theory (mass gained or lost by the flume shows here first)."""
    m, t = _checked(measured, theory, "mean level offset of eta")
    return float(np.mean(m - t))


def rmse_eta_level_removed(measured: ArrayLike, theory: ArrayLike) -> float:
    """Eq. 33 after the window-mean offset is taken out of the measurement: what RMSE(eta) is left
    besides the mean level (a diagnostic beside the paper's measure, never instead of it). Since
    the offset is the mean of the difference, RMSE^2 = RMSE_removed^2 + (offset / peak)^2."""
    m, t = _checked(measured, theory, "RMSE(eta) with the mean level removed")
    return rmse_eta(m - float(np.mean(m - t)), t)


def rmse_profile(measured: ArrayLike, theory: ArrayLike, theory_max_abs: float) -> float:
    """Eqs. 34-35: RMSE of a velocity profile at one time over max_{j,t} |theory|."""
    m, t = _checked(measured, theory, "RMSE(v), Eqs. 34-35")
    if not theory_max_abs > 0:
        raise ValueError("RMSE(v), Eqs. 34-35: the normalising maximum must be positive")
    if theory_max_abs < float(np.abs(t).max()) * (1 - 1e-12):
        raise ValueError("RMSE(v), Eqs. 34-35: the normalising maximum is below the profile's own "
                         "maximum; it must be the maximum over all time")
    return float(np.sqrt(np.mean((m - t) ** 2)) / theory_max_abs)


def rmse_series(measured: ArrayLike, theory: ArrayLike) -> float:
    """RMSE of a velocity gauge's time series over its window, over max |theory| in that window:
    Eqs. 34-35's normalisation applied to a time series at one point instead of a profile at one
    instant (not in the paper; docs/postproc.md "Velocity at the gauge"). One instant's profile
    carries the particle noise of that instant; a series over the window averages it out."""
    m, t = _checked(measured, theory, "RMSE of a velocity series")
    peak = float(np.abs(t).max())
    if not peak > 0:
        raise ValueError("RMSE of a velocity series: the theory is zero over the whole window")
    return float(np.sqrt(np.mean((m - t) ** 2)) / peak)

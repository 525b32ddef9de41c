"""Kernel and equation of state used by postproc (same formulas as the engine)."""

from __future__ import annotations

import numpy as np

from .runconf import EosParams


def wendland_2d(r: np.ndarray, h: float) -> np.ndarray:
    """Quintic Wendland kernel in 2-D, Eq. 3 of the paper.

    W(r, h) = alpha_D (1 - q/2)^4 (2q + 1) for 0 <= q = r/h <= 2, 0 beyond,
    alpha_D = 7 / (4 pi h^2).  Integrates to 1 over the plane.
    """
    q = np.asarray(r, dtype=np.float64) / h
    alpha_d = 7.0 / (4.0 * np.pi * h * h)
    t = np.clip(1.0 - 0.5 * q, 0.0, None)
    return alpha_d * t**4 * (2.0 * q + 1.0)


def wendland_2d_grad_factor(r: np.ndarray, h: float) -> np.ndarray:
    """F(r) with grad_a W_ab = F(r) (r_a - r_b) for the kernel above (the engine's grad_factor):
    dW/dr / r = -5 alpha_D / h^2 (1 - q/2)^3, 0 for q >= 2."""
    q = np.asarray(r, dtype=np.float64) / h
    alpha_d = 7.0 / (4.0 * np.pi * h * h)
    return -5.0 * alpha_d / (h * h) * np.clip(1.0 - 0.5 * q, 0.0, None) ** 3


def hydrostatic_reference_pressure(z: np.ndarray, top: float, blend: float, rho0_g: float) -> np.ndarray:
    """The engine's hydrostatic pressure reference P_ref(z) of Eq. (5) (engine/src/physics/
    hydrostatic_reference.h): with s = top - z, rho0 g (s - blend/2) for s >= blend, rho0 g s^2/(2 blend)
    for 0 < s < blend, 0 above top."""
    s = top - np.asarray(z, dtype=np.float64)
    return rho0_g * np.where(s >= blend, s - 0.5 * blend, np.where(s > 0.0, s * s / (2.0 * blend), 0.0))


def pressure_from_density(rho: np.ndarray, eos: EosParams) -> np.ndarray:
    """Pressure from density with the run's equation of state.

    Morris, Eq. 12: P = c0^2 (rho - rho0).
    Tait,   Eq. 11: P = c0^2 rho0 / gamma ((rho / rho0)^gamma - 1)  (the paper has gamma = 7).
    Computed in float64, returned as float32 (the precision of snapshot fields).
    """
    r = np.asarray(rho, dtype=np.float64)
    if eos.eos == "morris":
        p = eos.c0**2 * (r - eos.rho0)  # Eq. 12
    elif eos.eos == "tait":
        p = eos.c0**2 * eos.rho0 / eos.tait_gamma * ((r / eos.rho0) ** eos.tait_gamma - 1.0)  # Eq. 11
    else:
        raise ValueError(f"unknown equation of state {eos.eos!r} (morris or tait)")
    return p.astype(np.float32)

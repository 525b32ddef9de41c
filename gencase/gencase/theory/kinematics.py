"""The composed wave-current field: eta(x, t), u(x, z, t), w(x, z, t) and the current U(z).

Theory frame: x from the inlet interface (waves travel in +x), z from -d (bed) to 0 (still surface).
Every mode m contributes eta_m = A_m cos(theta_m), u_m = U^_m(z) cos(theta_m),
w_m = W^_m(z) sin(theta_m), theta_m = k_m x - omega_m t + phi_m:

- linear components on no, uniform or linear current (Eqs. 14-15, 22-23, 26-29):
    U^ = a sigma cosh(k(z+d))/sinh(kd),  W^ = a sigma sinh(k(z+d))/sinh(kd),  sigma = omega - k U_s
  (for no current a sigma cosh/sinh = g a k cosh(k(z+d))/(omega cosh(kd)), Eq. 15)
- linear components on a power-law or tabulated current: U^ = a F_u(z), W^ = a F_w(z) from the
  Rayleigh solution (rayleigh.py), not cosh/sinh;
- Stokes second order (Eqs. 16-17), regular waves on no or uniform current: a second harmonic mode
  (2k, 2 omega, 2 phi) with A = pi H^2/(8L) cosh(kd)(2 + cosh 2kd)/sinh^3(kd),
  U^ = 3/4 (pi H/T_r)(pi H/L) cosh(2k(z+d))/sinh^4(kd), W^ likewise with sinh(2k(z+d)),
  T_r = 2 pi / (omega - k U) the intrinsic period (for a uniform current the Stokes solution holds in
  the frame moving with the current; for U = 0, T_r = T and this is Eq. 17 exactly).

Total horizontal velocity u = U(z) + sum u_m (Eq. 27/29). w satisfies continuity, du/dx + dw/dz = 0.

Above the still surface (0 < z <= eta) the choice is constant extrapolation: every depth function and
the current are held at their value at z = 0 (the value the linear theory defines on its boundary;
cosh-extrapolation would overshoot crests and has no counterpart for Rayleigh modes). Points above
the instantaneous surface are still evaluated (same rule) unless `mask_air=True`, which gives NaN
there. Below the bed (z < -d) is an error.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .currents import CurrentProfile
from .rayleigh import RayleighModes
from .spec import CurrentSpec, WaveSpec
from .waves import WaveComponents, WaveSpecError, wave_components

FloatArray = NDArray[np.float64]
StructureFn = Callable[[FloatArray], tuple[FloatArray, FloatArray]]

#: work arrays are chunked to about this many (point x mode) entries
_CHUNK = 2_000_000


def _cosh_over_sinh(k: FloatArray, z: FloatArray, d: float) -> tuple[FloatArray, FloatArray]:
    """cosh(k(z+d))/sinh(kd) and sinh(k(z+d))/sinh(kd) for z <= 0, overflow-free for any kd.
    z has shape (nz, 1), k shape (N,)."""
    e1 = np.exp(k * z)
    e2 = np.exp(-k * (z + 2.0 * d))
    den = -np.expm1(-2.0 * k * d)
    return (e1 + e2) / den, (e1 - e2) / den


def _closed_form_structure(k: FloatArray, a: FloatArray, sigma: FloatArray, d: float) -> StructureFn:
    def fn(z: FloatArray) -> tuple[FloatArray, FloatArray]:
        c, s = _cosh_over_sinh(k, z[:, None], d)
        return a * sigma * c, a * sigma * s  # Eqs. 15, 27, 29

    return fn


def _rayleigh_structure(modes: RayleighModes, a: FloatArray) -> StructureFn:
    def fn(z: FloatArray) -> tuple[FloatArray, FloatArray]:
        fu, fw = modes.structure(z)
        return a * fu, a * fw

    return fn


def _stokes2_structure(k: float, h: float, sigma: float, d: float) -> tuple[float, StructureFn]:
    """Second harmonic of Eqs. 16-17: (eta amplitude, structure)."""
    big_l = 2.0 * math.pi / k
    kd = k * d
    eta2 = math.pi * h * h / (8.0 * big_l) * math.cosh(kd) * (2.0 + math.cosh(2.0 * kd)) / math.sinh(kd) ** 3
    coef = 0.75 * (sigma * h / 2.0) * (math.pi * h / big_l)  # 3/4 (pi H/T_r)(pi H/L)
    em = -math.expm1(-2.0 * kd)

    def fn(z: FloatArray) -> tuple[FloatArray, FloatArray]:
        zz = z[:, None]
        # cosh(2k(z+d))/sinh^4(kd) = 8 (e^{2kz-2kd} +- e^{-2kz-6kd}) / (1 - e^{-2kd})^4, overflow-free
        p = np.exp(2.0 * k * zz - 2.0 * kd)
        q = np.exp(-2.0 * k * zz - 6.0 * kd)
        return coef * 8.0 * (p + q) / em**4, coef * 8.0 * (p - q) / em**4

    return eta2, fn


def _as_float(v: ArrayLike) -> FloatArray:
    return np.asarray(v, dtype=float)


@dataclass(frozen=True)
class WaveField:
    """A linear (or Stokes-2) wave field on a steady current; see the module docstring."""

    depth: float
    g: float
    current: CurrentProfile
    wave: WaveSpec
    components: WaveComponents
    mode_k: FloatArray
    mode_omega: FloatArray
    mode_phase: FloatArray
    mode_eta: FloatArray
    structures: tuple[StructureFn, ...] = field(repr=False)
    # each structure covers a contiguous block of modes, in order

    # -------------------------------------------------------------- construction
    @staticmethod
    def build(wave: WaveSpec, current: CurrentSpec, depth: float, g: float = 9.81) -> "WaveField":
        if not (g > 0.0 and math.isfinite(g)):
            raise ValueError(f"gravity must be positive, got {g!r}")
        profile = CurrentProfile.from_spec(current, depth)
        comps = wave_components(wave, profile, g)
        structures: list[StructureFn] = []
        ks, oms, phs, etas = [comps.k], [comps.omega], [comps.phase], [comps.amplitude]
        if comps.n:
            if profile.needs_rayleigh:
                modes = RayleighModes.solve(profile, comps.k, comps.omega)
                structures.append(_rayleigh_structure(modes, comps.amplitude))
            else:
                sigma = comps.omega - comps.k * profile.u_surface
                structures.append(_closed_form_structure(comps.k, comps.amplitude, sigma, depth))
        if wave.kind == "regular" and wave.order == 2:
            if profile.kind not in ("none", "uniform"):
                raise WaveSpecError(
                    f"Stokes second-order waves (Eqs. 16-17) are implemented on no or uniform current "
                    f"only, not on a {profile.kind!r} current; use order = 1")
            k1 = float(comps.k[0])
            sigma = float(comps.omega[0] - k1 * profile.u_surface)
            eta2, fn = _stokes2_structure(k1, wave.height, sigma, depth)
            ks.append(np.array([2.0 * k1]))
            oms.append(np.array([2.0 * comps.omega[0]]))
            phs.append(np.array([2.0 * comps.phase[0]]))
            etas.append(np.array([eta2]))
            structures.append(fn)
        return WaveField(depth=float(depth), g=float(g), current=profile, wave=wave, components=comps,
                         mode_k=np.concatenate(ks), mode_omega=np.concatenate(oms),
                         mode_phase=np.concatenate(phs), mode_eta=np.concatenate(etas),
                         structures=tuple(structures))

    # -------------------------------------------------------------- structure
    @property
    def n_modes(self) -> int:
        return int(self.mode_k.size)

    def structure(self, z: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(U^, W^) of shape (len(z), n_modes); z is clipped to the surface value above z = 0."""
        zz = np.minimum(np.atleast_1d(_as_float(z)).ravel(), 0.0)
        if np.any(zz < -self.depth * (1 + 1e-12)):
            raise ValueError(f"z below the bed (z < -d = {-self.depth}): min z = {zz.min()}")
        zz = np.maximum(zz, -self.depth)
        if not self.structures:
            return np.zeros((zz.size, 0)), np.zeros((zz.size, 0))
        parts = [fn(zz) for fn in self.structures]
        return np.concatenate([p[0] for p in parts], axis=1), np.concatenate([p[1] for p in parts], axis=1)

    # -------------------------------------------------------------- kinematics
    def _sum(self, x: FloatArray, t: FloatArray, coef: FloatArray | None, zi: FloatArray | None,
             trig: Callable[[FloatArray], FloatArray]) -> FloatArray:
        """sum_m C_m cos/sin(theta_m) for flat arrays x, t (and z-index zi into coef rows)."""
        out = np.zeros(x.size)
        m = self.n_modes
        if m == 0:
            return out
        step = max(1, _CHUNK // m)
        for s in range(0, x.size, step):
            sl = slice(s, s + step)
            th = self.mode_k * x[sl, None] - self.mode_omega * t[sl, None] + self.mode_phase
            tr = trig(th)
            if coef is None:
                out[sl] = tr @ self.mode_eta
            else:
                assert zi is not None
                out[sl] = np.einsum("pm,pm->p", coef[zi[sl]], tr)
        return out

    def eta(self, x: ArrayLike, t: ArrayLike) -> FloatArray:
        """Surface elevation eta(x, t) [m] above the still level (Eqs. 14, 16, 22, 26, 28)."""
        xb, tb = np.broadcast_arrays(_as_float(x), _as_float(t))
        return self._sum(xb.ravel(), tb.ravel(), None, None, np.cos).reshape(xb.shape)

    def _velocity(self, x: ArrayLike, z: ArrayLike, t: ArrayLike, comp: int, mask_air: bool) -> FloatArray:
        xb, zb, tb = np.broadcast_arrays(_as_float(x), _as_float(z), _as_float(t))
        zf = zb.ravel()
        zu, zi = np.unique(zf, return_inverse=True)
        uh, wh = self.structure(zu)
        coef = uh if comp == 0 else wh
        out = self._sum(xb.ravel(), tb.ravel(), coef, zi.ravel(), np.cos if comp == 0 else np.sin)
        if comp == 0:
            out = out + self.current.U(np.minimum(zu, 0.0))[zi.ravel()]
        if mask_air:
            out = np.where(zf > self.eta(xb.ravel(), tb.ravel()), np.nan, out)
        return out.reshape(xb.shape)

    def u(self, x: ArrayLike, z: ArrayLike, t: ArrayLike, mask_air: bool = False) -> FloatArray:
        """Total horizontal velocity U(z) + wave-induced u (Eqs. 15, 17, 23, 27, 29) [m/s]."""
        return self._velocity(x, z, t, 0, mask_air)

    def u_wave(self, x: ArrayLike, z: ArrayLike, t: ArrayLike) -> FloatArray:
        """Wave-induced horizontal velocity only (u minus the current) [m/s]."""
        xb, zb, tb = np.broadcast_arrays(_as_float(x), _as_float(z), _as_float(t))
        return self.u(x, z, t) - self.current.U(np.minimum(zb, 0.0))

    def w(self, x: ArrayLike, z: ArrayLike, t: ArrayLike, mask_air: bool = False) -> FloatArray:
        """Vertical velocity [m/s] (the current has none)."""
        return self._velocity(x, z, t, 1, mask_air)

    def current_u(self, z: ArrayLike) -> FloatArray:
        """Current profile U_c(z) [m/s] (theory frame; held at U(0) above the surface)."""
        return self.current.U(z)


def build_field(wave: WaveSpec, current: CurrentSpec, depth: float, g: float = 9.81) -> WaveField:
    """The wave-current field of a case: components, dispersion and depth structure resolved."""
    return WaveField.build(wave, current, depth, g)

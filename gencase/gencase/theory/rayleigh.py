"""Linear waves on an arbitrary current profile U(z): dispersion and depth structure from the Rayleigh
equation (the role of the direct integration method of Li & Ellingsen 2019, Section 3.2.3).

Problem. For a mode w(z) exp(i(kx - omega t)), c = omega/k, the inviscid Rayleigh equation

    (U - c)(w'' - k^2 w) - U'' w = 0,   w(-d) = 0,
    (U(0) - c)^2 w'(0) = [g + (U(0) - c) U'(0)] w(0)      (free surface)

Formulation used here (no U'' needed). With w = (U - c) phi the equation becomes the Sturm-Liouville
form ((U - c)^2 phi')' = k^2 (U - c)^2 phi, phi(-d) = 0, and the surface condition reduces exactly to
(U(0) - c)^2 phi'(0) = g phi(0) (the U'(0) terms cancel). With V = c - U > 0 (no critical layer),
P = V^2 phi' and the bounded ratio r = phi/P (Riccati form):

    r' = 1/V^2 - k^2 V^2 r^2,  r(-d) = 0;        Q' = k^2 V^2 r,  Q(-d) = 0;   P/P(0) = exp(Q - Q(0))
    dispersion:  D(k) = g r(0) - 1 = 0.

For U = 0 this gives r = tanh(k(z+d))/(k c^2), i.e. Eq. 18. Only U (not U' or U'') enters the ODE,
so the power law (Eq. 30), whose curvature U'' ~ (z+d)^(n-2) is singular at the bed, needs no
special start; the bed-clustered variable s = z + d = d tau^m with m = 1/n makes U smooth in tau
(U = U_s tau), so the high-order integrator (DOP853) keeps its accuracy (convergence in tests).

Velocity structure, per unit surface amplitude a (eta = a cos(theta), theta = kx - omega t + phi):
    vertical    w = a F_w(z) sin(theta),  F_w = k V rho Pi
    horizontal  u = a F_u(z) cos(theta),  F_u = Pi / (r(0) V) - U' rho Pi  (= F_w'/k, continuity)
with rho = r/r(0) = phi/phi(0) and Pi = P/P(0). For U = 0 these are exactly Eqs. 14-15; for uniform
and linear currents they are Eq. 27 (F_u = sigma cosh(k(z+d))/sinh(kd), sigma = omega - k U_s).

Roots: for each component a scan of D over k in [k0/4, 4 k0] (k0 from Eq. 18, clipped below the
critical wavenumber omega/max U) brackets the first upward zero crossing (the long-wave root with
positive absolute group velocity), then a vectorised Illinois (modified regula falsi) iteration
converges it to ~1e-14 relative. No crossing below omega/max U -> CriticalLayerError; none at all
with an opposing current -> BlockingError.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import OdeSolution, solve_ivp

from .currents import CurrentProfile
from .dispersion import BlockingError, CriticalLayerError, DispersionError, k_linear

FloatArray = NDArray[np.float64]

RTOL = 1e-12
ATOL_R = 1e-17
ATOL_Q = 1e-13


def _tau_of_z(z: FloatArray, d: float, m: float) -> FloatArray:
    s = np.clip(z + d, 0.0, d)
    return (s / d) ** (1.0 / m)


def _integrate(profile: CurrentProfile, k: FloatArray, omega: FloatArray, dense: bool,
               rtol: float = RTOL) -> tuple[FloatArray, FloatArray, OdeSolution | None]:
    """Integrate (r, Q) from the bed to the surface for every (k_i, omega_i) at once.
    Returns r(0), Q(0) per component and the dense solution (tau in [0, 1]) if asked."""
    d = profile.depth
    m = profile.stretch_exponent
    n = k.size
    c = omega / k
    k2 = k * k

    def rhs(tau: float, y: FloatArray) -> FloatArray:
        s = d * tau**m
        jac = m * d * tau ** (m - 1.0) if m != 1.0 else d
        u = float(profile.U(s - d))
        v = c - u
        v2 = v * v
        r = y[:n]
        out = np.empty_like(y)
        out[:n] = jac * (1.0 / v2 - k2 * v2 * r * r)
        out[n:] = jac * k2 * v2 * r
        return out

    atol = np.concatenate([np.full(n, ATOL_R), np.full(n, ATOL_Q)])
    sol = solve_ivp(rhs, (0.0, 1.0), np.zeros(2 * n), method="DOP853", rtol=rtol, atol=atol,
                    dense_output=dense)
    if not sol.success:  # pragma: no cover - integrator failure is not expected for V > 0
        raise DispersionError(f"Rayleigh integration failed: {sol.message}")
    y1 = sol.y[:, -1]
    return y1[:n], y1[n:], (sol.sol if dense else None)


def _residual(profile: CurrentProfile, k: FloatArray, omega: FloatArray, g: float,
              rtol: float = RTOL) -> FloatArray:
    r0, _, _ = _integrate(profile, k, omega, dense=False, rtol=rtol)
    return g * r0 - 1.0


def _illinois(fun, a: FloatArray, b: FloatArray, fa: FloatArray, fb: FloatArray,
              rtol: float = 2e-15, maxit: int = 80) -> FloatArray:
    """Vectorised Illinois iteration for brackets fa < 0 < fb (any order of a, b)."""
    a, b, fa, fb = a.copy(), b.copy(), fa.copy(), fb.copy()
    side = np.zeros(a.size, dtype=int)
    c = b.copy()
    done = np.zeros(a.size, dtype=bool)
    for _ in range(maxit):
        act = ~done
        if not act.any():
            break
        ca = b[act] - fb[act] * (b[act] - a[act]) / (fb[act] - fa[act])
        fc = fun(ca, act)
        c_old = c[act]
        c[act] = ca
        idx = np.nonzero(act)[0]
        same_b = np.sign(fc) == np.sign(fb[act])
        # replace b
        ib = idx[same_b]
        b[ib], fb[ib] = ca[same_b], fc[same_b]
        fa[ib[side[ib] == 1]] *= 0.5
        side[ib] = 1
        ia = idx[~same_b]
        a[ia], fa[ia] = ca[~same_b], fc[~same_b]
        fb[ia[side[ia] == -1]] *= 0.5
        side[ia] = -1
        conv = (fc == 0.0) | (np.abs(b[act] - a[act]) <= rtol * np.abs(ca)) | (
            np.abs(ca - c_old) <= 0.1 * rtol * np.abs(ca))
        done[idx[conv]] = True
    if not done.all():  # pragma: no cover
        raise DispersionError("Rayleigh dispersion: root iteration did not converge")
    return c


def rayleigh_wavenumber(omega: ArrayLike, profile: CurrentProfile, g: float = 9.81,
                        rtol: float = RTOL) -> FloatArray:
    """Wavenumbers k(omega) of linear waves on the current profile (any kind), see module docstring."""
    om = np.atleast_1d(np.asarray(omega, dtype=float)).ravel()
    d = profile.depth
    if np.any(~(om > 0.0)):
        raise DispersionError("angular frequencies must be positive")
    umin, umax = profile.range()
    k0 = k_linear(om, d, g)
    k_crit = om / umax if umax > 0.0 else np.full(om.shape, np.inf)
    npts = 33
    lo = 0.25 * k0
    hi = np.minimum(4.0 * k0, k_crit * (1.0 - 1e-3))
    lo = np.minimum(lo, 0.5 * hi)  # a strong following current can put omega/max U below k0/4
    for _ in range(8):  # make sure D < 0 at the lower end (k -> 0 gives D -> -1)
        f_lo = _residual(profile, lo, om, g, rtol)
        bad = f_lo >= 0.0
        if not bad.any():
            break
        lo = np.where(bad, lo * 0.25, lo)
    else:  # pragma: no cover
        raise DispersionError("Rayleigh dispersion: no lower bracket found")
    grid = np.geomspace(lo, hi, npts, axis=1)  # (N, npts)
    f = _residual(profile, grid.ravel(), np.repeat(om, npts), g, rtol).reshape(grid.shape)
    a = np.empty_like(om)
    b = np.empty_like(om)
    fa = np.empty_like(om)
    fb = np.empty_like(om)
    for i in range(om.size):
        up = np.nonzero((f[i, :-1] < 0.0) & (f[i, 1:] >= 0.0))[0]
        if up.size == 0:
            j = int(np.argmax(f[i]))
            j0, j1 = max(j - 1, 0), min(j + 1, npts - 1)
            fine = np.geomspace(grid[i, j0], grid[i, j1], 65)
            ff = _residual(profile, fine, np.full(fine.size, om[i]), g, rtol)
            upf = np.nonzero((ff[:-1] < 0.0) & (ff[1:] >= 0.0))[0]
            if upf.size == 0:
                fr = om[i] / (2.0 * math.pi)
                if umax > 0.0 and hi[i] >= k_crit[i] * (1.0 - 2e-3):
                    raise CriticalLayerError(
                        f"wave component f = {fr:.6g} Hz: its phase speed would lie inside the range "
                        f"of the current [{umin:.4g}, {umax:.4g}] m/s (critical layer); not supported")
                raise BlockingError(
                    f"wave component f = {fr:.6g} Hz is blocked by the current (range "
                    f"[{umin:.4g}, {umax:.4g}] m/s): no propagating root of the Rayleigh dispersion "
                    f"relation (U + c_g -> 0)")
            a[i], b[i], fa[i], fb[i] = fine[upf[0]], fine[upf[0] + 1], ff[upf[0]], ff[upf[0] + 1]
        else:
            j = int(up[0])
            a[i], b[i], fa[i], fb[i] = grid[i, j], grid[i, j + 1], f[i, j], f[i, j + 1]
    exact = fb == 0.0
    fb = np.where(exact, 1e-300, fb)

    def fun(kk: FloatArray, act: NDArray[np.bool_]) -> FloatArray:
        return _residual(profile, kk, om[act], g, rtol)

    k = _illinois(fun, a, b, fa, fb)
    k = np.where(exact, b, k)
    return k.reshape(np.shape(omega)) if np.ndim(omega) else k.reshape(())


@dataclass(frozen=True)
class RayleighModes:
    """Depth structure of the Rayleigh modes (k_i, omega_i) on a profile; evaluate with F_u/F_w."""

    profile: CurrentProfile
    k: FloatArray
    omega: FloatArray
    r0: FloatArray
    q0: FloatArray
    sol: OdeSolution

    @staticmethod
    def solve(profile: CurrentProfile, k: FloatArray, omega: FloatArray) -> "RayleighModes":
        r0, q0, sol = _integrate(profile, np.asarray(k, float), np.asarray(omega, float), dense=True)
        assert sol is not None
        return RayleighModes(profile, np.asarray(k, float), np.asarray(omega, float), r0, q0, sol)

    def structure(self, z: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(F_u, F_w) with shape (len(z), N): horizontal/vertical velocity amplitude per unit surface
        amplitude. z is clipped to [-d, 0] (held at the surface value above z = 0)."""
        zz = np.minimum(np.atleast_1d(np.asarray(z, dtype=float)).ravel(), 0.0)
        d = self.profile.depth
        n = self.k.size
        tau = _tau_of_z(zz, d, self.profile.stretch_exponent)
        y = self.sol(tau)  # (2N, nz)
        r = y[:n].T
        q = y[n:].T
        rho = r / self.r0
        pi_ = np.exp(q - self.q0)
        v = self.omega / self.k - self.profile.U(zz)[:, None]
        with np.errstate(invalid="ignore", over="ignore"):
            shear = self.profile.dUdz(zz)[:, None] * rho
        shear = np.where(rho == 0.0, 0.0, shear)
        f_u = pi_ / (self.r0 * v) - shear * pi_
        f_w = self.k * v * rho * pi_
        return f_u, f_w

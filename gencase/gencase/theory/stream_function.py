"""Fully nonlinear steady (stream-function) regular waves on still water, Rienecker & Fenton (1981).

The paper compares its regular wave (test 1) with second-order Stokes theory (its Eqs. 1-6). For
a wave as steep as test 1's (H/d = 0.23, kd = 0.92) the second-order target lacks the
amplitude dispersion of the real wave (the third-order speed-up is ~3 %), so an SPH wave that
is right runs ahead of it along the flume (docs/validation.md, "Where test 1's are born"). This
module gives the target that has it: the Fourier approximation of the steady wave of height H,
period T and depth d, exact to the truncation N, no current (Stokes' first definition of the
phase speed: zero Eulerian mean velocity, as the inlet imposes).

Formulation (frame moving with the wave, x from a crest, z up from the bed, d = g = 1 inside):
    psi(x, z) = B0 z + sum_j B_j sinh(j k z) / cosh(j k d) cos(j k x)              stream function
    psi(x_m, Y_m) = -Q                    at N + 1 points x_m = m pi / (k N), crest to trough
    (u^2 + w^2) / 2 + Y_m = R             Bernoulli at the same points
    mean(Y) = d,  Y_0 - Y_N = H,  k (-B0) T = 2 pi   (phase speed c = -B0: zero Eulerian mean)
2N + 5 equations for k, Y_0..Y_N, B_0..B_N, Q, R, solved by Newton's method (central-difference
Jacobian; three iterations a step) with the height raised in steps from the linear wave. Surface elevation in the lab frame:
eta(x, t) = sum_j E_j cos(j (k x - omega t)) with E_j the cosine coefficients of Y_m - d.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .dispersion import k_linear

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class StreamFunctionWave:
    """A solved steady wave (dimensional): eta, u, w in the lab frame, crest at x = 0, t = 0."""
    height: float
    period: float
    depth: float
    g: float
    k: float            # wavenumber [1/m]
    c: float            # phase speed [m/s] (zero Eulerian mean current)
    eta_coeffs: FloatArray   # E_0..E_N [m], eta(theta) = sum E_j cos(j theta); E_0 = 0
    b_coeffs: FloatArray     # B_1..B_N [m^2/s], stream-function coefficients
    residual: float     # largest |equation| at the solution (non-dimensional)

    @property
    def omega(self) -> float:
        return 2.0 * np.pi / self.period

    def eta(self, x: ArrayLike, t: ArrayLike) -> FloatArray:
        """Surface elevation above still water [m] at x [m], t [s]."""
        theta = self.k * np.asarray(x, float) - self.omega * np.asarray(t, float)
        j = np.arange(len(self.eta_coeffs))
        return np.cos(np.multiply.outer(theta, j)) @ self.eta_coeffs

    def _modes(self, x: ArrayLike, z_bed: ArrayLike, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        theta = self.k * np.asarray(x, float) - self.omega * np.asarray(t, float)
        z = np.asarray(z_bed, float)
        j = np.arange(1, len(self.b_coeffs) + 1)
        jk = j * self.k
        theta, z = np.broadcast_arrays(theta, z)
        ch = np.cosh(np.multiply.outer(z, jk)) / np.cosh(jk * self.depth)
        sh = np.sinh(np.multiply.outer(z, jk)) / np.cosh(jk * self.depth)
        ang = np.multiply.outer(theta, j)
        u = (ch * np.cos(ang)) @ (jk * self.b_coeffs)
        w = (sh * np.sin(ang)) @ (jk * self.b_coeffs)
        return u, w

    def u(self, x: ArrayLike, z_bed: ArrayLike, t: ArrayLike) -> FloatArray:
        """Horizontal velocity [m/s] at height z_bed above the bed (lab frame)."""
        return self._modes(x, z_bed, t)[0]

    def w(self, x: ArrayLike, z_bed: ArrayLike, t: ArrayLike) -> FloatArray:
        """Vertical velocity [m/s] at height z_bed above the bed (lab frame)."""
        return self._modes(x, z_bed, t)[1]


def _equations(v: FloatArray, n: int, height: float, period: float) -> FloatArray:
    """Residuals of the 2N + 5 equations, non-dimensional (d = g = 1)."""
    k = v[0]
    y = v[1:n + 2]
    b0 = v[n + 2]
    b = v[n + 3:2 * n + 3]
    q, r = v[2 * n + 3], v[2 * n + 4]
    m = np.arange(n + 1)
    j = np.arange(1, n + 1)
    kx = np.outer(m * np.pi / n, j)            # j k x_m
    jk = j * k
    zy = np.outer(y, jk)
    den = np.cosh(jk)
    sh = np.sinh(zy) / den
    ch = np.cosh(zy) / den
    psi = b0 * y + (sh * np.cos(kx)) @ b
    u = b0 + (ch * np.cos(kx)) @ (jk * b)
    w = (sh * np.sin(kx)) @ (jk * b)
    weights = np.ones(n + 1)
    weights[[0, -1]] = 0.5
    return np.concatenate([
        psi + q,
        0.5 * (u * u + w * w) + y - r,
        [weights @ y / n - 1.0, y[0] - y[-1] - height, -k * b0 * period - 2.0 * np.pi],
    ])


def _newton(v: FloatArray, args: tuple, what: str, iterations: int = 30) -> FloatArray:
    """Newton's method on _equations; a forward-difference Jacobian (scipy's fsolve) stalls at
    1e-7 for N >= 8, the central one converges to round-off in three iterations."""
    with np.errstate(all="ignore"):  # a diverging iterate is refused below, not warned about
        for _ in range(iterations):
            f = _equations(v, *args)
            if np.max(np.abs(f)) < 1e-13:
                return v
            jac = np.empty((len(v), len(v)))
            for i in range(len(v)):
                dv = np.zeros(len(v))
                dv[i] = 1e-6 * max(1.0, abs(v[i]))
                jac[:, i] = (_equations(v + dv, *args) - _equations(v - dv, *args)) / (2.0 * dv[i])
            try:
                v = v - np.linalg.solve(jac, f)
            except np.linalg.LinAlgError:
                break
        res = np.max(np.abs(_equations(v, *args)))
    if not res <= 1e-9:
        raise ValueError(f"stream-function wave {what}: Newton did not converge (past breaking?)")
    return v


def solve_stream_function(height: float, period: float, depth: float, g: float = 9.81,
                          n: int = 16, steps: int = 4) -> StreamFunctionWave:
    """The steady wave of height H [m], period T [s] on depth d [m], truncated at N modes.

    Raises ValueError for a non-positive input or a wave the iteration does not converge on
    (past the breaking limit H/d ~ 0.8 in shallow water, H/L ~ 0.14 in deep water)."""
    for name, val in (("height", height), ("period", period), ("depth", depth), ("g", g)):
        if not val > 0:
            raise ValueError(f"stream-function wave: {name} must be > 0, got {val}")
    hs = height / depth
    ts = period * np.sqrt(g / depth)
    k0 = float(k_linear(2.0 * np.pi / ts, 1.0, 1.0))
    c0 = 2.0 * np.pi / (k0 * ts)
    m = np.arange(n + 1)
    v = np.zeros(2 * n + 5)
    v[0] = k0
    v[1:n + 2] = 1.0
    v[n + 2] = -c0
    v[2 * n + 3] = c0
    v[2 * n + 4] = 0.5 * c0 * c0 + 1.0
    for s in range(1, steps + 1):
        h = hs * s / steps
        if s == 1:  # linear wave of the first height as the start
            v[1:n + 2] = 1.0 + 0.5 * h * np.cos(m * np.pi / n)
            v[n + 3] = c0 * 0.5 * h / np.tanh(k0)
        v = _newton(v, (n, h, ts), f"H = {height} m, T = {period} s, d = {depth} m at H/d = {h:.3f}")
    res = float(np.max(np.abs(_equations(v, n, hs, ts))))
    y = v[1:n + 2] - 1.0
    weights = np.ones(n + 1)
    weights[[0, -1]] = 0.5
    cosines = np.cos(np.outer(np.arange(n + 1), m * np.pi / n))
    e = (2.0 / n) * cosines @ (weights * y)
    e[0] *= 0.5
    e[-1] *= 0.5
    k = v[0] / depth
    vel = np.sqrt(g * depth)
    return StreamFunctionWave(height=height, period=period, depth=depth, g=g, k=k,
                              c=-v[n + 2] * vel, eta_coeffs=e * depth,
                              b_coeffs=v[n + 3:2 * n + 3] * vel * depth, residual=res)

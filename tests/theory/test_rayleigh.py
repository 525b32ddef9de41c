"""Rayleigh-equation solver (arbitrary current profiles) against Eqs. 24/25, cosh/sinh structure, an
independent piecewise-linear-profile method, and its own convergence."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from gencase.theory import dispersion as disp
from gencase.theory.currents import CurrentProfile
from gencase.theory.rayleigh import RayleighModes, rayleigh_wavenumber
from gencase.theory.spec import CurrentSpec

G = 9.81
D = 1.5
OMEGA = 2 * math.pi * np.array([0.2, 0.333, 0.6, 1.0, 1.5])


def prof(kind, us, **kw):
    return CurrentProfile.from_spec(CurrentSpec(kind=kind, surface_velocity=us, **kw), D)


@pytest.mark.parametrize("us", [0.0, 0.1, -0.1, 0.3, -0.15])
def test_uniform_profile_reproduces_eq24(us):
    k = rayleigh_wavenumber(OMEGA, prof("uniform", us))
    ke = disp.k_uniform(OMEGA, D, us) if us else disp.k_linear(OMEGA, D)
    assert np.max(np.abs(k / ke - 1)) < 1e-10


@pytest.mark.parametrize("us", [0.15, -0.15, 0.4])
def test_linear_profile_reproduces_eq25(us):
    k = rayleigh_wavenumber(OMEGA, prof("linear", us))
    ke = disp.k_linear_shear(OMEGA, D, us)
    assert np.max(np.abs(k / ke - 1)) < 1e-10


def test_power_law_with_exponent_one_is_linear_shear():
    # U_s ((z+d)/d)^1 = U_s + (U_s/d) z: the generic solver with the power-law path must give Eq. 25
    k = rayleigh_wavenumber(OMEGA, prof("power", 0.2, exponent=1.0))
    assert np.max(np.abs(k / disp.k_linear_shear(OMEGA, D, 0.2) - 1)) < 1e-10


@pytest.mark.parametrize("kind,us", [("none", 0.0), ("uniform", 0.2), ("uniform", -0.1), ("linear", 0.15),
                                     ("linear", -0.15)])
def test_velocity_structure_is_cosh_sinh(kind, us):
    p = prof(kind, us)
    k = rayleigh_wavenumber(OMEGA, p)
    fu, fw = RayleighModes.solve(p, k, OMEGA).structure(np.linspace(-D, 0.0, 31))
    z = np.linspace(-D, 0.0, 31)[:, None]
    sigma = OMEGA - k * us  # Eq. 27: a (omega - k U_s) cosh(k(z+d))/sinh(kd)
    ref_u = sigma * np.cosh(k * (z + D)) / np.sinh(k * D)
    ref_w = sigma * np.sinh(k * (z + D)) / np.sinh(k * D)
    assert np.max(np.abs(fu - ref_u) / np.max(np.abs(ref_u), axis=0)) < 1e-9
    assert np.max(np.abs(fw - ref_w) / np.max(np.abs(ref_w), axis=0)) < 1e-9


def _piecewise_linear_k(omega, p, n_layers):
    """Independent reference: the profile replaced by n piecewise-linear layers (bed-graded nodes,
    s = d tau^3); in each layer w'' = k^2 w, across a node (U - c)[w'] = [U'] w; surface condition
    (U0 - c)^2 w'(0) = (g + (U0 - c) U0') w(0)."""
    s = D * np.linspace(0.0, 1.0, n_layers + 1) ** 3
    u = p.U(s - D)
    slope = np.diff(u) / np.diff(s)
    h = np.diff(s)

    def res(k):
        c = omega / k
        w, wp = 0.0, 1.0
        for j in range(n_layers):
            if j > 0:
                wp += (slope[j] - slope[j - 1]) * w / (u[j] - c)
            ch, sh = math.cosh(k * h[j]), math.sinh(k * h[j])
            w, wp = w * ch + wp / k * sh, w * k * sh + wp * ch
            m = max(abs(w), abs(wp))
            w, wp = w / m, wp / m
        v0 = u[-1] - c
        return (v0 * v0 * wp - (G + v0 * slope[-1]) * w) / max(abs(w), abs(wp))

    k_lin = disp.k_linear(omega, D)
    return brentq(res, 0.6 * k_lin, 1.6 * k_lin, xtol=1e-15, rtol=1e-15)


@pytest.mark.parametrize("us", [0.09, -0.09])
def test_power_law_against_piecewise_linear_reference(us):
    p = prof("power", us)
    om = 2 * math.pi / 3.0
    k = float(rayleigh_wavenumber(np.array([om]), p)[0])
    k1 = _piecewise_linear_k(om, p, 400)
    k2 = _piecewise_linear_k(om, p, 800)
    k_rich = (4 * k2 - k1) / 3  # O(n^-2) convergence -> Richardson extrapolation
    assert abs(k2 / k1 - 1) > 1e-9  # the reference does depend on its resolution ...
    assert abs(k / k_rich - 1) < 2e-8  # ... and converges to the Rayleigh solution
    assert abs(k / k_rich - 1) < abs(k / k2 - 1)


def test_power_law_convergence_with_tolerance():
    # the bed singularity U'' ~ (z+d)^(n-2) does not spoil convergence: k settles as rtol shrinks
    p = prof("power", 0.09)
    ks = [rayleigh_wavenumber(OMEGA, p, rtol=r) for r in (1e-6, 1e-8, 1e-10, 1e-12)]
    diffs = [np.max(np.abs(ks[i] / ks[-1] - 1)) for i in range(3)]
    assert diffs[0] < 1e-5 and diffs[1] < 1e-7 and diffs[2] < 1e-9
    assert diffs[2] <= diffs[0]


@pytest.mark.parametrize("us", [0.09, -0.09, 0.5])
def test_power_law_structure_continuity_and_surface(us):
    p = prof("power", us)
    k = rayleigh_wavenumber(OMEGA, p)
    modes = RayleighModes.solve(p, k, OMEGA)
    z = np.linspace(-D + 0.05, -0.01, 40)
    h = 1e-6
    fu, fw = modes.structure(z)
    _, fwp = modes.structure(z + h)
    _, fwm = modes.structure(z - h)
    # continuity: i k u^ + w^' = 0  =>  F_w' = k F_u
    assert np.max(np.abs((fwp - fwm) / (2 * h) - k * fu) / np.max(np.abs(k * fu), axis=0)) < 1e-6
    # kinematic surface condition: F_w(0) = omega - k U(0); bed: F_w(-d) = 0
    fu0, fw0 = modes.structure(np.array([0.0, -D]))
    assert np.max(np.abs(fw0[0] - (OMEGA - k * us)) / OMEGA) < 1e-10
    assert np.max(np.abs(fw0[1])) < 1e-12
    assert np.all(np.isfinite(fu0))


def test_rayleigh_satisfies_rayleigh_equation_power_law():
    # the recovered w = F_w solves (U - c)(w'' - k^2 w) - U'' w = 0 away from the bed
    us, n = 0.09, 1.0 / 3.0
    p = prof("power", us)
    om = np.array([2 * math.pi / 2.0])
    k = rayleigh_wavenumber(om, p)
    modes = RayleighModes.solve(p, k, om)
    z = np.linspace(-1.2, -0.1, 12)
    h = 1e-4
    w0 = modes.structure(z)[1][:, 0]
    wpp = (modes.structure(z + h)[1][:, 0] - 2 * w0 + modes.structure(z - h)[1][:, 0]) / h**2
    s = z + D
    upp = us * n * (n - 1) / D**2 * (s / D) ** (n - 2)
    c = om[0] / k[0]
    res = (p.U(z) - c) * (wpp - k[0] ** 2 * w0) - upp * w0
    scale = np.abs(c * k[0] ** 2 * w0)
    assert np.max(np.abs(res) / scale) < 1e-5


def test_table_profile_matches_power_law():
    s = D * np.linspace(0.0, 1.0, 400) ** 3
    z = s - D
    table = CurrentSpec(kind="table", table_z=tuple(z), table_u=tuple(0.09 * (s / D) ** (1 / 3)))
    kt = rayleigh_wavenumber(OMEGA, CurrentProfile.from_spec(table, D))
    kp = rayleigh_wavenumber(OMEGA, prof("power", 0.09))
    assert np.max(np.abs(kt / kp - 1)) < 1e-5


def test_critical_layer_is_refused():
    # a sub-surface jet of 2 m/s: a 2 Hz wave (c ~ 0.8 m/s) would have c inside the current's range
    spec = CurrentSpec(kind="table", table_z=(-D, -0.75, 0.0), table_u=(0.0, 2.0, 0.0))
    with pytest.raises(disp.CriticalLayerError, match="critical layer"):
        rayleigh_wavenumber(np.array([2 * math.pi * 2.0]), CurrentProfile.from_spec(spec, D))


def test_blocking_is_refused_power_law():
    with pytest.raises(disp.BlockingError, match="blocked"):
        rayleigh_wavenumber(np.array([2 * math.pi * 1.5]), prof("power", -1.0))
    # the same profile lets a long wave through
    assert rayleigh_wavenumber(np.array([2 * math.pi * 0.2]), prof("power", -1.0)) > 0

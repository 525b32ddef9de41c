"""Wave fields: Eqs. 14-17, 20-23, 26-29 on every current; continuity and surface conditions."""
import math

import numpy as np
import pytest

from gencase.theory import CurrentSpec, WaveSpec, WaveSpecError, build_field
from gencase.theory.dispersion import BlockingError, k_linear

G = 9.81
CURRENTS = [CurrentSpec(), CurrentSpec("uniform", 0.1), CurrentSpec("uniform", -0.1),
            CurrentSpec("linear", 0.15), CurrentSpec("linear", -0.15),
            CurrentSpec("power", 0.09), CurrentSpec("power", -0.09)]
IDS = [f"{c.kind}{c.surface_velocity:+}" for c in CURRENTS]


def test_regular_linear_no_current_is_eqs_14_15():
    d, h, t_p, ph = 0.66, 0.1, 2.0, 0.3
    f = build_field(WaveSpec(kind="regular", height=h, period=t_p, phase=ph), CurrentSpec(), d)
    om = 2 * math.pi / t_p
    k = float(k_linear(om, d))
    x, t = np.linspace(0, 9, 7)[:, None], np.linspace(0, 4, 9)[None, :]
    z = -0.3
    th = k * x - om * t + ph
    a = h / 2
    assert np.allclose(f.eta(x, t), a * np.cos(th), atol=1e-14)                                 # Eq. 14
    u_ref = G * a * k / om * np.cosh(k * (z + d)) / np.cosh(k * d) * np.cos(th)                # Eq. 15
    assert np.allclose(f.u(x, z, t), u_ref, rtol=0, atol=1e-13)
    w_ref = a * om * np.sinh(k * (z + d)) / np.sinh(k * d) * np.sin(th)
    assert np.allclose(f.w(x, z, t), w_ref, rtol=0, atol=1e-13)


def test_stokes2_matches_eqs_16_17_and_small_steepness_limit():
    d, t_p = 0.66, 2.0
    om = 2 * math.pi / t_p
    k = float(k_linear(om, d))
    big_l = 2 * math.pi / k
    x, t, z = 1.3, np.linspace(0, 4, 41), -0.2
    th = k * x - om * t
    for h in (0.15, 0.015, 0.0015):
        f2 = build_field(WaveSpec(kind="regular", order=2, height=h, period=t_p), CurrentSpec(), d)
        f1 = build_field(WaveSpec(kind="regular", order=1, height=h, period=t_p), CurrentSpec(), d)
        eta_ref = h / 2 * np.cos(th) + math.pi * h**2 / (8 * big_l) * math.cosh(k * d) / math.sinh(k * d) ** 3 * (
            2 + math.cosh(2 * k * d)) * np.cos(2 * th)                                           # Eq. 16
        u_ref = math.pi * h / t_p * math.cosh(k * (z + d)) / math.sinh(k * d) * np.cos(th) + 0.75 * (
            math.pi * h / t_p) * (math.pi * h / big_l) * math.cosh(2 * k * (z + d)) / math.sinh(k * d) ** 4 * np.cos(2 * th)  # Eq. 17
        assert np.allclose(f2.eta(x, t), eta_ref, atol=1e-14)
        assert np.allclose(f2.u(x, z, t), u_ref, atol=1e-13)
        rel = np.max(np.abs(f2.eta(x, t) - f1.eta(x, t))) / (h / 2)
        assert rel < 0.2 * h / 0.15 + 1e-12  # the second-order correction vanishes linearly with H
    assert rel < 2e-3


def test_stokes2_on_sheared_current_is_refused():
    with pytest.raises(WaveSpecError, match="Stokes"):
        build_field(WaveSpec(kind="regular", order=2, height=0.1, period=2.0), CurrentSpec("linear", 0.1), 1.0)


def test_stokes2_on_uniform_current_is_galilean():
    # in the frame moving with U the field is the no-current Stokes wave of intrinsic frequency sigma
    d, u = 1.0, 0.2
    fc = build_field(WaveSpec(kind="regular", order=2, height=0.1, period=2.0), CurrentSpec("uniform", u), d)
    k = fc.components.k[0]
    sigma = fc.components.omega[0] - k * u
    f0 = build_field(WaveSpec(kind="regular", order=2, height=0.1, period=2 * math.pi / sigma), CurrentSpec(), d)
    assert f0.components.k[0] == pytest.approx(k, rel=1e-12)
    x, t, z = 0.7, np.linspace(0, 3, 31), -0.4
    assert np.allclose(fc.u(x, z, t) - u, f0.u(x - u * t, z, t), atol=1e-13)
    assert np.allclose(fc.eta(x, t), f0.eta(x - u * t, t), atol=1e-14)


@pytest.mark.parametrize("cur", CURRENTS, ids=IDS)
@pytest.mark.parametrize("focus", ["crest", "trough"])
def test_focused_group_reaches_af_on_every_current(cur, focus):
    w = WaveSpec(kind="focused", focus_amplitude=0.05, tp=3.0, x_focus=5.5, t_focus=16.0, focus=focus)
    f = build_field(w, cur, 1.5)
    sign = 1.0 if focus == "crest" else -1.0
    assert f.eta(5.5, 16.0) == pytest.approx(sign * 0.05, abs=1e-13)
    t = np.linspace(0, 32, 3201)
    assert np.max(sign * f.eta(5.5, t)) <= 0.05 + 1e-13
    assert np.max(sign * f.eta(5.5, t[np.abs(t - 16) > 3])) < 0.5 * 0.05  # a group, not a regular wave


@pytest.mark.parametrize("cur", CURRENTS, ids=IDS)
def test_continuity_and_kinematic_surface_condition(cur):
    f = build_field(WaveSpec(kind="irregular", hs=0.1, tp=2.0, n_components=40), cur, 1.5)
    x = np.linspace(0, 11, 9)
    t, h = 12.3, 1e-5
    for z in (-1.2, -0.5, -0.05):
        dudx = (f.u(x + h, z, t) - f.u(x - h, z, t)) / (2 * h)
        dwdz = (f.w(x, z + h, t) - f.w(x, z - h, t)) / (2 * h)
        assert np.max(np.abs(dudx + dwdz)) < 1e-7 * np.max(np.abs(dudx))
    # linearised kinematic condition w(0) = eta_t + U(0) eta_x
    deta_t = (f.eta(x, t + h) - f.eta(x, t - h)) / (2 * h)
    deta_x = (f.eta(x + h, t) - f.eta(x - h, t)) / (2 * h)
    assert np.max(np.abs(f.w(x, 0.0, t) - deta_t - f.current.u_surface * deta_x)) < 1e-8
    assert np.max(np.abs(f.w(x, -1.5, t))) < 1e-12  # no flow through the bed


@pytest.mark.parametrize("cur", CURRENTS[1:5], ids=IDS[1:5])
def test_uniform_and_linear_currents_follow_eq_27(cur):
    d = 1.5
    f = build_field(WaveSpec(kind="regular", height=0.05, period=3.0), cur, d)
    k, om = f.components.k[0], f.components.omega[0]
    us = cur.surface_velocity
    z = np.linspace(-d, 0, 11)
    x, t = 2.0, 5.0
    th = k * x - om * t
    uc = us if cur.kind == "uniform" else us + us / d * z
    ref = uc + 0.025 * (om - k * us) * np.cosh(k * (z + d)) / np.sinh(k * d) * np.cos(th)   # Eq. 27
    assert np.allclose(f.u(x, z, t), ref, atol=1e-13)
    assert np.allclose(f.current_u(z), uc, atol=1e-15)


def test_above_surface_is_held_and_air_masked():
    f = build_field(WaveSpec(kind="regular", height=0.1, period=2.0), CurrentSpec("power", 0.1), 1.0)
    x, t = 0.0, 0.0  # crest at x = 0, t = 0
    assert f.u(x, 0.04, t) == pytest.approx(f.u(x, 0.0, t), abs=1e-15)
    assert f.w(x, 0.04, t) == pytest.approx(f.w(x, 0.0, t), abs=1e-15)
    assert math.isnan(f.u(x, 0.06, t, mask_air=True)) and not math.isnan(f.u(x, 0.04, t, mask_air=True))
    with pytest.raises(ValueError, match="below the bed"):
        f.u(x, -1.2, t)


def test_no_wave_field_is_the_current():
    f = build_field(WaveSpec(), CurrentSpec("power", 0.09), 1.5)
    z = np.linspace(-1.5, 0, 7)
    assert np.allclose(f.u(3.0, z, 7.0), 0.09 * ((z + 1.5) / 1.5) ** (1 / 3), atol=1e-15)
    assert np.all(f.eta(np.linspace(0, 5, 3), 2.0) == 0) and np.all(f.w(1.0, z, 1.0) == 0)


def test_blocking_current_is_refused_by_build_field():
    with pytest.raises(BlockingError):
        build_field(WaveSpec(kind="regular", height=0.05, period=0.5), CurrentSpec("uniform", -0.8), 1.5)


def test_phases_use_current_modified_k():
    w = WaveSpec(kind="focused", focus_amplitude=0.05, tp=3.0, x_focus=5.5, t_focus=16.0)
    f0 = build_field(w, CurrentSpec(), 1.5)
    f1 = build_field(w, CurrentSpec("uniform", 0.1), 1.5)
    assert np.all(f1.components.k < f0.components.k)
    assert np.allclose(f1.components.phase, -f1.components.k * 5.5 + f1.components.omega * 16.0)  # Eq. 20

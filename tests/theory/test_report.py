"""The inspect report: derived quantities and warnings."""
import json
import math

import pytest

from gencase.theory import CurrentSpec, WaveSpec
from gencase.theory.report import artificial_viscosity_nu, format_inspect, inspect_case


def test_regular_case_quantities():
    info = inspect_case(WaveSpec(kind="regular", order=2, height=0.15, period=2.0), CurrentSpec(), 0.66,
                        dp=0.02, domain_length=12, damping_length=6, duration=60)
    ch = info["characteristic"]
    assert ch["L_m"] == pytest.approx(4.52, abs=0.005)
    assert ch["kd"] == pytest.approx(2 * math.pi / ch["L_m"] * 0.66)
    assert ch["ursell"] == pytest.approx(0.15 * ch["L_m"] ** 2 / 0.66**3)
    assert ch["breaking_height_m"] == pytest.approx(0.142 * ch["L_m"] * math.tanh(ch["kd"]))
    assert info["particles"]["d_over_dp"] == pytest.approx(33)
    assert info["particles"]["fluid_particles"] == pytest.approx(900 * 33)
    assert info["warnings"] == []
    json.dumps(info)
    assert "L = 4.524 m" in format_inspect(info)


def test_focused_recommendations_and_current_effect():
    w = WaveSpec(kind="focused", focus_amplitude=0.05, tp=3.0, x_focus=5.5, t_focus=16.0)
    info = inspect_case(w, CurrentSpec("uniform", 0.1), 1.5, dp=0.02, domain_length=11, damping_length=11, duration=32)
    ch = info["characteristic"]
    assert ch["L_over_L_no_current"] > 1.0  # following current lengthens the waves
    assert info["recommended"]["domain_length_m"] == pytest.approx(1.1 * ch["L_m"])
    assert len(info["components"]) == 100 and {"f_hz", "amplitude_m", "phase_rad", "k_radpm"} <= set(info["components"][0])
    assert "phase [rad]" in format_inspect(info, components=True)


def test_warnings_linear_range_and_blocking():
    steep = inspect_case(WaveSpec(kind="regular", height=0.3, period=2.0), CurrentSpec(), 1.0)
    assert any("linear theory" in m for m in steep["warnings"])
    near = inspect_case(WaveSpec(kind="regular", height=0.01, period=1.0), CurrentSpec("uniform", -0.37), 1.5)
    assert any("blocking" in m for m in near["warnings"])
    far = inspect_case(WaveSpec(kind="regular", height=0.01, period=1.0), CurrentSpec("uniform", -0.1), 1.5)
    assert not any("blocking" in m for m in far["warnings"])
    coarse = inspect_case(WaveSpec(kind="regular", height=0.05, period=2.0), CurrentSpec(), 1.5, dp=0.03)
    assert any("H/dp" in m for m in coarse["warnings"])


def test_viscous_decay_is_lambs_in_deep_water():
    from gencase.theory.report import viscous_kept
    g, f, nu, x = 9.81, 1.0, 0.005, 6.0
    om = 2 * math.pi * f
    k = om * om / g  # deep water: c_g = g / (2 omega)
    assert float(viscous_kept(k, g / (2 * om), nu, x)) == pytest.approx(math.exp(-2 * nu * k * k * x * 2 * om / g))


def test_numerical_viscosity_warns_when_the_spectrum_loses_its_short_components():
    # test 2 (JONSWAP, H_s 0.1 m, T_p 2 s, d 1.5 m, gauge at 6 m) at dp 0.02: nu = alpha h c0 / 8
    w = WaveSpec(kind="irregular", spectrum="jonswap", hs=0.1, tp=2.0, gamma=3.3)
    nu = 0.01 * 1.5 * math.sqrt(2) * 0.02 * 109.6 / 8
    info = inspect_case(w, CurrentSpec(), 1.5, dp=0.02, domain_length=12, damping_length=6, duration=40, nu=nu)
    visc = info["numerical_viscosity"]
    assert visc["at_x_m"] == 6 and visc["nu_m2ps"] == nu
    assert 0.8 < visc["rms_kept"] < 0.9  # measured on the H100: the SPH keeps 0.84 (docs/validation.md)
    assert 0.75 < visc["f_half_hz"] < 1.0
    assert any("numerical viscosity" in m for m in info["warnings"])
    assert "numerical viscosity: nu = 0.00581" in format_inspect(info)
    # a tenth of the viscosity keeps nearly all of it and does not warn; no nu: no estimate
    calm = inspect_case(w, CurrentSpec(), 1.5, dp=0.02, domain_length=12, damping_length=6, duration=40, nu=nu / 10)
    assert calm["numerical_viscosity"]["rms_kept"] > 0.97
    assert not any("numerical viscosity" in m for m in calm["warnings"])
    assert "numerical_viscosity" not in inspect_case(w, CurrentSpec(), 1.5, dp=0.02, domain_length=12)


def test_artificial_viscosity_is_alpha_h_c0_over_8():
    """Monaghan's 2-D estimate, the one formula gencase inspect, eta_bands and current_relax use."""
    assert artificial_viscosity_nu(0.01, 0.0424, 109.6) == pytest.approx(0.01 * 0.0424 * 109.6 / 8, rel=1e-15)
    assert artificial_viscosity_nu(0.02, 0.0424, 109.6) == pytest.approx(2 * artificial_viscosity_nu(0.01, 0.0424, 109.6))

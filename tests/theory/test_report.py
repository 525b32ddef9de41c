"""The inspect report: derived quantities and warnings."""
import json
import math

import pytest

from gencase.theory import CurrentSpec, WaveSpec
from gencase.theory.report import format_inspect, inspect_case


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

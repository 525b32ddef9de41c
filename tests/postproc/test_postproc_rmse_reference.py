"""RMSE of Eqs. 33-35 against closed forms, and the theory reference of a gencase case directory."""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from postproc.rmse import eta_level_offset, rmse_eta, rmse_eta_level_removed, rmse_profile, rmse_series

ROOT = Path(__file__).resolve().parents[2]


def test_rmse_eta_of_a_constant_offset_is_offset_over_peak() -> None:
    t = np.linspace(0, 10, 1001)
    theory = 0.05 * np.cos(2 * math.pi * t / 2.0)
    assert rmse_eta(theory, theory) == 0.0
    assert rmse_eta(theory + 0.002, theory) == pytest.approx(0.002 / 0.05, rel=1e-12)


def test_rmse_eta_of_a_phase_error_matches_closed_form() -> None:
    # a cos(wt + e) - a cos(wt) has rms a*sqrt(2)*|sin(e/2)| over whole periods
    t = np.linspace(0, 20, 200001)[:-1]
    a, w, e = 0.05, math.pi, 0.1
    got = rmse_eta(a * np.cos(w * t + e), a * np.cos(w * t))
    assert got == pytest.approx(math.sqrt(2) * abs(math.sin(e / 2)), rel=1e-6)


def test_level_removed_rmse_takes_out_the_mean_offset_only() -> None:
    # a phase error e plus a level offset c over whole periods: the offset is c, the level-removed
    # RMSE is the phase error's closed form, and the two add in quadrature to Eq. 33's value
    t = np.linspace(0, 20, 200001)[:-1]
    a, w, e, c = 0.05, math.pi, 0.1, -0.004
    theory = a * np.cos(w * t)
    measured = a * np.cos(w * t + e) + c
    assert eta_level_offset(measured, theory) == pytest.approx(c, abs=1e-12)
    removed = rmse_eta_level_removed(measured, theory)
    assert removed == pytest.approx(math.sqrt(2) * abs(math.sin(e / 2)), rel=1e-6)
    assert rmse_eta(measured, theory) ** 2 == pytest.approx(removed ** 2 + (c / a) ** 2, rel=1e-9)
    # an offset alone is removed entirely; a NaN is still an error
    assert rmse_eta_level_removed(theory + 0.003, theory) == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="not finite"):
        rmse_eta_level_removed([0.0, np.nan, 0.01], [0.0, 0.01, 0.02])


def test_rmse_profile_normalises_by_the_maximum_over_all_time() -> None:
    theory = np.array([0.1, 0.2, 0.3])
    assert rmse_profile(theory + 0.01, theory, 0.5) == pytest.approx(0.01 / 0.5)
    with pytest.raises(ValueError, match="over all time"):
        rmse_profile(theory, theory, 0.2)


def test_rmse_series_of_a_current_plus_orbital_velocity_matches_closed_form() -> None:
    # u = U + a cos(wt) on an opposing current (U < 0): normalised by max |theory| = |U| + a; a phase
    # error e in the orbital part gives a sqrt(2) |sin(e/2)| / (|U| + a) over whole periods
    t = np.linspace(0, 20, 200001)[:-1]
    U, a, w, e = -0.3, 0.1, math.pi, 0.2
    theory = U + a * np.cos(w * t)
    got = rmse_series(U + a * np.cos(w * t + e), theory)
    assert got == pytest.approx(a * math.sqrt(2) * abs(math.sin(e / 2)) / (abs(U) + a), rel=1e-6)
    assert rmse_series(theory, theory) == 0.0
    with pytest.raises(ValueError, match="zero over the whole window"):
        rmse_series([0.01, 0.02], [0.0, 0.0])
    with pytest.raises(ValueError, match="not finite"):
        rmse_series([0.0, np.nan], [0.1, 0.2])


def test_nan_measurement_is_an_error_not_dropped() -> None:
    with pytest.raises(ValueError, match="not finite"):
        rmse_eta([0.0, np.nan, 0.01], [0.0, 0.01, 0.02])


def test_reference_of_a_focused_case_focuses_at_xf_tf(tmp_path: Path) -> None:
    """The reference built from case.json is the theory gencase used: the paper's test 3 focuses
    to A_f = 0.05 m at x_f = 5.5 m, t_f = 16 s; velocities come in the engine frame."""
    from postproc.reference import load_reference

    out = tmp_path / "t3"
    res = subprocess.run([sys.executable, "-m", "gencase", str(ROOT / "cases/paper/test03_focused_wave.xml"),
                          str(out), "--set", "particles.dp=0.1", "--set", "run.t_end=1"],
                         capture_output=True, text=True, cwd=ROOT / "gencase")
    assert res.returncode == 0, res.stderr
    ref = load_reference(out)
    assert float(ref.eta(5.5, 16.0)) == pytest.approx(0.05, rel=1e-9)
    # engine z = d is the still surface: same as the theory at z = 0
    assert float(ref.u(5.5, 1.5, 16.0)) == pytest.approx(float(ref.field.u(5.5, 0.0, 16.0)), rel=1e-12)
    assert float(ref.w(5.5, 0.0, 16.0)) == pytest.approx(0.0, abs=1e-12)  # no flow through the bed

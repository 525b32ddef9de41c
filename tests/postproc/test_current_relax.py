"""scripts/current_relax.py: the viscous column against closed forms (flux, steady states, early surface)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from postproc_testlib import load_script

R = load_script("current_relax")

D, US, N = 1.5, 0.15, 60  # 60 cells keep the explicit steps few
Z = (np.arange(N) + 0.5) * D / N
LINEAR = US * Z / D  # paper's linear shear (Eq. 25's U_c), bed at z = 0


@pytest.mark.parametrize("bed", R.BEDS)
def test_flux_is_held(bed):
    (u,) = R.relax(LINEAR, D, 5e-3, [20.0], bed)
    assert u.sum() == pytest.approx(LINEAR.sum(), rel=1e-12)
    assert np.abs(u - LINEAR).max() > 1e-3  # and the profile did change


def test_no_slip_bed_tends_to_the_half_parabola():
    # steady: nu u'' = -G, u(0) = 0, u'(d) = 0  ->  u = (3 Q / d^3) (d z - z^2 / 2)
    q = LINEAR.sum() * D / N
    (u,) = R.relax(LINEAR, D, 0.05, [400.0], "no-slip")  # 9 diffusion times d^2/nu
    steady = 3.0 * q / D**3 * (D * Z - Z**2 / 2.0)
    assert np.abs(u - steady).max() < 1e-3 * US


def test_free_slip_bed_tends_to_a_uniform_current():
    (u,) = R.relax(LINEAR, D, 0.05, [400.0], "free-slip")
    assert np.abs(u - US / 2.0).max() < 1e-3 * US


def test_early_surface_deficit_is_the_half_space_solution():
    # a stress-free surface on a linear profile, before the bed feels it (half-space solution):
    # u - U_c = -2 (U_s/d) sqrt(nu t) ierfc(s / (2 sqrt(nu t))), s = d - z; holding the flux adds
    # back its integral, (U_s/d) nu t, spread over the depth
    nu, t = 5e-3, 2.0
    (u,) = R.relax(LINEAR, D, nu, [t], "no-slip")
    root = math.sqrt(nu * t)
    depth_below = D - Z[-6:]
    ierfc = [math.exp(-x * x) / math.sqrt(math.pi) - x * math.erfc(x) for x in depth_below / (2 * root)]
    expected = -2.0 * (US / D) * root * np.array(ierfc) + (US / D) * nu * t / D
    assert u[-6:] - LINEAR[-6:] == pytest.approx(expected, rel=0.02)


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="bed must be"):
        R.relax(LINEAR, D, 5e-3, [1.0], "rough")
    with pytest.raises(ValueError, match="nu must be"):
        R.relax(LINEAR, D, 0.0, [1.0], "no-slip")
    with pytest.raises(ValueError, match="ascending"):
        R.relax(LINEAR, D, 5e-3, [2.0, 1.0], "no-slip")


def test_cli_reads_a_case_directory(tmp_path, capsys):
    (tmp_path / "run.conf").write_text(
        "format = wcf-run 1\nstill_water_level = 1.5\nvisc_alpha = 0.01\nh = 0.1\nc0 = 40.0\n"
        "current_file = current.dat\n")
    zc = np.linspace(0.0, D, 9)
    np.savetxt(tmp_path / "current.dat", np.c_[zc, US * zc / D], header="format = wcf-current 1")
    out = tmp_path / "relax.csv"
    assert R.main([str(tmp_path), "--times", "2", "4", "--z", "0.05", "1.45", "--cells", "60", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "nu = 5.000e-03" in text
    import pandas as pd

    table = pd.read_csv(out)
    assert list(table.columns) == ["time", "z", "du_mm_s"] and len(table) == 4
    top = table[(table.time == 4.0) & (table.z == 1.45)].du_mm_s.item()
    bed = table[(table.time == 4.0) & (table.z == 0.05)].du_mm_s.item()
    assert top < -5.0 and bed > 5.0  # the surface slows, the free-slip bed layer speeds up


def test_cli_names_a_missing_file(tmp_path, capsys):
    assert R.main([str(tmp_path), "--times", "1"]) == 2
    assert "run.conf" in capsys.readouterr().err


def test_cli_refuses_a_case_without_current(tmp_path, capsys):
    (tmp_path / "run.conf").write_text(
        "format = wcf-run 1\nstill_water_level = 1.5\nvisc_alpha = 0.01\nh = 0.1\nc0 = 40.0\n"
        "current_file = none\n")
    assert R.main([str(tmp_path), "--times", "1"]) == 2
    assert "no current" in capsys.readouterr().err

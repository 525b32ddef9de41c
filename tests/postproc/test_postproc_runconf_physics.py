"""run.conf reader, Wendland kernel (Eq. 3) and equations of state (Eqs. 11, 12)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate

from postproc.physics import pressure_from_density, wendland_2d, wendland_2d_grad_factor
from postproc.runconf import EosParams, KernelParams, RunConfError, parse_run_conf, read_run_conf

P = Path("case/run.conf")


def test_parses_keys_comments_and_blank_lines() -> None:
    c = parse_run_conf("# header\n\nrho0 = 1000  # kg/m3\n  eos=tait\nname = a = b\n", P)
    assert c.get_float("rho0") == 1000.0
    assert c.get_str("eos") == "tait"
    assert c.get_str("name") == "a = b"
    assert c.entries["eos"][1] == 4


@pytest.mark.parametrize("text, message", [
    ("rho0 = 1\nrho0 = 2\n", r"case/run.conf:2: duplicate key 'rho0' \(first set on line 1\)"),
    ("rho0 1000\n", r"case/run.conf:1: expected 'key = value'"),
    (" = 3\n", r"case/run.conf:1: empty key"),
])
def test_syntax_errors_name_file_and_line(text: str, message: str) -> None:
    with pytest.raises(RunConfError, match=message):
        parse_run_conf(text, P)


def test_typed_getters_name_file_line_key() -> None:
    c = parse_run_conf("rho0 = lots\nc0 = nan\neos = ideal\n", P)
    with pytest.raises(RunConfError, match=r"case/run.conf:1: key 'rho0': 'lots' is not a number"):
        c.get_float("rho0")
    with pytest.raises(RunConfError, match=r"case/run.conf:2: key 'c0': 'nan' is not finite"):
        c.get_float("c0")
    with pytest.raises(RunConfError, match=r"case/run.conf:3: key 'eos': 'ideal' is not one of morris, tait"):
        c.get_choice("eos", ("morris", "tait"))
    with pytest.raises(RunConfError, match=r"case/run.conf: missing key 'h'"):
        KernelParams.from_conf(c)


def test_kernel_params_must_be_positive() -> None:
    c = parse_run_conf("h = 0.04\ndp = -0.02\nrho0 = 1000\nmass_fluid = 0.4\nstill_water_level = 0.5\n", P)
    with pytest.raises(RunConfError, match=r"case/run.conf:2: key 'dp' must be > 0"):
        KernelParams.from_conf(c)


def test_read_run_conf_missing_file(tmp_path: Path) -> None:
    with pytest.raises(RunConfError, match=r"run.conf: cannot read"):
        read_run_conf(tmp_path / "run.conf")


def test_eos_params_tait_needs_gamma() -> None:
    assert EosParams.from_conf(parse_run_conf("rho0=1000\nc0=10\neos=morris\n", P)).eos == "morris"
    with pytest.raises(RunConfError, match="missing key 'tait_gamma'"):
        EosParams.from_conf(parse_run_conf("rho0=1000\nc0=10\neos=tait\n", P))


def test_wendland_normalised_and_compact() -> None:
    h = 0.0424
    # integral over the plane: int_0^2h W(r) 2 pi r dr = 1 (alpha_D = 7 / (4 pi h^2), Eq. 3)
    total, _ = integrate.quad(lambda r: wendland_2d(r, h) * 2 * math.pi * r, 0, 2 * h)
    assert total == pytest.approx(1.0, rel=1e-10)
    assert wendland_2d(0.0, h) == pytest.approx(7 / (4 * math.pi * h * h))
    assert wendland_2d(2 * h, h) == 0.0 and wendland_2d(3 * h, h) == 0.0
    # closed form at q = 1: alpha_D (1/2)^4 * 3
    assert wendland_2d(h, h) == pytest.approx(7 / (4 * math.pi * h * h) * 3 / 16, rel=1e-14)


def test_wendland_grad_factor_is_dw_dr_over_r() -> None:
    h = 0.0424
    r = np.linspace(0.05, 1.95, 20) * h
    eps = 1e-7 * h
    dw_dr = (wendland_2d(r + eps, h) - wendland_2d(r - eps, h)) / (2 * eps)
    np.testing.assert_allclose(wendland_2d_grad_factor(r, h) * r, dw_dr, rtol=1e-6)
    assert wendland_2d_grad_factor(2 * h, h) == 0.0 and wendland_2d_grad_factor(3 * h, h) == 0.0


def test_morris_eos_eq12() -> None:
    e = EosParams(rho0=1000.0, c0=20.0, eos="morris")
    np.testing.assert_allclose(pressure_from_density(np.array([1000.0, 1002.5, 995.0]), e),
                               [0.0, 400.0 * 2.5, -400.0 * 5.0], rtol=1e-6)


def test_tait_eos_eq11() -> None:
    e = EosParams(rho0=1000.0, c0=20.0, eos="tait", tait_gamma=7.0)
    rho = np.array([1000.0, 1010.0, 990.0])
    expect = 400.0 * 1000.0 / 7.0 * ((rho / 1000.0) ** 7 - 1.0)
    np.testing.assert_allclose(pressure_from_density(rho, e), expect, rtol=1e-6)
    # both equations share the linearisation dP/drho = c0^2 at rho0
    m = EosParams(rho0=1000.0, c0=20.0, eos="morris")
    small = np.array([1000.01])
    assert pressure_from_density(small, e)[0] == pytest.approx(pressure_from_density(small, m)[0], rel=1e-4)


def test_hydrostatic_reference_pressure_matches_its_closed_form_and_is_c1():
    from postproc.physics import hydrostatic_reference_pressure as pref

    top, blend, rg = 1.2, 0.2, 9810.0
    assert pref(np.array([1.2, 1.5]), top, blend, rg).tolist() == [0.0, 0.0]
    assert pref(np.array([0.3]), top, blend, rg)[0] == pytest.approx(rg * (0.9 - 0.1))
    assert pref(np.array([1.1]), top, blend, rg)[0] == pytest.approx(rg * 0.01 / 0.4)
    z = np.linspace(0.0, 1.4, 2801)
    slope = np.gradient(pref(z, top, blend, rg), z)
    assert np.abs(np.diff(slope)).max() < 0.01 * rg  # no kink: the slope changes smoothly
    assert slope[z < top - blend - 0.01] == pytest.approx(-rg)

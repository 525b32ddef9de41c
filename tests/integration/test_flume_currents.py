"""Issue 4: currents alone through the open-boundary flume (CPU backend, coarse and short for CI).

Paper tests 4a/4b (uniform current, following and opposing) and 5a (linearly sheared), at
dp = 0.1 m (d/dp = 15) and c0 = 40 m/s (10.4 sqrt(g d); Mach 0.004) instead of the paper's
dp = 0.02 m and 109.6 m/s, for 6 s, mean over the window 2-6 s (after the spin-up of the first
~1 s). Measured at mid-domain, x = 5.5 m, with the first-order corrected velocity gauge.

Tolerances (issue 4):
- uniform current: the depth-mean u within 5 % of the target; with the cases' free-slip bed and without
  the pressure reference (the cases turn it on, measured at dp 0.02; at this dp it is worse, +3.9 % at the
  bed) the profile within 3 % of U at every height at x = 3, 5.5 and 8 m (issue 6's Fig. 15 criterion;
  measured 1.2 / 0.7 / 1.4 % on 4a), while the same case with a no-slip bed (visc_boundary_factor 1) is
  off by more than 15 % at mid-domain (measured 33 %: the bed drags the lower layers,
  docs/validation.md "Uniform current: the bed");
- linear shear: the mean profile within 5 % of |U_s| at every height 0.05 d .. 0.95 d; next to the
  bed within 1 % with the hydrostatic pressure reference (gencase's default for a sheared current) and more
  than 2.5 % above the target without it (measured at x = 3 / 5.5 / 8 m: -0.0 / -0.1 / -0.1 % with,
  +3.1 / +4.0 / +3.1 % without; docs/validation.md "The hydrostatic pressure reference");
- power-law shear (tests 6a/6b, the cases' settings: the reference through the surface, alpha 0.0025,
  the bed at a tenth of the viscosity): the profile within 3 % of |U_s| at every height at x = 3, 5.5
  and 8 m and the bed row within 1 %, while the same flow over a no-slip bed (visc_boundary_factor 1)
  is more than 4 % slow at the bed row (measured on 6a at x = 3 / 5.5 / 8 m: max 1.4 / 1.3 / 1.4 %, bed
  row +0.2 % with the partial slip; bed row -5.4 / -5.1 / -5.4 % no-slip; 12 s of engine a run on one
  thread; docs/validation.md "The power law's bed row, measured" for dp 0.02);
- particle count steady: the fluid count within 3 % of the initial one at every output
  (about 2 particle layers of the 15);
- mass bookkeeping closes exactly: mass_fluid(t) - mass_fluid(0) = sum(in) - sum(out).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postproc.compare import current_error, mean_current_profile
from postproc.reference import load_reference
from postproc.runconf import KernelParams, read_run_conf

from integration_lib import CASES, gencase, run_engine

COARSE = ("particles.dp=0.1", "constants.c0=40", "run.t_end=6", "run.dt_out=0.25")
WINDOW = (2.0, 6.0)
X_MID = 5.5


def run(tmp_path_factory, name: str, *extra: str) -> Path:
    case = gencase(CASES / "paper" / f"{name}.xml", tmp_path_factory.mktemp(name) / "case",
                   *COARSE, *extra)
    run_engine(case)
    return case


def profile(case: Path) -> tuple[pd.DataFrame, float]:
    params = KernelParams.from_conf(read_run_conf(case / "run.conf"))
    prof = mean_current_profile(case, load_reference(case), X_MID, *WINDOW, params)
    us = json.loads((case / "case.json").read_text())["current"]["surface_velocity"]
    return prof, us


def log(case: Path) -> pd.DataFrame:
    return pd.read_csv(case / "out" / "log.csv")


# The uniform-current cases turn the pressure reference on, measured at dp 0.02; at this dp it is worse
# next to the bed (4a / 4b at x = 5.5 m: +3.9 / -4.0 % with it; 4a within 1.4 % without), so it is off here.
UNIFORM_AT_THIS_DP = ("physics.pressure_reference=off",)


@pytest.fixture(scope="module", params=["test04a_uniform_current_following",
                                        "test04b_uniform_current_opposing"])
def uniform(request, tmp_path_factory) -> Path:
    return run(tmp_path_factory, request.param, *UNIFORM_AT_THIS_DP)


@pytest.fixture(scope="module")
def uniform_no_slip(tmp_path_factory) -> Path:
    return run(tmp_path_factory, "test04a_uniform_current_following", "physics.visc_boundary_factor=1",
               *UNIFORM_AT_THIS_DP)


@pytest.fixture(scope="module")
def sheared(tmp_path_factory) -> Path:
    # gencase's end of the reference and the paper's alpha, as measured at this dp (the case itself now
    # carries the reference through the surface with alpha 0.001, measured at dp 0.02)
    return run(tmp_path_factory, "test05a_linear_shear_following", "physics.pressure_reference=on",
               "physics.visc_alpha=0.01")


@pytest.fixture(scope="module")
def sheared_without_reference(tmp_path_factory) -> Path:
    return run(tmp_path_factory, "test05a_linear_shear_following", "physics.pressure_reference=off",
               "physics.visc_alpha=0.01")


@pytest.fixture(scope="module", params=["test06a_power_shear_following", "test06b_power_shear_opposing"])
def power_law(request, tmp_path_factory) -> Path:
    return run(tmp_path_factory, request.param)


@pytest.fixture(scope="module")
def power_law_no_slip(tmp_path_factory) -> Path:
    return run(tmp_path_factory, "test06a_power_shear_following", "physics.visc_boundary_factor=1")


def test_uniform_current_depth_mean_within_5_percent(uniform: Path) -> None:
    prof, us = profile(uniform)
    depth_mean = float(prof["u_mean"].mean())
    assert depth_mean == pytest.approx(us, rel=0.05), prof.to_string()


def test_uniform_current_profile_within_3_percent_with_the_free_slip_bed(uniform: Path) -> None:
    assert json.loads((uniform / "case.json").read_text())["config"]["physics"]["visc_boundary_factor"] == 0
    params = KernelParams.from_conf(read_run_conf(uniform / "run.conf"))
    ref = load_reference(uniform)
    us = json.loads((uniform / "case.json").read_text())["current"]["surface_velocity"]
    for x in (3.0, 5.5, 8.0):
        prof = mean_current_profile(uniform, ref, x, *WINDOW, params)
        err = current_error(prof, us)
        assert err < 0.03, f"x = {x}: max |mean u - U| / |U| = {err:.3f}\n{prof.to_string()}"


def test_a_no_slip_bed_drags_the_uniform_current(uniform_no_slip: Path) -> None:
    prof, us = profile(uniform_no_slip)
    err = current_error(prof, us)
    assert err > 0.15, f"max |mean u - U| / |U| = {err:.3f}\n{prof.to_string()}"
    lowest = prof.sort_values("z").iloc[0]
    assert lowest["u_mean"] < 0.85 * us  # the deficit sits at the bed


def bed_row_error(prof: pd.DataFrame, us: float) -> float:
    """(mean u - U_c) / |U_s| at a mean profile's lowest height."""
    return float((prof["u_mean"].iloc[0] - prof["u_target"].iloc[0]) / abs(us))


def near_bed_error(case: Path, x: float) -> float:
    """bed_row_error of the case's mean profile at x."""
    params = KernelParams.from_conf(read_run_conf(case / "run.conf"))
    prof = mean_current_profile(case, load_reference(case), x, *WINDOW, params)
    us = json.loads((case / "case.json").read_text())["current"]["surface_velocity"]
    return bed_row_error(prof, us)


def test_the_pressure_reference_takes_out_the_near_bed_excess(sheared: Path,
                                                              sheared_without_reference: Path) -> None:
    assert read_run_conf(sheared / "run.conf").get_str("pressure_reference_top") != "none"
    assert read_run_conf(sheared_without_reference / "run.conf").get_str("pressure_reference_top") == "none"
    for x in (3.0, X_MID, 8.0):
        with_ref, without = near_bed_error(sheared, x), near_bed_error(sheared_without_reference, x)
        assert abs(with_ref) < 0.01, f"x = {x}: {with_ref:+.3f} with the reference"
        assert without > 0.025, f"x = {x}: {without:+.3f} without it (the lattice's excess)"


def test_linear_shear_profile_within_5_percent(sheared: Path) -> None:
    prof, us = profile(sheared)
    err = current_error(prof, us)
    assert err < 0.05, f"max |mean u - U_c| / |U_s| = {err:.3f}\n{prof.to_string()}"


def test_power_law_profile_within_3_percent_with_the_partial_slip_bed(power_law: Path) -> None:
    doc = json.loads((power_law / "case.json").read_text())
    assert doc["config"]["physics"]["visc_boundary_factor"] == 0.1
    params = KernelParams.from_conf(read_run_conf(power_law / "run.conf"))
    ref = load_reference(power_law)
    us = doc["current"]["surface_velocity"]
    for x in (3.0, X_MID, 8.0):
        prof = mean_current_profile(power_law, ref, x, *WINDOW, params)
        err = current_error(prof, us)
        assert err < 0.03, f"x = {x}: max |mean u - U_c| / |U_s| = {err:.3f}\n{prof.to_string()}"
        assert abs(bed_row_error(prof, us)) < 0.01, f"x = {x}\n{prof.to_string()}"


def test_a_no_slip_bed_slows_the_power_laws_bed_row(power_law_no_slip: Path) -> None:
    for x in (3.0, X_MID, 8.0):
        # 6a's current follows (U_s > 0): slow is below the target
        assert near_bed_error(power_law_no_slip, x) < -0.04, f"x = {x}"


def test_power_law_count_steady_and_mass_balance_exact(power_law: Path) -> None:
    check_count_and_mass_balance(power_law)


def check_count_and_mass_balance(case: Path) -> None:
    lg = log(case)
    n0 = lg["n_fluid"].iloc[0]
    assert (np.abs(lg["n_fluid"] - n0) <= 0.03 * n0).all(), lg[["time", "n_fluid"]].to_string()
    inflow = lg["mass_in_inlet"] + lg["mass_in_outlet"]
    outflow = lg["mass_out_inlet"] + lg["mass_out_outlet"]
    balance = lg["mass_fluid"] - lg["mass_fluid"].iloc[0] - (inflow - outflow)
    m = float(read_run_conf(case / "run.conf").get_float("mass_fluid"))
    assert np.abs(balance).max() < 1e-6 * m
    # the current really crosses the flume: about rho |U| d t in and out
    expected = 1000.0 * abs(np.mean(profile(case)[0]["u_target"])) * 1.5 * lg["time"].iloc[-1]
    assert inflow.iloc[-1] == pytest.approx(expected, rel=0.1)
    assert outflow.iloc[-1] == pytest.approx(expected, rel=0.1)


def test_uniform_current_count_steady_and_mass_balance_exact(uniform: Path) -> None:
    check_count_and_mass_balance(uniform)


def test_sheared_current_count_steady_and_mass_balance_exact(sheared: Path) -> None:
    check_count_and_mass_balance(sheared)

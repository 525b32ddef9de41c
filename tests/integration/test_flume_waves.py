"""Issue 4: waves through the open-boundary flume (CPU backend, coarse and short for CI).

1. A regular linear wave with no current (cases/regular_linear_wave.xml: H = 0.1 m, T = 2 s,
   d = 0.66 m, L = 4.52 m; dp = 0.06 m (d/dp = 11), 16 s): surface elevation at mid-domain
   (x = 6 m) against linear theory, RMSE by Eq. 33 over 8-16 s (the wave front passes x = 6 m at
   about 3.3 s), below 0.25 at this resolution (H/dp = 1.7; the paper reaches 0.093 for its
   Stokes wave at dp = 0.02 m, H/dp = 7.5); reflection from the damped end small: the envelope of
   eta along 2..10 m over 10-16 s gives K_r = (H_max - H_min) / (H_max + H_min) below 0.15.
2. The same wave on a following uniform current of 0.1 m/s (damping on vz only, beta = 300, as the
   paper does with a current): no NaN (the run ends normally), mass balance exact, the buffers keep
   their population (within 20 %: no particles piling up or stranded in them), nothing escapes
   (every fluid particle between the inlet and the outlet).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postproc.gauges import surface_profile
from postproc.reference import load_reference
from postproc.rmse import rmse_eta
from postproc.runconf import KernelParams, read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot

from integration_lib import CASES, gencase, run_engine

RMSE_BOUND = 0.25
KR_BOUND = 0.15


@pytest.fixture(scope="module")
def wave(tmp_path_factory) -> Path:
    case = gencase(CASES / "regular_linear_wave.xml", tmp_path_factory.mktemp("wave") / "case",
                   "run.t_end=16", "run.dt_out=0.1")
    run_engine(case)
    return case


@pytest.fixture(scope="module")
def wave_current(tmp_path_factory) -> Path:
    case = gencase(CASES / "regular_linear_wave.xml", tmp_path_factory.mktemp("wavecur") / "case",
                   "run.t_end=8", "run.dt_out=0.5", "current.kind=uniform",
                   "current.surface_velocity=0.1", "damping.components=z", "damping.beta=300")
    run_engine(case)
    return case


def eta_along(case: Path, xs: np.ndarray, t0: float, t1: float) -> tuple[np.ndarray, np.ndarray]:
    params = KernelParams.from_conf(read_run_conf(case / "run.conf"))
    times, etas = [], []
    for p in list_snapshots(case):
        s = read_snapshot(p)
        if t0 - 1e-9 <= s.time <= t1 + 1e-9:
            times.append(s.time)
            etas.append(surface_profile(s, xs, params))
    return np.asarray(times), np.asarray(etas)


def test_eta_at_mid_domain_against_linear_theory(wave: Path) -> None:
    times, eta = eta_along(wave, np.array([6.0]), 8.0, 16.0)
    theory = load_reference(wave).eta(6.0, times)
    err = rmse_eta(eta[:, 0], theory)
    assert err < RMSE_BOUND, f"RMSE(eta) at x = 6 m over 8-16 s = {err:.3f}"


def test_reflection_from_the_damped_end_is_small(wave: Path) -> None:
    xs = np.linspace(2.0, 10.0, 33)  # spacing 0.25 m < L/4
    _, eta = eta_along(wave, xs, 10.0, 16.0)
    height = eta.max(axis=0) - eta.min(axis=0)
    kr = (height.max() - height.min()) / (height.max() + height.min())
    assert kr < KR_BOUND, f"K_r = {kr:.3f}; H(x) = {np.round(height, 3)}"


def test_wave_on_current_stable_balanced_nothing_stranded(wave_current: Path) -> None:
    log = pd.read_csv(wave_current / "out" / "log.csv")
    assert log["time"].iloc[-1] == pytest.approx(8.0)
    inflow = log["mass_in_inlet"] + log["mass_in_outlet"]
    outflow = log["mass_out_inlet"] + log["mass_out_outlet"]
    m = read_run_conf(wave_current / "run.conf").get_float("mass_fluid")
    assert np.abs(log["mass_fluid"] - log["mass_fluid"].iloc[0] - (inflow - outflow)).max() < 1e-6 * m
    assert inflow.iloc[-1] > 0 and outflow.iloc[-1] > 0
    # the buffers neither fill up nor drain: their population (active + the reservoir above the
    # surface) stays within 20 % of its start, although the surface moves by +-H/2 = +-0.8 dp and
    # fluid enters and leaves the inlet buffer on every wave cycle
    buffers = log["n_inlet"] + log["n_outlet"] + log["n_inactive"]
    assert (np.abs(buffers - buffers.iloc[0]) <= 0.2 * buffers.iloc[0]).all(), \
        log[["time", "n_inlet", "n_outlet", "n_inactive"]].to_string()
    last = read_snapshot(list_snapshots(wave_current)[-1])
    fluid = last["type"] == 0
    assert np.all(np.isfinite(last["vx"])) and np.all(np.isfinite(last["rho"]))
    assert last["x"][fluid].min() >= 0.0 and last["x"][fluid].max() <= 18.0

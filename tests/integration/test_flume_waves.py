"""Issue 4: waves through the open-boundary flume (CPU backend, coarse and short for CI).

1. A regular linear wave with no current (cases/regular_linear_wave.xml: H = 0.1 m, T = 2 s,
   d = 0.66 m, L = 4.52 m; dp = 0.06 m (d/dp = 11), 16 s): surface elevation at mid-domain
   (x = 6 m) against linear theory, RMSE by Eq. 33 over 8-16 s (the wave front passes x = 6 m at
   about 3.3 s), below 0.25 at this resolution (H/dp = 1.7; the paper reaches 0.093 for its
   Stokes wave at dp = 0.02 m, H/dp = 7.5); reflection from the damped end small: the wave height
   H(x) (max - min of eta over 10-16 s at 33 stations along 2..10 m) is fitted by
   H0 (1 + s (x - 6)) + C cos(2kx) + S sin(2kx) (the envelope of a partially standing wave, with a
   linear decay along the flume); K_r = sqrt(C^2 + S^2) / H0 below 0.10 (measured 0.014-0.018; the
   estimator recovers K_r = 0.3 on a synthetic standing wave; in this 16-s window even an end with
   neither damping nor outlet absorption shows only 0.055, its reflection reaching the stations in
   the last seconds), and the decay over the 8 m below 40 % (measured 32 %:
   numerical dissipation at H/dp = 1.7). (The earlier measure (H_max - H_min)/(H_max + H_min) mixed
   the two: 0.15-0.17 of it was the decay.)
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
KR_BOUND = 0.10
DECAY_BOUND = 0.40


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


def envelope_fit(xs: np.ndarray, height: np.ndarray, k: float) -> tuple[float, float, float]:
    """Wave height along the flume fitted as H0 (1 + s (x - x_mid)) + C cos 2kx + S sin 2kx:
    returns (H0, K_r = sqrt(C^2 + S^2) / H0, decay = -s (x_max - x_min))."""
    xm = 0.5 * (xs[0] + xs[-1])
    basis = np.c_[np.ones_like(xs), xs - xm, np.cos(2 * k * xs), np.sin(2 * k * xs)]
    (h0, slope, c, s), *_ = np.linalg.lstsq(basis, height, rcond=None)
    return float(h0), float(np.hypot(c, s) / h0), float(-slope * (xs[-1] - xs[0]) / h0)


def test_envelope_fit_recovers_reflection_and_decay() -> None:
    # a partially standing wave, K_r = 0.3, on a 30 % linear decay: the envelope of
    # a_i e^{i(kx)} + K a_i e^{-i(kx)} has height 2 a_i |1 + K e^{-2ikx}| ~ H (1 + K cos 2kx)
    k, xs = 2.0 * np.pi / 4.52, np.linspace(2.0, 10.0, 33)
    trend = 0.1 * (1.0 - 0.3 * (xs - 6.0) / 8.0)
    height = trend * np.abs(1.0 + 0.3 * np.exp(-2j * k * xs + 0.7j))
    h0, kr, decay = envelope_fit(xs, height, k)
    assert kr == pytest.approx(0.3, abs=0.03) and kr > KR_BOUND
    assert decay == pytest.approx(0.3, abs=0.03)
    h0, kr, decay = envelope_fit(xs, trend, k)  # no reflection at all
    assert kr < 1e-9


def test_reflection_from_the_damped_end_is_small(wave: Path) -> None:
    xs = np.linspace(2.0, 10.0, 33)  # spacing 0.25 m < L/4
    _, eta = eta_along(wave, xs, 10.0, 16.0)
    height = eta.max(axis=0) - eta.min(axis=0)
    h0, kr, decay = envelope_fit(xs, height, 2.0 * np.pi / 4.52)  # L from linear dispersion
    where = f"H0 = {h0:.4f} m, decay {decay:.3f} over 8 m; H(x) = {np.round(height, 3)}"
    assert kr < KR_BOUND, f"K_r = {kr:.3f}; {where}"
    assert decay < DECAY_BOUND, where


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

"""Validation 1 (issue 2): still water in a closed tank stays at rest and hydrostatic.

Tank: 2 m x 0.5 m of water, dp = 0.02 m, mDBC bed and walls, c0 = 10 sqrt(g d), run for 2 s.
Tolerances (from the issue): after 2 s, max |v| < 1 % of sqrt(g d); bed pressure within 2 % of
rho0 g d; no particle lost; free surface within dp of its rest level.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from postproc.gauges import surface_profile
from postproc.physics import pressure_from_density
from postproc.runconf import EosParams, KernelParams, read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot

from integration_lib import CASES, gencase, run_engine

G, RHO0, D, L, DP = 9.81, 1000.0, 0.5, 2.0, 0.02


@pytest.fixture(scope="module")
def still_case(tmp_path_factory) -> Path:
    case = gencase(CASES / "still_water.xml", tmp_path_factory.mktemp("still") / "case",
                   "run.t_end=2.0", "run.dt_out=0.25", "particles.dp=0.02")
    run_engine(case)
    return case


def test_reaches_end_and_keeps_every_particle(still_case: Path) -> None:
    snaps = list_snapshots(still_case)
    first, last = read_snapshot(snaps[0]), read_snapshot(snaps[-1])
    assert last.time == pytest.approx(2.0, abs=0.01)
    assert last.counts.as_tuple() == first.counts.as_tuple()
    fluid = last["type"] == 0
    assert fluid.sum() == (L / DP) * (D / DP)
    x, z = last["x"][fluid], last["z"][fluid]
    assert x.min() > 0 and x.max() < L and z.min() > 0, "fluid left the tank"


def test_velocity_below_one_percent_of_shallow_water_speed(still_case: Path) -> None:
    last = read_snapshot(list_snapshots(still_case)[-1])
    fluid = last["type"] == 0
    vmax = float(np.hypot(last["vx"][fluid], last["vz"][fluid]).max())
    assert vmax < 0.01 * math.sqrt(G * D), f"max |v| = {vmax:.4f} m/s"


def test_bed_pressure_hydrostatic_within_two_percent(still_case: Path) -> None:
    """Pressure of the fluid extrapolated to the bed (z = 0) by a linear fit p(z) over the
    column away from the walls and the surface region, against rho0 g d: the mean over the
    snapshots of the second second (1, 1.25, ..., 2 s). At this c0 (22 m/s) the tank rings
    acoustically, ±30-40 Pa (±0.8 %) about a mean 1.7 % above rho0 g d, so one instant
    samples a phase: measured at 2 s 4983 and 5017 Pa with the mDBC pass at both half steps
    and at the predictor only, whose means over 0.5-2 s are 4990 and 4991 Pa."""
    conf = read_run_conf(still_case / "run.conf")
    fits = []
    for snap in list_snapshots(still_case):
        s = read_snapshot(snap)
        if s.time < 1.0 - 1e-9:
            continue
        fluid = (s["type"] == 0) & (s["x"] > 0.2) & (s["x"] < L - 0.2) & (s["z"] < D - 0.1)
        p = pressure_from_density(s["rho"][fluid].astype(float), EosParams.from_conf(conf))
        fits.append(np.polyfit(s["z"][fluid], p, 1))
    assert len(fits) == 5
    slope, p_bed = np.mean(fits, axis=0)
    assert p_bed == pytest.approx(RHO0 * G * D, rel=0.02)
    assert slope == pytest.approx(-RHO0 * G, rel=0.05)


def test_free_surface_within_dp_of_rest(still_case: Path) -> None:
    last = read_snapshot(list_snapshots(still_case)[-1])
    params = KernelParams.from_conf(read_run_conf(still_case / "run.conf"))
    xs = np.linspace(0.1, L - 0.1, 20)
    eta = surface_profile(last, xs, params)
    assert np.all(np.isfinite(eta))
    assert np.abs(eta).max() < DP, f"surface deviates by {np.abs(eta).max():.4f} m"


def test_still_tank_noise_script_end_to_end(tmp_path: Path) -> None:
    """scripts/still-tank-noise (the 3 m x 1.5 m tank of docs/validation.md) at dp 0.1 for 1 s:
    it writes noise.csv with a row per 0.5 s, and the interior stays still to 3 % of sqrt(g d)
    (0.11 m/s; measured 7.6 mm/s at 1 s, the lattice's start-up burst)."""
    import os
    import subprocess

    from integration_lib import ROOT, engine_path
    env = dict(os.environ, WCF_ENGINE=str(engine_path()))
    r = subprocess.run([str(ROOT / "scripts" / "still-tank-noise"), "--dp", "0.1", "--t-end", "1", "--threads", "1",
                        "--out", str(tmp_path)], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    rows = (tmp_path / "noise.csv").read_text().strip().splitlines()
    assert rows[0] == "run,time_s,rms_speed_mps,rms_w_mps" and len(rows) == 4  # t = 0, 0.5, 1
    speeds = [float(x.split(",")[2]) for x in rows[1:]]
    assert speeds[0] == 0.0 and all(0.0 < s < 0.03 * math.sqrt(G * 1.5) for s in speeds[1:])

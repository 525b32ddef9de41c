"""Validation 2 (issue 2): 2-D dam break, surge-front position against experiment.

A column a wide and 2a high (n^2 = 2) collapses onto a dry bed. The front position Z = x_front / a
against T = t sqrt(2 g / a) is compared with Koshizuka & Oka (1996) (data in tests/data, with the
source). The numerical front is the leading fluid particle's centre plus dp/2 (the edge of the
particle's cell, so that Z = 1 exactly at T = 0).

Documented range: T in [0.75, 3.0] (before that the front moves less than 2 dp at CI resolution,
after it the experiment's column reaches the end of the data). Tolerance: |Z_sph - Z_exp| / Z_exp
below 10 % at every experimental point in the range (linear interpolation of the SPH front in time).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postproc.snapshot import list_snapshots, read_snapshot

from integration_lib import CASES, ROOT, gencase, run_engine

G = 9.81
A = 0.3  # column width of cases/dam_break.xml [m]; its height is 2A
T_RANGE = (0.75, 3.0)
TOLERANCE = 0.10


def experiment(source: str) -> pd.DataFrame:
    data = pd.read_csv(ROOT / "tests" / "data" / "dam_break_front.csv", comment="#")
    return data[data.source == source]


@pytest.fixture(scope="module")
def front(tmp_path_factory) -> pd.DataFrame:
    t_end = T_RANGE[1] / math.sqrt(2 * G / A) + 0.01
    case = gencase(CASES / "dam_break.xml", tmp_path_factory.mktemp("dam") / "case",
                   f"run.t_end={t_end:.4f}", "run.dt_out=0.005")
    run_engine(case)
    dp = 0.01
    rows = []
    for path in list_snapshots(case):
        s = read_snapshot(path)
        fluid = s["type"] == 0
        rows.append((s.time * math.sqrt(2 * G / A), (s["x"][fluid].max() + dp / 2) / A))
    return pd.DataFrame(rows, columns=["Tnd", "Znd"])


def test_front_starts_at_the_column_edge(front: pd.DataFrame) -> None:
    assert front.Tnd.iloc[0] == 0.0
    assert front.Znd.iloc[0] == pytest.approx(1.0, abs=1e-9)


def test_front_matches_koshizuka_oka_within_10_percent(front: pd.DataFrame) -> None:
    exp = experiment("koshizuka_oka")
    exp = exp[(exp["T"] >= T_RANGE[0]) & (exp["T"] <= T_RANGE[1])]
    assert len(exp) >= 5
    z_sph = np.interp(exp["T"], front.Tnd, front.Znd)
    rel = np.abs(z_sph - exp["Z"].to_numpy()) / exp["Z"].to_numpy()
    report = ", ".join(f"T={t:.2f}: {zs:.3f} vs {ze:.3f}" for t, zs, ze in zip(exp["T"], z_sph, exp["Z"]))
    assert rel.max() < TOLERANCE, f"front off by {rel.max():.1%}: {report}"


def test_front_moves_monotonically(front: pd.DataFrame) -> None:
    assert np.all(np.diff(front.Znd) >= -1e-9)

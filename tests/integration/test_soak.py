"""Issue 8, soak at CI size: scripts/soak on the current-only flume, coarse and short.

Paper test 4a (uniform following current 0.1 m/s, d = 1.5 m, 11 m flume) at dp = 0.1 m and
c0 = 40 m/s for 10 s (the soak script's own CPU-size version runs 10x the paper's 32 s;
docs/reliability.md). Bounds, each a statement about drift that a leak or an imbalance at the
open boundaries would break:
- the run ends normally and the soak table covers it;
- fluid volume: |V(end) - V(0)| / V(0) < 1 % (the buffers neither breed nor starve particles);
- mean water level over the working section moves by less than 0.3 dp from the first output
  (the absorbing outlet holds the level; without it the level drifts by the mass imbalance);
- active buffer particles stay within 10 % of their first count; the reservoir stays bounded
  (at most the buffers' own count);
- memory: the engine's RSS grows by less than 5 % from 10 % of the run to the end.
Time per step is reported by the script, not asserted (a timing is a benchmark, not a test).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pandas as pd
import pytest

from integration_lib import ROOT, engine_path

sys.path.insert(0, str(ROOT / "scripts"))
import soak  # noqa: E402


@pytest.fixture(scope="module")
def result(tmp_path_factory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("soak")
    rc = soak.main([str(out), "--cases", "current", "--dp", "0.1", "--c0", "40", "--t-end", "10",
                    "--engine", str(engine_path())])
    assert rc == 0
    rows = json.loads((out / "soak.json").read_text())
    assert len(rows) == 1
    return out / "current", rows[0]


def test_the_run_completes(result) -> None:
    case, row = result
    assert row["exit_status"] == 0
    table = pd.read_csv(case / "soak.csv")
    assert table["time"].iloc[-1] == pytest.approx(10.0)
    assert table["mean_level"].notna().all()


def test_fluid_volume_and_mean_level_do_not_drift(result) -> None:
    _, row = result
    assert abs(row["volume_change"]) < 0.01, row
    assert abs(row["level_change_dp"]) < 0.3, row


def test_buffer_populations_stay_bounded(result) -> None:
    case, row = result
    table = pd.read_csv(case / "soak.csv")
    first = table["n_buffer"].iloc[0]
    assert table["n_buffer"].between(0.9 * first, 1.1 * first).all(), table["n_buffer"].tolist()
    assert row["n_inactive_max"] <= first


def test_memory_does_not_grow(result) -> None:
    _, row = result
    assert row["rss_mb_early"] > 0
    assert row["rss_growth"] < 0.05, row


def test_memory_figures_skip_the_sample_taken_while_the_engine_exits() -> None:
    """The last /proc sample of an exiting process has no VmRSS line (nan): the summary uses the
    last finite sample (the GPU soak of 2026-12-13 printed 'RSS end nan' before this)."""
    table = pd.DataFrame({"time": [0.0, 1.0, 2.0, 3.0], "volume": [1.0] * 4,
                          "mean_level": [0.0] * 4, "n_fluid": [10] * 4, "n_buffer": [4] * 4,
                          "n_inactive": [0] * 4, "step_time_s": [1e-3] * 4,
                          "cpu_per_step_s": [1e-3] * 4})
    rss = [(0.1 * i, 100.0 + 0.1 * i, 0.01 * i) for i in range(20)] + [(2.1, float("nan"), 0.2)]
    s = soak.summarise("x", table, rss, dp=0.1, backend="cpu", wall=2.1, rc=0)
    assert s.rss_mb_end == pytest.approx(101.9)
    assert s.rss_mb_early == pytest.approx(100.2)
    assert 0 < s.rss_growth < 0.02

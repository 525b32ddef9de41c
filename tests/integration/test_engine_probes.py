"""Issue 6/7: the engine's in-run probes (out/probes.csv) agree with postproc's snapshot gauges.

A short coarse wave flume (cases/regular_linear_wave.xml shortened to 3.96 m, damping over 2.64-3.96 m,
dp = 0.066 m (d/dp = 10), 1 s, snapshots every 0.25 s, probes every 0.05 s; one engine thread,
about 2 s; with 2 threads on the loaded 2-core machine the same run took 60 s) with four gauges. At every snapshot time the probe row of the same step is compared with
postproc.gauges.gauge_snapshot on the snapshot: both evaluate the same method (kernel mass-sum
surface with fraction 0.52 and steps dp/8, first-order corrected velocity) on the same particles,
the engine with a float kernel, so they agree to round-off: |d eta| < 1e-6 m (1e-5 dp) and
|d u|, |d w| < 1e-6 m/s (measured: 6e-9 m and 4e-10 m/s). probes.csv has one row at t = 0 and
one per k * probe_dt (21 rows).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from postproc.gauges import gauge_snapshot, load_case_gauges
from postproc.probes import read_probes_csv
from postproc.runconf import KernelParams, read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot

from integration_lib import CASES, gencase, run_engine

T_END, DT_OUT, PROBE_DT = 1.0, 0.25, 0.05
ETA_TOL = 1e-6  # m
VEL_TOL = 1e-6  # m/s
#: gauges inside the shortened flume (the wave front passes x = 1 m at about 0.5 s)
GAUGES = """<gauges>
    <gauge name="eta_x0.5" x="0.5"/>
    <gauge name="eta_x1" x="1.0"/>
    <gauge name="vel_x0.5" x="0.5" z="0.5" kind="velocity"/>
    <gauge name="vel_x1_low" x="1.0" z="0.1" kind="velocity"/>
  </gauges>"""


@pytest.fixture(scope="module")
def flume(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("probes")
    text = (CASES / "regular_linear_wave.xml").read_text(encoding="utf-8")
    head, rest = text.split("<gauges>", 1)
    xml = tmp / "flume.xml"
    xml.write_text(head + GAUGES + rest.split("</gauges>", 1)[1], encoding="utf-8")
    case = gencase(xml, tmp / "case",
                   "particles.dp=0.066", "geometry.length=3.96", "damping.x0=2.64", "damping.x1=3.96",
                   f"run.t_end={T_END}", f"run.dt_out={DT_OUT}", f"run.probe_dt={PROBE_DT}")
    run_engine(case, "--threads", "1")
    return case


def test_probes_csv_has_one_row_per_probe_time(flume: Path) -> None:
    df = read_probes_csv(flume / "out" / "probes.csv")
    gauges = load_case_gauges(flume)
    assert list(df.columns) == ["time"] + [c for g in gauges for c in g.columns]
    assert len(df) == round(T_END / PROBE_DT) + 1
    due = PROBE_DT * np.arange(len(df))
    dt_max = np.diff(df["time"]).max()
    assert np.all(df["time"] >= due - 1e-12) and np.all(df["time"] - due < min(dt_max, PROBE_DT))
    assert df.drop(columns="time").notna().all().all()


def test_probes_agree_with_snapshot_gauges(flume: Path) -> None:
    probes = read_probes_csv(flume / "out" / "probes.csv")
    params = KernelParams.from_conf(read_run_conf(flume / "run.conf"))
    gauges = load_case_gauges(flume)
    snaps = list_snapshots(flume)
    assert len(snaps) == round(T_END / DT_OUT) + 1
    moving = 0.0
    for path in snaps:
        snap = read_snapshot(path)
        match = probes[np.abs(probes["time"] - snap.time) <= 1e-12 * max(1.0, snap.time)]
        assert len(match) == 1, f"no probe row at the snapshot time {snap.time!r}"
        row = gauge_snapshot(snap, gauges, params)
        for g in gauges:
            for col in g.columns:
                tol = ETA_TOL if col.startswith("eta:") else VEL_TOL
                got, want = float(match[col].iloc[0]), row[col]
                assert abs(got - want) < tol, f"{col} at t = {snap.time}: probe {got} vs snapshot {want}"
                if col.startswith("eta:"):
                    moving = max(moving, abs(want))
    assert moving > 0.005  # the wave has arrived: the comparison is not between two still surfaces


def test_postproc_gauges_from_probes(flume: Path, tmp_path: Path) -> None:
    from postproc.cli import main

    out = tmp_path / "g.csv"
    assert main(["gauges", str(flume), "--probes", "--out", str(out)]) == 0
    import pandas as pd

    df = pd.read_csv(out)
    ref = read_probes_csv(flume / "out" / "probes.csv")
    assert list(df.columns) == list(ref.columns)
    assert np.allclose(df.to_numpy(), ref.to_numpy(), rtol=1e-8, atol=1e-12)


@pytest.mark.parametrize("text, expect", [
    ("", ":1: empty file"),
    ("t,a_eta\n0,1\n", ":1: expected the first column 'time'"),
    ("time,a_u\n0,1\n", ":1: column 2 'a_u': expected NAME_eta or NAME_u followed by NAME_w"),
    ("time,a_eta,a_eta\n0,1,2\n", ":1: a probe is listed twice"),
    ("time,a_eta\n0,1\n0.1\n", ":3: expected 2 values, got 1"),
    ("time,a_eta\n0,x\n", ":2: expected numbers"),
    ("time,a_eta\n0,1\n0.2,1\n0.1,1\n", ":4: times must increase"),
    ("time,a_eta\n0,inf\n", ":2: time must be finite"),
])
def test_probes_reader_rejects_malformed_files(tmp_path: Path, text: str, expect: str) -> None:
    from postproc.probes import ProbesError

    p = tmp_path / "probes.csv"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(ProbesError) as e:
        read_probes_csv(p)
    assert str(p) + expect in str(e.value)


def test_probes_reader_reads_nan_and_names_with_underscores(tmp_path: Path) -> None:
    p = tmp_path / "probes.csv"
    p.write_text("time,a_b_eta,v_1_u,v_1_w\n0,nan,1,2\n0.5,0.01,3,4\n", encoding="utf-8")
    df = read_probes_csv(p)
    assert list(df.columns) == ["time", "eta:a_b", "u:v_1", "w:v_1"]
    assert np.isnan(df["eta:a_b"][0]) and df["w:v_1"][1] == 4.0

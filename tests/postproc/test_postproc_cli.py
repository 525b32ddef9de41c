"""The postproc command line: gauges time series, plot, info, errors and exit status."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postproc.cli import main

from postproc_testlib import LinearWave, Tank, write_wave_case

TANK = Tank(length=2.0)
WAVE = LinearWave(a=0.02, wavelength=1.0, d=TANK.d)
TIMES = [0.0, 0.1, 0.2, 0.3]


@pytest.fixture
def case(tmp_path: Path) -> Path:
    c = tmp_path / "case"
    write_wave_case(c, TANK, WAVE, TIMES)
    return c


def test_gauges_time_series_against_linear_theory(case: Path, tmp_path: Path) -> None:
    out = tmp_path / "g" / "gauges.csv"
    # synthetic lattice data: the lattice-exact fraction 0.5 (the default 0.52 is for engine output)
    assert main(["gauges", str(case), "--eta", "0.8", "1.05", "--vel", "1.2,0.25", "--out", str(out),
                 "--fraction", "0.5"]) == 0
    df = pd.read_csv(out)
    assert list(df.columns) == ["time", "step", "eta:x0.8", "eta:x1.05", "u:x1.2_z0.25", "w:x1.2_z0.25"]
    np.testing.assert_allclose(df["time"], TIMES)
    assert list(df["step"]) == [0, 100, 200, 300]
    t = np.array(TIMES)
    for x in (0.8, 1.05):  # 2 % of a, as in the unit tests
        expect = [WAVE.eta(np.array([x]), ti)[0] for ti in t]
        np.testing.assert_allclose(df[f"eta:x{x:g}"], expect, atol=0.02 * WAVE.a)
    ue = [WAVE.velocity(np.array([1.2]), np.array([0.25]), ti) for ti in TIMES]
    np.testing.assert_allclose(df["u:x1.2_z0.25"], [u[0][0] for u in ue], atol=1e-3 * WAVE.a * WAVE.omega)
    np.testing.assert_allclose(df["w:x1.2_z0.25"], [u[1][0] for u in ue], atol=1e-3 * WAVE.a * WAVE.omega)
    meta = json.loads((tmp_path / "g" / "gauges.meta.json").read_text())
    assert meta["surface_method"] == {"fraction": 0.5, "dz_over_dp": 0.125}
    assert meta["params"]["h"] == pytest.approx(TANK.h)


def test_gauges_from_case_json_then_plot(case: Path) -> None:
    (case / "case.json").write_text(json.dumps({"name": "t", "gauges": [
        {"name": "WG", "kind": "eta", "x": 1.0},
        {"name": "VG", "kind": "velocity", "x": 1.0, "z": 0.3}]}))
    assert main(["gauges", str(case), "--fraction", "0.5"]) == 0
    assert json.loads((case / "gauges.meta.json").read_text())["surface_method"]["fraction"] == 0.5
    df = pd.read_csv(case / "gauges.csv")
    assert list(df.columns) == ["time", "step", "eta:WG", "u:VG", "w:VG"]
    assert df["eta:WG"].iloc[0] == pytest.approx(WAVE.a, abs=0.02 * WAVE.a)
    png = case / "g.png"
    assert main(["plot", str(case), "--csv", str(case / "gauges.csv"), "--out", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000


def test_case_json_errors(case: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (case / "case.json").write_text(json.dumps({"gauges": [{"name": "VG", "kind": "velocity", "x": 1.0}]}))
    assert main(["gauges", str(case)]) == 1
    assert "case.json: gauges[0]: gauge 'VG': a velocity gauge needs z" in capsys.readouterr().err
    (case / "case.json").write_text(json.dumps({"gauges": [{"kind": "eta", "x": 1.0}]}))
    assert main(["gauges", str(case)]) == 1
    assert "gauges[0]: missing key 'name'" in capsys.readouterr().err


def test_no_gauges_anywhere_is_an_error(case: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["gauges", str(case)]) == 1  # no case.json: tolerated, but then nothing to gauge
    assert "no gauges" in capsys.readouterr().err


def test_corrupt_snapshot_reported(case: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = case / "out" / "snap_00002.bin"
    f.write_bytes(f.read_bytes()[:1000])
    assert main(["gauges", str(case), "--eta", "1.0"]) == 1
    err = capsys.readouterr().err
    assert "postproc: error: snap_00002.bin: truncated: header says" in err and "file has 1000" in err


def test_bad_vel_argument(case: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(["gauges", str(case), "--vel", "1.0"])
    assert e.value.code == 2 and "expected X,Z" in capsys.readouterr().err


def test_plot_rejects_non_gauge_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    csv = tmp_path / "x.csv"
    csv.write_text("a,b\n1,2\n")
    assert main(["plot", str(tmp_path), "--csv", str(csv), "--out", str(tmp_path / "x.png")]) == 1
    assert "no 'time' column" in capsys.readouterr().err


def test_info(case: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", str(case / "out" / "snap_00001.bin")]) == 0
    out = capsys.readouterr().out
    assert f"t = 0.1 s, step 100, n = {TANK.grid()[0].size}" in out and "rho" in out


def test_entry_points_exit_status_and_help(case: Path) -> None:
    src = Path(__file__).resolve().parents[2] / "postproc"  # the working-tree package
    env = dict(os.environ, MPLBACKEND="Agg",
               PYTHONPATH=os.pathsep.join([str(src), os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-m", "postproc", "gauges", "--help"], capture_output=True,
                       text=True, env=env)
    assert r.returncode == 0 and "--eta" in r.stdout and "--vel" in r.stdout
    r = subprocess.run([sys.executable, "-m", "postproc", "vtk", str(case / "nope")],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 1 and "nope: no such case directory" in r.stderr and r.stdout == ""
    exe = Path(sys.executable).with_name("postproc")
    if exe.exists():  # console script, present once the package is pip-installed
        r = subprocess.run([str(exe), "--help"], capture_output=True, text=True, env=env)
        assert r.returncode == 0 and "vtk" in r.stdout and "gauges" in r.stdout and "plot" in r.stdout

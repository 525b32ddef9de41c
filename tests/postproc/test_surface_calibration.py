"""The surface gauge's threshold on DISORDERED still water (docs/postproc.md, "Calibration on
disordered still water"): a randomly jittered lattice, and a short engine run of cases/still_water.xml
after its particles have moved. Tolerances are stated in units of dp beside each assertion."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from postproc.gauges import CALIBRATED_FRACTION, LATTICE_FRACTION, SurfaceMethod

sys.path.insert(0, str(Path(__file__).parent))
from calibrate_surface_gauge import engine_bias, jitter_bias, zero_crossing  # noqa: E402
from postproc_testlib import ROOT, Tank  # noqa: E402

ENGINE = ROOT / "build" / "engine" / "wcf-engine"


def test_jittered_lattice_is_read_without_bias_at_the_lattice_fraction() -> None:
    tank = Tank(length=1.2)
    f = np.array([LATTICE_FRACTION, CALIBRATED_FRACTION])
    b = jitter_bias(tank, eps=0.2, seeds=3, fractions=f)
    # jitter +-0.2 dp: mean over 141 gauges x 3 seeds; measured -0.003 dp (tolerance 0.01 dp)
    assert abs(b[0]) < 0.01
    # the calibrated fraction reads a lattice low: measured -0.055 dp (slope d bias/df = -2.75 dp)
    assert -0.075 < b[1] < -0.035


def test_zero_crossing() -> None:
    assert zero_crossing(np.array([0.4, 0.5, 0.6]), np.array([0.3, 0.1, -0.1])) == pytest.approx(0.55)


@pytest.fixture(scope="module")
def still_run(tmp_path_factory) -> Path:
    if not ENGINE.is_file():
        pytest.skip(f"{ENGINE} not built (make engine)")
    case = tmp_path_factory.mktemp("still") / "still"
    gencase = Path(sys.executable).parent / "gencase"
    subprocess.run([str(gencase), str(ROOT / "cases" / "still_water.xml"), str(case), "--force",
                    "--set", "particles.dp=0.05", "--set", "run.t_end=2.0", "--set", "run.dt_out=0.25"],
                   check=True, capture_output=True)
    subprocess.run([str(ENGINE), str(case), "--backend", "cpu", "--threads", "1"], check=True,
                   capture_output=True, timeout=300)
    return case


def test_engine_still_water_is_read_without_bias_at_the_calibrated_fraction(still_run: Path) -> None:
    """Still water after 1-2 s of the engine (particles moved ~0.1-0.2 dp rms, surface layer
    rearranged): the default fraction reads the mass level M / (rho0 L) without bias, 0.5 reads high."""
    assert SurfaceMethod().fraction == CALIBRATED_FRACTION
    dp, rows = engine_bias(still_run, fractions=np.array([LATTICE_FRACTION, CALIBRATED_FRACTION]))
    assert dp == 0.05 and len(rows) == 5          # t = 1, 1.25, ..., 2 s
    mean = np.mean([r["bias_dp"] for r in rows], axis=0)
    # measured (8 s run, docs): +0.05..0.07 dp at f = 0.5 and +0.01 dp at f = 0.52; tolerance 0.04 dp
    assert abs(mean[1]) < 0.04, mean
    assert mean[0] > mean[1] + 0.04, mean          # the lattice fraction reads the disordered surface high

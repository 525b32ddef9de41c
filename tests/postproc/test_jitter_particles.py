"""scripts/jitter_particles.py: only fluid particles move, within the bound, and carry the current of their new height."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
from postproc_testlib import load_script  # noqa: E402

J = load_script("jitter_particles")

sys.path.insert(0, str(ROOT / "postproc"))
from postproc.snapshot import read_snapshot  # noqa: E402

CASE = ROOT / "cases" / "paper" / "test05a_linear_shear_following.xml"


def test_offsets_stay_within_the_bound_and_the_water():
    rng = np.random.default_rng(3)
    dp = 0.05
    x = np.repeat((np.arange(40) + 0.5) * dp, 30)
    z = np.tile((np.arange(30) + 0.5) * dp, 40)
    nx, nz = J.jitter(x, z, dp, 0.2, 30 * dp, rng)
    assert np.abs(nx - x).max() <= 0.2 * dp and np.abs(nz - z).max() <= 0.2 * dp
    assert np.abs(nz - z).max() > 0.15 * dp  # it did move them
    assert nz.min() >= dp / 4 and nz.max() <= 30 * dp - dp / 4
    with pytest.raises(ValueError, match="amplitude"):
        J.jitter(x, z, dp, 0.5, 30 * dp, rng)


def test_a_generated_case_is_rewritten_in_place(tmp_path):
    case = tmp_path / "c"
    gencase = ROOT / ".venv" / "bin" / "gencase"
    subprocess.run([str(gencase), str(CASE), str(case), "--set", "particles.dp=0.1"], check=True,
                   capture_output=True)
    before = read_snapshot(case / "particles.bin")
    assert J.main([str(case), "--amplitude", "0.1", "--seed", "2"]) == 0
    after = read_snapshot(case / "particles.bin")
    fluid = before["type"] == 0
    assert np.array_equal(before["type"], after["type"]) and before.n == after.n
    assert after["rho"].dtype == np.float64  # still gencase's particle-file layout (formats.md)
    moved = np.hypot(after["x"] - before["x"], after["z"] - before["z"])
    assert moved[~fluid].max() == 0.0 and moved[fluid].max() > 0.05 * 0.1
    assert np.abs(after["x"][fluid] - before["x"][fluid]).max() <= 0.1 * 0.1 + 1e-12
    # linear shear U_s = 0.15 m/s over d = 1.5 m: vx = 0.1 z at the new height
    assert after["vx"][fluid] == pytest.approx(0.1 * after["z"][fluid], abs=1e-6)
    assert np.array_equal(before["rho"], after["rho"])


def test_a_missing_case_is_named(tmp_path, capsys):
    assert J.main([str(tmp_path), "--amplitude", "0.03"]) == 2
    assert "run.conf" in capsys.readouterr().err

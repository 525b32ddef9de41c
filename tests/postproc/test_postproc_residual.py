"""postproc residual: SPH minus theory on a grid. On synthetic snapshots that follow the case's own
theory plus a known offset on u the residual must be that offset (and ~0 for w); bad grids are
refused with the grid in the message."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postproc.cli import main as postproc_main
from postproc.residual import grid_points


def test_residual_of_theory_snapshots_is_the_offset(tmp_path: Path, theory_case) -> None:
    s = 0.01  # snapshot k carries u = theory + s (-1)^k
    case = theory_case(tmp_path / "test11_focused_power_following", offset=s,
                       times=[15.0, 15.5, 16.0])
    out = tmp_path / "res.csv"
    assert postproc_main(["residual", str(case), "--times", "15.0", "15.5", "--dx", "1",
                          "--dz", "0.25", "--out", str(out)]) == 0
    df = pd.read_csv(out)
    assert sorted(df["time"].unique()) == [15.0, 15.5]
    assert df["x"].min() == pytest.approx(2 * 1.5 * np.sqrt(2) * 0.05) and df["x"].max() <= 11.0
    # only points at least h below the theoretical surface
    assert df["z"].max() < 1.5 + 0.06
    for t, sign in ((15.0, 1.0), (15.5, -1.0)):
        d = df[df["time"] == t]
        # interior points (a full kernel away from the bed): the first-order gauge reads the
        # lattice's velocity to 1e-3 m/s (measured 2e-4 on the 1/3 power law, which is curved
        # near the bed); the offset is 10 mm/s
        interior = d[d["z"] > 0.2]
        np.testing.assert_allclose(interior["du"], sign * s, atol=1e-3)
        np.testing.assert_allclose(interior["dw"], 0.0, atol=1e-3)
        np.testing.assert_allclose(d["du"], d["u"] - d["u_theory"])


def test_grid_is_checked() -> None:
    pts = grid_points(0.0, 1.0, 0.5, 0.1, 0.3, 0.1)
    assert pts.shape == (9, 2)
    with pytest.raises(ValueError, match="residual grid"):
        grid_points(0.0, 1.0, 0.0, 0.1, 0.3, 0.1)


def test_residual_of_a_tank_is_its_velocity(tmp_path: Path) -> None:
    """A tank has no inlet (case.json x_inlet null) and no theory: the grid runs from the left wall
    and the residual is the measured velocity itself."""
    import subprocess
    import sys

    sys.path.insert(0, str(Path(__file__).parent))
    from postproc_testlib import fluid_fields
    from postproc.snapshot import write_snapshot

    root = Path(__file__).resolve().parents[2]
    case = tmp_path / "still"
    subprocess.run([str(Path(sys.executable).parent / "gencase"), str(root / "cases" / "still_water.xml"),
                    str(case)], check=True, capture_output=True)
    dp, length, depth = 0.02, 2.0, 0.5  # cases/still_water.xml
    i, j = np.meshgrid(np.arange(round(length / dp)), np.arange(round(depth / dp)), indexing="ij")
    x, z = (i.ravel() + 0.5) * dp, (j.ravel() + 0.5) * dp
    (case / "out").mkdir()
    write_snapshot(case / "out" / "snap_00000.bin",
                   fluid_fields(x, z, np.full(x.size, 0.004), np.full(x.size, -0.002), rho=1000.0),
                   time=1.0, step=0)
    out = tmp_path / "res.csv"
    assert postproc_main(["residual", str(case), "--times", "1", "--dx", "0.25", "--dz", "0.1",
                          "--out", str(out)]) == 0
    df = pd.read_csv(out)
    assert df["x"].min() > 0.0 and df["x"].max() <= length
    assert np.all(df["u_theory"] == 0.0) and np.all(df["w_theory"] == 0.0)
    interior = df[(df["z"] > 0.1) & (df["x"] > 0.1) & (df["x"] < length - 0.1)]
    assert len(interior) > 10
    np.testing.assert_allclose(interior["du"], 0.004, atol=1e-4)
    np.testing.assert_allclose(interior["dw"], -0.002, atol=1e-4)

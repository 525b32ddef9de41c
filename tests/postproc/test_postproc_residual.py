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

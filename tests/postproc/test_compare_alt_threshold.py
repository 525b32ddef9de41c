"""postproc compare's second surface threshold (rmse_eta_alt_threshold, docs/postproc.md): the same
RMSE and level offset as a compare read at that threshold, from one pass over the snapshots; on a
lattice (exact at f = 0.5) a threshold nearer 0.5 reads the level less low."""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from postproc.cli import main as postproc_main
from postproc.compare import compare_case
from postproc.gauges import CALIBRATED_FRACTION, PAPER_SETTINGS_FRACTION, SurfaceMethod


@pytest.fixture(scope="module")
def focused_case(tmp_path_factory) -> Path:
    import sys

    sys.path.insert(0, str(Path(__file__).parent))
    from postproc_testlib import theory_case

    return theory_case(tmp_path_factory.mktemp("alt") / "test07_focused_uniform_following", dp=0.1,
                       times=[0.0, 12.0, 14.25, 15.5, 16.0, 18.0, 20.0])


def test_alt_threshold_equals_a_compare_at_that_threshold(focused_case: Path) -> None:
    both = compare_case(focused_case)  # default threshold, alt = PAPER_SETTINGS_FRACTION
    at_alt = compare_case(focused_case, method=SurfaceMethod(fraction=PAPER_SETTINGS_FRACTION), alt_fraction=None)
    assert both["alt_threshold"] == PAPER_SETTINGS_FRACTION
    assert both["rmse_eta_alt_threshold"] == pytest.approx(at_alt["rmse_eta"], rel=1e-12)
    assert both["eta_level_offset_alt_threshold_m"] == pytest.approx(at_alt["eta_level_offset_m"], rel=1e-12)
    assert "rmse_eta_alt_threshold" not in at_alt
    # the default reading is untouched by the second one
    plain = compare_case(focused_case, alt_fraction=None)
    assert both["rmse_eta"] == plain["rmse_eta"]
    # the same threshold twice is not a second reading
    assert "rmse_eta_alt_threshold" not in compare_case(
        focused_case, method=SurfaceMethod(fraction=0.51), alt_fraction=0.51)
    # a sheared lattice is read exactly at 0.5 and lower the higher the threshold: 0.505 between
    lattice = compare_case(focused_case, method=SurfaceMethod(fraction=0.5), alt_fraction=None)
    assert lattice["eta_level_offset_m"] > both["eta_level_offset_alt_threshold_m"] > both["eta_level_offset_m"]
    assert CALIBRATED_FRACTION > PAPER_SETTINGS_FRACTION > 0.5


def test_cli_writes_the_alt_threshold_row_and_can_leave_it_out(focused_case: Path, tmp_path: Path) -> None:
    assert postproc_main(["compare", str(focused_case), "--out", str(tmp_path / "a")]) == 0
    r = pd.read_csv(tmp_path / "a" / "rmse.csv").set_index("quantity")
    meta = json.loads((tmp_path / "a" / "meta.json").read_text())
    assert meta["alt_threshold"] == PAPER_SETTINGS_FRACTION
    assert r.loc["rmse_eta_alt_threshold", "this_code"] == pytest.approx(
        compare_case(focused_case)["rmse_eta_alt_threshold"], rel=1e-4)
    assert pd.isna(r.loc["rmse_eta_alt_threshold", "paper"])  # a diagnostic: no paper value
    assert "0.505 rho0" in (tmp_path / "a" / "rmse.md").read_text()
    assert postproc_main(["compare", str(focused_case), "--out", str(tmp_path / "b"), "--alt-fraction", "0"]) == 0
    assert "rmse_eta_alt_threshold" not in set(pd.read_csv(tmp_path / "b" / "rmse.csv")["quantity"])
    assert json.loads((tmp_path / "b" / "meta.json").read_text())["alt_threshold"] is None
    # a threshold outside (0, 1): an error in the user's terms, nothing written
    assert postproc_main(["compare", str(focused_case), "--out", str(tmp_path / "c"), "--alt-fraction", "1.5"]) != 0
    assert not (tmp_path / "c").exists()

"""The paper's RMSE table that `postproc compare` puts beside this code's values (Tables 2, 3, 6-8)."""
from pathlib import Path

import pandas as pd
import pytest

from postproc.cli import PAPER_RMSE, paper_values

SHARED = Path(__file__).resolve().parents[3] / "shared" / "reference" / "paper_rmse.csv"


def test_packaged_table_is_inside_the_package() -> None:
    # the device machine has no ../shared: the table must travel with the package
    assert PAPER_RMSE.is_file()
    assert "postproc" in PAPER_RMSE.parts


def test_published_values_of_test3_and_test11() -> None:
    assert paper_values("test03_focused_wave") == pytest.approx(
        {"rmse_eta": 0.033, "rmse_vx": 0.021, "rmse_vz": 0.026})
    assert paper_values("test11_focused_power_following") == pytest.approx(
        {"rmse_eta": 0.049, "rmse_vx": 0.023, "rmse_vz": 0.020})
    assert paper_values("test01_regular_wave") == pytest.approx({"rmse_eta": 0.093})
    assert paper_values("still_water") == {}


def test_missing_table_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="paper's RMSE table"):
        paper_values("test03_focused_wave", tmp_path / "none.csv")


@pytest.mark.skipif(not SHARED.is_file(), reason="no ../shared/reference on this machine")
def test_copy_equals_the_reference_data() -> None:
    ours = pd.read_csv(PAPER_RMSE, comment="#")
    ref = pd.read_csv(SHARED, comment="#")
    pd.testing.assert_frame_equal(ours, ref)

"""postproc compare reads the eta and velocity-gauge series from the engine's in-run probes
(out/probes.csv) when the case has probes at the protocol's points (docs/postproc.md "compare"): the
snapshots are then needed only at the profile instants. On a synthetic focused-wave case whose
snapshots follow theory (postproc_testlib.theory_case) a probes.csv written from postproc's own gauges
of the same snapshots (what the engine's probes compute, to round-off: tests/integration/
test_engine_probes.py) gives the same RMSE as the snapshots; a probes.csv with other values changes
it (so the probes are what is read); a case without the velocity probe, or a compare at another
surface threshold, falls back to the snapshots."""
from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from postproc.compare import compare_case
from postproc.gauges import SurfaceMethod, gauge_snapshot, load_case_gauges
from postproc.runconf import KernelParams, read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot

TIMES = [0.0, 10.0, 11.0, 12.0, 13.0, 14.0, 14.25, 15.0, 15.5, 16.0, 17.0, 18.0, 20.0, 22.0]


@pytest.fixture(scope="module")
def focused_case(tmp_path_factory) -> Path:
    sys.path.insert(0, str(Path(__file__).parent))
    from postproc_testlib import theory_case

    return theory_case(tmp_path_factory.mktemp("probes") / "test03_focused_wave", dp=0.1, times=TIMES)


def write_probes(case: Path, eta_shift: float = 0.0, names: tuple[str, ...] | None = None) -> None:
    """out/probes.csv in the engine's format (time, NAME_eta | NAME_u, NAME_w) from the snapshots."""
    params = KernelParams.from_conf(read_run_conf(case / "run.conf"))
    gauges = [g for g in load_case_gauges(case) if names is None or g.name in names]
    header = ["time"] + [c for g in gauges for c in ((f"{g.name}_eta",) if g.kind == "eta"
                                                     else (f"{g.name}_u", f"{g.name}_w"))]
    lines = [",".join(header)]
    for path in list_snapshots(case):
        row = gauge_snapshot(read_snapshot(path), gauges, params)
        vals = [row["time"]]
        for g in gauges:
            vals += [row[g.columns[0]] + eta_shift] if g.kind == "eta" else [row[c] for c in g.columns]
        lines.append(",".join(f"{v:.17g}" for v in vals))
    (case / "out" / "probes.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")


def copy_case(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    return dst


def test_the_probe_series_give_the_snapshots_rmse(focused_case: Path, tmp_path: Path) -> None:
    snaps = compare_case(focused_case)
    assert snaps["series_source"] == "snapshots"
    case = copy_case(focused_case, tmp_path / "test03_focused_wave")
    gauges = {g.name: g for g in load_case_gauges(case)}
    assert gauges["eta_mid"].x == 5.5 and (gauges["vel_mid"].x, gauges["vel_mid"].z) == (5.5, 1.0)
    write_probes(case)
    probes = compare_case(case)
    assert probes["series_source"] == "probes"
    for q in ("rmse_eta", "rmse_vx", "rmse_vz", "rmse_vx_gauge", "rmse_vz_gauge", "eta_level_offset_m"):
        assert probes[q] == pytest.approx(snaps[q], rel=1e-9, abs=1e-12), q
    assert "rmse_eta_alt_threshold" not in probes and "rmse_eta_alt_threshold" in snaps
    np.testing.assert_allclose(probes["vel_series"]["u"], snaps["vel_series"]["u"], rtol=0, atol=1e-12)
    # the probe values are what is read: a 1 cm shift of the probe eta moves the RMSE, not the profiles
    write_probes(case, eta_shift=0.01)
    shifted = compare_case(case)
    assert shifted["eta_level_offset_m"] == pytest.approx(snaps["eta_level_offset_m"] + 0.01, abs=1e-9)
    assert abs(shifted["rmse_eta"] - snaps["rmse_eta"]) > 0.01
    assert shifted["rmse_vx"] == pytest.approx(snaps["rmse_vx"], rel=1e-9)


def test_without_the_velocity_probe_or_at_another_threshold_the_snapshots_are_read(
        focused_case: Path, tmp_path: Path) -> None:
    case = copy_case(focused_case, tmp_path / "test03_focused_wave")
    write_probes(case, eta_shift=0.01, names=("eta_mid",))   # no vel_mid probe
    assert compare_case(case)["series_source"] == "snapshots"
    write_probes(case, eta_shift=0.01)
    assert compare_case(case, method=SurfaceMethod(fraction=0.5))["series_source"] == "snapshots"
    assert compare_case(case)["series_source"] == "probes"


def test_the_cli_records_where_the_series_came_from(focused_case: Path, tmp_path: Path) -> None:
    from postproc.cli import main as postproc_main

    case = copy_case(focused_case, tmp_path / "test03_focused_wave")
    write_probes(case)
    assert postproc_main(["compare", str(case), "--out", str(tmp_path / "c")]) == 0
    assert json.loads((tmp_path / "c" / "meta.json").read_text())["series_source"] == "probes"

"""scripts/tradeoff.py: the grid, the gencase overrides of a point, the Pareto front and the
recommendation (cheapest within 10 % of the best error), the CSV and the plot from it."""
from __future__ import annotations

import csv
import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path[:0] = [str(ROOT / "gencase"), str(ROOT / "postproc")]
spec = importlib.util.spec_from_file_location("wcf_tradeoff", ROOT / "scripts" / "tradeoff.py")
T = importlib.util.module_from_spec(spec)
sys.modules["wcf_tradeoff"] = T
spec.loader.exec_module(T)


def test_grid_is_one_axis_at_a_time_plus_the_cross():
    prof = T.profiles()["paper"]
    pts = T.grid(prof)
    names = [p.name for _, p in pts]
    assert len(names) == len(set(names))  # no duplicates
    base = prof.base
    for axis, p in pts:
        if axis in ("base", "dp_x_c0", "eos_c0"):
            continue
        # exactly one setting differs from the base
        diff = [f for f in ("dp", "c0", "eos", "inlet", "damping_m", "cfl", "bed", "absorb", "inlet_w")
                if getattr(p, f) != getattr(base, f)]
        assert diff == [axis], (axis, p)
    # 6 dp x 4 c0 cross, every pair present
    assert {(p.dp, p.c0) for _, p in pts} >= {(d, c) for d in (0.06, 0.05, 0.0375, 0.03, 0.025, 0.02)
                                              for c in (43.8, 77.5, 109.6, 175.4)}
    assert any(p.eos == "tait" and p.c0 == 175.4 for _, p in pts)  # Appendix A.3


def test_only_and_no_base_select_the_points_a_device_call_runs():
    """--only keeps the named axis values around the --base point; --no-base drops the base
    (measured in an earlier call) and nothing else."""
    args = T.build_parser().parse_args(["list", "--base", "dp=0.05", "--only", "dp=0.02/0.03",
                                        "--only", "cfl=0.15"])
    pts = T._points(args)
    assert [(a, p.dp, p.cfl) for a, p in pts] == [("base", 0.05, 0.2), ("dp", 0.02, 0.2),
                                                   ("dp", 0.03, 0.2), ("cfl", 0.05, 0.15)]
    args = T.build_parser().parse_args(["list", "--base", "dp=0.05", "--only", "dp=0.02/0.03",
                                        "--only", "cfl=0.15", "--no-base"])
    assert [p.name for _, p in T._points(args)] == [p.name for _, p in pts[1:]]


@pytest.mark.parametrize("case", sorted(T.CASES))
def test_every_grid_point_is_a_case_gencase_accepts(case):
    """Each point's overrides pass gencase's checks (depth and length whole numbers of dp, ...)
    for both cases and both profiles, fine spacings included: a device call must not find out.
    (dp 0.04, the issue's, is not a whole fraction of the 1.5-m depth: the grid has 0.0375.)"""
    from gencase.cli import load

    for name, prof in T.profiles(fine=True).items():
        for axis, p in T.grid(prof):
            try:
                load(str(T.CASES[case]), list(p.overrides()))
            except Exception as e:  # noqa: BLE001 - report which point
                pytest.fail(f"{case} {name} {axis} {p.name}: {e}")


def test_point_overrides_make_a_valid_case(tmp_path):
    import json

    from gencase.cli import main

    def run_conf(point, name):  # gencase of test 3 with the point's overrides -> its run.conf
        argv = [str(T.CASES["test03"]), str(tmp_path / name)]
        for o in point.overrides():
            argv += ["--set", o]
        assert main(argv) == 0
        return (tmp_path / name / "run.conf").read_text()

    p = T.Point(dp=0.06, c0=43.8, inlet="exact", damping_m=6.0, t_focus=10.0, t_end=0.2)
    assert p.length() == pytest.approx(16.98)  # 283 dp: gencase needs L/dp whole
    run_conf(p, "c")

    doc = json.loads((tmp_path / "c" / "case.json").read_text())
    assert doc["config"]["open_boundary"]["inlet_model"] == "exact"
    assert doc["flume"]["damping"]["x0"] == 11.0 and doc["waves"]["t_focus"] == 10.0
    with pytest.raises(ValueError, match="inlet"):
        T.Point(dp=0.02, c0=109.6, inlet="h7").overrides()
    # the bed axis: the case's own friction unless forced; the name says so
    assert not any("visc_boundary_factor" in o for o in p.overrides())
    fs = T.Point(dp=0.06, c0=43.8, bed="freeslip")
    assert "physics.visc_boundary_factor=0" in fs.overrides() and fs.name.endswith("_freeslip")
    assert "physics.visc_boundary_factor=1" in T.Point(dp=0.06, c0=43.8, bed="noslip").overrides()
    with pytest.raises(ValueError, match="bed"):
        T.Point(dp=0.02, c0=109.6, bed="rough").overrides()
    # the inlet-absorption axis: likewise the case's own unless forced, and gencase takes it
    assert not any("inlet_absorption" in o for o in p.overrides())
    fl = T.Point(dp=0.06, c0=43.8, absorb="flather", t_end=0.2)
    assert "open_boundary.inlet_absorption=flather" in fl.overrides() and fl.name.endswith("_inflather_te0.2")
    assert "inlet_absorption = flather" in run_conf(fl, "fl")
    with pytest.raises(ValueError, match="absorb"):
        T.Point(dp=0.02, c0=109.6, absorb="sponge").overrides()
    # the inlet buffer's vertical velocity: the case's own unless forced; gencase writes it
    assert not any("inlet_vertical_velocity" in o for o in p.overrides())
    wc = T.Point(dp=0.06, c0=43.8, inlet_w="continuity", t_end=0.2)
    assert wc.name.endswith("_wcontinuity_te0.2")
    assert "inlet_vertical_velocity = continuity" in run_conf(wc, "wc")
    with pytest.raises(ValueError, match="inlet_w"):
        T.Point(dp=0.02, c0=109.6, inlet_w="theory").overrides()


def _rows(pairs):
    return [{"status": "done", "wall_s": w, "rmse_mean": e, "rmse_eta": e, "point": f"p{i}", "axis": "a",
             "dp": 0.1, "c0": 1, "eos": "morris", "inlet": "h3", "damping_m": 6, "cfl": 0.2, "case": "test03",
             "card": "cpu"} for i, (w, e) in enumerate(pairs)]


def test_pareto_and_recommendation():
    rows = _rows([(10, 0.050), (20, 0.040), (15, 0.060), (40, 0.0365), (80, 0.0350), (30, 0.045)])
    rows.append({"status": "failed", "wall_s": 1, "rmse_mean": 0.001})  # failures are never on the front
    front = T.pareto(rows)
    assert [(r["wall_s"], r["rmse_mean"]) for r in front] == [(10, 0.05), (20, 0.04), (40, 0.0365), (80, 0.035)]
    rec = T.recommend(rows)  # best 0.035: within 10 % means <= 0.0385: the cheapest is 40 s
    assert rec["wall_s"] == 40
    assert T.recommend(rows, within=0.2)["wall_s"] == 20  # <= 0.042


def test_csv_roundtrip_and_plot(tmp_path):
    rows = _rows([(10, 0.05), (20, 0.04)])
    path = tmp_path / "t.csv"
    T.write_csv(path, rows)
    back = T.read_csv(path)
    assert list(back[0]) == T.COLUMNS and len(back) == 2
    png = T.plot(path, tmp_path / "t.png")
    assert png.stat().st_size > 10_000
    # the card-independent cost: particles x steps, derived from the CSV's columns
    work = T.with_particle_steps([{**rows[0], "particles": 1000, "steps": 250}, {**rows[1], "steps": ""}])
    assert work[0]["particle_steps"] == 250_000 and work[1]["particle_steps"] == ""
    T.write_csv(path, [{**rows[0], "particles": 1000, "steps": 250}, {**rows[1], "particles": 2000, "steps": 500}])
    assert T.plot(path, tmp_path / "w.png", cost="particle_steps").stat().st_size > 10_000
    T.write_csv(path, [{**rows[0], "status": "failed"}])
    with pytest.raises(ValueError, match="no finished point"):
        T.plot(path, tmp_path / "u.png")


def test_point_row_reads_the_profiles_and_the_gauge_rmse(tmp_path):
    # a finished point folder as scripts/campaign.py leaves it: .done, out/log.csv, compare/rmse.csv
    case_dir = tmp_path / "p"
    (case_dir / "out").mkdir(parents=True)
    (case_dir / "compare").mkdir()
    (case_dir / ".done").write_text('{"status": "done", "wall_s": 12.5, "particles": 900, "card": "cpu"}')
    (case_dir / "out" / "log.csv").write_text("step,time\n1,0.1\n250,1.0\n")
    (case_dir / "compare" / "rmse.csv").write_text(
        "quantity,this_code,paper,ratio\nrmse_eta,0.04,0.033,1.2\nrmse_vx,0.02,0.021,0.95\n"
        "rmse_vz,0.03,0.026,1.15\nrmse_vx_gauge,0.025,,\nrmse_vz_gauge,0.045,,\n")
    row = T.point_row("test03", "paper", "base", T.Point(dp=0.05, c0=109.6), case_dir)
    assert (row["rmse_eta"], row["rmse_u"], row["rmse_w"]) == (0.04, 0.02, 0.03)
    assert row["rmse_mean"] == pytest.approx(0.03, abs=1e-12)
    assert (row["rmse_u_gauge"], row["rmse_w_gauge"]) == (0.025, 0.045)
    assert row["steps"] == 250 and row["status"] == "done"
    # a compare from before the gauge RMSE existed leaves the columns empty
    (case_dir / "compare" / "rmse.csv").write_text("quantity,this_code,paper,ratio\nrmse_eta,0.04,0.033,1.2\n")
    row = T.point_row("test03", "paper", "base", T.Point(dp=0.05, c0=109.6), case_dir)
    assert row["rmse_u_gauge"] == "" and row["rmse_mean"] == ""

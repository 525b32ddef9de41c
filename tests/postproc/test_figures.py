"""postproc.figures: every paper figure from small synthetic compare CSVs (the curves drawn are checked
through the Line2D data, not only the file), the registry / discovery / CLI, and one end-to-end pass
gencase -> synthetic theory snapshots -> postproc compare -> postproc figures."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postproc import figures as F
from postproc.cli import main as postproc_main

D = 1.5  # depth of the synthetic cases


def write_csv(path: Path, cols: dict) -> pd.DataFrame:
    path.parent.mkdir(parents=True, exist_ok=True)
    df = pd.DataFrame(cols)
    df.to_csv(path, index=False)
    return df


def meta(cmp_dir: Path, **extra) -> None:
    cmp_dir.mkdir(parents=True, exist_ok=True)
    doc = {"case_name": cmp_dir.parent.name, "dp": 0.05, "h": 0.106, "depth": D,
           "protocol": {"eta_x": 5.5, "eta_profile_time": 16.0, "u_time": 16.0, "w_time": 15.5},
           "eta_method": "kernel mass sum test", "velocity_method": "linear test"}
    doc.update(extra)
    (cmp_dir / "meta.json").write_text(json.dumps(doc))


def rmse(cmp_dir: Path, rows: list[tuple[str, float, float]]) -> None:
    write_csv(cmp_dir / "rmse.csv", {"quantity": [r[0] for r in rows], "this_code": [r[1] for r in rows],
                                     "paper": [r[2] for r in rows]})


def series_files(cmp_dir: Path, seed: int = 0) -> dict[str, pd.DataFrame]:
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 22, 45)
    eta_th = 0.05 * np.cos(2.1 * (t - 16))
    u_th, w_th = 0.2 * np.cos(2.1 * (t - 16)), 0.1 * np.sin(2.1 * (t - 16))
    out = {"eta_series": write_csv(cmp_dir / "eta_series.csv",
                                   {"time": t, "eta": eta_th + 0.002 * rng.standard_normal(t.size),
                                    "eta_theory": eta_th}),
           "vel_series": write_csv(cmp_dir / "vel_series.csv",
                                   {"time": t, "u": u_th * 0.95, "u_theory": u_th, "w": w_th * 1.05,
                                    "w_theory": w_th})}
    return out


def focused_files(cmp_dir: Path) -> dict[str, pd.DataFrame]:
    meta(cmp_dir)
    rmse(cmp_dir, [("rmse_eta", 0.041, 0.033), ("rmse_vx", 0.02, 0.021), ("rmse_vz", 0.03, float("nan"))])
    out = series_files(cmp_dir)
    x = np.linspace(0.2, 10.8, 30)
    z = np.linspace(0.05, 1.4, 12)
    out["eta_profile"] = write_csv(cmp_dir / "eta_profile.csv",
                                   {"x": x, "eta": 0.048 * np.cos(x - 5.5), "eta_theory": 0.05 * np.cos(x - 5.5)})
    out["u_profile"] = write_csv(cmp_dir / "u_profile.csv", {"z": z, "u": 0.1 + 0.1 * z, "u_theory": 0.1 + 0.11 * z})
    out["w_profile"] = write_csv(cmp_dir / "w_profile.csv", {"z": z, "w": 0.05 * z, "w_theory": 0.06 * z})
    return out


def current_profile(cmp_dir: Path, us: float, n: int = 8) -> pd.DataFrame:
    meta(cmp_dir)
    rmse(cmp_dir, [("current_err", 0.04, float("nan"))])
    z = np.linspace(0.075, 1.425, n)
    target = us * (z / D) ** (1 / 3)
    return write_csv(cmp_dir / "current_profile.csv",
                     {"z": z, "u_mean": target * 0.97, "u_std": np.full(n, 0.004), "u_target": target})


def line(ax, label: str):
    hits = [ln for ln in ax.get_lines() if ln.get_label() == label]
    assert len(hits) == 1, [ln.get_label() for ln in ax.get_lines()]
    return hits[0]


def assert_png(path: Path) -> None:
    assert path.is_file() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 5000


def zd(z) -> np.ndarray:
    return (np.asarray(z) - D) / D


# ------------------------------------------------------------------------------------------- figures

@pytest.mark.parametrize("fn,key", [(F.fig08_regular_wave, "test01"), (F.fig09_irregular_wave, "test02")])
def test_wave_series_figures_draw_measured_and_theory(tmp_path: Path, fn, key: str) -> None:
    cmp_dir = tmp_path / f"{key}_x" / "compare"
    meta(cmp_dir)
    rmse(cmp_dir, [("rmse_eta", 0.1, 0.093)])
    data = series_files(cmp_dir)
    fig = fn({key: cmp_dir}, tmp_path / "f.png")
    assert_png(tmp_path / "f.png")
    ax = fig.axes
    assert len(ax) == 3
    for a, (df, col) in zip(ax, [(data["eta_series"], "eta"), (data["vel_series"], "u"), (data["vel_series"], "w")]):
        np.testing.assert_allclose(line(a, "SPH (this code)").get_ydata(), df[col])
        np.testing.assert_allclose(line(a, "theory").get_ydata(), df[f"{col}_theory"])
        np.testing.assert_allclose(line(a, "theory").get_xdata(), df["time"])
    assert "RMSE 0.100 (paper 0.093)" in ax[0].get_title()
    assert "kernel mass sum test" in " ".join(t.get_text() for t in fig.texts)
    assert "stream function" not in [ln.get_label() for ln in ax[0].get_lines()]  # optional column


def test_fig08_draws_the_stream_function_wave_when_compare_wrote_it(tmp_path: Path) -> None:
    cmp_dir = tmp_path / "test01_x" / "compare"
    meta(cmp_dir)
    rmse(cmp_dir, [("rmse_eta", 0.1, 0.093)])
    data = series_files(cmp_dir)
    eta = data["eta_series"].assign(eta_stream_function=lambda d: 1.1 * d["eta_theory"])
    eta.to_csv(cmp_dir / "eta_series.csv", index=False)
    fig = F.fig08_regular_wave({"test01": cmp_dir}, tmp_path / "f.png")
    np.testing.assert_allclose(line(fig.axes[0], "stream function").get_ydata(), eta["eta_stream_function"])


@pytest.mark.parametrize("fn,key", [(F.fig10_focused_wave, "test03"), (F.fig23_focused_power_opposing, "test12")])
def test_focused_figures_have_the_six_panels(tmp_path: Path, fn, key: str) -> None:
    cmp_dir = tmp_path / key / "compare"
    data = focused_files(cmp_dir)
    fig = fn({key: cmp_dir}, tmp_path / "f.png")
    assert_png(tmp_path / "f.png")
    a, b, c, d, e, f = fig.axes
    np.testing.assert_allclose(line(a, "SPH (this code)").get_ydata(), data["eta_series"]["eta"])
    np.testing.assert_allclose(line(b, "SPH (this code)").get_xdata(), data["eta_profile"]["x"])
    np.testing.assert_allclose(line(b, "theory").get_ydata(), data["eta_profile"]["eta_theory"])
    np.testing.assert_allclose(line(c, "theory").get_ydata(), data["vel_series"]["u_theory"])
    np.testing.assert_allclose(line(d, "SPH (this code)").get_ydata(), data["vel_series"]["w"])
    # profiles: velocity on x, z/d (theory frame) on y
    np.testing.assert_allclose(line(e, "SPH (this code)").get_xdata(), data["u_profile"]["u"])
    np.testing.assert_allclose(line(e, "SPH (this code)").get_ydata(), zd(data["u_profile"]["z"]))
    np.testing.assert_allclose(line(f, "theory").get_xdata(), data["w_profile"]["w_theory"])
    assert "paper 0.033" in a.get_title() and "(paper 0.021)" in e.get_title()
    assert "RMSE 0.030" in f.get_title() and "paper" not in f.get_title()   # no published value
    assert "t = 15.5 s" in f.get_title() and "t = 16 s" in b.get_title()


def test_figures_18_to_23_read_their_own_case(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    calls = []
    monkeypatch.setattr(F, "_focused_figure", lambda cmp_dir, out, title: calls.append((cmp_dir, title)))
    data = {f"test{n:02d}": tmp_path / f"c{n}" for n in range(3, 13)}
    for fn in (F.fig10_focused_wave, F.fig18_focused_uniform_following, F.fig19_focused_uniform_opposing,
               F.fig20_focused_linear_following, F.fig21_focused_linear_opposing,
               F.fig22_focused_power_following, F.fig23_focused_power_opposing):
        fn(data, tmp_path / "f.png")
    assert [c[0].name for c in calls] == ["c3", "c7", "c8", "c9", "c10", "c11", "c12"]
    assert [c[1].split(":")[0] for c in calls] == ["Fig. 10"] + [f"Fig. {n}" for n in range(18, 24)]
    assert "opposing power-law current (test 12)" in calls[-1][1]


def test_fig13_partial_grid_and_errorbars(tmp_path: Path) -> None:
    a = current_profile(tmp_path / "test04a_u" / "compare", 0.1)
    f = current_profile(tmp_path / "test06b_p" / "compare", -0.09)
    fig = F.fig13_current_profiles({"test04a": tmp_path / "test04a_u" / "compare",
                                    "test06b": tmp_path / "test06b_p" / "compare"}, tmp_path / "f.png")
    assert_png(tmp_path / "f.png")
    ax = fig.axes
    assert len(ax) == 6
    for panel, df in ((ax[0], a), (ax[5], f)):
        np.testing.assert_allclose(line(panel, "target").get_xdata(), df["u_target"])
        data_line = panel.containers[0].lines[0]          # the errorbar's data line
        np.testing.assert_allclose(data_line.get_xdata(), df["u_mean"])
        np.testing.assert_allclose(data_line.get_ydata(), zd(df["z"]))
        assert "max |err|/|Us| 0.040" in panel.get_title()
    assert any("no data" in t.get_text() for t in ax[1].texts) and not ax[1].get_lines()


def test_fig14_fig15_windows_and_sections(tmp_path: Path) -> None:
    cmp_dir = tmp_path / "test06a_p" / "compare"
    meta(cmp_dir)
    z = np.linspace(0.1, 1.4, 6)
    wins = pd.concat([pd.DataFrame({"t0": t0, "t1": t0 + 8, "z": z, "u_mean": 0.01 * k + z / 20,
                                    "u_std": 0.003, "u_target": z / 20}) for k, t0 in enumerate((0, 8, 16, 24))])
    wins.to_csv(cmp_dir / "current_windows.csv", index=False)
    xs = (0.2, 3.0, 5.5, 8.0, 10.8)
    secs = pd.concat([pd.DataFrame({"x": x, "z": z, "u_mean": x / 100 + z / 20, "u_std": 0.002,
                                    "u_target": z / 20}) for x in xs])
    secs.to_csv(cmp_dir / "current_sections.csv", index=False)
    f14 = F.fig14_current_time_windows({"test06a": cmp_dir}, tmp_path / "14.png")
    f15 = F.fig15_current_sections({"test06a": cmp_dir}, tmp_path / "15.png")
    assert_png(tmp_path / "14.png") and assert_png(tmp_path / "15.png")
    assert len(f14.axes) == 4 and len(f15.axes) == 5
    for k, ax in enumerate(f14.axes):
        np.testing.assert_allclose(ax.containers[0].lines[0].get_xdata(), 0.01 * k + z / 20)
    assert f14.axes[3].get_title() == "(d) 24 s to 32 s"
    for x, ax in zip(xs, f15.axes):
        np.testing.assert_allclose(ax.containers[0].lines[0].get_xdata(), x / 100 + z / 20)
        assert f"x = {x:.3g} m" in ax.get_title()


def test_fig16_one_curve_per_particle_size(tmp_path: Path) -> None:
    data = {}
    for dp in (0.06, 0.02):
        d = tmp_path / f"dp{dp}" / "test05b_l" / "compare"
        current_profile(d, -0.15)
        meta(d, dp=dp)
        data[f"dp = {dp:g} m"] = d
    fig = F.fig16_current_convergence(data, tmp_path / "f.png")
    assert_png(tmp_path / "f.png")
    (ax,) = fig.axes
    labels = [c.get_label() for c in ax.containers]
    assert labels == ["dp = 0.06 m", "dp = 0.02 m"]
    assert line(ax, "target").get_xdata()[-1] == pytest.approx(-0.15 * (1.425 / D) ** (1 / 3))


def test_fig17_inlet_profiles_two_times(tmp_path: Path) -> None:
    data = {}
    z = np.linspace(0.05, 1.4, 10)
    for k, key in enumerate(("test03", "test08")):
        d = tmp_path / key / "compare"
        meta(d, inlet_x=0.42)
        frames = [pd.DataFrame({"time": t, "z": z, "u": 0.1 * k + t / 100 + 0.001, "u_theory": 0.1 * k + t / 100})
                  for t in (0.0, 14.25)]
        pd.concat(frames).to_csv(d / "inlet_profile.csv", index=False)
        data[key] = d
    fig = F.fig17_inlet_profiles(data, tmp_path / "f.png")
    assert_png(tmp_path / "f.png")
    a, b = fig.axes
    assert "t = 0 s" in a.get_title() and "t = 14.25 s" in b.get_title()
    np.testing.assert_allclose(line(b, "test08 theory").get_xdata(), np.full(10, 0.1 + 0.1425))
    np.testing.assert_allclose(line(a, "test03 SPH").get_ydata(), zd(z))
    assert "x = 0.42 m" in fig._suptitle.get_text()


def test_every_paper_figure_has_a_function_with_its_caption() -> None:
    names = [s.name for s in F.FIGURES]
    assert names == [f"fig{n:02d}" for n in (8, 9, 10, *range(13, 24))]
    for s in F.FIGURES:
        assert s.draw.__name__.startswith(s.name + "_")
        assert s.draw.__doc__.startswith(f"Fig. {int(s.name[3:])}.")


# ------------------------------------------------------------------------------------------- registry

def test_make_figures_reports_made_partial_and_skipped(tmp_path: Path) -> None:
    res_dir = tmp_path / "campaign"
    focused_files(res_dir / "test03_focused_wave" / "compare")
    current_profile(res_dir / "test04a_uniform_current_following" / "compare", 0.1)
    (res_dir / "test01_regular_wave" / "compare").mkdir(parents=True)   # compare not run yet
    (res_dir / "still_water" / "compare").mkdir(parents=True)           # not a paper case: ignored
    res = {r.name: r for r in F.make_figures(res_dir, tmp_path / "figs")}
    assert res["fig10"].path == tmp_path / "figs" / "fig10.png" and res["fig10"].note == ""
    assert_png(res["fig10"].path)
    assert res["fig13"].path is not None and res["fig13"].note.startswith("partial: no case test04b")
    assert res["fig17"].path is None and "inlet_profile.csv" in res["fig17"].note   # test03 lacks the file
    assert res["fig08"].path is None and "missing eta_series.csv, vel_series.csv" in res["fig08"].note
    assert res["fig09"].note == "no case test02"
    assert "two or more particle sizes" in res["fig16"].note
    made = sorted(p.name for p in (tmp_path / "figs").iterdir())
    assert made == ["fig10.png", "fig13.png"]            # nothing half-written (no .tmp.png left)


def test_discovery_prefers_the_finest_dp_and_fig16_uses_all(tmp_path: Path) -> None:
    for dp in (0.05, 0.02):
        d = tmp_path / f"dp{dp}" / "test05b_linear_shear_opposing" / "compare"
        current_profile(d, -0.15)
        meta(d, dp=dp, case_name="test05b_linear_shear_opposing")
    found = F.discover(tmp_path)
    assert [c.dp for c in found["test05b"]] == [0.02, 0.05]
    res = {r.name: r for r in F.make_figures(tmp_path, tmp_path / "figs", only=["fig16", "fig13"])}
    assert set(res) == {"fig13", "fig16"} and res["fig16"].path is not None
    assert "partial" in res["fig13"].note


def test_cli_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    focused_files(tmp_path / "r" / "test07_focused_uniform_following" / "compare")
    assert postproc_main(["figures", str(tmp_path / "r"), "--only", "fig18,fig19"]) == 0
    out = capsys.readouterr().out
    assert f"fig18: wrote {tmp_path / 'r' / 'figures' / 'fig18.png'}" in out
    assert "fig19: skipped: no case test08" in out and "1 of 2 figures made" in out
    assert postproc_main(["figures", str(tmp_path / "r"), "--only", "fig99"]) == 1
    assert "unknown figure(s) ['fig99']" in capsys.readouterr().err
    assert postproc_main(["figures", str(tmp_path / "nowhere")]) == 1
    assert "no such results directory" in capsys.readouterr().err


def test_bad_csv_names_the_file(tmp_path: Path) -> None:
    cmp_dir = tmp_path / "test01_r" / "compare"
    meta(cmp_dir)
    series_files(cmp_dir)
    (cmp_dir / "vel_series.csv").write_text("time,u\n0,1\n")
    with pytest.raises(ValueError, match=r"vel_series.csv: missing columns \['u_theory', 'w', 'w_theory'\]"):
        F.fig08_regular_wave({"test01": cmp_dir}, tmp_path / "f.png")
    assert not (tmp_path / "f.png").exists()


# ------------------------------------------------------------------------------------------- end to end

def test_end_to_end_compare_then_figures(tmp_path: Path, theory_case) -> None:
    """A real gencase case whose snapshots follow its own linear theory: compare's CSVs must match the
    theory (small RMSE) and the figure must draw exactly those CSVs."""
    case = theory_case(tmp_path / "results" / "test07_focused_uniform_following")
    # the snapshots are a perfect (stretched) lattice: the lattice-exact fraction 0.5; with the default
    # 0.52, calibrated on the engine's disordered surface, a lattice reads 0.055 dp low
    assert postproc_main(["compare", str(case), "--fraction", "0.5"]) == 0
    cmp_dir = case / "compare"
    assert json.loads((cmp_dir / "meta.json").read_text())["surface_method"]["fraction"] == 0.5
    r = pd.read_csv(cmp_dir / "rmse.csv").set_index("quantity")["this_code"]
    # a lattice sheared to follow eta(x, t), read at the lattice fraction: measured RMSE 0.0012 (eta),
    # 0.0003 (u), < 1e-4 (w); tolerances 0.005 and 0.002 (the paper's values: 0.045, 0.012, 0.025)
    assert r["rmse_eta"] < 0.005 and r["rmse_vx"] < 0.002 and r["rmse_vz"] < 0.002
    vel = pd.read_csv(cmp_dir / "vel_series.csv")
    np.testing.assert_allclose(vel["u"], vel["u_theory"], atol=0.01 * vel["u_theory"].abs().max())
    inlet = pd.read_csv(cmp_dir / "inlet_profile.csv")
    assert sorted(inlet["time"].unique()) == [0.0, 14.25]
    np.testing.assert_allclose(inlet["u"], inlet["u_theory"], atol=0.005)
    prof = pd.read_csv(cmp_dir / "eta_profile.csv")
    assert prof["x"].min() == pytest.approx(0.2) and prof["x"].max() == pytest.approx(10.8)
    assert postproc_main(["figures", str(tmp_path / "results"), "--out", str(tmp_path / "figs"),
                          "--only", "fig17"]) == 0
    assert_png(tmp_path / "figs" / "fig17.png")
    fig = F.fig18_focused_uniform_following({"test07": cmp_dir}, tmp_path / "fig18.png")
    assert_png(tmp_path / "fig18.png")
    np.testing.assert_allclose(line(fig.axes[1], "SPH (this code)").get_ydata(), prof["eta"])


def test_end_to_end_current_case(tmp_path: Path, theory_case) -> None:
    """A current-only case whose snapshots carry the target profile plus an offset alternating +-s:
    the mean must be the target and the standard deviation s, at every section and window."""
    s = 0.01
    case = theory_case(tmp_path / "test06a_power_shear_following", offset=s)
    assert postproc_main(["compare", str(case)]) == 0
    mid = pd.read_csv(case / "compare" / "current_profile.csv")
    np.testing.assert_allclose(mid["u_std"], s, rtol=0.02)
    # the 1/3 power law is curved near the bed: the first-order gauge reads it to 2 % of U_s
    np.testing.assert_allclose(mid["u_mean"], mid["u_target"], atol=0.02 * 0.09)
    secs = pd.read_csv(case / "compare" / "current_sections.csv")
    assert list(dict.fromkeys(secs["x"].round(6))) == [0.2, 3.0, 5.5, 8.0, 10.8]
    wins = pd.read_csv(case / "compare" / "current_windows.csv")
    assert list(dict.fromkeys(zip(wins["t0"], wins["t1"]))) == [(0, 8), (8, 16), (16, 24), (24, 32)]
    r = pd.read_csv(case / "compare" / "rmse.csv")
    assert list(r["quantity"]) == ["current_err"] and r["this_code"][0] < 0.02
    res = {x.name: x for x in F.make_figures(tmp_path, tmp_path / "figs", only=["fig14", "fig15", "fig13"])}
    assert res["fig14"].path and res["fig15"].path and res["fig13"].note.startswith("partial")

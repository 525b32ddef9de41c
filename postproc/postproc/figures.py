"""The paper's figures (Yang et al. 2023, Figs. 8-10 and 13-23) drawn from this code's data files.

Every figure is made from the CSVs that ``postproc compare`` writes into ``CASE_DIR/compare/`` (never
from the code that computed them), so a figure can be redrawn without the snapshots:

| file | columns | figures |
|---|---|---|
| eta_series.csv | time, eta, eta_theory (eta_stream_function: drawn in Fig. 8 when there) | 8-10, 18-23 (a) |
| vel_series.csv | time, u, u_theory, w, w_theory | 8, 9 (b, c); 10, 18-23 (c, d) |
| eta_profile.csv | x, eta, eta_theory | 10, 18-23 (b) |
| u_profile.csv, w_profile.csv | z, u, u_theory / z, w, w_theory | 10, 18-23 (e, f) |
| inlet_profile.csv | time, z, u, u_theory | 17 |
| current_profile.csv | z, u_mean, u_std, u_target | 13, 16 |
| current_windows.csv | t0, t1, z, u_mean, u_std, u_target | 14 |
| current_sections.csv | x, z, u_mean, u_std, u_target | 15 |
| rmse.csv, meta.json | the RMSE beside the paper's value; how it was measured | titles and notes |

Heights are drawn as z/d in the theory frame (-1 at the bed, 0 at the still surface). Each function
takes ``data``, a mapping from a case key (``test03``; for Fig. 16 a particle-size label) to the case's
compare directory, writes one PNG and returns the matplotlib Figure (its Line2D data are what the
tests check). :data:`FIGURES` says which cases each figure needs; :func:`make_figures` draws every
figure whose data exist and reports the others with the reason.
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

MEASURED = dict(color="tab:blue", lw=1.3, label="SPH (this code)")
THEORY = dict(color="k", lw=1.0, ls="--", label="theory")
TARGET = dict(color="k", lw=1.0, ls="--", label="target")
STREAM_FUNCTION = dict(color="tab:green", lw=1.0, ls=":", label="stream function")
_KEY = re.compile(r"^(test\d+[ab]?)(?:_|$)")

Data = Mapping[str, Path]


# --------------------------------------------------------------------------------------------------
# reading

def read_csv(path: Path, columns: Sequence[str]) -> pd.DataFrame:
    """A compare CSV with the given columns, or a ValueError naming the file and what is missing."""
    try:
        df = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as e:
        raise ValueError(f"{path}: cannot read: {e}") from None
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{path}: missing columns {missing} (has {list(df.columns)})")
    return df


def read_meta(cmp_dir: Path) -> dict:
    """compare/meta.json ({} when absent)."""
    p = Path(cmp_dir) / "meta.json"
    if not p.is_file():
        return {}
    try:
        return json.loads(p.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise ValueError(f"{p}:{e.lineno}: invalid JSON: {e.msg}") from None


def rmse_label(cmp_dir: Path, quantity: str) -> str:
    """'RMSE 0.041 (paper 0.033)' from compare/rmse.csv; '' when there is none."""
    p = Path(cmp_dir) / "rmse.csv"
    if not p.is_file():
        return ""
    df = read_csv(p, ["quantity", "this_code", "paper"])
    row = df[df["quantity"] == quantity]
    if row.empty or not np.isfinite(row["this_code"].iloc[0]):
        return ""
    txt = f"RMSE {row['this_code'].iloc[0]:.3f}"
    paper = row["paper"].iloc[0]
    return txt + (f" (paper {paper:.3f})" if np.isfinite(paper) else "")


def _depth(cmp_dir: Path, meta: dict) -> float:
    if "depth" in meta:
        return float(meta["depth"])
    raise ValueError(f"{Path(cmp_dir) / 'meta.json'}: no 'depth' (rerun postproc compare)")


def _note(fig: Figure, metas: Sequence[dict]) -> None:
    """The measuring method and particle size under the figure (peer-notes: state the gauge method)."""
    dps = sorted({m["dp"] for m in metas if "dp" in m})
    parts = []
    if dps:
        parts.append("dp = " + ", ".join(f"{d:g}" for d in dps) + " m")
    m0 = next((m for m in metas if m), {})
    for k in ("eta_method", "velocity_method"):
        if k in m0:
            parts.append(f"{k.split('_')[0]}: {m0[k]}")
    if parts:
        fig.text(0.01, 0.003, "; ".join(parts), fontsize=6.5, color="0.35")


def _save(fig: Figure, out: Path) -> Figure:
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout(rect=(0, 0.025, 1, 1))
    tmp = out.with_name(out.name + ".tmp.png")
    fig.savefig(tmp, dpi=110)
    tmp.replace(out)
    return fig


def _a(col: pd.Series) -> np.ndarray:
    """A column as a float array (what the Line2D holds)."""
    return col.to_numpy(dtype=float)


def _no_data(ax: Axes, what: str) -> None:
    ax.text(0.5, 0.5, f"no data\n({what})", ha="center", va="center", transform=ax.transAxes, color="0.5")
    ax.set_xticks([])
    ax.set_yticks([])


# --------------------------------------------------------------------------------------------------
# panels

def _time_panel(ax: Axes, df: pd.DataFrame, col: str, ylabel: str, title: str) -> None:
    ax.plot(df["time"], df[col], **MEASURED)
    ax.plot(df["time"], df[f"{col}_theory"], **THEORY)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)


def _z_panel(ax: Axes, df: pd.DataFrame, col: str, depth: float, xlabel: str, title: str) -> None:
    zd = (df["z"].to_numpy() - depth) / depth
    ax.plot(df[col], zd, marker="o", ms=2.5, **MEASURED)
    ax.plot(df[f"{col}_theory"], zd, **THEORY)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("z/d")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)


def _current_panel(ax: Axes, df: pd.DataFrame, depth: float, title: str) -> None:
    zd = (df["z"].to_numpy() - depth) / depth
    ax.errorbar(_a(df["u_mean"]), zd, xerr=_a(df["u_std"]), fmt="o", ms=3, capsize=2, color="tab:blue",
                label="SPH mean ± std")
    ax.plot(_a(df["u_target"]), zd, **TARGET)
    ax.set_xlabel("u [m/s]")
    ax.set_ylabel("z/d")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)


def _wave_series_figure(cmp_dir: Path, out: Path, title: str, vg: str) -> Figure:
    """Figs. 8, 9: (a) eta at the gauge, (b) u and (c) w at the velocity gauge, against theory."""
    meta = read_meta(cmp_dir)
    eta = read_csv(cmp_dir / "eta_series.csv", ["time", "eta", "eta_theory"])
    vel = read_csv(cmp_dir / "vel_series.csv", ["time", "u", "u_theory", "w", "w_theory"])
    x = meta.get("protocol", {}).get("eta_x")
    at = f"x = {x:g} m" if x is not None else "gauge"
    fig = Figure(figsize=(8, 8))
    axes = fig.subplots(3, 1, sharex=True)
    _time_panel(axes[0], eta, "eta", "η [m]", f"(a) surface elevation at {at}; {rmse_label(cmp_dir, 'rmse_eta')}")
    if "eta_stream_function" in eta.columns:  # a regular wave: also the fully nonlinear wave
        axes[0].plot(eta["time"], eta["eta_stream_function"], **STREAM_FUNCTION)
    _time_panel(axes[1], vel, "u", "u [m/s]", f"(b) horizontal velocity at {at}, {vg}")
    _time_panel(axes[2], vel, "w", "w [m/s]", f"(c) vertical velocity at {at}, {vg}")
    axes[0].legend(fontsize=8, loc="upper right")
    fig.suptitle(title)
    _note(fig, [meta])
    return _save(fig, out)


def _focused_figure(cmp_dir: Path, out: Path, title: str) -> Figure:
    """Figs. 10, 18-23: the six panels (a)-(f) of a focused group, with or without a current."""
    meta = read_meta(cmp_dir)
    d = _depth(cmp_dir, meta)
    p = meta.get("protocol", {})
    eta = read_csv(cmp_dir / "eta_series.csv", ["time", "eta", "eta_theory"])
    prof = read_csv(cmp_dir / "eta_profile.csv", ["x", "eta", "eta_theory"])
    vel = read_csv(cmp_dir / "vel_series.csv", ["time", "u", "u_theory", "w", "w_theory"])
    up = read_csv(cmp_dir / "u_profile.csv", ["z", "u", "u_theory"])
    wp = read_csv(cmp_dir / "w_profile.csv", ["z", "w", "w_theory"])
    xf = p.get("eta_x", float("nan"))
    fig = Figure(figsize=(11, 10))
    ax = fig.subplots(3, 2)
    _time_panel(ax[0, 0], eta, "eta", "η [m]",
                f"(a) surface elevation at x = {xf:g} m; {rmse_label(cmp_dir, 'rmse_eta')}")
    ax[0, 1].plot(prof["x"], prof["eta"], **MEASURED)
    ax[0, 1].plot(prof["x"], prof["eta_theory"], **THEORY)
    ax[0, 1].set(xlabel="x [m]", ylabel="η [m]")
    ax[0, 1].set_title(f"(b) surface elevation profile at t = {meta.get('eta_profile_time', p.get('eta_profile_time')):g} s",
                       fontsize=9)
    ax[0, 1].grid(alpha=0.3)
    _time_panel(ax[1, 0], vel, "u", "u [m/s]", f"(c) horizontal velocity at x = {xf:g} m, z/d = -1/3")
    _time_panel(ax[1, 1], vel, "w", "w [m/s]", f"(d) vertical velocity at x = {xf:g} m, z/d = -1/3")
    _z_panel(ax[2, 0], up, "u", d, "u [m/s]", f"(e) horizontal velocity profile at t = "
             f"{meta.get('u_profile_time', p.get('u_time')):g} s; {rmse_label(cmp_dir, 'rmse_vx')}")
    _z_panel(ax[2, 1], wp, "w", d, "w [m/s]", f"(f) vertical velocity profile at t = "
             f"{meta.get('w_profile_time', p.get('w_time')):g} s; {rmse_label(cmp_dir, 'rmse_vz')}")
    ax[0, 0].legend(fontsize=8, loc="upper right")
    fig.suptitle(title)
    _note(fig, [meta])
    return _save(fig, out)


def _current_grid(data: Data, keys: Sequence[tuple[str, str]], out: Path, title: str,
                  ncols: int = 2) -> Figure:
    """One mean-current panel per (case key, panel title); a case without data gets an empty panel."""
    nrows = math.ceil(len(keys) / ncols)
    fig = Figure(figsize=(4.2 * ncols, 3.4 * nrows))
    axes = np.atleast_1d(fig.subplots(nrows, ncols)).ravel()
    metas = []
    for ax, (key, sub) in zip(axes, keys):
        if key not in data:
            ax.set_title(sub, fontsize=9)
            _no_data(ax, key)
            continue
        meta = read_meta(data[key])
        metas.append(meta)
        df = read_csv(data[key] / "current_profile.csv", ["z", "u_mean", "u_std", "u_target"])
        err = rmse_label(data[key], "current_err").replace("RMSE", "max |err|/|Us|")
        _current_panel(ax, df, _depth(data[key], meta), f"{sub}; {err}" if err else sub)
    for ax in axes[len(keys):]:
        ax.set_visible(False)
    first = next((ax for ax, (key, _) in zip(axes, keys) if key in data), axes[0])
    first.legend(fontsize=7)
    fig.suptitle(title)
    _note(fig, metas)
    return _save(fig, out)


# --------------------------------------------------------------------------------------------------
# the figures

def fig08_regular_wave(data: Data, out: Path) -> Figure:
    """Fig. 8. Comparison between theoretical and numerical results for the regular wave (a) surface
    elevation at x = 6.0 m, (b) horizontal velocity at x = 6.0 m, z/d = -0.5, (c) vertical velocity at
    x = 6.0 m, z/d = -0.5."""
    return _wave_series_figure(data["test01"], out, "Fig. 8: regular wave (test 1)", "z/d = -0.5")


def fig09_irregular_wave(data: Data, out: Path) -> Figure:
    """Fig. 9. Comparison between theoretical and numerical results for the irregular wave (a) surface
    elevation at x = 6.0 m, (b) horizontal velocity at x = 6.0 m, z/d = -1/3, (c) vertical velocity at
    x = 6.0 m, z/d = -1/3."""
    return _wave_series_figure(data["test02"], out, "Fig. 9: irregular wave (test 2)", "z/d = -1/3")


def fig10_focused_wave(data: Data, out: Path) -> Figure:
    """Fig. 10. Comparison between theoretical and numerical results for the focused wave (a) surface
    elevation at x = 5.5 m, (b) surface elevation profile at t = 16 s, (c) horizontal velocity at
    x = 5.5 m, z/d = -1/3, (d) vertical velocity at x = 5.5 m, z/d = -1/3, (e) horizontal velocity
    profile at t = 16 s, (f) vertical velocity profile at t = 15.5 s."""
    return _focused_figure(data["test03"], out, "Fig. 10: focused wave (test 3)")


def fig13_current_profiles(data: Data, out: Path) -> Figure:
    """Fig. 13. The average velocity profile of the currents with error bars showing the standard
    deviations for different depths (a) following uniform current, (b) opposing uniform current,
    (c) following linearly sheared current, (d) opposing linearly sheared current, (e) following
    arbitrary sheared current, (f) opposing arbitrary sheared current."""
    keys = [("test04a", "(a) following uniform"), ("test04b", "(b) opposing uniform"),
            ("test05a", "(c) following linear shear"), ("test05b", "(d) opposing linear shear"),
            ("test06a", "(e) following power law"), ("test06b", "(f) opposing power law")]
    return _current_grid(data, keys, out, "Fig. 13: mean current profiles at mid-domain, whole run")


def fig14_current_time_windows(data: Data, out: Path) -> Figure:
    """Fig. 14. The average velocity profile of the following arbitrary sheared current at different
    times in the middle of the domain (a) from 0 s to 8 s, (b) from 8 s to 16 s, (c) from 16 s to 24 s,
    (d) from 24 s to 32 s."""
    cmp_dir = data["test06a"]
    meta = read_meta(cmp_dir)
    d = _depth(cmp_dir, meta)
    df = read_csv(cmp_dir / "current_windows.csv", ["t0", "t1", "z", "u_mean", "u_std", "u_target"])
    wins = list(dict.fromkeys(zip(df["t0"], df["t1"])))
    fig = Figure(figsize=(4.2 * len(wins), 4.0))
    axes = np.atleast_1d(fig.subplots(1, len(wins)))
    for k, (ax, (t0, t1)) in enumerate(zip(axes, wins)):
        sel = df[(df["t0"] == t0) & (df["t1"] == t1)]
        _current_panel(ax, sel, d, f"({'abcdefgh'[k]}) {t0:g} s to {t1:g} s")
    axes[0].legend(fontsize=7)
    fig.suptitle("Fig. 14: following power-law current (test 6a) at mid-domain, by time window")
    _note(fig, [meta])
    return _save(fig, out)


def fig15_current_sections(data: Data, out: Path) -> Figure:
    """Fig. 15. The average velocity profile of the following arbitrary sheared current during the
    entire simulation in different sections of the domain (a) x = 0.2 m, (b) x = 3 m, (c) x = 5.5 m,
    (d) x = 8 m, (e) x = 10.8 m."""
    cmp_dir = data["test06a"]
    meta = read_meta(cmp_dir)
    d = _depth(cmp_dir, meta)
    df = read_csv(cmp_dir / "current_sections.csv", ["x", "z", "u_mean", "u_std", "u_target"])
    xs = list(dict.fromkeys(df["x"]))
    fig = Figure(figsize=(3.6 * len(xs), 4.0))
    axes = np.atleast_1d(fig.subplots(1, len(xs), sharey=True))
    for k, (ax, x) in enumerate(zip(axes, xs)):
        _current_panel(ax, df[df["x"] == x], d, f"({'abcdefgh'[k]}) x = {x:.3g} m")
    axes[0].legend(fontsize=7)
    fig.suptitle("Fig. 15: following power-law current (test 6a), whole run, along the flume")
    _note(fig, [meta])
    return _save(fig, out)


def fig16_current_convergence(data: Data, out: Path) -> Figure:
    """Fig. 16. The average velocity profile for different particle sizes in the opposing linearly
    sheared current test.

    ``data`` maps a particle-size label (``dp = 0.02 m``) to a compare directory of test 5b."""
    fig = Figure(figsize=(5.5, 5.0))
    ax = fig.subplots()
    metas, target = [], None
    for k, (label, cmp_dir) in enumerate(data.items()):
        meta = read_meta(cmp_dir)
        metas.append(meta)
        d = _depth(cmp_dir, meta)
        df = read_csv(cmp_dir / "current_profile.csv", ["z", "u_mean", "u_std", "u_target"])
        zd = (df["z"].to_numpy() - d) / d
        ax.errorbar(_a(df["u_mean"]), zd, xerr=_a(df["u_std"]), fmt="o-", ms=3, capsize=2, lw=0.8,
                    color=f"C{k}", label=label)
        target = target if target is not None else (_a(df["u_target"]), zd)
    if target is not None:
        ax.plot(target[0], target[1], **TARGET)
    ax.set(xlabel="u [m/s]", ylabel="z/d")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle("Fig. 16: opposing linear shear current (test 5b), particle sizes")
    _note(fig, metas)
    return _save(fig, out)


FIG17_CASES = ("test03", "test07", "test08", "test09", "test10", "test11", "test12")


def fig17_inlet_profiles(data: Data, out: Path) -> Figure:
    """Fig. 17. Comparison between the measured horizontal velocity profiles and theoretical solutions
    at the inlet (a) horizontal velocity profile at t = 0 s, (b) horizontal velocity profile at
    t = 14.25 s."""
    frames = {k: read_csv(data[k] / "inlet_profile.csv", ["time", "z", "u", "u_theory"])
              for k in FIG17_CASES if k in data}
    metas = {k: read_meta(data[k]) for k in frames}
    times = sorted({round(float(t), 6) for df in frames.values() for t in df["time"].unique()})
    fig = Figure(figsize=(5.5 * max(1, len(times)), 5.5))
    axes = np.atleast_1d(fig.subplots(1, max(1, len(times)), sharey=True))
    for j, (ax, t) in enumerate(zip(axes, times)):
        for i, (k, df) in enumerate(frames.items()):
            sel = df[np.isclose(df["time"], t, atol=1e-6)]
            if sel.empty:
                continue
            d = _depth(data[k], metas[k])
            zd = (sel["z"].to_numpy() - d) / d
            ax.plot(sel["u"], zd, "o", ms=2.5, color=f"C{i}", label=f"{k} SPH")
            ax.plot(sel["u_theory"], zd, "-", lw=1.0, color=f"C{i}", label=f"{k} theory")
        ax.set(xlabel="u [m/s]", ylabel="z/d")
        ax.set_title(f"({'ab'[j] if j < 2 else j}) inlet u(z) at t = {t:g} s", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6.5, ncol=2)
    x_in = next((m.get("inlet_x") for m in metas.values() if m.get("inlet_x") is not None), None)
    fig.suptitle("Fig. 17: inlet velocity profiles" + (f" (measured at x = {x_in:.3g} m)" if x_in else ""))
    _note(fig, list(metas.values()))
    return _save(fig, out)


def _focused_current(test: str, fig_no: int, what: str) -> Callable[[Data, Path], Figure]:
    def draw(data: Data, out: Path) -> Figure:
        return _focused_figure(data[test], out, f"Fig. {fig_no}: focused wave, {what} (test {int(test[4:])})")
    return draw


def fig18_focused_uniform_following(data: Data, out: Path) -> Figure:
    """Fig. 18. Comparison between theoretical and numerical results for the focused wave interacting
    with the following uniform current (a) surface elevation at x = 5.5 m, (b) surface elevation
    profile at t = 16 s, (c) horizontal velocity at x = 5.5 m, z/d = -1/3, (d) vertical velocity at
    x = 5.5 m, z/d = -1/3, (e) horizontal velocity profile at t = 16 s, (f) vertical velocity profile
    at t = 15.5 s."""
    return _focused_current("test07", 18, "following uniform current")(data, out)


def fig19_focused_uniform_opposing(data: Data, out: Path) -> Figure:
    """Fig. 19. Comparison between theoretical and numerical results for the focused wave interacting
    with the opposing uniform current
    (a) surface elevation at x = 5.5 m, (b) surface elevation
    profile at t = 16 s, (c) horizontal velocity at x = 5.5 m, z/d = -1/3, (d) vertical velocity at
    x = 5.5 m, z/d = -1/3, (e) horizontal velocity profile at t = 16 s, (f) vertical velocity profile
    at t = 15.5 s."""
    return _focused_current("test08", 19, "opposing uniform current")(data, out)


def fig20_focused_linear_following(data: Data, out: Path) -> Figure:
    """Fig. 20. Comparison between theoretical and numerical results for the focused wave interacting
    with the following linearly sheared current
    (a) surface elevation at x = 5.5 m, (b) surface elevation
    profile at t = 16 s, (c) horizontal velocity at x = 5.5 m, z/d = -1/3, (d) vertical velocity at
    x = 5.5 m, z/d = -1/3, (e) horizontal velocity profile at t = 16 s, (f) vertical velocity profile
    at t = 15.5 s."""
    return _focused_current("test09", 20, "following linear shear current")(data, out)


def fig21_focused_linear_opposing(data: Data, out: Path) -> Figure:
    """Fig. 21. Comparison between theoretical and numerical results for the focused wave interacting
    with the opposing linearly sheared current
    (a) surface elevation at x = 5.5 m, (b) surface elevation
    profile at t = 16 s, (c) horizontal velocity at x = 5.5 m, z/d = -1/3, (d) vertical velocity at
    x = 5.5 m, z/d = -1/3, (e) horizontal velocity profile at t = 16 s, (f) vertical velocity profile
    at t = 15.5 s."""
    return _focused_current("test10", 21, "opposing linear shear current")(data, out)


def fig22_focused_power_following(data: Data, out: Path) -> Figure:
    """Fig. 22. Comparison between theoretical and numerical results for the focused wave interacting
    with the following arbitrary sheared current
    (a) surface elevation at x = 5.5 m, (b) surface elevation
    profile at t = 16 s, (c) horizontal velocity at x = 5.5 m, z/d = -1/3, (d) vertical velocity at
    x = 5.5 m, z/d = -1/3, (e) horizontal velocity profile at t = 16 s, (f) vertical velocity profile
    at t = 15.5 s."""
    return _focused_current("test11", 22, "following power-law current")(data, out)


def fig23_focused_power_opposing(data: Data, out: Path) -> Figure:
    """Fig. 23. Comparison between theoretical and numerical results for the focused wave interacting
    with the opposing arbitrary sheared current
    (a) surface elevation at x = 5.5 m, (b) surface elevation
    profile at t = 16 s, (c) horizontal velocity at x = 5.5 m, z/d = -1/3, (d) vertical velocity at
    x = 5.5 m, z/d = -1/3, (e) horizontal velocity profile at t = 16 s, (f) vertical velocity profile
    at t = 15.5 s."""
    return _focused_current("test12", 23, "opposing power-law current")(data, out)


# --------------------------------------------------------------------------------------------------
# registry

FOCUSED_FILES = ("eta_series.csv", "vel_series.csv", "eta_profile.csv", "u_profile.csv", "w_profile.csv")


@dataclass(frozen=True)
class FigureSpec:
    """A figure: its function, the cases it needs, the compare files each needs.

    any_of: draw when at least one of the cases has its files (missing panels say "no data");
    otherwise every case is required. by_dp: the cases are one test at several particle sizes."""

    name: str
    draw: Callable[[Data, Path], Figure]
    cases: tuple[str, ...]
    files: tuple[str, ...]
    any_of: bool = False
    by_dp: bool = False


FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec("fig08", fig08_regular_wave, ("test01",), ("eta_series.csv", "vel_series.csv")),
    FigureSpec("fig09", fig09_irregular_wave, ("test02",), ("eta_series.csv", "vel_series.csv")),
    FigureSpec("fig10", fig10_focused_wave, ("test03",), FOCUSED_FILES),
    FigureSpec("fig13", fig13_current_profiles,
               ("test04a", "test04b", "test05a", "test05b", "test06a", "test06b"),
               ("current_profile.csv",), any_of=True),
    FigureSpec("fig14", fig14_current_time_windows, ("test06a",), ("current_windows.csv",)),
    FigureSpec("fig15", fig15_current_sections, ("test06a",), ("current_sections.csv",)),
    FigureSpec("fig16", fig16_current_convergence, ("test05b",), ("current_profile.csv",), by_dp=True),
    FigureSpec("fig17", fig17_inlet_profiles, FIG17_CASES, ("inlet_profile.csv",), any_of=True),
    FigureSpec("fig18", fig18_focused_uniform_following, ("test07",), FOCUSED_FILES),
    FigureSpec("fig19", fig19_focused_uniform_opposing, ("test08",), FOCUSED_FILES),
    FigureSpec("fig20", fig20_focused_linear_following, ("test09",), FOCUSED_FILES),
    FigureSpec("fig21", fig21_focused_linear_opposing, ("test10",), FOCUSED_FILES),
    FigureSpec("fig22", fig22_focused_power_following, ("test11",), FOCUSED_FILES),
    FigureSpec("fig23", fig23_focused_power_opposing, ("test12",), FOCUSED_FILES),
)


@dataclass(frozen=True)
class CaseData:
    """A compare directory found under a results directory."""

    key: str        # test01, test04a, ...
    name: str       # the case name
    compare: Path
    dp: float | None


def case_key(name: str) -> str | None:
    """'test04a_uniform_current_following' -> 'test04a'; None for a case that is not a paper test."""
    m = _KEY.match(name)
    return m.group(1) if m else None


def discover(results: Path) -> dict[str, list[CaseData]]:
    """Every CASE/compare directory at depth 0-2 under ``results`` (a campaign directory, a folder of
    campaigns at several dp, or one case), grouped by paper test, finest dp first."""
    results = Path(results)
    if not results.is_dir():
        raise ValueError(f"{results}: no such results directory")
    found: dict[str, list[CaseData]] = {}
    seen: set[Path] = set()
    for pattern in ("compare", "*/compare", "*/*/compare"):
        for cmp_dir in sorted(results.glob(pattern)):
            if not cmp_dir.is_dir() or cmp_dir.resolve() in seen:
                continue
            seen.add(cmp_dir.resolve())
            meta = read_meta(cmp_dir)
            name = str(meta.get("case_name") or cmp_dir.parent.name)
            key = case_key(name) or case_key(cmp_dir.parent.name)
            if key is None:
                continue
            dp = meta.get("dp")
            found.setdefault(key, []).append(CaseData(key, name, cmp_dir, float(dp) if dp else None))
    for lst in found.values():
        lst.sort(key=lambda c: (c.dp is None, c.dp or 0.0, str(c.compare)))
    return found


def _missing(case: CaseData, files: Sequence[str]) -> list[str]:
    return [f for f in files if not (case.compare / f).is_file()]


def select_data(spec: FigureSpec, found: Mapping[str, list[CaseData]]) -> tuple[dict[str, Path], list[str]]:
    """(data for spec.draw, reasons a case is not in it)."""
    data: dict[str, Path] = {}
    why: list[str] = []
    if spec.by_dp:
        key = spec.cases[0]
        runs = [c for c in found.get(key, []) if not _missing(c, spec.files)]
        dps = {c.dp for c in runs}
        if len(dps) < 2:
            why.append(f"needs {key} at two or more particle sizes with compare/{spec.files[0]} "
                       f"(found {len(runs)} run(s){': dp ' + ', '.join(f'{d:g}' for d in dps if d) if dps else ''})")
            return {}, why
        for c in runs:
            data.setdefault(f"dp = {c.dp:g} m", c.compare)
        return data, why
    for key in spec.cases:
        runs = found.get(key, [])
        if not runs:
            why.append(f"no case {key}")
            continue
        best = runs[0]
        miss = _missing(best, spec.files)
        if miss:
            why.append(f"{best.compare}: missing {', '.join(miss)} (run postproc compare)")
            continue
        data[key] = best.compare
    return data, why


@dataclass(frozen=True)
class FigureResult:
    name: str
    path: Path | None
    note: str        # '' when complete; what is missing or why it was skipped


def make_figures(results: Path, out: Path, only: Sequence[str] | None = None) -> list[FigureResult]:
    """Draw every figure whose data exist under ``results`` into ``out/figNN.png``."""
    found = discover(results)
    specs = [s for s in FIGURES if not only or s.name in only]
    unknown = sorted(set(only or ()) - {s.name for s in FIGURES})
    if unknown:
        raise ValueError(f"unknown figure(s) {unknown}; known: {', '.join(s.name for s in FIGURES)}")
    res = []
    for spec in specs:
        data, why = select_data(spec, found)
        complete = not why
        if not data or (not complete and not spec.any_of):
            res.append(FigureResult(spec.name, None, "; ".join(why)))
            continue
        path = Path(out) / f"{spec.name}.png"
        spec.draw(data, path)
        res.append(FigureResult(spec.name, path, "" if complete else "partial: " + "; ".join(why)))
    return res

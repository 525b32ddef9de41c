"""Long-run soak (issue 8): a current-only and a wave-on-current flume for many times the paper's
duration, with what drifts reported: fluid volume, mean water level, particle counts, the engine's
memory and its time per step. See docs/reliability.md ("Soak").

Run through the wrapper ``scripts/soak`` (the project's .venv python). For each case it writes
OUT/NAME/ (the case, the engine's out/), OUT/NAME/soak.csv (one row per output: t, fluid volume,
mean level, counts, rss, time per step) and OUT/soak.json + a Markdown table on stdout.

Measures (all from the engine's own outputs except the memory, sampled from /proc):
- fluid volume V = n_fluid m / rho0 per unit width [m^2]: its change from t = 0 and its linear
  trend over the second half of the run, relative to V(0);
- mean water level: eta averaged over stations spread along the working section (kernel mass-sum
  gauge of postproc, away from the buffers and the damping zone), its trend over the second half;
- particle counts: fluid, active buffer and inactive reservoir, first/min/max/last;
- memory: the engine's VmRSS sampled every 0.2 s; growth from 10 % of the run to the end;
- time per step: the engine's CPU time (utime + stime from /proc) per step over each output
  interval, mean over the last 10 % of the rows over the mean over 10 %-20 % (the first rows
  include start-up); the wall time per step is in the table too (it follows other load).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "postproc"), str(ROOT / "gencase")]

from postproc.gauges import surface_profile  # noqa: E402
from postproc.runconf import KernelParams, read_run_conf  # noqa: E402
from postproc.snapshot import list_snapshots, read_snapshot  # noqa: E402
from stability import gencase_env  # noqa: E402  (scripts/stability.py, beside this file)

PAPER_DURATION = 32.0  # s: the paper's current and wave-current runs (cases/paper/test04..12)


@dataclass(frozen=True)
class SoakCase:
    """A soak case: its XML and the gencase overrides that make it what it is."""

    name: str
    xml: str
    overrides: tuple[str, ...]


CASES = {
    "current": SoakCase("current", "cases/paper/test04a_uniform_current_following.xml", ()),
    # regular linear wave (H 0.1 m, T 2 s, d 0.66 m) on a following uniform current of 0.1 m/s,
    # damped on vz only as the paper does with a current
    "wave-current": SoakCase("wave-current", "cases/regular_linear_wave.xml",
                             ("current.kind=uniform", "current.surface_velocity=0.1",
                              "damping.components=z", "damping.beta=300")),
}


@dataclass
class SoakSummary:
    case: str
    t_end: float
    dp: float
    backend: str
    wall_s: float
    exit_status: int
    volume_change: float        # (V(end) - V(0)) / V(0)
    volume_trend_per_100s: float  # slope of V over the second half, x 100 s / V(0)
    level_change_dp: float      # mean level: last output minus first, in dp
    level_trend_dp_per_100s: float
    n_fluid_first: int
    n_fluid_min: int
    n_fluid_max: int
    n_fluid_last: int
    n_buffer_min: int
    n_buffer_max: int
    n_inactive_max: int
    rss_mb_early: float
    rss_mb_end: float
    rss_growth: float           # (rss_end - rss_early) / rss_early
    step_time_growth: float     # engine CPU time per step (wall if unknown), last 10 % over 10-20 %


def sample_rss(pid: int, out: list[tuple[float, float, float]], stop: threading.Event) -> None:
    """(wall s, VmRSS MB, CPU s = utime + stime) of process pid every 0.2 s until stop is set or
    the process ends."""
    t0 = time.monotonic()
    status = Path(f"/proc/{pid}/status")
    stat = Path(f"/proc/{pid}/stat")
    tick = os.sysconf("SC_CLK_TCK")
    while not stop.is_set():
        try:
            rss = math.nan
            for line in status.read_text().splitlines():
                if line.startswith("VmRSS:"):
                    rss = float(line.split()[1]) / 1024.0
                    break
            fields = stat.read_text().rsplit(")", 1)[1].split()
            cpu = (int(fields[11]) + int(fields[12])) / tick  # utime, stime (fields 14, 15)
            out.append((time.monotonic() - t0, rss, cpu))
        except (OSError, IndexError, ValueError):
            return
        stop.wait(0.2)


def run_engine(engine: Path, case_dir: Path, backend: str) -> tuple[int, float, list[tuple[float, float, float]]]:
    """Runs the engine, sampling its memory; returns (exit status, wall s, rss samples)."""
    rss: list[tuple[float, float, float]] = []
    stop = threading.Event()
    t0 = time.monotonic()
    with open(case_dir / "engine.log", "w") as log:
        proc = subprocess.Popen([str(engine), str(case_dir), "--backend", backend],
                                stdout=log, stderr=subprocess.STDOUT)
        th = threading.Thread(target=sample_rss, args=(proc.pid, rss, stop), daemon=True)
        th.start()
        rc = proc.wait()
    stop.set()
    th.join()
    return rc, time.monotonic() - t0, rss


def trend(t: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope of y(t) over the second half of the run."""
    half = t >= 0.5 * t[-1]
    if half.sum() < 2:
        return math.nan
    return float(np.polyfit(t[half], y[half], 1)[0])


def level_stations(conf_path: Path) -> np.ndarray:
    """Stations of the mean level: 12 points over the working section, 0.1-0.9 of the way from
    the inlet interface to the start of the damping zone (or the outlet interface)."""
    conf = read_run_conf(conf_path)
    x0 = conf.get_float("inlet_x")
    x1 = conf.get_float("outlet_x")
    if conf.get_str("damping") == "on":
        x1 = min(x1, conf.get_float("damping_x0"))
    return x0 + (x1 - x0) * np.linspace(0.1, 0.9, 12)


def soak_table(case_dir: Path, rss: Sequence[tuple[float, float, float]]) -> pd.DataFrame:
    """One row per output: t, fluid volume, mean level, counts, time per step, rss near then."""
    conf = read_run_conf(case_dir / "run.conf")
    params = KernelParams.from_conf(conf)
    log = pd.read_csv(case_dir / "out" / "log.csv")
    xs = level_stations(case_dir / "run.conf")
    levels = {}
    for p in list_snapshots(case_dir):
        s = read_snapshot(p)
        levels[int(s.step)] = float(np.nanmean(surface_profile(s, xs, params)))
    table = pd.DataFrame({
        "time": log["time"],
        "volume": log["n_fluid"] * conf.get_float("mass_fluid") / conf.get_float("rho0"),
        "n_fluid": log["n_fluid"],
        "n_buffer": log["n_inlet"] + log["n_outlet"],
        "n_inactive": log["n_inactive"],
        "step_time_s": 1.0 / log["steps_per_s"].where(log["steps_per_s"] > 0),
        "wall_s": log["wall_s"],
    })
    table["mean_level"] = [levels.get(int(k), math.nan) for k in log["step"]]
    rss = [r for r in rss if math.isfinite(r[1])]
    if rss:
        rt = np.array([r[0] for r in rss])
        rm = np.array([r[1] for r in rss])
        rc = np.array([r[2] for r in rss])
        table["rss_mb"] = np.interp(table["wall_s"], rt, rm)
        # CPU seconds of the engine per step over each output interval (less sensitive to other
        # load on the machine than the wall time per step)
        cpu = np.interp(table["wall_s"], rt, rc)
        dstep = np.diff(log["step"].to_numpy(), prepend=np.nan)
        table["cpu_per_step_s"] = np.diff(cpu, prepend=np.nan) / np.where(dstep > 0, dstep, np.nan)
    else:
        table["rss_mb"] = math.nan
        table["cpu_per_step_s"] = math.nan
    return table


def summarise(name: str, table: pd.DataFrame, rss: Sequence[tuple[float, float, float]], dp: float,
              backend: str, wall: float, rc: int) -> SoakSummary:
    t = table["time"].to_numpy()
    v = table["volume"].to_numpy()
    lv = table["mean_level"].to_numpy()
    ok = np.isfinite(lv)
    st = table["cpu_per_step_s"].to_numpy()
    if not np.isfinite(st).any():
        st = table["step_time_s"].to_numpy()
    n = len(st)
    early = st[max(1, n // 10): max(2, n // 5)]
    late = st[-max(1, n // 10):]
    # a sample taken while the process exits has no VmRSS line (nan): use the finite ones
    rm = np.array([r[1] for r in rss if math.isfinite(r[1])])
    if rm.size:
        rss_early, rss_end = float(rm[rm.size // 10]), float(rm[-1])
    else:
        rss_early = rss_end = math.nan
    return SoakSummary(
        case=name, t_end=float(t[-1]), dp=dp, backend=backend, wall_s=wall, exit_status=rc,
        volume_change=float((v[-1] - v[0]) / v[0]),
        volume_trend_per_100s=trend(t, v) * 100.0 / float(v[0]),
        level_change_dp=float((lv[ok][-1] - lv[ok][0]) / dp) if ok.any() else math.nan,
        level_trend_dp_per_100s=trend(t[ok], lv[ok]) * 100.0 / dp if ok.sum() > 2 else math.nan,
        n_fluid_first=int(table["n_fluid"].iloc[0]), n_fluid_min=int(table["n_fluid"].min()),
        n_fluid_max=int(table["n_fluid"].max()), n_fluid_last=int(table["n_fluid"].iloc[-1]),
        n_buffer_min=int(table["n_buffer"].min()), n_buffer_max=int(table["n_buffer"].max()),
        n_inactive_max=int(table["n_inactive"].max()),
        rss_mb_early=rss_early, rss_mb_end=rss_end,
        rss_growth=(rss_end - rss_early) / rss_early if rm.size else math.nan,
        step_time_growth=float(np.nanmean(late) / np.nanmean(early)) if n >= 5 else math.nan,
    )


def markdown(rows: Sequence[SoakSummary]) -> str:
    head = ("| case | t_end s | dp m | backend | wall s | volume change | volume trend /100 s | "
            "level change dp | level trend dp/100 s | n_fluid first/min/max/last | buffer min/max | "
            "inactive max | RSS MB early/end | RSS growth | step time growth |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        lines.append(
            f"| {r.case} | {r.t_end:g} | {r.dp:g} | {r.backend} | {r.wall_s:.0f} | {r.volume_change:+.2e} | "
            f"{r.volume_trend_per_100s:+.2e} | {r.level_change_dp:+.3f} | {r.level_trend_dp_per_100s:+.3f} | "
            f"{r.n_fluid_first}/{r.n_fluid_min}/{r.n_fluid_max}/{r.n_fluid_last} | "
            f"{r.n_buffer_min}/{r.n_buffer_max} | {r.n_inactive_max} | {r.rss_mb_early:.1f}/{r.rss_mb_end:.1f} | "
            f"{r.rss_growth:+.3f} | {r.step_time_growth:.3f} |")
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="soak", description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="example: scripts/soak run/soak --dp 0.1 --c0 40 --factor 10   (coarse CPU version)")
    p.add_argument("out", type=Path, help="output directory (one sub-directory per case)")
    p.add_argument("--cases", default="current,wave-current",
                   help="comma-separated, from: " + ", ".join(CASES) + " (default: both)")
    p.add_argument("--factor", type=float, default=10.0,
                   help=f"duration as a multiple of the paper's {PAPER_DURATION:g} s (default 10)")
    p.add_argument("--t-end", type=float, default=None, help="duration in s (overrides --factor)")
    p.add_argument("--dp", type=float, default=None, help="particle spacing (default: the case's)")
    p.add_argument("--c0", type=float, default=None, help="speed of sound (default: the case's)")
    p.add_argument("--dt-out", type=float, default=1.0, help="output interval in s (default 1)")
    p.add_argument("--backend", default="cpu", choices=("cpu", "cuda"))
    p.add_argument("--engine", type=Path, default=ROOT / "build" / "engine" / "wcf-engine")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    names = [c.strip() for c in args.cases.split(",") if c.strip()]
    for n in names:
        if n not in CASES:
            print(f"soak: error: --cases: unknown case {n!r} (expected {', '.join(CASES)})", file=sys.stderr)
            return 2
    if not args.engine.is_file():
        print(f"soak: error: engine {args.engine} not found (run `make engine`)", file=sys.stderr)
        return 2
    t_end = args.t_end if args.t_end is not None else args.factor * PAPER_DURATION
    args.out.mkdir(parents=True, exist_ok=True)
    rows: list[SoakSummary] = []
    status = 0
    for n in names:
        c = CASES[n]
        case_dir = args.out / n
        sets = [*c.overrides, f"run.t_end={t_end:g}", f"run.dt_out={args.dt_out:g}"]
        if args.dp is not None:
            sets.append(f"particles.dp={args.dp:g}")
        if args.c0 is not None:
            sets.append(f"constants.c0={args.c0:g}")
        cmd = [sys.executable, "-m", "gencase", str(ROOT / c.xml), str(case_dir), "--force"]
        for s in sets:
            cmd += ["--set", s]
        res = subprocess.run(cmd, capture_output=True, text=True, env=gencase_env())
        if res.returncode != 0:
            print(f"soak: {n}: gencase failed:\n{res.stderr}", file=sys.stderr)
            status = 1
            continue
        print(f"soak: {n}: running {t_end:g} s ({case_dir})", flush=True)
        rc, wall, rss = run_engine(args.engine, case_dir, args.backend)
        if rc != 0:
            print(f"soak: {n}: engine exit {rc} (see {case_dir / 'engine.log'})", file=sys.stderr)
            status = 1
        table = soak_table(case_dir, rss)
        table.to_csv(case_dir / "soak.csv", index=False)
        dp = read_run_conf(case_dir / "run.conf").get_float("dp")
        rows.append(summarise(n, table, rss, dp, args.backend, wall, rc))
    (args.out / "soak.json").write_text(json.dumps([asdict(r) for r in rows], indent=1) + "\n")
    print(markdown(rows))
    return status


if __name__ == "__main__":
    sys.exit(main())

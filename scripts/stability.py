"""Numerical stability at the extremes: a ladder of settings per axis, each point run through gencase
and the engine, classified and checked (docs/stability.md).

For every point: stable / failed / refused (gencase said no) / hang (killed at the time limit) /
error; the first failure as the engine reports it (fault, time, step, particle id, x, z), the message,
how many snapshots were kept, whether every written snapshot is finite (no NaN/Inf in any field), the
fastest fluid particle over them and the largest 99.9th percentile of fluid speed (a run without a
fault can still be noise), the mass balance through the open boundaries (drift of the fluid volume
and of the mean water level, from out/log.csv), wall time and steps.

  scripts/stability list [--scale S] [--axes A,B]       the ladders
  scripts/stability run  [--scale S] [--axes A,B] ...   run them, write OUT/stability.csv and .md
  scripts/stability blocking [--case test12] [--sign -1] bisect the current at which gencase refuses

Scales: ``device`` (the paper's dp 0.02 m and durations, 10x the paper's 32 s for the long run: a
script for the 16-core device machine or a workstation), ``small`` (coarse, short: the same ladders
at dp 0.1 m with the focus moved to 4 s and runs of 5 s, ~100 s a point on one core; the group does not
focus that early), ``focus`` (dp 0.1 m, the paper's focus at 16 s, runs to 18 s: ~6 min a point on
one core) and ``mid`` (the focus scale at dp 0.05 m, d/dp = 30: the steepness and opposing ladders
between the workstation's dp 0.1 and the paper's 0.02, at c0 43.8 m/s, which gives dp 0.05 the
artificial viscosity alpha h c0 / 8 of dp 0.02 at the paper's 109.6; ~20 min a point on one core). The CI-size
checks are tests/stability/.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Callable, Sequence

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "cases" / "paper"
T3 = PAPER / "test03_focused_wave.xml"
T4A = PAPER / "test04a_uniform_current_following.xml"
T12 = PAPER / "test12_focused_power_opposing.xml"
TANK = ROOT / "cases" / "still_water.xml"
DAMBREAK = ROOT / "cases" / "dam_break.xml"
SQRT_GD = math.sqrt(9.81 * 1.5)  # the flume's sqrt(g d) [m/s]

INSTABILITY_RE = re.compile(
    r"instability: (?P<fault>[^:]+): particle id (?P<id>\d+) \(type (?P<type>\d+)\) at x = (?P<x>\S+) m, "
    r"z = (?P<z>\S+) m, v = \((?P<vx>\S+), (?P<vz>\S+)\) m/s, rho = (?P<rho>\S+) kg/m\^3; "
    r"t = (?P<t>\S+) s, step (?P<step>\d+), dt = (?P<dt>\S+) s")


@dataclass(frozen=True)
class LadderPoint:
    axis: str
    label: str
    xml: Path
    overrides: tuple[str, ...]
    timeout_s: float = 600.0


@dataclass
class Outcome:
    axis: str
    label: str
    status: str = ""  # stable | failed | refused | hang | error
    rc: int | None = None
    fault: str = ""
    t_fail: float | None = None
    step_fail: int | None = None
    particle: int | None = None
    x: float | None = None
    z: float | None = None
    message: str = ""
    snapshots: int = 0
    snapshots_finite: bool | None = None
    # the fastest fluid particle over all snapshots: a run can end without a fault and still have gone
    # unstable (free-surface noise at CFL >= 0.85 saturates below the density bounds, docs/stability.md)
    v_max: float | None = None  # [m/s]
    v_max_t: float | None = None
    v_max_x: float | None = None
    v_max_z: float | None = None
    # the largest over snapshots of the 99.9th percentile of fluid speed: widespread noise raises it, one
    # fast particle (a breaking crest's tip, one at the inlet's interface) does not
    v_p999: float | None = None  # [m/s]
    t_reached: float | None = None
    steps: int | None = None
    wall_s: float | None = None
    particles: int | None = None
    volume_drift: float | None = None  # (V(t_last) - V(0)) / V(0), V = fluid mass / rho0
    level_drift_m: float | None = None  # change of the mean water level V / L over the run [m]
    max_level_excursion_m: float | None = None  # max |V(t)/L - V(0)/L| over log.csv rows [m]
    balance_residual: float | None = None  # (M(t)-M(0) - net mass in through the boundaries) / M(0)
    mass_through: float | None = None  # mass through the open boundaries, (all in + all out) / 2 [kg/m]
    case_dir: str = ""
    overrides: str = ""


# --------------------------------------------------------------------------------------------------
# checks (pure functions, used by tests/stability)

def parse_instability(text: str) -> dict | None:
    """The engine's instability line (core/solver.cpp Instability::describe) as a dict, or None."""
    m = None
    for m in INSTABILITY_RE.finditer(text):
        pass
    if m is None:
        return None
    d = m.groupdict()
    return {"fault": d["fault"], "id": int(d["id"]), "type": int(d["type"]), "x": float(d["x"]),
            "z": float(d["z"]), "vx": float(d["vx"]), "vz": float(d["vz"]), "rho": float(d["rho"]),
            "t": float(d["t"]), "step": int(d["step"]), "dt": float(d["dt"])}


def snapshot_checks(case_dir: Path) -> tuple[int, bool, str, tuple[float, float, float, float] | None, float | None]:
    """(number of snapshots, every field of every one finite, first offending file/field or '',
    the fastest fluid particle over all snapshots as (speed, t, x, z), the largest 99.9th percentile of
    fluid speed in any snapshot; both None without fluid)."""
    import numpy as np
    from postproc.snapshot import list_snapshots, read_snapshot

    snaps = list_snapshots(case_dir)
    fastest: tuple[float, float, float, float] | None = None
    p999: float | None = None
    for p in snaps:
        s = read_snapshot(p)
        for name, arr in s.fields.items():
            if arr.dtype.kind == "f" and not np.all(np.isfinite(arr)):
                return len(snaps), False, f"{p.name}:{name}", fastest, p999
        fl = s["type"] == 0
        if fl.any():
            sp = np.hypot(s["vx"][fl], s["vz"][fl])
            i = int(np.argmax(sp))
            if fastest is None or sp[i] > fastest[0]:
                fastest = (float(sp[i]), float(s.time), float(s["x"][fl][i]), float(s["z"][fl][i]))
            q = float(np.percentile(sp, 99.9))
            p999 = q if p999 is None else max(p999, q)
    return len(snaps), True, "", fastest, p999


def mass_balance(case_dir: Path) -> dict:
    """Fluid volume and mean water level over the run from out/log.csv (mass_fluid per unit width,
    kg/m) and case.json (rho0, flume or tank length): V = M / rho0, level = V / L."""
    import pandas as pd

    log = pd.read_csv(case_dir / "out" / "log.csv", comment="#")
    doc = json.loads((case_dir / "case.json").read_text(encoding="utf-8"))
    rho0 = float(doc["config"]["constants"]["rho0"])
    length = float(doc["config"]["geometry"]["length"])
    v = log["mass_fluid"].to_numpy(dtype=float) / rho0
    lvl = v / length
    net_in = sum(float(log[c].iloc[-1]) * sgn for c, sgn in (("mass_in_inlet", 1), ("mass_out_inlet", -1),
                                                                ("mass_in_outlet", 1), ("mass_out_outlet", -1)))
    m = log["mass_fluid"].to_numpy(dtype=float)
    return {"volume_drift": float((v[-1] - v[0]) / v[0]), "level_drift_m": float(lvl[-1] - lvl[0]),
            # the engine's bookkeeping: M(t) - M(0) = what entered - what left through both boundaries
            "balance_residual": float((m[-1] - m[0] - net_in) / m[0]),
            # either direction: an opposing current enters at the outlet and leaves at the inlet
            "mass_through": 0.5 * sum(float(log[c].iloc[-1]) for c in ("mass_in_inlet", "mass_out_inlet",
                                                                       "mass_in_outlet", "mass_out_outlet")),
            "max_level_excursion_m": float(abs(lvl - lvl[0]).max()), "t_reached": float(log["time"].iloc[-1]),
            "steps": int(log["step"].iloc[-1]),
            "particles": int(log[["n_fluid", "n_boundary", "n_inlet", "n_outlet"]].iloc[0].sum())}


# --------------------------------------------------------------------------------------------------
# running one point

def gencase_argv(xml: Path, case_dir: Path, overrides: Sequence[str]) -> list[str]:
    argv = [sys.executable, "-m", "gencase", str(xml), str(case_dir), "--force"]
    for o in overrides:
        argv += ["--set", o]
    return argv


def gencase_env() -> dict[str, str]:
    """The environment for `python -m gencase` and the postproc CLIs: this checkout's gencase and
    postproc first (a bare python3 without the .venv's editable installs, as on the device
    machine, finds them too). Also used by scripts/soak.py."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "gencase"), str(ROOT / "postproc")]
                                        + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    return env


def run_point(pt: LadderPoint, work: Path, engine: Path, threads: int | None = None,
              backend: str | None = None) -> Outcome:
    """gencase + engine (killed after pt.timeout_s: 'hang') + the checks."""
    o = Outcome(axis=pt.axis, label=pt.label, overrides=" ".join(pt.overrides))
    case_dir = work / f"{pt.axis}_{re.sub(r'[^A-Za-z0-9_.-]+', '_', pt.label)}"
    o.case_dir = str(case_dir)
    g = subprocess.run(gencase_argv(pt.xml, case_dir, pt.overrides), capture_output=True, text=True, env=gencase_env())
    if g.returncode != 0:
        o.status, o.rc = "refused", g.returncode
        o.message = (g.stderr.strip().splitlines() or [""])[-1]
        return o
    # no progress lines: the point's message is then the engine's last line of output, i.e. the
    # instability or error (empty for a run that ends normally: "finished at" goes to run.log)
    argv = ([str(engine), str(case_dir), "--progress", "0"] + (["--threads", str(threads)] if threads else [])
            + (["--backend", backend] if backend else []))
    t0 = time.time()
    try:
        r = subprocess.run(argv, capture_output=True, text=True, timeout=pt.timeout_s)
        o.rc, text = r.returncode, r.stdout + r.stderr
    except subprocess.TimeoutExpired as e:
        o.rc = None
        text = (e.stdout or b"").decode(errors="replace") + (e.stderr or b"").decode(errors="replace")
    o.wall_s = round(time.time() - t0, 3)
    lines = [l for l in text.strip().splitlines() if l.strip()]
    o.message = lines[-1] if lines else ""
    inst = parse_instability(text)
    if o.rc is None:
        o.status = "hang"
        o.message = f"no end after {pt.timeout_s:g} s (killed); last: {o.message}"
    elif o.rc == 0:
        o.status = "stable"
    elif o.rc == 3 and inst is not None:
        o.status = "failed"
        o.fault, o.t_fail, o.step_fail = inst["fault"], inst["t"], inst["step"]
        o.particle, o.x, o.z = inst["id"], inst["x"], inst["z"]
    else:
        o.status = "error"
    try:
        o.snapshots, o.snapshots_finite, bad, fastest, o.v_p999 = snapshot_checks(case_dir)
        if fastest is not None:
            o.v_max, o.v_max_t, o.v_max_x, o.v_max_z = fastest
        if bad:
            o.message += f" [NON-FINITE in {bad}]"
    except Exception as e:  # unreadable snapshot: a finding too
        o.snapshots_finite = False
        o.message += f" [snapshot unreadable: {e}]"
    try:
        for k, v in mass_balance(case_dir).items():
            setattr(o, k, v)
    except Exception:
        pass
    return o


# --------------------------------------------------------------------------------------------------
# ladders

def _flume_dp(dp: float, length: float) -> tuple[str, str]:
    L = round(length / dp) * dp
    return f"particles.dp={dp:g}", f"geometry.length={L:.10g}"


def ladders(scale: str = "device") -> dict[str, list[LadderPoint]]:
    """The ladder of each axis. device: the paper's resolution and durations; small: coarse and short
    (the focus moved to 4 s: the group's slow high-frequency components have not arrived, so it does
    not focus); focus: coarse (dp 0.1 m) with the paper's focus at 16 s and the run to 18 s, so the
    group does focus (the steepness and opposing ladders mean something at a workstation's cost); mid:
    the focus scale at dp 0.05 m."""
    dev = scale == "device"
    paper_focus = scale in ("device", "focus", "mid")
    dp = {"device": 0.02, "mid": 0.05}.get(scale, 0.1)
    to = 590.0 if dev else (3600.0 if scale == "mid" else (900.0 if paper_focus else 300.0))
    short = (("run.t_end=18", "run.dt_out=0.1") if paper_focus  # the focus at 16 s and 2 s after it
             else ("waves.t_focus=4", "run.t_end=5", "run.dt_out=0.1"))
    # mid: c0 43.8 at dp 0.05 has the numerical viscosity alpha h c0 / 8 of dp 0.02 at 109.6 (set first,
    # so that a point's own constants.c0 wins)
    c0_mid = ("constants.c0=43.8",) if scale == "mid" else ()
    flume = (*_flume_dp(dp, 22.0), *c0_mid)
    lad: dict[str, list[LadderPoint]] = {}
    # steep focused waves up to and past breaking (Miche limit H_b = 1.055 m for T_p = 3 s, d = 1.5 m)
    lad["steepness"] = [LadderPoint("steepness", f"A_f={a:g} m", T3, (*flume, f"waves.focus_amplitude={a:g}", *short), to)
                        for a in (0.05, 0.1, 0.2, 0.3, 0.4, 0.5)]
    # opposing power-law current up to blocking: gencase accepts U_s = -0.3938 and refuses -0.3969 m/s
    # (the 0.996 Hz component; scripts/stability blocking), so -0.39 is the last point the engine runs
    lad["opposing"] = [LadderPoint("opposing", f"U_s={u:g} m/s", T12, (*flume, f"current.surface_velocity={u:g}", *short), to)
                       for u in (-0.09, -0.2, -0.3, -0.39, -0.40, -0.5)]
    # coarse particles: d/dp = 25, 20, 15, 10 on the focused wave
    lad["coarse"] = [LadderPoint("coarse", f"d/dp={round(1.5 / d)}", T3, (*_flume_dp(d, 22.0), *c0_mid, *short), to)
                     for d in ((0.06, 0.075, 0.1, 0.15) if dev else (0.1, 0.15))]
    # low speed of sound: c0 = k sqrt(g d), k = 20 .. 5, focused wave and still tank
    lad["low_c0"] = [LadderPoint("low_c0", f"c0={k:g}sqrt(gd)={k * SQRT_GD:.1f} m/s", T3,
                                 (*flume, f"constants.c0={k * SQRT_GD:.4g}", *short), to) for k in (20, 10, 7, 5)]
    lad["low_c0"] += [LadderPoint("low_c0", f"still tank c0={k:g}sqrt(gd)", TANK,
                                  (f"constants.c0_coef={k:g}", "run.t_end=2", "run.dt_out=0.1"), to)
                      for k in (5, 3)]
    # large time steps: CFL up to the engine's limit of 1 (the dam break with the paper's alpha 0.01, and
    # the focused wave)
    lad["cfl"] = [LadderPoint("cfl", f"focused CFL={c:g}", T3, (*flume, f"physics.cfl={c:g}", *short), to)
                  for c in (0.2, 0.3, 0.5, 0.7, 0.85, 1.0)]
    # the still tank isolates the free surface (no inlet, no wave): noise grows there from CFL 0.85
    lad["cfl"] += [LadderPoint("cfl", f"still tank CFL={c:g}", TANK, (f"physics.cfl={c:g}", "run.t_end=4",
                                                                       "run.dt_out=0.1"), to) for c in (0.7, 0.85, 1.0)]
    lad["cfl"] += [LadderPoint("cfl", f"dam break alpha 0.01 CFL={c:g}", DAMBREAK,
                               ("particles.dp=0.02", "physics.visc_alpha=0.01", f"physics.cfl={c:g}",
                                "run.t_end=1.0", "run.dt_out=0.05"), to) for c in (0.2, 0.5, 0.8, 1.0)]
    # long runs: 10x the paper's 32 s with the mass balance through the open boundaries
    # (device: dp 0.06 m, c0 43.8 m/s to fit; the time limit is the whole run's, not 10 minutes)
    long_t = 320.0 if dev else 20.0
    ldp = 0.06 if dev else dp
    lc0 = ("constants.c0=43.8",) if dev else c0_mid
    lad["long"] = [LadderPoint("long", f"{name} {long_t:g} s", xml,
                               (*_flume_dp(ldp, length), *lc0, f"run.t_end={long_t:g}", "run.dt_out=2"), 20 * to)
                   for name, xml, length in (("current test04a", T4A, 11.0), ("focused+opposing test12", T12, 22.0))]
    return lad


def blocking_threshold(xml: Path, lo: float, hi: float, tol: float = 0.005) -> tuple[float, str]:
    """Bisect the surface velocity between lo (accepted) and hi (refused) at which `gencase inspect`
    starts refusing; returns (the last accepted value, the refusal message at the first refused)."""
    def refused(u: float) -> str:
        r = subprocess.run([sys.executable, "-m", "gencase", "inspect", str(xml),
                            "--set", f"current.surface_velocity={u:.6g}"], capture_output=True, text=True, env=gencase_env())
        return r.stderr.strip().splitlines()[-1] if r.returncode else ""

    if refused(lo):
        raise ValueError(f"{lo} is already refused: {refused(lo)}")
    msg = refused(hi)
    if not msg:
        raise ValueError(f"{hi} is accepted: no blocking between {lo} and {hi}")
    while abs(hi - lo) > tol:
        mid = 0.5 * (lo + hi)
        m = refused(mid)
        if m:
            hi, msg = mid, m
        else:
            lo = mid
    return lo, msg


# --------------------------------------------------------------------------------------------------
# command line

COLUMNS = [f.name for f in Outcome.__dataclass_fields__.values()]  # type: ignore[attr-defined]


def write_results(out: Path, rows: Sequence[Outcome]) -> None:
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "stability.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow(asdict(r))
    md = ["| axis | point | status | first failure | snapshots (finite) | t reached [s] | steps | wall [s] | "
          "volume drift | level drift [m] | fastest fluid [m/s] (t, x, z) | 99.9th pct speed [m/s] | message |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        first = (f"{r.fault} at t = {r.t_fail:.4g} s (step {r.step_fail}), particle {r.particle} at "
                 f"x = {r.x:.3g}, z = {r.z:.3g} m" if r.status == "failed" else "")
        fmt = lambda v, f: "" if v is None else format(v, f)  # noqa: E731
        fastest = ("" if r.v_max is None else
                   f"{r.v_max:.3g} ({r.v_max_t:.3g} s, {r.v_max_x:.3g}, {r.v_max_z:.3g} m)")
        md.append(f"| {r.axis} | {r.label} | {r.status} | {first} | {r.snapshots} ({r.snapshots_finite}) | "
                  f"{fmt(r.t_reached, '.4g')} | {fmt(r.steps, 'd')} | {fmt(r.wall_s, '.1f')} | "
                  f"{fmt(r.volume_drift, '.2e')} | {fmt(r.level_drift_m, '.2e')} | {fastest} | {fmt(r.v_p999, '.3g')} | {r.message[:160].replace('|', '/')} |")
    (out / "stability.md").write_text("\n".join(md) + "\n", encoding="utf-8")


def run_points(pts: Sequence[LadderPoint], work: Path, engine: Path, threads: int | None,
               backend: str | None, jobs: int, keep: bool, out: Path,
               run: Callable[..., Outcome] = run_point) -> list[Outcome]:
    """Every point, jobs at a time (each an engine process); the results in ladder order,
    written to out after each point ends, so an interrupted run keeps what it measured."""
    done: dict[int, Outcome] = {}

    def finished(i: int, o: Outcome) -> None:
        done[i] = o
        print(f"{o.axis:10s} {o.label:32s} {o.status:8s} {o.message[:150]}", flush=True)
        if o.status == "stable" and not keep:
            shutil.rmtree(o.case_dir, ignore_errors=True)
        write_results(out, [done[k] for k in sorted(done)])

    with ThreadPoolExecutor(max_workers=jobs) as ex:
        futs = {ex.submit(run, pt, work, engine, threads, backend): i for i, pt in enumerate(pts)}
        for f in as_completed(futs):
            finished(futs[f], f.result())
    return [done[k] for k in sorted(done)]


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="stability", description=__doc__.split("\n\n")[0],
                                epilog=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    for name in ("list", "run"):
        s = sub.add_parser(name)
        s.add_argument("--scale", choices=("device", "small", "focus", "mid"), default="device")
        s.add_argument("--axes", help="comma-separated: steepness, opposing, coarse, low_c0, cfl, long (default all)")
        s.add_argument("--match", help="only the points whose label contains this text, plain text, not a regex (several: A|B)")
        s.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                       help="a gencase --set added to every point after its own (repeatable), e.g. "
                            "open_boundary.inlet_vertical_velocity=continuity (the paper cases say zero)")
        if name == "run":
            s.add_argument("--out", default=str(ROOT / "run" / "stability"))
            s.add_argument("--engine", default=str(ROOT / "build" / "engine" / "wcf-engine"))
            s.add_argument("--threads", type=int, default=None)
            s.add_argument("--backend", choices=("cpu", "cuda"), default=None, help="engine --backend (default: its own)")
            s.add_argument("--keep", action="store_true", help="keep the case directories (default: only failed ones)")
            s.add_argument("--jobs", type=int, default=1,
                           help="points run at once (default 1); on one GPU several small points share it")
            s.add_argument("--timeout", type=float, default=None, metavar="S",
                           help="each point's wall-clock limit in seconds, past which it is killed and called "
                                "'hang' (default: the scale's, 590 s a point at --scale device to fit one device "
                                "call; a CPU runs those points far slower)")
    b = sub.add_parser("blocking")
    b.add_argument("--case", default=str(T12))
    b.add_argument("--lo", type=float, default=-0.09)
    b.add_argument("--hi", type=float, default=-1.0)
    args = p.parse_args(argv)
    if args.cmd == "blocking":
        u, msg = blocking_threshold(Path(args.case), args.lo, args.hi)
        print(f"last accepted surface velocity: {u:.4g} m/s; beyond: {msg}")
        return 0
    lad = ladders(args.scale)
    axes = [a.strip() for a in args.axes.split(",")] if args.axes else list(lad)
    for a in axes:
        if a not in lad:
            print(f"stability: error: unknown axis {a!r} (have {', '.join(lad)})", file=sys.stderr)
            return 2
    pts = [pt for a in axes for pt in lad[a]
           if not args.match or any(m in pt.label for m in args.match.split("|"))]
    for item in args.set:
        if "=" not in item or not item.partition("=")[0].strip():
            print(f"stability: error: --set {item!r}: expected FIELD=VALUE", file=sys.stderr)
            return 2
    if args.set:
        pts = [replace(pt, overrides=pt.overrides + tuple(args.set)) for pt in pts]
    if args.cmd == "list":
        for pt in pts:
            print(f"{pt.axis:10s} {pt.label:32s} {pt.xml.name} {' '.join(pt.overrides)}")
        return 0
    if args.timeout is not None:
        if not args.timeout > 0:
            print("stability: error: --timeout must be a positive number of seconds", file=sys.stderr)
            return 2
        pts = [replace(pt, timeout_s=args.timeout) for pt in pts]
    out = Path(args.out).resolve()
    work = out / "cases"
    work.mkdir(parents=True, exist_ok=True)
    if args.jobs < 1:
        print("stability: error: --jobs must be at least 1", file=sys.stderr)
        return 2
    rows = run_points(pts, work, Path(args.engine), args.threads, args.backend, args.jobs,
                      keep=args.keep, out=out)
    print(f"stability: wrote {out / 'stability.csv'} and {out / 'stability.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The speed-accuracy trade of the focused wave (paper test 3) and the focused wave on the opposing
power-law current (test 12): a grid of settings, one axis at a time around a base point plus the
dp x c0 cross, each point run end to end by scripts/campaign.py (resumable), one CSV row per point,
and a Pareto front of error against wall time. See docs/tradeoff.md.

  scripts/tradeoff list [--profile P] [--case C]          the points, without running anything
  scripts/tradeoff run  [--profile P] [--case C] ...      run the points not done, write the CSV
  scripts/tradeoff csv  --out DIR [--case C]              (re)write the CSV from a run directory
  scripts/tradeoff plot CSV [--out PNG]                   Pareto plot from a CSV (no runs)

Profiles: ``paper`` (the issue's grid at the paper's settings: base dp 0.02 m, c0 109.6 m/s, Morris,
3 heights, damping 11 m, CFL 0.2, the case's duration) and ``cpu`` (a reduced but real sweep for a
2-core machine: base dp 0.06 m, c0 43.8 m/s, damping 6 m, the focus moved from 16 s to t_focus_cpu and
the run ended 0.1 s after it; docs/tradeoff.md says exactly what is reduced).
"""
from __future__ import annotations

import argparse
import csv
import importlib.util
import json
import math
import os
import sys
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Iterable, Sequence

ROOT = Path(__file__).resolve().parents[1]
CASES = {"test03": ROOT / "cases/paper/test03_focused_wave.xml",
         "test12": ROOT / "cases/paper/test12_focused_power_opposing.xml"}
DOMAIN = 11.0  # the paper's measured domain [m] before the damping zone (x0 of the damping zone)
COLUMNS = ["case", "point", "axis", "profile", "dp", "c0", "eos", "inlet", "damping_m", "cfl", "bed", "absorb",
           "inlet_w", "length_m",
           "t_focus", "t_end", "rmse_eta", "rmse_u", "rmse_w", "rmse_mean", "rmse_u_gauge", "rmse_w_gauge",
           "wall_s", "engine_s",
           "particles", "steps", "card", "backend", "status", "reason"]
INLETS = ("h1", "h3", "h5", "exact")
# bed friction: the case's own physics.visc_boundary_factor, or forced no-slip (1) / free-slip (0)
BEDS = {"case": None, "noslip": 1.0, "freeslip": 0.0}
# the inlet's absorption of what travels back out through it (open_boundary.inlet_absorption): the
# case's own (gencase's auto: off with waves), or forced off / Flather (docs/engine.md "Absorbing
# open boundaries"). With waves in test 3 (dp 0.06, 10.1 s, CPU) Flather evened the inlet's
# exchange and halved the level offset but moved u and w in opposite directions: docs/tradeoff.md.
ABSORBS = ("case", "none", "flather")
# the inlet buffer's vertical velocity (open_boundary.inlet_vertical_velocity): the case's own (the
# paper cases say zero, the paper's; gencase's default is continuity), or forced zero / continuity
# (docs/engine.md "Open boundaries and damping"; docs/stability.md "Velocity noise at the inlet's
# interface")
INLET_WS = ("case", "zero", "continuity")


def _campaign():
    """scripts/campaign.py as a module (its runner, manifest and task are reused, not rewritten)."""
    spec = importlib.util.spec_from_file_location("wcf_campaign", ROOT / "scripts" / "campaign.py")
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    sys.modules["wcf_campaign"] = mod
    spec.loader.exec_module(mod)
    return mod


# --------------------------------------------------------------------------------------------------
# points

@dataclass(frozen=True)
class Point:
    """One setting of the grid. t_focus/t_end None: the case's own."""

    dp: float
    c0: float
    eos: str = "morris"
    inlet: str = "h3"  # h1, h3, h5 (heights) or exact
    damping_m: float = 11.0
    cfl: float = 0.2
    bed: str = "case"  # a key of BEDS
    absorb: str = "case"  # one of ABSORBS
    inlet_w: str = "case"  # one of INLET_WS
    t_focus: float | None = None
    t_end: float | None = None

    @property
    def name(self) -> str:
        return (f"dp{self.dp:g}_c{self.c0:g}_{self.eos}_{self.inlet}_damp{self.damping_m:g}_cfl{self.cfl:g}"
                + (f"_{self.bed}" if self.bed != "case" else "")
                + (f"_in{self.absorb}" if self.absorb != "case" else "")
                + (f"_w{self.inlet_w}" if self.inlet_w != "case" else "")
                + (f"_tf{self.t_focus:g}" if self.t_focus is not None else "")
                + (f"_te{self.t_end:g}" if self.t_end is not None else ""))

    def length(self) -> float:
        """Flume length: DOMAIN + damping, rounded to a whole number of dp (gencase requires L/dp whole)."""
        return round((DOMAIN + self.damping_m) / self.dp) * self.dp

    def overrides(self) -> tuple[str, ...]:
        """gencase --set list realising the point."""
        if self.inlet not in INLETS:
            raise ValueError(f"inlet {self.inlet!r}: expected one of {', '.join(INLETS)}")
        if self.bed not in BEDS:
            raise ValueError(f"bed {self.bed!r}: expected one of {', '.join(BEDS)}")
        if self.absorb not in ABSORBS:
            raise ValueError(f"absorb {self.absorb!r}: expected one of {', '.join(ABSORBS)}")
        if self.inlet_w not in INLET_WS:
            raise ValueError(f"inlet_w {self.inlet_w!r}: expected one of {', '.join(INLET_WS)}")
        L = self.length()
        out = [f"particles.dp={self.dp:g}", f"constants.c0={self.c0:g}", f"physics.eos={self.eos}",
               f"physics.cfl={self.cfl:g}", f"geometry.length={L:.10g}", f"damping.x0={DOMAIN:g}",
               f"damping.x1={L:.10g}"]
        if self.inlet == "exact":
            out.append("open_boundary.inlet_model=exact")
        else:
            out += ["open_boundary.inlet_model=heights", f"open_boundary.inlet_heights={self.inlet[1:]}"]
        if BEDS[self.bed] is not None:
            out.append(f"physics.visc_boundary_factor={BEDS[self.bed]:g}")
        if self.absorb != "case":
            out.append(f"open_boundary.inlet_absorption={self.absorb}")
        if self.inlet_w != "case":
            out.append(f"open_boundary.inlet_vertical_velocity={self.inlet_w}")
        if self.t_focus is not None:
            out.append(f"waves.t_focus={self.t_focus:g}")
        if self.t_end is not None:
            out.append(f"run.t_end={self.t_end:g}")
        return tuple(out)


@dataclass(frozen=True)
class Profile:
    base: Point
    axes: dict[str, tuple]  # axis -> values (field of Point, or "dp_x_c0" for the cross)


def profiles(fine: bool = False, t_focus_cpu: float = 10.0) -> dict[str, Profile]:
    dps = (0.06, 0.05, 0.0375, 0.03, 0.025, 0.02) + ((0.015, 0.01) if fine else ())
    c0s = (43.8, 77.5, 109.6, 175.4)
    paper = Profile(Point(dp=0.02, c0=109.6),
                    {"dp": dps, "c0": c0s, "eos": ("morris", "tait"), "eos_c0": (("tait", 175.4),),
                     "inlet": INLETS, "damping_m": (6.0, 11.0), "cfl": (0.1, 0.15, 0.2, 0.25, 0.3),
                     "dp_x_c0": tuple((d, c) for d in dps for c in c0s), "bed": ("noslip", "freeslip"),
                     "absorb": ("flather",), "inlet_w": ("continuity",)})
    cpu = Profile(Point(dp=0.06, c0=43.8, damping_m=6.0, t_focus=t_focus_cpu, t_end=t_focus_cpu + 0.1),
                  {"cfl": (0.3,), "eos": ("tait",), "inlet": ("exact", "h1", "h5"), "c0": (77.5,),
                   "damping_m": (11.0,), "dp": (0.05,), "bed": ("noslip", "freeslip"), "absorb": ("flather",),
                   "inlet_w": ("continuity",)})
    return {"paper": paper, "cpu": cpu}


def grid(profile: Profile, axes: Sequence[str] | None = None) -> list[tuple[str, Point]]:
    """(axis, point) for the base and every axis value, one axis at a time, duplicates dropped (the
    first axis naming a point keeps it). axes: a subset of profile.axes in the order to run."""
    names = list(profile.axes) if axes is None else list(axes)
    for a in names:
        if a not in profile.axes:
            raise ValueError(f"axis {a!r}: this profile has {', '.join(profile.axes)}")
    out: list[tuple[str, Point]] = [("base", profile.base)]
    seen = {profile.base.name}
    for a in names:
        for v in profile.axes[a]:
            if a == "dp_x_c0":
                p = replace(profile.base, dp=v[0], c0=v[1])
            elif a == "eos_c0":
                p = replace(profile.base, eos=v[0], c0=v[1])
            else:
                p = replace(profile.base, **{a: v})
            if p.name not in seen:
                seen.add(p.name)
                out.append((a, p))
    return out


# --------------------------------------------------------------------------------------------------
# results

def _read_rmse(case_dir: Path) -> dict[str, float]:
    out: dict[str, float] = {}
    try:
        with open(case_dir / "compare" / "rmse.csv", newline="", encoding="utf-8") as f:
            for r in csv.DictReader(f):
                out[r["quantity"]] = float(r["this_code"])
    except (OSError, KeyError, ValueError):
        pass
    return out


def _last_step(case_dir: Path) -> int | str:
    try:
        lines = (case_dir / "out" / "log.csv").read_text(encoding="utf-8").strip().splitlines()
        head = lines[0].split(",")
        return int(float(lines[-1].split(",")[head.index("step")]))
    except (OSError, IndexError, ValueError):
        return ""


def point_row(case: str, profile: str, axis: str, p: Point, case_dir: Path) -> dict:
    """One CSV row: settings, RMSEs (Eqs. 33-35 by postproc compare), wall time, particles, steps, card."""
    row = {k: "" for k in COLUMNS}
    row.update(case=case, point=p.name, axis=axis, profile=profile, dp=p.dp, c0=p.c0, eos=p.eos,
               inlet=p.inlet, damping_m=p.damping_m, cfl=p.cfl, bed=p.bed, absorb=p.absorb, inlet_w=p.inlet_w,
               length_m=round(p.length(), 6))
    try:
        doc = json.loads((case_dir / "case.json").read_text(encoding="utf-8"))
        row["t_focus"] = doc["waves"]["t_focus"]
        row["t_end"] = doc["config"]["run"]["t_end"]
    except (OSError, KeyError, ValueError):
        pass
    rec = None
    for marker in (".done", ".failed"):
        try:
            rec = json.loads((case_dir / marker).read_text(encoding="utf-8"))
            break
        except (OSError, ValueError):
            continue
    if rec is None:
        row["status"] = "not run"
        return row
    row.update(status=rec.get("status", ""), wall_s=rec.get("wall_s", ""), engine_s=rec.get("engine_s", ""),
               particles=rec.get("particles", ""), card=rec.get("card", ""), backend=rec.get("backend", ""),
               steps=_last_step(case_dir))
    if rec.get("status") == "failed":
        row["reason"] = f"{rec.get('step')}: " + " | ".join(str(rec.get("reason", "")).splitlines()[-2:])
    r = _read_rmse(case_dir)
    vals = [r.get(q) for q in ("rmse_eta", "rmse_vx", "rmse_vz")]
    row.update(rmse_eta=vals[0] if vals[0] is not None else "", rmse_u=vals[1] if vals[1] is not None else "",
               rmse_w=vals[2] if vals[2] is not None else "")
    if all(v is not None and math.isfinite(v) for v in vals):
        row["rmse_mean"] = round(sum(vals) / 3.0, 6)  # type: ignore[arg-type]
    # u and w at the velocity gauge over eta's window (postproc compare since 2026-12-24): the
    # time-series counterpart of the single-instant profiles above
    row.update(rmse_u_gauge=r.get("rmse_vx_gauge", ""), rmse_w_gauge=r.get("rmse_vz_gauge", ""))
    return row


def write_csv(path: Path, rows: Iterable[dict]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in COLUMNS})
    os.replace(tmp, path)


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _f(v: object) -> float:
    try:
        return float(v)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan


def pareto(rows: Sequence[dict], err: str = "rmse_mean", cost: str = "wall_s") -> list[dict]:
    """The points no other point beats in both error and cost (lower is better), cheapest first."""
    pts = [r for r in rows if r.get("status") == "done" and math.isfinite(_f(r.get(err)))
           and math.isfinite(_f(r.get(cost)))]
    pts.sort(key=lambda r: (_f(r[cost]), _f(r[err])))
    front, best = [], math.inf
    for r in pts:
        if _f(r[err]) < best:
            front.append(r)
            best = _f(r[err])
    return front


def recommend(rows: Sequence[dict], err: str = "rmse_mean", cost: str = "wall_s", within: float = 0.10) -> dict | None:
    """The cheapest point whose error is within `within` (10 %) of the best error."""
    front = pareto(rows, err, cost)
    if not front:
        return None
    best = min(_f(r[err]) for r in front)
    return next(r for r in front if _f(r[err]) <= (1.0 + within) * best)


def with_particle_steps(rows: Sequence[dict]) -> list[dict]:
    """The rows with a derived cost column particle_steps = particles * steps: the work of a point,
    independent of the card and of how many runs shared it (where wall times do not compare)."""
    out = []
    for r in rows:
        work = _f(r.get("particles")) * _f(r.get("steps"))
        out.append({**r, "particle_steps": work if math.isfinite(work) else ""})
    return out


def plot(csv_path: Path, png: Path, err: str = "rmse_mean", cost: str = "wall_s") -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_csv(csv_path)
    if cost == "particle_steps":
        rows = with_particle_steps(rows)
    done = [r for r in rows if r.get("status") == "done" and math.isfinite(_f(r.get(err)))]
    if not done:
        raise ValueError(f"{csv_path}: no finished point with {err}")
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2))
    for ax, q in zip(axes, (err, "rmse_eta")):
        pts = [r for r in done if math.isfinite(_f(r.get(q))) and math.isfinite(_f(r.get(cost)))]
        ax.scatter([_f(r[cost]) for r in pts], [_f(r[q]) for r in pts], c="0.6", s=18, label="points")
        front = pareto(pts, q, cost)
        ax.plot([_f(r[cost]) for r in front], [_f(r[q]) for r in front], "o-", color="C3", label="Pareto front")
        for i, r in enumerate(front):
            ax.annotate(f"{r['axis']}: dp {r['dp']}, c0 {r['c0']}, {r['eos']}, {r['inlet']},\n"
                        f"damp {r['damping_m']} m, CFL {r['cfl']}"
                        + (f", bed {r['bed']}" if r.get("bed") not in (None, "", "case") else "")
                        + (f", inlet absorption {r['absorb']}" if r.get("absorb") not in (None, "", "case")
                           else "")
                        + (f", inlet w {r['inlet_w']}" if r.get("inlet_w") not in (None, "", "case") else ""),
                        (_f(r[cost]), _f(r[q])),
                        fontsize=6.5, xytext=(4, 4 if i % 2 == 0 else -18), textcoords="offset points")
        rec = recommend(pts, q, cost)
        if rec:
            ax.scatter([_f(rec[cost])], [_f(rec[q])], marker="*", s=160, color="C2", zorder=5,
                       label="recommended (cheapest within 10 % of best)")
        ax.set_xscale("log")
        ax.set_xlabel({"wall_s": "wall time per run [s]", "engine_s": "engine wall time [s]",
                       "steps": "time steps", "particle_steps": "particles x time steps"}.get(cost, cost))
        ax.set_ylabel(q + (" (mean of eta, u, w)" if q == "rmse_mean" else ""))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    cases = sorted({r["case"] for r in done})
    cards = sorted({r["card"] for r in done})
    fig.suptitle(f"{', '.join(cases)}: error against {cost} ({'; '.join(cards)})", fontsize=9)
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=130)
    return png


# --------------------------------------------------------------------------------------------------
# command line

def _parse_value(field_name: str, text: str) -> object:
    return text if field_name in ("eos", "inlet", "bed", "absorb", "inlet_w") else float(text)


def apply_base(prof: Profile, base: Sequence[str], only: Sequence[str]) -> Profile:
    """--base FIELD=VALUE changes the base point; --only AXIS=V1/V2 keeps those values of an axis
    (simple axes: dp, c0, eos, inlet, damping_m, cfl, bed, absorb, inlet_w)."""
    b = prof.base
    for item in base:
        k, _, v = item.partition("=")
        if k not in Point.__dataclass_fields__:  # type: ignore[attr-defined]
            raise ValueError(f"--base {item!r}: no setting {k!r} (have {', '.join(Point.__dataclass_fields__)})")  # type: ignore[attr-defined]
        b = replace(b, **{k: _parse_value(k, v)})
    axes = dict(prof.axes)
    if only:
        axes = {}
        for item in only:
            k, _, v = item.partition("=")
            if k not in Point.__dataclass_fields__:  # type: ignore[attr-defined]
                raise ValueError(f"--only {item!r}: {k!r} is not a simple axis")
            axes[k] = tuple(_parse_value(k, x) for x in v.split("/") if x)
    return Profile(b, axes)


def _points(args: argparse.Namespace) -> list[tuple[str, Point]]:
    prof = profiles(fine=args.fine, t_focus_cpu=args.t_focus_cpu)[args.profile]
    prof = apply_base(prof, args.base or [], args.only or [])
    axes = [a.strip() for a in args.axes.split(",") if a.strip()] if args.axes else None
    pts = grid(prof, axes)
    if args.no_base:  # measured already (an earlier device call): the axes only
        pts = [ap for ap in pts if ap[0] != "base"]
    if args.max_points:
        pts = pts[: args.max_points]
    return pts


def _case_name(case: str, p: Point) -> str:
    return f"{case}_{p.name}"


def csv_path_for(case: str, csv_dir: Path, profile: str = "paper") -> Path:
    """docs/data/tradeoff/<case>.csv for the paper profile, <case>-<profile>.csv for another."""
    return csv_dir / (f"{case}.csv" if profile == "paper" else f"{case}-{profile}.csv")


def cmd_list(args: argparse.Namespace) -> int:
    for case in args.case:
        for axis, p in _points(args):
            print(f"{case} {axis:8s} {p.name}  ({' '.join('--set ' + o for o in p.overrides())})")
    return 0


def collect(args: argparse.Namespace, out: Path) -> list[Path]:
    written = []
    for case in args.case:
        rows = [point_row(case, args.profile, axis, p, out / _case_name(case, p)) for axis, p in _points(args)]
        path = csv_path_for(case, Path(args.csv_dir), args.profile)
        write_csv(path, rows)
        written.append(path)
        n_done = sum(r["status"] == "done" for r in rows)
        print(f"tradeoff: {path}: {len(rows)} points, {n_done} done")
        rec = recommend(rows)
        if rec:
            print(f"tradeoff: {case}: recommended (cheapest within 10 % of the best mean RMSE): {rec['point']} "
                  f"(rmse_mean {rec['rmse_mean']}, {rec['wall_s']} s)")
    return written


def cmd_run(args: argparse.Namespace) -> int:
    camp = _campaign()
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    (out / "logs").mkdir(exist_ok=True)
    specs = [camp.CaseSpec(_case_name(case, p), str(CASES[case]), p.overrides())
             for case in args.case for _, p in _points(args)]
    m = camp.Manifest(cases=specs, backend=args.backend, threads=args.threads, vtk=False,
                      engine=str(Path(args.engine).resolve()), bin_dir=str(ROOT / ".venv" / "bin"))
    camp.write_json_atomic(out / "campaign.json", json.loads(m.to_json()))
    gpus = camp.visible_gpus(camp.list_gpus(), dict(os.environ)) if args.backend != "cpu" else []
    failed = camp.run_local(out, m, args.jobs, gpus, args.progress_every)
    collect(args, out)
    if failed:
        print(f"tradeoff: {len(failed)} point(s) failed: {', '.join(failed)} (their rows say why)", file=sys.stderr)
    return 0


def cmd_csv(args: argparse.Namespace) -> int:
    collect(args, Path(args.out).resolve())
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    csv_path = Path(args.csv)
    png = Path(args.out) if args.out else csv_path.with_suffix(".png")
    print(f"tradeoff: wrote {plot(csv_path, png, args.error, args.cost)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="tradeoff", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    sub = p.add_subparsers(dest="cmd", required=True)

    def grid_opts(s: argparse.ArgumentParser) -> None:
        s.add_argument("--profile", choices=("paper", "cpu"), default="paper")
        s.add_argument("--case", action="append", choices=sorted(CASES), help="test03 and/or test12 (default both)")
        s.add_argument("--axes", help="comma-separated axes to run after the base (default all of the profile): "
                                      "dp, c0, eos, eos_c0, inlet, damping_m, cfl, dp_x_c0")
        s.add_argument("--fine", action="store_true", help="add dp 0.015 and 0.01 (device time permitting)")
        s.add_argument("--t-focus-cpu", type=float, default=10.0, help="profile cpu: moved focus time [s]")
        s.add_argument("--max-points", type=int, default=0, help="only the first N points (0: all)")
        s.add_argument("--no-base", action="store_true",
                       help="leave the base point out (measured in an earlier call; merge the CSVs after)")
        s.add_argument("--base", action="append", metavar="FIELD=VALUE",
                       help="change the profile's base point (dp, c0, eos, inlet, damping_m, cfl, t_focus, t_end)")
        s.add_argument("--only", action="append", metavar="AXIS=V1/V2",
                       help="run only these axes and values instead of the profile's (repeatable)")
        s.add_argument("--csv-dir", default=str(ROOT / "docs" / "data" / "tradeoff"))

    s = sub.add_parser("list", help="print the grid")
    grid_opts(s)
    s.set_defaults(func=cmd_list)
    s = sub.add_parser("run", help="run the points not done (resumable) and write the CSV")
    grid_opts(s)
    s.add_argument("--out", default=str(ROOT / "run" / "tradeoff"), help="run directory (campaign layout)")
    s.add_argument("--backend", choices=("auto", "cpu", "cuda"), default="auto")
    s.add_argument("--threads", type=int, default=None, help="engine --threads")
    s.add_argument("--jobs", type=int, default=1, help="points at a time (one per GPU with GPUs)")
    s.add_argument("--engine", default=str(ROOT / "build" / "engine" / "wcf-engine"))
    s.add_argument("--progress-every", type=float, default=60.0)
    s.set_defaults(func=cmd_run)
    s = sub.add_parser("csv", help="rewrite the CSV from a run directory")
    grid_opts(s)
    s.add_argument("--out", default=str(ROOT / "run" / "tradeoff"))
    s.set_defaults(func=cmd_csv)
    s = sub.add_parser("plot", help="Pareto plot from a CSV")
    s.add_argument("csv")
    s.add_argument("--out", help="PNG (default: the CSV's name with .png)")
    s.add_argument("--error", default="rmse_mean", help="error column of the left panel (default rmse_mean)")
    s.add_argument("--cost", default="wall_s", help="cost column (default wall_s; engine_s, steps, particle_steps = particles x steps, "
                        "for points that shared a card or ran on different ones)")
    s.set_defaults(func=cmd_plot)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "case", "x") is None:
        args.case = sorted(CASES)
    try:
        return args.func(args)
    except (ValueError, OSError) as e:
        print(f"tradeoff: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())

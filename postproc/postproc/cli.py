"""Command line ``postproc``: one subcommand per product (vtk, gauges, plot, compare, residual, figures, info)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Sequence

from .gauges import CALIBRATED_FRACTION, PAPER_SETTINGS_FRACTION
from .runconf import EosParams, KernelParams, RunConfError, read_run_conf
from .snapshot import SnapshotError, list_snapshots, read_snapshot


class CliError(Exception):
    """An error reported to the user as ``postproc: error: MESSAGE`` with exit status 1."""


def _case_snapshots(case_dir: Path) -> list[Path]:
    if not case_dir.is_dir():
        raise CliError(f"{case_dir}: no such case directory")
    try:
        snaps = list_snapshots(case_dir)
    except FileNotFoundError as e:
        raise CliError(str(e)) from None
    if not snaps:
        raise CliError(f"{case_dir / 'out'}: no snapshots snap_NNNNN.bin")
    return snaps


def cmd_vtk(args: argparse.Namespace) -> int:
    from .vtk_export import export_case, parse_types

    case_dir = Path(args.case_dir)
    snaps = _case_snapshots(case_dir)
    conf_path = case_dir / "run.conf"
    eos = EosParams.from_conf(read_run_conf(conf_path)) if conf_path.exists() else None
    types = parse_types(args.types) if args.types else None
    out = Path(args.out) if args.out else case_dir / "vtk"
    log = None if args.quiet else (lambda msg: print(msg, file=sys.stderr))
    pvd = export_case(snaps, out, types, eos, progress=log)
    print(f"wrote {len(snaps)} snapshots and {pvd}")
    return 0


def _parse_vel(spec: str) -> tuple[float, float]:
    parts = spec.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return float(parts[0]), float(parts[1])
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Z (two numbers), got {spec!r}") from None


def cmd_gauges(args: argparse.Namespace) -> int:
    from .gauges import (SurfaceMethod, eta_gauge, gauge_time_series, load_case_gauges,
                         method_metadata, velocity_gauge)
    from .plot import meta_path

    case_dir = Path(args.case_dir)
    if args.probes:
        return _gauges_from_probes(case_dir, args)
    snaps = _case_snapshots(case_dir)
    params = KernelParams.from_conf(read_run_conf(case_dir / "run.conf"))
    gauges = [eta_gauge(x) for x in args.eta or []] + [velocity_gauge(x, z) for x, z in args.vel or []]
    if not gauges:
        gauges = load_case_gauges(case_dir)
    if not gauges:
        raise CliError(f"no gauges: give --eta X or --vel X,Z, or list them under 'gauges' in "
                       f"{case_dir / 'case.json'}")
    names = [g.name for g in gauges]
    if len(set(names)) != len(names):
        raise CliError(f"the same gauge is given twice: {names}")
    method = SurfaceMethod(fraction=args.fraction, dz_over_dp=args.dz_over_dp)
    df = gauge_time_series(snaps, gauges, params, method)
    out = Path(args.out) if args.out else case_dir / "gauges.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(out, index=False, float_format="%.9g")
    meta_path(out).write_text(json.dumps(method_metadata(params, method, gauges), indent=2) + "\n",
                              encoding="utf-8")
    print(f"wrote {out} ({len(df)} snapshots, {len(gauges)} gauges)")
    return 0


def _gauges_from_probes(case_dir: Path, args: argparse.Namespace) -> int:
    """``gauges --probes``: the engine's in-run probes (out/probes.csv) as a gauge CSV."""
    from .probes import PROBES_CSV, ProbesError, read_probes_csv

    if args.eta or args.vel:
        raise CliError("--probes reads the gauges the engine sampled (out/probes.csv); "
                       "--eta/--vel need snapshots")
    path = case_dir / PROBES_CSV
    if not path.exists():
        raise CliError(f"{path}: no in-run probes (generate the case with <run probe_dt=...> > 0 and "
                       "<gauges>, then run the engine)")
    try:
        df = read_probes_csv(path)
    except ProbesError as e:
        raise CliError(str(e)) from None
    out = Path(args.out) if args.out else case_dir / "gauges.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(out, index=False, float_format="%.9g")
    print(f"wrote {out} ({len(df)} probe times, from {path})")
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    from .plot import plot_gauges

    case_dir = Path(args.case_dir)
    csv = Path(args.csv) if args.csv else case_dir / "gauges.csv"
    out = Path(args.out) if args.out else csv.with_suffix(".png")
    title = None
    conf = case_dir / "run.conf"
    if conf.exists():
        c = read_run_conf(conf)
        title = c.get_str("case_name") if c.has("case_name") else None
    plot_gauges(csv, out, title=title)
    print(f"wrote {out}")
    return 0


# The published RMSE (Tables 2, 3, 6, 7, 8), a copy of ../shared/reference/paper_rmse.csv kept in the
# package so that compare finds it wherever the package runs (e.g. the device machine).
PAPER_RMSE = Path(__file__).resolve().parent / "data" / "paper_rmse.csv"


def paper_values(case_name: str, table: Path = PAPER_RMSE) -> dict[str, float]:
    """The published RMSE of the paper's test this case is (case names start 'testNN'), if any."""
    import re

    import pandas as pd

    m = re.match(r"test(\d+)", case_name)
    if not m:
        return {}
    if not table.is_file():
        raise FileNotFoundError(f"{table}: the paper's RMSE table is missing (postproc/postproc/data)")
    paper = pd.read_csv(table, comment="#", dtype={"test": str})
    row = paper[paper["test"] == str(int(m.group(1)))]
    if row.empty:
        return {}
    return {k: float(v) for k, v in row.iloc[0].items() if k != "test" and pd.notna(v)}


def _write_csv(df, path: Path) -> None:
    df.to_csv(path, index=False, float_format="%.9g")


def _compare_meta(doc: dict, protocol, params: KernelParams, extra: dict, m) -> dict:
    """compare/meta.json: how the data of the CSVs were measured (printed under every figure)."""
    from dataclasses import asdict

    return {"case_name": doc.get("case_name"), "dp": params.dp, "h": params.h,
            "depth": float(doc["flume"]["depth"]), "protocol": asdict(protocol),
            "eta_method": (f"kernel mass sum < {m.fraction} rho0 up a vertical line, steps "
                           f"{m.dz_over_dp} dp (docs/postproc.md)"),
            "velocity_method": "first-order corrected kernel interpolation (Shepard fallback)",
            "surface_method": asdict(m),
            "current": doc.get("current"), "waves_kind": (doc.get("waves") or {}).get("kind", "none"),
            **extra}


def _rmse_outputs(out: Path, name: str, values: dict[str, float], title: str, where: str) -> None:
    import pandas as pd

    paper = paper_values(name)
    rows = [{"quantity": q, "this_code": v, "paper": paper.get(q, float("nan"))} for q, v in values.items()]
    table = pd.DataFrame(rows, columns=["quantity", "this_code", "paper"])
    table["ratio"] = table["this_code"] / table["paper"]
    table.to_csv(out / "rmse.csv", index=False, float_format="%.5g")
    md = [f"# {name}: {title}", "", where, "",
          "| quantity | this code | paper | ratio |", "|---|---|---|---|"]
    md += [f"| {r.quantity} | {r.this_code:.4f} | {r.paper:.3f} | {r.ratio:.2f} |" for r in table.itertuples()]
    (out / "rmse.md").write_text("\n".join(md) + "\n", encoding="utf-8")
    print("\n".join(md))


def cmd_compare(args: argparse.Namespace) -> int:
    from .compare import case_document, compare_case, compare_current_case
    from .gauges import SurfaceMethod

    method = SurfaceMethod(fraction=args.fraction)
    case_dir = Path(args.case_dir)
    _case_snapshots(case_dir)
    doc = case_document(case_dir)
    name = doc.get("case_name", case_dir.name)
    params = KernelParams.from_conf(read_run_conf(case_dir / "run.conf"))
    out = Path(args.out) if args.out else case_dir / "compare"
    waves = (doc.get("waves") or {}).get("kind", "none")
    if waves == "none":
        if (doc.get("current") or {}).get("kind", "none") == "none":
            raise CliError(f"{case_dir}: case {name!r} has neither waves nor a current to compare")
        res = compare_current_case(case_dir)
        out.mkdir(parents=True, exist_ok=True)
        for key in ("current_profile", "current_windows", "current_sections"):
            _write_csv(res[key], out / f"{key}.csv")
        p = res["protocol"]
        (out / "meta.json").write_text(json.dumps(_compare_meta(doc, p, params, {}, method), indent=1) + "\n",
                                       encoding="utf-8")
        _rmse_outputs(out, name, {"current_err": res["current_err"]},
                      "mean current against its target profile",
                      f"current_err = max over heights 0.05 d..0.95 d of |mean u - U_c| / |U_s|, "
                      f"x = {p.x_mid} m, t in [{p.window[0]}, {p.window[1]}] s")
        print(f"wrote {out}")
        return 0
    alt = args.alt_fraction if args.alt_fraction > 0 else None
    if alt is not None:
        SurfaceMethod(fraction=alt)  # validates: (0, 1)
    res = compare_case(case_dir, method=method, alt_fraction=alt)
    out.mkdir(parents=True, exist_ok=True)
    for key in ("eta_series", "vel_series", "eta_profile", "inlet_profile"):
        if key in res:
            _write_csv(res[key], out / f"{key}.csv")
    for comp in ("u", "w"):
        if f"{comp}_profile" in res:
            _write_csv(res[f"{comp}_profile"], out / f"{comp}_profile.csv")
    p = res["protocol"]
    extra = {"series_source": res["series_source"],
             "inlet_x": res.get("inlet_x"), "eta_level_offset_m": res["eta_level_offset_m"],
             "alt_threshold": res.get("alt_threshold"),
             "eta_level_offset_alt_threshold_m": res.get("eta_level_offset_alt_threshold_m"),
             "eta_profile_time": res["eta_profile"].attrs.get("time") if "eta_profile" in res else None,
             "u_profile_time": res["u_profile"].attrs.get("time") if "u_profile" in res else None,
             "w_profile_time": res["w_profile"].attrs.get("time") if "w_profile" in res else None}
    (out / "meta.json").write_text(json.dumps(_compare_meta(doc, p, params, extra, method), indent=1) + "\n",
                                   encoding="utf-8")
    where = (f"eta at x = {p.eta_x} m over [{p.eta_window[0]}, {p.eta_window[1]}] s"
             + (f"; profiles at x = {p.profile_x} m, u at t = {p.u_time} s, w at t = {p.w_time} s"
                if p.profile_x is not None else ""))
    _rmse_outputs(out, name, {q: res[q] for q in ("rmse_eta", "rmse_vx", "rmse_vz", "rmse_eta_level_removed",
                                                  "rmse_eta_alt_threshold", "rmse_eta_stream_function",
                                                  "rmse_vx_gauge", "rmse_vz_gauge")
                              if q in res},
                  "RMSE against the case theory (Eqs. 33-35)", where
                  + f"; rmse_eta_level_removed: Eq. 33 with the window's mean level offset"
                    f" ({1e3 * res['eta_level_offset_m']:+.2f} mm) taken out (a diagnostic, no paper value)"
                  + (f"; rmse_eta_alt_threshold: Eq. 33 with the surface read at {res['alt_threshold']} rho0"
                     f" (level offset {1e3 * res['eta_level_offset_alt_threshold_m']:+.2f} mm; the still"
                     " tank's unbiased threshold at the paper's depth and c0, docs/postproc.md)"
                     if "rmse_eta_alt_threshold" in res else "")
                  + ("; rmse_eta_stream_function: Eq. 33 against the stream-function wave of the same"
                     " H and T" if "rmse_eta_stream_function" in res else "")
                  + ("; rmse_vx_gauge, rmse_vz_gauge: u and w at the velocity gauge over eta's window,"
                     " over max |theory| there (no paper value)" if "rmse_vx_gauge" in res else ""))
    print(f"wrote {out}")
    return 0


def cmd_residual(args: argparse.Namespace) -> int:
    from .compare import case_document, measured_region
    from .reference import load_reference
    from .residual import grid_points, residual_field, residual_summary

    case_dir = Path(args.case_dir)
    _case_snapshots(case_dir)
    params = KernelParams.from_conf(read_run_conf(case_dir / "run.conf"))
    ref = load_reference(case_dir)
    start, end = measured_region(case_document(case_dir))
    x0 = args.x0 if args.x0 is not None else start + 2 * params.h
    x1 = args.x1 if args.x1 is not None else end
    pts = grid_points(x0, x1, args.dx, params.dp, ref.depth, args.dz)
    df = residual_field(case_dir, ref, params, args.times, pts)
    out = Path(args.out) if args.out else case_dir / "compare" / "residual.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    _write_csv(df, out)
    summary = residual_summary(df)
    print(summary.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    print(f"wrote {out}")
    return 0


def cmd_figures(args: argparse.Namespace) -> int:
    from .figures import make_figures

    results = Path(args.results_dir)
    out = Path(args.out) if args.out else results / "figures"
    only = [f.strip() for f in args.only.split(",") if f.strip()] if args.only else None
    res = make_figures(results, out, only)
    for r in res:
        if r.path is not None:
            print(f"{r.name}: wrote {r.path}" + (f" ({r.note})" if r.note else ""))
        else:
            print(f"{r.name}: skipped: {r.note}")
    made = sum(r.path is not None for r in res)
    print(f"{made} of {len(res)} figures made in {out}")
    return 0


def cmd_info(args: argparse.Namespace) -> int:
    snap = read_snapshot(args.file)
    c = snap.counts
    print(f"{args.file}: t = {snap.time:g} s, step {snap.step}, n = {snap.n} "
          f"(fluid {c.fluid}, boundary {c.boundary}, inlet {c.inlet}, outlet {c.outlet})")
    for name, arr in snap.fields.items():
        rng = f"[{arr.min():.6g}, {arr.max():.6g}]" if arr.size else "[]"
        print(f"  {name:<8} {str(arr.dtype):<8} {rng}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="postproc", description=(
        "Post-processing of flume runs: VTK export, numerical gauges, plots, comparison with theory, "
        "the paper's figures. "
        "See docs/postproc.md."))
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    v = sub.add_parser("vtk", help="export snapshots as .vtp files plus a .pvd time series",
                       description="Write OUT/snap_NNNNN.vtp for every CASE_DIR/out/snap_NNNNN.bin "
                                   "and OUT/particles.pvd (open it in ParaView).")
    v.add_argument("case_dir", metavar="CASE_DIR")
    v.add_argument("--out", metavar="DIR", help="output directory (default CASE_DIR/vtk)")
    v.add_argument("--types", metavar="LIST",
                   help="particle types to export, comma-separated from fluid,boundary,inlet,outlet "
                        "(default: all)")
    v.add_argument("-q", "--quiet", action="store_true", help="no per-snapshot progress on stderr")
    v.set_defaults(func=cmd_vtk)

    g = sub.add_parser("gauges", help="surface elevation / velocity gauges over all snapshots -> CSV",
                       description="Gauge points over all snapshots of a case into a CSV with columns "
                                   "time, step, eta:NAME, u:NAME, w:NAME (engine frame: bed at z = 0; "
                                   "eta = z_surface - still_water_level). Without --eta/--vel the "
                                   "gauges of CASE_DIR/case.json are used. A FILE.meta.json beside "
                                   "the CSV records the method.")
    g.add_argument("case_dir", metavar="CASE_DIR")
    g.add_argument("--eta", metavar="X", type=float, nargs="+", action="extend",
                   help="surface elevation gauge(s) at x [m]")
    g.add_argument("--vel", metavar="X,Z", type=_parse_vel, nargs="+", action="extend",
                   help="velocity gauge(s) at (x, z) [m], z from the bed")
    g.add_argument("--out", metavar="FILE.csv", help="output CSV (default CASE_DIR/gauges.csv)")
    g.add_argument("--fraction", type=float, default=CALIBRATED_FRACTION,
                   help="surface where the kernel mass sum falls below FRACTION*rho0 (default "
                        f"{CALIBRATED_FRACTION}: unbiased on the engine's settled still water; 0.5 is "
                        "exact on a perfect lattice; docs/postproc.md)")
    g.add_argument("--dz-over-dp", type=float, default=0.125,
                   help="step up the vertical line, in units of dp (default 0.125)")
    g.add_argument("--probes", action="store_true",
                   help="instead of gauging snapshots, convert the engine's in-run probes "
                        "CASE_DIR/out/probes.csv (same methods; columns time, eta:NAME, u:NAME, w:NAME)")
    g.set_defaults(func=cmd_gauges)

    pl = sub.add_parser("plot", help="plot a gauge CSV into a PNG",
                        description="Plot every QUANTITY:NAME column of a gauge CSV against time.")
    pl.add_argument("case_dir", metavar="CASE_DIR")
    pl.add_argument("--csv", metavar="FILE.csv", help="gauge CSV (default CASE_DIR/gauges.csv)")
    pl.add_argument("--out", metavar="FILE.png", help="output image (default: the CSV name with .png)")
    pl.set_defaults(func=cmd_plot)

    c = sub.add_parser("compare", help="a wave or current case against theory (paper Eqs. 33-35) -> CSVs",
                       description="Compare a wave case with the linear theory it was generated from: "
                                   "eta and velocity time series at the paper's gauges and window, the "
                                   "surface profile at t_f, u and w profiles at the focal point and u(z) "
                                   "at the inlet (focused groups), RMSE by Eqs. 33-35, beside the "
                                   "paper's published values when the case is one of its tests. A "
                                   "current-only case: mean current profiles with standard deviation "
                                   "(whole run, quarters, five sections) against the target. Writes CSVs, "
                                   "meta.json, rmse.csv and rmse.md to OUT (default CASE_DIR/compare).")
    c.add_argument("case_dir", metavar="CASE_DIR")
    c.add_argument("--out", metavar="DIR", help="output directory (default CASE_DIR/compare)")
    c.add_argument("--fraction", type=float, default=CALIBRATED_FRACTION,
                   help=f"surface-gauge threshold fraction (default {CALIBRATED_FRACTION}, calibrated on "
                        "the engine's still water; 0.5 for a perfect particle lattice)")
    c.add_argument("--alt-fraction", type=float, default=PAPER_SETTINGS_FRACTION, metavar="F",
                   help=f"also report RMSE(eta) with the surface read at this threshold, from the same "
                        f"mass sums (rmse_eta_alt_threshold; default {PAPER_SETTINGS_FRACTION}, unbiased on "
                        "the still tank at the paper's depth and speed of sound; 0: not computed)")
    c.set_defaults(func=cmd_compare)

    r = sub.add_parser("residual", help="SPH minus theory velocity on a grid at chosen times -> CSV",
                       description="The residual velocity field of a wave or current case: u and w "
                                   "measured as the velocity gauges measure them, minus the case's "
                                   "theory, on a grid over the flume at the snapshots nearest the "
                                   "given times (points at least h below the theoretical surface). "
                                   "Writes time,x,z,u,u_theory,w,w_theory,du,dw rows to OUT (default "
                                   "CASE_DIR/compare/residual.csv) and prints rms and largest |du|, "
                                   "|dw| per time. Shows what a profile RMSE hides: spurious waves, "
                                   "level errors, circulation cells (docs/postproc.md).")
    r.add_argument("case_dir", metavar="CASE_DIR")
    r.add_argument("--times", type=float, nargs="+", required=True, metavar="T",
                   help="instants [s] (the nearest snapshot of each)")
    r.add_argument("--dx", type=float, default=0.5, help="grid spacing along the flume [m] (default 0.5)")
    r.add_argument("--dz", type=float, default=0.1, help="grid spacing in height [m] (default 0.1)")
    r.add_argument("--x0", type=float, help="first x [m] (default the inlet interface + 2h)")
    r.add_argument("--x1", type=float, help="last x [m] (default the start of the damping zone, or the "
                                             "flume's end)")
    r.add_argument("--out", metavar="FILE.csv", help="output CSV (default CASE_DIR/compare/residual.csv)")
    r.set_defaults(func=cmd_residual)

    f = sub.add_parser("figures", help="the paper's Figs. 8-10 and 13-23 from compare CSVs -> PNG",
                       description="Draw every paper figure (Figs. 8-10, 13-23) whose data exist under "
                                   "RESULTS_DIR (a campaign directory: RESULTS_DIR/testNN_*/compare/*.csv, "
                                   "as written by 'postproc compare'; campaigns at several dp one level "
                                   "deeper for Fig. 16) into OUT/figNN.png, and list the figures skipped "
                                   "and why. Measured against theory, with the paper's RMSE in the titles.")
    f.add_argument("results_dir", metavar="RESULTS_DIR")
    f.add_argument("--out", metavar="DIR", help="output directory (default RESULTS_DIR/figures)")
    f.add_argument("--only", metavar="LIST", help="comma-separated figures, e.g. fig15 or fig08,fig10")
    f.set_defaults(func=cmd_figures)

    i = sub.add_parser("info", help="print the header and field ranges of a snapshot file",
                       description="Validate a WCFSNAP file and print its header and field ranges.")
    i.add_argument("file", metavar="FILE.bin")
    i.set_defaults(func=cmd_info)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (0 success, 1 error, 2 usage error)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except (CliError, SnapshotError, RunConfError, ValueError, OSError) as e:
        print(f"postproc: error: {e}", file=sys.stderr)
    except KeyError as e:
        print(f"postproc: error: {e.args[0] if e.args else e}", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())

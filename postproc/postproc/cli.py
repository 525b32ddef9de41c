"""Command line ``postproc``: one subcommand per product (vtk, gauges, plot, info)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Sequence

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


PAPER_RMSE = Path(__file__).resolve().parents[2].parent / "shared" / "reference" / "paper_rmse.csv"


def paper_values(case_name: str, table: Path = PAPER_RMSE) -> dict[str, float]:
    """The published RMSE of the paper's test this case is (case names start 'testNN'), if any."""
    import re

    import pandas as pd

    m = re.match(r"test(\d+)", case_name)
    if not m or not table.is_file():
        return {}
    paper = pd.read_csv(table, comment="#", dtype={"test": str})
    row = paper[paper["test"] == str(int(m.group(1)))]
    if row.empty:
        return {}
    return {k: float(v) for k, v in row.iloc[0].items() if k != "test" and pd.notna(v)}


def cmd_compare(args: argparse.Namespace) -> int:
    import pandas as pd

    from .compare import case_document, compare_case

    case_dir = Path(args.case_dir)
    _case_snapshots(case_dir)
    res = compare_case(case_dir)
    out = Path(args.out) if args.out else case_dir / "compare"
    out.mkdir(parents=True, exist_ok=True)
    res["eta_series"].to_csv(out / "eta_series.csv", index=False, float_format="%.9g")
    for comp in ("u", "w"):
        if f"{comp}_profile" in res:
            res[f"{comp}_profile"].to_csv(out / f"{comp}_profile.csv", index=False, float_format="%.9g")
    name = case_document(case_dir).get("case_name", case_dir.name)
    paper = paper_values(name)
    rows = [{"quantity": q, "this_code": res[q], "paper": paper.get(q, float("nan"))}
            for q in ("rmse_eta", "rmse_vx", "rmse_vz") if q in res]
    table = pd.DataFrame(rows)
    table["ratio"] = table["this_code"] / table["paper"]
    table.to_csv(out / "rmse.csv", index=False, float_format="%.5g")
    p = res["protocol"]
    md = [f"# {name}: RMSE against linear theory (Eqs. 33-35)", "",
          f"eta at x = {p.eta_x} m over [{p.eta_window[0]}, {p.eta_window[1]}] s"
          + (f"; profiles at x = {p.profile_x} m, u at t = {p.u_time} s, w at t = {p.w_time} s"
             if p.profile_x is not None else ""), "",
          "| quantity | this code | paper | ratio |", "|---|---|---|---|"]
    md += [f"| {r.quantity} | {r.this_code:.4f} | {r.paper:.3f} | {r.ratio:.2f} |" for r in table.itertuples()]
    (out / "rmse.md").write_text("\n".join(md) + "\n", encoding="utf-8")
    print("\n".join(md))
    print(f"wrote {out}")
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
        "Post-processing of flume runs: VTK export, numerical gauges, plots. "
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
    g.add_argument("--fraction", type=float, default=0.5,
                   help="surface where the kernel mass sum falls below FRACTION*rho0 (default 0.5)")
    g.add_argument("--dz-over-dp", type=float, default=0.125,
                   help="step up the vertical line, in units of dp (default 0.125)")
    g.set_defaults(func=cmd_gauges)

    pl = sub.add_parser("plot", help="plot a gauge CSV into a PNG",
                        description="Plot every QUANTITY:NAME column of a gauge CSV against time.")
    pl.add_argument("case_dir", metavar="CASE_DIR")
    pl.add_argument("--csv", metavar="FILE.csv", help="gauge CSV (default CASE_DIR/gauges.csv)")
    pl.add_argument("--out", metavar="FILE.png", help="output image (default: the CSV name with .png)")
    pl.set_defaults(func=cmd_plot)

    c = sub.add_parser("compare", help="RMSE of a wave case against theory (paper Eqs. 33-35)",
                       description="Compare a wave case with the linear theory it was generated from: "
                                   "eta time series at the paper's gauge and window, u and w profiles "
                                   "at the focal point (focused groups), RMSE by Eqs. 33-35, beside "
                                   "the paper's published values when the case is one of its tests. "
                                   "Writes CSVs and rmse.md to OUT (default CASE_DIR/compare).")
    c.add_argument("case_dir", metavar="CASE_DIR")
    c.add_argument("--out", metavar="DIR", help="output directory (default CASE_DIR/compare)")
    c.set_defaults(func=cmd_compare)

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

"""Command line: ``gencase CASE.xml OUTDIR [--set NAME=VALUE ...] [--force]`` and
``gencase inspect CASE.xml [--set ...] [--json]``. Exit 0 on success, 1 on a bad case (message on
stderr), 2 on bad command-line usage."""
from __future__ import annotations

import argparse
import json
import sys
import textwrap
from typing import Optional, Sequence

from gencase import __version__
from gencase.errors import CaseError

DESCRIPTION = """\
Generate a case directory for the wave-current flume engine from a case XML file.

  gencase CASE.xml OUTDIR [--set NAME=VALUE ...] [--force]
      writes OUTDIR/particles.bin, run.conf, case.xml and case.json (and inlet files when the
      case has waves or a current). OUTDIR must not exist unless --force is given.
  gencase inspect CASE.xml [--set NAME=VALUE ...] [--json]
      prints derived quantities (wavelength, kh, particle counts, time-step estimate, ...).

The case format is documented in docs/case-format.md."""

EPILOG_HEAD = """\
--set NAME=VALUE overrides a value of the case after reading it (the same checks apply), e.g.
  --set particles.dp=0.05 --set run.t_end=1.0 --set constants.c0=40
NAME is SECTION.FIELD, the XML element and attribute names. Settable names:
"""
EPILOG_TAIL = """

Exit status: 0 on success, 1 on a bad case or file error (message on stderr), 2 on bad usage."""


def _epilog() -> str:
    from gencase.overrides import settable_names

    lines = []
    for section, names in settable_names().items():
        lines.append(textwrap.fill(", ".join(names), width=98, initial_indent=f"  {section}: ",
                                   subsequent_indent="      "))
    return EPILOG_HEAD + "\n".join(lines) + EPILOG_TAIL


def _generate_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="gencase",
        description=DESCRIPTION,
        epilog=_epilog(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("case", metavar="CASE.xml", help="case file")
    p.add_argument("outdir", metavar="OUTDIR", help="case directory to create")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="override a case value (repeatable; see below)")
    p.add_argument("--force", action="store_true", help="replace OUTDIR if it exists (a case directory)")
    p.add_argument("--version", action="version", version=f"gencase {__version__}")
    return p


def _inspect_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="gencase inspect",
        description="Print the derived quantities of a case (nothing is written).",
        epilog=_epilog(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("case", metavar="CASE.xml", help="case file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="override a case value (repeatable)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    return p


def load(path: str, overrides: Sequence[str]):  # -> tuple[ParsedCase, Resolved]
    """Read, override and check a case."""
    from gencase.overrides import apply_overrides
    from gencase.resolve import resolve
    from gencase.xmlcase import load_case

    case = apply_overrides(load_case(path), list(overrides))
    return case, resolve(case)


def cmd_generate(args: argparse.Namespace) -> int:
    from gencase.casedir import write_case_dir
    from gencase.resolve import numerical_warnings

    case, res = load(args.case, args.overrides)
    out = write_case_dir(case, res, args.outdir, force=args.force)
    for w in numerical_warnings(case):
        print(f"gencase: warning: {w}", file=sys.stderr)
    print(f"gencase: wrote {out} ({res.config.name})")
    return 0


def cmd_inspect(args: argparse.Namespace) -> int:
    case, res = load(args.case, args.overrides)
    from gencase.theory import report  # the theory module's derived quantities (pure functions)

    cfg = res.config
    damping_length = None if res.damping_x0 is None else res.damping_x1 - res.damping_x0
    # the region of interest ends where a damping zone starts (the paper's domain + damping zone)
    domain_length = cfg.geometry.length if res.damping_x0 is None else res.damping_x0
    try:
        info = report.inspect_case(
            cfg.waves, cfg.current, res.still_water_level, cfg.constants.g,
            dp=cfg.particles.dp, domain_length=domain_length, damping_length=damping_length,
            duration=cfg.run.t_end, n_layers=cfg.open_boundary.buffer_layers,
            nu=report.artificial_viscosity_nu(cfg.physics.visc_alpha, res.h, res.c0),
        )
    except ValueError as e:  # theory errors: blocking, critical layer, bad spectrum
        key = "waves" if cfg.waves.kind != "none" else "current"
        raise CaseError(f"waves/current: {e}", case.origin(key)) from None
    from gencase.resolve import numerical_warnings

    info["warnings"] = numerical_warnings(case) + info["warnings"]
    info["case"] = {
        "name": cfg.name, "geometry": cfg.geometry.kind, "length_m": cfg.geometry.length,
        "c0_mps": res.c0, "h_m": res.h, "boundary_layers": res.n_layers,
        "particles_total": res.n_particles_estimate,
        "dt_estimate_s": cfg.physics.cfl * res.h / res.c0,  # acoustic CFL limit, the usual bound
    }
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        c = info["case"]
        print(f"case {c['name']} ({c['geometry']}, L = {c['length_m']:.4g} m): c0 = {c['c0_mps']:.4g} m/s, "
              f"h = {c['h_m']:.4g} m, {c['particles_total']} particles, dt ~ {c['dt_estimate_s']:.3g} s")
        print(report.format_inspect(info))
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point; returns the exit status."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    inspect = bool(args_list) and args_list[0] == "inspect"
    parser = _inspect_parser() if inspect else _generate_parser()
    args = parser.parse_args(args_list[1:] if inspect else args_list)
    try:
        return cmd_inspect(args) if inspect else cmd_generate(args)
    except CaseError as e:
        print(f"gencase: error: {e}", file=sys.stderr)
        return 1
    except NotImplementedError as e:
        print(f"gencase: not implemented: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"gencase: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())

"""Writing a case directory: particles.bin, run.conf, case.xml (the input, verbatim) and case.json
(the full resolved configuration, for postproc), plus the inlet files when waves or a current are set.

The directory is built in a temporary sibling and renamed into place at the end, so a failure leaves
no partial directory; an existing OUTDIR is refused unless ``force``, which swaps it out.
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from gencase import __version__
from gencase.errors import CaseError, Origin
from gencase.geometry import ParticleSet, generate
from gencase.particles_io import Snapshot, write_snapshot
from gencase.resolve import Resolved
from gencase.runconf import PROBES_FILE, format_probes, format_run_conf
from gencase.xmlcase import ParsedCase

PARTICLES_FILE = "particles.bin"
CASE_JSON_FORMAT = "wcf-case 1"


def snapshot_of(ps: ParticleSet, mdbc: bool) -> Snapshot:
    """The particle-file content: all required fields (+ gx, gz with mDBC), ids 0..n-1."""
    import numpy as np

    fields = {
        "id": np.arange(ps.n, dtype=np.uint32),
        "type": ps.type,
        "x": ps.x,
        "z": ps.z,
        "vx": ps.vx,
        "vz": ps.vz,
        "rho": ps.rho,
    }
    if mdbc:
        fields["gx"] = ps.gx
        fields["gz"] = ps.gz
    return Snapshot(fields=fields, time=0.0, step=0)


def _jsonable(obj: Any) -> Any:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _jsonable(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (tuple, list)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def case_json(case: ParsedCase, res: Resolved, ps: ParticleSet, extra_files: list[str]) -> dict[str, Any]:
    """The full resolved configuration (see docs/case-format.md, "case.json")."""
    cfg = res.config
    g = cfg.geometry
    dp = cfg.particles.dp
    xmin, xmax, zmin, zmax = res.domain
    return {
        "format": CASE_JSON_FORMAT,
        "gencase_version": __version__,
        "case_name": cfg.name,
        "source": case.path.name,
        "overrides": list(case.overrides),
        "frame": "engine: bed interface z = 0, still-water level z = depth; theory z = engine z - depth; "
        "x = 0 at the left wall (tank, dambreak) or the inlet interface (flume)",
        "config": _jsonable(cfg),
        "derived": {
            "c0": res.c0,
            "h": res.h,
            "boundary_layers": res.n_layers,
            "still_water_level": res.still_water_level,
            "mass_fluid": res.mass,
            "mass_boundary": res.mass,
            "domain": {"xmin": xmin, "xmax": xmax, "zmin": zmin, "zmax": zmax},
            "rho_min": res.rho_min,
            "rho_max": res.rho_max,
            "inlet_model": res.inlet_model,
            "particles": {
                "total": ps.n,
                "fluid": ps.count(0),
                "boundary": ps.count(1),
                "inlet": ps.count(2),
                "outlet": ps.count(3),
            },
            "packing": ps.packing,
        },
        "flume": {
            "kind": g.kind,
            "length": g.length,
            "depth": res.still_water_level,
            "height": g.height,
            "x_inlet": 0.0 if g.kind == "flume" else None,
            "x_outlet": g.length if g.kind == "flume" else None,
            "buffer_length": res.n_buffer * dp,
            "bed_z": 0.0,
            "damping": None
            if res.damping_x0 is None
            else {
                "x0": res.damping_x0,
                "x1": res.damping_x1,
                "beta": cfg.damping.beta,
                "components": cfg.damping.components,
            },
        },
        "waves": _jsonable(cfg.waves),
        "current": _jsonable(cfg.current),
        "gauges": [_jsonable(gauge) for gauge in cfg.gauges],
        "files": {"particles": PARTICLES_FILE, "run_conf": "run.conf", "case_xml": "case.xml",
                  "sea": extra_files,
                  "probes": PROBES_FILE if cfg.run.probe_dt > 0 else None},
    }


def write_sea_files(res: Resolved, outdir: Path, case: ParsedCase | None = None) -> list[str]:
    """Inlet files for waves and/or a current, from the theory module (gencase.theory.build_field and
    gencase.inlet.write_inlet_files: inlet.dat and current.dat, docs/formats.md sections 4-5).
    Returns the file names written (none without waves and current)."""
    cfg = res.config
    if cfg.waves.kind == "none" and cfg.current.kind == "none":
        return []
    from gencase import inlet
    from gencase.theory import build_field

    ob, dp = cfg.open_boundary, cfg.particles.dp
    key = "waves" if cfg.waves.kind != "none" else "current"
    try:
        field = build_field(cfg.waves, cfg.current, res.still_water_level, cfg.constants.g)
        written = inlet.write_inlet_files(
            outdir,
            field,
            x_sections=inlet.inlet_section_centres(ob.buffer_layers, dp, ob.inlet_sections),
            heights=inlet.model_heights(res.inlet_model, ob.inlet_heights, res.still_water_level, dp),
            t_end=cfg.run.t_end,
            strip_width=res.absorption_strip,  # the absorbing inlet's target (docs/engine.md)
            # an outlet strip ahead of the outlet sees the incident waves: its target is the theory
            outlet_strip_end=(res.outlet_strip_end if res.outlet_strip_end < cfg.geometry.length else None),
        )
    except ValueError as e:  # theory errors (dispersion, blocking, spectrum, inlet) are ValueErrors
        origin = case.origin(key) if case is not None else None
        raise CaseError(f"waves/current: {e}", origin) from None
    return sorted(Path(p).name for p in written.values())


def set_initial_current(res: Resolved, ps: ParticleSet) -> None:
    """The current profile U_c(z) in the whole domain at t = 0 (paper Section 3.1): fluid and buffer
    particles get vx = U_c(z) (engine frame z, held at U_c(d) above the still surface)."""
    cfg = res.config
    if cfg.current.kind == "none":
        return
    from gencase.theory import CurrentProfile

    profile = CurrentProfile.from_spec(cfg.current, res.still_water_level)
    moving = ps.type != 1  # fluid and buffers; boundary particles stay at rest
    z_theory = np.minimum(ps.z[moving] - res.still_water_level, 0.0)
    ps.vx[moving] = np.asarray(profile.U(z_theory), dtype=np.float32)


def _check_outdir(outdir: Path, force: bool) -> None:
    if outdir.exists() or outdir.is_symlink():
        if not force:
            raise CaseError("exists; use --force to replace it", Origin(str(outdir)))
        if outdir.is_symlink() or not outdir.is_dir():
            raise CaseError("exists and is not a directory; refusing to replace it", Origin(str(outdir)))
        if any(outdir.iterdir()) and not (outdir / "run.conf").is_file():
            raise CaseError(
                "exists and does not look like a case directory (no run.conf); refusing to replace it",
                Origin(str(outdir)),
            )
    if not outdir.parent.is_dir():
        raise CaseError("parent directory does not exist", Origin(str(outdir)))


def write_case_dir(case: ParsedCase, res: Resolved, outdir: str | Path, force: bool = False) -> Path:
    """Generate the particles and write the case directory atomically; return its path."""
    out = Path(outdir)
    _check_outdir(out, force)
    ps = generate(res)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    try:
        extra = write_sea_files(res, tmp, case)
        set_initial_current(res, ps)
        write_snapshot(tmp / PARTICLES_FILE, snapshot_of(ps, res.config.physics.boundary == "mdbc"))
        (tmp / "run.conf").write_text(format_run_conf(res, PARTICLES_FILE, tuple(extra)), encoding="utf-8")
        if res.config.run.probe_dt > 0:
            (tmp / PROBES_FILE).write_text(format_probes(res), encoding="utf-8")
        (tmp / "case.xml").write_bytes(case.source)
        doc = case_json(case, res, ps, extra)
        (tmp / "case.json").write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
        os.chmod(tmp, 0o755)
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".old", dir=out.parent))
            os.rename(out, old / "d")
            try:
                os.rename(tmp, out)
            except OSError:
                os.rename(old / "d", out)  # put the previous directory back
                raise
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out

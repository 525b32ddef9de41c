"""The resolved run configuration ``run.conf`` (format ``wcf-run 1``, docs/formats.md section 2).

gencase writes every key explicitly; the engine defaults nothing. :func:`parse_run_conf` is a strict
reader (used by the tests and by anyone who wants to read a case directory back).
"""
from __future__ import annotations

from gencase.resolve import Resolved

#: Every key of formats.md section 2, in the documented order.
KEYS: tuple[str, ...] = (
    "format", "case_name", "particles_file", "gravity", "rho0", "c0", "eos", "tait_gamma", "dp", "h",
    "mass_fluid", "mass_boundary", "visc_alpha", "visc_boundary_factor", "density_diffusion", "delta", "boundary", "mdbc_det_min",
    "mdbc_corrector", "wall_guard", "pressure_reference_top", "pressure_reference_blend", "cfl", "still_water_level", "domain_xmin", "domain_xmax", "domain_zmin", "domain_zmax",
    "rho_min", "rho_max", "t_end", "dt_out", "output_fields", "threads",
    # section 2.1: open boundaries and damping
    "open_boundaries", "inlet_x", "outlet_x", "buffer_layers", "inlet_file", "current_file",
    "outlet_level", "obc_det_min", "inlet_vertical_velocity", "damping", "damping_x0", "damping_x1", "damping_beta",
    "damping_components",
    # absorbing (Flather) open boundaries
    "outlet_absorption", "inlet_absorption", "absorption_strip", "absorption_tau",
    "outlet_strip_end", "outlet_absorption_tau",
    # section 2.2: in-run probes
    "probes_file", "probe_dt",
)


#: The probe list of a case directory (docs/formats.md section 2.2), written when run.probe_dt > 0.
PROBES_FILE = "probes.csv"


def format_probes(res: Resolved) -> str:
    """The text of probes.csv: header ``name,kind,x,z``, one gauge a line (z empty for eta)."""
    lines = ["name,kind,x,z"]
    for g in res.config.gauges:
        z = "" if g.kind == "eta" or g.z is None else _f(g.z)
        lines.append(f"{g.name},{g.kind},{_f(g.x)},{z}")
    return "\n".join(lines) + "\n"


def _f(v: float) -> str:
    """Shortest text that reads back to the same float64."""
    return repr(float(v))


def run_conf_values(res: Resolved, particles_file: str = "particles.bin",
                    sea_files: tuple[str, ...] = ()) -> dict[str, str]:
    """Key -> value text for every key of run.conf. ``sea_files``: the inlet/current files written."""
    cfg = res.config
    con, ph, run = cfg.constants, cfg.physics, cfg.run
    xmin, xmax, zmin, zmax = res.domain
    values = {
        "format": "wcf-run 1",
        "case_name": cfg.name,
        "particles_file": particles_file,
        "gravity": _f(con.g),
        "rho0": _f(con.rho0),
        "c0": _f(res.c0),
        "eos": ph.eos,
        "tait_gamma": _f(ph.tait_gamma),
        "dp": _f(cfg.particles.dp),
        "h": _f(res.h),
        "mass_fluid": _f(res.mass),
        "mass_boundary": _f(res.mass),
        "visc_alpha": _f(ph.visc_alpha),
        "visc_boundary_factor": _f(ph.visc_boundary_factor),
        "density_diffusion": ph.density_diffusion,
        "delta": _f(ph.delta),
        "boundary": ph.boundary,
        "mdbc_det_min": _f(ph.mdbc_det_min),
        "mdbc_corrector": "on" if ph.mdbc_corrector else "off",
        "wall_guard": _f(ph.wall_guard),
        "pressure_reference_top": "none" if res.pressure_reference is None else _f(res.pressure_reference.top),
        "pressure_reference_blend": "none" if res.pressure_reference is None else _f(res.pressure_reference.blend),
        "cfl": _f(ph.cfl),
        "still_water_level": _f(res.still_water_level),
        "domain_xmin": _f(xmin),
        "domain_xmax": _f(xmax),
        "domain_zmin": _f(zmin),
        "domain_zmax": _f(zmax),
        "rho_min": _f(res.rho_min),
        "rho_max": _f(res.rho_max),
        "t_end": _f(run.t_end),
        "dt_out": _f(run.dt_out),
        "output_fields": ",".join(run.output_fields),
        "threads": str(run.threads),
    }
    flume = cfg.geometry.kind == "flume"
    damped = res.damping_x0 is not None
    values.update({
        "open_boundaries": "on" if flume else "off",
        "inlet_x": _f(0.0),
        "outlet_x": _f(cfg.geometry.length if flume else 0.0),
        "buffer_layers": str(cfg.open_boundary.buffer_layers if flume else 0),
        "inlet_file": "inlet.dat" if flume and "inlet.dat" in sea_files else "none",
        "current_file": "current.dat" if flume and "current.dat" in sea_files else "none",
        "outlet_level": _f(res.still_water_level),
        "obc_det_min": _f(ph.mdbc_det_min),
        "inlet_vertical_velocity": cfg.open_boundary.inlet_vertical_velocity,
        "damping": "on" if damped else "off",
        "damping_x0": _f(res.damping_x0 if damped else 0.0),
        "damping_x1": _f(res.damping_x1 if damped else 0.0),
        "damping_beta": _f(cfg.damping.beta),
        "damping_components": cfg.damping.components,
        "outlet_absorption": res.outlet_absorption,
        "inlet_absorption": res.inlet_absorption,
        "absorption_strip": _f(res.absorption_strip),
        "absorption_tau": _f(res.absorption_tau),
        "outlet_strip_end": _f(res.outlet_strip_end),
        "outlet_absorption_tau": _f(res.outlet_absorption_tau),
        "probes_file": PROBES_FILE if run.probe_dt > 0 else "none",
        "probe_dt": _f(run.probe_dt),
    })
    assert tuple(values) == KEYS
    return values


def format_run_conf(res: Resolved, particles_file: str = "particles.bin",
                    sea_files: tuple[str, ...] = ()) -> str:
    """The text of run.conf."""
    lines = [
        "# wcf-run 1: resolved run configuration written by gencase (docs/formats.md section 2).",
        "# Every key is explicit; the engine defaults nothing.",
    ]
    lines += [f"{k} = {v}" for k, v in run_conf_values(res, particles_file, sea_files).items()]
    return "\n".join(lines) + "\n"


def parse_run_conf(text: str, name: str = "run.conf") -> dict[str, str]:
    """Strict reader: key -> raw value; raise ValueError naming file:line:key on a duplicate, an unknown
    key, a line without ``=``, or a missing key."""
    out: dict[str, str] = {}
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if "=" not in line:
            raise ValueError(f"{name}:{lineno}: expected key = value")
        key, value = (s.strip() for s in line.split("=", 1))
        if key not in KEYS:
            raise ValueError(f"{name}:{lineno}: {key}: unknown key")
        if key in out:
            raise ValueError(f"{name}:{lineno}: {key}: duplicate key")
        out[key] = value
    missing = [k for k in KEYS if k not in out]
    if missing:
        raise ValueError(f"{name}: missing keys {', '.join(missing)}")
    return out

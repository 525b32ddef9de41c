"""Derived quantities a coastal engineer checks before running a case (`gencase inspect`).

inspect_case() returns a plain dict (JSON-serialisable); format_inspect() renders it as text.
Characteristic wave: the regular wave (T, H) or the spectral peak (T_p; H = H_s for irregular seas,
H = 2 A_f for focused groups). Thresholds used for the warnings:
  - linear theory: k a > 0.1 (a = H/2) for order-1 waves; Ursell H L^2/d^3 > 26 (~8 pi^2/3, Hedges)
    for any order (beyond Stokes: cnoidal regime); kd < pi/10 shallow water
  - breaking: Miche limit H_b = 0.142 L tanh(kd); warning above 0.8 H_b
  - blocking: absolute group velocity c_g (= U + c_g,r) below 25 % of its no-current value
  - resolution: d/dp not an integer (paper, Altomare et al. 2017), H/dp < 5, L_min/dp < 10
  - irregular: the series repeats after 1/df; warning when the duration exceeds it
  - numerical viscosity (given nu, e.g. the artificial viscosity's alpha h c0 / 8): the amplitude
    each component keeps at mid-domain, exp(-2 nu k^2 x / c_g) (Lamb's decay carried at the group
    velocity); warning when the components' rms keeps less than 0.9 there
Recommended lengths follow the paper: focused groups L_domain = L_damping = 1.1 L_p (Section 4.2);
regular/irregular L_domain = 2 L, L_damping = 1.0 L (the paper's 12 m / 6 m are 2.1-2.7 L and
1.0-1.3 L).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import dispersion
from .currents import CurrentProfile
from .kinematics import build_field
from .spec import CurrentSpec, WaveSpec
from .waves import wavenumbers

FloatArray = NDArray[np.float64]
URSELL_LIMIT = 26.0
KA_LINEAR = 0.1
BREAKING_WARN = 0.8
BLOCKING_WARN = 0.25
VISCOUS_RMS_WARN = 0.9


def group_velocities(omega: FloatArray, k: FloatArray, profile: CurrentProfile, g: float) -> FloatArray:
    """Absolute group velocity d omega/dk: closed form for Eqs. 18/24/25, central difference of the
    Rayleigh dispersion relation (d omega = 1e-5 omega) otherwise."""
    d = profile.depth
    if profile.kind == "none":
        return dispersion.group_velocity(k, omega, d, 0.0, 0.0, g)
    if profile.kind == "uniform":
        return dispersion.group_velocity(k, omega, d, profile.surface_velocity, 0.0, g)
    if profile.kind == "linear":
        us = profile.surface_velocity
        return dispersion.group_velocity(k, omega, d, us, us / d, g)
    h = 1e-5 * omega
    kp = wavenumbers(omega + h, profile, g)
    km = wavenumbers(omega - h, profile, g)
    return 2.0 * h / (kp - km)


def artificial_viscosity_nu(alpha: float, h: float, c0: float) -> float:
    """Shear viscosity of the artificial viscosity in 2-D, alpha h c0 / 8 (Monaghan 1992)."""
    return alpha * h * c0 / 8.0


def viscous_decay_rate(k: ArrayLike, cg: ArrayLike) -> FloatArray:
    """2 k^2 / c_g [1/m per m^2/s]: the spatial decay rate of a linear wave's amplitude per unit
    kinematic viscosity, Lamb's temporal decay 2 nu k^2 carried at the group velocity (the bed's
    boundary layer left out)."""
    return 2.0 * np.asarray(k, dtype=float) ** 2 / np.asarray(cg, dtype=float)


def viscous_kept(k: ArrayLike, cg: ArrayLike, nu: float, x: float) -> FloatArray:
    """Amplitude a linear component keeps after x metres in a fluid of kinematic viscosity nu:
    exp(-nu x 2 k^2 / c_g). docs/validation.md ("Test 2 at dp 0.02, band by band") measures the
    SPH flume against it."""
    return np.exp(-nu * x * viscous_decay_rate(k, cg))


def viscous_summary(f: FloatArray, amplitude: FloatArray, kept: FloatArray, nu: float,
                    x: float) -> dict[str, Any]:
    """What the viscosity leaves of a set of components at x: the rms kept (sqrt(sum a^2 kept^2 /
    sum a^2)) and the lowest frequency that keeps less than half its amplitude (None: none)."""
    a2 = np.asarray(amplitude) ** 2
    half = np.asarray(f)[np.asarray(kept) < 0.5]
    return {"nu_m2ps": nu, "at_x_m": x, "rms_kept": float(np.sqrt(np.sum(a2 * kept**2) / np.sum(a2))),
            "f_half_hz": float(half.min()) if half.size else None}


def _char_wave(wave: WaveSpec) -> tuple[float, float, str]:
    """(period, height, label) of the characteristic wave."""
    if wave.kind == "regular":
        return wave.period, wave.height, "regular: T, H"
    if wave.kind == "irregular":
        return wave.tp, wave.hs, "irregular: T_p, H_s"
    return wave.tp, 2.0 * wave.focus_amplitude, "focused: T_p, H = 2 A_f"


def inspect_case(wave: WaveSpec, current: CurrentSpec, depth: float, g: float = 9.81, *,
                 dp: float | None = None, domain_length: float | None = None,
                 damping_length: float | None = None, duration: float | None = None,
                 n_layers: int = 8, nu: float | None = None) -> dict[str, Any]:
    """The inspect dict: inputs, characteristic wave, recommendations, particles, warnings and every
    component. Raises the theory's errors (blocking, critical layer, bad spectrum) like build_field."""
    field = build_field(wave, current, depth, g)
    prof = field.current
    umin, umax = prof.range()
    out: dict[str, Any] = {
        "depth_m": depth, "g_mps2": g, "wave_kind": wave.kind, "current_kind": prof.kind,
        "current": {"surface_velocity_mps": prof.u_surface, "min_mps": umin, "max_mps": umax,
                    "depth_mean_mps": prof.depth_mean},
    }
    warnings: list[str] = []
    recommended: dict[str, float] = {}
    comps = field.components
    if wave.kind != "none":
        period, height, label = _char_wave(wave)
        om = np.array([2.0 * math.pi / period])
        k = float(wavenumbers(om, prof, g)[0])
        k0 = float(dispersion.k_linear(om, depth, g)[0])
        cg = float(group_velocities(om, np.array([k]), prof, g)[0])
        cg0 = float(dispersion.group_velocity(np.array([k0]), om, depth)[0])
        big_l, big_l0 = 2.0 * math.pi / k, 2.0 * math.pi / k0
        kd = k * depth
        ursell = height * big_l**2 / depth**3
        h_break = 0.142 * big_l * math.tanh(kd)
        ka = k * height / 2.0
        out["characteristic"] = {
            "label": label, "period_s": period, "height_m": height, "k_radpm": k, "L_m": big_l,
            "c_mps": om[0] / k, "cg_mps": cg, "kd": kd, "steepness_H_over_L": height / big_l, "ka": ka,
            "ursell": ursell, "breaking_height_m": h_break, "H_over_H_breaking": height / h_break,
            "L_no_current_m": big_l0, "L_over_L_no_current": big_l / big_l0, "cg_no_current_mps": cg0,
            "regime": "deep" if kd > math.pi else ("shallow" if kd < math.pi / 10 else "intermediate"),
        }
        if wave.order == 1 and ka > KA_LINEAR:
            warnings.append(f"k a = {ka:.3f} > {KA_LINEAR}: beyond the range of linear theory (consider order 2)")
        if ursell > URSELL_LIMIT:
            warnings.append(f"Ursell number {ursell:.1f} > {URSELL_LIMIT}: beyond Stokes theory (cnoidal regime)")
        if kd < math.pi / 10:
            warnings.append(f"kd = {kd:.3f} < pi/10: shallow water, linear/Stokes theory is poor")
        if height > BREAKING_WARN * h_break:
            warnings.append(f"H = {height:.4g} m is {height / h_break:.0%} of the breaking limit {h_break:.4g} m")
        if wave.kind == "focused":
            recommended = {"domain_length_m": 1.1 * big_l, "damping_length_m": 1.1 * big_l}
        else:
            recommended = {"domain_length_m": 2.0 * big_l, "damping_length_m": 1.0 * big_l}
        cg_all = group_velocities(comps.omega, comps.k, prof, g)
        cg0_all = dispersion.group_velocity(dispersion_k0 := np.atleast_1d(
            dispersion.k_linear(comps.omega, depth, g)), comps.omega, depth)
        ratio = cg_all / cg0_all
        if np.any(ratio < BLOCKING_WARN):
            i = int(np.argmin(ratio))
            warnings.append(f"approaching blocking: component f = {comps.f[i]:.4g} Hz has c_g = {cg_all[i]:.3g} m/s, "
                            f"{ratio[i]:.0%} of its no-current value (U + c_g -> 0)")
        if comps.df > 0.0 and duration is not None and duration > 1.0 / comps.df:
            warnings.append(f"duration {duration} s exceeds the repeat period 1/df = {1.0 / comps.df:.4g} s")
        if wave.kind == "focused" and domain_length is not None and not (0.0 <= wave.x_focus <= domain_length):
            warnings.append(f"focus x_f = {wave.x_focus} m lies outside the domain [0, {domain_length}] m")
        if wave.kind == "focused" and duration is not None and not (0.0 <= wave.t_focus <= duration):
            warnings.append(f"focus t_f = {wave.t_focus} s lies outside the run [0, {duration}] s")
        if domain_length is not None and domain_length < 0.95 * recommended["domain_length_m"]:
            warnings.append(f"domain {domain_length} m shorter than the recommended "
                            f"{recommended['domain_length_m']:.3g} m")
        if damping_length is not None and damping_length < 0.95 * recommended["damping_length_m"]:
            warnings.append(f"damping zone {damping_length} m shorter than the recommended "
                            f"{recommended['damping_length_m']:.3g} m")
        if nu is not None and nu > 0.0 and domain_length:
            x_mid = 0.5 * domain_length  # where the paper's gauges are
            visc = viscous_summary(comps.f, comps.amplitude, viscous_kept(comps.k, cg_all, nu, x_mid),
                                   nu, x_mid)
            out["numerical_viscosity"] = visc
            if visc["rms_kept"] < VISCOUS_RMS_WARN:
                warnings.append(
                    f"numerical viscosity nu = {nu:.3g} m^2/s: at mid-domain (x = {x_mid:.3g} m) the "
                    f"components keep {visc['rms_kept']:.0%} of their rms, those above "
                    f"{visc['f_half_hz']:.3g} Hz less than half their amplitude (an estimate: finer dp "
                    f"or lower alpha or c0 keep more)")
        out["components"] = [
            {"f_hz": float(comps.f[i]), "omega_radps": float(comps.omega[i]), "amplitude_m": float(comps.amplitude[i]),
             "phase_rad": float(comps.phase[i]), "k_radpm": float(comps.k[i]), "L_m": float(2 * math.pi / comps.k[i]),
             "c_mps": float(comps.omega[i] / comps.k[i]), "cg_mps": float(cg_all[i]),
             "k_no_current_radpm": float(dispersion_k0[i])}
            for i in range(comps.n)]
        out["n_components"] = comps.n
        out["df_hz"] = comps.df
        if field.n_modes > comps.n:
            out["stokes2_eta2_over_a"] = float(field.mode_eta[-1] / comps.amplitude[0])
    out["recommended"] = recommended
    if dp is not None:
        if not (dp > 0.0):
            raise ValueError(f"dp must be positive, got {dp!r}")
        part: dict[str, float] = {"d_over_dp": depth / dp}
        if abs(depth / dp - round(depth / dp)) > 1e-6:
            warnings.append(f"d/dp = {depth / dp:.3f} is not an integer (recommended by the paper)")
        length = (domain_length or recommended.get("domain_length_m") or 0.0) + (
            damping_length if damping_length is not None else recommended.get("damping_length_m", 0.0))
        if length > 0.0:
            part["fluid_particles"] = float(round(length / dp) * round(depth / dp))
        part["buffer_particles_inlet_and_outlet"] = float(2 * n_layers * round(depth / dp))
        if wave.kind != "none":
            ch = out["characteristic"]
            part["L_over_dp"] = ch["L_m"] / dp
            part["H_over_dp"] = ch["height_m"] / dp
            l_min = float(np.min(2 * math.pi / comps.k))
            part["L_min_over_dp"] = l_min / dp
            if ch["height_m"] / dp < 5.0:
                warnings.append(f"H/dp = {ch['height_m'] / dp:.2f} < 5: the wave height is poorly resolved")
            if l_min / dp < 10.0:
                warnings.append(f"shortest component L = {l_min:.3g} m has only {l_min / dp:.1f} particles per wavelength")
        out["particles"] = part
    out["inputs"] = {"dp_m": dp, "domain_length_m": domain_length, "damping_length_m": damping_length,
                     "duration_s": duration, "n_layers": n_layers}
    out["warnings"] = warnings
    return out


def format_inspect(info: dict[str, Any], components: bool = False) -> str:
    """Human-readable text of an inspect dict (components listed when asked)."""
    lines = [f"depth d = {info['depth_m']:.4g} m, g = {info['g_mps2']:.4g} m/s^2",
             f"wave: {info['wave_kind']}; current: {info['current_kind']} (U_s = "
             f"{info['current']['surface_velocity_mps']:.4g} m/s, range [{info['current']['min_mps']:.4g}, "
             f"{info['current']['max_mps']:.4g}] m/s)"]
    ch = info.get("characteristic")
    if ch:
        lines += [
            f"characteristic wave ({ch['label']}): T = {ch['period_s']:.4g} s, H = {ch['height_m']:.4g} m",
            f"  k = {ch['k_radpm']:.5g} rad/m, L = {ch['L_m']:.4g} m (no current {ch['L_no_current_m']:.4g} m, "
            f"ratio {ch['L_over_L_no_current']:.4f}), kd = {ch['kd']:.4g} ({ch['regime']} water)",
            f"  c = {ch['c_mps']:.4g} m/s, c_g = {ch['cg_mps']:.4g} m/s (no current {ch['cg_no_current_mps']:.4g} m/s)",
            f"  H/L = {ch['steepness_H_over_L']:.4g}, ka = {ch['ka']:.4g}, Ursell = {ch['ursell']:.4g}, "
            f"breaking limit H_b = {ch['breaking_height_m']:.4g} m (H/H_b = {ch['H_over_H_breaking']:.3f})",
            f"  components: {info['n_components']}" + (f", df = {info['df_hz']:.5g} Hz" if info["df_hz"] else ""),
        ]
    rec = info.get("recommended") or {}
    if rec:
        lines.append(f"recommended: domain {rec['domain_length_m']:.3g} m, damping zone {rec['damping_length_m']:.3g} m")
    visc = info.get("numerical_viscosity")
    if visc:
        half = "none" if visc["f_half_hz"] is None else f"{visc['f_half_hz']:.4g} Hz"
        lines.append(f"numerical viscosity: nu = {visc['nu_m2ps']:.3g} m^2/s; at x = {visc['at_x_m']:.4g} m "
                     f"the components keep {visc['rms_kept']:.3f} of their rms; below half amplitude from {half}")
    part = info.get("particles")
    if part:
        lines.append("particles: " + ", ".join(f"{k} = {v:.4g}" for k, v in part.items()))
    if info["warnings"]:
        lines.append("warnings:")
        lines += [f"  - {w}" for w in info["warnings"]]
    else:
        lines.append("warnings: none")
    if components and info.get("components"):
        lines.append("   i      f [Hz]       a [m]   phase [rad]    k [rad/m]       L [m]")
        for i, c in enumerate(info["components"]):
            lines.append(f"{i:4d} {c['f_hz']:11.6f} {c['amplitude_m']:11.4e} {c['phase_rad']:13.6f} "
                         f"{c['k_radpm']:12.6f} {c['L_m']:11.5f}")
    return "\n".join(lines)

"""Surface elevation against theory, frequency band by frequency band, beside the viscous decay.

Reads the eta_series.csv (time, eta, eta_theory) and meta.json that `postproc compare` writes for
a wave case, and over the case's window (meta.json's protocol.eta_window) prints:

1. for each frequency band: the theory's rms in that band [mm], the measured band's rms over the
   theory's (the amplitude kept), their correlation, and what a Newtonian fluid of the SPH's
   numerical viscosity would keep at the gauge: exp(-2 nu k^2 x / c_g) at the band centre (Lamb's
   decay of a linear wave, 2 nu k^2 in time, carried at the group velocity over the distance x
   from the inlet; the bed's boundary layer is left out: it adds ~3 % at the peak of test 2 and
   less above it). nu = alpha h c0 / 8 (the artificial viscosity's shear viscosity in 2-D,
   Monaghan 1992), h from meta.json, alpha and c0 given; and nu_fit / nu, the viscosity that
   would keep what the band kept, over that nu;
2. Eq. 33's RMSE(eta) (RMSE over the max |eta_theory| of the window) with both series low-passed
   at each cut-off: how much of the error sits above it.

--along CASE_DIR GAUGES.csv (a gauge CSV of `postproc gauges CASE_DIR --eta X1 X2 ...`, several
x) instead follows each band down the flume: the complex gain H(x) of the measured band over the
theory's (from their analytic signals), its decay rate per metre (least squares of ln|H| on x)
beside the viscous one 2 nu k^2 / c_g, and the reflection R from fitting H(x) e^{delta x} =
c + r e^{2ikx} (a partially standing wave modulates |H| with period L/2), R = |r/c|.

Both series are band-passed by a 4th-order Butterworth filter (low-passed by a 12th-order one)
run forwards and backwards over the whole record (scipy.signal.sosfiltfilt), before the window
is cut.

  .venv/bin/python scripts/eta_bands.py COMPARE_DIR --alpha 0.01 --c0 109.6 [--out bands.csv]
  .venv/bin/python scripts/eta_bands.py --along CASE_DIR GAUGES.csv --window 12 30 --alpha 0.01 --c0 109.6
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.signal import butter, hilbert, sosfiltfilt

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "gencase")]

from gencase.theory.dispersion import group_velocity, k_linear  # noqa: E402
from gencase.theory.report import artificial_viscosity_nu, viscous_decay_rate  # noqa: E402

# Band edges in units of the peak frequency when the case gives none: the spectrum's default
# band [0.5, 3] f_p (docs/theory.md), split where the viscous decay changes fastest.
BANDS_OVER_FP = (0.5, 0.8, 1.0, 1.2, 1.6, 2.0, 2.4, 3.0)
CUTOFFS_OVER_FP = (3.0, 2.4, 2.0, 1.6)


@dataclass(frozen=True)
class Band:
    f_lo: float
    f_hi: float
    theory_rms: float   # m
    kept: float         # rms(measured band) / rms(theory band)
    corr: float
    viscous_kept: float  # exp(-2 nu k^2 x / c_g) at the band centre
    nu_fit: float        # the nu that would keep `kept` (nan where kept is not in (0.02, 0.98))


def decay_per_nu(f: float, x: float, depth: float, g: float = 9.81) -> float:
    """2 k^2 x / c_g: the log of the amplitude a linear wave of frequency f loses over x metres,
    per unit kinematic viscosity (Lamb's 2 nu k^2 in time, carried at the group velocity)."""
    omega = 2 * np.pi * f
    k = float(k_linear(omega, depth, g))
    return float(x * viscous_decay_rate(k, group_velocity(k, omega, depth)))


def viscous_kept(f: float, x: float, depth: float, nu: float) -> float:
    """Amplitude a linear wave of frequency f keeps after x metres in a fluid of viscosity nu."""
    return float(np.exp(-nu * decay_per_nu(f, x, depth)))


def nu_fit(kept: float, f: float, x: float, depth: float) -> float:
    """The viscosity that keeps the amplitude ratio `kept` after x metres (nan outside (0.02, 0.98))."""
    return float(-np.log(kept) / decay_per_nu(f, x, depth)) if 0.02 < kept < 0.98 else float("nan")


def band_pass(y: np.ndarray, fs: float, lo: float, hi: float) -> np.ndarray:
    sos = butter(4, [lo, hi], btype="band", fs=fs, output="sos")
    return sosfiltfilt(sos, y)


def low_pass(y: np.ndarray, fs: float, fc: float) -> np.ndarray:
    sos = butter(12, fc, btype="low", fs=fs, output="sos")
    return sosfiltfilt(sos, y)


def bands(t: np.ndarray, eta: np.ndarray, theory: np.ndarray, window: tuple[float, float],
          edges: list[float], x: float, depth: float, nu: float) -> list[Band]:
    fs = 1.0 / float(np.median(np.diff(t)))
    m = (t >= window[0]) & (t <= window[1])
    e = eta - eta[m].mean()
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        ef, tf = band_pass(e, fs, lo, hi)[m], band_pass(theory, fs, lo, hi)[m]
        kept, fc = float(np.std(ef) / np.std(tf)), 0.5 * (lo + hi)
        out.append(Band(lo, hi, float(np.std(tf)), kept, float(np.corrcoef(ef, tf)[0, 1]),
                        viscous_kept(fc, x, depth, nu), nu_fit(kept, fc, x, depth)))
    return out


def rmse_below(t: np.ndarray, eta: np.ndarray, theory: np.ndarray, window: tuple[float, float],
               fc: float | None) -> float:
    """Eq. 33 with both series low-passed at fc (None: as measured)."""
    m = (t >= window[0]) & (t <= window[1])
    if fc is not None:
        fs = 1.0 / float(np.median(np.diff(t)))
        eta, theory = low_pass(eta, fs, fc), low_pass(theory, fs, fc)
    return float(np.sqrt(np.mean((eta[m] - theory[m]) ** 2)) / np.max(np.abs(theory[m])))


@dataclass(frozen=True)
class AlongBand:
    f_lo: float
    f_hi: float
    x: np.ndarray        # gauge positions [m]
    gain: np.ndarray     # |H(x)|, measured band over the theory's
    decay: float         # measured decay rate of |H| [1/m]
    viscous_decay: float  # 2 nu k^2 / c_g at the band centre [1/m]
    reflection: float    # R of H(x) e^{decay x} = c + r e^{2ikx}


def along(t: np.ndarray, series: dict[float, np.ndarray], theory, window: tuple[float, float],
          edges: list[float], depth: float, nu: float) -> list[AlongBand]:
    """Each band followed down the flume (module docstring); series: x -> measured eta(t),
    theory(x, t) -> eta."""
    fs = 1.0 / float(np.median(np.diff(t)))
    m = (t >= window[0]) & (t <= window[1])
    xs = np.array(sorted(series))
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        h = []
        for x in xs:
            e = series[x] - series[x][m].mean()
            ea = hilbert(band_pass(e, fs, lo, hi))[m]
            ta = hilbert(band_pass(theory(x, t), fs, lo, hi))[m]
            h.append(np.sum(ea * np.conj(ta)) / np.sum(np.abs(ta) ** 2))
        h = np.array(h)
        fc = 0.5 * (lo + hi)
        k = float(k_linear(2 * np.pi * fc, depth))
        decay = -float(np.polyfit(xs, np.log(np.abs(h)), 1)[0])
        a = np.stack([np.ones_like(xs), np.exp(2j * k * xs)], axis=1).astype(complex)
        (c, r), *_ = np.linalg.lstsq(a, h * np.exp(decay * xs), rcond=None)
        out.append(AlongBand(lo, hi, xs, np.abs(h), decay, nu * decay_per_nu(fc, 1.0, depth),
                             float(abs(r) / abs(c))))
    return out


def gauge_columns(gauges: pd.DataFrame, path: Path) -> dict[float, np.ndarray]:
    cols = {float(c[len("eta:x"):]): gauges[c].to_numpy() for c in gauges.columns if c.startswith("eta:x")}
    if len(cols) < 3:
        raise ValueError(f"{path}: --along needs eta columns at 3 or more x (postproc gauges --eta X ...)")
    return cols


def peak_frequency(case_dir: Path) -> float:
    waves = json.loads((case_dir / "case.json").read_text())["waves"]
    if waves.get("tp", 0) > 0:
        return 1.0 / waves["tp"]
    raise ValueError(f"{case_dir / 'case.json'}: waves has no peak period tp; give --fp")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("compare_dir", type=Path, nargs="?",
                   help="folder with eta_series.csv and meta.json (postproc compare)")
    p.add_argument("--along", type=Path, nargs=2, metavar=("CASE_DIR", "GAUGES_CSV"),
                   help="follow the bands down the flume from a gauge CSV with several x (needs --window)")
    p.add_argument("--alpha", type=float, required=True, help="artificial viscosity alpha of the run")
    p.add_argument("--c0", type=float, required=True, help="speed of sound of the run [m/s]")
    p.add_argument("--fp", type=float, help="peak frequency [Hz] (default: 1/tp of CASE_DIR/case.json)")
    p.add_argument("--case-dir", type=Path, help="case folder for tp (default: COMPARE_DIR)")
    p.add_argument("--window", type=float, nargs=2, metavar=("T0", "T1"),
                   help="time window [s] (default: meta.json's protocol.eta_window)")
    p.add_argument("--out", type=Path, help="also write the band table as CSV")
    a = p.parse_args(argv)
    if a.along:
        return main_along(a, p)
    if a.compare_dir is None:
        p.error("give COMPARE_DIR or --along CASE_DIR GAUGES_CSV")

    meta = json.loads((a.compare_dir / "meta.json").read_text())
    s = pd.read_csv(a.compare_dir / "eta_series.csv")
    fp = a.fp if a.fp else peak_frequency(a.case_dir or a.compare_dir)
    x, depth = float(meta["protocol"]["eta_x"]), float(meta["depth"])
    window = tuple(a.window) if a.window else tuple(meta["protocol"]["eta_window"])
    nu = artificial_viscosity_nu(a.alpha, float(meta["h"]), a.c0)
    t, eta, th = (s[c].to_numpy() for c in ("time", "eta", "eta_theory"))

    rows = bands(t, eta, th, window, [e * fp for e in BANDS_OVER_FP], x, depth, nu)
    print(f"# {meta['case_name']}: x = {x:g} m, window {window[0]:g}-{window[1]:g} s, f_p = {fp:.4g} Hz, "
          f"nu = alpha h c0/8 = {nu:.3g} m^2/s")
    print("f_lo_hz,f_hi_hz,theory_rms_mm,kept,corr,viscous_kept,nu_fit_over_nu")
    for b in rows:
        print(f"{b.f_lo:.3f},{b.f_hi:.3f},{1000 * b.theory_rms:.2f},{b.kept:.3f},{b.corr:.3f},"
              f"{b.viscous_kept:.3f},{b.nu_fit / nu:.2f}")
    if a.out:
        pd.DataFrame([b.__dict__ for b in rows]).to_csv(a.out, index=False)
    print("cutoff_over_fp,rmse_eta")
    print(f"none,{rmse_below(t, eta, th, window, None):.4f}")
    for c in CUTOFFS_OVER_FP:
        print(f"{c:g},{rmse_below(t, eta, th, window, c * fp):.4f}")
    return 0


def main_along(a: argparse.Namespace, p: argparse.ArgumentParser) -> int:
    sys.path[:0] = [str(ROOT / "postproc")]
    from postproc.reference import load_reference

    case_dir, gpath = a.along
    if not a.window:
        p.error("--along needs --window T0 T1")
    doc = json.loads((case_dir / "case.json").read_text())
    depth, h = float(doc["flume"]["depth"]), float(doc["derived"]["h"])
    fp = a.fp if a.fp else peak_frequency(case_dir)
    nu = artificial_viscosity_nu(a.alpha, h, a.c0)
    g = pd.read_csv(gpath)
    ref = load_reference(case_dir)
    rows = along(g["time"].to_numpy(), gauge_columns(g, gpath), ref.eta, tuple(a.window),
                 [e * fp for e in BANDS_OVER_FP], depth, nu)
    print(f"# {doc['case_name']}: window {a.window[0]:g}-{a.window[1]:g} s, f_p = {fp:.4g} Hz, "
          f"nu = alpha h c0/8 = {nu:.3g} m^2/s; gain |H| at x = " + " ".join(f"{x:g}" for x in rows[0].x))
    print("f_lo_hz,f_hi_hz,decay_per_m,viscous_decay_per_m,reflection,gain")
    for b in rows:
        print(f"{b.f_lo:.3f},{b.f_hi:.3f},{b.decay:.4f},{b.viscous_decay:.4f},{b.reflection:.3f},"
              + " ".join(f"{v:.2f}" for v in b.gain))
    return 0


if __name__ == "__main__":
    sys.exit(main())

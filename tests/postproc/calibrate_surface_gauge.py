"""Calibration of the surface-elevation gauge's threshold fraction on disordered still water.

Measures the mean bias of eta (the kernel mass-sum gauge, postproc.gauges) against the true level,
in units of dp, as a function of the fraction f, on
  (1) the still-water lattice with a uniform random jitter of +-eps dp on x and z (true level d: the
      jitter is symmetric, so the expected volume per unit length is unchanged), and
  (2) engine runs of still water (cases/still_water.xml) after the particles have moved; the true level
      is the mass level M / (rho0 L) (total fluid mass over the reference density times the tank length),
      which the interior number density confirms to 0.15 % (printed).
Gauges at 0.3 .. L - 0.3 m (more than 2h from the walls), snapshots t >= T_MIN.

    .venv/bin/python tests/postproc/calibrate_surface_gauge.py RUN_DIR ... \
        --csv docs/data/gauge_calibration.csv --png docs/figures/gauge_calibration.png
    .venv/bin/python tests/postproc/calibrate_surface_gauge.py --wave run/flume/regular_linear_wave

--wave WAVE_DIR: the check on a wave run (mean offset of eta - eta_theory and RMSE by Eq. 33 at
x = 3..8 m over 8-16 s, per fraction).

RUN_DIR: a case directory of ``gencase cases/still_water.xml RUN_DIR`` + ``wcf-engine RUN_DIR``.
Not a test (no test_ prefix): the calibration behind docs/postproc.md; the test is
test_surface_calibration.py.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "postproc"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from postproc import KernelParams, list_snapshots, read_run_conf, read_snapshot  # noqa: E402
from postproc.gauges import FluidCloud, kernel_mass_sum, surface_profiles  # noqa: E402
from postproc_testlib import Tank  # noqa: E402

FRACTIONS = np.round(np.arange(0.40, 0.6001, 0.01), 3)
T_MIN = 1.0


def jittered_cloud(tank: Tank, eps: float, seed: int) -> FluidCloud:
    """The lattice of ``tank`` with x and z each moved by uniform(-eps, eps) dp."""
    x0, z0 = tank.grid()
    rng = np.random.default_rng(seed)
    dx, dz = rng.uniform(-eps, eps, (2, x0.size)) * tank.dp
    x, z = x0 + dx, z0 + dz
    return FluidCloud(x=x, z=z, vx=None, vz=None, rho=None, mass=tank.params.mass_fluid,
                      tree=cKDTree(np.column_stack([x, z])))


def jitter_bias(tank: Tank, eps: float, seeds: int = 4, fractions=FRACTIONS) -> np.ndarray:
    """Mean bias / dp per fraction over gauges at 0.3 .. L - 0.3 m and ``seeds`` jitters."""
    xs = np.linspace(0.3, tank.length - 0.3, 141)
    etas = [surface_profiles(jittered_cloud(tank, eps, s), xs, tank.params, list(fractions))
            for s in range(seeds)]
    return np.nanmean(np.concatenate(etas, axis=1), axis=1) / tank.dp


def engine_bias(case: Path, fractions=FRACTIONS, t_min: float = T_MIN) -> tuple[float, list[dict]]:
    """(dp, rows {t, bias_dp per fraction, interior number density / rho0}) of a still-water run."""
    params = KernelParams.from_conf(read_run_conf(case / "run.conf"))
    length = float(json.loads((case / "case.json").read_text())["flume"]["length"])
    xs = np.linspace(0.3, length - 0.3, 57)
    rows = []
    for path in list_snapshots(case):
        s = read_snapshot(path)
        if s.time < t_min - 1e-9:
            continue
        fluid = s["type"] == 0
        level = fluid.sum() * params.mass_fluid / (params.rho0 * length)   # M / (rho0 L)
        cloud = FluidCloud.from_snapshot(s, params)
        eta = surface_profiles(cloud, xs, params, list(fractions))
        zz = np.linspace(0.2, 0.8, 7) * params.still_water_level
        pts = np.array([(x, z) for x in xs for z in zz])
        rows.append({"t": s.time, "bias_dp": (np.nanmean(eta, axis=1) + params.still_water_level - level)
                     / params.dp, "interior": float(kernel_mass_sum(cloud, pts, params).mean() / params.rho0)})
    return params.dp, rows


def wave_check(case: Path, xs=(3.0, 4.0, 5.0, 6.0, 7.0, 8.0), window=(8.0, 16.0),
               fractions=(0.46, 0.48, 0.50, 0.52, 0.54)) -> list[tuple[float, float, float]]:
    """(fraction, mean offset of eta - theory [dp], mean over gauges of RMSE Eq. 33) of a wave run."""
    from postproc.reference import load_reference
    from postproc.rmse import rmse_eta

    params = KernelParams.from_conf(read_run_conf(case / "run.conf"))
    ref = load_reference(case)
    xq = np.asarray(xs)
    meas, theo = [], []
    for path in list_snapshots(case):
        s = read_snapshot(path)
        if window[0] - 1e-9 <= s.time <= window[1] + 1e-9:
            meas.append(surface_profiles(s, xq, params, list(fractions)))
            theo.append(ref.eta(xq, s.time))
    m, t = np.array(meas), np.array(theo)          # (T, F, X), (T, X)
    return [(f, float((m[:, i] - t).mean() / params.dp),
             float(np.mean([rmse_eta(m[:, i, j], t[:, j]) for j in range(xq.size)])))
            for i, f in enumerate(fractions)]


def zero_crossing(fractions: np.ndarray, bias: np.ndarray) -> float:
    """The fraction where the (decreasing) bias curve crosses zero, by linear interpolation."""
    k = int(np.flatnonzero(np.diff(np.sign(bias)) != 0)[0])
    f0, f1, b0, b1 = fractions[k], fractions[k + 1], bias[k], bias[k + 1]
    return float(f0 + (f1 - f0) * b0 / (b0 - b1))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="*", type=Path, help="engine still-water case directories")
    ap.add_argument("--csv", type=Path)
    ap.add_argument("--png", type=Path)
    ap.add_argument("--wave", type=Path, help="a wave run to check the fractions on (see above)")
    a = ap.parse_args(argv)
    if a.wave:
        for f, off, r in wave_check(a.wave):
            print(f"wave {a.wave}: f = {f:.2f}: mean offset {off:+.3f} dp, RMSE(eta) Eq. 33 {r:.4f}")
        return 0
    curves: list[tuple[str, np.ndarray, np.ndarray | None]] = []
    csv = ["source,dp,eps_or_t,fraction,bias_dp"]
    tank = Tank()
    for eps in (0.0, 0.1, 0.2, 0.3):
        b = jitter_bias(tank, eps)
        curves.append((f"lattice, jitter ±{eps:g} dp", b, None))
        csv += [f"jitter,{tank.dp},{eps},{f},{v:.5f}" for f, v in zip(FRACTIONS, b)]
        print(f"lattice jitter ±{eps:g} dp: bias(f=0.5) = {b[FRACTIONS == 0.5][0]:+.4f} dp, "
              f"unbiased at f = {zero_crossing(FRACTIONS, b):.4f}")
    for run in a.runs:
        dp, rows = engine_bias(run)
        allb = np.array([r["bias_dp"] for r in rows])
        mean, std = allb.mean(axis=0), allb.std(axis=0)
        curves.append((f"engine still water, dp = {dp:g} m, t = {rows[0]['t']:.3g}-{rows[-1]['t']:.3g} s",
                       mean, std))
        for r in rows:
            csv += [f"engine,{dp},{r['t']:.4f},{f},{v:.5f}" for f, v in zip(FRACTIONS, r["bias_dp"])]
        f05 = allb[:, FRACTIONS == 0.5][:, 0]
        print(f"engine {run} (dp {dp:g}, {len(rows)} snapshots t >= {T_MIN:g} s): bias(f=0.5) = "
              f"{f05.mean():+.4f} dp (range {f05.min():+.4f} .. {f05.max():+.4f}); unbiased at f = "
              f"{zero_crossing(FRACTIONS, mean):.4f}; bias(f=0.52) = {mean[FRACTIONS == 0.52][0]:+.4f} dp; "
              f"interior number density {min(r['interior'] for r in rows):.4f}-"
              f"{max(r['interior'] for r in rows):.4f} rho0/m")
    if a.csv:
        a.csv.parent.mkdir(parents=True, exist_ok=True)
        a.csv.write_text("\n".join(csv) + "\n", encoding="utf-8")
    if a.png:
        from matplotlib.figure import Figure
        fig = Figure(figsize=(7, 4.5))
        ax = fig.subplots()
        for k, (label, b, sd) in enumerate(curves):
            if sd is None:
                ax.plot(FRACTIONS, b, "--", color=f"C{k}", lw=1, label=label)
            else:
                ax.errorbar(FRACTIONS, b, yerr=sd, color=f"C{k}", lw=1.6, capsize=2, label=label)
        ax.axhline(0, color="k", lw=0.8)
        ax.set(xlabel="threshold fraction f (surface where Σ m W < f ρ0)", ylabel="mean bias of η [dp]",
               title="Surface gauge on still water: bias against the true level")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        a.png.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(a.png, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())

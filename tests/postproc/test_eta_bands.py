"""scripts/eta_bands.py: band ratios recover known per-band gains, the viscous decay is Lamb's, and
the low-passed RMSE leaves out what lies above the cut-off."""
from __future__ import annotations

import json

import numpy as np
import pytest

from postproc_testlib import load_script  # noqa: E402

B = load_script("eta_bands")

# Three components, one in each of the bands [0.4, 0.55], [0.55, 0.8], [0.8, 1.1] Hz.
FREQS = (0.47, 0.66, 0.93)
AMPS = (0.03, 0.02, 0.01)


def series(gains, t):
    return sum(g * a * np.cos(2 * np.pi * f * t + 0.3 * i)
               for i, (g, a, f) in enumerate(zip(gains, AMPS, FREQS)))


def test_band_ratios_recover_the_gain_of_each_band():
    t = np.arange(0.0, 120.0, 0.05)
    gains = (0.9, 0.6, 0.2)
    rows = B.bands(t, series(gains, t), series((1, 1, 1), t), (20.0, 100.0), [0.4, 0.55, 0.8, 1.1],
                   x=6.0, depth=1.5, nu=0.005)
    for row, g in zip(rows, gains):
        assert row.kept == pytest.approx(g, rel=0.03)
        assert row.corr > 0.99


def test_viscous_decay_is_lambs_and_nu_fit_inverts_it():
    # deep water (k d >> 1): k = omega^2 / g, c_g = g / (2 omega): ln kept = -2 nu k^2 x / c_g
    f, x, nu, g = 1.2, 6.0, 0.004, 9.81
    om = 2 * np.pi * f
    k = om * om / g
    expected = np.exp(-2 * nu * k * k * x / (g / (2 * om)))
    assert B.viscous_kept(f, x, depth=20.0, nu=nu) == pytest.approx(expected, rel=1e-6)
    assert B.nu_fit(expected, f, x, depth=20.0) == pytest.approx(nu, rel=1e-6)
    assert np.isnan(B.nu_fit(1.0, f, x, depth=20.0))  # nothing lost: no viscosity to fit


def test_low_passed_rmse_leaves_out_the_band_above_the_cutoff():
    t = np.arange(0.0, 120.0, 0.05)
    theory = series((1, 1, 1), t)
    eta = series((1, 1, 0), t)  # the short component lost
    w = (20.0, 100.0)
    assert B.rmse_below(t, eta, theory, w, None) > 0.1
    assert B.rmse_below(t, eta, theory, w, 0.8) < 0.01


def test_the_cli_reads_a_compare_folder(tmp_path, capsys):
    t = np.arange(0.0, 60.0, 0.05)
    import pandas as pd
    pd.DataFrame({"time": t, "eta": series((0.9, 0.6, 0.2), t), "eta_theory": series((1, 1, 1), t)}
                 ).to_csv(tmp_path / "eta_series.csv", index=False)
    (tmp_path / "meta.json").write_text(json.dumps(
        {"case_name": "synthetic", "h": 0.0424, "depth": 1.5,
         "protocol": {"eta_x": 6.0, "eta_window": [10.0, 50.0]}}))
    assert B.main([str(tmp_path), "--alpha", "0.01", "--c0", "109.6", "--fp", "0.5",
                   "--out", str(tmp_path / "bands.csv")]) == 0
    out = capsys.readouterr().out
    assert "nu = alpha h c0/8 = 0.00581" in out
    table = pd.read_csv(tmp_path / "bands.csv")
    assert len(table) == len(B.BANDS_OVER_FP) - 1
    assert set(table.columns) >= {"f_lo", "f_hi", "kept", "viscous_kept", "nu_fit"}


def test_along_recovers_the_decay_and_the_reflection_of_a_partially_standing_wave():
    from gencase.theory.dispersion import k_linear
    f, depth, decay, refl = 0.45, 1.5, 0.03, 0.2
    om = 2 * np.pi * f
    k = float(k_linear(om, depth))
    t = np.arange(0.0, 80.0, 0.05)
    xs = np.arange(0.5, 12.0, 0.5)

    def theory(x, tt):
        return 0.02 * np.cos(k * x - om * tt)

    measured = {float(x): np.exp(-decay * x) * (theory(x, t) + refl * 0.02 * np.cos(-k * x - om * t + 0.7))
                for x in xs}
    (row,) = B.along(t, measured, theory, (20.0, 70.0), [0.4, 0.5], depth, nu=0.001)
    assert row.decay == pytest.approx(decay, abs=0.004)
    assert row.reflection == pytest.approx(refl, abs=0.03)
    assert row.viscous_decay == pytest.approx(0.001 * B.decay_per_nu(f, 1.0, depth))
    # a progressive wave: no reflection
    plain = {float(x): np.exp(-decay * x) * theory(x, t) for x in xs}
    assert B.along(t, plain, theory, (20.0, 70.0), [0.4, 0.5], depth, nu=0.001)[0].reflection < 0.01

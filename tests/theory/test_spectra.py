"""Spectra, discretisation, Eq. 19 normalisation, Eq. 21 and random phases."""
import math

import numpy as np
import pytest

from gencase.theory import spectra
from gencase.theory.spec import WaveSpec


def test_irregular_normalisation_4_sqrt_m0_is_hs():
    w = WaveSpec(kind="irregular", hs=0.1, tp=2.0)
    f, df, s = spectra.discretise(w)
    a = spectra.irregular_amplitudes(s, df, w.hs)
    assert 4 * math.sqrt(np.sum(a**2) / 2) == pytest.approx(0.1, rel=1e-12)
    assert f.size == w.n_components and df == pytest.approx((3.0 - 0.5) / 2.0 / 100)
    assert f[0] == pytest.approx(0.25 + df / 2) and f[-1] == pytest.approx(1.5 - df / 2)


def test_focused_amplitudes_sum_to_af():
    w = WaveSpec(kind="focused", focus_amplitude=0.05, tp=3.0)
    f, df, s = spectra.discretise(w)
    a = spectra.focused_amplitudes(s, df, 0.05)
    assert np.sum(a) == pytest.approx(0.05, rel=1e-13)
    assert f[np.argmax(a)] == pytest.approx(1 / 3.0, abs=df)  # the peak component carries most


def test_jonswap_gamma_one_is_pm_and_peak_enhancement():
    f = np.linspace(0.1, 2.0, 500)
    assert np.allclose(spectra.spectrum_shape(f, 0.5, "jonswap", 1.0), spectra.spectrum_shape(f, 0.5, "pm"))
    ratio = spectra.spectrum_shape(np.array([0.5]), 0.5, "jonswap", 3.3) / spectra.spectrum_shape(np.array([0.5]), 0.5, "pm")
    assert ratio[0] == pytest.approx(3.3, rel=1e-12)
    fine = np.linspace(0.3, 1.0, 70001)
    assert fine[np.argmax(spectra.spectrum_shape(fine, 0.5, "pm"))] == pytest.approx(0.5, abs=1e-4)


def test_seed_reproducibility():
    a = spectra.random_phases(100, 7)
    assert np.array_equal(a, spectra.random_phases(100, 7))
    assert not np.allclose(a, spectra.random_phases(100, 8))
    assert np.all((a >= 0) & (a < 2 * math.pi))


def test_no_components_in_band_is_an_error():
    w = WaveSpec(kind="irregular", hs=0.1, tp=2.0, f_min_over_fp=0.05, f_max_over_fp=0.2)
    with pytest.raises(spectra.SpectrumError, match="no spectral energy"):
        spectra.discretise(w)


@pytest.mark.parametrize("kw,match", [({"tp": 0.0}, "peak period"), ({"n_components": 0}, "n_components"),
                                      ({"f_min_over_fp": 2.0, "f_max_over_fp": 1.0}, "band"),
                                      ({"gamma": 0.5}, "gamma"), ({"spectrum": "bretschneider"}, "unknown")])
def test_bad_spectrum_specs(kw, match):
    base = dict(kind="irregular", hs=0.1, tp=2.0)
    base.update(kw)
    with pytest.raises(spectra.SpectrumError, match=match):
        spectra.discretise(WaveSpec(**base))

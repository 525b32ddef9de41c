"""scripts/eta_phase.py: the shift and amplitude fit recovers a known lead, ratio and offset."""
from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("wcf_eta_phase", ROOT / "scripts" / "eta_phase.py")
E = importlib.util.module_from_spec(spec)
sys.modules["wcf_eta_phase"] = E
spec.loader.exec_module(E)


def theory(t):
    return 0.05 * np.sin(np.pi * t) + 0.01 * np.cos(2 * np.pi * t)  # a Stokes-like pair, T = 2 s


@pytest.mark.parametrize("lead, amp", [(0.0675, 0.89), (-0.04, 1.1), (0.0, 1.0)])
def test_fit_recovers_lead_and_amplitude(lead, amp):
    t = np.arange(7.5, 15.0, 0.05)
    eta = amp * theory(t + lead) + 0.002  # early by `lead`, scaled, raised 2 mm
    s, a, left = E.fit(t, eta, theory)
    assert s == pytest.approx(lead, abs=0.0013)  # the 2.5-ms grid
    assert a == pytest.approx(amp, rel=0.01)
    assert left < 0.01


def test_a_wave_that_is_not_the_theory_leaves_a_residual():
    t = np.arange(7.5, 15.0, 0.05)
    s, a, left = E.fit(t, 0.05 * np.sin(1.3 * np.pi * t), theory)  # another period
    assert left > 0.3

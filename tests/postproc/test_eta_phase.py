"""scripts/eta_phase.py: the shift and amplitude fit recovers a known lead, ratio and offset."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
from postproc_testlib import load_script  # noqa: E402

E = load_script("eta_phase")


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


def _case(tmp_path, waves, current=None):
    import json
    doc = {"flume": {"depth": 0.66}, "config": {"constants": {"g": 9.81}}, "waves": waves,
           "current": current or {"kind": "none"}}
    (tmp_path / "case.json").write_text(json.dumps(doc))
    return tmp_path


def test_the_stream_function_target_is_timed_at_the_inlet_and_runs_ahead_downstream(tmp_path):
    sys.path[:0] = [str(ROOT / "postproc"), str(ROOT / "gencase")]
    from postproc.reference import load_reference
    case = _case(tmp_path, {"kind": "regular", "order": 2, "height": 0.15, "period": 2.0, "phase": 0.7})
    sf = E.stream_function_target(case)
    ref = load_reference(case)
    t = np.arange(7.5, 15.0, 0.01)
    s0, a0, _ = E.fit(t, sf(0.0, t), lambda tt: ref.eta(0.0, tt))
    assert abs(s0) <= 0.0025 and a0 == pytest.approx(1.0, abs=0.03)
    # 1.9 % faster (tests/theory/test_stream_function.py): 6 m at 2.1 m/s is 0.054 s earlier
    s6, _, _ = E.fit(t, sf(6.0, t), lambda tt: ref.eta(6.0, tt))
    assert 0.045 <= s6 <= 0.0625


def test_the_stream_function_target_refuses_an_irregular_sea(tmp_path):
    case = _case(tmp_path, {"kind": "irregular", "hs": 0.1, "tp": 2.0})
    with pytest.raises(ValueError, match="needs a regular wave without current"):
        E.stream_function_target(case)

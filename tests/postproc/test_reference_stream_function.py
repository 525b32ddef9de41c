"""postproc.reference.stream_function_eta: the nonlinear target of a regular wave, timed to the case."""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path[:0] = [str(ROOT / "postproc"), str(ROOT / "gencase")]

from gencase.theory.stream_function import solve_stream_function  # noqa: E402
from postproc.reference import load_reference, stream_function_eta  # noqa: E402


def case(tmp_path: Path, waves: dict, current: dict | None = None) -> Path:
    doc = {"flume": {"depth": 0.66}, "config": {"constants": {"g": 9.81}}, "waves": waves,
           "current": current or {"kind": "none"}}
    (tmp_path / "case.json").write_text(json.dumps(doc))
    return tmp_path


def test_crest_at_the_case_theory_crest_at_the_inlet(tmp_path):
    ph = 1.1
    c = case(tmp_path, {"kind": "regular", "order": 2, "height": 0.15, "period": 2.0, "phase": ph})
    eta = stream_function_eta(c)
    sf = solve_stream_function(0.15, 2.0, 0.66)
    t_crest = ph / math.pi  # theta = -omega t + phase = 0 at x = 0, omega = pi
    assert float(eta(0.0, t_crest)) == pytest.approx(float(sf.eta(0.0, 0.0)), abs=1e-12)
    ref = load_reference(c)
    t = np.linspace(t_crest - 1, t_crest + 1, 4001)
    assert t[np.argmax(ref.eta(0.0, t))] == pytest.approx(t_crest, abs=1e-3)  # the same crest
    assert np.ptp(eta(0.0, t)) == pytest.approx(0.15, rel=1e-6)


@pytest.mark.parametrize("waves,current", [
    ({"kind": "irregular", "hs": 0.1, "tp": 2.0}, None),
    ({"kind": "focused", "focus_amplitude": 0.05, "tp": 3.0, "x_focus": 5.5, "t_focus": 16.0}, None),
    ({"kind": "regular", "height": 0.1, "period": 2.0}, {"kind": "uniform", "surface_velocity": 0.1}),
])
def test_no_target_for_other_seas_or_a_current(tmp_path, waves, current):
    assert stream_function_eta(case(tmp_path, waves, current)) is None

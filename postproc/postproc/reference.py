"""The theoretical reference of a case: the wave-current field that gencase imposed at its inlet.

Built from the case directory's case.json (written by gencase: wave and current specifications,
depth, g) with the same theory module (gencase.theory), so that the comparison and the inlet series
can never disagree on the theory. Converts between the engine frame (bed at z = 0) and the theory
frame (z = engine z - d).
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class CaseReference:
    """Theory at engine-frame coordinates for one case."""

    field: object  # gencase.theory.WaveField
    depth: float

    def eta(self, x: ArrayLike, t: ArrayLike) -> np.ndarray:
        return np.asarray(self.field.eta(x, t), dtype=float)

    def u(self, x: ArrayLike, z_engine: ArrayLike, t: ArrayLike) -> np.ndarray:
        """Total horizontal velocity (current + waves) at engine-frame height z."""
        return np.asarray(self.field.u(x, np.asarray(z_engine) - self.depth, t), dtype=float)

    def w(self, x: ArrayLike, z_engine: ArrayLike, t: ArrayLike) -> np.ndarray:
        return np.asarray(self.field.w(x, np.asarray(z_engine) - self.depth, t), dtype=float)


def load_reference(case_dir: str | os.PathLike[str]) -> CaseReference:
    """The theory of a case directory (needs gencase importable: postproc depends on it for this)."""
    from gencase.theory import CurrentSpec, WaveSpec, build_field

    path = Path(case_dir) / "case.json"
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ValueError(f"{path}: cannot read the case description: {e.strerror}") from None
    try:
        depth = float(doc["flume"]["depth"])
        g = float(doc["config"]["constants"]["g"])
        wave = WaveSpec(**doc["waves"])
        cur = dict(doc["current"])
        cur["table_z"], cur["table_u"] = tuple(cur.get("table_z", ())), tuple(cur.get("table_u", ()))
        current = CurrentSpec(**cur)
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"{path}: not a wave/current case description ({e})") from None
    return CaseReference(field=build_field(wave, current, depth, g), depth=depth)


def stream_function_eta(case_dir: str | os.PathLike[str]):
    """eta(x, t) [m] of the fully nonlinear steady wave (gencase.theory.stream_function) with the
    height, period and phase of the case's regular wave, or None when the case is not a regular
    wave without current. The crest is where the case theory's is at x = 0 (theta = k x - omega t
    + phase = 0 at the inlet); downstream it runs ahead of a second-order target by its amplitude
    dispersion (docs/theory.md)."""
    from gencase.theory.stream_function import solve_stream_function

    path = Path(case_dir) / "case.json"
    doc = json.loads(path.read_text(encoding="utf-8"))
    wave, cur = doc.get("waves") or {}, doc.get("current") or {}
    if wave.get("kind") != "regular" or cur.get("kind", "none") != "none":
        return None
    period = float(wave["period"])
    sf = solve_stream_function(float(wave["height"]), period, float(doc["flume"]["depth"]),
                               float(doc["config"]["constants"]["g"]))
    shift = float(wave.get("phase", 0.0)) * period / (2.0 * np.pi)
    return lambda x, t: sf.eta(x, np.asarray(t, dtype=float) - shift)

"""Where the engine's hydrostatic pressure reference ends (engine/src/physics/hydrostatic_reference.h).

The engine takes the still water's hydrostatic pressure out of Eq. (5)'s pair sum below a level
``top`` and adds its exact gradient back; above ``top`` the reference is 0, joined to it by a
quadratic over ``blend`` (docs/engine.md, "Equations"). ``top`` must lie
at least a kernel support (2h) below the lowest trough, so that no particle whose kernel reaches
the free surface sees the reference. This module decides it, once, from the case:

  trough bound a   regular: H/2; focused: A_f; irregular: Hs (about the trough of the largest wave
                   of a record, H_max/2 with H_max ~ 2 Hs); none: 0
  top              d - TROUGH_MARGIN a - 2h   (engine frame, bed at z = 0)
  blend            2h

``surface`` carries it through the still surface instead: top = d + h (half the join above d), so that
P_ref = rho0 g (d - z) below d - h and the top rows are referenced too. Only a current without waves
allows it (a trough would leave P_ref above the water). Measured on tests 5a and 5b at dp 0.02
(docs/validation.md §4, bullet "The top row, measured"): with gencase's end the top rows, unreferenced,
lock into one block once neighbouring rows have slid half a spacing (-9 % of U_s at the top row); carried
through the surface they do not, and with alpha 0.001 both cases are within Fig. 15's 3 % everywhere over
the paper's 32 s (bullet "The paper's 32 s, measured"). Tests 6a and 6b (the 1/3 power law) use it too,
with alpha 0.0025 and a partial-slip bed (visc_boundary_factor 0.1; bullet "The power law's bed row,
measured"). Tests 4a and 4b (uniform) set ``on``: measured better at dp 0.02, worse at dp 0.1.

``auto`` (the default) turns it on for a flume with a sheared current (linear, power law, table), the
scene it was made for and measured on (docs/validation.md §4, "The hydrostatic pressure reference":
tests 5a, 9, 11, 12); off for a uniform current (measured worse next to the bed at dp 0.1 over a
free-slip bed: +3.9 % against +0.2 % of U at x = 5.5 m), for waves alone (not measured at dp 0.02 yet),
and for a tank or dam break, whose water need not stay near its initial level. ``on`` forces it
wherever ``top`` is high enough: it is off where ``top`` would come lower than MIN_TOP_H h above the
bed (very large waves in shallow water: nothing left to gain).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from gencase.theory.spec import CurrentSpec, WaveSpec

#: Troughs can come deeper than the linear bound (nonlinearity, a focused group's neighbours).
TROUGH_MARGIN = 1.5
#: The join's height and the clearance under the trough, in units of h.
BLEND_H = 2.0
CLEARANCE_H = 2.0
#: Below this height of ``top`` above the bed [h] the reference is not worth having.
MIN_TOP_H = 4.0
#: The currents ``auto`` turns it on for.
SHEARED_CURRENTS = ("linear", "power", "table")


@dataclass(frozen=True)
class PressureReference:
    """The engine's run.conf pressure_reference_top / _blend (engine frame)."""

    top: float  # [m] above the bed
    blend: float  # [m]


def trough_bound(wave: WaveSpec) -> float:
    """An upper bound of the depth of the deepest trough below the still level [m] (module docstring)."""
    if wave.kind == "regular":
        return 0.5 * wave.height
    if wave.kind == "focused":
        return abs(wave.focus_amplitude)
    if wave.kind == "irregular":
        return wave.hs
    return 0.0


def reference_for(mode: str, geometry_kind: str, depth: float, h: float, wave: WaveSpec,
                  current: CurrentSpec) -> Optional[PressureReference]:
    """The reference of a case (``mode``: auto, on, off, surface), or None where it is off; ValueError for
    ``surface`` with waves."""
    if mode == "off":
        return None
    if mode == "surface":
        if wave.kind != "none":
            raise ValueError(f'pressure_reference="surface" carries the reference through the still surface, '
                             f'which only a current without waves allows; this case has {wave.kind} waves '
                             f'(use "on" or "auto")')
        return PressureReference(top=depth + 0.5 * BLEND_H * h, blend=BLEND_H * h)
    if mode == "auto" and not (geometry_kind == "flume" and current.kind in SHEARED_CURRENTS):
        return None
    top = depth - TROUGH_MARGIN * trough_bound(wave) - CLEARANCE_H * h
    if top < MIN_TOP_H * h:
        return None
    return PressureReference(top=top, blend=BLEND_H * h)

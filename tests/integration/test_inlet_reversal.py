"""Regression: the inlet open boundary under strongly reversing flow (docs/stability.md, "Found by
the soak: waves with flow reversal at the inlet").

A short flume (6 m, damping over 3-6 m on vz, beta = 300) with a regular linear wave of
H = 0.15 m, T = 2 s, d = 0.66 m on a following uniform current of 0.1 m/s; dp = 0.06 m,
c0 = 40 m/s, 10 s. The orbital velocity at the inlet (0.33 m/s at the surface, 0.22 m/s at the
bed) exceeds the current, so the flow at the inlet interface reverses over the whole depth for
about 0.7 s of every period. Before the fix (buffer rows sheared by the per-section velocity,
fluid that entered the buffer piled onto its lattice) this case failed at t = 9.1 s with exit 3
(density out of range at the interface), after the particle spacing next to the interface had
collapsed (53 % of the particles there closer than dp/2 to a neighbour at t = 9 s, 31 % at 7.9 s),
fluid had gone through the bed at the inlet corner (z down to -1.1 dp) and reached 2.7 m/s near
the inlet. After it: 4.4 % at most, no fluid below -0.26 dp (the first boundary layer is at
-dp/2), 0.6 m/s at most (measured over 10 s; 7.5 %, -0.26 dp and 1.0 m/s over 35 s).

Asserted, each with its tolerance (physical quantities from the engine's own outputs):
- the run reaches t_end (exit 0);
- particle spacing next to the interface (fluid and inlet-buffer particles with
  -8 dp < x < 4 dp): the share closer than dp/2 to another stays below 15 % in every snapshot;
- nothing goes through the bed: every fluid particle stays above z = -dp/2 (the first layer of
  bed particles);
- the buffer population (active inlet + outlet + inactive) stays within 10 % of its start and the
  fluid count within 5 %;
- fluid speed within 1 m of the inlet below 1.5 m/s (the theory's largest velocity there is
  0.43 m/s).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.spatial import cKDTree

from postproc.snapshot import list_snapshots, read_snapshot

from integration_lib import gencase, run_engine

DP = 0.06
T_END = 10.0
CASE_XML = f"""<?xml version="1.0" encoding="UTF-8"?>
<case name="inlet_reversal" version="1">
  <description>Short flume: regular wave H 0.15 m on a 0.1 m/s current, flow reversing at the inlet.</description>
  <constants g="9.81" rho0="1000" c0_coef="10"/>
  <particles dp="{DP}"/>
  <physics eos="morris" boundary="mdbc"/>
  <geometry kind="flume" length="6" depth="0.66" height="1.32"/>
  <waves kind="regular" order="1" height="0.15" period="2"/>
  <current kind="uniform" surface_velocity="0.1"/>
  <open_boundary buffer_layers="8" inlet_heights="3" inlet_sections="3"/>
  <damping x0="3" x1="6" beta="300" components="z"/>
  <run t_end="{T_END}" dt_out="0.25"/>
  <gauges>
    <gauge name="eta_x2" x="2" kind="eta"/>
  </gauges>
</case>
"""
CLOSE_SHARE_BOUND = 0.15
BED_BOUND = -0.5 * DP
BUFFER_BOUND = 0.10
FLUID_BOUND = 0.05
SPEED_BOUND = 1.5


@pytest.fixture(scope="module")
def case(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("inlet_reversal")
    xml = root / "inlet_reversal.xml"
    xml.write_text(CASE_XML)
    out = gencase(xml, root / "case", "constants.c0=40")
    run_engine(out)
    return out


def test_run_reaches_the_end(case: Path) -> None:
    log = pd.read_csv(case / "out" / "log.csv")
    assert log["time"].iloc[-1] == pytest.approx(T_END, abs=1e-3)


def test_spacing_next_to_the_interface_does_not_collapse(case: Path) -> None:
    shares = []
    for p in list_snapshots(case):
        s = read_snapshot(p)
        t, x = s["type"], s["x"]
        near = ((t == 0) | (t == 2)) & (x > -8 * DP) & (x < 4 * DP)
        pts = np.c_[x[near], s["z"][near]]
        d, _ = cKDTree(pts).query(pts, k=2)
        shares.append((s.time, float(np.mean(d[:, 1] < 0.5 * DP))))
    worst = max(shares, key=lambda v: v[1])
    assert worst[1] < CLOSE_SHARE_BOUND, f"share closer than dp/2 = {worst[1]:.3f} at t = {worst[0]:.2f} s"


def test_no_fluid_through_the_bed_and_no_jet(case: Path) -> None:
    for p in list_snapshots(case):
        s = read_snapshot(p)
        fluid = s["type"] == 0
        zmin = s["z"][fluid].min()
        assert zmin > BED_BOUND, f"fluid at z = {zmin:.4f} m (below -dp/2) at t = {s.time:.2f} s"
        m = fluid & (s["x"] < 1.0)
        speed = np.hypot(s["vx"][m], s["vz"][m]).max()
        assert speed < SPEED_BOUND, f"fluid speed {speed:.2f} m/s near the inlet at t = {s.time:.2f} s"


def test_buffer_and_fluid_populations_bounded(case: Path) -> None:
    log = pd.read_csv(case / "out" / "log.csv")
    buffers = log["n_inlet"] + log["n_outlet"] + log["n_inactive"]
    dev = (buffers - buffers.iloc[0]).abs().max() / buffers.iloc[0]
    assert dev < BUFFER_BOUND, log[["time", "n_inlet", "n_outlet", "n_inactive"]].to_string()
    fdev = (log["n_fluid"] - log["n_fluid"].iloc[0]).abs().max() / log["n_fluid"].iloc[0]
    assert fdev < FLUID_BOUND, log[["time", "n_fluid"]].to_string()

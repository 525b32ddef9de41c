"""open_boundary.inlet_model: 1/3/5 heights and "exact" (a dense piecewise-linear table), against
closed forms: the heights, the reconstruction error of piecewise-linear interpolation, the values
written to inlet.dat against the theory, and the engine's 32-height limit."""
from __future__ import annotations

import math

import numpy as np
import pytest

from gencase_testlib import MINIMAL
from gencase import inlet
from gencase.inlet import read_inlet

FLUME = MINIMAL.replace('kind="tank"', 'kind="flume"').replace(
    "<run ", '<waves kind="regular" order="1" height="0.02" period="1.0"/>\n  '
    '<current kind="power" surface_velocity="0.1" exponent="0.3333333333333333"/>\n  <run ')


def test_exact_heights_are_the_particle_rows_when_they_fit():
    # d/dp = 25 <= 32: heights (j + 1/2) dp, j = 0..24 (the rows of the buffer particles at rest)
    h = inlet.exact_heights(1.5, 0.06)
    assert len(h) == 25
    assert np.allclose(h, (np.arange(25) + 0.5) * 0.06, atol=1e-12)


def test_exact_heights_cap_at_the_engine_limit():
    h = np.asarray(inlet.exact_heights(1.5, 0.02))  # d/dp = 75 > 32
    assert h.size == inlet.MAX_HEIGHTS == 32
    assert h[0] == pytest.approx(0.01) and h[-1] == pytest.approx(1.49)
    assert np.allclose(np.diff(h), (1.49 - 0.01) / 31)
    assert len(inlet.exact_heights(0.2, 0.1)) == inlet.MIN_EXACT_HEIGHTS  # d/dp = 2: still >= 4 (linear rule)
    with pytest.raises(inlet.InletError, match="0 < dp < depth"):
        inlet.exact_heights(1.0, 2.0)


def test_piecewise_linear_error_matches_the_closed_form_bound():
    # u = cosh(k s): linear interpolation on spacing D errs by at most max|u''| D^2 / 8 in the interior
    d, dp, k = 1.5, 0.02, 2.0
    h = np.asarray(inlet.exact_heights(d, dp))
    z = np.linspace(h[0], h[-1], 2001)
    err = np.abs(inlet.reconstruct(h, np.cosh(k * h), z) - np.cosh(k * z)).max()
    spacing = h[1] - h[0]
    bound = k**2 * math.cosh(k * d) * spacing**2 / 8
    assert err <= bound
    assert err >= 0.5 * bound  # the bound is attained near the top (u'' largest there): not vacuous
    # and a linear profile is reproduced exactly
    assert np.allclose(inlet.reconstruct(h, 0.3 + 0.2 * h, z), 0.3 + 0.2 * z, atol=1e-13)


def test_model_heights_rules():
    assert inlet.model_heights("heights", 1, 1.5, 0.02) == [0.75]
    assert inlet.model_heights("heights", 3, 1.5, 0.02) == pytest.approx([0.045, 0.93, 1.44])
    five = inlet.model_heights("heights", 5, 1.5, 0.02)  # Chebyshev nodes
    assert five == pytest.approx([0.75 * (1 - math.cos(math.pi * (j + 0.5) / 5)) for j in range(5)])
    assert inlet.model_heights("exact", 3, 1.5, 0.06) == inlet.exact_heights(1.5, 0.06)
    with pytest.raises(inlet.InletError, match="at most 32"):
        inlet.model_heights("heights", 33, 1.5, 0.02)
    with pytest.raises(inlet.InletError, match="'heights' or 'exact'"):
        inlet.model_heights("spline", 3, 1.5, 0.02)


def test_exact_error_below_parabola_on_power_law_current():
    # the 1/3 power law has infinite slope at the bed: the dense table beats the 3-height parabola
    from gencase.theory import CurrentSpec, WaveSpec, build_field

    f = build_field(WaveSpec(), CurrentSpec("power", -0.09, exponent=1 / 3), 1.5)
    xs = inlet.inlet_section_centres(8, 0.02)
    e3 = inlet.column_error(f, inlet.model_heights("heights", 3, 1.5, 0.02), xs, 1.0, bed_offset=0.01)
    ex = inlet.column_error(f, inlet.model_heights("exact", 0, 1.5, 0.02), xs, 1.0, bed_offset=0.01)
    assert ex.max_error < 0.5 * e3.max_error and ex.rms_error < 0.2 * e3.rms_error


def test_gencase_writes_the_exact_table(tmp_path, write_case, run_cli):
    # flume d = 0.2, dp = 0.02: d/dp = 10 heights at the particle rows, u = theory there
    out = tmp_path / "out"
    rc, _, err = run_cli(str(write_case(FLUME)), str(out), "--set", "open_boundary.inlet_model=exact")
    assert rc == 0, err
    header, data = read_inlet(out / "inlet.dat")
    heights = np.array([float(v) for v in header["heights"].split(",")])
    assert int(header["n_heights"]) == 10
    assert np.allclose(heights, (np.arange(10) + 0.5) * 0.02, atol=1e-9)
    from gencase.theory import CurrentSpec, WaveSpec, build_field

    f = build_field(WaveSpec(kind="regular", order=1, height=0.02, period=1.0),
                    CurrentSpec("power", 0.1, exponent=1 / 3), 0.2)
    xs = [float(v) for v in header["x_sections"].split(",")]
    t = data[:, 0]
    u0 = data[:, 2:2 + 10]  # section 0: zs_0 then u_0_0 .. u_0_9
    expect = f.u(xs[0], heights[None, :] - 0.2, t[:, None])
    assert np.allclose(u0, expect, rtol=0, atol=1e-8)


def test_gencase_heights_limit_and_bad_model(tmp_path, write_case, run_cli):
    case = str(write_case(FLUME))
    rc, _, err = run_cli(case, str(tmp_path / "a"), "--set", "open_boundary.inlet_heights=33")
    assert rc != 0 and "between 1 and 32" in err
    rc, _, err = run_cli(case, str(tmp_path / "b"), "--set", "open_boundary.inlet_heights=5",
                         "--set", "open_boundary.inlet_model=heights")
    assert rc == 0, err
    assert read_inlet(tmp_path / "b" / "inlet.dat")[0]["n_heights"] == "5"
    rc, _, err = run_cli(case, str(tmp_path / "c"), "--set", "open_boundary.inlet_model=spline")
    assert rc != 0 and "inlet_model" in err
    bad = write_case(FLUME.replace("<run ", '<open_boundary inlet_model="dense"/>\n  <run '), "bad.xml")
    rc, _, err = run_cli(str(bad), str(tmp_path / "d"))
    assert rc != 0 and "inlet_model" in err and "bad.xml" in err


def test_auto_model_is_exact_for_power_and_table_currents_only():
    for kind in ("power", "table"):
        assert inlet.resolve_model("auto", kind) == "exact"
    for kind in ("none", "uniform", "linear"):
        assert inlet.resolve_model("auto", kind) == "heights"
    assert inlet.resolve_model("heights", "power") == "heights"  # an explicit choice stands
    assert inlet.resolve_model("exact", "none") == "exact"


@pytest.mark.parametrize("current, model, n_heights", [
    ('<current kind="power" surface_velocity="0.1"/>', "exact", 10),
    ('<current kind="linear" surface_velocity="0.1"/>', "heights", 3),
])
def test_gencase_default_inlet_follows_the_current(tmp_path, write_case, run_cli, current, model,
                                                   n_heights):
    import json

    case = MINIMAL.replace('kind="tank"', 'kind="flume"').replace("<run ", current + "\n  <run ")
    out = tmp_path / model
    rc, _, err = run_cli(str(write_case(case)), str(out))
    assert rc == 0, err
    assert int(read_inlet(out / "inlet.dat")[0]["n_heights"]) == n_heights
    doc = json.loads((out / "case.json").read_text())
    assert doc["config"]["open_boundary"]["inlet_model"] == "auto"
    assert doc["derived"]["inlet_model"] == model

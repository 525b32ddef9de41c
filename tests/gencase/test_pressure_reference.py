"""gencase.pressure_reference: where the engine's hydrostatic pressure reference ends, and run.conf."""
from __future__ import annotations

import math

import pytest

from gencase_testlib import MINIMAL, ROOT
from gencase.pressure_reference import (BLEND_H, CLEARANCE_H, MIN_TOP_H, TROUGH_MARGIN, reference_for,
                                        trough_bound)
from gencase.runconf import parse_run_conf
from gencase.theory.spec import CurrentSpec, WaveSpec

D, H = 1.5, 0.0424


@pytest.mark.parametrize("wave, bound", [
    (WaveSpec(), 0.0),
    (WaveSpec(kind="regular", height=0.1, period=2.0), 0.05),
    (WaveSpec(kind="focused", focus_amplitude=0.05, tp=3.0), 0.05),
    (WaveSpec(kind="irregular", hs=0.08, tp=3.0), 0.08),
])
def test_trough_bound_by_wave_kind(wave, bound):
    assert trough_bound(wave) == pytest.approx(bound)


SHEAR = CurrentSpec(kind="linear", surface_velocity=0.15)


def test_top_is_two_h_under_the_margined_trough_and_auto_means_a_sheared_current_flume():
    wave = WaveSpec(kind="focused", focus_amplitude=0.05, tp=3.0)
    r = reference_for("auto", "flume", D, H, wave, SHEAR)
    assert r is not None
    assert r.top == pytest.approx(D - TROUGH_MARGIN * 0.05 - CLEARANCE_H * H)
    assert r.blend == pytest.approx(BLEND_H * H)
    # a surface particle in the deepest trough has its whole kernel (2h) above top
    assert D - 0.05 - 2.0 * H >= r.top
    assert reference_for("auto", "flume", D, H, wave, CurrentSpec(kind="power", surface_velocity=0.09))
    assert reference_for("auto", "flume", D, H, wave, CurrentSpec(kind="uniform", surface_velocity=0.1)) is None
    assert reference_for("auto", "flume", D, H, wave, CurrentSpec()) is None
    assert reference_for("auto", "tank", D, H, wave, SHEAR) is None
    assert reference_for("auto", "dambreak", D, H, wave, SHEAR) is None
    assert reference_for("off", "flume", D, H, wave, SHEAR) is None
    assert reference_for("on", "tank", D, H, WaveSpec(), CurrentSpec()) is not None


def test_off_where_nothing_is_left_under_the_troughs():
    # top would be below MIN_TOP_H h above the bed: waves too large for the depth
    d = 0.3
    wave = WaveSpec(kind="regular", height=2 * (d - (MIN_TOP_H + CLEARANCE_H - 0.5) * H) / TROUGH_MARGIN,
                    period=2.0)
    assert reference_for("on", "flume", d, H, wave, SHEAR) is None
    assert reference_for("on", "flume", d, H, WaveSpec(), SHEAR) is not None


def test_surface_carries_it_through_the_still_level_and_refuses_waves():
    r = reference_for("surface", "flume", D, H, WaveSpec(), SHEAR)
    assert r is not None
    assert r.top == pytest.approx(D + 0.5 * BLEND_H * H) and r.blend == pytest.approx(BLEND_H * H)
    # below the join P_ref is the still water's rho0 g (d - z) itself: the constant left over is zero
    assert r.top - 0.5 * r.blend == pytest.approx(D)
    with pytest.raises(ValueError, match="without waves.*regular waves"):
        reference_for("surface", "flume", D, H, WaveSpec(kind="regular", height=0.1, period=2.0), SHEAR)


def test_surface_with_waves_is_a_case_error_naming_the_attribute(tmp_path, run_cli):
    out = tmp_path / "t9"
    rc, _, err = run_cli(str(ROOT / "cases/paper/test09_focused_linear_following.xml"), str(out),
                         "--set", "particles.dp=0.1", "--set", "physics.pressure_reference=surface")
    assert rc != 0 and "physics.pressure_reference" in err and "focused waves" in err, err
    assert not out.exists()


def test_run_conf_carries_it(tmp_path, run_cli):
    case = tmp_path / "t5a_case"
    rc, _, err = run_cli(str(ROOT / "cases/paper/test05a_linear_shear_following.xml"), str(case),
                         "--set", "particles.dp=0.05")
    assert rc == 0, err
    conf = parse_run_conf((case / "run.conf").read_text())
    h = float(conf["h"])
    assert float(conf["pressure_reference_top"]) == pytest.approx(1.5 + 0.5 * BLEND_H * h)  # the case's "surface"
    out = tmp_path / "t5a"
    rc, _, err = run_cli(str(ROOT / "cases/paper/test05a_linear_shear_following.xml"), str(out),
                         "--set", "particles.dp=0.05", "--set", "physics.pressure_reference=on")
    assert rc == 0, err
    conf = parse_run_conf((out / "run.conf").read_text())
    h = float(conf["h"])
    assert float(conf["pressure_reference_top"]) == pytest.approx(1.5 - CLEARANCE_H * h)
    assert float(conf["pressure_reference_blend"]) == pytest.approx(BLEND_H * h)
    off = tmp_path / "t5a_off"
    rc, _, err = run_cli(str(ROOT / "cases/paper/test05a_linear_shear_following.xml"), str(off),
                         "--set", "particles.dp=0.05", "--set", "physics.pressure_reference=off")
    assert rc == 0, err
    conf = parse_run_conf((off / "run.conf").read_text())
    assert conf["pressure_reference_top"] == "none" and conf["pressure_reference_blend"] == "none"


def test_tank_has_none_by_default(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL)
    rc, _, err = run_cli(str(case), str(tmp_path / "tank"))
    assert rc == 0, err
    conf = parse_run_conf((tmp_path / "tank" / "run.conf").read_text())
    assert conf["pressure_reference_top"] == "none"
    assert not math.isnan(float(conf["h"]))

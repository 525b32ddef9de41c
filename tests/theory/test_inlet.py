"""Inlet series and current-profile files (docs/formats.md sections 4-5), reconstruction rule and
the parabola error study."""
import math
import pathlib
import time

import numpy as np
import pytest

from gencase import inlet
from gencase.theory import CurrentSpec, WaveSpec, build_field
from gencase.theory.currents import CurrentProfile, CurrentProfileError, load_current_table
from gencase.theory.dispersion import BlockingError

FOCUSED = WaveSpec(kind="focused", focus_amplitude=0.05, tp=3.0, x_focus=5.5, t_focus=16.0)


def test_section_centres():
    xs = inlet.inlet_section_centres(8, 0.02, 3)
    assert np.allclose(xs, [-0.16 + 0.16 / 6, -0.08, -0.16 / 6], atol=1e-15)
    with pytest.raises(inlet.InletError):
        inlet.inlet_section_centres(0, 0.02)


def test_reconstruct_rules():
    h = np.array([0.1, 0.7, 1.3])
    z = np.linspace(0, 1.5, 16)
    quad = lambda s: 0.3 - 0.2 * s + 0.5 * s**2
    assert np.allclose(inlet.reconstruct(h, quad(h), z), quad(z), atol=1e-14)  # exact parabola, extrapolated
    assert np.allclose(inlet.reconstruct([0.5], [0.2], z), 0.2)
    assert np.allclose(inlet.reconstruct([0.2, 1.0], [0.0, 0.8], z), z - 0.2)
    h5 = np.linspace(0.1, 1.4, 5)
    r = inlet.reconstruct(h5, h5**2, z)
    assert r[0] == pytest.approx(0.01) and r[-1] == pytest.approx(1.96)  # held outside
    assert np.allclose(r[(z > 0.1) & (z < 1.4)], np.interp(z[(z > 0.1) & (z < 1.4)], h5, h5**2))


def test_default_heights():
    assert len(inlet.default_heights(build_field(WaveSpec(), CurrentSpec("uniform", 0.1), 1.5))) == 1
    hs = inlet.default_heights(build_field(FOCUSED, CurrentSpec(), 1.5))
    assert len(hs) == 3 and np.allclose(hs, np.array(inlet.DEFAULT_FRACTIONS_3) * 1.5)
    assert len(inlet.default_heights(build_field(WaveSpec(), CurrentSpec("power", 0.1), 1.5), n=6)) == 6


def test_strip_weight_is_the_engines_triangle():
    w = 1.6
    q = np.linspace(-0.1, 1.7, 181)
    wt = inlet.strip_weight(q, w)
    assert wt[(q <= 0) | (q >= w)].max() == 0.0 and inlet.strip_weight(0.8, w) == pytest.approx(2.0 / w)
    fine = np.linspace(0.0, w, 20001)
    assert np.trapezoid(inlet.strip_weight(fine, w), fine) == pytest.approx(1.0, abs=1e-7)


@pytest.mark.parametrize("current", [0.0, -0.15, 0.2])
def test_strip_mean_surface_linear_closed_form(current):
    """A linear wave a cos(kx - wt) averaged with the triangle of width W (the convolution of two
    boxes of width W/2) is a sinc^2(kW/4) cos(kW/2 - wt), sinc(y) = sin(y)/y."""
    f = build_field(WaveSpec(kind="regular", order=1, height=0.1, period=2.0),
                    CurrentSpec("uniform" if current else "none", current), 1.5)
    a, k, om = 0.05, float(f.mode_k[0]), float(f.mode_omega[0])
    t = np.linspace(0.0, 4.0, 41)
    for width in (0.3, 1.6, 3.0):  # up to half a wave length (k W / 4 = 0.67 at 3 m)
        y = k * width / 4.0
        want = a * (math.sin(y) / y) ** 2 * np.cos(k * width / 2.0 - om * t)
        assert np.allclose(inlet.strip_mean_surface(f, t, width), want, atol=1e-12)
        # a strip elsewhere (the outlet's, ending at x = 11 m): centred at x_start + W/2
        x_start = 11.0 - width
        want = a * (math.sin(y) / y) ** 2 * np.cos(k * (x_start + width / 2.0) - om * t)
        assert np.allclose(inlet.strip_mean_surface(f, t, width, x_start), want, atol=1e-12)
    with pytest.raises(inlet.InletError):
        inlet.strip_mean_surface(f, t, 0.0)


def test_write_strip_column(tmp_path):
    d, width = 1.5, 1.52
    f = build_field(FOCUSED, CurrentSpec("uniform", -0.1), d)
    xs = inlet.inlet_section_centres(8, 0.02)
    paths = inlet.write_inlet_files(tmp_path, f, x_sections=xs, heights=None, t_end=20.0, strip_width=width)
    head, data = inlet.read_inlet(paths["inlet"])
    assert head["format"] == "wcf-inlet 2" and float(head["strip_width"]) == width
    cols = head["columns"].split()
    assert cols[-1] == "zs_strip" and data.shape[1] == len(cols)
    t = data[:, 0]
    assert np.allclose(data[:, -1], d + inlet.strip_mean_surface(f, t, width), atol=2e-9)
    # a focused group near its focus varies over the strip: the average is not the buffer's surface
    assert np.max(np.abs(data[:, -1] - data[:, cols.index("zs_2")])) > 1e-3
    # with an outlet strip ahead of the outlet: its theory, in the last column
    paths = inlet.write_inlet_files(tmp_path, f, x_sections=xs, heights=None, t_end=20.0, strip_width=width,
                                    outlet_strip_end=11.0)
    head, data = inlet.read_inlet(paths["inlet"])
    cols = head["columns"].split()
    assert cols[-2:] == ["zs_strip", "zs_outlet_strip"] and float(head["outlet_strip_end"]) == 11.0
    assert np.allclose(data[:, -1], d + inlet.strip_mean_surface(f, data[:, 0], width, 11.0 - width), atol=2e-9)
    assert np.max(np.abs(data[:, -1] - d)) > 0.01  # the group passes x = 9.5-11 m before 20 s


def test_write_and_read_back(tmp_path):
    d = 1.5
    f = build_field(FOCUSED, CurrentSpec("power", 0.09), d)
    xs = inlet.inlet_section_centres(8, 0.02)
    paths = inlet.write_inlet_files(tmp_path, f, x_sections=xs, heights=None, t_end=32.0)
    head, data = inlet.read_inlet(paths["inlet"])
    assert head["format"] == "wcf-inlet 1" and int(head["n_sections"]) == 3 and int(head["n_heights"]) == 3
    heights = np.array([float(v) for v in head["heights"].split(",")])
    assert np.allclose(heights, inlet.default_heights(f))
    cols = head["columns"].split()
    assert cols[:5] == ["t", "zs_0", "u_0_0", "u_0_1", "u_0_2"] and data.shape == (int(head["n_rows"]), 13)
    t = data[:, 0]
    assert t[0] == 0.0 and t[-1] == pytest.approx(32.0)
    # values: surface in the engine frame (d + eta), u at engine-frame heights (theory z = h - d)
    assert np.allclose(data[:, 1], d + f.eta(xs[0], t), atol=2e-9)
    assert np.allclose(data[:, 3 + 4], f.u(xs[1], heights[1] - d, t), atol=2e-9)
    # sampling rule: linear interpolation in time is within 1e-4 of the fastest mode's amplitude
    tm = 0.5 * (t[:-1] + t[1:])
    lin = 0.5 * (data[:-1, 1] + data[1:, 1])
    assert np.max(np.abs(lin - (d + f.eta(xs[0], tm)))) < 1e-4 * 0.05
    # current file: engine frame, bed to surface, linear interpolation within 1e-4 of max |U|
    hc, cd = inlet.read_inlet(paths["current"])
    assert hc["format"] == "wcf-current 1" and cd[0, 0] == 0.0 and cd[-1, 0] == pytest.approx(d)
    assert np.all(np.diff(cd[:, 0]) > 0)
    s = np.linspace(0, d, 20001)
    assert np.max(np.abs(np.interp(s, cd[:, 0], cd[:, 1]) - f.current_u(s - d))) < 1e-4 * 0.09 * 1.0001


def test_inlet_series_is_fast():
    f = build_field(FOCUSED, CurrentSpec("power", -0.09), 1.5)  # 100 Rayleigh components
    t0 = time.perf_counter()
    s = inlet.compute_inlet_series(f, inlet.inlet_section_centres(8, 0.02), inlet.default_heights(f), 32.0)
    assert time.perf_counter() - t0 < 20.0
    assert s.u.shape[:2] == (3, 3) and s.t.size > 3000


def test_no_wave_series_is_two_rows(tmp_path):
    f = build_field(WaveSpec(), CurrentSpec("uniform", 0.1), 1.5)
    p = inlet.write_inlet_files(tmp_path, f, x_sections=[-0.08], heights=None, t_end=32.0)
    head, data = inlet.read_inlet(p["inlet"])
    assert data.shape == (2, 3) and np.allclose(data[:, 2], 0.1) and np.allclose(data[:, 1], 1.5)


@pytest.mark.parametrize("heights,match", [([0.7, 0.3, 1.2], "increase"), ([0.0, 0.5, 1.0], "between"),
                                           ([0.2, 0.7, 1.6], "between")])
def test_bad_heights_write_nothing(tmp_path, heights, match):
    f = build_field(FOCUSED, CurrentSpec(), 1.5)
    with pytest.raises(inlet.InletError, match=match):
        inlet.write_inlet_files(tmp_path, f, x_sections=[-0.08], heights=heights, t_end=10.0)
    assert list(tmp_path.iterdir()) == []


def test_blocking_writes_nothing(tmp_path):
    def run():
        f = build_field(WaveSpec(kind="irregular", hs=0.05, tp=0.8), CurrentSpec("uniform", -0.5), 1.5)
        inlet.write_inlet_files(tmp_path, f, x_sections=[-0.08], heights=None, t_end=10.0)
    with pytest.raises(BlockingError):
        run()
    assert list(tmp_path.iterdir()) == []


def test_profile_file_not_monotone_is_refused(tmp_path):
    p = tmp_path / "profile.csv"
    p.write_text("z,U\n-1.5,0.0\n-1.0,0.05\n-1.1,0.06\n0.0,0.09\n")
    with pytest.raises(CurrentProfileError, match=r"profile.csv:4: .*not above"):
        load_current_table(p, 1.5)
    p.write_text("z,U\n-1.5,0.0\n-0.5,0.05\n")
    with pytest.raises(CurrentProfileError, match="span the water column"):
        load_current_table(p, 1.5)
    p.write_text("# comment\nz,U\n-1.5,0.0\n-0.5,abc\n")
    with pytest.raises(CurrentProfileError, match=r"profile.csv:4: expected two numbers"):
        load_current_table(p, 1.5)
    p.write_text("z,U\n-1.5,0.0\n-0.75,0.07\n0,0.09\n")
    z, u = load_current_table(p, 1.5)
    prof = CurrentProfile.from_spec(CurrentSpec(kind="table", table_z=z, table_u=u), 1.5)
    assert prof.U(-0.75) == pytest.approx(0.07) and prof.U(0.0) == pytest.approx(0.09)


def test_column_error_exact_for_linear_shear_and_not_for_power_law():
    xs = inlet.inlet_section_centres(8, 0.02)
    lin = build_field(WaveSpec(), CurrentSpec("linear", 0.15), 1.5)
    assert inlet.column_error(lin, [0.1, 0.7, 1.3], xs, 4.0).max_error < 1e-12
    pw = build_field(WaveSpec(), CurrentSpec("power", 0.09), 1.5)
    e = inlet.column_error(pw, inlet.default_heights(pw), xs, 4.0, bed_offset=0.01)
    assert 0.01 < e.max_error < 0.2 and e.rms_error < e.max_error

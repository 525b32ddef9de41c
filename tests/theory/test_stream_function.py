"""Stream-function waves (Rienecker & Fenton 1981) against closed forms and their own conditions
checked away from the collocation points."""
import math

import numpy as np
import pytest

from gencase.theory.dispersion import k_linear
from gencase.theory.stream_function import solve_stream_function

G = 9.81


def stokes3_speedup(ka: float, kd: float) -> float:
    """Third-order Stokes c/c_linear - 1 at a fixed period (Stokes' first definition, a = first
    harmonic): omega^2 = g k tanh(kd) (1 + (ka)^2 D), D = (9 - 10 s^2 + 9 s^4) / (8 s^4), s = tanh kd;
    at fixed omega k shrinks by (ka)^2 D s / (s + kd (1 - s^2)) to first order."""
    s = math.tanh(kd)
    big_d = (9 - 10 * s ** 2 + 9 * s ** 4) / (8 * s ** 4)
    return ka * ka * big_d * s / (s + kd * (1 - s * s))


def test_a_low_wave_is_the_linear_wave():
    d, t_p = 0.66, 2.0
    w = solve_stream_function(1e-4, t_p, d)
    k = float(k_linear(2 * math.pi / t_p, d))
    assert w.k == pytest.approx(k, rel=1e-7)
    assert w.c == pytest.approx(2 * math.pi / (k * t_p), rel=1e-7)
    x = np.linspace(0, 2 * math.pi / k, 13)
    assert w.eta(x, 0.0) == pytest.approx(0.5e-4 * np.cos(k * x), abs=1e-8)  # 2nd harmonic ~5e-9


@pytest.mark.parametrize("kd,ka", [(1.5, 0.01), (0.92, 0.01), (3.0, 0.02), (0.92, 0.05)])
def test_a_moderate_wave_has_the_third_order_speed_up(kd, ka):
    d = 1.0
    k = kd / d
    om = math.sqrt(G * k * math.tanh(kd))
    w = solve_stream_function(2 * ka / k, 2 * math.pi / om, d)
    c_lin = om / float(k_linear(om, d))
    a1 = float(w.eta_coeffs[1])
    expected = stokes3_speedup(w.k * a1, w.k * d)
    # the next term is O((ka)^4): 0.1-2 % of the (ka)^2 term at these steepnesses
    assert w.c / c_lin - 1 == pytest.approx(expected, rel=0.001 if ka <= 0.02 else 0.03)


def test_test01_wave_height_mean_level_and_surface_conditions_between_the_points():
    h, t_p, d = 0.15, 2.0, 0.66   # the paper's test 1
    w = solve_stream_function(h, t_p, d)
    lam = 2 * math.pi / w.k
    assert w.eta(0.0, 0.0) - w.eta(lam / 2, 0.0) == pytest.approx(h, rel=1e-9)
    xs = np.linspace(0, lam, 4001)[:-1]
    assert np.mean(w.eta(xs, 0.0)) == pytest.approx(0.0, abs=1e-9)
    # crest sharper than trough (the second harmonic is positive)
    assert w.eta(0.0, 0.0) > 0.5 * h + 0.005
    # off the collocation points: Bernoulli constant and the kinematic condition in the wave frame
    xm = (np.arange(16) + 0.5) * lam / 32
    eta = w.eta(xm, 0.0)
    u = w.u(xm, d + eta, 0.0) - w.c
    v = w.w(xm, d + eta, 0.0)
    bern = 0.5 * (u * u + v * v) + G * eta
    assert np.ptp(bern) < 1e-6 * G * h
    # the surface is a streamline: its slope equals w / u of the wave-frame flow
    dx = 1e-6
    slope = (w.eta(xm + dx, 0.0) - w.eta(xm - dx, 0.0)) / (2 * dx)
    assert slope == pytest.approx(v / u, abs=1e-6)


def test_test01_speed_up_converges_with_the_truncation():
    c = [solve_stream_function(0.15, 2.0, 0.66, n=n).c for n in (12, 16, 24)]
    assert abs(c[1] - c[2]) < 1e-9 * c[2]
    c_lin = 2 * math.pi / (2.0 * float(k_linear(math.pi, 0.66)))
    # what test 1's SPH wave shows along the flume (docs/validation.md): about 2 % faster
    assert 0.015 < c[2] / c_lin - 1 < 0.025


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="height must be > 0"):
        solve_stream_function(0.0, 2.0, 0.66)
    with pytest.raises(ValueError, match="did not converge"):
        solve_stream_function(0.9, 2.0, 0.66)   # far past breaking (H/d 1.4)

"""Closed-form dispersion relations (Eqs. 18, 24, 25) against published values and identities."""
import math

import numpy as np
import pytest

from gencase.theory import dispersion as disp

G = 9.81


@pytest.mark.parametrize("period,depth,length,tol", [
    (2.0, 0.66, 4.52, 0.005),   # paper Section 4.1: regular wave, L = 4.52 m
    (2.0, 1.5, 5.78, 0.005),    # paper Section 4.1: irregular peak, L_p = 5.78 m
    (3.0, 1.5, 10.2, 0.05),     # reference README: focused peak, L_p close to 10.2 m
])
def test_linear_wavelengths_match_paper(period, depth, length, tol):
    k = disp.k_linear(2 * math.pi / period, depth, G)
    assert abs(2 * math.pi / k - length) < tol


def test_linear_limits_deep_and_shallow():
    # deep water: k = omega^2/g; shallow: k = omega/sqrt(g d)   (limits of Eq. 18)
    om = 2 * math.pi * 2.0
    assert disp.k_linear(om, 50.0) == pytest.approx(om**2 / G, rel=1e-12)
    om = 2 * math.pi * 0.01
    assert disp.k_linear(om, 1.0) == pytest.approx(om / math.sqrt(G * 1.0), rel=1e-4)


@pytest.mark.parametrize("u", [0.3, 0.1, -0.1, -0.3])
def test_uniform_current_residual_and_doppler_direction(u):
    om = 2 * math.pi / np.array([1.0, 2.0, 3.0])
    d = 1.5
    k = disp.k_uniform(om, d, u)
    res = (om - k * u) ** 2 - G * k * np.tanh(k * d)  # Eq. 24
    assert np.max(np.abs(res) / om**2) < 1e-13
    k0 = disp.k_linear(om, d)
    # a following current lengthens the waves, an opposing one shortens them
    assert np.all(k < k0) if u > 0 else np.all(k > k0)


@pytest.mark.parametrize("us", [0.15, -0.15, 0.5])
def test_linear_shear_residual(us):
    om = 2 * math.pi / np.array([1.0, 3.0])
    d = 1.5
    k = disp.k_linear_shear(om, d, us)
    s = om - k * us
    res = s**2 - (G * k - us / d * s) * np.tanh(k * d)  # Eq. 25
    assert np.max(np.abs(res) / om**2) < 1e-13


def test_blocking_is_refused():
    with pytest.raises(disp.BlockingError, match="blocks"):
        disp.k_uniform(2 * math.pi * 2.0, 1.5, -0.5)
    with pytest.raises(disp.BlockingError):
        disp.k_linear_shear(2 * math.pi * 2.0, 1.5, -0.6)


@pytest.mark.parametrize("us,omega_s", [(0.0, 0.0), (0.2, 0.0), (-0.2, 0.0), (0.15, 0.1), (-0.15, -0.1)])
def test_group_velocity_matches_numerical_derivative(us, omega_s):
    d = 1.5
    om = 2 * math.pi / 2.5
    solver = (lambda w: disp._solve_one(w, d, G, us, omega_s, "t"))
    h = 1e-5 * om
    cg_num = 2 * h / (solver(om + h) - solver(om - h))
    k = solver(om)
    assert disp.group_velocity(k, om, d, us, omega_s) == pytest.approx(cg_num, rel=1e-7)

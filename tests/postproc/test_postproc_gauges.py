"""Gauges on synthetic particle sets with known answers.

Still water: particles at cell centres (j + 1/2) dp, j = 0..nrow-1, so the exact surface
is at z = nrow dp = d.  Linear wave: the same lattice sheared to z = z0 + a cos(kx), an
area-preserving map, so the exact surface is d + a cos(kx), with linear-theory velocities.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from postproc.gauges import (LATTICE_FRACTION, FluidCloud, Gauge, SurfaceMethod, gauge_snapshot, kernel_mass_sum,
                             surface_elevation, surface_profile, velocity_at, velocity_profile)
from postproc.snapshot import Counts, Snapshot

from postproc_testlib import LinearWave, Tank, fluid_fields, wave_lattice


def snap(fields: dict[str, np.ndarray], time: float = 0.0) -> Snapshot:
    n = fields["x"].size
    t = fields.get("type", np.zeros(n, np.uint8))
    counts = Counts(*(int(c) for c in np.bincount(t, minlength=4)[:4]))
    return Snapshot(path=None, time=time, step=0, n=n, counts=counts, fields=fields)


#: the lattice-exact threshold (the default is calibrated on disordered water: test_surface_calibration)
LATTICE = SurfaceMethod(fraction=LATTICE_FRACTION)
TANKS = [Tank(), Tank(dp=0.05, nrow=12, length=4.0), Tank(coefh=1.2, nrow=20)]


@pytest.mark.parametrize("tank", TANKS, ids=["dp0.02", "dp0.05", "coefh1.2"])
def test_still_water_reads_level_with_fraction_half(tank: Tank) -> None:
    s = snap(wave_lattice(tank, None))
    # x on a particle column, between columns, and at arbitrary offsets, away from the walls
    xs = tank.length / 2 + tank.dp * np.array([0.0, 0.5, 0.137, 0.25, 3.71])
    eta = surface_profile(s, xs, tank.params, LATTICE)
    # tolerance: 1 % of dp (measured: 1e-3 dp)
    assert np.all(np.abs(eta) < 0.01 * tank.dp), eta / tank.dp


def test_fraction_calibration_matters() -> None:
    """A lower threshold (DualSPHysics' 2-D default 0.4) reads measurably high at rest."""
    tank = Tank()
    s = snap(wave_lattice(tank, None))
    eta04 = surface_elevation(s, 1.0, tank.params, SurfaceMethod(fraction=0.4))
    eta05 = surface_elevation(s, 1.0, tank.params, SurfaceMethod(fraction=0.5))
    assert eta04 > 0.1 * tank.dp > abs(eta05)


def test_step_size_does_not_change_result() -> None:
    tank = Tank()
    s = snap(wave_lattice(tank, None))
    e = [surface_elevation(s, 1.003, tank.params, SurfaceMethod(fraction=0.5, dz_over_dp=r))
         for r in (0.5, 0.25, 0.0625)]
    assert max(e) - min(e) < 0.002 * tank.dp


def test_mass_sum_is_rho0_inside_and_zero_far_above() -> None:
    tank = Tank()
    s = snap(wave_lattice(tank, None))
    sig = kernel_mass_sum(s, np.array([[1.0, 0.25], [1.011, 0.237], [1.0, tank.d + 2 * tank.h]]), tank.params)
    np.testing.assert_allclose(sig[:2], tank.rho0, rtol=2e-3)  # lattice sum of Eq. 3
    assert sig[2] == 0.0


@pytest.mark.parametrize("a", [0.01, 0.03, 0.05])
def test_linear_wave_surface_profile(a: float) -> None:
    tank = Tank()
    wave = LinearWave(a=a, wavelength=1.0, d=tank.d)
    s = snap(wave_lattice(tank, wave))
    xs = np.linspace(0.5, 1.5, 41)
    eta = surface_profile(s, xs, tank.params, LATTICE)
    # tolerance: 2 % of the amplitude (measured 1.1-1.2 %, a curvature effect ~ a (kh)^2)
    np.testing.assert_allclose(eta, wave.eta(xs), atol=0.02 * a)


def test_dry_line_gives_nan() -> None:
    tank = Tank()
    s = snap(wave_lattice(tank, None))
    eta = surface_profile(s, [tank.length + 1.0, -1.0, 1.0], tank.params)
    assert math.isnan(eta[0]) and math.isnan(eta[1]) and not math.isnan(eta[2])


def test_only_fluid_particles_count() -> None:
    tank = Tank()
    f = wave_lattice(tank, None)
    # put a row of boundary particles above the surface: it must not move the surface
    nb = 100
    bx = np.linspace(0.0, tank.length, nb)
    both = {k: np.concatenate([v, np.zeros(nb, v.dtype)]) for k, v in f.items()}
    both["x"][-nb:] = bx
    both["z"][-nb:] = tank.d + 0.5 * tank.dp
    both["type"][-nb:] = 1
    both["rho"][-nb:] = tank.rho0
    assert abs(surface_elevation(snap(both), 1.0, tank.params, LATTICE)) < 0.01 * tank.dp


def test_velocity_constant_field_is_exact_even_near_surface() -> None:
    tank = Tank()
    x, z = tank.grid()
    s = snap(fluid_fields(x, z, np.full(x.size, 0.3), np.full(x.size, -0.1)))
    u, w = velocity_profile(s, 1.0, np.linspace(0.01, tank.d + tank.h, 9), tank.params)
    np.testing.assert_allclose(u, 0.3, rtol=1e-6)   # Shepard normalisation reproduces constants
    np.testing.assert_allclose(w, -0.1, rtol=1e-6)


def test_velocity_uses_particle_volume_weights() -> None:
    """Two particles, one twice as dense (half the volume): weights follow V = m / rho."""
    tank = Tank()
    h = tank.h
    f = fluid_fields(np.array([1.0 - 0.5 * h, 1.0 + 0.5 * h]), np.array([0.3, 0.3]),
                     np.array([1.0, 4.0]), np.array([0.0, 0.0]))
    f["rho"] = np.array([1000.0, 2000.0])
    u, w = velocity_at(snap(f), 1.0, 0.3, tank.params)
    # equal kernel values, volumes 1 : 1/2 -> (1 * 1 + 4 * 0.5) / 1.5 = 2
    assert u == pytest.approx(2.0, rel=1e-6) and w == 0.0


def test_linear_wave_velocities() -> None:
    tank = Tank()
    wave = LinearWave(a=0.03, wavelength=1.0, d=tank.d)
    s = snap(wave_lattice(tank, wave))
    x = np.linspace(0.5, 1.5, 7)
    for zq in (0.1, 0.25, tank.d - 2 * tank.h - wave.a):   # interior points (full kernel support)
        u, w = zip(*(velocity_at(s, xi, zq, tank.params) for xi in x))
        ue, we = wave.velocity(x, np.full(x.size, zq))
        scale = wave.a * wave.omega
        # tolerance 0.1 % of a*omega (measured 1e-5: u is harmonic, so the kernel's 2nd-order error vanishes)
        np.testing.assert_allclose(u, ue, atol=1e-3 * scale)
        np.testing.assert_allclose(w, we, atol=1e-3 * scale)


def test_velocity_profile_matches_pointwise_and_nan_outside() -> None:
    tank = Tank()
    wave = LinearWave(a=0.02, wavelength=1.0, d=tank.d)
    s = snap(wave_lattice(tank, wave))
    zs = np.array([0.05, 0.2, 0.35, tank.d + 3 * tank.h])
    u, w = velocity_profile(s, 1.1, zs, tank.params)
    for k in range(3):
        assert (u[k], w[k]) == pytest.approx(velocity_at(s, 1.1, zs[k], tank.params), rel=1e-12)
    assert math.isnan(u[3]) and math.isnan(w[3])


def test_gauge_snapshot_columns() -> None:
    tank = Tank()
    wave = LinearWave(a=0.02, wavelength=1.0, d=tank.d)
    s = snap(wave_lattice(tank, wave), time=0.0)
    gauges = [Gauge("WG1", "eta", 1.0), Gauge("VG1", "velocity", 1.25, 0.25)]
    row = gauge_snapshot(s, gauges, tank.params, LATTICE)
    assert set(row) == {"time", "step", "eta:WG1", "u:VG1", "w:VG1"}
    assert row["eta:WG1"] == pytest.approx(0.02, abs=0.02 * 0.02)
    ue, we = wave.velocity(np.array([1.25]), np.array([0.25]))
    assert row["u:VG1"] == pytest.approx(ue[0], abs=1e-3 * wave.a * wave.omega)
    assert row["w:VG1"] == pytest.approx(we[0], abs=1e-3 * wave.a * wave.omega)


def test_cloud_reuse_equals_snapshot_call() -> None:
    tank = Tank()
    s = snap(wave_lattice(tank, LinearWave(a=0.02, wavelength=1.0, d=tank.d)))
    cloud = FluidCloud.from_snapshot(s, tank.params)
    assert surface_elevation(cloud, 0.9, tank.params) == surface_elevation(s, 0.9, tank.params)


def test_gauge_validation() -> None:
    with pytest.raises(ValueError, match="needs z"):
        Gauge("VG", "velocity", 1.0)
    with pytest.raises(ValueError, match="kind must be"):
        Gauge("G", "pressure", 1.0)
    with pytest.raises(ValueError, match="fraction"):
        SurfaceMethod(fraction=1.5)

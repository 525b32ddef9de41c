"""scripts/row_momentum.py: the pair sums of Eq. (5) against closed forms on a particle lattice."""
from __future__ import annotations

import numpy as np
import pytest

from postproc_testlib import load_script

R = load_script("row_momentum")

DP, RHO0 = 0.05, 1000.0
PRM = R.PairParams(h=1.5 * np.sqrt(2.0) * DP, c0=40.0, alpha=0.01, visc_boundary_factor=0.0,
                   mass_fluid=RHO0 * DP * DP, mass_boundary=RHO0 * DP * DP)


def lattice(nx: int = 40, nz: int = 30, bed_rows: int = 0):
    """A square lattice of spacing DP (fluid) over `bed_rows` rows of boundary particles."""
    i, k = np.meshgrid(np.arange(nx), np.arange(-bed_rows, nz), indexing="ij")
    x, z = ((i + 0.5) * DP).ravel(), ((k + 0.5) * DP).ravel()
    ptype = np.where(z < 0.0, R.BOUNDARY, R.FLUID)
    return x, z, ptype


def interior(x, z, margin=0.3):
    return np.where((x > x.min() + margin) & (x < x.max() - margin) & (z > margin) & (z < z.max() - margin))[0]


def test_uniform_pressure_at_rest_gives_no_force():
    x, z, t = lattice()
    sel = interior(x, z)
    a = R.x_accelerations(x, z, 0 * x, 0 * x, RHO0 + 0 * x, 5000.0 + 0 * x, t, sel, PRM)
    assert np.abs(a).max() < 1e-9


def test_linear_pressure_gives_minus_its_gradient_over_rho():
    # p = p0 - rho0 G x  ->  du/dt = -(1/rho0) dp/dx = G, the lattice kernel sum within 1 %
    G = 0.2
    x, z, t = lattice()
    sel = interior(x, z)
    a = R.x_accelerations(x, z, 0 * x, 0 * x, RHO0 + 0 * x, 1.0e4 - RHO0 * G * x, t, sel, PRM)
    assert a[0] == pytest.approx(np.full(len(sel), G), rel=0.01)
    assert np.abs(a[1:]).max() < 1e-12  # no boundary, no motion


def test_linear_shear_has_no_mean_viscous_force_and_a_free_slip_bed_none():
    # u = S z: the Laplacian is zero, so the interior viscous x-force cancels pair by pair; with
    # visc_boundary_factor 0 the bed's viscous term is exactly zero, with 1 it is not
    S = 0.1
    x, z, t = lattice(bed_rows=3)
    vx = np.where(t == R.FLUID, S * z, 0.0)
    sel = interior(x, z)
    a = R.x_accelerations(x, z, vx, 0 * x, RHO0 + 0 * x, 0 * x, t, sel, PRM)
    assert np.abs(a[2]).max() < 1e-12
    near_bed = np.where((t == R.FLUID) & (z < 2.0 * PRM.h) & (x > 0.5) & (x < 1.5))[0]
    free = R.x_accelerations(x, z, vx, 0 * x, RHO0 + 0 * x, 0 * x, t, near_bed, PRM)
    assert np.abs(free[3]).max() == 0.0
    grip = R.x_accelerations(x, z, vx, 0 * x, RHO0 + 0 * x, 0 * x, t, near_bed,
                             R.PairParams(**{**PRM.__dict__, "visc_boundary_factor": 1.0}))
    assert grip[3].max() < 0.0  # the bed at rest slows the fluid above it


def test_hydrostatic_reference_takes_the_pressure_out_of_a_slid_row():
    # a row slid by 0.1 dp under the hydrostatic pressure is pushed sideways by 2 p grad C; with the
    # engine's reference equal to that pressure (top = d + blend/2) the push goes, as in the engine
    # (HydrostaticReference.TakesThePressureOutOfTheLatticeForce)
    g, d, blend = 9.81, 1.5, 0.2
    x, z, t = lattice()
    row = np.isclose(z, 10.5 * DP)
    x = np.where(row, x + 0.1 * DP, x)
    p = RHO0 * g * (d - z)
    sel = np.where(row & (x > 0.5) & (x < 1.5))[0]
    plain = R.x_accelerations(x, z, 0 * x, 0 * x, RHO0 + 0 * x, p, t, sel, PRM)
    ref = R.PairParams(**{**PRM.__dict__, "reference": (d + 0.5 * blend, blend, RHO0 * g)})
    with_ref = R.x_accelerations(x, z, 0 * x, 0 * x, RHO0 + 0 * x, p, t, sel, ref)
    assert np.abs(plain[0]).min() > 1e-3 * g
    assert np.abs(with_ref[0]).max() < 1e-9 * np.abs(plain[0]).min() + 1e-12

"""The first-order corrected velocity gauge reads a sheared current without the one-sided bias that
Shepard interpolation has next to the bed and the surface."""
from __future__ import annotations

import numpy as np
import pytest

from postproc.gauges import velocity_profile
from postproc.snapshot import Counts, Snapshot

from postproc_testlib import Tank, fluid_fields


def lattice_snapshot(tank: Tank, u_of_z) -> Snapshot:  # type: ignore[no-untyped-def]
    x, z = tank.grid()
    f = fluid_fields(x, z, u_of_z(z), np.zeros(x.size))
    n = x.size
    return Snapshot(path=None, time=0.0, step=0, n=n, counts=Counts(n, 0, 0, 0), fields=f)


def test_linear_shear_is_exact_at_the_bed_and_surface_shepard_is_not() -> None:
    tank = Tank(dp=0.05, nrow=30, length=4.0)  # d = 1.5 m, h = 0.106 m
    us, d = 0.15, tank.d
    profile = lambda z: us * z / d  # the paper's linear shear, U = 0 at the bed  # noqa: E731
    s = lattice_snapshot(tank, profile)
    zs = np.array([0.5 * tank.dp, 0.25 * d, 0.5 * d, 0.75 * d, d - 0.5 * tank.dp])
    u_lin, _ = velocity_profile(s, 2.0, zs, tank.params)
    np.testing.assert_allclose(u_lin, profile(zs), atol=1e-9 * us)  # exact for a linear field
    u_shep, _ = velocity_profile(s, 2.0, zs, tank.params, correction="shepard")
    # Shepard averages over a one-sided support at the bed: biased by a sizeable fraction of U_s
    assert u_shep[0] - profile(zs[0]) > 0.015 * us
    assert u_shep[2] == pytest.approx(profile(zs[2]), abs=1e-9)  # interior, symmetric support


def test_quadratic_field_error_is_second_order() -> None:
    """A curved profile: the corrected gauge errs by O(h^2 U'') (halving h quarters the error)."""
    errs = []
    for dp in (0.05, 0.025):
        tank = Tank(dp=dp, nrow=int(round(1.5 / dp)), length=2.0)
        f = lambda z: (z / 1.5) ** 2  # noqa: E731
        u, _ = velocity_profile(lattice_snapshot(tank, f), 1.0, np.array([0.75]), tank.params)
        errs.append(abs(u[0] - f(0.75)))
    assert errs[1] < 0.3 * errs[0]


def test_unknown_correction_is_refused() -> None:
    tank = Tank()
    with pytest.raises(ValueError, match="correction"):
        velocity_profile(lattice_snapshot(tank, lambda z: z), 1.0, [0.2], tank.params, correction="x")

"""The packed start (gencase.packing, docs/case-format.md "Packed start"): kernel gradient against the
closed form, the lattice as a fixed point, and a packed fluid that is even, off the lattice, inside its
box, reproducible, with the case's density and current at the packed heights."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from gencase_testlib import ROOT
from gencase.geometry import lattice
from gencase.packing import concentration_gradient, pack, wendland_grad_factor
from gencase.particles_io import read_snapshot

DP = 0.05
H = 1.5 * math.sqrt(2.0) * DP


def wendland(r: np.ndarray, h: float) -> np.ndarray:
    """Paper Eq. 3, 2-D."""
    q = r / h
    return np.where(q < 2, 7.0 / (4.0 * np.pi * h * h) * (1 - q / 2) ** 4 * (2 * q + 1), 0.0)


def box_with_neighbours(length: float, depth: float) -> tuple[np.ndarray, ...]:
    """A flume-like box: fluid lattice, a bed of 5 rows and 5 buffer columns at each end."""
    nx, nz, nl = round(length / DP), round(depth / DP), 5
    fx, fz = lattice(0, nx, 0, nz, DP)
    bx, bz = lattice(-nl, nx + nl, -nl, 0, DP)
    ix, iz = lattice(-nl, 0, 0, nz, DP)
    ox, oz = lattice(nx, nx + nl, 0, nz, DP)
    return fx, fz, np.concatenate([bx, ix, ox]), np.concatenate([bz, iz, oz])


def test_gradient_factor_is_the_kernel_derivative():
    r = np.linspace(0.01, 2.2, 300) * H
    e = 1e-7 * H
    dwdr = (wendland(r + e, H) - wendland(r - e, H)) / (2 * e)
    assert np.allclose(wendland_grad_factor(r, H) * r, dwdr, rtol=1e-6, atol=1e-9 * np.abs(dwdr).max())
    assert np.all(wendland_grad_factor(np.array([2.0, 2.5]) * H, H) == 0.0)


def test_lattice_is_balanced_with_the_surface_mirror():
    fx, fz, bx, bz = box_with_neighbours(1.0, 0.5)
    gx, gz = concentration_gradient(fx, fz, bx, bz, DP, H, surface=0.5)
    assert H * np.hypot(gx, gz).max() < 1e-12
    # without the mirror the top rows see the missing fluid above them: grad C points down
    gx, gz = concentration_gradient(fx, fz, bx, bz, DP, H, surface=None)
    top = fz > 0.5 - DP
    assert np.all(gz[top] < -1.0)


def test_one_displaced_particle_is_pushed_back():
    fx, fz, bx, bz = box_with_neighbours(1.0, 0.5)
    k = int(np.argmin(np.hypot(fx - 0.5 - DP / 2, fz - 0.25 - DP / 2)))
    fx = fx.copy()
    fx[k] += 0.1 * DP
    gx, _ = concentration_gradient(fx, fz, bx, bz, DP, H, surface=0.5)
    assert gx[k] > 0.0  # crowded towards +x: the step -kappa h^2 grad C moves it back


@pytest.fixture(scope="module")
def packed():
    fx, fz, bx, bz = box_with_neighbours(2.0, 0.6)
    return fx, fz, pack(fx, fz, bx, bz, DP, H, (0.0, 2.0, 0.0, 0.6), seed=3)


def test_packing_converges_and_stays_in_the_box(packed):
    fx, fz, res = packed
    assert res.grad_rms_start > 0.05  # the +-dp/4 jitter
    assert res.grad_rms < 5e-4 and res.iterations < 300
    assert res.grad_max < 5e-3
    assert res.x.size == fx.size
    m = DP / 4 - 1e-12
    assert res.x.min() >= m and res.x.max() <= 2.0 - m and res.z.min() >= m and res.z.max() <= 0.6 - m
    assert res.min_spacing > 0.75


def test_packed_fluid_is_off_the_lattice_and_even(packed):
    fx, fz, res = packed
    # off the lattice: rms distance from the lattice site more than twice a +-0.03 dp jitter's (0.024 dp)
    assert np.sqrt(np.mean((res.x - fx) ** 2 + (res.z - fz) ** 2)) > 0.05 * DP
    # even: each 0.2 m x 0.2 m cell of the interior holds its lattice count within 5 %
    cells_x = np.floor(res.x / 0.2).astype(int)
    cells_z = np.floor(res.z / 0.2).astype(int)
    counts = np.zeros((10, 3))
    np.add.at(counts, (cells_x, cells_z), 1)
    assert np.all(np.abs(counts - (0.2 / DP) ** 2) <= 0.05 * (0.2 / DP) ** 2)


def test_packing_is_reproducible_by_seed():
    fx, fz, bx, bz = box_with_neighbours(0.5, 0.3)
    a = pack(fx, fz, bx, bz, DP, H, (0.0, 0.5, 0.0, 0.3), seed=7)
    b = pack(fx, fz, bx, bz, DP, H, (0.0, 0.5, 0.0, 0.3), seed=7)
    c = pack(fx, fz, bx, bz, DP, H, (0.0, 0.5, 0.0, 0.3), seed=8)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.z, b.z)
    assert not np.allclose(a.x, c.x)


FLUME = """<?xml version="1.0" encoding="UTF-8"?>
<case name="packed" version="1">
  <particles dp="0.05" start="packed" seed="5"/>
  <geometry kind="flume" length="2.0" depth="0.6" height="1.0"/>
  <current kind="linear" surface_velocity="0.2"/>
  <run t_end="0.1" dt_out="0.05"/>
</case>
"""


def test_packed_flume_case(tmp_path, write_case, run_cli):
    rc, _, err = run_cli(str(write_case(FLUME)), str(tmp_path / "out"))
    assert rc == 0, err
    rc, _, err = run_cli(str(write_case(FLUME.replace(' start="packed" seed="5"', ""), "lat.xml")),
                         str(tmp_path / "lat"))
    assert rc == 0, err
    snap = read_snapshot(tmp_path / "out" / "particles.bin").fields
    lat = read_snapshot(tmp_path / "lat" / "particles.bin").fields
    t = snap["type"]
    assert np.array_equal(t, lat["type"])
    fluid = t == 0
    for k in ("x", "z"):  # boundaries and buffers stay on the lattice
        assert np.array_equal(snap[k][~fluid], lat[k][~fluid])
    assert not np.allclose(snap["z"][fluid], lat["z"][fluid])
    z = snap["z"][fluid]
    conf = (tmp_path / "out" / "run.conf").read_text()
    c0 = float(next(line.split("=")[1] for line in conf.splitlines() if line.startswith("c0 ")))
    rho = 1000.0 + 1000.0 * 9.81 * (0.6 - z) / c0**2  # Morris, Eq. 12, at the packed height
    assert np.allclose(snap["rho"][fluid], rho, rtol=1e-6)
    assert np.allclose(snap["vx"][fluid], 0.2 * z / 0.6, atol=1e-6)  # linear shear, zero at the bed
    doc = json.loads((tmp_path / "out" / "case.json").read_text())
    assert doc["config"]["particles"]["start"] == "packed"
    assert doc["derived"]["packing"]["grad_rms"] < 5e-4
    assert json.loads((tmp_path / "lat" / "case.json").read_text())["derived"]["packing"] is None


def test_packed_dambreak_is_refused(tmp_path, run_cli):
    rc, _, err = run_cli(str(ROOT / "cases" / "dam_break.xml"), str(tmp_path / "db"),
                         "--set", "particles.dp=0.05", "--set", "particles.start=packed")
    assert rc != 0
    assert "particles.start" in err and "dam-break" in err
    assert not (tmp_path / "db").exists()


def test_bad_start_names_the_attribute(tmp_path, write_case, run_cli):
    rc, _, err = run_cli(str(write_case(FLUME.replace('start="packed"', 'start="hexagonal"'))),
                         str(tmp_path / "bad"))
    assert rc != 0
    assert "start" in err and "case.xml:3" in err


def test_packed_tank_case(tmp_path, write_case, run_cli):
    """A tank's walls rise above the surface; the packing leaves those out (the mirror stands for
    them), so the fluid next to the walls is packed as the interior is."""
    from gencase_testlib import MINIMAL

    rc, _, err = run_cli(str(write_case(MINIMAL.replace('<particles dp="0.02"/>',
                                                        '<particles dp="0.02" start="packed"/>'))),
                         str(tmp_path / "tank"))
    assert rc == 0, err
    doc = json.loads((tmp_path / "tank" / "case.json").read_text())
    assert doc["derived"]["packing"]["grad_rms"] < 5e-4
    assert doc["derived"]["packing"]["min_spacing_dp"] > 0.75
    snap = read_snapshot(tmp_path / "tank" / "particles.bin").fields
    x, z = snap["x"][snap["type"] == 0], snap["z"][snap["type"] == 0]
    assert x.size == 200 and x.min() >= 0.005 - 1e-12 and x.max() <= 0.395 + 1e-12 and z.max() <= 0.195 + 1e-12


def test_seed_out_of_range_is_refused(tmp_path, write_case, run_cli):
    rc, _, err = run_cli(str(write_case(FLUME.replace('seed="5"', 'seed="-1"'))), str(tmp_path / "s"))
    assert rc != 0 and "seed" in err

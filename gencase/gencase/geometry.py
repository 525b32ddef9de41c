"""Particle generation for the 2-D tank, flume and dam break (engine frame: bed interface at z = 0).

Fluid particles sit at lattice cell centres x = (i + 1/2) dp, z = (j + 1/2) dp, so the fluid volume is
exactly L*d and the first layer is dp/2 from every interface. Boundary particles continue the same
lattice beyond the interfaces (z = -(k + 1/2) dp below the bed, x = -(k + 1/2) dp and L + (k + 1/2) dp
beyond the walls, corners filled). Buffer particles of a flume continue it beyond x = 0 (inlet) and
x = L (outlet) over the water depth. With particles start="packed" the fluid of a flume or tank is then
packed off the lattice (gencase.packing), the boundaries and buffers staying on it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from gencase.packing import pack
from gencase.resolve import Resolved

FLUID, BOUNDARY, INLET, OUTLET = 0, 1, 2, 3


@dataclass(frozen=True)
class ParticleSet:
    """Structure-of-arrays particles, fields named as in docs/formats.md section 1."""

    x: np.ndarray  # float64
    z: np.ndarray  # float64
    type: np.ndarray  # uint8
    rho: np.ndarray  # float64 (written as f64: the engine works with rho - rho0)
    vx: np.ndarray  # float32
    vz: np.ndarray  # float32
    gx: np.ndarray  # float32 (mDBC ghost offset; 0 for non-boundary particles)
    gz: np.ndarray  # float32
    packing: Optional[dict[str, float]] = None  # how the packed start went (None: lattice start)

    @property
    def n(self) -> int:
        return int(self.x.size)

    def count(self, ptype: int) -> int:
        """Number of particles of type ``ptype``."""
        return int(np.count_nonzero(self.type == ptype))


def lattice(i0: int, i1: int, j0: int, j1: int, dp: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell centres ((i + 1/2) dp, (j + 1/2) dp) for i0 <= i < i1, j0 <= j < j1 (row-major in j)."""
    i = np.arange(i0, i1, dtype=np.float64)
    j = np.arange(j0, j1, dtype=np.float64)
    zz, xx = np.meshgrid((j + 0.5) * dp, (i + 0.5) * dp, indexing="ij")
    return xx.ravel(), zz.ravel()


def hydrostatic_density(
    z: np.ndarray, surface: float, rho0: float, g: float, c0: float, eos: str, gamma: float
) -> np.ndarray:
    """Density giving the hydrostatic pressure P = rho0 g (surface - z), clamped to rho0 above the surface.

    Morris (Eq. 12): P = c0^2 (rho - rho0)            =>  rho = rho0 + rho0 g (d - z) / c0^2.
    Tait (Eq. 11):   P = B [(rho/rho0)^gamma - 1], B = c0^2 rho0 / gamma
                                                      =>  rho = rho0 (1 + rho0 g (d - z) / B)^(1/gamma).
    """
    head = np.maximum(surface - z, 0.0)
    p = rho0 * g * head
    if eos == "morris":
        return rho0 + p / (c0 * c0)
    if eos == "tait":
        b = c0 * c0 * rho0 / gamma
        return rho0 * np.power(1.0 + p / b, 1.0 / gamma)
    raise ValueError(f"unknown eos {eos!r}")


def ghost_offsets(x: np.ndarray, z: np.ndarray, length: float, walls: bool) -> tuple[np.ndarray, np.ndarray]:
    """mDBC offset from each boundary particle to its mirror image across the nearest interface.

    Bed (z < 0): (0, -2z). Left wall (x < 0): (-2x, 0); right wall (x > L): (2(L - x), 0). In a corner
    both components (the mirror through the corner point). Without walls (flume) only the bed mirrors.
    """
    gz = np.where(z < 0.0, -2.0 * z, 0.0)
    if walls:
        gx = np.where(x < 0.0, -2.0 * x, np.where(x > length, 2.0 * (length - x), 0.0))
    else:
        gx = np.zeros_like(x)
    return gx, gz


def _tank_boundary(nx: int, n_wall_rows: int, nl: int, dp: float) -> tuple[np.ndarray, np.ndarray]:
    """Bed (with corners) under -nl <= i < nx + nl, and two walls of nl columns up to n_wall_rows."""
    bx, bz = lattice(-nl, nx + nl, -nl, 0, dp)
    lx, lz = lattice(-nl, 0, 0, n_wall_rows, dp)
    rx, rz = lattice(nx, nx + nl, 0, n_wall_rows, dp)
    return np.concatenate([bx, lx, rx]), np.concatenate([bz, lz, rz])


def generate(res: Resolved) -> ParticleSet:
    """All particles of the case: fluid, fixed boundary and (flume) inlet/outlet buffers, in that order."""
    cfg = res.config
    dp = cfg.particles.dp
    nl = res.n_layers
    kind = cfg.geometry.kind
    length = res.nx_tank * dp  # exactly representable lattice length (= L within 1e-6 relative)
    fx, fz = lattice(0, res.nx_fluid, 0, res.nz_fluid, dp)
    parts_x = [fx]
    parts_z = [fz]
    types = [np.full(fx.size, FLUID, np.uint8)]
    if kind == "flume":
        nb = res.n_buffer
        bx, bz = lattice(-nb, res.nx_tank + nb, -nl, 0, dp)
        ix, iz = lattice(-nb, 0, 0, res.nz_fluid, dp)
        ox, oz = lattice(res.nx_tank, res.nx_tank + nb, 0, res.nz_fluid, dp)
        parts_x += [bx, ix, ox]
        parts_z += [bz, iz, oz]
        types += [
            np.full(bx.size, BOUNDARY, np.uint8),
            np.full(ix.size, INLET, np.uint8),
            np.full(ox.size, OUTLET, np.uint8),
        ]
    else:
        bx, bz = _tank_boundary(res.nx_tank, res.n_wall_rows, nl, dp)
        parts_x.append(bx)
        parts_z.append(bz)
        types.append(np.full(bx.size, BOUNDARY, np.uint8))
    packing = None
    if cfg.particles.start == "packed":
        top = res.nz_fluid * dp
        packed = pack(fx, fz, np.concatenate(parts_x[1:]), np.concatenate(parts_z[1:]), dp, res.h,
                      (0.0, res.nx_fluid * dp, 0.0, top), seed=cfg.particles.seed)
        parts_x[0], parts_z[0] = packed.x, packed.z
        packing = {"iterations": packed.iterations, "grad_rms_start": packed.grad_rms_start,
                   "grad_rms": packed.grad_rms, "grad_max": packed.grad_max,
                   "min_spacing_dp": packed.min_spacing}
    x = np.concatenate(parts_x)
    z = np.concatenate(parts_z)
    ptype = np.concatenate(types)
    con, ph = cfg.constants, cfg.physics
    rho = hydrostatic_density(z, res.surface, con.rho0, con.g, res.c0, ph.eos, ph.tait_gamma)
    gx, gz = ghost_offsets(x, z, length, walls=kind != "flume")
    is_boundary = ptype == BOUNDARY
    gx = np.where(is_boundary, gx, 0.0)
    gz = np.where(is_boundary, gz, 0.0)
    zeros = np.zeros(x.size, np.float32)
    return ParticleSet(
        x=x,
        z=z,
        type=ptype,
        rho=rho.astype(np.float64),
        vx=zeros,
        vz=zeros.copy(),
        gx=gx.astype(np.float32),
        gz=gz.astype(np.float32),
        packing=packing,
    )

"""A start off the lattice: fluid particles packed to an even, non-lattice arrangement (an experiment).

gencase puts the fluid on a square lattice. A sheared current started from it grows a slow band
from the bed (rows sliding over rows; docs/validation.md, "Sheared currents: a band from the lattice
start"), and a random jitter that removes the band starts the flume with pressure noise of its own.
Packing is meant to remove both: the lattice is jittered, then every fluid particle is moved down the
gradient of the kernel-sum concentration

    C_a = sum_b V_b W(r_a - r_b, h),   V_b = dp^2,   W the quintic Wendland kernel (paper Eq. 3),

    dr_a = -kappa h^2 grad C_a,   grad C_a = sum_b V_b grad_a W_ab,

until grad C is small everywhere (the shifting step of Lind et al. 2012 iterated without a flow).
grad C is the zeroth-moment error of the SPH gradient. The engine's pressure term multiplies what is
left of it by the hydrostatic pressure, so the packed start is not as quiet as the lattice (measured:
docs/validation.md, "The packed start"; the lattice stays gencase's default). The boundary, inlet and
outlet particles stay on their lattice and act as fixed neighbours; the free surface is closed by
the mirror images of all particles across it, so the surface layer is packed as the interior is. A
particle is kept dp/4 inside its box (0 <= x <= L, 0 <= z <= d). Pure functions of arrays, no global
random state: the same seed gives the same particles (docs/case-format.md, "Packed start").
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree


@dataclass(frozen=True)
class PackingResult:
    """Packed positions and how far the packing got."""

    x: np.ndarray
    z: np.ndarray
    iterations: int
    grad_rms_start: float  # rms of h |grad C| over the fluid after the jitter
    grad_rms: float  # the same at the end
    grad_max: float  # largest h |grad C| at the end
    min_spacing: float  # smallest distance between two fluid particles at the end, in dp


def wendland_grad_factor(r: np.ndarray, h: float) -> np.ndarray:
    """(dW/dr) / r of the 2-D quintic Wendland kernel (paper Eq. 3): grad_a W_ab = (r_a - r_b) * this.

    W = alpha_D (1 - q/2)^4 (2q + 1), alpha_D = 7 / (4 pi h^2)  =>  dW/dr = -5 alpha_D q (1 - q/2)^3 / h.
    Zero for q >= 2.
    """
    q = np.asarray(r, dtype=np.float64) / h
    alpha_d = 7.0 / (4.0 * np.pi * h * h)
    t = np.clip(1.0 - 0.5 * q, 0.0, None)
    return -5.0 * alpha_d * t**3 / (h * h)


class _Neighbours:
    """Pairs (a movable particle, any particle within 2h + skin) kept while nothing moved skin/2.

    The particles are the movable ones, then the fixed ones, then the mirror images across the
    surface of those of both kinds that were within 2h + skin of it when the list was built.
    """

    def __init__(self, x: np.ndarray, z: np.ndarray, fixed_x: np.ndarray, fixed_z: np.ndarray,
                 h: float, surface: float | None, skin: float) -> None:
        self.n, self.fixed_x, self.fixed_z, self.surface = x.size, fixed_x, fixed_z, surface
        self.x0, self.z0, self.skin = x.copy(), z.copy(), skin
        ax, az = self.points(x, z, build=True, reach=2.0 * h + skin)
        movable = cKDTree(np.column_stack([x, z]))
        near = movable.sparse_distance_matrix(cKDTree(np.column_stack([ax, az])), 2.0 * h + skin,
                                              output_type="coo_matrix")
        self.i, self.j = near.row.astype(np.int64), near.col.astype(np.int64)
        not_self = self.i != self.j
        self.i, self.j = self.i[not_self], self.j[not_self]

    def points(self, x: np.ndarray, z: np.ndarray, build: bool = False, reach: float = 0.0
               ) -> tuple[np.ndarray, np.ndarray]:
        ax, az = np.concatenate([x, self.fixed_x]), np.concatenate([z, self.fixed_z])
        if self.surface is None:
            return ax, az
        if build:
            self.mirrored = np.flatnonzero(az > self.surface - reach)
        return (np.concatenate([ax, ax[self.mirrored]]),
                np.concatenate([az, 2.0 * self.surface - az[self.mirrored]]))

    def stale(self, x: np.ndarray, z: np.ndarray) -> bool:
        return bool(np.max(np.hypot(x - self.x0, z - self.z0), initial=0.0) > 0.5 * self.skin)

    def gradient(self, x: np.ndarray, z: np.ndarray, dp: float, h: float) -> tuple[np.ndarray, np.ndarray]:
        ax, az = self.points(x, z)
        dx, dz = ax[self.i] - ax[self.j], az[self.i] - az[self.j]
        f = wendland_grad_factor(np.hypot(dx, dz), h) * (dp * dp)  # zero beyond 2h
        return (np.bincount(self.i, weights=dx * f, minlength=self.n),
                np.bincount(self.i, weights=dz * f, minlength=self.n))


def concentration_gradient(
    x: np.ndarray, z: np.ndarray, fixed_x: np.ndarray, fixed_z: np.ndarray, dp: float, h: float,
    surface: float | None,
) -> tuple[np.ndarray, np.ndarray]:
    """grad C at each of the movable particles (x, z), with fixed neighbours and the surface mirror.

    ``surface``: the level across which all particles (movable and fixed) are mirrored, closing the
    support of the top layer and of its corners with the inlet and outlet buffers (None: no mirror).
    """
    return _Neighbours(x, z, fixed_x, fixed_z, h, surface, skin=0.0).gradient(x, z, dp, h)


def pack(
    x: np.ndarray, z: np.ndarray, fixed_x: np.ndarray, fixed_z: np.ndarray, dp: float, h: float,
    box: tuple[float, float, float, float], seed: int, jitter: float = 0.25, kappa: float = 0.4,
    max_step: float = 0.05, iterations: int = 300, tol: float = 5e-4,
) -> PackingResult:
    """Jitter the lattice (x, z) by uniform offsets within +-jitter dp, then pack it (module doc).

    ``box`` = (x0, x1, z0, z1): particles stay dp/4 inside it; the top z1 is the free surface that
    closes the support by mirror images. Each step moves a particle by -kappa h^2 grad C, at most
    ``max_step`` dp; it stops when the rms of h |grad C| is below ``tol`` or after ``iterations``.
    Fixed particles further than 2h from the box, or above its top, are ignored.
    """
    x0, x1, z0, z1 = box
    rng = np.random.default_rng(seed)
    m = dp / 4.0
    px = np.clip(x + rng.uniform(-jitter * dp, jitter * dp, x.size), x0 + m, x1 - m)
    pz = np.clip(z + rng.uniform(-jitter * dp, jitter * dp, z.size), z0 + m, z1 - m)
    # fixed particles above the surface (a tank's walls) are left out: the mirror stands for them
    near = (fixed_x > x0 - 2 * h) & (fixed_x < x1 + 2 * h) & (fixed_z > z0 - 2 * h) & (fixed_z < z1)
    fx, fz = fixed_x[near], fixed_z[near]
    skin = 0.5 * dp
    nb = _Neighbours(px, pz, fx, fz, h, z1, skin)
    grad_start = grad_rms = float("nan")
    it = 0
    for it in range(iterations + 1):
        if nb.stale(px, pz):
            nb = _Neighbours(px, pz, fx, fz, h, z1, skin)
        gx, gz = nb.gradient(px, pz, dp, h)
        g = h * np.hypot(gx, gz)
        grad_rms = float(np.sqrt(np.mean(g * g)))
        if it == 0:
            grad_start = grad_rms
        if grad_rms < tol or it == iterations:
            break
        sx, sz = -kappa * h * h * gx, -kappa * h * h * gz
        scale = np.minimum(1.0, max_step * dp / np.maximum(np.hypot(sx, sz), 1e-300))
        px = np.clip(px + sx * scale, x0 + m, x1 - m)
        pz = np.clip(pz + sz * scale, z0 + m, z1 - m)
    d, _ = cKDTree(np.column_stack([px, pz])).query(np.column_stack([px, pz]), k=2)
    return PackingResult(x=px, z=pz, iterations=it, grad_rms_start=grad_start, grad_rms=grad_rms,
                         grad_max=float(g.max()), min_spacing=float(d[:, 1].min() / dp))

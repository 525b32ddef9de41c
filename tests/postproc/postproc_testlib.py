"""Synthetic particle sets and case directories for the postproc tests."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from postproc.runconf import KernelParams
from postproc.snapshot import write_snapshot

G = 9.81


@dataclass(frozen=True)
class Tank:
    """A rectangular fluid lattice: particles at cell centres ((i+1/2) dp, (j+1/2) dp)."""

    dp: float = 0.02
    nrow: int = 25          # still-water depth d = nrow * dp
    length: float = 2.0     # tank length [m]
    coefh: float = 1.5      # h = coefh * sqrt(2) * dp
    rho0: float = 1000.0

    @property
    def d(self) -> float:
        return self.nrow * self.dp

    @property
    def h(self) -> float:
        return self.coefh * math.sqrt(2.0) * self.dp

    @property
    def params(self) -> KernelParams:
        return KernelParams(h=self.h, dp=self.dp, rho0=self.rho0,
                            mass_fluid=self.rho0 * self.dp**2, still_water_level=self.d)

    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        ncol = int(round(self.length / self.dp))
        i, j = np.meshgrid(np.arange(ncol), np.arange(self.nrow), indexing="ij")
        return (i.ravel() + 0.5) * self.dp, (j.ravel() + 0.5) * self.dp


@dataclass(frozen=True)
class LinearWave:
    """Linear (Airy) wave eta = a cos(k x - omega t) on depth d, engine frame."""

    a: float
    wavelength: float
    d: float

    @property
    def k(self) -> float:
        return 2.0 * math.pi / self.wavelength

    @property
    def omega(self) -> float:
        return math.sqrt(G * self.k * math.tanh(self.k * self.d))  # linear dispersion relation

    def eta(self, x: np.ndarray, t: float = 0.0) -> np.ndarray:
        return self.a * np.cos(self.k * x - self.omega * t)

    def velocity(self, x: np.ndarray, z: np.ndarray, t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(u, w) at engine-frame z (bed at 0)."""
        k, th = self.k, self.k * np.asarray(x) - self.omega * t
        amp = self.a * self.omega / math.sinh(k * self.d)
        return amp * np.cosh(k * z) * np.cos(th), amp * np.sinh(k * z) * np.sin(th)


def fluid_fields(x: np.ndarray, z: np.ndarray, vx: np.ndarray | None = None,
                 vz: np.ndarray | None = None, rho: float = 1000.0) -> dict[str, np.ndarray]:
    n = x.size
    return {"id": np.arange(n, dtype=np.uint32), "type": np.zeros(n, np.uint8), "x": x, "z": z,
            "vx": np.zeros(n) if vx is None else vx, "vz": np.zeros(n) if vz is None else vz,
            "rho": np.full(n, rho)}


def wave_lattice(tank: Tank, wave: LinearWave | None, t: float = 0.0) -> dict[str, np.ndarray]:
    """The still-water lattice sheared vertically to follow eta(x, t): z = z0 + eta(x).

    The shear (x, z) -> (x, z + eta(x)) has Jacobian 1, so the particle volume (and the
    kernel density) stays dp^2 / rho0-consistent; velocities are linear theory at each
    particle's position.
    """
    x, z0 = tank.grid()
    if wave is None:
        return fluid_fields(x, z0, rho=tank.rho0)
    z = z0 + wave.eta(x, t)
    u, w = wave.velocity(x, z, t)
    return fluid_fields(x, z, u, w, rho=tank.rho0)


def write_run_conf(case_dir: Path, tank: Tank, eos: str = "morris", c0: float = 20.0,
                   extra: str = "") -> Path:
    text = f"""# resolved run configuration (test)
format = wcf-run 1
case_name = test_tank
particles_file = particles.bin
gravity = {G}
rho0 = {tank.rho0}
c0 = {c0}
eos = {eos}
tait_gamma = 7
dp = {tank.dp}
h = {tank.h!r}
mass_fluid = {tank.rho0 * tank.dp**2!r}
mass_boundary = {tank.rho0 * tank.dp**2!r}
still_water_level = {tank.d!r}   # d
{extra}"""
    p = case_dir / "run.conf"
    p.write_text(text, encoding="utf-8")
    return p


def write_wave_case(case_dir: Path, tank: Tank, wave: LinearWave, times: list[float]) -> list[Path]:
    """A case directory with run.conf and out/snap_NNNNN.bin of a travelling linear wave."""
    (case_dir / "out").mkdir(parents=True, exist_ok=True)
    write_run_conf(case_dir, tank)
    paths = []
    for k, t in enumerate(times):
        paths.append(write_snapshot(case_dir / "out" / f"snap_{k:05d}.bin",
                                    wave_lattice(tank, wave, t), time=t, step=100 * k))
    return paths

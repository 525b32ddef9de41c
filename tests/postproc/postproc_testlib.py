"""Synthetic particle sets and case directories for the postproc tests."""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

from postproc.runconf import KernelParams
from postproc.snapshot import write_snapshot

G = 9.81
ROOT = Path(__file__).resolve().parents[2]


def load_script(name: str) -> ModuleType:
    """scripts/NAME.py imported as module wcf_NAME (the scripts are not a package)."""
    spec = importlib.util.spec_from_file_location(f"wcf_{name}", ROOT / "scripts" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[f"wcf_{name}"] = module
    spec.loader.exec_module(module)
    return module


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


ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "cases" / "paper"


def theory_case(case_dir: Path, dp: float = 0.05, offset: float = 0.0,
                times: list[float] | None = None, xmax: float = 11.0) -> Path:
    """A real gencase case (paper case named by ``case_dir``'s name) whose out/ holds synthetic
    snapshots that follow the case's own theory: the still-water lattice sheared column by column to
    the theoretical surface, z = z0 + eta(x, t) (area-preserving, so the kernel mass sum stays rho0
    inside; a stretch z0 (d + eta)/d would thin the columns under crests and read them low),
    velocities of the theory at each particle (at max(z, 0) for the few sheared below the bed), plus
    ``offset * (-1)^k`` on u of snapshot k. Times default to the paper's instants for a
    focused group (0, the eta window, 14.25, 15.5, 16 s), or every 2 s to t_end for a current case."""
    import subprocess

    from postproc.reference import load_reference
    from postproc.runconf import read_run_conf

    xml = PAPER / f"{case_dir.name}.xml"
    gencase = Path(sys.executable).parent / "gencase"
    case_dir.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run([str(gencase), str(xml), str(case_dir), "--force", "--set", f"particles.dp={dp}"],
                   check=True, capture_output=True)
    ref = load_reference(case_dir)
    params = KernelParams.from_conf(read_run_conf(case_dir / "run.conf"))
    doc = json.loads((case_dir / "case.json").read_text(encoding="utf-8"))
    if times is None:
        if doc["waves"]["kind"] == "focused":
            times = [0.0, 10.0, 12.0, 14.25, 15.5, 16.0, 18.0, 22.0]
        else:
            times = list(np.arange(0.0, float(doc["config"]["run"]["t_end"]) + 1e-9, 2.0))
    d = ref.depth
    i, j = np.meshgrid(np.arange(int(round(xmax / dp))), np.arange(int(round(d / dp))), indexing="ij")
    x, z0 = (i.ravel() + 0.5) * dp, (j.ravel() + 0.5) * dp
    (case_dir / "out").mkdir(exist_ok=True)
    for k, t in enumerate(times):
        eta = ref.eta(x, t)
        z = z0 + eta
        zt = np.maximum(z, 0.0)
        u = ref.u(x, zt, t) + offset * (-1) ** k
        w = ref.w(x, zt, t)
        write_snapshot(case_dir / "out" / f"snap_{k:05d}.bin",
                       fluid_fields(x, z, u, w, rho=params.rho0), time=float(t), step=k)
    return case_dir

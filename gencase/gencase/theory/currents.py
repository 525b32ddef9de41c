"""Current profiles U(z) in the theory frame (z from -d at the bed to 0 at the still surface).

Kinds (CurrentSpec.kind):
  none     U = 0
  uniform  U = U_s                                  (Section 3.2.2, used in Eq. 24)
  linear   U = U_s + Omega_s z, Omega_s = U_s / d   (Section 3.2.2, used in Eq. 25)
  power    U = U_s ((z + d)/d)^n, n = exponent       (Eq. 30, n = 1/3 in the paper)
  table    U tabulated at points (z_j, U_j), z increasing, covering [-d, 0]; monotone
           piecewise-cubic (PCHIP) interpolation, so U' is continuous and no overshoot is made.

Above the still surface (z > 0) every profile is held at its surface value U(0); below the bed it
is undefined (a ValueError is raised).
"""
from __future__ import annotations

import csv
import io
import math
import pathlib
import re
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PchipInterpolator

from .spec import CurrentSpec

FloatArray = NDArray[np.float64]

#: tolerance (relative to d) with which a table must reach the bed and the surface
TABLE_COVER_TOL = 1e-6

#: a number in a CSV profile: plain decimal notation (Python's float() also takes "1_0", "nan",
#: "inf" and non-ASCII digits, none of which is a number in a data file)
_CSV_NUMBER = re.compile(r"\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\s*", re.ASCII)


def _csv_number(text: str) -> float:
    """A finite number in plain decimal notation; ValueError otherwise."""
    if not _CSV_NUMBER.fullmatch(text):
        raise ValueError(text)
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(text)
    return v


class CurrentProfileError(ValueError):
    """A current profile (specification or file) that cannot be used."""


@dataclass(frozen=True)
class CurrentProfile:
    """A steady current U(z) on a water column of depth d (theory frame)."""

    kind: str
    depth: float
    surface_velocity: float = 0.0
    exponent: float = 1.0 / 3.0
    table_z: tuple[float, ...] = ()
    table_u: tuple[float, ...] = ()
    _interp: PchipInterpolator | None = field(default=None, repr=False, compare=False)

    # ---------------------------------------------------------------- construction
    @staticmethod
    def from_spec(spec: CurrentSpec, depth: float) -> "CurrentProfile":
        """Validate a CurrentSpec against the depth and build the profile."""
        if not (depth > 0.0 and math.isfinite(depth)):
            raise CurrentProfileError(f"depth must be a positive finite number, got {depth!r}")
        if spec.kind not in ("none", "uniform", "linear", "power", "table"):
            raise CurrentProfileError(
                f"current kind {spec.kind!r} unknown; expected none, uniform, linear, power or table")
        if not math.isfinite(spec.surface_velocity):
            raise CurrentProfileError(f"current surface_velocity must be finite, got {spec.surface_velocity!r}")
        interp = None
        if spec.kind == "power":
            if not (0.0 < spec.exponent <= 1.0):
                raise CurrentProfileError(
                    f"power-law exponent must be in (0, 1] (Eq. 30), got {spec.exponent!r}")
        if spec.kind == "table":
            z, u = validate_table(spec.table_z, spec.table_u, depth, source="CurrentSpec table")
            interp = PchipInterpolator(z, u, extrapolate=False)
        return CurrentProfile(
            kind=spec.kind,
            depth=float(depth),
            surface_velocity=float(spec.surface_velocity) if spec.kind != "none" else 0.0,
            exponent=float(spec.exponent),
            table_z=tuple(float(v) for v in spec.table_z),
            table_u=tuple(float(v) for v in spec.table_u),
            _interp=interp,
        )

    # ---------------------------------------------------------------- evaluation
    def _s(self, z: ArrayLike) -> FloatArray:
        """Height above the bed, s = z + d, with z > 0 clipped to the surface."""
        za = np.asarray(z, dtype=float)
        if np.any(za < -self.depth * (1.0 + 1e-12) - 1e-12):
            raise ValueError(f"z below the bed (z < -d = {-self.depth}): min z = {za.min()}")
        return np.clip(za, -self.depth, 0.0) + self.depth

    def U(self, z: ArrayLike) -> FloatArray:
        """Current velocity U(z) [m/s]; held at U(0) above the still surface."""
        s = self._s(z)
        d, us = self.depth, self.surface_velocity
        if self.kind in ("none",):
            return np.zeros_like(s)
        if self.kind == "uniform":
            return np.full_like(s, us)
        if self.kind == "linear":  # U = U_s + Omega_s z, Omega_s = U_s/d (Section 3.2.2)
            return us * s / d
        if self.kind == "power":  # Eq. 30
            return us * (s / d) ** self.exponent
        assert self._interp is not None
        return np.asarray(self._interp(s - d), dtype=float)

    def dUdz(self, z: ArrayLike) -> FloatArray:
        """Shear U'(z) [1/s]; 0 above the still surface. For the power law it is infinite at the bed
        (n < 1); callers multiply it by quantities vanishing there (see rayleigh.py)."""
        za = np.asarray(z, dtype=float)
        s = self._s(za)
        d, us = self.depth, self.surface_velocity
        if self.kind in ("none", "uniform"):
            out = np.zeros_like(s)
        elif self.kind == "linear":
            out = np.full_like(s, us / d)
        elif self.kind == "power":
            with np.errstate(divide="ignore"):
                out = us * self.exponent / d * (s / d) ** (self.exponent - 1.0)
        else:
            assert self._interp is not None
            out = np.asarray(self._interp.derivative()(s - d), dtype=float)
        return np.where(za > 0.0, 0.0, out)

    # ---------------------------------------------------------------- properties
    @property
    def u_surface(self) -> float:
        return float(self.U(0.0))

    def range(self, n: int = 2001) -> tuple[float, float]:
        """(min U, max U) over the water column."""
        if self.kind == "table":
            vals = np.concatenate([np.asarray(self.table_u), self.U(np.linspace(-self.depth, 0.0, n))])
        else:
            vals = self.U(np.array([-self.depth, 0.0]))
        return float(vals.min()), float(vals.max())

    @property
    def depth_mean(self) -> float:
        """Depth-averaged current (1/d) integral U dz."""
        d = self.depth
        if self.kind == "none":
            return 0.0
        if self.kind == "uniform":
            return self.surface_velocity
        if self.kind == "linear":
            return 0.5 * self.surface_velocity
        if self.kind == "power":
            return self.surface_velocity / (1.0 + self.exponent)
        z = np.linspace(-d, 0.0, 4001)
        return float(np.trapezoid(self.U(z), z) / d)

    @property
    def needs_rayleigh(self) -> bool:
        """True when no closed-form dispersion relation applies (U'' != 0)."""
        return self.kind in ("power", "table")

    @property
    def stretch_exponent(self) -> float:
        """m of the bed-clustered variable s = d tau^m that makes U smooth in tau (rayleigh.py)."""
        if self.kind == "power":
            return 1.0 / self.exponent
        return 1.0


def validate_table(z_in: ArrayLike, u_in: ArrayLike, depth: float, source: str) -> tuple[FloatArray, FloatArray]:
    """Check a tabulated profile: equal lengths, >= 2 points, finite, z strictly increasing, covering
    [-d, 0] (within TABLE_COVER_TOL * d). Returns float arrays. `source` names the origin in errors."""
    z = np.asarray(z_in, dtype=float)
    u = np.asarray(u_in, dtype=float)
    if z.ndim != 1 or u.ndim != 1 or z.size != u.size:
        raise CurrentProfileError(f"{source}: z and U must be 1-D of equal length (got {z.shape}, {u.shape})")
    if z.size < 2:
        raise CurrentProfileError(f"{source}: a tabulated profile needs at least 2 points, got {z.size}")
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(u))):
        raise CurrentProfileError(f"{source}: non-finite value in the table")
    dz = np.diff(z)
    if np.any(dz <= 0.0):
        i = int(np.argmax(dz <= 0.0))
        raise CurrentProfileError(
            f"{source}: z must be strictly increasing (bed to surface); point {i + 2} (z = {z[i + 1]}) "
            f"does not exceed point {i + 1} (z = {z[i]})")
    tol = TABLE_COVER_TOL * depth
    if z[0] > -depth + tol or z[-1] < -tol or z[0] < -depth - tol or z[-1] > tol:
        raise CurrentProfileError(
            f"{source}: the table must span the water column from the bed z = {-depth} to the still "
            f"surface z = 0 (theory frame), got z from {z[0]} to {z[-1]}")
    z = z.copy()
    z[0], z[-1] = -depth, 0.0
    return z, u


def load_current_table(path: pathlib.Path | str, depth: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Read a tabulated current profile from a CSV file with two columns ``z,U`` (theory frame, z in m
    from -d to 0, U in m/s) and check it against the depth. Lines starting with '#' and one optional
    header line (non-numeric) are skipped. Errors name the file and line. Returns (table_z, table_u)
    for CurrentSpec."""
    zs, us = read_current_csv(path)
    validate_table(zs, us, depth, source=str(path))
    return zs, us


def read_current_csv(path: pathlib.Path | str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The rows of a ``z,U`` CSV profile (see load_current_table), checked for form and for z
    increasing, but not against a depth."""
    p = pathlib.Path(path)
    if not p.is_file():
        raise CurrentProfileError(f"{p}: current profile file not found")
    try:
        text = p.read_bytes().decode("utf-8")
    except UnicodeDecodeError as e:
        line = p.read_bytes().count(b"\n", 0, e.start) + 1
        raise CurrentProfileError(f"{p}:{line}: not UTF-8 text") from None
    zs: list[float] = []
    us: list[float] = []
    header_allowed = True
    if "\0" in text:
        raise CurrentProfileError(f"{p}:{text.count(chr(10), 0, text.index(chr(0))) + 1}: NUL byte in a text file")
    with io.StringIO(text, newline="") as fh:
        for lineno, row in enumerate(csv.reader(fh), start=1):
            if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
                continue
            if len(row) != 2:
                raise CurrentProfileError(f"{p}:{lineno}: expected 2 columns 'z,U', got {len(row)}")
            try:
                zv, uv = _csv_number(row[0]), _csv_number(row[1])
            except ValueError:
                if header_allowed:  # one header line before any data
                    header_allowed = False
                    continue
                raise CurrentProfileError(
                    f"{p}:{lineno}: expected two numbers 'z,U' (finite, decimal notation), got {row!r}") from None
            header_allowed = False
            if zs and zv <= zs[-1]:
                raise CurrentProfileError(
                    f"{p}:{lineno}: z = {zv} is not above the previous z = {zs[-1]}; z must increase "
                    f"monotonically from the bed (-d) to the surface (0)")
            zs.append(zv)
            us.append(uv)
    return tuple(zs), tuple(us)

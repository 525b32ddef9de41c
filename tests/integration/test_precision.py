"""Issue 5, precision: positions far from the origin (a 10x longer flume) lose nothing.

Positions are float64 on both backends and every pair offset is taken in double before it is
rounded to float (docs/engine.md, "Precision"); velocity, density and pressure are float32. What
a longer flume changes is only the magnitude of x. With float32 positions a particle at x = 220 m
would have a resolution of 1.5e-5 m, more than it moves in one step (u dt ~ 0.1 m/s x 1e-4 s),
so slow particles would stop; with float64 the resolution is 2.8e-14 m.

The test: a wave-on-current flume (open boundaries, damping, absorbing outlet) run as generated
(x from 0 to 18 m: the reference, whose positions carry the full double resolution of a short
flume) and the very same case translated by X = 220 m (the far end of a 220 m flume, ten times
the paper's 22 m). Tolerances (docs/engine.md):
- particle spacing: the nearest-neighbour distance of every fluid particle within 1e-3 dp of the
  reference (matched by id) at the end;
- surface gauges: eta at three stations within 1e-3 H of the reference at every output;
- the same particle accounting at the open boundaries (created, removed, counts).
Float32 rounding of the fields differs between the two runs only through the order of the
neighbour sums (cells are counted from domain_xmin, so the order is the same), so the
differences start at the float32 rounding level and grow chaotically (measured, dp = 0.06 m:
1.5e-5 dp and 5e-8 m after 1 s, 7.6e-4 dp after 2 s); the run is kept to 0.6 s for CI time.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.spatial import cKDTree

from postproc.gauges import surface_profile
from postproc.runconf import KernelParams, read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot, write_snapshot

from integration_lib import CASES, gencase, run_engine

SHIFT = 220.0
X_KEYS = ("domain_xmin", "domain_xmax", "inlet_x", "outlet_x", "outlet_strip_end", "damping_x0", "damping_x1")
STATIONS = np.array([4.0, 8.0, 12.0])
H = 0.1  # wave height of cases/regular_linear_wave.xml
T_END = 0.6


def shifted_copy(src: Path, dst: Path, shift: float) -> None:
    """The case directory `src` translated by `shift` in x (run.conf keys and particles)."""
    dst.mkdir(parents=True)
    lines = []
    for line in (src / "run.conf").read_text().splitlines():
        key, sep, value = line.partition("=")
        if sep and key.strip() in X_KEYS:
            line = f"{key.strip()} = {float(value) + shift!r}"
        lines.append(line)
    (dst / "run.conf").write_text("\n".join(lines) + "\n")
    for f in src.iterdir():
        if f.is_file() and f.name not in ("run.conf", "particles.bin", "inlet.dat"):
            (dst / f.name).write_bytes(f.read_bytes())
    if (src / "inlet.dat").exists():  # its one x coordinate: the end of an outlet strip ahead of the outlet
        text = []
        for line in (src / "inlet.dat").read_text().splitlines():
            key, sep, value = line.partition("=")
            if sep and key.strip() == "# outlet_strip_end":
                line = f"# outlet_strip_end = {float(value) + shift!r}"
            text.append(line)
        (dst / "inlet.dat").write_text("\n".join(text) + "\n")
    snap = read_snapshot(src / "particles.bin")
    fields = {name: np.array(values) for name, values in snap.fields.items()}
    fields["x"] = fields["x"] + shift
    write_snapshot(dst / "particles.bin", fields, time=snap.time, step=snap.step, particle_file=True)


@pytest.fixture(scope="module")
def pair(tmp_path_factory) -> tuple[Path, Path]:
    base = tmp_path_factory.mktemp("precision")
    ref = gencase(CASES / "regular_linear_wave.xml", base / "ref", "particles.dp=0.06",
                  "constants.c0=40", f"run.t_end={T_END}",
                  "run.dt_out=0.2", "current.kind=uniform", "current.surface_velocity=0.1",
                  "damping.components=z", "damping.beta=300")
    far = base / "far"
    shifted_copy(ref, far, SHIFT)
    run_engine(ref)
    run_engine(far)
    return ref, far


def nearest_distance(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    d, _ = cKDTree(np.column_stack([x, z])).query(np.column_stack([x, z]), k=2)
    return d[:, 1]


def test_spacing_matches_the_reference(pair: tuple[Path, Path]) -> None:
    ref, far = pair
    a = read_snapshot(list_snapshots(ref)[-1])
    b = read_snapshot(list_snapshots(far)[-1])
    dp = read_run_conf(ref / "run.conf").get_float("dp")
    assert a.time == pytest.approx(T_END) and b.time == pytest.approx(T_END)
    ia, ib = np.argsort(a["id"]), np.argsort(b["id"])
    assert np.array_equal(np.asarray(a["id"])[ia], np.asarray(b["id"])[ib]), "different particles"
    fa = np.asarray(a["type"])[ia] == 0
    da = nearest_distance(np.asarray(a["x"])[ia], np.asarray(a["z"])[ia])
    db = nearest_distance(np.asarray(b["x"])[ib] - SHIFT, np.asarray(b["z"])[ib])
    worst = np.max(np.abs(da - db)[fa]) / dp
    assert worst < 1e-3, f"nearest-neighbour distance differs by {worst:.2e} dp"


def test_gauges_match_the_reference(pair: tuple[Path, Path]) -> None:
    ref, far = pair
    params = KernelParams.from_conf(read_run_conf(ref / "run.conf"))
    worst = 0.0
    for pa, pb in zip(list_snapshots(ref), list_snapshots(far), strict=True):
        a, b = read_snapshot(pa), read_snapshot(pb)
        ea = surface_profile(a, STATIONS, params)
        eb = surface_profile(b, STATIONS + SHIFT, params)
        worst = max(worst, float(np.max(np.abs(ea - eb))))
    assert worst < 1e-3 * H, f"eta differs by {worst:.2e} m (bound {1e-3 * H:.1e} m)"


def test_same_open_boundary_accounting(pair: tuple[Path, Path]) -> None:
    ref, far = pair
    la = pd.read_csv(ref / "out" / "log.csv")
    lb = pd.read_csv(far / "out" / "log.csv")
    for col in ("n_fluid", "n_inlet", "n_outlet", "n_created", "n_removed", "n_inactive"):
        assert np.array_equal(la[col].to_numpy(), lb[col].to_numpy()), col

"""Issue 8: a run killed at any instant leaves complete files and restarts to the same result.

A coarse flume (dp = 0.06 m, 4.2 m long, d = 0.42 m; a regular wave on a 0.1 m/s current, Flather
absorption at the inlet and the outlet, a damping zone on vz) is run once uninterrupted and once
SIGKILLed at 3 random moments, restarted with --restart after each kill. After every kill, every
file under out/ with its final name is complete (snapshots: postproc's strict reader; the
checkpoint: its byte count and FNV-1a checksum; log.csv: whole rows); temporary files are the only
thing a kill may leave. At the end the gauge series (postproc.gauges over case.json's gauges) and
the final snapshot equal those of the uninterrupted run exactly (the CPU backend with the same
thread count is bit-identical, docs/engine.md "Restart"), and log.csv has the same rows (wall-time
columns aside), none twice.

The kill moments are random; the seed is printed on failure and can be fixed with WCF_KILL_SEED.
"""
from __future__ import annotations

import os
import random
import signal
import struct
import subprocess
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postproc.gauges import gauge_time_series, load_case_gauges
from postproc.runconf import KernelParams, read_run_conf
from postproc.snapshot import list_snapshots, read_snapshot

from integration_lib import engine_path, gencase, run_engine

CASE_XML = """<?xml version="1.0" encoding="UTF-8"?>
<case name="restart_flume" version="1">
  <description>Coarse short flume: waves on a current, absorbing inlet and outlet, damping.</description>
  <constants g="9.81" rho0="1000" c0_coef="10"/>
  <particles dp="0.06"/>
  <physics eos="morris" boundary="mdbc"/>
  <geometry kind="flume" length="4.2" depth="0.42" height="0.84"/>
  <waves kind="regular" order="1" height="0.06" period="1.2"/>
  <current kind="uniform" surface_velocity="0.1"/>
  <open_boundary buffer_layers="8" inlet_heights="3" inlet_sections="3"
                 inlet_absorption="flather" outlet_absorption="flather"/>
  <damping x0="3.0" x1="4.2" beta="300" components="z"/>
  <run t_end="1.0" dt_out="0.05"/>
  <gauges>
    <gauge name="eta_x1" x="1.0" kind="eta"/>
    <gauge name="eta_x2" x="2.0" kind="eta"/>
    <gauge name="vel_x2" x="2.0" z="0.2" kind="velocity"/>
  </gauges>
</case>
"""
# a checkpoint at every output time, so that a kill mid-run restarts from one after t = 0
ENGINE_ARGS = ("--threads", "1", "--progress", "0", "--checkpoint-every", "0")
N_KILLS = 3
WALL_COLUMNS = ["wall_s", "steps_per_s", "interactions_per_s"]
FNV_OFFSET, FNV_PRIME, MASK64 = 0xCBF29CE484222325, 1099511628211, (1 << 64) - 1


def fnv1a64(data: bytes) -> int:
    h = FNV_OFFSET
    for b in data:
        h = ((h ^ b) * FNV_PRIME) & MASK64
    return h


def checkpoint_time_step(path: Path) -> tuple[float, int]:
    """(t, step) of a checkpoint (docs/formats.md section 6: f64 at 56, u64 at 64)."""
    t, step = struct.unpack_from("<dQ", path.read_bytes(), 56)
    return t, step


def check_checkpoint(path: Path) -> None:
    """docs/formats.md section 6: magic, version, file_bytes, trailing FNV-1a 64 checksum."""
    data = path.read_bytes()
    assert data[:8] == b"WCFCKPT\0", f"{path}: bad magic"
    version, _, file_bytes = struct.unpack_from("<IIQ", data, 8)
    assert version == 2 and file_bytes == len(data), f"{path}: {len(data)} bytes, header {file_bytes}"
    (stored,) = struct.unpack_from("<Q", data, len(data) - 8)
    assert fnv1a64(data[:-8]) == stored, f"{path}: checksum mismatch"


def check_out_complete(case: Path) -> None:
    """Every file with its final name is complete; only *.tmp may be partial."""
    out = case / "out"
    for p in sorted(out.iterdir()):
        if p.name.endswith(".tmp"):
            assert p.name.startswith(("snap_", "checkpoint")), f"unexpected temporary {p.name}"
        elif p.name.startswith("snap_"):
            read_snapshot(p)  # strict: raises SnapshotError for a truncated/corrupt file
        elif p.name == "checkpoint.bin":
            check_checkpoint(p)
        elif p.name == "log.csv":
            text = p.read_text()
            assert text.endswith("\n"), "log.csv ends in a partial row"
            lines = text.splitlines()
            ncol = len(lines[0].split(","))
            assert all(len(row.split(",")) == ncol for row in lines[1:]), "log.csv has a short row"
        elif p.name == "run.log":
            assert p.read_text().endswith("\n"), "run.log ends in a partial line"
        else:
            pytest.fail(f"unexpected file in out/: {p.name}")


def gauges_of(case: Path) -> pd.DataFrame:
    params = KernelParams.from_conf(read_run_conf(case / "run.conf"))
    return gauge_time_series(list_snapshots(case), load_case_gauges(case), params)


@pytest.fixture(scope="module")
def cases(tmp_path_factory) -> tuple[Path, Path, float]:
    root = tmp_path_factory.mktemp("restart")
    xml = root / "restart_flume.xml"
    xml.write_text(CASE_XML)
    ref = gencase(xml, root / "ref")
    t0 = time.monotonic()
    run_engine(ref, *ENGINE_ARGS)
    wall = time.monotonic() - t0
    killed = gencase(xml, root / "killed")
    return ref, killed, wall


def test_killed_three_times_restarts_to_the_same_gauges(cases: tuple[Path, Path, float]) -> None:
    ref, case, wall = cases
    seed = int(os.environ.get("WCF_KILL_SEED", random.SystemRandom().randrange(1 << 30)))
    rng = random.Random(seed)
    info = f"(WCF_KILL_SEED={seed}; uninterrupted run {wall:.1f} s)"
    kills = 0
    for attempt in range(N_KILLS):
        restart = (case / "out" / "checkpoint.bin").exists()
        args = [str(engine_path()), str(case), *ENGINE_ARGS] + (["--restart"] if restart else [])
        proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        # a moment in the first 60 % of what is left of the run (each run continues the last)
        delay = rng.uniform(0.05, 0.6) * wall * (1.0 - 0.25 * attempt)
        try:
            proc.wait(timeout=delay)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        rc = proc.wait()
        err = proc.stderr.read() if proc.stderr else ""
        assert rc in (0, -signal.SIGKILL), f"run {attempt}: exit {rc} {info}\n{err[-2000:]}"
        check_out_complete(case)
    run_engine(case, *ENGINE_ARGS, "--restart")
    check_out_complete(case)
    assert kills >= 1, f"no run was killed {info}"
    assert not list((case / "out").glob("*.tmp")), "temporary files left after a complete run"

    g_ref, g_case = gauges_of(ref), gauges_of(case)
    assert len(g_ref) == 21, g_ref  # t = 0, 0.05, ..., 1
    pd.testing.assert_frame_equal(g_case, g_ref, check_exact=True, obj=f"gauges {info}")
    last_ref, last = read_snapshot(list_snapshots(ref)[-1]), read_snapshot(list_snapshots(case)[-1])
    assert last.time == last_ref.time and last.step == last_ref.step
    for name in ("id", "type", "x", "z", "vx", "vz", "rho", "p"):
        assert np.array_equal(last[name], last_ref[name]), f"final snapshot field {name} differs {info}"

    log_ref = pd.read_csv(ref / "out" / "log.csv").drop(columns=WALL_COLUMNS)
    log = pd.read_csv(case / "out" / "log.csv").drop(columns=WALL_COLUMNS)
    assert not log["step"].duplicated().any(), f"log.csv has a row twice {info}"
    pd.testing.assert_frame_equal(log, log_ref, check_exact=True, obj=f"log.csv {info}")
    assert (log_ref["n_created"].iloc[-1] > 0) and (log_ref["n_inactive"].iloc[-1] > 0)
    run_log = (case / "out" / "run.log").read_text()
    assert "restart " in run_log and "finished" in run_log


def kill_after_snapshots(case: Path, args: list[str], n: int, timeout: float) -> None:
    """Run the engine and SIGKILL it once snap_<n>.bin exists (fails if the run ends first)."""
    proc = subprocess.Popen([str(engine_path()), str(case), *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    target, t0 = case / "out" / f"snap_{n:05d}.bin", time.monotonic()
    while not target.exists():
        assert proc.poll() is None, f"the run ended (exit {proc.returncode}) before {target.name}"
        assert time.monotonic() - t0 < timeout, f"no {target.name} after {timeout:.0f} s"
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()


@pytest.mark.parametrize("every, after_t0", [("0", True), ("1e9", False)])
def test_checkpoint_every_sets_where_a_killed_run_resumes(cases: tuple[Path, Path, float], tmp_path: Path,
                                                          every: str, after_t0: bool) -> None:
    """--checkpoint-every 0: the checkpoint follows every output time; a wall interval longer than
    the run: only the t = 0 one exists when the run is killed (then --restart redoes the run from
    t = 0 and still ends with the uninterrupted run's final snapshot)."""
    ref, _, wall = cases
    case = gencase(ref.parent / "restart_flume.xml", tmp_path / "case")
    args = ["--threads", "1", "--progress", "0", "--checkpoint-every", every]
    kill_after_snapshots(case, [*args, "--no-fsync"], 8, timeout=20 * wall + 30)
    check_out_complete(case)
    t, step = checkpoint_time_step(case / "out" / "checkpoint.bin")
    if after_t0:
        assert step > 0 and t >= 7 * 0.05 - 1e-9, (t, step)
    else:
        assert (t, step) == (0.0, 0), (t, step)
    run_engine(case, *args, "--restart")
    last_ref, last = read_snapshot(list_snapshots(ref)[-1]), read_snapshot(list_snapshots(case)[-1])
    assert last.step == last_ref.step and np.array_equal(last["x"], last_ref["x"])

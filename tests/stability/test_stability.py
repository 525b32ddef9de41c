"""CI-size stability checks (docs/stability.md): an instability ends with exit 3, a message naming
the particle and the time, and finite snapshots up to it; a low speed of sound and coarse particles
stay stable with bounded errors; a blocked opposing current is refused by gencase.
Each engine run is a few thousand steps on ~500-2400 particles: the four tests took 129 s on the
shared 2-core machine under a load average of 9 (mostly waiting for a core)."""
from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from postproc.snapshot import list_snapshots, read_snapshot


def test_cfl_far_too_large_ends_with_exit_3_and_finite_snapshots(stab, engine, tmp_path):
    # dam break (0.3 m x 0.6 m, dp 0.02) with the paper's weak viscosity alpha 0.01: CFL 1 is far too large
    pt = stab.LadderPoint("cfl", "1.0", stab.DAMBREAK, ("particles.dp=0.02", "physics.visc_alpha=0.01",
                                                        "physics.cfl=1.0", "run.t_end=1.0", "run.dt_out=0.05"), 600)
    o = stab.run_point(pt, tmp_path, engine, threads=1)
    assert o.status == "failed" and o.rc == 3, o
    assert o.fault and o.particle is not None and 0.0 < o.t_fail < 1.0 and o.x is not None
    assert f"particle id {o.particle}" in o.message and "snapshots written so far are kept" in o.message
    # the snapshots before the failure are all there, readable and finite, and none after it
    assert o.snapshots == math.floor(o.t_fail / 0.05 + 1e-9) + 1 and o.snapshots_finite is True
    times = [read_snapshot(p).time for p in list_snapshots(o.case_dir)]
    assert times[-1] <= o.t_fail
    lag = np.asarray(times) - 0.05 * np.arange(len(times))  # written at the first step past k dt_out
    assert np.all(lag >= -1e-9) and np.all(lag < 2e-3), lag
    assert o.message.split("wcf-engine: ", 1)[1] in (tmp_path / "cfl_1.0" / "out" / "run.log").read_text()
    # the same case at CFL 0.2 passes the time where CFL 1 failed: the failure is the time step's
    ok = stab.run_point(stab.LadderPoint("cfl", "0.2", stab.DAMBREAK,
                                         ("particles.dp=0.02", "physics.visc_alpha=0.01", "physics.cfl=0.2",
                                          f"run.t_end={o.t_fail + 0.02:.4f}", "run.dt_out=0.05"), 600),
                        tmp_path, engine, threads=1)
    assert ok.status == "stable" and ok.snapshots_finite is True, ok


def test_low_c0_still_water_stays_hydrostatic(stab, engine, tmp_path):
    # c0 = 5 sqrt(g d) (d = 0.5 m: 11.1 m/s), Morris EOS: hydrostatic density rho0 (1 + g (d - z) / c0^2)
    # varies by 4 % over the depth; after 1 s it must hold within 0.5 % of rho0, velocities < 5 % sqrt(g d)
    pt = stab.LadderPoint("low_c0", "5", stab.TANK, ("particles.dp=0.025", "constants.c0_coef=5",
                                                     "run.t_end=1", "run.dt_out=0.25"), 600)
    o = stab.run_point(pt, tmp_path, engine, threads=1)
    assert o.status == "stable" and o.snapshots == 5 and o.snapshots_finite is True, o
    s = read_snapshot(list_snapshots(o.case_dir)[-1])
    assert s.time == pytest.approx(1.0)
    fl = s["type"] == 0
    d, g = 0.5, 9.81
    c0 = 5 * math.sqrt(g * d)
    rho_h = 1000.0 * (1.0 + g * (d - s["z"][fl]) / c0**2)
    assert np.abs(s["rho"][fl] - rho_h).max() < 5.0  # kg/m^3 (0.5 % of rho0; the variation is 43 kg/m^3)
    assert np.hypot(s["vx"][fl], s["vz"][fl]).max() < 0.05 * math.sqrt(g * d)
    assert o.v_max is not None and o.v_max < 0.05 * math.sqrt(g * d), o  # over every snapshot, not the last


def test_coarse_current_flume_is_stable_with_mass_balance(stab, engine, tmp_path):
    # test 4a (uniform 0.1 m/s current) at d/dp = 10 for 2 s: particles enter and leave, the engine's
    # mass bookkeeping closes exactly and the fluid volume drifts by less than 1 %
    pt = stab.LadderPoint("coarse", "d/dp=10", stab.T4A, ("particles.dp=0.15", "geometry.length=10.95",
                                                          "run.t_end=2", "run.dt_out=0.5"), 600)
    o = stab.run_point(pt, tmp_path, engine, threads=1)
    assert o.status == "stable" and o.snapshots == 5 and o.snapshots_finite is True, o
    assert o.t_reached == pytest.approx(2.0)
    assert o.mass_through > 0.0  # fluid did cross both boundaries
    assert abs(o.balance_residual) < 1e-9
    assert abs(o.volume_drift) < 0.01 and abs(o.level_drift_m) < 0.015  # 1 % of d / 0.1 dp


def test_opposing_current_at_blocking_is_refused(stab, tmp_path):
    def gencase(u: float) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "gencase", "inspect", str(stab.T12),
                               "--set", f"current.surface_velocity={u}"], capture_output=True, text=True,
                              env=stab.gencase_env())

    ok = gencase(-0.3)
    assert ok.returncode == 0, ok.stderr
    bad = gencase(-0.5)
    assert bad.returncode != 0
    msg = bad.stderr
    assert "test12_focused_power_opposing.xml:12" in msg and "blocked by the current" in msg
    assert "Hz" in msg and "U + c_g" in msg


def test_points_run_in_parallel_keep_ladder_order_and_are_written_as_they_end(stab, tmp_path):
    # run_points with jobs=3 over four points whose "runs" end in reverse order (the first
    # sleeps longest): stability.csv is rewritten as each ends, and lists the points in ladder
    # order; stable points' case directories are removed, a failed one's kept.
    import csv
    import threading
    import time

    pts = [stab.LadderPoint("cfl", str(k), stab.DAMBREAK, (), 60) for k in range(4)]
    running, peak, lock = [0], [0], threading.Lock()

    def fake_run(pt, work, engine, threads, backend):
        with lock:
            running[0] += 1
            peak[0] = max(peak[0], running[0])
        time.sleep(0.1 * (4 - int(pt.label)))
        d = work / f"case{pt.label}"
        d.mkdir(parents=True)
        with lock:
            running[0] -= 1
        if pt.label == "2":
            return stab.Outcome(axis=pt.axis, label=pt.label, status="failed", fault="NaN", t_fail=0.5,
                                step_fail=10, particle=7, x=0.1, z=0.2, case_dir=str(d))
        return stab.Outcome(axis=pt.axis, label=pt.label, status="stable", case_dir=str(d))

    rows = stab.run_points(pts, tmp_path / "cases", tmp_path / "no-engine", None, None, 3,
                           keep=False, out=tmp_path, run=fake_run)
    assert [r.label for r in rows] == ["0", "1", "2", "3"]
    assert peak[0] == 3
    with open(tmp_path / "stability.csv", newline="", encoding="utf-8") as f:
        assert [r["label"] for r in csv.DictReader(f)] == ["0", "1", "2", "3"]
    assert sorted(p.name for p in (tmp_path / "cases").iterdir()) == ["case2"]


def test_mid_scale_runs_dp_005_at_the_dp_002_viscosity_and_a_points_own_c0_wins(stab):
    """The `mid` scale (docs/stability.md): the paper's focus timing at dp 0.05 m with c0 43.8 m/s, except
    where the point itself sets c0 (the low-c0 ladder); checked on what gencase reads, not on the text."""
    def inspect(pt) -> str:
        sets = [a for o in pt.overrides for a in ("--set", o)]
        r = subprocess.run([sys.executable, "-m", "gencase", "inspect", str(pt.xml), *sets],
                           capture_output=True, text=True, env=stab.gencase_env())
        assert r.returncode == 0, r.stderr
        return r.stdout

    lad = stab.ladders("mid")
    steep = next(p for p in lad["steepness"] if p.label == "A_f=0.5 m")
    out = inspect(steep)
    assert "c0 = 43.8 m/s" in out and "h = 0.1061 m" in out, out  # h = 1.5 dp at dp 0.05
    low = next(p for p in lad["low_c0"] if p.label.startswith("c0=5sqrt"))
    assert "c0 = 19.18 m/s" in inspect(low)
    # the paper's focus at 16 s is inside every focused point's run
    assert all("run.t_end=18" in p.overrides for a in ("steepness", "opposing") for p in lad[a])
    # the focus scale keeps the case's c0
    assert "c0 = 109.6 m/s" in inspect(next(p for p in stab.ladders("focus")["steepness"] if p.label == "A_f=0.5 m"))


def test_timeout_option_sets_every_points_limit_and_refuses_nonsense(stab, tmp_path, monkeypatch):
    """`run --timeout S` replaces the scale's per-point limit (590 s at --scale device, sized for one
    device call) so the same points can run on a slower machine without being killed as 'hang'."""
    seen: list = []
    monkeypatch.setattr(stab, "run_points", lambda pts, *a, **k: seen.extend(pts) or [])
    base = ["run", "--scale", "device", "--axes", "coarse", "--out", str(tmp_path)]
    assert stab.main([*base, "--timeout", "7200"]) == 0
    assert len(seen) == 4 and all(p.timeout_s == 7200.0 for p in seen)
    seen.clear()
    assert stab.main(base) == 0
    assert len(seen) == 4 and all(p.timeout_s == 590.0 for p in seen)
    seen.clear()
    assert stab.main([*base, "--timeout", "0"]) == 2 and not seen


def test_set_option_adds_an_override_to_every_point(stab, tmp_path, monkeypatch):
    """`--set FIELD=VALUE` goes after each point's own overrides (so it wins where both set a
    field), on every point; a malformed one is refused before anything runs."""
    seen: list = []
    monkeypatch.setattr(stab, "run_points", lambda pts, *a, **k: seen.extend(pts) or [])
    base = ["run", "--scale", "focus", "--axes", "steepness,opposing", "--out", str(tmp_path)]
    extra = "open_boundary.inlet_vertical_velocity=continuity"
    assert stab.main([*base, "--set", extra]) == 0
    assert len(seen) == 12 and all(p.overrides[-1] == extra for p in seen)
    assert all(extra not in p.overrides for a in ("steepness", "opposing") for p in stab.ladders("focus")[a])
    seen.clear()
    assert stab.main([*base, "--set", "novalue"]) == 2 and not seen


def test_snapshot_checks_find_the_fastest_fluid_particle_and_the_first_non_finite_field(stab, tmp_path):
    # three snapshots: the fastest fluid particle (|v| = 5 m/s, a 3-4-5 triangle) is in the second, a
    # faster boundary particle (type 1) in the third must not count; then a NaN in vz is named
    from postproc.snapshot import write_snapshot

    out = tmp_path / "case" / "out"
    out.mkdir(parents=True)

    def snap(k, vx, vz, types):
        n = len(vx)
        write_snapshot(out / f"snap_{k:05d}.bin", {"id": np.arange(n, dtype=np.uint32), "type": np.asarray(types, np.uint8),
                       "x": np.arange(n, dtype=float), "z": 0.5 + np.arange(n, dtype=float), "vx": np.asarray(vx, float),
                       "vz": np.asarray(vz, float), "rho": np.full(n, 1000.0), "p": np.zeros(n)}, time=0.1 * k, step=k)

    snap(0, [0.0, 1.0, 0.0], [0.0, 0.0, 2.0], [0, 0, 0])
    snap(1, [0.0, 3.0, 0.0], [0.0, 4.0, 1.0], [0, 0, 0])
    snap(2, [9.0, 0.0, 0.0], [9.0, 1.0, 0.0], [1, 0, 0])
    n, finite, bad, fastest, p999 = stab.snapshot_checks(tmp_path / "case")
    assert (n, finite, bad) == (3, True, "")
    assert fastest == pytest.approx((5.0, 0.1, 1.0, 1.5))
    assert p999 is not None and 1.0 < p999 < 5.0  # of three particles, the top 0.1 % interpolates 1 .. 5
    snap(3, [0.0, 0.0, 0.0], [0.0, float("nan"), 0.0], [0, 0, 0])
    n, finite, bad, _, _ = stab.snapshot_checks(tmp_path / "case")
    assert (n, finite, bad) == (4, False, "snap_00003.bin:vz")


def test_one_fast_particle_sets_the_fastest_but_not_the_999th_percentile(stab, tmp_path):
    # 2,001 fluid particles at 0.1 m/s and one at 5 m/s (a crest's tip, an inlet particle): v_max 5 m/s,
    # the 99.9th percentile 0.1 m/s; noise over 1 % of the fluid at 2 m/s raises the percentile to 2 m/s
    from postproc.snapshot import write_snapshot

    out = tmp_path / "case" / "out"
    out.mkdir(parents=True)
    n = 2002
    for k, (n_fast, v_fast) in enumerate([(1, 5.0), (25, 2.0)]):
        vx = np.full(n, 0.1)
        vx[:n_fast] = v_fast
        write_snapshot(out / f"snap_{k:05d}.bin", {"id": np.arange(n, dtype=np.uint32), "type": np.zeros(n, np.uint8),
                       "x": np.linspace(0, 1, n), "z": np.full(n, 0.5), "vx": vx, "vz": np.zeros(n),
                       "rho": np.full(n, 1000.0), "p": np.zeros(n)}, time=0.1 * k, step=k)
        _, _, _, fastest, p999 = stab.snapshot_checks(tmp_path / "case")
        assert fastest[0] == pytest.approx(5.0)
        assert p999 == pytest.approx(0.1 if k == 0 else 2.0)

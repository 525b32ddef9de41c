"""Campaign progress with an ETA: per running case (simulated time / t_end from its growing out/log.csv,
%, engine ETA) and for the whole campaign; and the figures step after the summary."""
from __future__ import annotations

import json
import os
import re
import stat
from pathlib import Path

import pytest

from campaign_testlib import ROOT, TINY, campaign, run_campaign

HEADER = "time,step,dt,n_fluid,wall_s,steps_per_s\n"


def fake_case(d: Path, t_end: float) -> Path:
    (d / "out").mkdir(parents=True)
    (d / "case.json").write_text(json.dumps({"config": {"run": {"t_end": t_end}}}))
    return d


def append(d: Path, text: str) -> None:
    with open(d / "out" / "log.csv", "a", encoding="utf-8") as f:
        f.write(text)


def test_case_progress_follows_a_growing_log(tmp_path: Path) -> None:
    d = fake_case(tmp_path / "c", t_end=10.0)
    assert campaign.case_progress(d) is None                      # engine not started
    append(d, HEADER)
    assert campaign.case_progress(d) is None                      # header only
    append(d, "0,0,0,100,0.0001,0\n")
    p = campaign.case_progress(d)
    assert p.t == 0 and p.fraction == 0 and p.remaining_s is None  # no rate yet
    append(d, "2.5,1000,0.0025,100,30.0,33.3\n")
    p = campaign.case_progress(d)
    assert (p.t, p.t_end, p.wall_s) == (2.5, 10.0, 30.0)
    assert p.fraction == pytest.approx(0.25) and p.remaining_s == pytest.approx(90.0)  # 30 s * 7.5 / 2.5
    append(d, "5.0,2000,0.0025,100,70.0")                        # a row still being written: ignored
    assert campaign.case_progress(d).t == 2.5
    append(d, ",20.0\n" + "".join(f"{5 + k * 0.01:.2f},{2000 + k},0.0025,100,{70 + k * 0.1:.1f},20\n"
                                   for k in range(1, 200)))       # longer than the 4 kB tail read
    p = campaign.case_progress(d)
    assert p.t == pytest.approx(6.99) and p.remaining_s == pytest.approx(89.9 * 3.01 / 6.99)
    assert campaign.engine_progress(d) == f"t = 6.99/10 s (70%), engine ETA {campaign.fmt_s(89.9 * 3.01 / 6.99)}"


def test_progress_report_and_overall_eta(tmp_path: Path) -> None:
    a = fake_case(tmp_path / "a", t_end=10.0)
    append(a, HEADER + "0,0,0,1,0,0\n4,10,0.1,1,40,1\n")         # 40 % after 40 s: 60 s to go
    fake_case(tmp_path / "b", t_end=10.0)                         # b: gencase done, engine not started
    A = campaign.CaseSpec("a", "/x/a.xml", (), weight=100.0)
    B = campaign.CaseSpec("b", "/x/b.xml", (), weight=100.0)
    C = campaign.CaseSpec("c", "/x/c.xml", (), weight=200.0)
    lines = campaign.progress_report(tmp_path, [(1, A, 1000.0), (2, B, 1040.0)], [C], [], jobs=2,
                                     total=3, now=1050.0)
    assert lines[0] == "  [1/3] a running 50 s: t = 4/10 s (40%), engine ETA 60 s"
    assert lines[1] == "  [2/3] b running 10 s"
    # no case finished: the rate comes from a's projection (50 + 60 s per 100 units = 1.1 s/unit);
    # left: a 60 s, b 110 - 10 s, c 220 s, over 2 jobs
    assert lines[2] == f"  campaign: 0 of 3 finished, 2 running, 1 waiting; ETA {campaign.fmt_s((60 + 100 + 220) / 2)}"
    eta = campaign.eta_seconds([200.0], [(100.0, 50.0, 60.0), (100.0, 10.0, None)], [(100.0, 100.0)], jobs=1)
    assert eta == pytest.approx(60 + 90 + 200)                     # a finished case's rate wins: 1 s/unit


def test_campaign_prints_progress_of_a_slow_engine_and_makes_figures(tmp_path: Path) -> None:
    """A stand-in engine that writes log.csv rows slowly, then runs the real engine."""
    real = os.environ.get("WCF_ENGINE", str(ROOT / "build" / "engine" / "wcf-engine"))
    fake = tmp_path / "slow-engine"
    fake.write_text("#!/bin/sh\nd=\"$1\"\nmkdir -p \"$d/out\"\n"
                    f"printf '{HEADER.strip()}\\n0,0,0,1,0,0\\n' > \"$d/out/log.csv\"\n"
                    "sleep 1; printf '0.01,10,0.001,1,1.0,10\\n' >> \"$d/out/log.csv\"\n"
                    "sleep 1; printf '0.02,20,0.001,1,2.0,10\\n' >> \"$d/out/log.csv\"\n"
                    f"sleep 1; exec {real} \"$@\"\n")
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    out = tmp_path / "run"
    args = [a for a in TINY if a != str(ROOT / "cases" / "dam_break.xml")]
    args[args.index("--progress-every") + 1] = "0.25"
    r = run_campaign(*args, "--no-vtk", "--out", str(out), env={"WCF_ENGINE": str(fake)})
    assert r.returncode == 0, r.stdout + r.stderr
    hits = re.findall(r"^  \[1/1\] still_water running [\d.]+ s: t = (0\.0[12])/0\.05 s \((\d+)%\), engine ETA "
                      r"([\d.]+) s$", r.stdout, re.M)
    assert hits, r.stdout
    for t, pct, eta in hits:   # 0.01 s after 1 s of engine wall time: 4 s to go; 0.02 after 2 s: 3 s
        assert int(pct) == round(100 * float(t) / 0.05) and float(eta) == pytest.approx(
            {"0.01": 4.0, "0.02": 3.0}[t], abs=0.5)
    assert re.search(r"^  campaign: 0 of 1 finished, 1 running, 0 waiting; ETA \d", r.stdout, re.M), r.stdout
    # figures after the summary: none of these is a paper case, so every figure is skipped, with reasons
    assert re.search(r"^campaign: figures \(none: no paper case has its data\) in .*figures", r.stdout, re.M)
    log = (out / "logs" / "figures.log").read_text()
    assert "fig08: skipped: no case test01" in log and "0 of 14 figures made" in log

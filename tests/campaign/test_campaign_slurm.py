"""scripts/campaign --slurm against a real single-node Slurm (slurm-wlm + munge, set up and started by
scripts/slurm-local-setup): a tiny campaign runs as a job array through sbatch to completion."""
from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess

import pytest

from campaign_testlib import ROOT, TINY, done, need, read_summary, run_campaign


@pytest.fixture(scope="module")
def slurm() -> None:
    """Install (if missing) and start munge + Slurm; every wait bounded."""
    if os.geteuid() != 0:
        need(shutil.which("sbatch") is not None and subprocess.run(
            ["sinfo", "-h"], capture_output=True, timeout=30).returncode == 0,
            "no running Slurm (sbatch/sinfo) and not root to set one up with scripts/slurm-local-setup")
        return
    try:
        r = subprocess.run(["bash", str(ROOT / "scripts" / "slurm-local-setup")], capture_output=True,
                           text=True, timeout=600)
    except subprocess.TimeoutExpired as e:
        need(False, f"scripts/slurm-local-setup did not finish in {e.timeout} s")
        return
    need(r.returncode == 0, f"scripts/slurm-local-setup failed (exit {r.returncode}):\n{r.stdout}{r.stderr}")


def test_tiny_campaign_through_sbatch(slurm, tmp_path):
    out = tmp_path / "run"
    r = run_campaign(*TINY, "--no-vtk", "--slurm", "--wait", "--wait-timeout", "240", "--cpus-per-task", "1",
                     "--out", str(out), timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    job = (out / "slurm" / "jobid").read_text().strip()
    assert re.fullmatch(r"\d+", job)
    assert f"submitted {out / 'slurm' / 'campaign.sbatch'} as job {job} (2 array tasks)" in r.stdout
    for i, name in enumerate(["still_water", "dam_break"]):
        rec = done(out, name)
        assert rec["status"] == "done" and rec["backend"] == "cpu"
        assert rec["host"] == socket.gethostname()
        assert (out / "logs" / f"{name}.log").read_text().count("exit 0 after") >= 4
        assert (out / "logs" / f"slurm-{job}_{i}.out").exists()   # the array task's own output
        assert "1 threads" in rec["card"]                         # --threads 1 from the campaign
    rows = read_summary(out)
    assert [(x["case"], x["status"]) for x in rows] == [("still_water", "done"), ("dam_break", "done")]
    # Slurm's own view: every array task completed with exit code 0
    show = subprocess.run(["scontrol", "show", "job", job], capture_output=True, text=True, timeout=30)
    if show.returncode == 0:   # job records are kept MinJobAge = 300 s by the local configuration
        states = re.findall(r"JobState=(\S+)", show.stdout)
        assert states and set(states) == {"COMPLETED"}, show.stdout
        assert set(re.findall(r"ExitCode=(\S+)", show.stdout)) == {"0:0"}
    # submitted again: every case is done, nothing is submitted
    r = run_campaign(*TINY, "--no-vtk", "--slurm", "--wait", "--wait-timeout", "60", "--out", str(out), timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "every case is done" in r.stdout and "submitted" not in r.stdout
    assert (out / "slurm" / "jobid").read_text().strip() == job


def test_failed_array_task_is_reported(slurm, tmp_path):
    out = tmp_path / "run"
    r = run_campaign(*TINY, "--no-vtk", "--set", "dam_break:particles.dp=-1", "--slurm", "--wait",
                     "--wait-timeout", "240", "--out", str(out), timeout=300)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "1 not done (dam_break)" in r.stdout
    assert (out / "dam_break" / ".failed").exists() and done(out, "still_water")["status"] == "done"
    assert {x["case"]: x["status"] for x in read_summary(out)} == {"still_water": "done",
                                                                    "dam_break": "failed (gencase)"}

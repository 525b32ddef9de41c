"""Helpers of the campaign tests: run scripts/campaign, tiny case lists, and the rule for tests that
need system software (Slurm, ParaView): fail in CI or as root when it is missing, skip otherwise."""
from __future__ import annotations

import csv
import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CAMPAIGN = ROOT / "scripts" / "campaign"


def _load_campaign():
    """scripts/campaign.py as the module ``wcf_campaign`` (it is a script, not a package)."""
    spec = importlib.util.spec_from_file_location("wcf_campaign", ROOT / "scripts" / "campaign.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["wcf_campaign"] = mod
    spec.loader.exec_module(mod)
    return mod


campaign = _load_campaign()

# Two tank cases that run in seconds at dp = 0.1 m (t_end 0.05 s: 3 snapshots); one engine thread each.
TINY = ["--case-files", str(ROOT / "cases" / "still_water.xml"), str(ROOT / "cases" / "dam_break.xml"),
        "--dp", "0.1", "--t-end", "0.05", "--backend", "cpu", "--threads", "1", "--progress-every", "0"]


def run_campaign(*args: str, env: dict | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    """scripts/campaign ARGS, output captured (bounded by ``timeout``)."""
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run([str(CAMPAIGN), *args], capture_output=True, text=True, timeout=timeout, env=e)


def read_summary(out: Path) -> list[dict]:
    with open(out / "summary.csv", newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def done(out: Path, name: str) -> dict:
    return json.loads((out / name / ".done").read_text(encoding="utf-8"))


def need(ok: bool, reason: str) -> None:
    """Missing system software: a failure under CI=true or as root (the set-up should have installed
    it), a skip with the reason for a developer who is not root."""
    if ok:
        return
    if os.environ.get("CI") == "true" or os.geteuid() == 0:
        pytest.fail(reason)
    pytest.skip(f"{reason} (not root: run scripts/install-test-deps as root)")

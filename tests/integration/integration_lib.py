"""Helpers for end-to-end tests: gencase -> engine -> postproc on real cases."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def engine_path() -> Path:
    """The CPU engine built by `make engine` (override with WCF_ENGINE)."""
    path = Path(os.environ.get("WCF_ENGINE", ROOT / "build" / "engine" / "wcf-engine"))
    if not path.is_file():
        pytest.fail(f"engine not built: {path} is missing (run `make engine`, or set WCF_ENGINE)")
    return path


def gencase(case_xml: Path, out: Path, *overrides: str) -> Path:
    """Run gencase on a case file with --set overrides; returns the case directory."""
    cmd = [sys.executable, "-m", "gencase", str(case_xml), str(out), "--force"]
    for o in overrides:
        cmd += ["--set", o]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, f"gencase failed:\n{res.stderr}"
    return out


def run_engine(case_dir: Path, *args: str, expect_rc: int = 0,
               durable: bool = False) -> subprocess.CompletedProcess:
    """Run the engine on a case directory. The tests' tiny cases write many outputs, so by
    default without fsync (--no-fsync: files are still complete or absent after a kill, only the
    crash durability is dropped; docs/reliability.md)."""
    cmd = [str(engine_path()), str(case_dir), *args]
    if not durable:
        cmd.append("--no-fsync")
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == expect_rc, (
        f"engine exit {res.returncode} (expected {expect_rc})\nstdout:\n{res.stdout[-3000:]}\n"
        f"stderr:\n{res.stderr[-3000:]}")
    return res

CASES = ROOT / "cases"

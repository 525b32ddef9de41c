"""tests/stability: the CI-size checks of docs/stability.md, through scripts/stability.py's helpers."""
from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
for p in (ROOT / "gencase", ROOT / "postproc"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))


def _load_stability():
    spec = importlib.util.spec_from_file_location("wcf_stability", ROOT / "scripts" / "stability.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["wcf_stability"] = mod
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="session")
def stab():
    return _load_stability()


@pytest.fixture(scope="session")
def engine() -> Path:
    path = Path(os.environ.get("WCF_ENGINE", ROOT / "build" / "engine" / "wcf-engine"))
    if not path.is_file():
        pytest.fail(f"engine not built: {path} is missing (run `make engine`, or set WCF_ENGINE)")
    return path

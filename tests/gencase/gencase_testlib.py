"""Shared constants of the gencase tests (a module with a unique name, unlike conftest)."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def ensure_gencase_importable() -> None:
    """Import the real gencase package: installed (pip install -e gencase) or from the source tree.
    Without this, the project folder /work/main/gencase (no __init__.py) can shadow it as a namespace
    package when the repository root is on sys.path."""
    try:
        import gencase

        if getattr(gencase, "__file__", None):
            return
    except ImportError:
        pass
    for name in [m for m in sys.modules if m == "gencase" or m.startswith("gencase.")]:
        del sys.modules[name]
    sys.path.insert(0, str(ROOT / "gencase"))


ensure_gencase_importable()

# A minimal tank case; line numbers matter for the error tests (particles is on line 4).
MINIMAL = """<?xml version="1.0" encoding="UTF-8"?>
<case name="mini" version="1">
  <constants g="9.81" rho0="1000" c0_coef="10"/>
  <particles dp="0.02"/>
  <geometry kind="tank" length="0.4" depth="0.2" height="0.3"/>
  <run t_end="0.1" dt_out="0.01"/>
</case>
"""

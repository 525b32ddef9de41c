"""A tabulated current read from a CSV file named by <current file="...">."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gencase_testlib  # noqa: F401  (makes the real gencase importable)
from gencase.inlet import read_inlet
from gencase_testlib import ROOT

CASE = """<?xml version="1.0" encoding="UTF-8"?>
<case name="tab" version="1">
  <constants g="9.81" rho0="1000" c0_coef="10"/>
  <particles dp="0.1"/>
  <geometry kind="flume" length="2" depth="1.0" height="2"/>
  <current kind="table" file="{file}"/>
  <run t_end="0.5" dt_out="0.1"/>
</case>
"""


def gencase(tmp: Path, csv_text: str, file_attr: str = "prof.csv") -> subprocess.CompletedProcess:
    (tmp / "prof.csv").write_text(csv_text)
    (tmp / "case.xml").write_text(CASE.format(file=file_attr))
    return subprocess.run([sys.executable, "-m", "gencase", str(tmp / "case.xml"), str(tmp / "out")],
                          capture_output=True, text=True, cwd=ROOT / "gencase")


def test_profile_from_csv_reaches_current_file(tmp_path: Path) -> None:
    res = gencase(tmp_path, "z,U\n-1.0,0.0\n-0.5,0.04\n0.0,0.1\n")
    assert res.returncode == 0, res.stderr
    _, data = read_inlet(tmp_path / "out" / "current.dat")
    z, u = data[:, 0], data[:, 1]  # engine frame: bed at 0
    # the table's own points are reproduced exactly (engine z = theory z + d)
    assert np.interp([0.0, 0.5, 1.0], z, u) == pytest.approx([0.0, 0.04, 0.1], abs=1e-6)
    assert np.all(np.diff(u) >= -1e-12)  # PCHIP keeps a monotone table monotone


def test_non_monotone_file_names_its_line_and_writes_nothing(tmp_path: Path) -> None:
    res = gencase(tmp_path, "z,U\n-1.0,0.0\n-0.2,0.04\n-0.5,0.06\n0.0,0.1\n")
    assert res.returncode != 0
    assert "prof.csv:4" in res.stderr and "case.xml:6" in res.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("attr", ["../prof.csv", "/etc/passwd"])
def test_file_outside_the_case_folder_is_refused(tmp_path: Path, attr: str) -> None:
    res = gencase(tmp_path, "z,U\n-1.0,0.0\n0.0,0.1\n", attr)
    assert res.returncode != 0 and "inside its folder" in res.stderr
    assert not (tmp_path / "out").exists()

"""scripts/particle_noise.py: rms speed and rms w of a still tank's interior fluid particles only."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
from postproc_testlib import load_script  # noqa: E402

N = load_script("particle_noise")

sys.path.insert(0, str(ROOT / "postproc"))
from postproc.snapshot import read_snapshot, write_snapshot  # noqa: E402


def test_only_interior_fluid_counts(tmp_path, capsys):
    case = tmp_path / "tank"
    subprocess.run([str(ROOT / ".venv" / "bin" / "gencase"), str(ROOT / "cases" / "still_water.xml"), str(case),
                    "--set", "particles.dp=0.05"], check=True, capture_output=True)
    s = read_snapshot(case / "particles.bin")
    f = {k: np.array(s[k]) for k in ("id", "type", "x", "z", "vx", "vz", "rho")}
    h = json.loads((case / "case.json").read_text())["derived"]["h"]
    inner = (f["type"] == 0) & (f["x"] > 2 * h) & (f["x"] < 2.0 - 2 * h) & (f["z"] > 2 * h) & (f["z"] < 0.5 - 2 * h)
    assert inner.sum() > 50 and (~inner & (f["type"] == 0)).sum() > 50
    # interior: speed 5 mm/s (3, 4); near the walls, the bed, the surface and in the walls: 1 m/s
    f["vx"] = np.where(inner, 0.003, 1.0)
    f["vz"] = np.where(inner, 0.004, 1.0)
    (case / "out").mkdir(exist_ok=True)
    write_snapshot(case / "out" / "snap_00000.bin", f, time=0.5)
    assert N.main([str(case), "--name", "t"]) == 0
    rows = capsys.readouterr().out.strip().splitlines()
    assert rows[0] == "run,time_s,rms_speed_mps,rms_w_mps"
    name, t, speed, w = rows[1].split(",")
    assert name == "t" and float(t) == 0.5
    assert abs(float(speed) - 0.005) < 1e-8 and abs(float(w) - 0.004) < 1e-8

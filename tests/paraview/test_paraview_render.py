"""A run's VTK series (postproc vtk) opened by ParaView itself: pvpython (Debian's paraview +
python3-paraview) reads the .pvd offscreen under Xvfb, the point arrays are checked against the engine's
snapshot, and the rendered PNG must show the particles (not one colour)."""
from __future__ import annotations

import json
import os
import select
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "campaign"))
from campaign_testlib import need  # noqa: E402
from postproc import list_snapshots, read_snapshot  # noqa: E402

BIN = Path(sys.executable).parent
ENGINE = os.environ.get("WCF_ENGINE", str(ROOT / "build" / "engine" / "wcf-engine"))
PACKAGES = ["paraview", "python3-paraview", "xvfb", "xauth"]


@pytest.fixture(scope="module")
def pvpython() -> list[str]:
    """The command prefix that runs pvpython offscreen (installing the packages first when root)."""
    if os.geteuid() == 0:
        r = subprocess.run(["bash", str(ROOT / "scripts" / "install-test-deps"), *PACKAGES],
                           capture_output=True, text=True, timeout=900)
        need(r.returncode == 0, f"scripts/install-test-deps {' '.join(PACKAGES)} failed:\n{r.stdout}{r.stderr}")
    need(shutil.which("pvpython") is not None, "pvpython not found (Debian package python3-paraview)")
    need(shutil.which("Xvfb") is not None, "Xvfb not found (Debian package xvfb)")
    return ["pvpython", "--force-offscreen-rendering"]


@pytest.fixture(scope="module")
def display() -> str:
    """A private Xvfb server for the module (Debian's ParaView renders through X only). Xvfb picks a
    free display itself (-displayfd), which avoids xvfb-run -a's race with a server still shutting down
    on the same number ("bad X server connection. DISPLAY=:99")."""
    rfd, wfd = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(wfd), "-screen", "0", "800x600x24", "-nolisten", "tcp"],
                            pass_fds=(wfd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(wfd)
    try:
        ready, _, _ = select.select([rfd], [], [], 30.0)
        number = os.read(rfd, 64).decode().strip() if ready else ""
        need(number.isdigit(), "Xvfb did not report a display within 30 s")
        yield f":{number}"
    finally:
        os.close(rfd)
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


@pytest.fixture(scope="module")
def series(tmp_path_factory) -> Path:
    """A tiny still-water run (330 particles, t = 0 and 0.05 s) exported with postproc vtk."""
    case = tmp_path_factory.mktemp("pv") / "still"
    subprocess.run([str(BIN / "gencase"), str(ROOT / "cases" / "still_water.xml"), str(case),
                    "--set", "particles.dp=0.1", "--set", "run.t_end=0.05"], check=True, timeout=120)
    subprocess.run([ENGINE, str(case), "--threads", "1"], check=True, timeout=120, capture_output=True)
    subprocess.run([str(BIN / "postproc"), "vtk", str(case), "-q"], check=True, timeout=120)
    return case


def test_pvpython_reads_and_renders_the_series(pvpython, display, series, tmp_path):
    png = tmp_path / "render.png"
    for _attempt in range(3):
        r = subprocess.run([*pvpython, str(ROOT / "tests" / "paraview" / "render_check.py"),
                            str(series / "vtk" / "particles.pvd"), str(png)],
                           capture_output=True, text=True, timeout=180, env=dict(os.environ, DISPLAY=display))
        # Under CPU load this sandbox's X connection now and then fails to open (ParaView aborts with
        # "bad X server connection" before reading anything): that alone is retried, at most 3 times.
        if r.returncode == 0 or "bad X server connection" not in r.stderr:
            break
    assert r.returncode == 0, r.stdout + r.stderr
    report = json.loads(r.stdout.strip().splitlines()[-1])
    snaps = list_snapshots(series)
    last = read_snapshot(snaps[-1])
    assert report["times"] == pytest.approx([read_snapshot(s).time for s in snaps])
    assert report["points"] == last.n
    arrays = report["arrays"]
    for name, comps in (("velocity", 3), ("pressure", 1), ("density", 1), ("type", 1), ("id", 1)):
        assert name in arrays, (name, sorted(arrays))
        assert arrays[name]["tuples"] == last.n and arrays[name]["components"] == comps
    # the values ParaView read are the snapshot's
    rho = np.asarray(last.fields["rho"], dtype=np.float64)
    assert arrays["density"]["range"] == pytest.approx([rho.min(), rho.max()], rel=1e-6)
    assert arrays["id"]["range"] == [float(last.fields["id"].min()), float(last.fields["id"].max())]
    assert arrays["type"]["range"] == [0.0, 1.0]   # fluid and boundary in a tank
    # the picture: not all one colour, and a fair number of pixels away from the background (particles)
    import matplotlib.image as mpimg
    img = mpimg.imread(png)[..., :3]
    assert img.shape[:2] == (360, 640)
    colours = np.unique(img.reshape(-1, 3), axis=0)
    assert len(colours) > 10
    background = img[0, 0]
    drawn = np.any(np.abs(img - background) > 0.05, axis=-1).sum()
    assert drawn > 0.01 * img.shape[0] * img.shape[1], drawn

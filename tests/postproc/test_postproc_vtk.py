"""VTK export, read back with VTK's own XML reader; the .pvd parsed as plain XML."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from vtkmodules.util import numpy_support as ns
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

from postproc.cli import main
from postproc.snapshot import write_snapshot
from postproc.vtk_export import parse_types

from postproc_testlib import Tank, write_run_conf

TIMES = [0.0, 0.05, 0.1]


def mixed_fields(k: int, with_p: bool) -> dict[str, np.ndarray]:
    """20 particles: 10 fluid, 4 boundary, 3 inlet, 3 outlet, in shuffled order."""
    rng = np.random.default_rng(k)
    types = rng.permutation(np.repeat([0, 1, 2, 3], [10, 4, 3, 3])).astype(np.uint8)
    n = types.size
    f = {"id": rng.permutation(n).astype(np.uint32) + 100, "type": types, "x": rng.random(n) * 2,
         "z": rng.random(n), "vx": rng.normal(size=n), "vz": rng.normal(size=n),
         "rho": 1000 + rng.normal(size=n), "gx": rng.normal(size=n)}
    if with_p:
        f["p"] = rng.normal(size=n) * 100
    return f


def make_case(tmp: Path, with_p: bool, eos: str = "morris") -> tuple[Path, list[dict[str, np.ndarray]]]:
    case = tmp / "case"
    (case / "out").mkdir(parents=True)
    write_run_conf(case, Tank(), eos=eos, c0=20.0)
    fields = []
    for k, t in enumerate(TIMES):
        f = mixed_fields(k, with_p)
        write_snapshot(case / "out" / f"snap_{k:05d}.bin", f, time=t, step=10 * k)
        fields.append(f)
    return case, fields


def read_vtp(path: Path):  # type: ignore[no-untyped-def]
    r = vtkXMLPolyDataReader()
    r.SetFileName(str(path))
    r.Update()
    poly = r.GetOutput()
    pd = poly.GetPointData()
    arrays = {pd.GetArrayName(i): ns.vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    return poly, ns.vtk_to_numpy(poly.GetPoints().GetData()), arrays


def test_export_round_trip_and_pvd(tmp_path: Path) -> None:
    case, fields = make_case(tmp_path, with_p=True)
    out = tmp_path / "vtk"
    assert main(["vtk", str(case), "--out", str(out), "-q"]) == 0
    # the .pvd: one DataSet per snapshot, in order, with the snapshot times and relative names
    root = ET.parse(out / "particles.pvd").getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    ds = root.findall("./Collection/DataSet")
    assert [float(d.get("timestep")) for d in ds] == TIMES
    assert [d.get("file") for d in ds] == [f"snap_{k:05d}.vtp" for k in range(3)]
    for k, d in enumerate(ds):
        text = (out / d.get("file")).read_bytes()
        assert b'format="appended"' in text and b"<AppendedData" in text
        poly, pts, arr = read_vtp(out / d.get("file"))
        f = fields[k]
        assert poly.GetNumberOfPoints() == 20 and poly.GetNumberOfVerts() == 20
        np.testing.assert_array_equal(pts[:, 0], f["x"])
        np.testing.assert_array_equal(pts[:, 1], 0.0)
        np.testing.assert_array_equal(pts[:, 2], f["z"])
        assert set(arr) == {"velocity", "pressure", "density", "type", "id", "gx"}
        assert arr["velocity"].shape == (20, 3)
        np.testing.assert_array_equal(arr["velocity"][:, 0], f["vx"].astype(np.float32))
        np.testing.assert_array_equal(arr["velocity"][:, 1], 0.0)
        np.testing.assert_array_equal(arr["velocity"][:, 2], f["vz"].astype(np.float32))
        np.testing.assert_array_equal(arr["pressure"], f["p"].astype(np.float32))  # passed through
        np.testing.assert_array_equal(arr["density"], f["rho"].astype(np.float32))
        np.testing.assert_array_equal(arr["type"], f["type"])
        np.testing.assert_array_equal(arr["id"], f["id"])


@pytest.mark.parametrize("eos", ["morris", "tait"])
def test_pressure_from_eos_when_snapshot_lacks_p(tmp_path: Path, eos: str) -> None:
    case, fields = make_case(tmp_path, with_p=False, eos=eos)
    out = tmp_path / "vtk"
    assert main(["vtk", str(case), "--out", str(out), "-q"]) == 0
    _, _, arr = read_vtp(out / "snap_00001.vtp")
    rho = fields[1]["rho"].astype(np.float32).astype(np.float64)
    c0, rho0 = 20.0, 1000.0
    expect = c0**2 * (rho - rho0) if eos == "morris" else c0**2 * rho0 / 7 * ((rho / rho0) ** 7 - 1)  # Eq. 12 / 11
    np.testing.assert_allclose(arr["pressure"], expect, rtol=1e-5, atol=1e-3)


def test_type_selection(tmp_path: Path) -> None:
    case, fields = make_case(tmp_path, with_p=True)
    out = tmp_path / "vtk"
    assert main(["vtk", str(case), "--out", str(out), "--types", "fluid,outlet", "-q"]) == 0
    poly, pts, arr = read_vtp(out / "snap_00002.vtp")
    f = fields[2]
    keep = np.isin(f["type"], [0, 3])
    assert poly.GetNumberOfPoints() == 13 and poly.GetNumberOfVerts() == 13
    assert set(np.unique(arr["type"])) == {0, 3}
    np.testing.assert_array_equal(arr["id"], f["id"][keep])
    np.testing.assert_array_equal(pts[:, 0], f["x"][keep])


def test_bad_type_name_and_missing_conf(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(ValueError, match="unknown particle type 'water'"):
        parse_types("fluid,water")
    case, _ = make_case(tmp_path, with_p=False)
    (case / "run.conf").unlink()
    assert main(["vtk", str(case), "--out", str(tmp_path / "v"), "-q"]) == 1
    assert "snap_00000.bin: has no 'p' field; computing it from rho needs run.conf" in capsys.readouterr().err

"""Particle generation, particle file, run.conf and case.json of a generated case directory."""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from gencase_testlib import MINIMAL, ROOT
from gencase.particles_io import FIELD_DTYPES, HEADER, decode, read_snapshot
from gencase.runconf import KEYS, parse_run_conf

G, RHO0 = 9.81, 1000.0


def generate(run_cli, case: Path, out: Path, *sets: str) -> Path:
    args = [str(case), str(out)]
    for s in sets:
        args += ["--set", s]
    rc, _, err = run_cli(*args)
    assert rc == 0, err
    return out


def tank_boundary_count(nx: int, nw: int, nl: int) -> int:
    """Bed under the tank and the corners (nl rows of nx + 2 nl) plus two walls of nl x nw."""
    return nl * (nx + 2 * nl) + 2 * nl * nw


def test_minimal_tank_counts_and_volume(tmp_path, write_case, run_cli):
    out = generate(run_cli, write_case(MINIMAL), tmp_path / "out")
    snap = read_snapshot(out / "particles.bin")
    dp, L, d, H = 0.02, 0.4, 0.2, 0.3
    nl = math.ceil(2 * 1.5 * math.sqrt(2) * dp / dp)
    assert nl == 5
    t = snap.fields["type"]
    nfluid = int(np.sum(t == 0))
    assert nfluid == round(L / dp) * round(d / dp) == 200
    assert int(np.sum(t == 1)) == tank_boundary_count(round(L / dp), round(H / dp), nl)
    assert snap.n == nfluid + int(np.sum(t == 1))
    # exact fluid volume and first layer dp/2 from the interfaces
    assert nfluid * dp * dp == pytest.approx(L * d, rel=1e-12)
    fx, fz = snap.fields["x"][t == 0], snap.fields["z"][t == 0]
    assert fx.min() == pytest.approx(dp / 2, abs=1e-12) and fx.max() == pytest.approx(L - dp / 2, abs=1e-12)
    assert fz.min() == pytest.approx(dp / 2, abs=1e-12) and fz.max() == pytest.approx(d - dp / 2, abs=1e-12)
    # boundary: outermost layer at -(nl - 1/2) dp, walls up to the tank height
    bx, bz = snap.fields["x"][t == 1], snap.fields["z"][t == 1]
    assert bz.min() == pytest.approx(-(nl - 0.5) * dp, abs=1e-12)
    assert bx.min() == pytest.approx(-(nl - 0.5) * dp, abs=1e-12)
    assert bx.max() == pytest.approx(L + (nl - 0.5) * dp, abs=1e-12)
    assert bz.max() == pytest.approx(H - dp / 2, abs=1e-12)
    # no two particles at the same place; ids unique 0..n-1
    keys = np.round(np.c_[snap.fields["x"], snap.fields["z"]] / (dp / 2)).astype(np.int64)
    assert len(np.unique(keys, axis=0)) == snap.n
    assert sorted(snap.fields["id"].tolist()) == list(range(snap.n))
    assert np.all(snap.fields["vx"] == 0) and np.all(snap.fields["vz"] == 0)


@pytest.mark.parametrize("eos", ["morris", "tait"])
def test_hydrostatic_density(tmp_path, write_case, run_cli, eos):
    case = write_case(MINIMAL.replace('<particles dp="0.02"/>', f'<particles dp="0.02"/><physics eos="{eos}"/>'))
    out = generate(run_cli, case, tmp_path / "out")
    snap = read_snapshot(out / "particles.bin")
    conf = parse_run_conf((out / "run.conf").read_text())
    c0 = float(conf["c0"])
    assert c0 == pytest.approx(10 * math.sqrt(G * 0.2), rel=1e-12)
    d = 0.2
    z, rho = snap.fields["z"], snap.fields["rho"].astype(np.float64)
    # pressure from the EOS must equal rho0 g (d - z) below the surface; the density is float64
    # (formats.md: the engine starts rho - rho0 from it), so to ~1e-12 relative, not float32's 1e-7
    if eos == "morris":
        p = c0**2 * (rho - RHO0)  # Eq. 12
    else:
        p = c0**2 * RHO0 / 7 * ((rho / RHO0) ** 7 - 1)  # Eq. 11
    expected = RHO0 * G * np.maximum(d - z, 0.0)
    assert snap.fields["rho"].dtype == np.float64
    tol = c0**2 * RHO0 * 1e-12  # double rounding of rho, expressed in pressure
    assert np.max(np.abs(p - expected)) < tol + 1e-12 * expected.max()
    t = snap.fields["type"]
    above = (t == 1) & (z > d)
    assert above.any() and np.all(rho[above] == RHO0)  # clamped above the still surface
    assert np.all(rho[(t == 1) & (z < 0)] > rho[(t == 0)].max())  # the bed is deeper than any fluid


def test_ghost_offsets_mirror_across_interfaces(tmp_path, write_case, run_cli):
    out = generate(run_cli, write_case(MINIMAL), tmp_path / "out")
    f = read_snapshot(out / "particles.bin").fields
    L = 0.4
    b = f["type"] == 1
    x, z = f["x"][b], f["z"][b]
    gx, gz = f["gx"][b].astype(np.float64), f["gz"][b].astype(np.float64)
    tol = 1e-6
    bed, left, right = (z < 0) & (x > 0) & (x < L), (x < 0) & (z > 0), (x > L) & (z > 0)
    corner_l, corner_r = (x < 0) & (z < 0), (x > L) & (z < 0)
    assert all(m.any() for m in (bed, left, right, corner_l, corner_r))
    np.testing.assert_allclose(gx[bed], 0, atol=tol)
    np.testing.assert_allclose(gz[bed], -2 * z[bed], atol=tol)
    np.testing.assert_allclose(gx[left], -2 * x[left], atol=tol)
    np.testing.assert_allclose(gz[left], 0, atol=tol)
    np.testing.assert_allclose(gx[right], 2 * (L - x[right]), atol=tol)
    np.testing.assert_allclose(gx[corner_l], -2 * x[corner_l], atol=tol)
    np.testing.assert_allclose(gz[corner_l], -2 * z[corner_l], atol=tol)
    np.testing.assert_allclose(gx[corner_r], 2 * (L - x[corner_r]), atol=tol)
    np.testing.assert_allclose(gz[corner_r], -2 * z[corner_r], atol=tol)
    # every ghost node lies inside the tank, and fluid particles carry no offset
    assert np.all((x + gx > 0) & (x + gx < L) & (z + gz > 0))
    assert np.all(f["gx"][~b] == 0) and np.all(f["gz"][~b] == 0)
    # a specific particle: the corner particle nearest the origin mirrors to (dp/2, dp/2)
    k = np.argmin(np.hypot(x + 0.01, z + 0.01))
    assert (x[k] + gx[k], z[k] + gz[k]) == pytest.approx((0.01, 0.01), abs=1e-7)


def formats_md_keys() -> list[str]:
    """The keys of docs/formats.md section 2, read from its table."""
    text = (ROOT / "docs" / "formats.md").read_text()
    sec = text.split("## 2.", 1)[1].split("## 3.", 1)[0]
    keys: list[str] = []
    for line in sec.splitlines():
        m = re.match(r"^\| ([a-z0-9_, ]+) \|", line)
        if m and m.group(1).strip() != "key":
            keys += [k.strip() for k in m.group(1).split(",")]
    return keys


def test_run_conf_has_exactly_the_documented_keys(tmp_path, write_case, run_cli):
    out = generate(run_cli, write_case(MINIMAL), tmp_path / "out")
    text = (out / "run.conf").read_text()
    conf = parse_run_conf(text)  # strict: no unknown, duplicate or missing key
    documented = formats_md_keys()
    assert "format" in documented and "domain_zmax" in documented and len(set(documented)) == len(documented)
    assert sorted(conf) == sorted(documented) == sorted(KEYS)
    assert conf["format"] == "wcf-run 1"
    assert float(conf["h"]) == pytest.approx(1.5 * math.sqrt(2) * 0.02, rel=1e-15)
    assert float(conf["mass_fluid"]) == pytest.approx(RHO0 * 0.02**2, rel=1e-15)
    assert conf["eos"] == "morris" and conf["boundary"] == "mdbc" and conf["density_diffusion"] == "fourtakas"
    assert float(conf["visc_alpha"]) == 0.01 and float(conf["delta"]) == 0.1 and float(conf["cfl"]) == 0.3
    assert float(conf["still_water_level"]) == 0.2
    assert float(conf["rho_min"]) < RHO0 < float(conf["rho_max"])
    # domain box holds every particle with a margin of at least 2h
    snap = read_snapshot(out / "particles.bin")
    h = float(conf["h"])
    assert float(conf["domain_xmin"]) <= snap.fields["x"].min() - 2 * h + 1e-9
    assert float(conf["domain_xmax"]) >= snap.fields["x"].max() + 2 * h - 1e-9
    assert float(conf["domain_zmin"]) <= snap.fields["z"].min() - 2 * h + 1e-9
    assert float(conf["domain_zmax"]) >= 0.3 + 2 * h


def test_particle_file_layout(tmp_path, write_case, run_cli):
    out = generate(run_cli, write_case(MINIMAL), tmp_path / "out")
    data = (out / "particles.bin").read_bytes()
    h = np.frombuffer(data, HEADER, count=1)[0]
    assert bytes(h["magic"]) == b"WCFSNAP" and data[:8] == b"WCFSNAP\0"
    assert int(h["version"]) == 1 and int(h["ndim"]) == 2 and int(h["file_bytes"]) == len(data)
    n = int(h["n"])
    table = np.frombuffer(data, np.dtype([("name", "S16"), ("dtype", "<u4"), ("c", "<u4"), ("off", "<u8")]),
                          count=int(h["nfields"]), offset=88)
    names = [bytes(e["name"]).decode() for e in table]
    assert names == ["id", "type", "x", "z", "vx", "vz", "rho", "gx", "gz"]
    codes = {"id": 2, "type": 1, "x": 4, "z": 4, "vx": 3, "vz": 3, "rho": 4, "gx": 3, "gz": 3}  # rho: f64
    expected_off = 88 + 32 * len(names)
    for e, name in zip(table, names):
        assert int(e["dtype"]) == codes[name] and int(e["c"]) == 1
        assert int(e["off"]) == expected_off and int(e["off"]) % 8 == 0
        expected_off += (n * FIELD_DTYPES[name].itemsize + 7) // 8 * 8
    assert expected_off == len(data)
    # round trip through the reader, and truncation is detected
    snap = decode(data)
    assert snap.count(0) == int(h["n_fluid"]) and snap.count(1) == int(h["n_boundary"])
    with pytest.raises(ValueError, match="truncated"):
        decode(data[:-8])


def test_dbc_has_no_ghost_fields(tmp_path, write_case, run_cli):
    out = generate(run_cli, write_case(MINIMAL), tmp_path / "out", "physics.boundary=dbc")
    snap = read_snapshot(out / "particles.bin")
    assert "gx" not in snap.fields and "gz" not in snap.fields
    assert parse_run_conf((out / "run.conf").read_text())["boundary"] == "dbc"


def test_overrides(tmp_path, write_case, run_cli):
    out = generate(run_cli, write_case(MINIMAL), tmp_path / "out",
                   "particles.dp=0.04", "run.t_end=1.5", "constants.c0=40", "physics.eos=tait")
    conf = parse_run_conf((out / "run.conf").read_text())
    assert float(conf["dp"]) == 0.04 and float(conf["t_end"]) == 1.5 and float(conf["c0"]) == 40.0
    assert conf["eos"] == "tait"
    snap = read_snapshot(out / "particles.bin")
    assert snap.count(0) == 10 * 5
    doc = json.loads((out / "case.json").read_text())
    assert doc["overrides"] == ["particles.dp=0.04", "run.t_end=1.5", "constants.c0=40", "physics.eos=tait"]
    assert doc["config"]["particles"]["dp"] == 0.04
    # the copy of the case XML is the input, verbatim
    assert (out / "case.xml").read_text() == MINIMAL


def test_c0_coef_override_replaces_a_given_c0(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL.replace('c0_coef="10"', 'c0="50"'))
    out = generate(run_cli, case, tmp_path / "out", "constants.c0_coef=5")
    assert float(parse_run_conf((out / "run.conf").read_text())["c0"]) == pytest.approx(5 * math.sqrt(G * 0.2))


def test_dambreak(tmp_path, run_cli):
    out = generate(run_cli, ROOT / "cases" / "dam_break.xml", tmp_path / "db", "particles.dp=0.02")
    snap = read_snapshot(out / "particles.bin")
    t, x, z = snap.fields["type"], snap.fields["x"], snap.fields["z"]
    assert snap.count(0) == 15 * 30
    assert x[t == 0].max() == pytest.approx(0.3 - 0.01) and z[t == 0].max() == pytest.approx(0.6 - 0.01)
    assert snap.count(1) == tank_boundary_count(80, 50, 5)
    conf = parse_run_conf((out / "run.conf").read_text())
    c0 = float(conf["c0"])
    assert c0 == pytest.approx(20 * math.sqrt(G * 0.6))
    assert float(conf["still_water_level"]) == 0.6
    rho = snap.fields["rho"].astype(np.float64)
    np.testing.assert_allclose(rho[t == 0], RHO0 + RHO0 * G * (0.6 - z[t == 0]) / c0**2, rtol=1e-7)


def test_flume_buffers_and_bed(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL.replace('kind="tank"', 'kind="flume"').replace(
        '<run', '<open_boundary buffer_layers="4"/>\n  <run'))
    out = generate(run_cli, case, tmp_path / "out")
    snap = read_snapshot(out / "particles.bin")
    t, x, z = snap.fields["type"], snap.fields["x"], snap.fields["z"]
    nx, nd, nb, nl, dp = 20, 10, 4, 5, 0.02
    assert snap.count(0) == nx * nd
    assert snap.count(2) == nb * nd and snap.count(3) == nb * nd
    assert snap.count(1) == nl * (nx + 2 * nb)  # bed only, extended under both buffers
    assert np.all(z[t == 1] < 0)
    assert x[t == 2].max() == pytest.approx(-dp / 2) and x[t == 2].min() == pytest.approx(-(nb - 0.5) * dp)
    assert x[t == 3].min() == pytest.approx(0.4 + dp / 2)
    assert x[t == 1].min() == pytest.approx(-(nb - 0.5) * dp)
    np.testing.assert_allclose(snap.fields["gx"][t == 1], 0)
    doc = json.loads((out / "case.json").read_text())
    assert doc["flume"]["x_outlet"] == 0.4 and doc["flume"]["buffer_length"] == pytest.approx(nb * dp)
    assert doc["derived"]["particles"]["inlet"] == nb * nd


def test_case_json_for_postproc(tmp_path, run_cli):
    out = generate(run_cli, ROOT / "cases" / "still_water.xml", tmp_path / "sw")
    doc = json.loads((out / "case.json").read_text())
    assert doc["format"] == "wcf-case 1"
    assert doc["flume"]["depth"] == 0.5 and doc["flume"]["length"] == 2.0
    assert {g["name"] for g in doc["gauges"]} == {"eta_mid", "u_mid"}
    assert doc["waves"]["kind"] == "none" and doc["current"]["kind"] == "none"
    snap = read_snapshot(out / "particles.bin")
    assert doc["derived"]["particles"]["fluid"] == snap.count(0) == 100 * 25


@pytest.mark.parametrize("name", sorted(str(p.relative_to(ROOT / "cases")) for p in (ROOT / "cases").rglob("*.xml")))
def test_example_cases_are_valid(name, run_cli):
    from gencase.resolve import resolve
    from gencase.xmlcase import load_case

    res = resolve(load_case(ROOT / "cases" / name))
    assert res.n_particles_estimate > 0


FLUME_WAVES = MINIMAL.replace('kind="tank"', 'kind="flume"').replace(
    "<run ", '<waves kind="regular" order="1" height="0.02" period="1.0"/>\n  '
    '<current kind="uniform" surface_velocity="0.1"/>\n  <run ')


def test_flume_with_waves_writes_inlet_files(tmp_path, write_case, run_cli):
    out = generate(run_cli, write_case(FLUME_WAVES), tmp_path / "out")
    from gencase.inlet import read_inlet

    header, data = read_inlet(out / "inlet.dat")
    assert header["format"] == "wcf-inlet 2" and int(header["n_sections"]) == 3 and int(header["n_heights"]) == 3
    assert data[-1, 0] == pytest.approx(0.1)  # the series covers [0, t_end]
    # the absorbing inlet's target is averaged over the strip run.conf names
    runconf = dict(l.split(" = ", 1) for l in (out / "run.conf").read_text().splitlines() if " = " in l)
    assert float(header["strip_width"]) == pytest.approx(float(runconf["absorption_strip"]))
    assert header["columns"].split()[-1] == "zs_strip"
    cheader, _ = read_inlet(out / "current.dat")
    assert cheader["kind"] == "uniform"
    doc = json.loads((out / "case.json").read_text())
    assert doc["files"]["sea"] == ["current.dat", "inlet.dat"]
    assert doc["waves"]["kind"] == "regular" and doc["current"]["surface_velocity"] == 0.1


def test_inlet_vertical_velocity_reaches_run_conf(tmp_path, write_case, run_cli):
    """open_boundary.inlet_vertical_velocity: "continuity" unless the case says (the paper cases
    say "zero", the paper's), the case's value in run.conf, anything else refused naming the
    element, nothing written."""
    def key(out: Path) -> str:
        conf = dict(l.split(" = ", 1) for l in (out / "run.conf").read_text().splitlines() if " = " in l)
        return conf["inlet_vertical_velocity"]

    case = write_case(FLUME_WAVES)
    assert key(generate(run_cli, case, tmp_path / "a")) == "continuity"
    assert key(generate(run_cli, case, tmp_path / "b", "open_boundary.inlet_vertical_velocity=zero")) == "zero"
    from gencase.cli import load

    for xml in sorted((Path(__file__).resolve().parents[2] / "cases" / "paper").glob("*.xml")):
        assert load(str(xml), [])[1].config.open_boundary.inlet_vertical_velocity == "zero", xml.name
    xml = FLUME_WAVES.replace("<run ", '<open_boundary inlet_vertical_velocity="theory"/>\n  <run ')
    assert xml != FLUME_WAVES
    bad = write_case(xml)
    rc, _, err = run_cli(str(bad), str(tmp_path / "bad"))
    assert rc != 0 and "open_boundary" in err and "inlet_vertical_velocity" in err and "continuity" in err, err
    assert not (tmp_path / "bad").exists()


def test_outlet_strip_defaults_and_ahead_of_the_outlet(tmp_path, write_case, run_cli):
    """The outlet's strip ends at the outlet with the shared low pass unless the case says; ahead of
    the outlet its target, the theory averaged over it, goes into inlet.dat (docs/engine.md)."""
    case = write_case(FLUME_WAVES)

    def conf(out: Path) -> dict[str, str]:
        return dict(l.split(" = ", 1) for l in (out / "run.conf").read_text().splitlines() if " = " in l)

    from gencase.inlet import read_inlet

    c = conf(generate(run_cli, case, tmp_path / "a"))
    assert float(c["outlet_strip_end"]) == float(c["outlet_x"]) == 0.4
    assert float(c["outlet_absorption_tau"]) == float(c["absorption_tau"])
    header, _ = read_inlet(tmp_path / "a" / "inlet.dat")
    assert "outlet_strip_end" not in header and header["columns"].split()[-1] == "zs_strip"
    out = generate(run_cli, case, tmp_path / "b", "open_boundary.absorption_strip=0.08",
                   "open_boundary.outlet_strip_end=0.3", "open_boundary.outlet_absorption_tau=2.5")
    c = conf(out)
    assert float(c["outlet_strip_end"]) == 0.3 and float(c["outlet_absorption_tau"]) == 2.5
    header, data = read_inlet(out / "inlet.dat")
    assert float(header["outlet_strip_end"]) == 0.3 and header["columns"].split()[-1] == "zs_outlet_strip"
    assert data.shape[1] == len(header["columns"].split())
    for bad, what in (("open_boundary.outlet_strip_end=0.5", "must end at or before the outlet"),
                      ("open_boundary.outlet_strip_end=0.1", "strips overlap"),
                      ("open_boundary.outlet_absorption_tau=-1", "outlet_absorption_tau must be >= 0")):
        rc, _, err = run_cli(str(case), str(tmp_path / "bad"), "--set", "open_boundary.absorption_strip=0.08",
                             "--set", bad)
        assert rc != 0 and what in err and "open_boundary" in err, err
        assert not (tmp_path / "bad").exists()


def test_outlet_strip_moves_ahead_of_a_vertical_only_damping_zone_with_waves_on_a_current(
        tmp_path, write_case, run_cli):
    """Waves on a current with a vertical-only damping zone: by default the outlet's strip ends at
    the zone's start and its low pass is the wave period (docs/engine.md "Defaults"); a zone that
    damps both components, a case without current, or the user's own strip end keep the strip at
    the outlet or where the user put it, with the shared low pass."""
    damped = FLUME_WAVES.replace("<run ", '<damping x0="0.24" x1="0.4" beta="300" components="z"/>\n  <run ')
    assert damped != FLUME_WAVES

    def conf(xml: str, name: str, *sets: str) -> dict[str, str]:
        out = generate(run_cli, write_case(xml), tmp_path / name, "open_boundary.absorption_strip=0.08", *sets)
        return dict(l.split(" = ", 1) for l in (out / "run.conf").read_text().splitlines() if " = " in l)

    c = conf(damped, "ahead")
    assert float(c["outlet_strip_end"]) == pytest.approx(0.24) and float(c["damping_x0"]) == pytest.approx(0.24)
    assert float(c["outlet_absorption_tau"]) == pytest.approx(1.0)  # the regular wave's period
    from gencase.inlet import read_inlet

    header, _ = read_inlet(tmp_path / "ahead" / "inlet.dat")
    assert float(header["outlet_strip_end"]) == pytest.approx(0.24)
    assert header["columns"].split()[-1] == "zs_outlet_strip"
    for name, xml, sets in (("xz", damped.replace('components="z"', 'components="xz"'), ()),
                            ("nocur", damped.replace('<current kind="uniform" surface_velocity="0.1"/>', ""), ())):
        c = conf(xml, name, *sets)
        assert float(c["outlet_strip_end"]) == float(c["outlet_x"]) == 0.4, name
        assert float(c["outlet_absorption_tau"]) == float(c["absorption_tau"]), name
    c = conf(damped, "user", "open_boundary.outlet_strip_end=0.3")
    assert float(c["outlet_strip_end"]) == 0.3 and float(c["outlet_absorption_tau"]) == float(c["absorption_tau"])
    c = conf(damped, "user_tau", "open_boundary.outlet_absorption_tau=0.7")
    assert float(c["outlet_strip_end"]) == pytest.approx(0.24) and float(c["outlet_absorption_tau"]) == 0.7


def test_theory_error_names_the_element(tmp_path, write_case, run_cli):
    # a strong opposing current blocks these waves (no real wavenumber): reported at <waves>, line 6
    case = write_case(FLUME_WAVES.replace('surface_velocity="0.1"', 'surface_velocity="-3"'))
    rc, _, err = run_cli(str(case), str(tmp_path / "out"))
    assert rc != 0 and f"{case}:6: <waves>: waves/current:" in err, err
    assert not (tmp_path / "out").exists() and [p.name for p in tmp_path.iterdir()] == ["case.xml"]


def test_paper_cases_match_the_reference_table():
    """cases/paper/*.xml carry the waves and currents of paper_cases.csv (as read by the theory module)."""
    from gencase.theory.paper_cases import load_paper_cases
    from gencase.xmlcase import load_case

    paper = load_paper_cases()
    assert len(paper) == 15
    for pc in paper:
        num = "".join(c for c in pc.test if c.isdigit())
        (path,) = (ROOT / "cases" / "paper").glob(f"test{int(num):02d}{pc.test[len(num):]}_*.xml")
        cfg = load_case(path).config
        assert cfg.waves == pc.wave, path.name
        assert cfg.current == pc.current, path.name
        assert cfg.particles.dp == pc.dp and cfg.run.t_end == pc.duration and cfg.geometry.depth == pc.depth
        # the flume is the paper's domain followed by its damping zone
        assert cfg.geometry.length == pc.domain + (pc.damping or 0.0)
        if pc.damping is None:
            assert not cfg.damping.enabled
        else:
            assert (cfg.damping.x0, cfg.damping.x1) == (pc.domain, pc.domain + pc.damping)


@pytest.mark.parametrize("dp, paper_count, tol", [(0.02, 88600, 0.02), (0.05, 15400, 0.05)])
def test_paper_table4_particle_count(dp, paper_count, tol):
    """Test 3 (focused wave) at the resolutions of the paper's Table 4: our particle count (fluid over
    domain + damping zone, bed, buffers) agrees with the published N_p within tol. This checks the
    reading of the flume as domain (11 m) followed by the damping zone (11 m)."""
    from gencase.overrides import apply_override
    from gencase.resolve import resolve
    from gencase.xmlcase import load_case

    case = apply_override(load_case(ROOT / "cases" / "paper" / "test03_focused_wave.xml"), f"particles.dp={dp}")
    n = resolve(case).n_particles_estimate
    assert abs(n - paper_count) / paper_count < tol, n

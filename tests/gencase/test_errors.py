"""Bad input: every class fails with file:line: <element>: message, exit != 0, and no directory left."""
from __future__ import annotations

import time
from pathlib import Path

import pytest

from gencase_testlib import MINIMAL


def assert_failed(tmp_path: Path, rc: int, err: str, *expected: str) -> None:
    assert rc != 0
    for e in expected:
        assert e in err, f"{e!r} not in {err!r}"
    assert not (tmp_path / "out").exists()
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".out.")]
    assert leftovers == []


# (replace old -> new in MINIMAL, expected fragments of the message). Line 4 is <particles>.
BAD_CASES = {
    "dp_negative": ('dp="0.02"', 'dp="-1"', ['case.xml:4: <particles dp="-1">: dp must be > 0']),
    "dp_zero": ('dp="0.02"', 'dp="0"', ['case.xml:4: <particles dp="0">: dp must be > 0']),
    "dp_not_number": ('dp="0.02"', 'dp="abc"', ["case.xml:4: <particles dp=\"abc\">", "xs:double"]),
    "depth_not_multiple": ('depth="0.2"', 'depth="0.205"',
                           ['case.xml:5: <geometry depth="0.205">: depth 0.205 is not representable']),
    "length_not_multiple": ('length="0.4"', 'length="0.41"', ['case.xml:5: <geometry length="0.41">',
                                                              "not a whole multiple of dp"]),
    "missing_dp": ('<particles dp="0.02"/>', "<particles/>",
                   ["case.xml:4: <particles>: missing required attribute dp"]),
    "missing_run": ('<run t_end="0.1" dt_out="0.01"/>', "", ["case.xml:2: <case>", "run"]),
    "unknown_element": ("<run ", "<bogus/>\n  <run ", ["case.xml:6: <bogus>", "not expected"]),
    "unknown_attribute": ('dp="0.02"', 'dp="0.02" dpx="1"', ['case.xml:4: <particles dpx="1">', "not allowed"]),
    "bad_enum": ("<run ", '<physics eos="ideal"/><run ', ['case.xml:6: <physics eos="ideal">', "morris"]),
    "malformed": ("</case>", "</cas>", ["case.xml:7: malformed XML"]),
    "dt_out_gt_t_end": ('dt_out="0.01"', 'dt_out="1"', ['case.xml:6: <run dt_out="1">', "dt_out must be"]),
    "depth_above_height": ('depth="0.2"', 'depth="0.4"', ['<geometry depth="0.4">: depth must be <= height']),
    "bad_version": ('version="1"', 'version="2"', ['case.xml:2: <case version="2">', "not supported"]),
    "waves_in_tank": ("<run ", '<waves kind="regular" height="0.1" period="1"/><run ',
                      ['case.xml:6: <waves kind="regular">', "flume"]),
    "bad_output_field": ('dt_out="0.01"', 'dt_out="0.01" output_fields="id,type,x,z,speed"',
                         ["<run output_fields=", "unknown field(s) speed"]),
    "velocity_gauge_without_z": ("</case>", '<gauges><gauge name="a" x="0.1" kind="velocity"/></gauges></case>',
                                 ['case.xml:7: <gauge name="a">', "needs z"]),
}


@pytest.mark.parametrize("key", sorted(BAD_CASES))
def test_bad_case(key, tmp_path, write_case, run_cli):
    old, new, expected = BAD_CASES[key]
    assert old in MINIMAL
    case = write_case(MINIMAL.replace(old, new, 1))
    rc, _, err = run_cli(str(case), str(tmp_path / "out"))
    assert_failed(tmp_path, rc, err, *[e.replace("case.xml", str(case)) for e in expected])


BAD_SETS = {
    "unknown_section": ("foo.dp=1", ["--set foo.dp=1: unknown name 'foo.dp'"]),
    "unknown_field": ("particles.size=1", ["--set particles.size=1: unknown name 'particles.size'"]),
    "unparsable": ("particles.dp=abc", ["--set particles.dp=abc: particles.dp: 'abc' is not a number"]),
    "no_equals": ("particles.dp", ["--set particles.dp: expected NAME=VALUE"]),
    "range": ("particles.dp=-1", ["--set particles.dp=-1: dp must be > 0"]),
    "enum": ("physics.eos=ideal", ["--set physics.eos=ideal", "is not one of 'morris', 'tait'"]),
    "not_representable": ("particles.dp=0.03", ["--set particles.dp=0.03", "not a whole multiple"]),
    "int": ("run.threads=2.5", ["--set run.threads=2.5", "not an integer"]),
    "too_many_particles": ("particles.dp=0.0001", ["--set particles.dp=0.0001", "particles; at most"]),
}


@pytest.mark.parametrize("key", sorted(BAD_SETS))
def test_bad_set(key, tmp_path, write_case, run_cli):
    option, expected = BAD_SETS[key]
    case = write_case(MINIMAL)
    rc, _, err = run_cli(str(case), str(tmp_path / "out"), "--set", option)
    assert_failed(tmp_path, rc, err, *expected)


def test_billion_laughs_rejected_fast(tmp_path, write_case, run_cli):
    lol = ['<?xml version="1.0"?>', '<!DOCTYPE case [', '<!ENTITY lol "lol">']
    for i in range(1, 10):
        lol.append(f'<!ENTITY lol{i} "' + f"&lol{i - 1};" * 10 + '">')
    lol.append(']>')
    lol.append(MINIMAL.split("\n", 1)[1].replace('name="mini"', 'name="&lol9;"'))
    case = write_case("\n".join(lol).replace("&lol0;", "&lol;"))
    t0 = time.perf_counter()
    rc, _, err = run_cli(str(case), str(tmp_path / "out"))
    assert time.perf_counter() - t0 < 1.0
    assert_failed(tmp_path, rc, err, f"{case}:2: <!DOCTYPE is not allowed")


def test_external_entity_rejected(tmp_path, write_case, run_cli):
    text = '<?xml version="1.0"?>\n<!DOCTYPE case [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n' + \
        MINIMAL.split("\n", 1)[1].replace('name="mini"', 'name="&x;"')
    rc, _, err = run_cli(str(write_case(text)), str(tmp_path / "out"))
    assert_failed(tmp_path, rc, err, "DOCTYPE is not allowed")
    assert "root:" not in err


def test_huge_file_rejected_before_parsing(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL.replace('name="mini"', 'name="mini" x="' + "9" * (2 << 20) + '"'))
    t0 = time.perf_counter()
    rc, _, err = run_cli(str(case), str(tmp_path / "out"))
    assert time.perf_counter() - t0 < 1.0
    assert_failed(tmp_path, rc, err, str(case), "a case file may be at most 1048576")


def test_huge_attribute_rejected(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL.replace('dp="0.02"', 'dp="0.' + "0" * 500_000 + '2"'))
    t0 = time.perf_counter()
    rc, _, err = run_cli(str(case), str(tmp_path / "out"))
    assert time.perf_counter() - t0 < 1.0
    assert_failed(tmp_path, rc, err, f"{case}:4: <particles>: attribute dp is 500003 characters long")


def test_not_utf8(tmp_path, run_cli):
    case = tmp_path / "case.xml"
    case.write_bytes(MINIMAL.replace("mini", "mini\xff").encode("latin-1"))
    rc, _, err = run_cli(str(case), str(tmp_path / "out"))
    assert_failed(tmp_path, rc, err, f"{case}:2: the file is not UTF-8")


def test_missing_file(tmp_path, run_cli):
    rc, _, err = run_cli(str(tmp_path / "nope.xml"), str(tmp_path / "out"))
    assert_failed(tmp_path, rc, err, "nope.xml: no such file")


def test_existing_outdir_refused_unless_force(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL)
    out = tmp_path / "out"
    assert run_cli(str(case), str(out))[0] == 0
    (out / "marker").write_text("old")
    rc, _, err = run_cli(str(case), str(out), "--set", "particles.dp=0.04")
    assert rc != 0 and "exists; use --force" in err and (out / "marker").exists()
    rc, _, err = run_cli(str(case), str(out), "--force", "--set", "particles.dp=0.04")
    assert rc == 0, err
    assert not (out / "marker").exists() and "dp = 0.04" in (out / "run.conf").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.xml", "out"]
    # a failing run with --force leaves the previous directory intact
    rc, _, err = run_cli(str(case), str(out), "--force", "--set", "particles.dp=-1")
    assert rc != 0 and "dp = 0.04" in (out / "run.conf").read_text()


def test_force_refuses_a_non_case_directory(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL)
    other = tmp_path / "precious"
    other.mkdir()
    (other / "thesis.tex").write_text("x")
    rc, _, err = run_cli(str(case), str(other), "--force")
    assert rc != 0 and "does not look like a case directory" in err and (other / "thesis.tex").exists()


def test_schema_matches_config_fields():
    """Every XSD attribute is a config field and every settable field is in the XSD (one set of names)."""
    from lxml import etree
    from importlib import resources

    from gencase import config as C
    from gencase.fields import field_hints

    xsd = etree.fromstring(resources.files("gencase").joinpath("schema/case.xsd").read_bytes())
    ns = {"xs": "http://www.w3.org/2001/XMLSchema"}
    cfg = C.CaseConfig(name="x")
    for section in C.SECTIONS:
        elem = xsd.find(f".//xs:element[@name='{section}']", ns)
        assert elem is not None, section
        attrs = {a.get("name") for a in elem.findall("./xs:complexType/xs:attribute", ns)}
        fields = set(field_hints(type(getattr(cfg, section))))
        fields -= {"enabled", "table_z", "table_u"}
        if section == "current":
            attrs -= {"file"}  # a table's source, read into table_z/table_u (test_current_file.py)
        assert attrs == fields, section
    assert xsd.find(".//xs:attribute[@default]", ns) is None  # no defaults in the schema


def test_help_is_readable(run_cli):
    rc, out, _ = run_cli("--help")
    assert rc == 0 and "gencase CASE.xml OUTDIR" in out and "particles.dp" in out and "inspect" in out
    rc, out, _ = run_cli("inspect", "--help")
    assert rc == 0 and "--json" in out


def test_module_entry_point(tmp_path):
    import subprocess
    import sys

    from gencase_testlib import ROOT

    env_path = str(ROOT / "gencase")
    r = subprocess.run([sys.executable, "-m", "gencase", "--version"], capture_output=True, text=True,
                       cwd=tmp_path, env={"PYTHONPATH": env_path, "PATH": "/usr/bin:/bin"})
    assert r.returncode == 0 and r.stdout.startswith("gencase ")
    r = subprocess.run([sys.executable, "-m", "gencase", str(tmp_path / "x.xml"), str(tmp_path / "o")],
                       capture_output=True, text=True, cwd=tmp_path, env={"PYTHONPATH": env_path})
    assert r.returncode == 1 and "no such file" in r.stderr


def test_set_can_supply_a_missing_required_value(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL.replace('<particles dp="0.02"/>', "<particles/>"))
    rc, _, err = run_cli(str(case), str(tmp_path / "out"), "--set", "particles.dp=0.04")
    assert rc == 0, err


def test_c0_and_c0_coef_together_rejected(tmp_path, write_case, run_cli):
    case = write_case(MINIMAL.replace('c0_coef="10"', 'c0_coef="10" c0="40"'))
    rc, _, err = run_cli(str(case), str(tmp_path / "out"))
    assert_failed(tmp_path, rc, err, f"{case}:3: <constants c0=\"40\">: give either c0 or c0_coef, not both")


def test_waves_set_on_a_tank_rejected(tmp_path, write_case, run_cli):
    rc, _, err = run_cli(str(write_case(MINIMAL)), str(tmp_path / "out"), "--set", "waves.kind=regular")
    assert_failed(tmp_path, rc, err, "--set waves.kind=regular: waves need geometry kind flume")


def test_inspect_json(write_case, run_cli):
    """gencase inspect wires gencase.theory.report.inspect_case (the theory colleague's module)."""
    import json

    pytest.importorskip("gencase.theory.report")
    rc, out, err = run_cli("inspect", str(write_case(MINIMAL)), "--json")
    assert rc == 0, err
    assert isinstance(json.loads(out), dict)
    rc, out, err = run_cli("inspect", str(write_case(MINIMAL)))
    assert rc == 0 and out.strip(), err


def test_inspect_bad_case_fails(tmp_path, write_case, run_cli):
    rc, _, err = run_cli("inspect", str(write_case(MINIMAL)), "--set", "particles.dp=-1")
    assert rc != 0 and "--set particles.dp=-1: dp must be > 0" in err


def test_cfl_past_the_free_surface_limit_is_written_with_a_warning_naming_the_element(tmp_path, write_case, run_cli):
    # cfl 0.9 is accepted (the engine's limit is 1) but the free surface grows noise from ~0.85
    # (docs/stability.md): the case is written and stderr says where the value was given and why
    case = write_case(MINIMAL.replace("<run ", '<physics cfl="0.9"/><run ', 1))
    rc, out, err = run_cli(str(case), str(tmp_path / "out"))
    assert rc == 0 and (tmp_path / "out" / "run.conf").is_file(), err
    assert f'gencase: warning: {case}:6: <physics cfl="0.9">: cfl = 0.9 > 0.7' in err and "free surface" in err
    rc, _, err = run_cli(str(case), str(tmp_path / "out2"), "--set", "physics.cfl=0.7")
    assert rc == 0 and "warning" not in err, err

"""gencase side of the in-run probes (issue 6/7): run.probe_dt writes probes.csv and the run.conf keys
probes_file / probe_dt (docs/formats.md section 2.2); bad values are errors naming the element."""
from __future__ import annotations

from pathlib import Path

from gencase_testlib import MINIMAL
from gencase.runconf import parse_run_conf

GAUGES = """  <gauges>
    <gauge name="eta_mid" x="0.2"/>
    <gauge name="v.low" x="0.1" z="0.05" kind="velocity"/>
  </gauges>
</case>"""


def _case(run: str, gauges: bool = True) -> str:
    text = MINIMAL.replace('<run t_end="0.1" dt_out="0.01"/>', run)
    return text.replace("</case>", GAUGES) if gauges else text


def _generate(run_cli, write_case, text: str, out: Path, *sets: str) -> tuple[int, str]:
    args = [str(write_case(text)), str(out)]
    for s in sets:
        args += ["--set", s]
    rc, _, err = run_cli(*args)
    return rc, err


def test_default_is_no_probes(tmp_path, write_case, run_cli):
    out = tmp_path / "out"
    rc, err = _generate(run_cli, write_case, _case('<run t_end="0.1" dt_out="0.01"/>'), out)
    assert rc == 0, err
    conf = parse_run_conf((out / "run.conf").read_text())
    assert conf["probes_file"] == "none" and float(conf["probe_dt"]) == 0.0
    assert not (out / "probes.csv").exists()


def test_probe_dt_writes_the_probe_list(tmp_path, write_case, run_cli):
    out = tmp_path / "out"
    rc, err = _generate(run_cli, write_case, _case('<run t_end="0.1" dt_out="0.05" probe_dt="0.005"/>'), out)
    assert rc == 0, err
    conf = parse_run_conf((out / "run.conf").read_text())
    assert conf["probes_file"] == "probes.csv" and float(conf["probe_dt"]) == 0.005
    assert (out / "probes.csv").read_text() == "name,kind,x,z\neta_mid,eta,0.2,\nv.low,velocity,0.1,0.05\n"


def test_probe_dt_can_be_set_from_the_command_line(tmp_path, write_case, run_cli):
    out = tmp_path / "out"
    rc, err = _generate(run_cli, write_case, _case('<run t_end="0.1" dt_out="0.05"/>'), out,
                        "run.probe_dt=0.01")
    assert rc == 0, err
    assert float(parse_run_conf((out / "run.conf").read_text())["probe_dt"]) == 0.01


def test_bad_probe_dt_is_refused_naming_the_element(tmp_path, write_case, run_cli):
    for run, gauges, expect in [
        ('<run t_end="0.1" dt_out="0.05" probe_dt="-1"/>', True, "probe_dt must be >= 0"),
        ('<run t_end="0.1" dt_out="0.05" probe_dt="0.2"/>', True, "probe_dt must be >= 0 and <= t_end"),
        ('<run t_end="0.1" dt_out="0.05" probe_dt="0.01"/>', False, "has no <gauges>"),
    ]:
        out = tmp_path / "out"
        rc, err = _generate(run_cli, write_case, _case(run, gauges), out)
        assert rc != 0 and expect in err and "probe_dt" in err, err
        assert not out.exists()  # nothing half-written

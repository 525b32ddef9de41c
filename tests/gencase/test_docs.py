"""docs/case-format.md stays true: its defaults table equals the config dataclasses, its example is valid."""
from __future__ import annotations

import dataclasses
import re

from gencase_testlib import ROOT
from gencase import config as C

DOC = (ROOT / "docs" / "case-format.md").read_text()
TABLE = DOC.split("## Names, defaults and meaning", 1)[1].split("\n## ", 1)[0]


def fmt_default(v: object) -> str:
    if v is None:
        return "(derived)"
    if isinstance(v, tuple):
        return ",".join(map(str, v)) if v else "(none)"
    if isinstance(v, bool):
        return str(v).lower()
    return repr(v) if isinstance(v, float) else str(v)


def test_defaults_table_matches_config():
    rows = {k: v for k, v in re.findall(r"^\| `([a-z_]+\.[a-z0-9_]+)` \| ([^|]+?) \|", TABLE, re.M)
            if k.split(".")[0] in C.SECTIONS}
    cfg = C.CaseConfig(name="x")
    required = set(C.REQUIRED) | {("geometry", "depth"), ("geometry", "column_width"),
                                  ("geometry", "column_height")}
    seen = set()
    for section in C.SECTIONS:
        obj = getattr(cfg, section)
        for f in dataclasses.fields(obj):
            key = f"{section}.{f.name}"
            assert key in rows, f"{key} is not documented"
            seen.add(key)
            if rows[key] == "required":
                assert (section, f.name) in required, key
            else:
                assert rows[key] == fmt_default(getattr(obj, f.name)), key
    assert set(rows) == seen  # nothing documented that does not exist


def test_full_example_is_valid(tmp_path, run_cli):
    example = DOC.split("```xml", 1)[1].split("```", 1)[0]
    case = tmp_path / "example.xml"
    case.write_text(example.lstrip())
    rc, _, err = run_cli(str(case), str(tmp_path / "out"), "--set", "run.t_end=0.2", "--set", "particles.dp=0.1")
    assert rc == 0, err
    assert (tmp_path / "out" / "inlet.dat").exists()

"""Fixtures of the gencase tests: a writer of case files and an in-process runner of the CLI."""
from __future__ import annotations

from pathlib import Path

import pytest

import gencase_testlib  # noqa: F401  (makes the gencase package importable first)


@pytest.fixture
def write_case(tmp_path: Path):
    """Write XML text to tmp_path/case.xml and return the path."""

    def _write(text: str, name: str = "case.xml") -> Path:
        p = tmp_path / name
        p.write_text(text, encoding="utf-8")
        return p

    return _write


@pytest.fixture
def run_cli(capsys):
    """Run gencase's main() in-process; return (rc, stdout, stderr)."""
    from gencase.cli import main

    def _run(*args: str) -> tuple[int, str, str]:
        try:
            rc = main(list(args))
        except SystemExit as e:  # argparse usage errors and --help
            rc = int(e.code or 0)
        out = capsys.readouterr()
        return rc, out.out, out.err

    return _run

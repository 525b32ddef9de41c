"""Coverage-guided fuzzing of one Python reader with atheris (libFuzzer for Python).

    .venv/bin/python tests/fuzz/run_atheris.py TARGET [libFuzzer options] [CORPUS_DIR ...]

TARGET is one of tests/fuzz/harnesses.py TARGETS (case_xml, current_csv, snapshot_py, runconf_py).
gencase and postproc are instrumented for coverage; an InvariantViolation or any exception other
than the reader's documented error ends the run as a crash (libFuzzer writes the input to
crash-<sha1>, or to -artifact_prefix). scripts/fuzz runs every target; docs/fuzzing.md.
"""
from __future__ import annotations

import atexit
import sys

import atheris


def main() -> None:
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    target = sys.argv[1]
    with atheris.instrument_imports(include=["gencase", "postproc", "harnesses"]):
        import harnesses
    if target not in harnesses.TARGETS:
        print(f"run_atheris: unknown target {target!r}; known: {', '.join(harnesses.TARGETS)}",
              file=sys.stderr)
        sys.exit(2)
    check = harnesses.TARGETS[target]
    atexit.register(harnesses.cleanup)

    def one_input(data: bytes) -> None:
        check(data)

    atheris.Setup([sys.argv[0]] + sys.argv[2:], one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()

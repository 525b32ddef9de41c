"""Replay of the fuzzing corpora and of every input the fuzzers found (docs/fuzzing.md).

Python readers: each corpus file (a real file of the project) must be accepted with its invariants
holding; each regression file must be rejected with the reader's documented error, unless its name
contains ".accept.". Engine readers: when the libFuzzer harnesses are built (scripts/fuzz builds
them in build/fuzz-c; WCF_FUZZ_BUILD overrides), every corpus and regression file is run through
them once (no fuzzing): a crash, a sanitizer report or a violated invariant fails. The same engine
replay, with the accept/reject expectation, is a GoogleTest of the default build
(engine/tests/test_fuzz_regressions.cpp).
"""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

import harnesses  # tests/fuzz/harnesses.py (rootdir-relative import: pytest puts this folder on sys.path)

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
ENGINE_FUZZ = ROOT / "engine" / "fuzz"
ENGINE_TARGETS = ("run_config", "inlet_series", "current_profile", "snapshot")
FUZZ_BUILD = Path(os.environ.get("WCF_FUZZ_BUILD", ROOT / "build" / "fuzz-c"))


def _files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.glob("*") if p.is_file() and not p.name.startswith("."))


def _cases(kind: str) -> list[tuple[str, Path]]:
    return [(t, p) for t in harnesses.TARGETS for p in _files(HERE / kind / t)]


@pytest.fixture(autouse=True, scope="module")
def _scratch():
    yield
    harnesses.cleanup()


@pytest.mark.parametrize("target", sorted(harnesses.TARGETS))
def test_every_python_target_has_a_corpus(target: str) -> None:
    assert _files(HERE / "corpus" / target), f"tests/fuzz/corpus/{target} is empty"


@pytest.mark.parametrize("target, path", _cases("corpus"), ids=lambda v: getattr(v, "name", v))
def test_corpus_file_is_accepted(target: str, path: Path) -> None:
    assert harnesses.TARGETS[target](path.read_bytes()) == harnesses.ACCEPTED


@pytest.mark.parametrize("target, path", _cases("regressions"), ids=lambda v: getattr(v, "name", v))
def test_regression_file_gets_its_documented_outcome(target: str, path: Path) -> None:
    expected = harnesses.ACCEPTED if ".accept." in path.name else harnesses.REJECTED
    assert harnesses.TARGETS[target](path.read_bytes()) == expected


def test_invariant_checks_can_fail() -> None:
    """The checks are not vacuous: nonsense that a reader might let through is caught."""
    snap = (HERE / "corpus" / "snapshot_py" / "snap_3_xz.bin").read_bytes()
    with pytest.raises(harnesses.InvariantViolation):
        harnesses.require(False, "deliberate")
    assert harnesses.check_snapshot(snap) == harnesses.ACCEPTED
    assert harnesses.check_snapshot(snap[:-8]) == harnesses.REJECTED  # truncated


@pytest.mark.parametrize("target", ENGINE_TARGETS)
def test_engine_harness_replays_corpus_and_regressions(target: str) -> None:
    exe = FUZZ_BUILD / f"fuzz_{target}"
    if not exe.is_file():
        pytest.skip(f"{exe} not built (scripts/fuzz --build-only builds it; needs clang)")
    files = _files(ENGINE_FUZZ / "corpus" / target) + _files(ENGINE_FUZZ / "regressions" / target)
    assert files
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    res = subprocess.run([str(exe), "-runs=1", *map(str, files)], capture_output=True, text=True,
                         timeout=120, env=env)
    assert res.returncode == 0, res.stderr[-4000:]
    assert res.stderr.count("Executed ") == len(files), res.stderr[-2000:]

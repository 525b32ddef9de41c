"""Reader of the resolved run configuration ``run.conf`` (format ``wcf-run`` version 1).

docs/formats.md section 2: ``key = value`` lines, ``#`` starts a comment, blank lines are
ignored.  postproc needs only a few keys, so unknown keys are tolerated here (the engine
is the strict consumer); malformed lines, duplicate keys, and missing or unparsable keys
that postproc asks for are errors naming the file, the line and the key.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path


#: a real number as the engine's reader accepts it (decimal notation; Python's float() would also
#: take "1_000", "nan", "inf" and non-ASCII digits, which the engine rejects)
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", re.ASCII)


#: characters a text line of run.conf must not hold (the engine rejects them too)
_CONTROL = re.compile(r"[\x00-\x08\x0a-\x1f\x7f]")


class RunConfError(ValueError):
    """run.conf is malformed or lacks a key postproc needs."""


@dataclass(frozen=True)
class RunConf:
    """Raw ``key -> (value, line number)`` map of one run.conf, with typed getters."""

    path: Path
    entries: dict[str, tuple[str, int]]

    def has(self, key: str) -> bool:
        return key in self.entries

    def get_str(self, key: str) -> str:
        try:
            return self.entries[key][0]
        except KeyError:
            raise RunConfError(f"{self.path}: missing key {key!r}") from None

    def get_float(self, key: str) -> float:
        value = self.get_str(key)
        line = self.entries[key][1]
        try:
            v = float(value)
        except ValueError:
            raise RunConfError(f"{self.path}:{line}: key {key!r}: {value!r} is not a number") from None
        if math.isfinite(v) and not _NUMBER.fullmatch(value):
            raise RunConfError(f"{self.path}:{line}: key {key!r}: {value!r} is not a number "
                               "(decimal notation expected)")
        if not math.isfinite(v):
            raise RunConfError(f"{self.path}:{line}: key {key!r}: {value!r} is not finite")
        return v

    def get_choice(self, key: str, choices: tuple[str, ...]) -> str:
        value = self.get_str(key)
        if value not in choices:
            line = self.entries[key][1]
            raise RunConfError(f"{self.path}:{line}: key {key!r}: {value!r} is not one of "
                               f"{', '.join(choices)}")
        return value


def parse_run_conf(text: str, path: Path) -> RunConf:
    """Parse run.conf text; ``path`` is used in error messages."""
    entries: dict[str, tuple[str, int]] = {}
    # lines end at "\n" only (as in the engine; str.splitlines() would also split at \f, \x1c,
    # U+2028, ... and number the lines differently); a CR of a CRLF line end is dropped
    for lineno, raw in enumerate(text.split("\n"), start=1):
        if raw.endswith("\r"):
            raw = raw[:-1]
        bad = _CONTROL.search(raw)
        if bad:
            raise RunConfError(f"{path}:{lineno}: control character {bad.group()!r} in a text line")
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if "=" not in line:
            raise RunConfError(f"{path}:{lineno}: expected 'key = value', got {raw.strip()!r}")
        key, value = (s.strip() for s in line.split("=", 1))
        if not key:
            raise RunConfError(f"{path}:{lineno}: empty key in {raw.strip()!r}")
        if key in entries:
            raise RunConfError(f"{path}:{lineno}: duplicate key {key!r} "
                               f"(first set on line {entries[key][1]})")
        entries[key] = (value, lineno)
    return RunConf(path=path, entries=entries)


def read_run_conf(path: str | os.PathLike[str]) -> RunConf:
    """Read and parse a run.conf file."""
    p = Path(path)
    try:
        text = p.read_bytes().decode("utf-8")  # no newline translation: a lone CR is an error
    except OSError as e:
        raise RunConfError(f"{p}: cannot read: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise RunConfError(f"{p}: not UTF-8 text ({e.reason} at byte {e.start})") from None
    return parse_run_conf(text, p)


@dataclass(frozen=True)
class EosParams:
    """Equation of state parameters (run.conf keys rho0, c0, eos, tait_gamma)."""

    rho0: float
    c0: float
    eos: str  # "morris" | "tait"
    tait_gamma: float = 7.0

    @staticmethod
    def from_conf(conf: RunConf) -> "EosParams":
        eos = conf.get_choice("eos", ("morris", "tait"))
        # tait_gamma is needed only by Tait's equation; Morris' ignores it.
        gamma = conf.get_float("tait_gamma") if (eos == "tait" or conf.has("tait_gamma")) else 7.0
        return EosParams(rho0=conf.get_float("rho0"), c0=conf.get_float("c0"), eos=eos,
                         tait_gamma=gamma)


@dataclass(frozen=True)
class KernelParams:
    """What the gauges need from run.conf: h, dp, rho0, mass_fluid, still_water_level."""

    h: float
    dp: float
    rho0: float
    mass_fluid: float
    still_water_level: float

    @staticmethod
    def from_conf(conf: RunConf) -> "KernelParams":
        params = KernelParams(h=conf.get_float("h"), dp=conf.get_float("dp"),
                              rho0=conf.get_float("rho0"),
                              mass_fluid=conf.get_float("mass_fluid"),
                              still_water_level=conf.get_float("still_water_level"))
        for key in ("h", "dp", "rho0", "mass_fluid"):
            if getattr(params, key) <= 0:
                line = conf.entries[key][1]
                raise RunConfError(f"{conf.path}:{line}: key {key!r} must be > 0")
        return params

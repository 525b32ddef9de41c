"""Command-line overrides: ``--set section.field=VALUE``.

Names are the section and field names of :mod:`gencase.config` (the XML element and attribute names),
e.g. ``particles.dp=0.05``, ``run.t_end=1.0``, ``constants.c0=40``, ``waves.height=0.1``. They apply
after parsing and before the range checks, so an override gets the same checks as the file.
Setting ``constants.c0_coef`` clears a c0 given in the file (and the other way round c0 wins anyway).
Gauges and ``damping.enabled`` are not settable; a <damping> element in the file, or setting any
``damping.*`` value, switches the damping zone on.
"""
from __future__ import annotations

import dataclasses

from gencase import config as C
from gencase.errors import CaseError, Origin
from gencase.fields import field_hints, parse_value
from gencase.xmlcase import ParsedCase

_NOT_SETTABLE = {("damping", "enabled")}


def settable_names() -> dict[str, list[str]]:
    """Every NAME accepted by --set, grouped by section: section -> ["field", "field (a|b)", ...]."""
    from typing import Literal, get_args, get_origin

    out: dict[str, list[str]] = {}
    cfg = C.CaseConfig(name="x")
    for section in C.SECTIONS:
        names = []
        for fname, hint in field_hints(type(getattr(cfg, section))).items():
            if (section, fname) in _NOT_SETTABLE:
                continue
            inner = [a for a in get_args(hint) if a is not type(None)] if get_origin(hint) is not Literal else []
            lit = hint if get_origin(hint) is Literal else next(
                (a for a in inner if get_origin(a) is Literal), None)
            names.append(f"{fname} ({'|'.join(get_args(lit))})" if lit is not None else fname)
        out[section] = names
    return out


def apply_override(case: ParsedCase, option: str) -> ParsedCase:
    """Apply one ``NAME=VALUE`` override, returning the updated case (the input is not modified)."""
    origin = Origin(f"--set {option}")
    if "=" not in option:
        raise CaseError("expected NAME=VALUE, e.g. particles.dp=0.05", origin)
    name, text = option.split("=", 1)
    name = name.strip()
    section, _, fname = name.partition(".")
    if section not in C.SECTIONS or not fname:
        raise CaseError(
            f"unknown name {name!r}: expected SECTION.FIELD with SECTION one of {', '.join(C.SECTIONS)}",
            origin,
        )
    current = getattr(case.config, section)
    hints = field_hints(type(current))
    if fname not in hints or (section, fname) in _NOT_SETTABLE:
        names = ", ".join(f for f in hints if (section, f) not in _NOT_SETTABLE)
        raise CaseError(f"unknown name {name!r}: {section} has {names}", origin)
    try:
        value = parse_value(text, hints[fname])
    except ValueError as e:
        raise CaseError(f"{name}: {e}", origin) from None
    changes = {fname: value}
    if section == "constants" and fname == "c0_coef":
        changes["c0"] = None
    if section == "damping":
        changes["enabled"] = True  # setting any damping value switches the zone on
    new_section = dataclasses.replace(current, **changes)
    origins = dict(case.origins)
    origins[f"{section}.{fname}"] = origin
    return dataclasses.replace(
        case,
        config=dataclasses.replace(case.config, **{section: new_section}),
        origins=origins,
        overrides=[*case.overrides, option],
    )


def apply_overrides(case: ParsedCase, options: list[str]) -> ParsedCase:
    """Apply the overrides in order (a later one wins)."""
    for option in options:
        case = apply_override(case, option)
    return case

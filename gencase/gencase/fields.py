"""Typed parsing of configuration values from text (XML attributes and --set values).

The expected type of a value is read from the dataclass annotations of :mod:`gencase.config` and
:mod:`gencase.theory.spec`, so that the XML reader and ``--set`` share one parser and one set of names.
"""
from __future__ import annotations

import dataclasses
import math
import types
import typing
from functools import lru_cache
from typing import Any, Literal, Union, get_args, get_origin


@lru_cache(maxsize=None)
def field_hints(cls: type) -> dict[str, Any]:
    """Type hints of the fields of dataclass ``cls`` (name -> hint), in declaration order."""
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls)}


def describe_type(hint: Any) -> str:
    """A human phrase for the expected type, used in error messages."""
    origin = get_origin(hint)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in get_args(hint))
    if origin in (Union, types.UnionType):
        inner = [a for a in get_args(hint) if a is not type(None)]
        return describe_type(inner[0])
    if origin is tuple:
        return "a comma-separated list of " + describe_type(get_args(hint)[0]).removeprefix("a ")
    return {float: "a finite number", int: "an integer", bool: "true or false", str: "a string"}.get(
        hint, str(hint)
    )


def parse_value(text: str, hint: Any) -> Any:
    """Parse ``text`` as a value of type ``hint``; raise ValueError naming what was expected."""
    origin = get_origin(hint)
    s = text.strip()
    if origin is Literal:
        allowed = get_args(hint)
        if s not in allowed:
            raise ValueError(f"{text!r} is not {describe_type(hint)}")
        return s
    if origin in (Union, types.UnionType):
        inner = [a for a in get_args(hint) if a is not type(None)]
        return parse_value(text, inner[0])
    if origin is tuple:
        item = get_args(hint)[0]
        parts = [p for p in s.replace(",", " ").split()]
        return tuple(parse_value(p, item) for p in parts)
    if hint is bool:
        low = s.lower()
        if low in ("true", "1", "yes"):
            return True
        if low in ("false", "0", "no"):
            return False
        raise ValueError(f"{text!r} is not true or false")
    if hint is int:
        try:
            return int(s)
        except ValueError:
            raise ValueError(f"{text!r} is not an integer") from None
    if hint is float:
        try:
            v = float(s)
        except ValueError:
            raise ValueError(f"{text!r} is not a number") from None
        if not math.isfinite(v):
            raise ValueError(f"{text!r} is not a finite number")
        return v
    if hint is str:
        return text
    raise TypeError(f"unsupported field type {hint!r}")  # a programming error, not bad input

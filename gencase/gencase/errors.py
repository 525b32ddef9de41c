"""Errors of gencase, carrying where the offending value came from (file:line: <element>, or --set)."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Origin:
    """Where a value was given: ``where`` is ``"case.xml:12"`` or ``"--set particles.dp=-1"``;
    ``element`` is a short rendering such as ``<particles dp="-1">`` (empty for --set)."""

    where: str
    element: str = ""

    def prefix(self) -> str:
        """``case.xml:12: <particles dp="-1">`` or ``--set particles.dp=-1``."""
        return f"{self.where}: {self.element}" if self.element else self.where


class CaseError(Exception):
    """A bad case: the message names the file, line and element (or the --set option) and what was
    expected. The CLI prints it on stderr and exits non-zero."""

    def __init__(self, message: str, origin: Origin | None = None) -> None:
        self.origin = origin
        self.detail = message
        super().__init__(f"{origin.prefix()}: {message}" if origin else message)

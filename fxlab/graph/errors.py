"""Diagnostics of the render graph: every problem carries the effect.yaml path and line.

Loading and compiling collect diagnostics instead of stopping at the first one, so that a
user fixing an effect sees every mistake at once, in file order.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class GraphDiagnostic:
    """One problem (or warning) found in an effect, at a YAML line where known."""

    path: str
    line: int | None
    message: str
    passes: tuple[str, ...] = ()
    severity: str = "error"  # "error" or "warning"

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}" if self.line else self.path
        return f"{where}: {self.severity}: {self.message}"


class GraphError(Exception):
    """An effect that cannot be loaded or compiled; str() lists every diagnostic, one per line."""

    diagnostics: list[GraphDiagnostic]

    def __init__(self, diagnostics: Iterable[GraphDiagnostic]) -> None:
        self.diagnostics = list(diagnostics)
        super().__init__("\n".join(str(d) for d in self.diagnostics))


def closest(name: str, candidates: Iterable[str]) -> str | None:
    """The candidate most like `name` (difflib), or None when nothing is close."""
    matches = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return matches[0] if matches else None


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """A ' (did you mean 'x'?)' suffix for an error message, or '' when nothing is close."""
    best = closest(name, candidates)
    return f" (did you mean '{best}'?)" if best is not None else ""


class Diagnostics:
    """Collects errors and warnings for one file, to be raised together."""

    def __init__(self, path: str, origins: Mapping[str, tuple[str, str]] | None = None) -> None:
        self.path = path
        self.origins = origins or {}  # pass -> (its file, where used): passes that came from a sub-graph
        self.items: list[GraphDiagnostic] = []

    def _where(self, message: str, passes: tuple[str, ...]) -> tuple[str, str]:
        """A problem of a sub-graph's pass is reported in the sub-graph's file, saying where it is used."""
        origin = self.origins.get(passes[0]) if passes else None
        if origin is None:
            return self.path, message
        return origin[0], f"{message} ({origin[1]})"

    def error(self, line: int | None, message: str, passes: tuple[str, ...] = ()) -> None:
        path, message = self._where(message, passes)
        self.items.append(GraphDiagnostic(path, line or None, message, passes))

    def warning(self, line: int | None, message: str, passes: tuple[str, ...] = ()) -> None:
        path, message = self._where(message, passes)
        self.items.append(GraphDiagnostic(path, line or None, message, passes, "warning"))

    @property
    def errors(self) -> list[GraphDiagnostic]:
        return [d for d in self.items if d.severity == "error"]

    @property
    def warnings(self) -> tuple[GraphDiagnostic, ...]:
        return tuple(sorted((d for d in self.items if d.severity != "error"), key=_line_key))

    def raise_if_errors(self) -> None:
        """Raise a GraphError with every error, in line order, if there is any."""
        errors = self.errors
        if errors:
            raise GraphError(sorted(errors, key=_line_key))


def _line_key(d: GraphDiagnostic) -> int:
    return d.line or 0

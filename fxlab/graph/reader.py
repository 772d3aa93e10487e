"""Typed, line-aware access to a parsed effect.yaml, collecting every problem at once.

Each bad value is recorded with its line and replaced by the default, so that loading goes
on and the user sees every mistake in one go.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from pathlib import Path
from types import MappingProxyType
from typing import Any

from fxlab.graph.errors import Diagnostics, did_you_mean
from fxlab.sandbox import LIBRARY, outside_message
from fxlab.yamlio import LinedDict

IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def describe(v: object) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return f"the number {v}"
    if isinstance(v, str):
        return f"the string '{v}'"
    return "a mapping" if isinstance(v, dict) else "a list" if isinstance(v, list) else type(v).__name__


def is_num(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def plain(v: Any) -> Any:
    """Strip line bookkeeping: mappings become read-only, lists become tuples."""
    if isinstance(v, dict):
        return MappingProxyType({str(k): plain(x) for k, x in v.items()})
    if isinstance(v, list):
        return tuple(plain(x) for x in v)
    return v


class Reader:
    """Typed access to one effect.yaml; each bad value is recorded and replaced by its default."""

    def __init__(self, path: Path) -> None:
        self.diags = Diagnostics(str(path))
        self.root = path.parent
        self.folders: list[Path] | None = [path.parent.resolve(), LIBRARY]  # see fxlab.sandbox

    def err(self, line: int | None, message: str) -> None:
        self.diags.error(line, message)

    def mapping(self, v: object, line: int, what: str) -> LinedDict | None:
        if isinstance(v, LinedDict):
            return v
        self.err(line, f"{what} must be a mapping, not {describe(v)}")
        return None

    def keys(self, m: LinedDict, allowed: Sequence[str], what: str) -> None:
        for k in m:
            if k not in allowed:
                self.err(m.line_of(k), f"unknown key '{k}' in {what}{did_you_mean(k, allowed)}")

    def str_(self, m: LinedDict, key: str, what: str, required: bool = False) -> str | None:
        if key not in m:
            if required:
                self.err(m.line, f"{what}: '{key}' is required")
            return None
        v = m[key]
        if isinstance(v, str) and v.strip():
            return v
        self.err(m.line_of(key), f"{what}: '{key}' must be a non-empty string, not {describe(v)}")
        return None

    def num(self, m: LinedDict, key: str, what: str, default: float,
            lo: float | None = None, hi: float | None = None, open_lo: bool = False) -> float:  # fmt: skip
        if key not in m:
            return default
        v = m[key]
        if not is_num(v):
            self.err(m.line_of(key), f"{what}: '{key}' must be a number, not {describe(v)}")
            return default
        f = float(v)
        if (lo is not None and (f < lo or (open_lo and f == lo))) or (hi is not None and f > hi):
            rng = f"{'above' if open_lo else 'at least'} {lo:g}" if lo is not None else ""
            rng += (" and " if rng and hi is not None else "") + (f"at most {hi:g}" if hi is not None else "")
            self.err(m.line_of(key), f"{what}: '{key}' must be {rng}, not {v}")
            return default
        return f

    def int_(self, m: LinedDict, key: str, what: str, default: int | None,
             lo: int | None = None, hi: int | None = None) -> int | None:  # fmt: skip
        if key not in m:
            return default
        v = m[key]
        if not isinstance(v, int) or isinstance(v, bool):
            self.err(m.line_of(key), f"{what}: '{key}' must be a whole number, not {describe(v)}")
            return default
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            self.err(m.line_of(key), f"{what}: '{key}' must be between {lo} and {hi}, not {v}")
            return default
        return v

    def bool_(self, m: LinedDict, key: str, what: str, default: bool) -> bool:
        v = m.get(key, default)
        if isinstance(v, bool):
            return v
        self.err(m.line_of(key), f"{what}: '{key}' must be true or false, not {describe(v)}")
        return default

    def choice(self, m: LinedDict, key: str, what: str, choices: Sequence[str], default: str) -> str:
        if key not in m:
            return default
        v = m[key]
        if isinstance(v, str) and v in choices:
            return v
        hint = did_you_mean(v, choices) if isinstance(v, str) else ""
        self.err(m.line_of(key), f"{what}: '{key}' must be one of {', '.join(choices)}, "
                                 f"not {describe(v)}{hint}")  # fmt: skip
        return default

    def nums(self, m: LinedDict, key: str, what: str, n: int) -> tuple[float, ...] | None:
        if key not in m:
            return None
        v = m[key]
        if isinstance(v, list) and len(v) == n and all(is_num(x) for x in v):
            return tuple(float(x) for x in v)
        self.err(m.line_of(key), f"{what}: '{key}' must be a list of {n} numbers, not {describe(v)}")
        return None

    def vec3(self, m: LinedDict, key: str, what: str, default: tuple[float, float, float],
             scalar_ok: bool = False) -> tuple[float, float, float]:  # fmt: skip
        if scalar_ok and is_num(m.get(key)):
            f = float(m[key])
            return (f, f, f)
        v = self.nums(m, key, what, 3)
        return (v[0], v[1], v[2]) if v is not None else default

    def defines(self, m: LinedDict, what: str) -> tuple[tuple[str, str], ...]:
        d = self.mapping(m["defines"], m.line_of("defines"), f"{what}: 'defines'") if "defines" in m else None
        out: list[tuple[str, str]] = []
        for name, v in (d or {}).items():
            line = d.line_of(name) if d is not None else None
            if not IDENT.match(name):
                self.err(line, f"{what}: define '{name}' is not a valid GLSL identifier")
            elif isinstance(v, bool):
                out.append((name, "1" if v else "0"))
            elif v is None or is_num(v) or (isinstance(v, str) and "\n" not in v):
                out.append((name, "" if v is None else str(v)))
            else:
                self.err(line, f"{what}: define '{name}' must be a number, string or bool, not {describe(v)}")
        return tuple(out)

    def file(self, rel: str, line: int, what: str) -> None:
        """Refuse absolute paths and report missing files now, with the line."""
        if Path(rel).is_absolute():
            self.err(line, f"{what}: '{rel}' must be relative to the effect folder")
        elif (outside := outside_message(self.root / rel, self.folders, "file", rel)) is not None:
            self.err(line, f"{what}: {outside}")
        elif not (self.root / rel).is_file():
            self.err(line, f"{what}: file '{rel}' not found in {self.root}")

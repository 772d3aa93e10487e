"""Driver compile and link logs turned into diagnostics at the user's own file:line.

Each GL vendor prints its info log in its own shape, and moderngl wraps it in a banner. The
parser accepts the shapes below, strips the banner, and maps every location through the
ExpandedSource that produced the shader (see fxlab.shaders.source for why the line number, not
the source number, carries the file on Mesa):

* Mesa:    ``0:12(3): error: ...``, ``0:12(3): warning: ...``, ``0:2(1): preprocessor error: ...``
* NVIDIA:  ``0(12) : error C0000: ...``, ``0(12) : warning C7050: ...``
* others (glslang, ANGLE, AMD, Intel, Apple): ``ERROR: 0:12: 'x' : undeclared identifier``
* link errors without a place: ``error: vertex shader output `v_uv' ...`` (location None)

Lines that match nothing are kept: indented ones continue the previous message, others become
their own location-less diagnostic, so no driver text is ever lost. Summary lines such as
``ERROR: 2 compilation errors.  No code generated.`` are dropped as noise.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, replace

from fxlab.params.spec import SourceLocation
from fxlab.shaders.source import ExpandedSource

__all__ = ["Diagnostic", "detect_stage", "format_diagnostics", "notes_of", "parse_log"]


@dataclass(frozen=True)
class Diagnostic:
    """One message from a driver log, located in the original (pre-include) source."""

    severity: str  # "error" | "warning" | "note"
    message: str
    location: SourceLocation | None
    raw: str
    column: int | None = None  # 1-based, when the driver gives one (Mesa)
    code: str = ""  # vendor message id such as "C0000" (NVIDIA) or "#143" (AMD)
    stage: str = ""  # "vertex", "fragment", ..., "link"; '' when unknown

    def __str__(self) -> str:
        if self.location is None:
            return f"{self.severity}: {self.message}"
        return f"{self.location}: {self.severity}: {self.message}"


_MESA_RE = re.compile(
    r"^(?P<src>\d+):(?P<line>\d+)\((?P<col>\d+)\):\s*"
    r"(?P<sev>(?:preprocessor )?(?:error|warning|note|info))\s*:\s?(?P<msg>.*)$",
    re.IGNORECASE,
)
_NVIDIA_RE = re.compile(
    r"^(?P<src>\d+)?\((?P<line>\d+)\)\s*:\s*(?P<sev>fatal error|error|warning|note|info)"
    r"(?:\s+(?P<code>[A-Z]\d+))?\s*:\s?(?P<msg>.*)$",
    re.IGNORECASE,
)
_GENERIC_RE = re.compile(
    r"^(?P<sev>ERROR|WARNING|NOTE|INFO|FATAL ERROR)\s*:\s*"
    r"(?:(?P<src>[^\s:()]+):(?P<line>\d+):)?\s*(?P<msg>.*)$",
    re.IGNORECASE,
)
_BARE_RE = re.compile(r"^(?P<sev>fatal error|error|warning|note|info)\s*:\s?(?P<msg>.*)$", re.IGNORECASE)
_AMD_CODE_RE = re.compile(r"^(?:error|warning)\(#(?P<code>\d+)\)\s*(?P<msg>.*)$", re.IGNORECASE)
_SUMMARY_RE = re.compile(
    r"compilation errors?\.?\s+no code generated|^\d+ compilation errors?", re.IGNORECASE
)
_BANNER_RE = re.compile(r"^GLSL (?:Compiler|Linker) failed$")
_UNDERLINE_RE = re.compile(r"^[=\-]{3,}$")

_STAGE_NAMES = {
    "vertex_shader": "vertex",
    "fragment_shader": "fragment",
    "geometry_shader": "geometry",
    "tess_control_shader": "tess_control",
    "tess_evaluation_shader": "tess_evaluation",
    "compute_shader": "compute",
    "program": "link",
    "vertex info": "vertex",
    "fragment info": "fragment",
    "geometry info": "geometry",
    "link info": "link",
}


def _severity(word: str) -> str:
    word = word.lower()
    if "error" in word:
        return "error"
    if "warning" in word:
        return "warning"
    return "note"


def _stage_header(line: str) -> str | None:
    key = line.strip().lower()
    return _STAGE_NAMES.get(key, key.replace(" ", "_") or None)


def detect_stage(log: str) -> str | None:
    """The stage named in moderngl's banner ('fragment', 'link', ...), to pick the right source."""
    lines = log.splitlines()
    for i in range(len(lines) - 1):
        if lines[i].strip() and _UNDERLINE_RE.match(lines[i + 1].strip()):
            return _stage_header(lines[i])
    return None


def _place(
    src: str | None, line: int, source: ExpandedSource | None, preprocessor: bool
) -> SourceLocation | None:
    if src is None and line == 0:
        return None
    if source is None:
        return SourceLocation(f"<source {src or 0}>", line)
    if src is not None and not src.isdigit():
        return SourceLocation(src, line)  # glslang with named files
    if preprocessor and source.legacy_line_numbers:
        line += 1  # Mesa's preprocessor counts '#line N' as N even before GLSL 3.30
    return source.locate(int(src or 0), line)


def _parse_line(text: str, source: ExpandedSource | None, stage: str) -> Diagnostic | None:
    """One log line as a Diagnostic, or None when it has none of the known shapes."""
    m = _MESA_RE.match(text)
    if m:
        sev = m.group("sev")
        loc = _place(m.group("src"), int(m.group("line")), source, sev.lower().startswith("pre"))
        return Diagnostic(_severity(sev), m.group("msg").strip(), loc, text, int(m.group("col")), stage=stage)
    m = _NVIDIA_RE.match(text)
    if m:
        loc = _place(m.group("src"), int(m.group("line")), source, False)
        code = m.group("code") or ""
        return Diagnostic(_severity(m.group("sev")), m.group("msg").strip(), loc, text, None, code, stage)
    m = _GENERIC_RE.match(text)
    if m:
        msg = m.group("msg").strip()
        code = ""
        amd = _AMD_CODE_RE.match(msg)
        if amd:
            code, msg = "#" + amd.group("code"), amd.group("msg").strip()
        line = m.group("line")
        loc = _place(m.group("src"), int(line), source, False) if line is not None else None
        return Diagnostic(_severity(m.group("sev")), msg, loc, text, None, code, stage)
    m = _BARE_RE.match(text)
    if m:
        return Diagnostic(_severity(m.group("sev")), m.group("msg").strip(), None, text, stage=stage)
    return None


def parse_log(log: str, source: ExpandedSource | None = None, stage: str = "") -> list[Diagnostic]:
    """Parse a driver info log (or a moderngl.Error message) into diagnostics, in log order.

    ``source`` maps locations to original files; without it a location reads
    ``<source S>:LINE``. A stage named in moderngl's banner overrides ``stage``.
    """
    lines = log.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    diags: list[Diagnostic] = []
    current_stage = stage
    i = 0
    while i < len(lines):
        text = lines[i].rstrip()
        stripped = text.strip()
        i += 1
        if not stripped or _BANNER_RE.match(stripped) or _UNDERLINE_RE.match(stripped):
            continue
        if i < len(lines) and _UNDERLINE_RE.match(lines[i].strip()):
            current_stage = _stage_header(stripped) or current_stage
            i += 1
            continue
        if _SUMMARY_RE.search(stripped):
            continue
        diag = _parse_line(stripped, source, current_stage)
        if diag is not None:
            diags.append(diag)
        elif diags and text[:1].isspace():
            last = diags[-1]
            diags[-1] = replace(last, message=f"{last.message}\n{stripped}", raw=f"{last.raw}\n{text}")
        else:
            low = stripped.lower()
            severity = "error" if ("error" in low or "fail" in low) else _severity(low)
            diags.append(Diagnostic(severity, stripped, None, text, stage=current_stage))
    return diags


def notes_of(source: ExpandedSource) -> list[Diagnostic]:
    """What the expander changed on purpose (a dropped '#version'), as note diagnostics."""
    return [Diagnostic("note", message, location, "") for location, message in source.notes]


def format_diagnostics(diags: Sequence[Diagnostic]) -> str:
    """One diagnostic per line, exact repeats removed (drivers echo the same message)."""
    seen: set[str] = set()
    out: list[str] = []
    for diag in diags:
        text = str(diag)
        if text not in seen:
            seen.add(text)
            out.append(text)
    return "\n".join(out)

"""The workbench's log: compile errors at file:line, reloads, preset warnings, saves.

Build errors arrive from the renderer as text ("pass 'main': shader build failed:" followed
by "path:line: error: message" lines, already mapped to the original file by
fxlab.shaders). They are split here into one entry per diagnostic with the location kept
apart, so the log can show paths relative to the effect folder and the viewport overlay can
list exactly the current errors. Pure Python.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

LEVELS = ("error", "warning", "reload", "info")
_DIAG = re.compile(r"^(?P<path>.+?):(?P<line>\d+):\s*(?P<sev>error|warning|note)\s*:\s*(?P<msg>.*)$")
_LOCATED = re.compile(r"^(?P<path>/[^:\s]+|[A-Za-z]:\\[^:]+|[^\s:]+\.\w+):(?P<line>\d+)(?::\d+)?:\s*(?P<msg>.*)$")


@dataclass(frozen=True)
class LogEntry:
    level: str
    text: str
    location: str | None = None  # "file:line" relative to the effect folder where possible
    stamp: float = field(default_factory=time.time)

    def __str__(self) -> str:
        where = f"{self.location}: " if self.location else ""
        return f"{where}{self.text}"

    def as_dict(self) -> dict[str, object]:
        return {"level": self.level, "text": self.text, "location": self.location, "stamp": self.stamp,
                "line": str(self)}


class LogBook:
    """A bounded list of entries, newest last."""

    def __init__(self, limit: int = 1000) -> None:
        self.limit = limit
        self.entries: list[LogEntry] = []
        self.echo: Callable[[LogEntry], None] | None = None  # e.g. print to stderr as well

    def add(self, level: str, text: str, location: str | None = None) -> LogEntry:
        if level not in LEVELS:
            raise ValueError(f"log level must be one of {LEVELS}, not {level!r}")
        entry = LogEntry(level, text, location)
        self.entries.append(entry)
        if len(self.entries) > self.limit:
            del self.entries[: len(self.entries) - self.limit]
        if self.echo is not None:
            self.echo(entry)
        return entry

    def extend(self, entries: Iterable[LogEntry]) -> None:
        for e in entries:
            self.add(e.level, e.text, e.location)

    def clear(self) -> None:
        self.entries.clear()


def parse_messages(messages: Iterable[str], display: Callable[[str], str] = str) -> list[LogEntry]:
    """Renderer / loader messages -> one entry per diagnostic, locations shown through `display`.

    Lines without a location stay whole ("pass 'main': shader build failed:" becomes a
    header entry); a message whose first line is "path:line: text" keeps that location.
    """
    out: list[LogEntry] = []
    for message in messages:
        for raw in message.splitlines():
            line = raw.strip()
            if not line:
                continue
            m = _DIAG.match(line)
            if m:
                level = "warning" if m["sev"] == "warning" else "error"
                text = f"{m['sev']}: {m['msg']}" if m["sev"] != "error" else m["msg"]
                out.append(LogEntry(level, text, f"{display(m['path'])}:{m['line']}"))
                continue
            m = _LOCATED.match(line)
            if m:
                out.append(LogEntry("error", m["msg"], f"{display(m['path'])}:{m['line']}"))
                continue
            out.append(LogEntry("error", line.rstrip(":")))
    return out

"""GLSL source expansion: ``#include``, ``#pragma once``, injected defines and ``#line`` bookkeeping.

GL drivers know nothing of files, so fxlab splices includes into one string before compiling
and must still report errors at the user's own file:line. That needs care, because what the
drivers do with ``#line`` differs from what the spec suggests (measured on Mesa 22.3 llvmpipe):

* ``#line N "file"`` is rejected by Mesa without ARB_shading_language_include, so only the
  integer form ``#line N S`` is emitted, and ``ExpandedSource.files`` maps S back to a path.
* For ``#version 330`` and later (and any ES version) the line after ``#line N`` is line N; for
  desktop versions below 330 the compiler numbers it N + 1 (the old spec wording), while Mesa's
  preprocessor still says N. The emitted numbers are adjusted to the root's version.
* Mesa drops the source number S from most semantic errors (an undeclared identifier inside a
  function body is reported as ``0:LINE``); only syntax and preprocessor errors keep it. So the
  source number is also encoded into the line number: a line n of source S >= 1 is emitted as
  ``S * line_stride + n`` (``#line 100012 1`` is line 12 of source 1). ``locate`` decodes either
  way, so the mapping is right whether or not the driver kept S. The root (source 0) keeps its
  natural numbers, so a raw log about the root file reads as usual.
* ``#line`` directives inside a skipped ``#if`` region are ignored by the driver, so every
  ``#else``/``#elif``/``#endif`` that follows an include in a conditional is followed by a fresh
  ``#line`` to put the numbering back.

Policy decisions: a ``#version`` in an included file is dropped (replaced by a blank line) with a
note in ``ExpandedSource.notes``, so include files can carry one for editors and linters. A missing
include inside a conditional block becomes an ``#error`` directive in place, because the driver's
preprocessor may skip that branch; an unconditional missing include raises ShaderSourceError.
"""

from __future__ import annotations

import contextlib
import contextvars
import functools
import os
import re
from collections import OrderedDict
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from math import isfinite
from pathlib import Path

from fxlab import limits
from fxlab.params.spec import SourceLocation
from fxlab.sandbox import outside_message
from fxlab.shaders.glsl_scan import blank_comments

__all__ = [
    "DEFAULT_LINE_STRIDE",
    "ExpandedSource",
    "ShaderSourceError",
    "files_read_once",
    "expand",
    "expand_text",
    "format_define",
]

DEFAULT_LINE_STRIDE = 100_000
"""Smallest line-number stride used to encode source numbers (grows for longer files)."""


class ShaderSourceError(Exception):
    """A shader cannot be assembled: missing or unreadable include, or an include cycle.

    ``location`` is where the offending ``#include`` is (None for the root file itself);
    ``chain`` lists the files of a cycle, first and last being the same file.
    """

    def __init__(
        self, message: str, location: SourceLocation | None = None, chain: tuple[str, ...] = ()
    ) -> None:
        self.message = message
        self.location = location
        self.chain = chain
        super().__init__(f"{location}: {message}" if location is not None else message)


@dataclass(frozen=True)
class ExpandedSource:
    """One compile-ready GLSL string plus what is needed to map driver lines back to files."""

    text: str
    files: tuple[str, ...]
    dependencies: frozenset[Path]
    line_stride: int = DEFAULT_LINE_STRIDE
    legacy_line_numbers: bool = False  # '#version' < 330: the compiler counts '#line N' as N + 1
    notes: tuple[tuple[SourceLocation, str], ...] = ()
    origins: tuple[tuple[int, int] | None, ...] = field(default=(), repr=False, compare=False)

    def locate(self, source: int, line: int) -> SourceLocation:
        """Map a driver's (source-string number, line) to the original file:line.

        The line number is trusted over the source number because Mesa often reports 0.
        """
        if line >= self.line_stride:
            encoded, local = divmod(line, self.line_stride)
            if 0 < encoded < len(self.files):
                return SourceLocation(self.files[encoded], local)
        if 0 <= source < len(self.files):
            return SourceLocation(self.files[source], line)
        return SourceLocation(f"<source {source}>", line)

    def location_of(self, output_line: int) -> SourceLocation | None:
        """Original file:line of a 1-based line of ``text``; None for lines fxlab generated."""
        if not 1 <= output_line <= len(self.origins):
            return None
        origin = self.origins[output_line - 1]
        if origin is None:
            return None
        return SourceLocation(self.files[origin[0]], origin[1])


# --- lexical helpers -------------------------------------------------------------------------

_DIRECTIVE_RE = re.compile(r"^\s*#\s*(\w+)\s*(.*?)\s*$")
_INCLUDE_ARG_RE = re.compile(r'^(?:"([^"]+)"|<([^>]+)>)$')
_IDENT_RE = re.compile(r"^[A-Za-z_]\w*$")
_VERSION_RE = re.compile(r"^(\d+)\s*(\w+)?$")
_COMMENTED_INCLUDE_RE = re.compile(r"#\s*include")
_CONDITIONAL_OPEN = frozenset({"if", "ifdef", "ifndef"})
_CONDITIONAL_SWITCH = frozenset({"else", "elif"})


def _split_lines(text: str) -> list[str]:
    """Split like a GLSL preprocessor does: \\r\\n, \\r and \\n end a line, nothing else."""
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines


@dataclass(frozen=True)
class _Line:
    text: str
    code: str  # comments stripped
    directive: str  # '' when not a preprocessor directive
    argument: str


@functools.lru_cache(maxsize=256)
def _lex(text: str) -> tuple[_Line, ...]:
    """The lines of a file, each with its comments blanked and its directive split off; kept for
    recent texts (a reload expands the edited stage again, and only one of its files changed)."""
    raws = _split_lines(text)
    codes = blank_comments("\n".join(raws)).split("\n") if raws else []  # comments blanked by the one GLSL scanner
    lines: list[_Line] = []
    for raw, code in zip(raws, codes, strict=True):
        code = code.rstrip()
        match = _DIRECTIVE_RE.match(code)
        if match:
            lines.append(_Line(raw, code, match.group(1), match.group(2)))
        else:
            lines.append(_Line(raw, code, "", ""))
    return tuple(lines)


def _guard_span(lines: Sequence[_Line]) -> tuple[int, int] | None:
    """Indices of the '#ifndef X' and its '#endif' if they wrap the whole file, else None."""
    significant = [i for i, ln in enumerate(lines) if ln.code.strip()]
    if len(significant) < 3:
        return None
    first, second, last = significant[0], significant[1], significant[-1]
    head, define = lines[first], lines[second]
    if head.directive != "ifndef" or define.directive != "define":
        return None
    macro = head.argument.strip()
    if not _IDENT_RE.match(macro) or define.argument.split(None, 1)[:1] != [macro]:
        return None
    depth = 0
    for i in significant:
        d = lines[i].directive
        if d in _CONDITIONAL_OPEN:
            depth += 1
        elif d == "endif":
            depth -= 1
            if depth == 0:
                return (first, i) if i == last else None
    return None


def _parse_version(argument: str) -> tuple[int, bool]:
    """Version number and whether it is GLSL ES (ES 1.00 is written '#version 100')."""
    match = _VERSION_RE.match(argument)
    if not match:
        return 330, False
    number = int(match.group(1))
    return number, match.group(2) == "es" or number == 100


def format_define(name: str, value: object) -> str:
    """The '#define' line for one injected define: bools become 1/0, None a bare define."""
    if not _IDENT_RE.match(name) or name.startswith("GL_"):
        raise ValueError(f"invalid define name {name!r} (identifiers only, GL_ is reserved)")
    if value is None:
        return f"#define {name}"
    if isinstance(value, bool):
        text = "1" if value else "0"
    elif isinstance(value, int):
        text = str(value)
    elif isinstance(value, float):
        if not isfinite(value):
            raise ValueError(f"define {name}: GLSL has no literal for {value!r}")
        text = repr(value)
    elif isinstance(value, str):
        if "\n" in value or "\r" in value:
            raise ValueError(f"define {name}: value must be a single line")
        text = value.strip()
    else:
        raise TypeError(f"define {name}: unsupported value type {type(value).__name__}")
    return f"#define {name} {text}".rstrip()


# --- expansion -------------------------------------------------------------------------------


@dataclass
class _Item:
    text: str
    origin: tuple[int, int] | None  # (source number, original line) or None for generated lines
    sync: bool = False  # force a '#line' before this line


@dataclass
class _File:
    number: int
    display: str
    lines: tuple[_Line, ...]
    guarded: bool
    once: bool


class _Expander:
    """State of one expansion: one per root, so '#pragma once' means once per root."""

    def __init__(self, include_paths: Sequence[Path], allowed: Sequence[Path] | None,
                 virtual: Mapping[Path, str] | None = None) -> None:
        self.include_paths = [Path(p) for p in include_paths]
        self.allowed = None if allowed is None else [Path(p).resolve() for p in allowed]
        self.virtual = {Path(p).resolve(): t for p, t in (virtual or {}).items()}  # files served from memory
        self.size = 0  # bytes emitted so far
        self.max_size = limits.EXPANDED_SHADER_BYTES.value  # read once: the environment lookup costs per line
        self.includes = 0  # include directives expanded so far
        self._found: dict[tuple[str, Path], tuple[Path | None, list[Path]]] = {}
        self._resolved: dict[Path, Path] = {}
        self._inside: set[Path] = set()  # includes already found inside the allowed folders
        self.files: list[_File] = []
        self.by_path: dict[Path, _File] = {}
        self.dependencies: set[Path] = set()
        self.done: set[Path] = set()  # guarded/once files already expanded unconditionally
        self.maybe_skipped: set[Path] = set()  # once files expanded where the driver may skip them
        self.stack: list[Path] = []
        self.items: list[_Item] = []
        self.notes: list[tuple[SourceLocation, str]] = []
        # what the result was made of, for `_Kept`: every file probed in a search and what was there,
        # every file read (as named, as resolved, its text)
        self.probes: list[tuple[Path, bool]] = []
        self.read: list[tuple[Path, Path, str]] = []

    def register(self, resolved: Path | None, display: str, text: str) -> _File:
        lines = _lex(text)
        once = any(ln.directive == "pragma" and ln.argument.split()[:1] == ["once"] for ln in lines)
        info = _File(len(self.files), display, lines, _guard_span(lines) is not None, once)
        self.files.append(info)
        if resolved is not None:
            self.by_path[resolved] = info
            self.dependencies.add(resolved)
        return info

    def load(self, path: Path, display: str, where: SourceLocation | None) -> tuple[Path, _File]:
        resolved = self._resolved.get(path) or self._resolved.setdefault(path, path.resolve())
        known = self.by_path.get(resolved)
        if known is not None:
            return resolved, known
        try:
            if resolved in self.virtual:
                text = self.virtual[resolved]
            else:
                size = path.stat().st_size
                limits.SHADER_BYTES.check(display, size)
                text = path.read_text(encoding="utf-8")
                self.read.append((path, resolved, text))
        except limits.LimitError as exc:
            raise ShaderSourceError(str(exc), where) from None
        except (OSError, UnicodeDecodeError) as exc:
            raise ShaderSourceError(f"cannot read {display}: {exc}", where) from None
        return resolved, self.register(resolved, display, text)


    def find(self, name: str, base_dir: Path) -> tuple[Path | None, list[Path]]:
        key = (name, base_dir)  # a file included from many places is looked up once
        if key in self._found:
            return self._found[key]
        searched = [base_dir, *self.include_paths]
        result: tuple[Path | None, list[Path]] = (None, searched)
        for folder in searched:
            candidate = folder / name
            is_file = candidate.is_file()
            self.probes.append((candidate, is_file))
            if is_file or candidate.resolve() in self.virtual:
                result = (candidate, searched)
                break
        self._found[key] = result
        return result

    def emit_file(self, info: _File, base_dir: Path, start: int, unconditional: bool) -> None:
        """Append the lines of one file from index ``start``, expanding its includes."""
        span = _guard_span(info.lines) if info.guarded else None
        depth = 0
        needs_sync = False
        sync_next = False
        for index in range(start, len(info.lines)):
            line = info.lines[index]
            number = index + 1
            here = SourceLocation(info.display, number)
            d = line.directive
            in_guard = span is not None and span[0] < index < span[1]
            effective_depth = depth - (1 if in_guard else 0)
            text = line.text
            if d in _CONDITIONAL_OPEN:
                depth += 1
            elif d == "endif":
                depth = max(depth - 1, 0)
            if d == "include":
                self.include(line, here, info.number, base_dir, unconditional and effective_depth == 0)
                if depth > 0:
                    needs_sync = True
                sync_next = True
                continue
            if d == "pragma" and line.argument.split()[:1] == ["once"]:
                text = ""
            elif d == "version" and info.number != 0:
                self.notes.append((here, f"'#version {line.argument}' in an included file was dropped"))
                text = ""
            elif "include" in text and d != "include" and _COMMENTED_INCLUDE_RE.search(text):
                text = line.code  # a commented-out '#include': moderngl's own resolver would still act on it
            self.size += len(text) + 1
            if self.size > self.max_size:
                message = limits.EXPANDED_SHADER_BYTES.message("the expanded shader", self.size)
                raise ShaderSourceError(message + " (is a file included many times without a guard?)", here)
            self.items.append(_Item(text, (info.number, number), sync_next))
            sync_next = needs_sync and (d == "endif" or d in _CONDITIONAL_SWITCH)

    def include(
        self, line: _Line, here: SourceLocation, number: int, base_dir: Path, unconditional: bool
    ) -> None:
        match = _INCLUDE_ARG_RE.match(line.argument)
        if not match:
            raise ShaderSourceError(f'malformed #include {line.argument!r}: expected "file" or <file>', here)
        name = match.group(1) or match.group(2)
        self.includes += 1
        if self.includes > limits.INCLUDES.value:
            message = limits.INCLUDES.message("this shader", self.includes)
            raise ShaderSourceError(message + " (is a file included many times without a guard?)", here)
        if len(self.stack) >= limits.INCLUDE_DEPTH.value:
            raise ShaderSourceError(limits.INCLUDE_DEPTH.message(f'#include "{name}"', len(self.stack) + 1), here)
        found, searched = self.find(name, base_dir)
        outside = None
        if found is not None and found not in self._inside:
            outside = outside_message(found, self.allowed, "include", name)
            if outside is None:
                self._inside.add(found)
        if outside is not None:
            raise ShaderSourceError(outside + " or add its folder to include_paths", here)
        if found is None:
            folders = ", ".join(str(f) for f in searched)
            message = f'cannot find include "{name}" (searched: {folders})'
            if unconditional:
                raise ShaderSourceError(message, here)
            # The driver may skip this branch; let it complain only if the branch is live.
            self.items.append(_Item(f"#error fxlab: {message}", (number, here.line), True))
            return
        display = os.path.normpath(found)
        resolved, info = self.load(found, display, here)
        if resolved in self.stack:
            if info.guarded or info.once:
                return  # the driver's preprocessor would skip it: its guard is already defined
            chain = [self.by_path[p].display for p in self.stack[self.stack.index(resolved) :]]
            chain.append(info.display)
            raise ShaderSourceError("include cycle: " + " -> ".join(chain), here, tuple(chain))
        if resolved in self.done:
            return
        if unconditional and (info.guarded or info.once):
            self.done.add(resolved)
        self.stack.append(resolved)
        guard = f"FXLAB_ONCE_{info.number}"
        # '#pragma once' is not GLSL. Where fxlab cannot tell whether the driver will skip an
        # earlier copy, it hands the driver a real guard instead.
        wrap = info.once and (not unconditional or resolved in self.maybe_skipped)
        if info.once and not unconditional:
            self.maybe_skipped.add(resolved)
        if wrap:
            self.items.append(_Item(f"#ifndef {guard}", None))
            self.items.append(_Item(f"#define {guard}", None))
        self.emit_file(info, found.parent, 0, unconditional)
        if wrap:
            self.items.append(_Item("#endif", None))
        self.stack.pop()


def _render(
    items: Sequence[_Item], stride: int, legacy: bool
) -> tuple[str, tuple[tuple[int, int] | None, ...]]:
    """Join items into text, inserting '#line N S' wherever the driver's count would drift."""
    out: list[str] = []
    origins: list[tuple[int, int] | None] = []
    current = (0, 1)  # what the driver thinks the next line is
    for index, item in enumerate(items):
        # Nothing may precede '#version', so line 1 never gets a '#line' in front of it.
        if index and item.origin is not None and (item.sync or item.origin != current):
            source, line = item.origin
            value = line + (source * stride if source else 0) - (1 if legacy else 0)
            out.append(f"#line {value} {source}")
            origins.append(None)
            current = item.origin
        out.append(item.text)
        origins.append(item.origin)
        current = (current[0], current[1] + 1)
    return "\n".join(out) + "\n", tuple(origins)


def _assemble(
    root: _File,
    root_path: Path | None,
    expander: _Expander,
    base_dir: Path,
    defines: Mapping[str, object],
    default_version: str,
) -> ExpandedSource:
    lines = root.lines
    version_index = next((i for i, ln in enumerate(lines) if ln.code.strip()), None)
    if version_index is not None and lines[version_index].directive == "version":
        version_arg = lines[version_index].argument
        expander.items.append(_Item(lines[version_index].text.strip(), (0, version_index + 1)))
        start = version_index + 1
    else:
        version_line = default_version.strip()
        match = _DIRECTIVE_RE.match(version_line)
        if not match or match.group(1) != "version":
            raise ValueError(f"default_version must be a '#version' line, got {default_version!r}")
        version_arg = match.group(2)
        expander.items.append(_Item(version_line, None))
        start = 0
    number, es = _parse_version(version_arg)
    legacy = not es and number < 330
    expander.items.extend(_Item(format_define(k, v), None) for k, v in defines.items())
    if root_path is not None:
        expander.stack.append(root_path)
    expander.emit_file(root, base_dir, start, True)
    longest = max(len(f.lines) for f in expander.files) + 2
    stride = DEFAULT_LINE_STRIDE
    while stride <= longest:
        stride *= 10
    text, origins = _render(expander.items, stride, legacy)
    return ExpandedSource(
        text=text,
        files=tuple(f.display for f in expander.files),
        dependencies=frozenset(expander.dependencies),
        line_stride=stride,
        legacy_line_numbers=legacy,
        notes=tuple(expander.notes),
        origins=origins,
    )


def expand(
    path: Path,
    include_paths: Sequence[Path] = (),
    defines: Mapping[str, object] = {},  # noqa: B006 - read only
    default_version: str = "#version 330 core",
    allowed: Sequence[Path] | None = None,
) -> ExpandedSource:
    """Expand a shader file into one compile-ready string (see the module docstring).

    With `allowed`, every include must resolve (symlinks followed) inside one of those folders.
    """
    path = Path(path)
    key = _kept_key(path, include_paths, defines, default_version, allowed)
    kept = _KEPT.get(key) if key is not None else None
    if key is not None and kept is not None and kept.still_true():
        _KEPT.move_to_end(key)
        return kept.source
    expander = _Expander(include_paths, allowed)
    display = os.path.normpath(path)
    resolved, root = expander.load(path, display, None)
    source = _assemble(root, resolved, expander, path.parent, defines, default_version)
    if key is not None:
        folders = None if allowed is None else tuple(zip(map(Path, allowed), expander.allowed or [], strict=True))
        _KEPT[key] = _Kept(source, tuple(expander.probes), tuple(expander.read), folders)
        while len(_KEPT) > _KEPT_MAX:
            _KEPT.popitem(last=False)
    return source


@dataclass(frozen=True)
class _Kept:
    """An expansion and everything it was made of: the texts of the files it read and the searches.

    It is handed out again only when all of that still holds, checked by reading every file
    again and comparing its text (a time stamp can miss two writes within one clock tick) and
    repeating every search: an edited include, a new file that now shadows one on the include
    path, a symlink pointed elsewhere all expand afresh. The check costs a read per file; the
    expansion it saves (lexing every line of every include, splicing, numbering) costs tens
    of times more, and a reload expands every stage of every pass.
    """

    source: ExpandedSource
    probes: tuple[tuple[Path, bool], ...]
    read: tuple[tuple[Path, Path, str], ...]
    allowed: tuple[tuple[Path, Path], ...] | None  # the sandbox's folders, as named and as they resolved

    def still_true(self) -> bool:
        once = _ONCE.get()
        look: _Look = once if once is not None else _Look()
        try:
            if self.allowed is not None and any(look.resolve(named) != was for named, was in self.allowed):
                return False
            if any(look.is_file(candidate) != was for candidate, was in self.probes):
                return False
            for path, resolved, text in self.read:
                if look.resolve(path) != resolved or look.text(path) != text:
                    return False
        except (OSError, UnicodeDecodeError, ValueError):
            return False  # expanding again reports it
        return True


class _Look:
    """The file system as the checks of kept expansions see it; inside `files_read_once`, each
    path is resolved, probed and read once (the stages of an effect share their includes)."""

    def __init__(self, keep: bool = False) -> None:
        self.keep = keep
        self.resolved: dict[Path, Path] = {}
        self.files: dict[Path, bool] = {}
        self.texts: dict[Path, str] = {}

    def resolve(self, path: Path) -> Path:
        if path not in self.resolved or not self.keep:
            self.resolved[path] = path.resolve()
        return self.resolved[path]

    def is_file(self, path: Path) -> bool:
        if path not in self.files or not self.keep:
            self.files[path] = path.is_file()
        return self.files[path]

    def text(self, path: Path) -> str:
        if path not in self.texts or not self.keep:
            self.texts[path] = path.read_text(encoding="utf-8")
        return self.texts[path]


_ONCE: contextvars.ContextVar[_Look | None] = contextvars.ContextVar("fxlab_files_read_once", default=None)


@contextlib.contextmanager
def files_read_once() -> Iterator[None]:
    """Check kept expansions against one look at each file for the whole block: loading an
    effect expands every stage of every pass, and they share includes and vertex shaders. The
    block then sees each file as it was at its first look (a file written during it is seen
    by the next load, which the watcher starts)."""
    token = _ONCE.set(_Look(keep=True))
    try:
        yield
    finally:
        _ONCE.reset(token)


_KEPT: OrderedDict[tuple[object, ...], _Kept] = OrderedDict()
_KEPT_MAX = 256  # stages; a few MB of text at most


def _kept_key(path: Path, include_paths: Sequence[Path], defines: Mapping[str, object], default_version: str,
              allowed: Sequence[Path] | None) -> tuple[object, ...] | None:  # fmt: skip
    """What else an expansion depends on: its arguments and the limits in force (None: not kept)."""
    try:
        define_items = tuple((k, format_define(k, v)) for k, v in defines.items())
    except (TypeError, ValueError):
        return None  # an unsupported define value: expanding reports it
    bounds = tuple(lim.value for lim in (limits.SHADER_BYTES, limits.EXPANDED_SHADER_BYTES,
                                         limits.INCLUDES, limits.INCLUDE_DEPTH))  # fmt: skip
    try:
        cwd = os.getcwd()  # relative paths resolve against it
    except OSError:
        return None  # a removed working folder: expand afresh, which reports what it cannot read
    return (str(path), cwd, tuple(map(str, include_paths)), define_items, default_version,
            None if allowed is None else tuple(map(str, allowed)), bounds)  # fmt: skip


def forget_expansions() -> None:
    """Drop every kept expansion (tests that count file reads)."""
    _KEPT.clear()


def expand_text(
    text: str,
    name: str,
    base_dir: Path,
    include_paths: Sequence[Path] = (),
    defines: Mapping[str, object] = {},  # noqa: B006 - read only
    default_version: str = "#version 330 core",
    allowed: Sequence[Path] | None = None,
    virtual: Mapping[Path, str] | None = None,
) -> ExpandedSource:
    """Expand shader source held as a string (built-ins, translated peer formats); ``name`` labels it
    in messages. ``virtual`` serves the given files' text from memory to ``#include``."""
    expander = _Expander(include_paths, allowed, virtual)
    root = expander.register(None, name, text)
    return _assemble(root, None, expander, Path(base_dir), defines, default_version)

"""Safe, line-aware YAML loading for effect.yaml and presets.

PyYAML's safe loader still accepts aliases (billion-laughs), any size and silently keeps
the last of duplicate keys. fxlab refuses all three, and keeps the line of every mapping
key and sequence item so that errors can name `file:line` for the exact key at fault.

Loaded mappings are `LinedDict` (a dict with `.line` and `.key_lines`), sequences are
`LinedList` (a list with `.line` and `.item_lines`); scalars are ordinary Python values.
"""

from __future__ import annotations

import copy
import datetime
import re
import threading
from collections import OrderedDict
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

MAX_YAML_BYTES = 1_000_000


class YamlError(Exception):
    """A YAML document fxlab refuses, with the place that is wrong."""

    def __init__(self, path: str, line: int | None, message: str) -> None:
        self.path = path
        self.line = line
        self.message = message
        where = f"{path}:{line}" if line else path
        super().__init__(f"{where}: {message}")


class LinedDict(dict[str, Any]):
    """A mapping that remembers the 1-based line of itself and of each key."""

    line: int = 0
    key_lines: dict[str, int]

    def __init__(self) -> None:
        super().__init__()
        self.key_lines = {}

    def line_of(self, key: str) -> int:
        return self.key_lines.get(key, self.line)


class LinedList(list[Any]):
    """A sequence that remembers the 1-based line of itself and of each item."""

    line: int = 0
    item_lines: list[int]

    def __init__(self) -> None:
        super().__init__()
        self.item_lines = []

    def line_of(self, index: int) -> int:
        return self.item_lines[index] if 0 <= index < len(self.item_lines) else self.line


MAX_YAML_DEPTH = 64


class _NoAliasLoader(yaml.SafeLoader):
    """Composes nodes but refuses anchors, aliases and absurd nesting outright."""

    _depth = 0

    def compose_node(self, parent: Node | None, index: Any) -> Node | None:
        # PyYAML's composer recurses per level: cap it before Python's recursion limit does.
        if self._depth >= MAX_YAML_DEPTH:
            raise yaml.MarkedYAMLError(
                None,
                None,
                f"nested deeper than {MAX_YAML_DEPTH} levels",
                self.peek_event().start_mark,  # type: ignore[no-untyped-call]
            )
        self._depth += 1
        try:
            return self._compose_checked(parent, index)
        finally:
            self._depth -= 1

    def _compose_checked(self, parent: Node | None, index: Any) -> Node | None:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()  # type: ignore[no-untyped-call]
            raise yaml.MarkedYAMLError(None, None, "YAML aliases (*name) are not allowed", event.start_mark)
        event = self.peek_event()  # type: ignore[no-untyped-call]
        anchor = getattr(event, "anchor", None)
        if anchor is not None:
            raise yaml.MarkedYAMLError(
                None, None, f"YAML anchors (&{anchor}) are not allowed", event.start_mark
            )
        return super().compose_node(parent, index)


# YAML 1.2 (and JSON) read `1e3` as a number; PyYAML's 1.1 rules need a dot. Presets and
# effect files are written by people who expect the former, so accept it (this loader only).
EXPONENT_FLOAT = re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")
_NoAliasLoader.add_implicit_resolver("tag:yaml.org,2002:float", EXPONENT_FLOAT, list("-+0123456789"))


class Dumper(yaml.SafeDumper):
    """A SafeDumper whose output this module's loader reads back as the same data.

    It quotes text the loader would take for a number (`1e3`), and double-quotes (so
    escapes) text with line breaks or control codes, which PyYAML would otherwise write
    raw and read back folded (U+0085, U+2028).
    """


def _represent_str(dumper: yaml.SafeDumper, data: str) -> yaml.ScalarNode:
    style = None if data.isprintable() else '"'
    return dumper.represent_scalar("tag:yaml.org,2002:str", data, style=style)


Dumper.add_implicit_resolver("tag:yaml.org,2002:float", EXPONENT_FLOAT, list("-+0123456789"))
Dumper.add_representer(str, _represent_str)


def _construct(node: Node, loader: _NoAliasLoader, path: str) -> Any:
    line = node.start_mark.line + 1
    if isinstance(node, MappingNode):
        out = LinedDict()
        out.line = line
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            if not isinstance(key, str | int | float | bool):
                raise YamlError(path, key_node.start_mark.line + 1, "mapping keys must be plain scalars")
            skey = str(key)
            if skey in out:
                first = out.key_lines[skey]
                raise YamlError(
                    path, key_node.start_mark.line + 1, f"duplicate key '{skey}' (first at line {first})"
                )
            out.key_lines[skey] = key_node.start_mark.line + 1
            out[skey] = _construct(value_node, loader, path)
        return out
    if isinstance(node, SequenceNode):
        seq = LinedList()
        seq.line = line
        for item in node.value:
            seq.item_lines.append(item.start_mark.line + 1)
            seq.append(_construct(item, loader, path))
        return seq
    assert isinstance(node, ScalarNode)
    try:
        return loader.construct_object(node, deep=True)
    except (ValueError, TypeError, OverflowError) as exc:
        # e.g. `2001-13-45` (a bad timestamp) or `!!int x`: PyYAML lets these escape raw.
        raise YamlError(path, line, f"cannot read {node.value!r}: {exc}") from None


def _line_at(text: str, position: int) -> int:
    return text.count("\n", 0, max(position, 0)) + 1


def _reader_message(exc: yaml.reader.ReaderError) -> str:
    char = exc.character
    code = ord(char) if isinstance(char, str) else char
    return f"unacceptable character #x{code:04x}: control characters are not allowed in YAML"


_PARSED: OrderedDict[tuple[str, str], Any] = OrderedDict()
_PARSED_MAX_ENTRIES, _PARSED_MAX_TEXT = 64, 64 * 1024
_PARSED_LOCK = threading.Lock()


def loads(text: str, path: str = "<string>") -> Any:
    """Parse one YAML document safely; an empty document gives an empty LinedDict.

    PyYAML's pure-Python parser (the checked composer needs it) takes 20-30 ms for an
    effect.yaml, and every reload of a shader edit reads the unchanged YAML again: documents
    parsed recently are kept (by text and path) and handed out as deep copies (under 1 ms).
    """
    key = (text, path)
    with _PARSED_LOCK:
        kept = _PARSED.get(key)
        if kept is not None:
            _PARSED.move_to_end(key)
    if kept is not None:
        return _copy(kept)
    doc = _loads(text, path)
    if len(text) <= _PARSED_MAX_TEXT:
        fresh = _copy(doc)
        with _PARSED_LOCK:
            _PARSED[key] = fresh
            while len(_PARSED) > _PARSED_MAX_ENTRIES:
                _PARSED.popitem(last=False)
    return doc


_DICT_FIELDS, _LIST_FIELDS = {"line", "key_lines"}, {"line", "item_lines"}
_IMMUTABLE = (str, int, float, bool, type(None), bytes, datetime.date)


def _copy(value: Any) -> Any:
    """A deep copy of a parsed document, 5-10x faster than copy.deepcopy: a document is a tree
    (no aliases) of LinedDict / LinedList over immutable scalars; anything else
    (a !!set, an attribute set by a caller) is deep-copied."""
    if isinstance(value, _IMMUTABLE):
        return value
    if type(value) is LinedDict and value.__dict__.keys() <= _DICT_FIELDS:
        d = LinedDict()
        d.line = value.line
        d.key_lines = dict(value.key_lines)
        for k, v in value.items():
            d[k] = _copy(v)
        return d
    if type(value) is LinedList and value.__dict__.keys() <= _LIST_FIELDS:
        seq = LinedList()
        seq.line = value.line
        seq.item_lines = list(value.item_lines)
        seq.extend(_copy(v) for v in value)
        return seq
    return copy.deepcopy(value)


def _loads(text: str, path: str) -> Any:
    if len(text.encode("utf-8", errors="replace")) > MAX_YAML_BYTES:
        raise YamlError(path, None, f"file is larger than the {MAX_YAML_BYTES} byte limit for YAML")
    try:
        loader = _NoAliasLoader(text)
    except yaml.reader.ReaderError as exc:  # a control character, caught as the reader starts
        raise YamlError(path, _line_at(text, exc.position), _reader_message(exc)) from None
    try:
        node = loader.get_single_node()
        if node is None:
            empty = LinedDict()
            empty.line = 1
            return empty
        return _construct(node, loader, path)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        raise YamlError(path, line, str(exc.problem or exc.context or "invalid YAML")) from None
    except yaml.reader.ReaderError as exc:
        raise YamlError(path, _line_at(text, exc.position), _reader_message(exc)) from None
    except yaml.YAMLError as exc:
        raise YamlError(path, None, f"invalid YAML: {exc}") from None
    except RecursionError:
        raise YamlError(path, None, "nested too deeply") from None
    finally:
        loader.dispose()


def load(path: str | Path) -> Any:
    """Read and parse a YAML file, refusing oversized files before reading them whole."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as exc:
        raise YamlError(str(p), None, f"cannot read: {exc.strerror}") from None
    if size > MAX_YAML_BYTES:
        raise YamlError(str(p), None, f"file is {size} bytes, over the {MAX_YAML_BYTES} byte limit for YAML")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise YamlError(str(p), None, "file is not UTF-8 text") from None
    except OSError as exc:  # a folder where the file was, a file that went away since the stat...
        raise YamlError(str(p), None, f"cannot read: {exc.strerror or exc}") from None
    return loads(text, str(p))

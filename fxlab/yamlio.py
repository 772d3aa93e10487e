"""Safe, line-aware YAML loading for effect.yaml and presets.

PyYAML's safe loader still accepts aliases (billion-laughs), any size and silently keeps
the last of duplicate keys. fxlab refuses all three, and keeps the line of every mapping
key and sequence item so that errors can name `file:line` for the exact key at fault.

Loaded mappings are `LinedDict` (a dict with `.line` and `.key_lines`), sequences are
`LinedList` (a list with `.line` and `.item_lines`); scalars are ordinary Python values.
"""

from __future__ import annotations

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


class _NoAliasLoader(yaml.SafeLoader):
    """Composes nodes but refuses anchors and aliases outright."""

    def compose_node(self, parent: Node | None, index: Any) -> Node | None:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.MarkedYAMLError(
                None, None, "YAML aliases (*name) are not allowed", event.start_mark
            )
        event = self.peek_event()
        anchor = getattr(event, "anchor", None)
        if anchor is not None:
            raise yaml.MarkedYAMLError(
                None, None, f"YAML anchors (&{anchor}) are not allowed", event.start_mark
            )
        return super().compose_node(parent, index)  # type: ignore[no-any-return]


def _construct(node: Node, loader: _NoAliasLoader, path: str) -> Any:
    line = node.start_mark.line + 1
    if isinstance(node, MappingNode):
        out = LinedDict()
        out.line = line
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)  # type: ignore[no-untyped-call]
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
    return loader.construct_object(node, deep=True)  # type: ignore[no-untyped-call]


def loads(text: str, path: str = "<string>") -> Any:
    """Parse one YAML document safely; an empty document gives an empty LinedDict."""
    if len(text.encode("utf-8", errors="replace")) > MAX_YAML_BYTES:
        raise YamlError(path, None, f"file is larger than the {MAX_YAML_BYTES} byte limit for YAML")
    loader = _NoAliasLoader(text)
    try:
        node = loader.get_single_node()  # type: ignore[no-untyped-call]
        if node is None:
            empty = LinedDict()
            empty.line = 1
            return empty
        return _construct(node, loader, path)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        raise YamlError(path, line, str(exc.problem or exc.context or "invalid YAML")) from None
    except yaml.YAMLError as exc:
        raise YamlError(path, None, f"invalid YAML: {exc}") from None
    finally:
        loader.dispose()  # type: ignore[no-untyped-call]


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
    return loads(text, str(p))

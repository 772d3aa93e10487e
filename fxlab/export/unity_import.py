"""Reading a Unity material (.mat) back into preset values, so a tweak made in Unity comes home.

Unity writes YAML 1.1 with its own tags (`--- !u!21 &2100000`), which a plain safe loader
refuses; this loader accepts those tags, keeps every scalar as text (Unity's numbers are read
here, not by YAML's rules) and refuses aliases and oversized files. Texture slots name a GUID:
it is looked up in the `.meta` files beside the material, as Unity itself does. Values are
checked against the effect like any preset, so a value out of range is refused by name.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from fxlab.effects import Effect
from fxlab.export.common import ExportError, ImportResult, read_import_file, unslot_file, validate_imported
from fxlab.export.unity import Slot, slot_for
from fxlab.params.spec import ParamSpec

MAX_MAT_BYTES = 4_000_000
MAX_META_FILES = 20_000
_CLASS_NAME = re.compile(r"^[A-Za-z_]\w*$")
_GUID_LINE = re.compile(r"^guid:\s*([0-9a-fA-F]{32})\s*$", re.MULTILINE)


class _UnityLoader(yaml.BaseLoader):
    """BaseLoader (every scalar a string) plus Unity's `!u!` class tags; no aliases."""

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            raise yaml.YAMLError("YAML aliases are not allowed in a material file")
        return super().compose_node(parent, index)


def _unity_object(loader: yaml.BaseLoader, suffix: str, node: yaml.Node) -> Any:
    if isinstance(node, yaml.MappingNode):
        return loader.construct_mapping(node, deep=True)
    return loader.construct_scalar(node) if isinstance(node, yaml.ScalarNode) else None


_UnityLoader.add_multi_constructor("tag:unity3d.com,2011:", _unity_object)


def load_material(text: str, source: str) -> dict[str, Any]:
    """The `Material` mapping of a .mat file's text."""
    text = re.sub(r"^(--- !u!\d+ &-?\d+) stripped\s*$", r"\1", text, flags=re.MULTILINE)
    try:
        docs = list(yaml.load_all(text, Loader=_UnityLoader))  # noqa: S506 - BaseLoader subclass, no objects
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{source}:{mark.line + 1}" if mark is not None else source
        raise ExportError([f"{where}: not a Unity YAML file ({getattr(exc, 'problem', None) or exc})"]) from None
    for number, doc in enumerate(docs, 1):
        # Unity writes each object as a mapping of exactly one key, its class name
        if not isinstance(doc, dict) or len(doc) != 1 or not all(_CLASS_NAME.match(str(k)) for k in doc):
            raise ExportError([f"{source}: document {number} is not a Unity object (one class name, "
                               "then its fields)"])  # fmt: skip
    for doc in docs:
        material = doc.get("Material") if isinstance(doc, dict) else None
        if isinstance(material, dict):
            return material
    raise ExportError([f"{source}: no Material object in the file"])


def _entries(props: dict[str, Any], key: str, source: str) -> dict[str, Any]:
    """One of m_Floats/m_Ints/m_Colors/m_TexEnvs as name -> value (serializedVersion 3 lists)."""
    raw = props.get(key)
    if raw in (None, "", []):
        return {}
    if not isinstance(raw, list):
        raise ExportError([f"{source}: {key} is not a list; only materials saved by Unity 2017.3 or newer "
                           "(m_SavedProperties serializedVersion 3) are read"])  # fmt: skip
    out: dict[str, Any] = {}
    for item in raw:
        if isinstance(item, dict):
            out.update(item)
    return out


def _number(text: Any, where: str) -> float | int:
    if not isinstance(text, str):
        raise ExportError([f"{where}: expected a number, got {text!r}"])
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        raise ExportError([f"{where}: expected a number, got {text!r}"]) from None


def _guids(folder: Path) -> dict[str, str]:
    """GUID -> asset path (relative to `folder`, '/'-separated) from the .meta files under it."""
    found: dict[str, str] = {}
    for n, meta in enumerate(sorted(folder.rglob("*.meta"))):
        if n >= MAX_META_FILES:
            break
        try:
            m = _GUID_LINE.search(meta.read_text(encoding="utf-8", errors="replace")[:4096])
        except OSError:
            continue
        if m:
            found[m.group(1).lower()] = meta.relative_to(folder).as_posix().removesuffix(".meta")
    return found


class _Reader:
    def __init__(self, props: dict[str, Any], folder: Path, source: str) -> None:
        self.source = source
        self.folder = folder
        self.stores = {k: _entries(props, k, source) for k in ("m_Floats", "m_Ints", "m_Colors", "m_TexEnvs")}
        self.guids: dict[str, str] | None = None
        self.warnings: list[str] = []

    def value(self, spec: ParamSpec, slot: Slot) -> tuple[bool, object]:
        """(found, raw value) for one parameter; floats and ints are read from either list."""
        where = f"{self.source}: '{spec.name}'"
        t = spec.glsl
        if slot.store == "m_TexEnvs":
            return self.texture(spec)
        if slot.store == "m_Colors":
            entry = self.stores["m_Colors"].get(spec.name)
            if not isinstance(entry, dict):
                return False, None
            comps = [_number(entry.get(c), f"{where} ({c})") for c in "rgba"[: t.components]]
            return True, [self.scalar(spec, c, where) for c in comps]
        for store in ("m_Floats", "m_Ints") if slot.store == "m_Floats" else ("m_Ints", "m_Floats"):
            if spec.name in self.stores[store]:
                return True, self.scalar(spec, _number(self.stores[store][spec.name], where), where)
        return False, None

    def scalar(self, spec: ParamSpec, x: float | int, where: str) -> object:
        if spec.glsl.base == "bool":
            if x not in (0, 1):
                raise ExportError([f"{where}: a toggle must be 0 or 1, got {x}"])
            return bool(x)
        return x

    def texture(self, spec: ParamSpec) -> tuple[bool, object]:
        env = self.stores["m_TexEnvs"].get(spec.name)
        if not isinstance(env, dict):
            return False, None
        tex = env.get("m_Texture")
        if not isinstance(tex, dict) or str(tex.get("fileID", "0")) == "0":
            return True, None
        guid = str(tex.get("guid", "")).lower()
        if self.guids is None:
            self.guids = _guids(self.folder)
        if guid not in self.guids:
            self.warnings.append(f"{self.source}: texture '{spec.name}' refers to GUID {guid}, which no .meta "
                                 f"file under {self.folder} has; left at its default")  # fmt: skip
            return False, None
        return True, self.guids[guid]


def read_mat(path: Path, effect: Effect) -> ImportResult:
    """Values of a Unity material for `effect`: every parameter a material can hold."""
    source = str(path)
    text = read_import_file(path, MAX_MAT_BYTES)
    material = load_material(text, source)
    props = material.get("m_SavedProperties")
    if not isinstance(props, dict):
        raise ExportError([f"{source}: the Material has no m_SavedProperties"])
    reader = _Reader(props, path.parent, source)
    raw: dict[str, object] = {}
    missing: list[str] = []
    unheld: list[str] = []
    for spec in effect.params:
        slot = slot_for(spec)
        if isinstance(slot, str):
            unheld.append(spec.name)
            continue
        found, value = reader.value(spec, slot)
        if found:
            raw[spec.name] = value
        else:
            missing.append(spec.name)
    result = ImportResult(description=f"imported from Unity material {path.name}")
    result.warnings += reader.warnings
    unslot_file(effect, raw)
    result.values = validate_imported(effect, raw, source, result.warnings)
    known = {p.name for p in effect.params}
    stale = sorted({n for store in reader.stores.values() for n in store if n not in known})
    if unheld:
        result.warnings.append(f"{source}: a Unity material cannot hold {', '.join(unheld)}; left at defaults")
    if missing:
        result.warnings.append(f"{source}: not in the material, left at their defaults: {', '.join(missing)}")
    if stale:
        result.warnings.append(f"{source}: ignored properties that are not parameters: {', '.join(stale)}")
    return result

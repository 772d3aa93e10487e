"""`fxlab import FILE.gltf`: the preset a glTF export carries, read back with pygltflib.

The exact fxlab values live in the material's `extras.fxlab` (glTF's factors are derived from
them and lossy). pygltflib, a maintained glTF reader, parses the file; the values are then checked
like a preset's. A material whose glTF factors no longer match what its stored values give was
edited in a glTF tool: the edit cannot be mapped back, and the warning says which factors differ.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from fxlab.effects import Effect
from fxlab.export.common import ExportError, ImportResult, prepare, read_import_file, validate_imported
from fxlab.export.gltf import FORMAT, expected_values

MAX_GLTF_BYTES = 4_000_000


def load_document(path: Path) -> Any:
    """The file as pygltflib's GLTF2; ExportError naming the file when it is not glTF JSON."""
    from pygltflib import GLTF2

    text = read_import_file(path, MAX_GLTF_BYTES)
    try:
        return GLTF2.gltf_from_json(text)
    except Exception as exc:  # pygltflib raises json and dataclass errors alike
        raise ExportError([f"{path}: not a glTF JSON file ({type(exc).__name__}: {exc})"]) from None


def material_value(material: Any, target: str) -> Any:
    """A material value at a gltf_map target path, as pygltflib parsed it (None when absent)."""
    head, _, rest = target.partition(".")
    if head.startswith("KHR_"):
        return (material.extensions or {}).get(head, {}).get(rest)
    node: Any = material
    for part in target.split("."):
        node = getattr(node, part, None) if not isinstance(node, dict) else node.get(part)
        if node is None:
            return None
    return node


def read_gltf(path: Path, effect: Effect) -> ImportResult:
    """Values of the first material that fxlab exported for `effect`."""
    doc = load_document(path)
    result = ImportResult()
    for material in doc.materials or []:
        extras = material.extras if isinstance(material.extras, dict) else {}
        data = extras.get("fxlab")
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            continue
        if data.get("effect") != effect.name:
            raise ExportError([f"{path}: material '{material.name}' was exported from effect "
                               f"'{data.get('effect')}', not '{effect.name}'"])  # fmt: skip
        raw = data.get("values")
        if not isinstance(raw, dict):
            raise ExportError([f"{path}: material '{material.name}': extras.fxlab.values is not a mapping"])
        source = f"{path.name} material '{material.name}'"
        result.values = validate_imported(effect, raw, source, result.warnings)
        description = data.get("description")
        result.description = description if isinstance(description, str) else ""
        job = prepare(effect, result.values)
        for target, want in expected_values(job).items():
            got = material_value(material, target)
            if got != want:
                result.warnings.append(f"{source}: {target} is {got} in the file but the stored values give "
                                       f"{want}: a glTF edit is not mapped back; the stored values are "
                                       "imported")  # fmt: skip
        return result
    raise ExportError([f"{path}: no material exported by fxlab (extras.fxlab) in the file"])


__all__ = ["load_document", "material_value", "read_gltf"]

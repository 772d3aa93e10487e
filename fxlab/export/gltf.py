"""`fxlab export --to gltf`: the look as a glTF 2.0 PBR material on a preview sphere.

The folder holds `EFFECT_PRESET.gltf` (JSON), `EFFECT_PRESET.bin` (the sphere: positions,
normals, tangents, uvs, indices) and the texture files the material names. The material's
values come from the effect's table in fxlab.export.gltf_map (core metallic-roughness and the
`KHR_materials_*` extensions that fit); the material's `extras.fxlab` keeps the effect, the
preset's exact values, the table that was applied and every parameter that did not map with its
reason, so `fxlab import` reads the preset back and a reader of the file sees what is missing.

uv: glTF's (0, 0) is the top-left of an image, fxlab's the bottom-left, so the mesh's v is
written as 1 - v and a texture's tiling s becomes KHR_texture_transform scale s with offset
(0, 1 - s): the same texel lands on the same point of the sphere.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from fxlab.atomic import atomic_write_bytes, atomic_write_text
from fxlab.export.common import (
    ExportError,
    ExportJob,
    ExportResult,
    asset_target,
    copy_asset,
    prepare_folder,
    slot_file,
)
from fxlab.export.gltf_map import MAPPINGS, NO_MAPPING, EffectMapping, Number, TextureSlot, evaluate
from fxlab.params.spec import ParamSpec, Value
from fxlab.params.values import plain_yaml, to_yaml_value
from fxlab.scene.mesh import MeshData
from fxlab.scene.shapes import sphere

FORMAT = "fxlab-gltf-material"
FORMAT_VERSION = 1
PREVIEW_SEGMENTS = (48, 24)
WRAP = {"repeat": 10497, "clamp": 33071, "mirror": 33648}
FLOAT, UINT = 5126, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
MIME = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}


def mapping_for(effect_name: str) -> EffectMapping:
    """The effect's glTF table; ExportError saying why when it has none."""
    mapping = MAPPINGS.get(effect_name)
    if mapping is None:
        why = NO_MAPPING.get(effect_name, "no glTF mapping table is written for it (fxlab.export.gltf_map)")
        raise ExportError([f"effect '{effect_name}' cannot be exported to glTF: {why}; "
                           f"effects with a glTF material: {', '.join(sorted(MAPPINGS))}"])  # fmt: skip
    return mapping


def plain_value(spec: ParamSpec, value: Value) -> Any:
    """A value as JSON data the preset reader takes back (vectors as lists, enums as indices)."""
    if spec.choices:
        return plain_yaml(value)
    return to_yaml_value(spec, value)


def _set(material: dict[str, Any], target: str, value: object) -> None:
    """Put a value at `EXTENSION.field` (under material.extensions) or `core.field` in the material."""
    head, _, rest = target.partition(".")
    if head.startswith("KHR_"):
        node = material.setdefault("extensions", {}).setdefault(head, {})
        node[rest] = value
        return
    node = material
    parts = target.split(".")
    for p in parts[:-1]:
        node = node.setdefault(p, {})
    node[parts[-1]] = value


class _Buffer:
    """The .bin being built: one bufferView and accessor per attribute, 4-byte aligned."""

    def __init__(self) -> None:
        self.data = bytearray()
        self.views: list[dict[str, Any]] = []
        self.accessors: list[dict[str, Any]] = []

    def add(self, array: np.ndarray, kind: str, component: int, target: int, bounds: bool = False) -> int:
        raw = np.ascontiguousarray(array).tobytes()
        self.views.append({"buffer": 0, "byteOffset": len(self.data), "byteLength": len(raw), "target": target})
        self.data += raw
        acc: dict[str, Any] = {"bufferView": len(self.views) - 1, "componentType": component,
                               "count": int(array.shape[0]) if kind != "SCALAR" else int(array.size), "type": kind}
        if bounds:
            acc["min"] = [float(x) for x in array.min(axis=0)]
            acc["max"] = [float(x) for x in array.max(axis=0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1


def _mesh_primitive(mesh: MeshData, buf: _Buffer, uvs: bool, tangents: bool) -> dict[str, Any]:
    """The sphere's triangles; uvs only where a texture reads them, tangents only where a normal texture
    needs them (the validator reports unused attributes)."""
    attributes = {
        "POSITION": buf.add(mesh.positions, "VEC3", FLOAT, ARRAY_BUFFER, bounds=True),
        "NORMAL": buf.add(mesh.normals, "VEC3", FLOAT, ARRAY_BUFFER),
    }
    if uvs:
        uv = mesh.uvs.copy()
        uv[:, 1] = 1.0 - uv[:, 1]
        attributes["TEXCOORD_0"] = buf.add(uv, "VEC2", FLOAT, ARRAY_BUFFER)
    if tangents:
        attributes["TANGENT"] = buf.add(mesh.tangents, "VEC4", FLOAT, ARRAY_BUFFER)
    indices = buf.add(mesh.indices.reshape(-1), "SCALAR", UINT, ELEMENT_ARRAY_BUFFER)
    return {"attributes": attributes, "indices": indices, "material": 0, "mode": 4}


class _Textures:
    """images, samplers and textures of the document; one texture per sampler parameter."""

    def __init__(self, job: ExportJob, out_dir: Path, result: ExportResult) -> None:
        self.job, self.out_dir, self.result = job, out_dir, result
        self.images: list[dict[str, Any]] = []
        self.samplers: list[dict[str, Any]] = []
        self.textures: list[dict[str, Any]] = []
        self.index: dict[str, int] = {}

    def texture(self, name: str) -> int | None:
        if name in self.index:
            return self.index[name]
        spec = next(p for p in self.job.params() if p.name == name)
        path = slot_file(self.job.effect, spec, self.job.values[name])
        if path is None:
            self.result.notes.append(f"texture '{name}' has no file in fxlab (made by the graph); its glTF slot "
                                     "stays empty")  # fmt: skip
            return None
        src, inside = asset_target(self.job.effect, path)
        mime = MIME.get(src.suffix.lower())
        if mime is None:
            self.result.unsupported.append(f"{name} (texture '{path}'): glTF images are PNG or JPEG")
            return None
        if not copy_asset(src, self.out_dir, inside, self.result, f"texture '{name}'"):
            return None
        wrap, filt, mips = "repeat", "linear", True
        for p in self.job.effect.spec.passes:
            for uniform, res in p.reads:
                r = self.job.effect.spec.resources.get(res)
                if uniform == name and r is not None:
                    wrap, filt, mips = r.wrap, r.filter, r.mipmaps
        nearest = filt == "nearest"
        self.images.append({"uri": inside, "mimeType": mime})
        self.samplers.append({"magFilter": 9728 if nearest else 9729,
                              "minFilter": (9984 if nearest else 9987) if mips else (9728 if nearest else 9729),
                              "wrapS": WRAP.get(wrap, 10497), "wrapT": WRAP.get(wrap, 10497)})  # fmt: skip
        self.textures.append({"source": len(self.images) - 1, "sampler": len(self.samplers) - 1, "name": name})
        self.index[name] = len(self.textures) - 1
        return self.index[name]


def _texture_info(slot: TextureSlot, index: int, values: dict[str, Value]) -> dict[str, Any]:
    info: dict[str, Any] = {"index": index, "texCoord": 0}
    if slot.scale is not None:
        scale = values[slot.scale]
        assert isinstance(scale, int | float)
        info["scale"] = float(scale)
    if slot.tiling is not None:
        s = values[slot.tiling]
        assert isinstance(s, int | float)
        info["extensions"] = {"KHR_texture_transform": {"offset": [0.0, 1.0 - float(s)], "scale": [float(s)] * 2}}
    return info


def material_document(job: ExportJob, mapping: EffectMapping, textures: _Textures) -> tuple[dict[str, Any], set[str]]:
    """The glTF material and the extensions it uses."""
    computed, clamp_notes = evaluate(mapping, job.values)
    textures.result.notes += clamp_notes
    material: dict[str, Any] = {"name": job.stem}
    for target, value in computed.items():
        _set(material, target, value)
    applied: list[dict[str, Any]] = [{"target": f.target, "from": list(f.sources), "how": f.how}
                                     for f in mapping.factors]  # fmt: skip
    for slot in mapping.textures:
        index = textures.texture(slot.sampler)
        if index is None:
            continue
        _set(material, slot.target, _texture_info(slot, index, dict(job.values)))
        applied.append({"target": slot.target, "from": [slot.sampler], "how": slot.how})
    used = mapping.used()
    unmapped = {p.name: mapping.unmapped.get(p.name, mapping.default_reason)
                for p in job.params() if p.name not in used}  # fmt: skip
    for name, why in unmapped.items():
        textures.result.unsupported.append(f"{name}: {why}")
    material["extras"] = {"fxlab": {
        "format": FORMAT, "version": FORMAT_VERSION, "effect": job.effect.name, "preset": job.preset,
        "description": job.description,
        "values": {p.name: plain_value(p, job.values[p.name]) for p in job.params()},
        "mapping": applied, "unmapped": unmapped,
        "notes": ["uv v is flipped (glTF's origin is the top left); tiling is written as KHR_texture_transform",
                  "glTF decodes colour textures (base colour, sheen colour) as sRGB; fxlab samples stored values",
                  "the mesh is a unit preview sphere, not the effect's scene"],
    }}  # fmt: skip
    exts = set(material.get("extensions", {}))
    for slot in mapping.textures:
        if slot.tiling is not None and slot.sampler in textures.index:
            exts.add("KHR_texture_transform")
    return material, exts


def gltf_document(job: ExportJob, out_dir: Path, result: ExportResult) -> tuple[dict[str, Any], bytes]:
    """The glTF JSON and the .bin contents for one job."""
    mapping = mapping_for(job.effect.name)
    textures = _Textures(job, out_dir, result)
    material, exts = material_document(job, mapping, textures)
    buf = _Buffer()
    normal_mapped = "normalTexture" in material or "clearcoatNormalTexture" in str(material.get("extensions"))
    primitive = _mesh_primitive(sphere(1.0, *PREVIEW_SEGMENTS), buf, bool(textures.textures), normal_mapped)
    doc: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": "fxlab export"},
        "scene": 0,
        "scenes": [{"name": job.stem, "nodes": [0]}],
        "nodes": [{"name": "preview", "mesh": 0}],
        "meshes": [{"name": "preview_sphere", "primitives": [primitive]}],
        "materials": [material],
        "accessors": buf.accessors,
        "bufferViews": buf.views,
        "buffers": [{"uri": f"{job.stem}.bin", "byteLength": len(buf.data)}],
    }
    if exts:
        doc["extensionsUsed"] = sorted(exts)
    for key in ("images", "samplers", "textures"):
        items = getattr(textures, key)
        if items:
            doc[key] = items
    return doc, bytes(buf.data)


def export_gltf(job: ExportJob, out_dir: Path) -> ExportResult:
    """Write `<stem>.gltf`, `<stem>.bin` and the material's textures into `out_dir`."""
    mapping_for(job.effect.name)  # refuse before the folder is touched
    result = ExportResult()
    prepare_folder(out_dir)
    doc, data = gltf_document(job, out_dir, result)
    gltf_path = out_dir / f"{job.stem}.gltf"
    atomic_write_bytes(out_dir / f"{job.stem}.bin", data)
    atomic_write_text(gltf_path, json.dumps(doc, indent=1) + "\n")
    result.files[:0] = [gltf_path, out_dir / f"{job.stem}.bin"]
    return result


def expected_values(job: ExportJob) -> dict[str, Number]:
    """The glTF values the table gives for the job (tests compare a re-imported file to these)."""
    return evaluate(mapping_for(job.effect.name), job.values)[0]


__all__ = ["FORMAT", "export_gltf", "expected_values", "gltf_document", "mapping_for"]

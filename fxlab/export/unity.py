"""`fxlab export --to unity`: a Material (.mat) with the values and a ShaderLab Properties block.

Unity materials hold floats, ints, colours, 4-vectors and texture slots. The mapping:

| fxlab | ShaderLab property | stored in |
|---|---|---|
| float with @range (@log) | `Range(lo, hi)` (`[PowerSlider(p)]`) | m_Floats |
| float without a declared range | `Float` | m_Floats |
| int/uint with @range | `[IntRange] Range(lo, hi)` | m_Floats |
| int/uint | `Int` | m_Ints |
| @enum | `[Enum(label, 0, ...)] Float` | m_Floats |
| bool | `[Toggle] Float` (0 or 1; keyword NAME_ON) | m_Floats |
| @color vec3/vec4 | `Color` (`[HDR]` past 1) | m_Colors |
| other vectors | `Vector` (padded to 4) | m_Colors |
| samplers | `2D`, `Cube`, `3D`, `2DArray` | m_TexEnvs (by GUID, with a .meta beside each file) |

@group becomes `[Header(...)]`, @hidden `[HideInInspector]`. Matrices and arrays have no
material slot (a script sets them with Material.SetMatrix / SetFloatArray): they are reported
by name, and so is a value a slot cannot hold exactly (a uint past 2^31 - 1, an integer past
2^24 in a float slot). The passes themselves are fxlab's code cross-compiled to HLSL
(fxlab.export.unity_shader); textures get importer settings in their .meta (unity_meta).
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path

from fxlab.atomic import atomic_write_text
from fxlab.export.common import (
    ExportJob,
    ExportResult,
    asset_target,
    copy_asset,
    note_generated,
    number_text,
    prepare_folder,
    slot_file,
)
from fxlab.export.crosscompile import require_tools
from fxlab.export.unity_meta import is_normal_map, plain_meta, texture_meta
from fxlab.export.unity_runner import class_name, feature_name, graph_script
from fxlab.export.unity_shader import UnityPasses, unity_passes
from fxlab.params.spec import ParamSpec, Value, Widget

FLOAT_EXACT_INT = 2**24
INT32_MAX = 2**31 - 1
TEXTURE_DIMS = {"samplerCube": "Cube", "samplerCubeShadow": "Cube", "sampler3D": "3D", "isampler3D": "3D",
                "usampler3D": "3D", "sampler2DArray": "2DArray", "sampler2DArrayShadow": "2DArray"}  # fmt: skip
_SAFE_TEXT = re.compile(r"[^A-Za-z0-9 _.\-+/]")


@dataclass(frozen=True)
class Slot:
    """Where one parameter lives in a Unity material: the property type and the list it is saved in."""

    kind: str  # Float Range Int Color Vector 2D Cube 3D 2DArray
    store: str  # m_Floats m_Ints m_Colors m_TexEnvs
    attributes: tuple[str, ...] = ()


def guid_for(kind: str, name: str) -> str:
    """A stable 32-hex-digit GUID, so re-exports keep Unity's references intact."""
    return hashlib.md5(f"fxlab-{kind}:{name}".encode()).hexdigest()


def is_hdr_colour(spec: ParamSpec, *values: Value) -> bool:
    comps = [c for v in values if isinstance(v, tuple) for c in v if isinstance(c, int | float)]
    return (spec.maximum is not None and spec.maximum > 1.0) or any(c > 1.0 for c in comps)


def _power(lo: float, hi: float) -> float:
    """PowerSlider exponent that puts the geometric mean of [lo, hi] at mid-slider, like @log."""
    g = math.sqrt(lo * hi)
    p = math.log((g - lo) / (hi - lo)) / math.log(0.5)
    return round(min(max(p, 1.0), 16.0), 2)


def slot_for(spec: ParamSpec, value: Value | None = None) -> Slot | str:
    """The material slot of a parameter, or why a Unity material cannot hold it."""
    t = spec.glsl
    if spec.array_size is not None:
        return "a Unity material cannot hold an array (set it from a script: Material.SetFloatArray/SetVectorArray)"
    if t.is_matrix:
        return "a Unity material cannot hold a matrix (set it from a script: Material.SetMatrix)"
    attrs: tuple[str, ...] = ("HideInInspector",) if spec.hidden else ()
    if t.is_sampler:
        return Slot(TEXTURE_DIMS.get(spec.type, "2D"), "m_TexEnvs", attrs)
    if t.components > 1:
        if spec.widget == Widget.COLOR:
            hdr = ("HDR",) if is_hdr_colour(spec, spec.default, value) else ()
            return Slot("Color", "m_Colors", attrs + hdr)
        return Slot("Vector", "m_Colors", attrs)
    declared = spec.minimum is not None and spec.maximum is not None and not spec.range_inferred
    if spec.choices:
        pairs = ", ".join(f"{_SAFE_TEXT.sub('', c) or i}, {i}" for i, c in enumerate(spec.choices))
        return Slot("Float", "m_Floats", (*attrs, f"Enum({pairs})"))
    if t.base == "bool":
        return Slot("Float", "m_Floats", (*attrs, "Toggle"))
    if t.base in ("int", "uint"):
        return Slot("Range", "m_Floats", (*attrs, "IntRange")) if declared else Slot("Int", "m_Ints", attrs)
    if declared:
        assert spec.minimum is not None and spec.maximum is not None
        power = (f"PowerSlider({_power(spec.minimum, spec.maximum)})",) if spec.log else ()
        return Slot("Range", "m_Floats", attrs + power)
    return Slot("Float", "m_Floats", attrs)


def value_problem(spec: ParamSpec, slot: Slot, value: Value) -> str | None:
    """Why a value cannot be stored exactly in its slot (None: it can)."""
    comps = list(value) if isinstance(value, tuple) else [value]
    ints = [c for c in comps if isinstance(c, int) and not isinstance(c, bool)]
    if slot.store == "m_Ints" and any(c > INT32_MAX for c in ints):
        return f"{value} is past the largest Unity Int ({INT32_MAX})"
    if slot.store in ("m_Floats", "m_Colors") and any(abs(c) > FLOAT_EXACT_INT for c in ints):
        return f"{value} has an integer past 2^24, which a Unity float slot rounds"
    return None


# -- ShaderLab ---------------------------------------------------------------------------------


def _components4(value: Value, alpha: str) -> list[str]:
    """x, y, z, w (or r, g, b, a) of a vector: missing ones 0, a missing alpha `alpha`."""
    comps = [number_text(c) for c in value] if isinstance(value, tuple) else []  # type: ignore[arg-type]
    while len(comps) < 4:
        comps.append(alpha if len(comps) == 3 else "0")
    return comps


def grouped(params: list[ParamSpec]) -> list[ParamSpec]:
    """Parameters with each group together (groups in order of first appearance), as an inspector shows them."""
    order = {g: i for i, g in enumerate(dict.fromkeys(p.group for p in params))}
    return sorted(params, key=lambda p: order[p.group])


def _default_text(spec: ParamSpec, slot: Slot) -> str:
    value = spec.default
    if slot.store == "m_TexEnvs":
        return '"white" {}' if slot.kind == "2D" else '"" {}'
    if slot.store == "m_Colors":
        return "(" + ", ".join(_components4(value, "1.0" if slot.kind == "Color" else "0")) + ")"
    assert isinstance(value, bool | int | float)
    return number_text(value)


def _property_line(spec: ParamSpec, slot: Slot) -> str:
    label = spec.display_label.replace('"', "'")
    kind = slot.kind
    if kind == "Range":
        assert spec.minimum is not None and spec.maximum is not None
        kind = f"Range({number_text(spec.minimum)}, {number_text(spec.maximum)})"
    attrs = "".join(f"[{a}] " for a in slot.attributes)
    return f'{attrs}{spec.name} ("{label}", {kind}) = {_default_text(spec, slot)}'


def shaderlab(job: ExportJob) -> tuple[str, UnityPasses, list[str]]:
    """The .shader text (Properties block + SubShaders), its passes' report, and the parameters
    no property can hold."""
    props: list[str] = []
    missing: list[str] = []
    group = None
    for p in grouped(job.params()):
        slot = slot_for(p, job.values.get(p.name))
        shape = p.type + (f"[{p.array_size}]" if p.array_size else "")
        if isinstance(slot, str):
            missing.append(f"{p.name} ({shape}): {slot}")
            props.append(f"        // not expressible in a Unity material: {p.name} ({shape})")
            continue
        if p.group != group:
            group = p.group
            props.append(f"        [Header({_SAFE_TEXT.sub('', group) or 'Parameters'})]")
        tip = f"  // {p.tip}" if p.tip else ""
        props.append(f"        {_property_line(p, slot)}{tip}")
    passes = unity_passes(job)
    text = "\n".join([
        f"// Generated by fxlab export from effect '{job.effect.name}' (values: preset '{job.preset}').",
        "// Properties mirror the effect's parameters (defaults are the shader's); the material holds",
        "// the preset. Each Pass is an fxlab pass: its fragment code is fxlab's, cross-compiled by",
        "// glslang and SPIRV-Cross, reading the properties under their own names. Unity 2021.3 LTS or",
        "// later; one SubShader for URP, one for the Built-in pipeline. Colours are authored as displayed.",
        f'Shader "fxlab/{job.effect.name}"',
        "{",
        "    Properties",
        "    {",
        *props,
        "    }",
        passes.text,
        "}",
        "",
    ])  # fmt: skip
    return text, passes, missing


# -- the material ------------------------------------------------------------------------------


def _colour_entry(spec: ParamSpec, slot: Slot, value: Value) -> str:
    r, g, b, a = _components4(value, "1.0" if slot.kind == "Color" else "0")
    return f"{{r: {r}, g: {g}, b: {b}, a: {a}}}"


def export_unity(job: ExportJob, out_dir: Path) -> ExportResult:
    """Write `<effect>.shader`, `<effect>_<preset>.mat`, .meta files and the textures."""
    result = ExportResult()
    require_tools()  # before the folder is touched
    prepare_folder(out_dir)
    shader_text, passes, missing = shaderlab(job)
    result.unsupported += missing + passes.unsupported
    result.notes += passes.notes
    shader_path = out_dir / f"{job.effect.name}.shader"
    atomic_write_text(shader_path, shader_text)
    atomic_write_text(out_dir / f"{job.effect.name}.shader.meta", plain_meta(guid_for("shader", job.effect.name)))
    if len(job.effect.spec.passes) > 1:
        result.files += _graph_scripts(job, passes, out_dir, result)
    lists: dict[str, list[str]] = {"m_TexEnvs": [], "m_Ints": [], "m_Floats": [], "m_Colors": []}
    keywords: list[str] = []
    for p in job.params():
        slot = slot_for(p, job.values.get(p.name))
        if isinstance(slot, str):
            continue
        value = job.values[p.name]
        problem = value_problem(p, slot, value)
        if problem is not None:
            result.unsupported.append(f"{p.name} ({p.type}): {problem}; left out of the material")
            continue
        if slot.store == "m_TexEnvs":
            lists["m_TexEnvs"].append(_texture_entry(job, p, value, out_dir, result))
        elif slot.store == "m_Colors":
            lists["m_Colors"].append(f"    - {p.name}: {_colour_entry(p, slot, value)}")
        else:
            assert isinstance(value, bool | int | float)
            lists[slot.store].append(f"    - {p.name}: {number_text(value)}")
            if "Toggle" in slot.attributes and value:
                keywords.append(f"{p.name.upper()}_ON")
    note_generated(job.effect, result)
    mat_path = out_dir / f"{job.stem}.mat"
    atomic_write_text(mat_path, _material_text(job, lists, keywords))
    result.files[:0] = [mat_path, shader_path]
    return result


def _graph_scripts(job: ExportJob, passes: UnityPasses, out_dir: Path, result: ExportResult) -> list[Path]:
    """The C# that runs a multi-pass graph (fxlab.export.unity_runner), each with a .meta; Unity wants a
    MonoBehaviour's or ScriptableObject's file named after its class."""
    graph, feature, notes = graph_script(job, passes.names)
    result.notes += notes
    paths = []
    cls = class_name(job.effect.name)
    for name, text in ((cls, graph), (feature_name(cls), feature)):
        path = out_dir / f"{name}.cs"
        atomic_write_text(path, text)
        atomic_write_text(out_dir / f"{path.name}.meta", plain_meta(guid_for("script", path.name)))
        paths.append(path)
    return paths


def _texture_entry(job: ExportJob, spec: ParamSpec, value: Value, out_dir: Path, result: ExportResult) -> str:
    ref = "{fileID: 0}"
    path = slot_file(job.effect, spec, value)
    if path is not None:
        src, inside = asset_target(job.effect, path)
        if copy_asset(src, out_dir, inside, result, f"texture '{spec.name}'"):
            guid = guid_for("texture", inside)
            atomic_write_text(out_dir / f"{inside}.meta", texture_meta(guid, job.effect, spec))
            ref = f"{{fileID: 2800000, guid: {guid}, type: 3}}"
            if is_normal_map(spec):
                result.notes.append(f"texture '{spec.name}': imported as a Default texture without sRGB, not as a "
                                    "Normal map, because the shader decodes rgb * 2 - 1 itself")  # fmt: skip
    return (f"    - {spec.name}:\n        m_Texture: {ref}\n"
            "        m_Scale: {x: 1, y: 1}\n        m_Offset: {x: 0, y: 0}")  # fmt: skip


def _block(name: str, lines: list[str]) -> str:
    return f"    {name}:\n" + "\n".join(lines) if lines else f"    {name}: []"


def _material_text(job: ExportJob, lists: dict[str, list[str]], keywords: list[str]) -> str:
    kw = "\n".join(f"  - {k}" for k in keywords)
    return "\n".join([
        "%YAML 1.1",
        "%TAG !u! tag:unity3d.com,2011:",
        "--- !u!21 &2100000",
        "Material:",
        "  serializedVersion: 8",
        "  m_ObjectHideFlags: 0",
        "  m_CorrespondingSourceObject: {fileID: 0}",
        "  m_PrefabInstance: {fileID: 0}",
        "  m_PrefabAsset: {fileID: 0}",
        f"  m_Name: {job.stem}",
        f"  m_Shader: {{fileID: 4800000, guid: {guid_for('shader', job.effect.name)}, type: 3}}",
        "  m_Parent: {fileID: 0}",
        "  m_ModifiedSerializedProperties: 0",
        f"  m_ValidKeywords:\n{kw}" if keywords else "  m_ValidKeywords: []",
        "  m_InvalidKeywords: []",
        "  m_LightmapFlags: 4",
        "  m_EnableInstancingVariants: 0",
        "  m_DoubleSidedGI: 0",
        "  m_CustomRenderQueue: -1",
        "  stringTagMap: {}",
        "  disabledShaderPasses: []",
        "  m_LockedProperties: ",
        "  m_SavedProperties:",
        "    serializedVersion: 3",
        *(_block(k, v) for k, v in lists.items()),
        "  m_BuildTextureStacks: []",
        "",
    ])  # fmt: skip


__all__ = ["Slot", "export_unity", "guid_for", "shaderlab", "slot_for", "value_problem"]

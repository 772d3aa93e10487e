"""`fxlab export --to godot`: a ShaderMaterial (.tres) with the values, and the uniform declarations.

Godot 4's shading language has uniforms of nearly every GLSL type, so most of an effect goes
across: `hint_range(lo, hi, step)` for @range/@step, `source_color` for @color, `hint_enum` for
@enum, `group_uniforms` for @group. The .tres stores each value as `shader_parameter/NAME` in
Godot's own types (Vector3, Color, Basis, Projection, Packed*Array, ExtResource for textures).

Not expressible, and reported by name: bvec values and bool/ivec/uvec/bvec/matrix arrays (no
Variant holds them as a shader parameter), matrices that are not square (no such Godot type)
and shadow samplers. Notes (no value is lost): Godot has no log slider, no hidden uniform, and
its `source_color` is a 0..1 colour, so an HDR colour is exported as a plain vector.
The shader's code is the shown pass cross-compiled (fxlab.export.godot_shader).
The exported folder is meant to sit at `res://<folder name>/` in the Godot project.
"""

from __future__ import annotations

import re
from pathlib import Path

from fxlab.atomic import atomic_write_text
from fxlab.export.common import (
    ExportJob,
    ExportResult,
    asset_target,
    copy_asset,
    flat,
    float_text,
    note_generated,
    prepare_folder,
    slot_file,
)
from fxlab.export.crosscompile import require_tools
from fxlab.export.glsl_source import glsl_literal
from fxlab.export.godot_chain import write_chain
from fxlab.export.godot_shader import GodotCode, godot_code
from fxlab.export.unity import grouped, is_hdr_colour
from fxlab.params.spec import ParamSpec, Value, Widget

INT32_MAX = 2**31 - 1
PACKED = {"float": "PackedFloat32Array", "int": "PackedInt32Array", "uint": "PackedInt32Array",
          "vec2": "PackedVector2Array", "vec3": "PackedVector3Array", "vec4": "PackedVector4Array"}  # fmt: skip
TEXTURE_TYPES = {"samplerCube": "Cubemap", "sampler3D": "Texture3D", "isampler3D": "Texture3D",
                 "usampler3D": "Texture3D", "sampler2DArray": "Texture2DArray"}  # fmt: skip
_IDENT = re.compile(r"[^A-Za-z0-9_]")


def _gd_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def is_source_colour(spec: ParamSpec, value: Value = None) -> bool:
    """A colour Godot may take as `source_color`: 0..1 components (HDR ones go as plain vectors)."""
    return spec.widget == Widget.COLOR and not is_hdr_colour(spec, spec.default, value)


def unsupported(spec: ParamSpec) -> str | None:
    """Why Godot cannot hold this parameter's value in a ShaderMaterial, or None."""
    t = spec.glsl
    if t.is_sampler:
        return "Godot has no shadow sampler uniforms" if "Shadow" in spec.type else None
    if t.is_matrix and t.components != t.columns * t.columns:
        return f"Godot has no {spec.type} (only mat2, mat3, mat4)"
    if spec.array_size is not None:
        if t.is_matrix or t.name not in PACKED:
            return f"Godot cannot store an array of {spec.type} as a shader parameter"
        return None
    if t.base == "bool" and t.components > 1:
        return f"Godot cannot store a {spec.type} as a shader parameter"
    return None


def _vector(spec: ParamSpec, value: Value) -> str:
    t = spec.glsl
    comps = flat(value)
    if is_source_colour(spec, value):
        rgba = [float_text(float(c)) for c in comps] + (["1.0"] if len(comps) == 3 else [])
        return f"Color({', '.join(rgba)})"
    if t.base == "float":
        return f"Vector{t.components}({', '.join(float_text(float(c)) for c in comps)})"
    return f"Vector{t.components}i({', '.join(str(int(c)) for c in comps)})"


def _matrix(spec: ParamSpec, value: Value) -> str:
    n = spec.glsl.columns
    m = [float(c) for c in flat(value)]  # column-major: m[c * n + r]
    if n == 2:
        return f"Transform2D({', '.join(float_text(x) for x in m)}, 0.0, 0.0)"
    if n == 3:  # Basis(...) lists its rows; a GLSL column is Basis column
        return f"Basis({', '.join(float_text(m[c * 3 + r]) for r in range(3) for c in range(3))})"
    return f"Projection({', '.join(float_text(x) for x in m)})"


def tres_value(spec: ParamSpec, value: Value) -> str:
    """A value in Godot's text resource syntax (textures are handled by the caller)."""
    t = spec.glsl
    if spec.array_size is not None:
        comps = flat(value)
        items = [float_text(float(c)) if t.base == "float" else str(int(c)) for c in comps]
        kind = "PackedColorArray" if spec.widget == Widget.COLOR and t.components == 4 else PACKED[t.name]
        return f"{kind}({', '.join(items)})"
    if t.is_matrix:
        return _matrix(spec, value)
    if t.components > 1:
        return _vector(spec, value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    assert isinstance(value, float)
    return float_text(value)


def _hints(spec: ParamSpec, value: Value) -> list[str]:
    t = spec.glsl
    if t.is_sampler:
        return ["repeat_enable", "filter_linear_mipmap"] if t.name == "sampler2D" else []
    if spec.choices and spec.array_size is None:
        return ["hint_enum(" + ", ".join(_gd_string(c) for c in spec.choices) + ")"]
    if is_source_colour(spec, value):
        return ["source_color"]
    declared = spec.minimum is not None and spec.maximum is not None and not spec.range_inferred
    if declared and t.components == 1 and t.base != "bool" and spec.array_size is None:
        def num(x: float) -> str:
            return str(int(x)) if t.base != "float" else float_text(float(x))

        assert spec.minimum is not None and spec.maximum is not None
        step = f", {num(spec.step)}" if spec.step is not None else ""
        return [f"hint_range({num(spec.minimum)}, {num(spec.maximum)}{step})"]
    return []


def uniform_line(spec: ParamSpec, value: Value = None) -> str:
    """One `uniform` declaration with its hints; `value` (the exported one) decides HDR colours."""
    hints = _hints(spec, value)
    hint = f" : {', '.join(hints)}" if hints else ""
    size = f"[{spec.array_size}]" if spec.array_size is not None else ""
    default = ""
    if not spec.glsl.is_sampler and spec.array_size is None:
        default = f" = {glsl_literal(spec, spec.default)}"
    tip = f"  // {spec.tip}" if spec.tip else ""
    return f"uniform {spec.type} {spec.name}{size}{hint}{default};{tip}"


def gdshader(job: ExportJob, result: ExportResult | None = None, pass_name: str | None = None,
             blend: str | None = None, location: int | None = None) -> str:
    """The .gdshader: the parameters' uniform block, then the shown pass's code (godot_shader), or
    `pass_name`'s for the graph scene (godot_chain), writing its output at `location` if given."""
    report = result if result is not None else ExportResult()
    params = {p.name for p in job.params()}
    try:
        code: GodotCode | None = godot_code(job, lambda name: "" if name in params else None, pass_name, blend,
                                                location)
    except ValueError as exc:
        code = None
        report.unsupported.append(f"{exc}; the shader has no fragment()")
    meshes = any(p.draw.kind == "meshes" for p in job.effect.spec.passes)
    kind = code.shader_type if code else ("spatial" if meshes else "canvas_item")
    lines = [
        f"// Generated by fxlab export from effect '{job.effect.name}' (values: preset '{job.preset}').",
        "// For Godot 4.2 or later (CAMERA_POSITION_WORLD, hint_enum, source_color).",
        "// The uniforms mirror the effect's parameters (defaults are the shader's); the material holds",
        "// the preset. fragment() is fxlab's code cross-compiled by glslang and SPIRV-Cross.",
        f"shader_type {kind};",
        *([code.render_mode] if code else []),
        "",
    ]  # fmt: skip
    group = None
    for p in grouped(job.params()):
        why = unsupported(p)
        if why is not None and p.glsl.is_sampler:
            lines.append(f"// not expressible in Godot: {p.name} ({p.type}): {why}")
            continue
        if p.group != group:
            group = p.group
            lines.append(f"group_uniforms {_IDENT.sub('_', group) or 'Parameters'};")
        note = f"  // material cannot hold it: {why}" if why else ""
        lines.append(uniform_line(p, job.values.get(p.name)) + note)
    if group is not None:
        lines.append("group_uniforms;")
    if code is not None:
        lines += ["", code.text]
    if code is not None and pass_name is None:
        report.unsupported += code.unsupported
        report.notes += code.notes
    return "\n".join(lines).rstrip("\n") + "\n"


def export_godot(job: ExportJob, out_dir: Path) -> ExportResult:
    """Write `<effect>.gdshader`, `<effect>_<preset>.tres` and the textures."""
    result = ExportResult()
    require_tools()  # before the folder is touched
    prepare_folder(out_dir)
    folder = out_dir.name
    shader_path = out_dir / f"{job.effect.name}.gdshader"
    atomic_write_text(shader_path, gdshader(job, result))
    ext = [f'[ext_resource type="Shader" path="res://{folder}/{shader_path.name}" id="1_shader"]']
    entries = [f"resource_name = {_gd_string(job.stem)}", 'shader = ExtResource("1_shader")']
    for p in job.params():
        why = unsupported(p)
        value = job.values[p.name]
        if why is not None:
            result.unsupported.append(f"{p.name} ({p.type}{f'[{p.array_size}]' if p.array_size else ''}): {why}")
            continue
        if p.glsl.is_sampler:
            path = slot_file(job.effect, p, value)
            if path is None:
                entries.append(f"shader_parameter/{p.name} = null")
                continue
            src, inside = asset_target(job.effect, path)
            copy_asset(src, out_dir, inside, result, f"texture '{p.name}'")
            rid = f"{len(ext) + 1}_{p.name}"
            kind = TEXTURE_TYPES.get(p.type, "Texture2D")
            ext.append(f'[ext_resource type="{kind}" path="res://{folder}/{inside}" id="{rid}"]')
            entries.append(f'shader_parameter/{p.name} = ExtResource("{rid}")')
            if kind == "Cubemap":
                result.notes.append(f"texture '{p.name}': import {inside} in Godot as a Cubemap")
            continue
        if p.array_size is not None and p.glsl.base == "uint" and any(int(c) > INT32_MAX for c in flat(value)):
            result.unsupported.append(f"{p.name} ({p.type}[{p.array_size}]): {value} does not fit Godot's "
                                      "PackedInt32Array")  # fmt: skip
            continue
        entries.append(f"shader_parameter/{p.name} = {tres_value(p, value)}")
        if p.log:
            result.notes.append(f"'{p.name}': Godot's hint_range has no log scale; the slider is linear")
        if p.hidden:
            result.notes.append(f"'{p.name}': @hidden has no Godot form; the uniform shows in the inspector")
        if p.widget == Widget.COLOR and not is_source_colour(p, value):
            result.notes.append(f"'{p.name}': an HDR colour, exported as a plain vector (no source_color)")
    text = "\n".join([f'[gd_resource type="ShaderMaterial" load_steps={len(ext) + 1} format=3]', "", *ext, "",
                      "[resource]", *entries, ""])  # fmt: skip
    note_generated(job.effect, result)
    if len(job.effect.spec.passes) > 1:
        write_chain(job, out_dir, result)
    tres_path = out_dir / f"{job.stem}.tres"
    atomic_write_text(tres_path, text)
    result.files[:0] = [tres_path, shader_path]
    return result

"""The code of an exported Godot 4 shader: a pass's fragment stage as `fragment()`, and a `vertex()`.

Godot's shading language is GLSL-like, so the pass goes through glslang and SPIRV-Cross
(fxlab.export.crosscompile) to plain GLSL with the parameter names kept, and that text is fitted
to Godot's frame: `void main()` becomes `fragment()` with the output a local written to `COLOR`
(canvas_item, for full-screen passes) or `ALBEDO` (spatial, `unshaded`: fxlab's code does its own
lighting) at every return; inputs become `varying`s that `vertex()` writes as fxlab's built-in
vertex shaders do; parameter uniforms get Godot's hints (fxlab.export.godot.uniform_line).
fxlab built-ins are `#define`d to Godot's (Godot 4.2+: `CAMERA_POSITION_WORLD`) where Godot has
them and only `fragment()` reads them (Godot's stage built-ins are not visible in helper
functions); the rest stay uniforms for a script to set, and are reported.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field

from fxlab.export.common import ExportJob
from fxlab.export.crosscompile import cross_compile
from fxlab.graph.spec import PassSpec

GLOBAL_BUILTINS = {"u_time": "TIME"}  # Godot's global built-ins are visible in every function
STAGE_BUILTINS = {
    "canvas_item": {"u_resolution": "(1.0 / SCREEN_PIXEL_SIZE)", "u_outputResolution": "(1.0 / SCREEN_PIXEL_SIZE)",
                    "u_texelSize": "SCREEN_PIXEL_SIZE"},
    "spatial": {"u_model": "MODEL_MATRIX", "u_view": "VIEW_MATRIX", "u_viewInverse": "INV_VIEW_MATRIX",
                "u_projection": "PROJECTION_MATRIX", "u_projectionInverse": "INV_PROJECTION_MATRIX",
                "u_cameraPosition": "CAMERA_POSITION_WORLD", "u_resolution": "VIEWPORT_SIZE",
                "u_outputResolution": "VIEWPORT_SIZE"},
}  # fmt: skip
VARYINGS = {
    "canvas_item": {"v_uv": "vec2(UV.x, 1.0 - UV.y)"},  # fxlab's v_uv starts at the bottom left
    "spatial": {"v_uv": "UV", "v_worldPos": "(MODEL_MATRIX * vec4(VERTEX, 1.0)).xyz",
                "v_normal": "normalize((MODEL_MATRIX * vec4(NORMAL, 0.0)).xyz)",
                "v_tangent": "vec4(normalize((MODEL_MATRIX * vec4(TANGENT, 0.0)).xyz), 1.0)"},
}  # fmt: skip
OUTPUT = {"canvas_item": "COLOR = {0}", "spatial": "ALBEDO = {0}.rgb"}
CULL = {"none": "cull_disabled", "back": "cull_back", "front": "cull_front"}
_UNIFORM = re.compile(r"^uniform\s+(\w+)\s+(\w+)\s*(\[\d+\])?\s*(=[^;]*)?;[^\n]*$", re.M)
_IN = re.compile(r"^(?:layout\([^)]*\)\s*)?in\s+(\w+)\s+(\w+)\s*;\s*$", re.M)
_OUT = re.compile(r"^(?:layout\(location\s*=\s*(\d+)\)\s*)?out\s+(\w+)\s+(\w+)\s*;\s*$", re.M)


@dataclass
class GodotCode:
    """The shader body below `shader_type`, and what did not go across."""

    shader_type: str
    render_mode: str
    text: str = ""
    unsupported: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def godot_pass(passes: list[PassSpec]) -> PassSpec:
    """The pass a ShaderMaterial shows: the last that draws meshes, else the last."""
    meshes = [p for p in passes if p.draw.kind == "meshes"]
    return meshes[-1] if meshes else passes[-1]


def _body_span(text: str, name: str) -> tuple[int, int] | None:
    """Offsets of the `{` and matching `}` of function `name`."""
    m = re.search(rf"^\w+\s+{name}\s*\([^)]*\)\s*\{{", text, re.M)
    if m is None:
        return None
    depth, i = 0, m.end() - 1
    while i < len(text):
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        if depth == 0:
            return m.end() - 1, i
        i += 1
    return None


def godot_code(job: ExportJob, uniform_line: Callable[[str], str | None], pass_name: str | None = None,
               blend: str | None = None, location: int | None = None) -> GodotCode:
    """The Godot code of the effect's shown pass (or of `pass_name`, for a pass of the graph scene);
    `uniform_line(name)` gives a parameter's Godot declaration (None: not a parameter, or one Godot
    cannot declare); `blend` is a render_mode blend (`blend_add`) for a pass drawn over others.
    `location` picks the fragment output written to COLOR/ALBEDO (the variant of a pass with several
    colour targets that draws one of them; the others are dropped); None: the lowest location."""
    # a geometry stage has no Godot equivalent; an instanced draw's copies are placed by fxlab's own
    # vertex shader, which Godot's vertex() (and a MultiMesh's per-instance transforms) do not replace
    passes = [p for p in job.effect.spec.passes
              if "geometry" not in job.effect.sources[p.name].stages() and p.draw.instances == 1]  # fmt: skip
    if pass_name is not None:
        passes = [p for p in passes if p.name == pass_name]
        if not passes:
            raise ValueError(f"pass '{pass_name}' has a geometry shader or an instanced draw, "
                             "which Godot's shaders cannot hold")  # fmt: skip
    if not passes:
        raise ValueError(f"pass '{job.effect.spec.passes[-1].name}': every pass has a geometry shader")
    shown = godot_pass(passes)
    kind = "spatial" if shown.draw.kind == "meshes" else "canvas_item"
    modes = ["unshaded"] + ([CULL.get(shown.cull, "cull_disabled")] if kind == "spatial" else [])
    modes += [blend] if blend else []
    out = GodotCode(kind, f"render_mode {', '.join(modes)};")
    where = f"pass '{shown.name}'"
    if len(job.effect.spec.passes) > 1 and pass_name is None:
        out.notes.append(f"Godot: the ShaderMaterial shows {where} ({kind}); the other passes of the graph need "
                         "the SubViewport chain of EFFECT_graph.tscn (docs/export.md)")  # fmt: skip
    stage = job.effect.sources[shown.name].stages()["fragment"]
    glsl = cross_compile(stage.text, "fragment", where).glsl
    glsl = "\n".join(ln for ln in glsl.splitlines() if not ln.startswith(("#version", "#extension", "#if", "#endif")))
    glsl = re.sub(r"^layout\(binding\s*=\s*\d+\)\s*uniform\b", "uniform", glsl, flags=re.M)
    span = _body_span(glsl, "main")
    if span is None:
        raise ValueError(f"{where}: no main() in SPIRV-Cross output")
    outside = glsl[: span[0]] + glsl[span[1] :]
    defines: list[str] = []
    left: list[str] = []

    def uniform(m: re.Match[str]) -> str:
        name = m.group(2)
        if name in GLOBAL_BUILTINS:
            defines.append(f"#define {name} {GLOBAL_BUILTINS[name]}")
            return ""
        stage_map = STAGE_BUILTINS[kind]
        if name in stage_map and len(re.findall(rf"\b{name}\b", outside)) == 1:  # the declaration only
            defines.append(f"#define {name} {stage_map[name]}")
            return ""
        if name.startswith("u_"):
            left.append(name)
            return m.group(0)
        line = uniform_line(name)
        return m.group(0) if line is None else line

    glsl = _UNIFORM.sub(uniform, glsl)
    if "gl_FragCoord" in glsl:
        if "gl_FragCoord" in outside:
            out.unsupported.append(f"{where}: a helper function reads gl_FragCoord; Godot's FRAGCOORD is only "
                                   "visible in fragment()")  # fmt: skip
        out.notes.append(f"{where}: gl_FragCoord is Godot's FRAGCOORD, whose y starts at the top of the view")
        glsl = re.sub(r"\bgl_FragCoord\b", "FRAGCOORD", glsl)
    if left:
        out.notes.append(f"{where} reads {', '.join(left)}, which Godot does not give its {kind} shaders "
                         "here; a script sets them")  # fmt: skip
    varyings = _IN.findall(glsl)
    glsl = _IN.sub(lambda m: f"varying {m.group(1)} {m.group(2)};", glsl)
    outputs = _OUT.findall(glsl)
    glsl = _OUT.sub("", glsl)
    if not outputs:
        raise ValueError(f"{where}: the fragment stage writes no output")
    if location is not None:
        picked = [o for o in outputs if int(o[0] or 0) == location]
        if not picked:
            raise ValueError(f"{where}: the fragment stage has no output at location {location}")
        first = picked[0]
    else:
        if len(outputs) > 1:
            out.unsupported.append(f"{where} writes {len(outputs)} targets; Godot shows the first")
        first = min(outputs, key=lambda o: int(o[0] or 0))
    write = OUTPUT[kind].format(first[2])
    span = _body_span(glsl, "main")
    assert span is not None
    body = glsl[span[0] + 1 : span[1]].replace("return;", f"{{ {write}; return; }}")
    # every output becomes a local of fragment(); the dropped ones are written and never read
    decl = "\n".join(f"    {t} {name} = {t}(0.0);" for _, t, name in sorted(outputs, key=lambda o: int(o[0] or 0)))
    glsl = glsl[: span[0]] + "{\n" + decl + body + f"    {write};\n" + glsl[span[1] :]
    glsl = re.sub(r"^void\s+main\s*\(\s*\)", "void fragment()", glsl, flags=re.M)
    writes = []
    for t, name in varyings:
        expr = VARYINGS[kind].get(name)
        if expr is None:
            out.unsupported.append(f"{where}: varying '{name}' comes from its own vertex shader; "
                                   "vertex() writes 0 to it")  # fmt: skip
            expr = f"{t}(0.0)"
        writes.append(f"    {name} = {expr};")
    vertex = "\n".join(["void vertex()", "{", *writes, "}"])
    out.text = "\n".join([*defines, re.sub(r"\n{3,}", "\n\n", glsl.strip()), "", vertex]).strip() + "\n"
    return out


__all__ = ["GodotCode", "godot_code", "godot_pass"]

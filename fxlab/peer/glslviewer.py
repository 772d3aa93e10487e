"""glslViewer: a plain fragment shader using u_time, u_resolution, u_mouse (vec2 or vec4), u_tex0..,
v_texcoord and `#ifdef BUFFER_n` / `DOUBLE_BUFFER_n` multipass.

Samplers glslViewer treats as optional (u_tex0, u_scene, an unbound u_bufferN...) become texture
slots with a placeholder and a warning; glslViewer names fxlab has under another name are
rewritten on their own line (`uniform float u_delta;` -> a macro), so no line of the file moves.
"""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

from fxlab.graph import spec as s
from fxlab.peer.common import (
    LEGACY_SHIMS,
    GeneratedPass,
    PeerEffect,
    Stage,
    fragcolor_shim,
    named_include_folders,
    wire,
)
from fxlab.shaders.glsl_scan import blank_comments

VERTEX = """#version 330 core
// glslViewer's varyings for a fullscreen billboard
out vec2 v_texcoord;
out vec4 v_position;
out vec4 v_color;
out vec3 v_normal;
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    v_texcoord = p;
    v_position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
    v_color = vec4(1.0);
    v_normal = vec3(0.0, 0.0, 1.0);
    gl_Position = v_position;
}
"""
MODEL_VERTEX = """#version 330 core
// glslViewer's default vertex stage for a model: world position, normal, texcoord, tangent
in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv;
in vec4 a_tangent;
uniform mat4 u_model;
uniform mat4 u_viewProjection;
uniform mat3 u_normalMatrix;
out vec4 v_position;
out vec4 v_color;
out vec3 v_normal;
out vec2 v_texcoord;
out vec4 v_tangent;
void main() {
    v_position = u_model * vec4(a_position, 1.0);
    v_color = vec4(1.0);
    v_normal = normalize(u_normalMatrix * a_normal);
    v_texcoord = a_uv;
    v_tangent = vec4(normalize(u_normalMatrix * a_tangent.xyz), a_tangent.w);
    gl_Position = u_viewProjection * v_position;
}
"""
MODEL_DEFINES = (("MODEL_VERTEX_NORMAL", ""), ("MODEL_VERTEX_TEXCOORD", ""), ("MODEL_VERTEX_TANGENT", ""))
"""What the default mesh (a sphere: positions, normals, uvs, tangents, no colours) lets a shader use."""
VERTEX_SHIMS = """#define attribute in
#define varying out
#define texture2D texture
#define u_modelViewProjectionMatrix u_modelViewProjection
#define u_modelMatrix u_model
#define u_viewMatrix u_view
#define u_projectionMatrix u_projection
#define a_texcoord a_uv
"""
"""A glslViewer .vert beside the .frag: its attribute and matrix names onto fxlab's mesh built-ins."""
_MODEL = re.compile(r"\bMODEL_VERTEX_\w+|\bv_normal\b")
LIGHT = {"u_light": "vec3(4.0, 6.0, 8.0)", "u_lightColor": "vec3(1.0)"}
"""glslViewer's light: a parameter here (position in world space, colour), so it gets a slider."""

PRELUDE = """uniform float u_timeDelta;
uniform vec3 u_cameraPosition;
"""
# glslViewer uniform -> what fxlab feeds instead (a whole-line declaration becomes this macro)
RENAMES = {"u_delta": "u_timeDelta", "u_camera": "u_cameraPosition"}
_DECL = re.compile(r"^\s*uniform\s+(?:(?:lowp|mediump|highp)\s+)?(\w+)\s+(\w+)\s*;\s*(//.*)?$")
_SAMPLER = re.compile(r"^\s*uniform\s+(?:(?:lowp|mediump|highp)\s+)?sampler(?:2D|Cube)\s+(\w+)\s*;")
_TEX_RES = re.compile(r"^(u_\w+?)Resolution$")
_BUFFER = re.compile(r"\b(DOUBLE_)?BUFFER_(\d+)\b")


def translate(path: Path) -> PeerEffect:
    """The shader as an effect. Raises PeerFormatError (only for unreadable files)."""
    text = path.read_text(encoding="utf-8")
    code_only = blank_comments(text)
    buffers: dict[str, str] = {}  # resource / sampler name -> define selecting its pass
    for m in _BUFFER.finditer(code_only):
        double, n = m.group(1), m.group(2)
        name = f"u_doubleBuffer{n}" if double else f"u_buffer{n}"
        buffers.setdefault(name, f"{'DOUBLE_' if double else ''}BUFFER_{n}")
    lines = text.split("\n")
    samplers: list[str] = []
    warnings: list[str] = []
    for i, line in enumerate(lines):
        if not blank_comments(line).strip():
            continue
        d = _DECL.match(line)
        if d is not None and d.group(2) in LIGHT and d.group(1) == "vec3":
            lines[i] = f"uniform vec3 {d.group(2)} = {LIGHT[d.group(2)]};  // @group(\"Light\")"
            continue
        if d is not None and d.group(2) in RENAMES:
            lines[i] = f"#define {d.group(2)} {RENAMES[d.group(2)]}"
            continue
        if d is not None and d.group(1) == "vec2" and (r := _TEX_RES.match(d.group(2))):
            lines[i] = f"#define {d.group(2)} vec2(textureSize({r.group(1)}, 0))"
            continue
        sm = _SAMPLER.match(line)
        if sm is not None:
            samplers.append(sm.group(1))
            if sm.group(1) not in buffers:
                lines[i] = f'{line}  // @texture("")'
                warnings.append(f"{path}:{i + 1}: '{sm.group(1)}' has no binding here; it reads a placeholder "
                                "until an image is bound (workbench or preset)")  # fmt: skip
    edited = "\n".join(lines)
    prelude = LEGACY_SHIMS + fragcolor_shim(edited) + PRELUDE
    virtual = MappingProxyType({path.resolve(): edited})
    reads = {n: n for n in samplers if n in buffers}
    stages: list[Stage] = []
    resources: dict[str, s.ResourceSpec] = {}
    for name, define in buffers.items():
        gen = GeneratedPass(f'#version 330 core\n{prelude}#include "{path.name}"\n', f"{path.name}:{define}",
                            VERTEX, "glslviewer.vert", virtual)  # fmt: skip
        stages.append(Stage(define.lower(), name, reads, gen, 1, ((define, ""),)))
        resources[name] = s.ResourceSpec(name, format="rgba32f")
    vert = path.with_suffix(".vert")
    model = vert.is_file() or _MODEL.search(code_only) is not None  # glslViewer would show a model: a sphere
    vertex, vertex_name = (VERTEX, "glslviewer.vert")
    if model and vert.is_file():
        vertex, vertex_name = f'#version 330 core\n{VERTEX_SHIMS}#include "{vert.name}"\n', f"{vert.name}:main"
    elif model:
        vertex, vertex_name = MODEL_VERTEX, "glslviewer-model.vert"
    main = GeneratedPass(f'#version 330 core\n{prelude}#include "{path.name}"\n', f"{path.name}:main",
                         vertex, vertex_name, virtual)  # fmt: skip
    stages.append(Stage("main", None, reads, main, 1, MODEL_DEFINES if model else ()))
    passes, res, code = wire(stages, resources, {}, path)
    meshes: dict[str, s.MeshSpec] = {}
    if model:
        res["depth"] = s.ResourceSpec("depth", kind="depth")
        meshes["model"] = s.MeshSpec("model", generator="sphere")
        passes = tuple(replace(p, vertex=vertex_name, draw=s.DrawSpec("meshes", ("model",)), depth_write="depth",
                               clear=s.ClearSpec((0.0, 0.0, 0.0, 1.0), 1.0)) if p.name == "main" else p
                       for p in passes)  # fmt: skip
    spec = s.EffectSpec(name=path.stem, root=path.parent, path=path, resources=MappingProxyType(res), passes=passes,
                        include_paths=named_include_folders(path, text), meshes=MappingProxyType(meshes))  # fmt: skip
    return PeerEffect("glslviewer", spec, code, warnings)

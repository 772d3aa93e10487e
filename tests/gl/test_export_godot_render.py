"""The Godot shader draws what fxlab draws. Godot 4 cannot run here (no Godot 4 shader validator is
packaged: only godot3, whose shading language differs), so the .gdshader is checked two ways:
structurally (Godot's frame: shader_type, render_mode, fragment(), vertex() writing every varying,
no GLSL-only syntax) for every shipped effect, and numerically: compiled in fxlab's GL under a
prelude that defines Godot's built-ins as its documentation does (COLOR / ALBEDO outputs, TIME,
CAMERA_POSITION_WORLD, ...), it renders the same image as the live effect within one 8-bit step."""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import list_effects, load_effect
from fxlab.export.common import prepare
from fxlab.export.godot import export_godot
from fxlab.runtime.render import render_effect
from tests.gl.test_crosscompile_render import with_texture_comments
from tests.helpers import write_effect
from tests.unit.test_export_common import shipped_job

pytestmark = pytest.mark.gl

SIZE = (64, 64)
PRELUDE = """#version 330 core
uniform float u_time;
uniform vec3 u_cameraPosition;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_viewInverse;
uniform mat4 u_projection;
uniform mat4 u_projectionInverse;
uniform vec2 u_resolution;
#define TIME u_time
#define CAMERA_POSITION_WORLD u_cameraPosition
#define MODEL_MATRIX u_model
#define VIEW_MATRIX u_view
#define INV_VIEW_MATRIX u_viewInverse
#define PROJECTION_MATRIX u_projection
#define INV_PROJECTION_MATRIX u_projectionInverse
#define SCREEN_PIXEL_SIZE (1.0 / u_resolution)
#define VIEWPORT_SIZE u_resolution
#define FRAGCOORD gl_FragCoord
layout(location = 0) out vec4 fxlab_out;
vec4 COLOR = vec4(0.0);
vec3 ALBEDO = vec3(0.0);
"""


def _function(text: str, name: str) -> tuple[int, int]:
    m = re.search(rf"^void {name}\(\)\s*\{{", text, re.M)
    assert m is not None, f"no {name}()"
    depth, i = 0, m.end() - 1
    while True:
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        if depth == 0:
            return m.start(), i + 1
        i += 1


def as_glsl(gdshader: str) -> str:
    """A .gdshader as a GL fragment shader: Godot's frame lines and hints out, varyings as inputs,
    vertex() out (fxlab's vertex shader gives the same varyings), fragment() called from main().
    The prelude's uniforms stand for the Godot built-ins; those the shader keeps itself are not repeated."""
    kind = re.search(r"^shader_type (\w+);", gdshader, re.M)
    assert kind is not None
    text = re.sub(r"^(shader_type|render_mode|group_uniforms)\b[^\n]*$", "", gdshader, flags=re.M)
    text = re.sub(r"^(uniform\s+\w+\s+\w+(?:\[\d+\])?)\s*:[^=;]*", r"\1", text, flags=re.M)
    text = re.sub(r"^varying\b", "in", text, flags=re.M)
    a, b = _function(text, "vertex")
    text = text[:a] + text[b:]
    out = "fxlab_out = COLOR;" if kind.group(1) == "canvas_item" else "fxlab_out = vec4(ALBEDO, 1.0);"
    prelude = [ln for ln in PRELUDE.splitlines()
               if not (ln.startswith("uniform ") and re.search(rf"^uniform \w+ {ln.split()[2]}", text, re.M))]
    return "\n".join(prelude) + "\n" + text + f"\nvoid main()\n{{\n    fragment();\n    {out}\n}}\n"


def _structure(gd: str) -> None:
    code = re.sub(r"//[^\n]*", "", gd)
    first = next(ln for ln in code.splitlines() if ln.strip())
    assert re.fullmatch(r"shader_type (spatial|canvas_item);", first)
    assert re.search(r"^render_mode [\w, ]+;$", code, re.M)
    assert code.count("void fragment()") == 1 and code.count("void vertex()") == 1
    assert not re.search(r"^\s*(#version|#extension|layout\(|in |out )", code, re.M), "no GLSL-only syntax"
    assert "void main(" not in code and not re.search(r"\bgl_\w+", code), "no GLSL built-ins left"
    assert code.count("{") == code.count("}")
    a, b = _function(code, "vertex")
    written = set(re.findall(r"^\s*(\w+) = ", code[a:b], re.M))
    assert set(re.findall(r"^varying \w+ (\w+);", code, re.M)) == written, "vertex() writes every varying"


@pytest.mark.parametrize("name", sorted(list_effects()))
def test_every_shipped_gdshader_has_godots_frame(tmp_path: Path, name: str) -> None:
    job = shipped_job(name, None)
    result = export_godot(job, tmp_path / name)
    assert not [u for u in result.unsupported if "has no fragment()" in u]
    _structure((tmp_path / name / f"{name}.gdshader").read_text(encoding="utf-8"))


def _render_pair(effect_dir: Path, tmp: Path, pass_file: str, ctx: Any) -> tuple[np.ndarray, np.ndarray]:
    effect = load_effect(effect_dir)
    job = prepare(effect, {}, "defaults")
    export_godot(job, tmp / "godot")
    gd = (tmp / "godot" / f"{effect.name}.gdshader").read_text(encoding="utf-8")
    _structure(gd)
    copy = tmp / effect.name
    shutil.copytree(effect_dir, copy)
    original = effect.sources[effect.spec.passes[-1].name].stages()["fragment"].text
    (copy / pass_file).write_text(with_texture_comments(as_glsl(gd), original), encoding="utf-8")
    live = render_effect(effect, dict(job.values), SIZE, ctx=ctx).image
    godot = render_effect(load_effect(copy), dict(job.values), SIZE, ctx=ctx).image
    return live, godot


def _same(live: np.ndarray, godot: np.ndarray) -> None:
    diff = np.abs(live[..., :3].astype(np.int16) - godot[..., :3].astype(np.int16))
    assert diff.max() <= 1, f"{int((diff > 1).sum())} channels differ by more than 1 (up to {diff.max()})"
    assert live[..., :3].std() > 1.0, "the render shows something"


def test_canvas_item_shader_renders_the_live_effect(tmp_path: Path, gl_ctx: Any) -> None:
    root = Path(__file__).resolve().parents[2] / "effects" / "lookdev"
    live, godot = _render_pair(root, tmp_path, "lookdev.frag", gl_ctx)
    _same(live, godot)


def test_spatial_shader_renders_the_live_effect(tmp_path: Path, gl_ctx: Any) -> None:
    folder = write_effect(tmp_path / "ball", {
        "effect.yaml": """
            name: ball
            camera: {type: perspective, fov: 40, distance: 3.0, yaw: 20, pitch: 10}
            meshes:
              ball: {generator: sphere, radius: 1.0, segments: [32, 24]}
            passes:
              - name: main
                vertex: fxlab/mesh.vert
                fragment: ball.frag
                draw: {meshes: [ball]}
                cull: back
                writes: [output]
            """,
        "ball.frag": """
            #version 330 core
            in vec3 v_worldPos;
            in vec3 v_normal;
            in vec2 v_uv;
            out vec4 fragColor;
            uniform vec3 u_cameraPosition;
            uniform vec3 tint = vec3(0.9, 0.5, 0.2);  // @color
            uniform float rim = 3.0;  // @range(1, 8)
            uniform bool stripes = true;
            void main() {
                vec3 V = normalize(u_cameraPosition - v_worldPos);
                float f = pow(1.0 - max(dot(normalize(v_normal), V), 0.0), rim);
                vec3 c = tint * (0.3 + 0.7 * max(dot(normalize(v_normal), V), 0.0)) + f;
                if (stripes && fract(v_uv.y * 8.0) < 0.5) {
                    fragColor = vec4(c * 0.5, 1.0);
                    return;
                }
                fragColor = vec4(c, 1.0);
            }
            """,
    })  # fmt: skip
    live, godot = _render_pair(folder, tmp_path / "out", "ball.frag", gl_ctx)
    _same(live, godot)
    gd = (tmp_path / "out" / "godot" / "ball.gdshader").read_text(encoding="utf-8")
    assert "shader_type spatial;" in gd and "render_mode unshaded, cull_back;" in gd
    assert "#define u_cameraPosition CAMERA_POSITION_WORLD" in gd
    assert "{ ALBEDO = fragColor.rgb; return; }" in gd, "an early return still writes the colour"


@pytest.mark.parametrize("order", [("lin", "output"), ("output", "lin")])
def test_each_target_variant_of_a_two_target_pass_renders_its_output(tmp_path: Path, gl_ctx: Any,
                                                                      order: tuple[str, str]) -> None:  # fmt: skip
    """The graph scene's variant for the output target, compiled alone (the pass writing only the
    output), renders what the live two-target pass draws there: its location-1 output when the
    output is the second target, its location-0 one when it is the first."""
    from fxlab.export.common import ExportResult
    from fxlab.export.godot_chain import write_chain

    frag = """
        #version 330 core
        in vec2 v_uv;
        uniform float gain = 0.8;  // @range(0, 1)
        layout(location = 0) out vec4 linColor;
        layout(location = 1) out vec4 shown;
        void main() {
            linColor = vec4(v_uv.x * gain, 0.2, v_uv.y, 1.0);
            shown = vec4(0.1, v_uv.y * gain, 1.0 - v_uv.x, 1.0);
        }
        """
    yaml = """
        name: mrt
        resources:
          lin: {kind: 2d, format: rgba8}
        passes:
          - name: both
            fragment: both.frag
            writes: {color: [%s]}
        """
    folder = write_effect(tmp_path / "mrt", {"effect.yaml": yaml % ", ".join(order), "both.frag": frag})
    effect = load_effect(folder)
    job = prepare(effect, {}, "defaults")
    write_chain(job, tmp_path / "godot", ExportResult())
    variant = (tmp_path / "godot" / "passes" / "mrt_both_output.gdshader").read_text(encoding="utf-8")
    _structure(variant)
    expected = "shown" if order[1] == "output" else "linColor"
    assert f"COLOR = {expected};" in variant
    copy = write_effect(tmp_path / "copy", {"effect.yaml": yaml % "output", "both.frag": "x"})
    (copy / "both.frag").write_text(as_glsl(variant), encoding="utf-8")
    live = render_effect(effect, dict(job.values), SIZE, ctx=gl_ctx).image
    godot = render_effect(load_effect(copy), dict(job.values), SIZE, ctx=gl_ctx).image
    _same(live, godot)

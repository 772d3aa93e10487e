"""The engine exports' shader code, checked by rendering it: every fragment stage of every shipped
effect goes GLSL -> SPIR-V -> HLSL (what the Unity shader holds) -> SPIR-V by glslang's HLSL front
end -> GLSL by SPIRV-Cross, and that GLSL, rendered by fxlab, matches the live effect within one
8-bit step. A second route checks the direct GLSL -> SPIR-V -> GLSL (the Godot translation's input).

The HLSL is compiled from the baked export (values as constants), so the render needs no values:
what the HLSL front end puts in its `$Global` uniform block (the built-ins) is written back as
loose uniforms for fxlab to feed, and each sampler gets back its `@texture` comment.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab import imageio
from fxlab.effects import list_effects, load_effect
from fxlab.export.crosscompile import glsl_to_spirv, hlsl_to_spirv, spirv_to_glsl, spirv_to_hlsl
from fxlab.export.glsl_bake import export_glsl
from fxlab.runtime.render import render_effect
from tests.unit.test_export_common import shipped_job

pytestmark = pytest.mark.gl

SIZE = (64, 64)
FAILURES = Path("/tmp/fxlab-crosscompile-failures")
_BLOCK = re.compile(r"layout\([^)]*\)\s*uniform\s+\w+\s*\{([^}]*)\}\s*(\w+)\s*;")
_MEMBER = re.compile(r"(?:layout\([^)]*\)\s*)?(\w+)\s+(\w+)(\[\d+\])?\s*;")
_STAGE_INPUT = re.compile(r"\bin\s+\w+\s+stage_input_(\w+)\s*;")


def loose_uniforms(glsl: str) -> str:
    """The uniform blocks of HLSL-born GLSL (`$Global`, Unity's `UnityPerMaterial` cbuffer) as plain
    uniforms (fxlab sets uniforms by name), and `stage_input_NAME` inputs named NAME again so they
    link with fxlab's vertex shaders."""
    while (m := _BLOCK.search(glsl)) is not None:
        members = [f"uniform {t} {n}{a};" for t, n, a in _MEMBER.findall(m.group(1))]
        glsl = glsl[: m.start()] + "\n".join(members) + glsl[m.end() :]
        glsl = re.sub(rf"\b{m.group(2)}\.", "", glsl)
    for name in _STAGE_INPUT.findall(glsl):
        glsl = re.sub(rf"\b{name}\b", f"xc_{name}", glsl)
        glsl = re.sub(rf"\bstage_input_{name}\b", name, glsl)
    return glsl


def with_texture_comments(glsl: str, original: str) -> str:
    """Samplers with their `@texture` comments again; a sampler the compiler dropped as unused
    (a branch folded away in the baked code) is declared again, since the graph still binds it."""
    kept = set(re.findall(r"uniform\s+\w*sampler\w*\s+(\w+)\s*;", glsl))
    gone = [
        m.group(0)
        for m in re.finditer(r"^uniform\s+\w*sampler\w*\s+(\w+)\s*;", original, re.M)
        if m.group(1) not in kept
    ]
    if gone:
        lines = glsl.split("\n")
        at = max(i for i, ln in enumerate(lines) if ln.startswith(("#version", "#extension", "#endif")) and i < 8)
        glsl = "\n".join([*lines[: at + 1], *gone, *lines[at + 1 :]])
    for kind, name in re.findall(r"uniform\s+(\w*sampler\w*)\s+(\w+)\s*;", glsl):
        note = re.search(rf"uniform\s+\w+\s+{name}\s*;\s*(//[^\n]*)", original)
        if note:
            glsl = glsl.replace(f"uniform {kind} {name};", f"uniform {kind} {name}; {note.group(1)}")
    return glsl


def via_hlsl(text: str) -> str:
    hlsl = spirv_to_hlsl(glsl_to_spirv(text, "fragment"))
    return with_texture_comments(loose_uniforms(spirv_to_glsl(hlsl_to_spirv(hlsl, "fragment"))), text)


def via_spirv(text: str) -> str:
    return with_texture_comments(spirv_to_glsl(glsl_to_spirv(text, "fragment")), text)


def _render_both(tmp_path: Path, name: str, route: Any, ctx: Any) -> tuple[np.ndarray, np.ndarray, int]:
    job = shipped_job(name, None)
    folder = tmp_path / name
    export_glsl(job, folder)
    count = 0
    for frag in sorted(folder.glob("*.frag")):
        frag.write_text(route(frag.read_text(encoding="utf-8")), encoding="utf-8")
        count += 1
    live = render_effect(job.effect, dict(job.values), SIZE, ctx=ctx).image
    crossed = render_effect(load_effect(folder), {}, SIZE, ctx=ctx).image
    return live, crossed, count


def _check(live: np.ndarray, crossed: np.ndarray, what: str) -> None:
    diff = np.abs(live.astype(np.int16) - crossed.astype(np.int16))
    if diff.max() > 1:
        FAILURES.mkdir(parents=True, exist_ok=True)
        imageio.save_png(FAILURES / f"{what}_live.png", live)
        imageio.save_png(FAILURES / f"{what}_crossed.png", crossed)
    assert diff.max() <= 1, f"{what}: {int((diff > 1).sum())} channels differ by more than 1 (up to {diff.max()})"
    assert live[..., :3].std() > 1.0, "the render shows something (a blank image proves nothing)"


@pytest.mark.parametrize("name", sorted(list_effects()))
def test_fragment_code_through_hlsl_and_back_renders_the_same(tmp_path: Path, gl_ctx: Any, name: str) -> None:
    live, crossed, count = _render_both(tmp_path, name, via_hlsl, gl_ctx)
    assert count >= 1
    _check(live, crossed, f"{name}_hlsl")


@pytest.mark.parametrize("name", ["lookdev", "suit"])
def test_fragment_code_through_spirv_and_back_renders_the_same(tmp_path: Path, gl_ctx: Any, name: str) -> None:
    live, crossed, _ = _render_both(tmp_path, name, via_spirv, gl_ctx)
    _check(live, crossed, f"{name}_spirv")


def test_the_round_trip_really_replaced_the_code(tmp_path: Path) -> None:
    """Guard against a test that compares the effect with itself: the rewritten file is SPIRV-Cross's."""
    job = shipped_job("lookdev", None)
    export_glsl(job, tmp_path / "b")
    text = via_hlsl((tmp_path / "b" / "main.frag").read_text(encoding="utf-8"))
    assert "_entryPointOutput" in text and "blinnPhong" not in text.split("void main")[0] or "param_" in text
    assert '@texture("textures/checker.png")' in text

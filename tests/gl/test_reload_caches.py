"""What a rebuild keeps (expanded includes, render targets, meshes) is kept only while it is still right.

Each test edits one thing a kept part was made of and checks that the rebuild makes it again
and draws what a fresh build of the edited effect draws; the unchanged parts are checked to be
the same objects, so the tests would notice a cache that is never used as well as a stale one.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.graph.compile import compile_plan
from fxlab.runtime.executor import Renderer
from fxlab.runtime.frame import FrameInputs

pytestmark = pytest.mark.gl

DATA = Path(__file__).parent / "data"

EFFECT = """
name: kept
resources:
  a: {format: rgba16f}
  b: {format: rgba16f}
  c: {format: rgba16f}
  photo: {file: photo.npy, format: rgba32f, filter: nearest}
meshes:
  tri: {file: tri.obj}
passes:
  - {name: draw, vertex: mesh.vert, fragment: draw.frag, draw: {meshes: [tri]}, clear: {color: [0, 0, 0, 1]},
     writes: [a]}
  - {name: mix, fragment: mix.frag, reads: {u_src: a, photo: photo}, writes: [b]}
  - {name: grade, fragment: grade.frag, reads: {u_src: b}, writes: [c]}
  - {name: show, fragment: grade.frag, reads: {u_src: c}, writes: [output]}
"""
MESH_VERT = """
in vec3 a_position;
uniform mat4 u_model;
void main() { gl_Position = vec4((u_model * vec4(a_position, 1.0)).xy, 0.0, 1.0); }
"""
DRAW = """
#include "lib/tint.glsl"
out vec4 fragColor;
void main() { fragColor = vec4(tint(), 1.0); }
"""
MIX = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_src;
uniform sampler2D photo;
void main() { fragColor = texture(u_src, v_uv) + 0.25 * texture(photo, v_uv); }
"""
GRADE = """
#include "lib/tint.glsl"
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_src;
void main() { fragColor = vec4(texture(u_src, v_uv).rgb * GAIN + 0.01 * tint(), 1.0); }
"""
TINT = "vec3 tint() { return vec3(0.9, 0.2, 0.1); }\n"
TRI = "v -0.9 -0.9 0\nv 0.9 -0.9 0\nv 0 0.9 0\nf 1 2 3\n"


def _write(folder: Path, gain: str = "1.0") -> None:
    (folder / "lib").mkdir(parents=True, exist_ok=True)
    (folder / "effect.yaml").write_text(EFFECT)
    (folder / "mesh.vert").write_text(MESH_VERT)
    (folder / "draw.frag").write_text(DRAW)
    (folder / "mix.frag").write_text(MIX)
    (folder / "grade.frag").write_text(GRADE.replace("GAIN", gain))
    (folder / "lib" / "tint.glsl").write_text(TINT)
    (folder / "tri.obj").write_text(TRI)
    photo = np.zeros((4, 4, 4), np.float32)
    photo[:, :2] = (0.0, 1.0, 0.5, 1.0)
    np.save(folder / "photo.npy", photo)


def _fresh(ctx: Any, folder: Path, size: tuple[int, int] = (16, 16)) -> np.ndarray:
    r = Renderer(ctx, load_effect(folder), size)
    try:
        r.render()
        return np.array(r.output_image())
    finally:
        r.release()


def _rewrite_keeping_stamp(path: Path, text: str) -> None:
    """Write `text` (same length as the old) and set the old modification time back: a stamp cannot tell."""
    st = path.stat()
    assert len(text.encode()) == st.st_size
    path.write_text(text)
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))


def _targets(r: Renderer) -> dict[str, Any]:
    return {n: r.resources.textures[n] for n in ("a", "b", "c", "output")}


def test_a_shader_edit_keeps_targets_meshes_and_inputs(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        assert r.plan.pool_slots, "the chain should pool a transient target (a and c)"
        targets, mesh, photo = _targets(r), r.meshes["tri"], r.resources.inputs["photo"]
        programs = dict(r.programs)
        r.render()
        (tmp_path / "grade.frag").write_text(GRADE.replace("GAIN", "0.5"))
        assert r.reload(load_effect(tmp_path)) == []
        assert all(r.resources.textures[n] is t for n, t in targets.items())
        assert r.meshes["tri"] is mesh and r.resources.inputs["photo"] is photo
        assert r.programs["draw"] is programs["draw"] and r.programs["mix"] is programs["mix"]
        assert r.programs["grade"] is not programs["grade"] and r.programs["show"] is not programs["show"]
        r.render()
        edited = np.array(r.output_image())
    finally:
        r.release()
    assert np.array_equal(edited, _fresh(gl_ctx, tmp_path))
    assert edited[8, 8, 0] > 0  # the triangle is drawn


def test_an_include_edited_without_a_new_stamp_is_read_again(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        r.render()
        old = np.array(r.output_image())
        programs = dict(r.programs)
        _rewrite_keeping_stamp(tmp_path / "lib" / "tint.glsl", TINT.replace("0.9, 0.2, 0.1", "0.1, 0.2, 0.9"))
        effect = load_effect(tmp_path)
        assert "0.1, 0.2, 0.9" in effect.sources["draw"].fragment.text
        assert "0.1, 0.2, 0.9" in effect.sources["grade"].fragment.text
        assert r.reload(effect) == []
        assert r.programs["mix"] is programs["mix"]  # it does not include tint.glsl
        assert all(r.programs[n] is not programs[n] for n in ("draw", "grade", "show"))
        r.render()
        new = np.array(r.output_image())
    finally:
        r.release()
    assert not np.array_equal(old, new)
    assert np.array_equal(new, _fresh(gl_ctx, tmp_path))


def test_a_mesh_file_with_a_new_stamp_is_read_again(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        mesh = r.meshes["tri"]
        r.render()
        old = np.array(r.output_image())
        obj = tmp_path / "tri.obj"
        st = obj.stat()
        obj.write_text(TRI.replace("v 0 0.9 0", "v 0.9 0.9 0"))  # a right angle at the bottom right
        os.utime(obj, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))  # a later save
        assert r.reload(load_effect(tmp_path)) == []
        assert r.meshes["tri"] is not mesh
        r.render()
        new = np.array(r.output_image())
    finally:
        r.release()
    assert not np.array_equal(old, new)
    assert np.array_equal(new, _fresh(gl_ctx, tmp_path))


def test_a_resize_allocates_new_targets_at_the_new_size(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        targets = _targets(r)
        r.render()
        r.resize((24, 20))
        for name, tex in targets.items():
            assert r.resources.textures[name] is not tex
            assert tuple(r.resources.textures[name].size[:2]) == (24, 20)
        r.render()
        resized = np.array(r.output_image())
        (tmp_path / "grade.frag").write_text(GRADE.replace("GAIN", "0.75"))
        kept = _targets(r)
        assert r.reload(load_effect(tmp_path)) == []  # at the new size, the resized targets are kept
        assert all(r.resources.textures[n] is t for n, t in kept.items())
        r.render()
        reloaded = np.array(r.output_image())
    finally:
        r.release()
    assert resized.shape[:2] == (20, 24)
    (tmp_path / "grade.frag").write_text(GRADE.replace("GAIN", "1.0"))
    assert np.array_equal(resized, _fresh(gl_ctx, tmp_path, (24, 20)))
    (tmp_path / "grade.frag").write_text(GRADE.replace("GAIN", "0.75"))
    assert np.array_equal(reloaded, _fresh(gl_ctx, tmp_path, (24, 20)))


def test_a_changed_format_allocates_the_target_again(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        b = r.resources.textures["b"]
        (tmp_path / "effect.yaml").write_text(EFFECT.replace("b: {format: rgba16f}", "b: {format: rgba8}"))
        assert r.reload(load_effect(tmp_path)) == []
        assert r.resources.textures["b"] is not b and r.resources.textures["b"].fmt.name == "rgba8"
        r.render()
        assert np.array_equal(np.array(r.output_image()), _fresh(gl_ctx, tmp_path))
    finally:
        r.release()


def test_persistent_targets_start_again_from_their_clear_value_after_a_rebuild(gl_ctx: Any, tmp_path: Path) -> None:
    root = tmp_path / "persistent"
    shutil.copytree(DATA / "persistent", root)
    r = Renderer(gl_ctx, load_effect(root), (4, 4))
    try:
        state = r.resources.textures["state"]
        for frame in range(3):
            r.render(inputs=FrameInputs(frame=frame))
        assert r.output_image()[0, 0, 0] == 8  # counted on from the clear value 5
        (root / "show.frag").write_text((root / "show.frag").read_text() + "\n// edited\n")
        assert r.reload(load_effect(root)) == []
        assert r.resources.textures["state"] is state  # kept, and filled again
        r.render()
        np.testing.assert_array_equal(r.output_image()[..., :3], np.broadcast_to([6, 2, 3], (4, 4, 3)))
    finally:
        r.release()


def test_a_failed_reload_after_borrowing_leaves_the_running_build_whole(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        r.render()
        good = np.array(r.output_image())
        targets, mesh, programs = _targets(r), r.meshes["tri"], dict(r.programs)
        # the programs, targets a, b, c and the mesh are lent to the new build before its input fails
        (tmp_path / "junk.npy").write_bytes(b"not an array")
        (tmp_path / "effect.yaml").write_text(EFFECT.replace("file: photo.npy", "file: junk.npy"))
        errors = r.reload(load_effect(tmp_path))
        assert errors and "resource 'photo' (effect.yaml:7)" in " ".join(errors)
        assert _targets(r) == targets and r.meshes["tri"] is mesh and r.programs == programs
        r.render()
        assert np.array_equal(np.array(r.output_image()), good)
        (tmp_path / "grade.frag").write_text(GRADE.replace("GAIN", "* 2.0;"))  # a shader that fails, the rest lent
        (tmp_path / "effect.yaml").write_text(EFFECT)
        errors = r.reload(load_effect(tmp_path))
        assert errors and "grade" in " ".join(errors)
        r.render()
        assert np.array_equal(np.array(r.output_image()), good)
    finally:
        r.release()


def test_the_plan_pools_a_and_c(tmp_path: Path) -> None:
    _write(tmp_path)
    e = load_effect(tmp_path)
    plan = compile_plan(e.spec, e.shader_interfaces(), e.bool_params())
    assert plan.pool_slots.get("a") is not None and plan.pool_slots.get("a") == plan.pool_slots.get("c")

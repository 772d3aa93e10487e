"""A replayed frame (fxlab.runtime.replay) draws the same bytes as a frame the executor derives.

Two Renderers of the same effect, one replaying and one not (`replay=False`), render the same
frames side by side on one context: parameter values, time, mouse and camera change from frame
to frame, and the size changes once in between. Every frame's output must be byte-identical.
Structural changes (a pass switched off, a resize, a reload) must be seen by the replaying
Renderer at once.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.params.spec import ParamSpec, Value
from fxlab.runtime.executor import Renderer, RenderError
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.programs import ProgramPool
from fxlab.scene.camera import OrbitCamera
from tests.gl.executor_kit import write_effect

pytestmark = pytest.mark.gl

REPO = Path(__file__).resolve().parents[2]
DATA = Path(__file__).parent / "data"
SHIPPED = sorted(p.parent.name for p in (REPO / "effects").glob("*/effect.yaml"))

# Everything the shipped effects do not: time, frame, mouse, an odd ping-pong count (its parity
# alternates from frame to frame), a persistent accumulator, a mesh drawn per face of a cube, a
# switchable pass, mipmaps.
MOVING = """
name: moving
camera: {type: perspective, fov: 40, distance: 3, yaw: 10, pitch: 5}
meshes:
  ball: {generator: sphere, segments: [16, 12], radius: 0.8}
  box: {generator: box, size: 0.4, translate: [0.6, 0, 0]}
resources:
  probe: {format: rgba16f, kind: cube, size: 16}
  acc:   {format: rgba16f, size: [32, 32]}
  faded: {format: rgba16f, size: [32, 32]}
  trail: {format: rgba16f, size: [32, 32], persistent: true, mipmaps: true}
passes:
  - {name: probe, vertex: fxlab/mesh.vert, fragment: probe.frag, draw: {meshes: [ball, box]}, writes: [probe],
     depth: {test: false}}
  - {name: seed, fragment: seed.frag, writes: [acc]}
  - {name: spread, fragment: spread.frag, repeat: 3, reads: {u_acc: acc}, writes: [acc]}
  - {name: fade, fragment: fade.frag, reads: {u_trail: trail, u_acc: acc}, writes: [faded], enabled_by: trails}
  - {name: keep, fragment: copy.frag, reads: {u_src: faded}, writes: [trail]}
  - name: show
    vertex: fxlab/mesh.vert
    fragment: show.frag
    draw: {meshes: [ball, box]}
    reads: {u_probe: probe, u_trail: trail}
    writes: [output]
"""
FILES = {
    "probe.frag": """
in vec3 v_normal;
out vec4 fragColor;
uniform int u_face;
uniform int u_meshIndex;
uniform float u_time;
void main() {
    vec3 c = abs(v_normal) * 0.5 + 0.1 * float(u_face);
    fragColor = vec4(c + vec3(0.3 * float(u_meshIndex), 0.0, 0.1 * sin(u_time)), 1.0);
}
""",
    "seed.frag": """
in vec2 v_uv;
out vec4 fragColor;
uniform vec4 u_mouse;
uniform float spot = 0.2;
void main() { fragColor = vec4(step(distance(v_uv, u_mouse.xy / 32.0), spot), v_uv, 1.0); }
""",
    "spread.frag": """
out vec4 fragColor;
uniform sampler2D u_acc;
uniform int u_iteration;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 a = texelFetch(u_acc, p, 0), b = texelFetch(u_acc, max(p - ivec2(1, 0), ivec2(0)), 0);
    fragColor = vec4(max(a.r, b.r), a.g, a.b + 0.1 * float(u_iteration + 1), 1.0);
}
""",
    "fade.frag": """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_trail;
uniform sampler2D u_acc;
uniform float keep = 0.8;
uniform int u_frame;
uniform bool trails = true;
void main() { fragColor = texture(u_trail, v_uv) * keep + texture(u_acc, v_uv) * 0.2 + 0.01 * float(u_frame % 3); }
""",
    "copy.frag": """
out vec4 fragColor;
uniform sampler2D u_src;
void main() { fragColor = texelFetch(u_src, ivec2(gl_FragCoord.xy), 0); }
""",
    "show.frag": """
in vec3 v_normal;
in vec2 v_uv;
out vec4 fragColor;
uniform samplerCube u_probe;
uniform sampler2D u_trail;
uniform vec3 tint = vec3(1.0, 0.8, 0.6);
void main() {
    fragColor = vec4(texture(u_probe, normalize(v_normal)).rgb * tint + textureLod(u_trail, v_uv, 1.5).rgb, 1.0);
}
""",
}


def _moving(tmp_path: Path) -> Path:
    return write_effect(tmp_path / "moving", MOVING, FILES)


def _varied(p: ParamSpec, n: int) -> Value:
    """A value for frame `n` that differs from frame to frame (floats only: bools switch structure)."""
    if p.type != "float" or p.array_size or not isinstance(p.default, int | float) or isinstance(p.default, bool):
        return p.default
    lo = p.minimum if p.minimum is not None else float(p.default) - 1.0
    hi = p.maximum if p.maximum is not None else float(p.default) + 1.0
    return float(p.default) + (hi - float(p.default)) * 0.1 * (n % 3) if hi > lo else p.default


def _frames(effect: Any, camera: OrbitCamera, numbers: tuple[int, ...]) -> list[tuple[dict[str, Value], FrameInputs]]:
    """Frame `n` of a sequence in which values, time, mouse and camera all move from one number to the next."""
    out = []
    for n in numbers:
        cam = dataclasses.replace(camera, yaw=camera.yaw + 7.0 * n) if n >= 2 else None
        values = {p.name: _varied(p, n) for p in effect.params if n}
        out.append((values, FrameInputs(time=0.25 * n, frame=n, mouse=(3.0 * n, 5.0, 0.0, 0.0), camera=cam)))
    return out


def _contents(renderer: Renderer) -> dict[str, bytes | str]:
    """Every resource as read back after the frame (a pooled texture another resource took over: its error)."""
    out: dict[str, bytes | str] = {}
    for name in sorted(renderer.textures):
        try:
            out[name] = renderer.read(name).tobytes()
        except RenderError as exc:
            out[name] = str(exc)
    return out


def _compare(ctx: Any, root: Path, sizes: tuple[tuple[int, int], tuple[int, int]]) -> None:
    effect = load_effect(root)
    replayed = Renderer(ctx, effect, sizes[0])
    derived = Renderer(ctx, effect, sizes[0], replay=False)
    try:
        # at the first size: recorded, replayed as recorded, replayed with everything moved;
        # after the resize: recorded again, replayed with everything moved
        for size, numbers in zip(sizes, ((0, 0, 1), (2, 3)), strict=True):
            replayed.resize(size)
            derived.resize(size)
            for n, (values, inputs) in zip(numbers, _frames(effect, replayed.camera, numbers), strict=True):
                a = replayed.render(values, inputs)
                b = derived.render(values, inputs)
                assert a.skipped == b.skipped
                got, want = _contents(replayed), _contents(derived)
                assert got == want, f"{root.name} at {size}, frame {n}: {[k for k in got if got[k] != want[k]]} differ"
        assert replayed._b.recordings, "the replaying renderer recorded nothing"
    finally:
        replayed.release()
        derived.release()


@pytest.mark.parametrize("name", SHIPPED)
def test_replay_draws_every_shipped_effect_byte_for_byte(gl_ctx: Any, name: str) -> None:
    _compare(gl_ctx, REPO / "effects" / name, ((64, 64), (96, 80)))


@pytest.mark.parametrize("name", ["persistent", "repeat"])
def test_replay_keeps_ping_pong_and_carried_resources(gl_ctx: Any, name: str) -> None:
    _compare(gl_ctx, DATA / name, ((8, 8), (12, 10)))


def test_replay_follows_time_mouse_camera_faces_and_meshes(gl_ctx: Any, tmp_path: Path) -> None:
    _compare(gl_ctx, _moving(tmp_path), ((64, 64), (80, 72)))


def test_replay_sees_structural_changes(gl_ctx: Any, tmp_path: Path) -> None:
    """Switching a pass off, skipping one, resizing and reloading each change the next frame as the executor would."""
    root = _moving(tmp_path)
    effect = load_effect(root)
    replayed = Renderer(gl_ctx, effect, (64, 64))
    derived = Renderer(gl_ctx, effect, (64, 64), replay=False)

    def same(values: dict[str, Value], skip: tuple[str, ...] = ()) -> np.ndarray:
        a = replayed.render(values, skip=skip)
        b = derived.render(values, skip=skip)
        assert a.skipped == b.skipped
        got, want = replayed.output_image(), derived.output_image()
        assert got.tobytes() == want.tobytes()
        return got

    try:
        same({})
        on = same({})  # replayed
        off = same({"trails": False})
        assert off.tobytes() != on.tobytes(), "switching the pass off changed nothing: the test shows nothing"
        same({"trails": False})
        same({}, skip=("fade",))
        same({})
        for r in (replayed, derived):
            r.resize((48, 40))
        assert same({}).shape[:2] == (40, 48)
        same({"trails": [True]})  # a list is no key: derived, not replayed
        same({"trails": [True]})
        before = same({})
        (root / "show.frag").write_text(FILES["show.frag"].replace("* tint", "* tint.bgr"))
        for r in (replayed, derived):
            assert r.reload(load_effect(root)) == []
        edited = same({})
        assert edited.tobytes() != before.tobytes(), "the edit changed nothing: the test shows nothing"
        same({})
    finally:
        replayed.release()
        derived.release()


def test_replay_rewrites_what_another_renderer_wrote_into_a_shared_program(gl_ctx: Any, tmp_path: Path) -> None:
    """Renderers lent the same programs by a pool (fxlab snapshot) take turns: each replays its own values."""
    effect = load_effect(_moving(tmp_path))
    pool = ProgramPool(gl_ctx)
    looks: list[dict[str, Value]] = [{"tint": (0.2, 0.9, 0.4), "keep": 0.5, "spot": 0.4}, {}]
    shared = [Renderer(gl_ctx, effect, (48, 48), pool=pool) for _ in looks]
    alone = [Renderer(gl_ctx, effect, (48, 48), replay=False) for _ in looks]
    try:
        for _ in range(5):  # two recordings (an odd ping-pong count), each replayed twice
            for a, b, values in zip(shared, alone, looks, strict=True):
                a.render(values)
                b.render(values)
                assert a.output_image().tobytes() == b.output_image().tobytes()
        show = shared[0].programs["show"]  # anyone writing the program: units and values are set again
        show.set("u_trail", 0)
        show.set("u_probe", 1)
        show.set("tint", (0.0, 0.0, 0.0))
        for r, values in ((shared[0], looks[0]), (alone[0], looks[0])):
            r.render(values)
        assert shared[0].output_image().tobytes() == alone[0].output_image().tobytes()
    finally:
        for r in (*shared, *alone):
            r.release()
        pool.release()


# Passes that differ from the pass before them only in blending (enables the same), and whose last
# pass sets what the first one sets: acc = ((0 + 0.25 + 0.5) * 0.5) + 0.125 = 0.5, output = 0 + acc.
STACKED = """
name: stacked
resources:
  acc: {format: rgba16f}
passes:
  - {name: first, fragment: quarter.frag, writes: [acc], blend: add}
  - {name: more, fragment: half.frag, writes: [acc], blend: add}
  - {name: scale, fragment: half.frag, writes: [acc], blend: {src: dst_color, dst: zero}}
  - {name: last, fragment: eighth.frag, writes: [acc], blend: add}
  - {name: show, fragment: copy.frag, reads: {u_src: acc}, writes: [output], blend: add}
"""
STACKED_FILES = {
    **{f"{n}.frag": f"out vec4 fragColor;\nvoid main() {{ fragColor = vec4({v}); }}\n"
       for n, v in (("quarter", 0.25), ("half", 0.5), ("eighth", 0.125))},  # fmt: skip
    "copy.frag": FILES["copy.frag"],
}


def _stacked(gl_ctx: Any, tmp_path: Path) -> tuple[Renderer, Renderer]:
    effect = load_effect(write_effect(tmp_path / "stacked", STACKED, STACKED_FILES))
    return Renderer(gl_ctx, effect, (16, 16)), Renderer(gl_ctx, effect, (16, 16), replay=False)


def _stacked_frame(renderers: tuple[Renderer, Renderer]) -> None:
    for r in renderers:
        r.render()
        assert np.all(r.read("acc") == 0.5), "a pass drew with fixed-function state it did not set"
    assert renderers[0].output_image().tobytes() == renderers[1].output_image().tobytes()


def test_a_pass_sets_the_blending_that_differs_from_the_pass_before_it(gl_ctx: Any, tmp_path: Path) -> None:
    """Binds leave the fixed-function state the bind before them in the same frame set; one whose
    blend function differs (with the same enables) must still set it, replayed or derived."""
    renderers = _stacked(gl_ctx, tmp_path)
    try:
        for _ in range(3):  # checked, then recorded and replayed
            _stacked_frame(renderers)
        assert renderers[0]._b.recordings
    finally:
        for r in renderers:
            r.release()


def test_gl_state_changed_between_frames_by_other_code_is_set_again(gl_ctx: Any, tmp_path: Path) -> None:
    """Code outside fxlab (the window's UI) may change GL state between frames: the first bind of a
    frame sets all of it, although its state is the one the last bind of the frame before left."""
    renderers = _stacked(gl_ctx, tmp_path)
    try:
        for n in range(4):
            _stacked_frame(renderers)
            # what a UI drawing over the image between frames could leave: culling that drops the
            # fullscreen triangle, a blend function that draws nothing, a depth test
            gl_ctx.enable_only(gl_ctx.BLEND | gl_ctx.CULL_FACE | gl_ctx.DEPTH_TEST)
            gl_ctx.cull_face = "front" if n % 2 else "back"
            gl_ctx.blend_func = gl_ctx.ZERO, gl_ctx.ZERO
            gl_ctx.depth_func = "0"
        _stacked_frame(renderers)
        assert renderers[0]._b.recordings
    finally:
        gl_ctx.enable_only(gl_ctx.NOTHING)
        for r in renderers:
            r.release()

"""The eye in its face (effects/iris): lids that follow the gaze, lashes, and the eyeball in the spot's
shadow map, each against the geometry that predicts it, on float read-backs of the shipped shaders."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import Effect, load_effect
from fxlab.params.spec import Value
from fxlab.runtime.render import render_effect
from fxlab.scene.camera import OrbitCamera
from tests.helpers import REPO, write_effect

pytestmark = pytest.mark.gl

IRIS = REPO / "effects" / "iris"
SIZE = 192
TRACED_Q = 5  # debugView "Traced hit q": eye pixels are q * 0.5 + 0.5 (green >= 0.5 in front), skin grey <= 0.08


def _face_height_at_centre(y: float) -> float:
    """glsl/face.glsl's height field at x = 0: the lid shell (r 1.07) and the brow, smooth maximum."""
    shell = np.sqrt(1.07**2 - y * y)
    base = 0.5 + 0.16 * np.exp(-((y - 1.25) ** 2) / 0.12)
    k = 0.25
    h = np.clip(0.5 + 0.5 * (shell - base) / k, 0.0, 1.0)
    return float(base + (shell - base) * h + k * h * (1 - h) * 0.5)


def _eye_mask(effect: Effect, ctx: Any, **values: Value) -> np.ndarray:
    """Where the eye shows (the HDR target after the eye pass, debug view: traced q)."""
    img = render_effect(effect, {"debugView": TRACED_Q, "showLashes": False, **values}, (SIZE, SIZE),
                        capture_pass="eye:hdr", ctx=ctx).image  # fmt: skip
    return np.asarray(np.asarray(img)[..., 1] > 0.3)


def _lid_rows(effect: Effect, ctx: Any, **values: Value) -> tuple[int, int]:
    """Rows (GL order, 0 at the bottom) of the highest and the lowest eye pixel in the centre column."""
    eye = np.nonzero(_eye_mask(effect, ctx, **values)[:, SIZE // 2])[0]
    assert eye.size > 10
    return int(eye.max()), int(eye.min())


def _row_of(effect: Effect, y: float) -> float:
    """Pixel row (GL order, centres at k + 0.5) where the camera sees the lid edge point (0, y, z(y))."""
    cam = OrbitCamera.from_spec(effect.spec.camera)
    clip = cam.projection(1.0) @ cam.view() @ np.array([0.0, y, _face_height_at_centre(y), 1.0])
    return float((clip[1] / clip[3] * 0.5 + 0.5) * SIZE)


@pytest.fixture(scope="module")
def eye() -> Effect:
    return load_effect(IRIS)


def test_lids_follow_the_gaze(eye: Effect, gl_ctx: Any) -> None:
    """The upper lid lowers one to one (lidFollow 1) with the iris' top when looking down and rises
    half as much looking up; the lower lid follows by a third and a sixth. Where the camera sees
    the lid edges is where glsl/face.glsl's edge heights project."""
    s_down, s_up = np.sin(np.radians(-25.0)), np.sin(np.radians(20.0))
    expected = {  # (upper, lower) edge heights at x = 0, upperLid 0.5, lowerLid 0.4, lidFollow 1
        (0.0, -25.0): (0.5 + s_down, 0.4 - 0.35 * s_down),
        (0.0, 0.0): (0.5, 0.4),
        (0.0, 20.0): (0.5 + 0.5 * s_up, 0.4 - 0.15 * s_up),
    }
    tops = []
    for gaze, (up, low) in expected.items():
        top, bottom = _lid_rows(eye, gl_ctx, gaze=gaze, lidFollow=1.0)
        tops.append(top)
        assert abs(top + 0.5 - _row_of(eye, up)) <= 1.5, (gaze, top, _row_of(eye, up))
        assert abs(bottom - 0.5 - _row_of(eye, -low)) <= 1.5, (gaze, bottom, _row_of(eye, -low))
    assert tops[0] < tops[1] - 20 and tops[2] > tops[1] + 10
    # with lidFollow 0 the lids stay where they are whatever the gaze
    assert _lid_rows(eye, gl_ctx, gaze=(0.0, -25.0), lidFollow=0.0) == _lid_rows(eye, gl_ctx, lidFollow=0.0)


def test_lashes_are_drawn_and_shadow_the_eye(eye: Effect, gl_ctx: Any) -> None:
    """The lashes stand above the upper lid's edge and below the lower one, and, cast into the
    spot's shadow map, darken the eye beneath them (the spot is above)."""
    values: dict[str, Value] = {"spotPosition": (0.3, 3.5, 2.6)}
    top, bottom = _lid_rows(eye, gl_ctx, **values)
    with_lashes = render_effect(eye, {**values, "debugView": 0}, (SIZE, SIZE), ctx=gl_ctx).image
    without = render_effect(eye, {**values, "debugView": 0, "showLashes": False}, (SIZE, SIZE), ctx=gl_ctx).image
    changed = np.abs(np.asarray(with_lashes, np.float64) - without).max(-1) > 8
    rows = np.nonzero(changed.any(1))[0]
    assert changed[top + 1 : top + 25].sum() > 40 and changed[bottom - 10 : bottom].sum() > 10
    assert rows.max() <= top + 40  # the lashes are near the lids, nothing else moved
    shadow = {k: np.asarray(render_effect(eye, {**values, "debugView": 7, "showLashes": k}, (SIZE, SIZE),
                                          capture_pass="eye:hdr", ctx=gl_ctx).image)[..., 0]
              for k in (True, False)}  # fmt: skip
    darker = _eye_mask(eye, gl_ctx, **values) & (shadow[True] < shadow[False] - 0.05)
    assert darker.sum() > 20


# The eyeball as a caster: the shipped shadow pass (EYEBALL) and the eye, plus a receiver plane
# behind the ball drawn by a test shader that looks the shipped shadow map up at its points.
RECEIVER_Z = -1.8
BALL_CASTER = 0.985
RECEIVER = """
#include "{rel}/glsl/shadow.glsl"
in vec3 v_worldPos;
out vec4 fragColor;
void main() {{ fragColor = vec4(spotShadow(spotViewProjection(), v_worldPos), 0.0, 0.0, 1.0); }}
"""
RECEIVER_VERT = """
in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_viewProjection;
out vec3 v_worldPos;
void main() {
    v_worldPos = (u_model * vec4(a_position, 1.0)).xyz;
    gl_Position = u_viewProjection * vec4(v_worldPos, 1.0);
}
"""


def _caster_probe(folder: Path) -> Effect:
    rel = os.path.relpath(IRIS, folder)
    yaml = f"""
output: out
allow_outside: true
camera: {{type: perspective, fov: 30, distance: 4.6, yaw: 0, pitch: 0, near: 0.5, far: 20}}
meshes:
  eyeball: {{generator: sphere, segments: [50, 50], radius: 1.004}}
  receiver: {{generator: plane, size: [6, 6], translate: [0, 0, {RECEIVER_Z}], rotate: [90, 0, 0]}}
resources:
  out: {{kind: 2d, format: rgba32f}}
  depth: {{kind: depth}}
  shadowMap: {{kind: depth, size: 1024, compare: less_equal, filter: linear}}
  veinTex: {{kind: 2d, format: r8, generator: veins, args: {{size: 64}}, wrap: repeat, mipmaps: true}}
  env: {{kind: cube, format: rgba16f, generator: env_studio, args: {{size: 16}}}}
  irisPattern: {{kind: 2d, format: rgba16f, size: 320}}
  shadowBake: {{kind: 2d, format: rg16f, size: 256}}
passes:
  - name: shadow_ball
    vertex: {rel}/shadow.vert
    fragment: {rel}/shadow.frag
    defines: {{EYEBALL: 1}}
    draw: {{meshes: [eyeball]}}
    writes: {{depth: shadowMap}}
    cull: none
    polygon_offset: [1.5, 2.0]
  - name: iris_pattern
    fragment: {rel}/iris_pattern.frag
    reads: {{shadowMap: shadowMap}}
    writes: [irisPattern]
  - name: shadow_bake
    fragment: {rel}/shadow_bake.frag
    reads: {{shadowMap: shadowMap}}
    writes: [shadowBake]
  - name: receiver
    vertex: receiver.vert
    fragment: receiver.frag
    draw: {{meshes: [receiver]}}
    reads: {{shadowMap: shadowMap}}
    writes: {{color: [out], depth: depth}}
    clear: {{color: [0, 0, 0, 0], depth: 1.0}}
    cull: none
  - name: eye
    vertex: {rel}/eye.vert
    fragment: {rel}/eye.frag
    draw: {{meshes: [eyeball]}}
    reads: {{shadowMap: shadowMap, envMap: env, veinMap: veinTex, irisPatternMap: irisPattern,
             shadowBakeMap: shadowBake}}
    writes: {{color: [out], depth: depth}}
    cull: back
"""
    files = {"effect.yaml": yaml, "receiver.frag": RECEIVER.format(rel=rel), "receiver.vert": RECEIVER_VERT}
    return load_effect(write_effect(folder, files))


def _rays(effect: Effect, size: int) -> tuple[np.ndarray, np.ndarray]:
    cam = OrbitCamera.from_spec(effect.spec.camera)
    inv = np.linalg.inv(cam.projection(1.0) @ cam.view())
    c = (np.arange(size) + 0.5) / size * 2 - 1
    x, y = np.meshgrid(c, c)
    far = np.stack([x, y, np.ones_like(x), np.ones_like(x)], -1) @ inv.T
    ro = cam.eye()
    rd = far[..., :3] / far[..., 3:] - ro
    return ro, rd / np.linalg.norm(rd, axis=-1, keepdims=True)


def _chord(points: np.ndarray, spot: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closest approach of the segment point -> spot to the ball's centre, and the cap coordinate
    (eye y = world z at the default gaze) of where it enters and leaves the ball."""
    d = spot - points
    length = np.linalg.norm(d, axis=-1, keepdims=True)
    d = d / length
    b = np.sum(points * d, -1)
    closest = np.sqrt(np.maximum(np.sum(points * points, -1) - b * b, 0))
    half = np.sqrt(np.maximum(radius**2 - closest**2, 0))
    enter, leave = points + (-b - half)[..., None] * d, points + (-b + half)[..., None] * d
    return closest, enter[..., 2] / radius, leave[..., 2] / radius


def test_the_eyeball_casts_where_geometry_predicts(tmp_path: Path, gl_ctx: Any) -> None:
    """Behind the ball its shadow is the disc the caster sphere predicts; the cornea is clear, so
    the iris under it is lit where the light reaches it through the cornea and dark where the
    way to the light leaves through the sclera."""
    probe = _caster_probe(tmp_path / "caster")
    size = 160
    spot = np.array([1.6, 1.2, 4.2])
    values: dict[str, Value] = {"spotPosition": tuple(spot), "spotTarget": (0.0, 0.0, 0.0), "spotAngle": 30.0,
                                "debugView": 6}  # fmt: skip
    img = np.asarray(render_effect(probe, values, (size, size), ctx=gl_ctx).image, np.float64)
    ro, rd = _rays(probe, size)
    b = rd @ ro
    disc = b * b - (ro @ ro - 1.0)
    on_ball = disc > 0
    # the receiver plane, where the eye does not cover it
    t = (RECEIVER_Z - ro[2]) / rd[..., 2]
    plane = ro + t[..., None] * rd
    closest, enter, leave = _chord(plane, spot, BALL_CASTER)
    receiver = ~on_ball & (np.abs(plane[..., :2]).max(-1) < 2.8)
    margin = 0.03  # about 7 shadow-map texels at the ball
    lit = receiver & (closest > BALL_CASTER + margin)
    dark = receiver & (closest < BALL_CASTER - margin) & ((enter < 0.805 - margin) | (leave < 0.805 - margin))
    assert lit.sum() > 500 and dark.sum() > 300
    assert img[..., 0][lit].min() >= 0.999 and img[..., 0][dark].max() <= 0.001
    # the iris: q inside the ball; its way to the spot leaves the ball once. The spot from the side
    # (82 degrees off the gaze, nearly level with the iris): the part of the iris nearest to it sees
    # it through the cornea, the rest through the sclera, which shadows it.
    side = np.array([3.2, 0.3, 0.45])
    img = np.asarray(render_effect(probe, {**values, "spotPosition": tuple(side)}, (size, size), ctx=gl_ctx).image)
    q = _traced_q(ro, rd)
    iris = on_ball & (q[..., 2] > 0.3) & (np.linalg.norm(q[..., :2], axis=-1) < 0.45)  # inside the caster
    _, _, out = _chord(q, side, BALL_CASTER)
    through_cornea, through_sclera = iris & (out > 0.825), iris & (out < 0.785)
    assert through_cornea.sum() > 200 and through_sclera.sum() > 500
    assert img[..., 1][through_cornea].min() >= 0.999 and img[..., 1][through_sclera].max() <= 0.001


def _traced_q(ro: np.ndarray, rd: np.ndarray, threshold: float = 0.805, eta: float = 0.727,
              dome: float = 0.06) -> np.ndarray:  # fmt: skip
    """The traced iris hit in world space, default gaze (as tests/gl/test_iris.py's tracer)."""
    b = rd @ ro
    disc = b * b - (ro @ ro - 1.0)
    p = ro + (-b - np.sqrt(np.clip(disc, 0, None)))[..., None] * rd
    n = p / np.linalg.norm(p, axis=-1, keepdims=True)
    ndi = np.sum(n * rd, -1, keepdims=True)
    k = 1 - eta**2 * (1 - ndi**2)
    t_dir = eta * rd - (eta * ndi + np.sqrt(np.clip(k, 0, None))) * n
    rim = np.sqrt(1 - threshold**2)
    r2 = (rim**2 + dome**2) / (2 * dome)
    centre = np.array([0.0, 0.0, threshold + dome - r2])  # the gaze axis is world +Z
    bb = np.sum(t_dir * (p - centre), -1)
    cc = np.sum((p - centre) ** 2, -1) - r2**2
    return np.asarray(p + (-bb - np.sqrt(np.clip(bb * bb - cc, 0, None)))[..., None] * t_dir)

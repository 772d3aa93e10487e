"""The displacement effect on real GL: trace.glsl against its numpy twin, and the shipped effect.

A probe effect traces one ray per texel of a float target with the shipped trace.glsl (every
ray with the same direction, starts spread over two tiles so the REPEAT wrap is crossed) and
writes the hit and the step count; fxlab.distmap.trace runs the same rays in float64.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.distmap.build import build_volume
from fxlab.distmap.trace import direction_at_angle, trace_brute, trace_distance, trace_offset
from fxlab.effects import Effect, load_effect
from fxlab.params.spec import Value
from fxlab.runtime.executor import Renderer
from fxlab.scene.textures import generate_texture
from tests.helpers import REPO, write_effect

pytestmark = pytest.mark.gl

EFFECT = REPO / "effects" / "displacement"
N = 48  # probe rays per side
PROBE_FRAG = """
#include "trace.glsl"
in vec2 v_uv;
out vec4 fragColor;
uniform sampler3D vol;
uniform vec3 dirTex = vec3(0.0, 0.0, -1.0);
uniform int iterations = 16;
uniform int mode = 0;
uniform int layer = 0;
uniform int layers = 1;
void main() {
    vec3 start = vec3(v_uv * 2.0 - 0.5, 1.0);
    vec4 lay = volumeLayer(vol, layer, layers);
    vec3 offset = traceOffset(vol, dirTex, lay);
    int steps = 0;
    vec3 hit = mode == 0 ? traceDistance(vol, start, offset, iterations, lay, steps)
                         : traceBrute(vol, start, offset, 1024, lay);
    fragColor = vec4(hit, float(steps));
}
"""


def _probe(folder: Path, height: str) -> Effect:
    yaml = f"""
output: out
include_paths: [{os.path.relpath(EFFECT, folder)}]
resources:
  out: {{kind: 2d, format: rgba32f, size: [{N}, {N}]}}
  vol: {{kind: 3d, format: r32f, generator: distmap, wrap: repeat, args: {{height: {height}, depth: 16}}}}
passes:
  - name: trace
    fragment: probe.frag
    reads: {{vol: vol}}
    writes: [out]
"""
    return load_effect(write_effect(folder, {"effect.yaml": yaml, "probe.frag": PROBE_FRAG}))


ROCK = "{generator: rock, args: {size: 64, frequency: 2}}"


@pytest.fixture(scope="module")
def rock(tmp_path_factory: pytest.TempPathFactory, gl_ctx: Any) -> tuple[Renderer, np.ndarray]:
    effect = _probe(tmp_path_factory.mktemp("trace_probe"), ROCK)
    height = generate_texture("rock", {"size": 64, "frequency": 2})[..., 0]
    return Renderer(gl_ctx, effect, (N, N)), build_volume(height, 16, tile=True).astype(np.float64)


def _starts() -> np.ndarray:
    c = (np.arange(N) + 0.5) / N * 2.0 - 0.5
    u, v = np.meshgrid(c, c)
    return np.stack([u, v, np.ones_like(u)], axis=-1)


def _gpu(renderer: Renderer, values: dict[str, Value]) -> np.ndarray:
    result = renderer.render(values, capture=["trace"])
    out = np.asarray(renderer.captured(result, "trace"), dtype=np.float64)
    assert np.isfinite(out).all()
    return out


def test_the_volume_reaches_gl_unchanged(rock: tuple[Renderer, np.ndarray]) -> None:
    renderer, vol = rock
    renderer.render({})
    np.testing.assert_array_equal(renderer.read("vol")[..., 0], vol.astype(np.float32))


@pytest.mark.parametrize("theta", [0.0, 30.0, 60.0, 75.0])
def test_gpu_tracer_matches_the_numpy_tracer_on_r32f(rock: tuple[Renderer, np.ndarray], theta: float) -> None:
    renderer, vol = rock
    dir_tex = direction_at_angle(theta, 200.0, vol.shape)
    gpu = _gpu(renderer, {"dirTex": [float(x) for x in dir_tex], "iterations": 16, "mode": 0})
    starts = _starts()
    hit, steps = trace_distance(vol, starts, trace_offset(vol.shape, np.broadcast_to(dir_tex, starts.shape)), 16)
    texels = np.abs(gpu[..., :2] - hit[..., :2]) * 64
    assert texels.max() <= 0.01, texels.max()
    assert np.abs(gpu[..., 2] - hit[..., 2]).max() * 16 <= 0.01
    assert (gpu[..., 3] == steps).mean() >= 0.98  # the 0.01-voxel threshold may flip on rounding


def test_gpu_brute_force_march_matches_numpy(rock: tuple[Renderer, np.ndarray]) -> None:
    renderer, vol = rock
    dir_tex = direction_at_angle(30.0, 45.0, vol.shape)
    gpu = _gpu(renderer, {"dirTex": [float(x) for x in dir_tex], "mode": 1})
    starts = _starts()
    ref = trace_brute(vol, starts, trace_offset(vol.shape, np.broadcast_to(dir_tex, starts.shape)), 1024)
    err = np.linalg.norm(gpu[..., :2] - ref[..., :2], axis=-1) * 64
    assert (err <= 0.05).mean() >= 0.99


def test_tracer_agrees_with_brute_force_at_30_degrees_on_gpu(rock: tuple[Renderer, np.ndarray]) -> None:
    renderer, vol = rock
    dir_tex = [float(x) for x in direction_at_angle(30.0, 110.0, vol.shape)]
    traced = _gpu(renderer, {"dirTex": dir_tex, "mode": 0, "iterations": 16})
    brute = _gpu(renderer, {"dirTex": dir_tex, "mode": 1})
    err = np.linalg.norm(traced[..., :2] - brute[..., :2], axis=-1) * 64
    assert (err <= 1.0).mean() >= 0.99


def test_gpu_flat_plane_converges_to_the_analytic_hit(tmp_path: Path, gl_ctx: Any) -> None:
    effect = _probe(tmp_path, "{generator: constant, args: {color: [0.4], size: 32}}")
    renderer = Renderer(gl_ctx, effect, (N, N))
    w0 = (np.ceil(0.4 * 16) - 0.5) / 16
    starts = _starts()
    for theta in (0.0, 30.0, 60.0):
        dir_tex = direction_at_angle(theta, 30.0, (16, 32, 32))
        gpu = _gpu(renderer, {"dirTex": [float(x) for x in dir_tex], "iterations": 16})
        offset = trace_offset((16, 32, 32), dir_tex[None, None])
        analytic = starts[..., :2] + offset[..., :2] * ((1.0 - w0) / -offset[..., 2:3])
        assert np.abs(gpu[..., :2] - analytic).max() <= 1e-4, theta
        assert np.abs(gpu[..., 2] - w0).max() <= 1e-4


def test_a_stacked_layer_traces_like_its_own_volume(tmp_path: Path, gl_ctx: Any) -> None:
    effect = _probe(tmp_path, "[{generator: rivets, args: {size: 64}}, " + ROCK + "]")
    renderer = Renderer(gl_ctx, effect, (N, N))
    renderer.render({})
    stacked = renderer.read("vol")[..., 0].astype(np.float64)
    height = generate_texture("rock", {"size": 64, "frequency": 2})[..., 0]
    single = build_volume(height, 16, tile=True).astype(np.float64)
    np.testing.assert_array_equal(stacked[16:], single)
    dir_tex = direction_at_angle(50.0, 80.0, single.shape)
    gpu = _gpu(renderer, {"dirTex": [float(x) for x in dir_tex], "layer": 1, "layers": 2})
    starts = _starts()
    offset = trace_offset(single.shape, np.broadcast_to(dir_tex, starts.shape))
    hit, _ = trace_distance(single, starts, offset, 16)
    assert np.abs(gpu[..., :2] - hit[..., :2]).max() * 64 <= 0.01  # never blends into the rivets below
    twin, _ = trace_distance(stacked, starts, trace_offset(stacked.shape, np.broadcast_to(dir_tex, starts.shape), 2),
                             16, layer=1, layers=2)  # fmt: skip
    np.testing.assert_allclose(twin, hit, atol=1e-9)


def test_rays_one_tile_apart_hit_one_tile_apart(rock: tuple[Renderer, np.ndarray]) -> None:
    renderer, vol = rock
    gpu = _gpu(renderer, {"dirTex": [float(x) for x in direction_at_angle(45.0, 10.0, vol.shape)]})
    half = N // 2  # starts span two tiles: column j and j + N/2 are one tile apart
    np.testing.assert_allclose(gpu[:, half:, 0] - gpu[:, :half, 0], 1.0, atol=1e-5)
    np.testing.assert_allclose(gpu[:, half:, 1:3], gpu[:, :half, 1:3], atol=1e-5)


# -- the shipped effect ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def shipped(gl_ctx: Any) -> Renderer:
    return Renderer(gl_ctx, load_effect(EFFECT), (64, 64))


def _image(renderer: Renderer, values: dict[str, Value]) -> np.ndarray:
    renderer.render(values)
    return np.asarray(renderer.output_image(), dtype=np.int16)


# For each parameter: a changed value, and the settings under which it is in use.
MOVES: dict[str, tuple[Value, dict[str, Value]]] = {
    "method": (1, {}),
    "iterations": (4, {"viewAngle": 70.0}),
    "bumpDepth": (0.12, {}),
    "parallaxScale": (0.09, {"method": 1}),
    "parallaxBias": (-0.045, {"method": 1}),
    "offsetLimiting": (False, {"method": 1, "viewAngle": 70.0}),
    "bruteSteps": (64, {"method": 3, "viewAngle": 60.0}),
    "heightField": (2, {}),
    "tiling": (3.0, {}),
    "normalStrength": (2.5, {}),
    "tint": ([0.4, 0.8, 1.0], {}),
    "lightDirection": ([0.6, 0.3, 0.5], {}),
    "lightColor": ([0.3, 0.5, 1.0], {}),
    "ambient": (0.6, {}),
    "specStrength": (1.5, {}),
    "specExponent": (4.0, {}),
    "selfShadow": (False, {}),
    "shadowBias": (3.0, {}),
    "shadowSoftness": (5.0, {}),
    "debugView": (1, {}),
    "diffScale": (0.25, {"debugView": 3, "viewAngle": 75.0, "iterations": 8}),
    "viewAngle": (10.0, {}),
    "showWall": (True, {"viewAngle": 78.0}),
}


def test_every_parameter_is_listed_here(shipped: Renderer) -> None:
    names = {p.name for p in shipped.effect.params if not p.glsl.is_sampler}
    assert names == set(MOVES)


@pytest.mark.parametrize("name", sorted(MOVES))
def test_every_parameter_moves_the_image(shipped: Renderer, name: str) -> None:
    value, context = MOVES[name]
    base = _image(shipped, context)
    moved = _image(shipped, {**context, name: value})
    assert np.abs(base - moved).max() > 0, name


def test_difference_view_is_zero_for_the_brute_force_method_and_not_at_grazing(shipped: Renderer) -> None:
    zero = _image(shipped, {"method": 3, "debugView": 3, "viewAngle": 60.0})
    covered = zero[..., 2] > 60  # falseColor(0) is (0, 0, 0.5); the background is grey
    assert covered.mean() > 0.5
    assert np.all(zero[covered][:, :2] == 0)
    grazing = _image(shipped, {"method": 0, "iterations": 8, "debugView": 3, "viewAngle": 78.0})
    assert np.any(grazing[..., 0] > 128), "8 iterations at 78 degrees leave rays short of the surface"


def test_steps_to_converge_grow_with_the_angle(rock: tuple[Renderer, np.ndarray]) -> None:
    renderer, vol = rock
    means = [_gpu(renderer, {"dirTex": [float(x) for x in direction_at_angle(t, 0.0, vol.shape)],
                             "iterations": 64})[..., 3].mean() for t in (30.0, 60.0, 75.0, 85.0)]  # fmt: skip
    # (Near 0 degrees the count depends on the slopes more than on the angle.)
    assert means[0] < means[1] < means[2] < means[3]


def test_steps_view_shows_more_rays_running_out_at_grazing(shipped: Renderer) -> None:
    def ran_out(angle: float) -> float:
        img = _image(shipped, {"debugView": 1, "viewAngle": angle, "iterations": 16})
        return float(np.all(img[..., :3] == (128, 0, 0), axis=-1).mean())  # falseColor(1): steps == iterations

    head_on, grazing = ran_out(0.0), ran_out(78.0)
    assert grazing > 2 * head_on, (head_on, grazing)  # head on, only rays along brick walls crawl


def test_an_edited_heightmap_rebuilds_the_volume_on_reload(tmp_path: Path, gl_ctx: Any) -> None:
    from fxlab.live.deps import Role, effect_dependencies
    from fxlab.live.policy import plan_reload
    from fxlab.live.watcher import FileChange

    np.save(tmp_path / "h.npy", np.full((16, 16), 0.25, np.float32))
    effect = _probe(tmp_path, "h.npy")
    deps = effect_dependencies(effect)
    heightmap = (tmp_path / "h.npy").resolve()
    assert Role.TEXTURE in deps.roles_of(heightmap)
    renderer = Renderer(gl_ctx, effect, (N, N))
    before = _gpu(renderer, {})
    np.save(tmp_path / "h.npy", np.full((16, 16), 0.75, np.float32))
    plan = plan_reload([FileChange(heightmap, "new", 0.0)], deps)
    assert plan.textures == [heightmap]
    assert renderer.reload(effect) == []
    after = _gpu(renderer, {})
    assert np.abs(before[..., 2] - (3.5 / 16)).max() < 1e-4  # flat plane at w0 = (ceil(h*D) - 0.5) / D
    assert np.abs(after[..., 2] - (11.5 / 16)).max() < 1e-4
    assert len(list((tmp_path / ".fxlab-cache").glob("distmap-*.npy"))) == 2


def test_benchmark_tool_reports_every_case_and_the_talks_figures() -> None:
    import json
    import subprocess
    import sys

    command = [sys.executable, str(REPO / "tools" / "bench_displacement.py"), "--size", "48x32", "--frames", "1",
               "--json"]  # fmt: skip
    out = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=REPO)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["coverage"] == 1.0, "the surface must cover the screen for Mpixel/s to mean anything"
    cases = [r["case"] for r in report["rows"]]
    assert len(cases) == 7 and cases[-1].startswith("bare 16-step")
    assert all(r["pass_ms"] > 0 and r["mpixel_s"] > 0 for r in report["rows"])
    assert report["talk"] == {"GeForce 6800 GT": 90.0, "GeForce 7800 GTX": 180.0}

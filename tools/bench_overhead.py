"""Executor overhead: the same four passes through fxlab's Renderer and as hand-written moderngl code.

    .venv/bin/python tools/bench_overhead.py [--size 512x512] [--frames 40] [--json] [--calls]

The effect (a thickness pass over a UV sphere with additive blending into r16f, an 11-tap blur
in two r32f passes, a composite into rgba8) is written to a temporary folder and rendered by
fxlab; the hand-written path compiles the very same GLSL, allocates the same textures and sets
the same state with plain moderngl calls, setting uniforms that do not change once (the leanest
code one would write by hand). Both run in one process on one
context, interleaved frame by frame (alternating which goes first), each frame finished with
glFinish, so that both see the same machine state. The ratio is the median over frame pairs of
fxlab's time over the hand-written time next to it (the ratio of the medians is printed too);
the CPU figures are the time until each path's frame function returns (submission, before the
GPU finishes). The two images are compared, so the paths are known to do the same work.

`--calls` counts instead of timing: the function calls (Python and C, as cProfile sees them)
per frame of each path at 16x16, a figure that does not move with the machine's load.

This script is the one place outside fxlab/gl that uses moderngl directly: that is its point.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

from fxlab.effects import BUILTIN_SHADERS, load_effect
from fxlab.runtime.executor import Renderer
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.render import shared_context
from fxlab.scene.camera import OrbitCamera
from fxlab.scene.primitives import generate

EFFECT = """
name: overhead
camera: {type: orthographic, extent: [-1.5, 1.5, -1.5, 1.5], distance: 3, yaw: 20, pitch: 10, near: 0.5, far: 6}
meshes:
  ball: {generator: sphere, segments: [48, 32], radius: 1.0}
resources:
  thick:  {format: r16f}
  blur_x: {format: r32f}
  blur_y: {format: r32f}
passes:
  - {name: thickness, vertex: fxlab/mesh.vert, fragment: thickness.frag, draw: {mesh: ball}, writes: [thick],
     blend: add, cull: none}
  - {name: blur_h, fragment: blur.frag, defines: {AXIS: 0}, reads: {u_src: thick}, writes: [blur_x]}
  - {name: blur_v, fragment: blur.frag, defines: {AXIS: 1}, reads: {u_src: blur_x}, writes: [blur_y]}
  - {name: composite, fragment: composite.frag, reads: {u_blur: blur_y}, writes: [output]}
"""
THICKNESS = """
in vec3 v_worldPos;
out vec4 fragColor;
uniform mat4 u_view;
uniform float refDepth = 3.0;
void main() {
    float d = -(u_view * vec4(v_worldPos, 1.0)).z - refDepth;
    fragColor = vec4(gl_FrontFacing ? -d : d, 0.0, 0.0, 1.0);
}
"""
BLUR = """
out vec4 fragColor;
uniform sampler2D u_src;
uniform float weights[11] = float[11](0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(u_src, 0) - 1;
    ivec2 step = AXIS == 0 ? ivec2(1, 0) : ivec2(0, 1);
    float sum = 0.0;
    for (int k = 0; k < 11; ++k) {
        sum += weights[k] * texelFetch(u_src, clamp(p + (k - 5) * step, ivec2(0), last), 0).r;
    }
    fragColor = vec4(sum, 0.0, 0.0, 1.0);
}
"""
COMPOSITE = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_blur;
uniform float gain = 0.5;
uniform vec3 thin = vec3(1.0, 0.75, 0.55);
uniform vec3 thick = vec3(0.45, 0.03, 0.02);
void main() {
    float t = clamp(texture(u_blur, v_uv).r * gain, 0.0, 1.0);
    fragColor = vec4(mix(thin, thick, t), 1.0);
}
"""
FILES = {"thickness.frag": THICKNESS, "blur.frag": BLUR, "composite.frag": COMPOSITE}
HEADER = "#version 330 core\n"


class HandWritten:
    """The four passes written directly against moderngl, the way one would without fxlab."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], weights: np.ndarray) -> None:
        self.ctx = ctx
        self.size = size
        self.camera = OrbitCamera(type="orthographic", extent=(-1.5, 1.5, -1.5, 1.5), distance=3, yaw=20,
                                  pitch=10, near=0.5, far=6)  # fmt: skip
        fullscreen = HEADER + (BUILTIN_SHADERS / "fullscreen.vert").read_text()
        mesh_vert = HEADER + (BUILTIN_SHADERS / "mesh.vert").read_text()
        self.p_thick = ctx.program(vertex_shader=mesh_vert, fragment_shader=HEADER + THICKNESS)
        self.p_blur_h = ctx.program(vertex_shader=fullscreen, fragment_shader=HEADER + "#define AXIS 0\n" + BLUR)
        self.p_blur_v = ctx.program(vertex_shader=fullscreen, fragment_shader=HEADER + "#define AXIS 1\n" + BLUR)
        self.p_comp = ctx.program(vertex_shader=fullscreen, fragment_shader=HEADER + COMPOSITE)
        mesh = generate("sphere", {"segments": [48, 32], "radius": 1.0})
        self.vbo = ctx.buffer(np.ascontiguousarray(mesh.interleaved(), dtype=np.float32).tobytes())
        self.ibo = ctx.buffer(np.ascontiguousarray(mesh.indices, dtype=np.uint32).tobytes())
        layout = (("a_position", 3), ("a_normal", 3), ("a_uv", 2), ("a_tangent", 4))  # MeshData.interleaved()
        used = [name for name, _ in layout if name in self.p_thick]
        fmt = " ".join(f"{n}f" if name in used else f"{4 * n}x" for name, n in layout)
        self.vao_thick = ctx.vertex_array(self.p_thick, [(self.vbo, fmt, *used)], index_buffer=self.ibo,
                                          index_element_size=4)  # fmt: skip
        self.vao_h = ctx.vertex_array(self.p_blur_h, [])
        self.vao_v = ctx.vertex_array(self.p_blur_v, [])
        self.vao_c = ctx.vertex_array(self.p_comp, [])
        self.t_thick = ctx.texture(size, 1, dtype="f2")
        self.t_bx = ctx.texture(size, 1, dtype="f4")
        self.t_by = ctx.texture(size, 1, dtype="f4")
        self.t_out = ctx.texture(size, 4, dtype="f1")
        for t in (self.t_thick, self.t_bx, self.t_by, self.t_out):  # fxlab's defaults: linear, clamp
            t.filter = (moderngl.LINEAR, moderngl.LINEAR)
            t.repeat_x = t.repeat_y = False
        self.f_thick, self.f_bx, self.f_by, self.f_out = (
            ctx.framebuffer([t]) for t in (self.t_thick, self.t_bx, self.t_by, self.t_out))
        w = weights.astype(np.float32).tobytes()
        for p in (self.p_blur_h, self.p_blur_v):
            p["weights"].write(w)
            p["u_src"].value = 0
        self.p_comp["u_blur"].value = 0
        self.p_thick["u_model"].write(np.eye(4, dtype=np.float32).tobytes())
        if "u_normalMatrix" in self.p_thick:  # optimised away when no output uses the normal
            self.p_thick["u_normalMatrix"].write(np.eye(3, dtype=np.float32).tobytes())

        # The camera does not move: set its matrices once, as the leanest hand-written code would.
        view = self.camera.view()
        proj = self.camera.projection(self.size[0] / self.size[1])
        self.p_thick["u_view"].write(np.ascontiguousarray(view.T, dtype=np.float32).tobytes())
        self.p_thick["u_viewProjection"].write(np.ascontiguousarray((proj @ view).T, dtype=np.float32).tobytes())

    def frame(self) -> None:
        ctx = self.ctx
        self.f_thick.use()
        self.f_thick.clear(0.0, 0.0, 0.0, 0.0)
        ctx.enable_only(moderngl.BLEND)
        ctx.blend_func = (moderngl.ONE, moderngl.ONE)
        ctx.blend_equation = moderngl.FUNC_ADD
        self.vao_thick.render()
        ctx.enable_only(moderngl.NOTHING)
        for fbo, tex, vao in ((self.f_bx, self.t_thick, self.vao_h), (self.f_by, self.t_bx, self.vao_v),
                              (self.f_out, self.t_by, self.vao_c)):  # fmt: skip
            fbo.use()
            fbo.clear(0.0, 0.0, 0.0, 0.0)
            tex.use(0)
            vao.render(vertices=3)

    def image(self) -> np.ndarray:
        return np.frombuffer(self.t_out.read(), dtype=np.uint8).reshape(self.size[1], self.size[0], 4)

    def release(self) -> None:
        for obj in (self.vao_thick, self.vao_h, self.vao_v, self.vao_c, self.vbo, self.ibo, self.f_thick, self.f_bx,
                    self.f_by, self.f_out, self.t_thick, self.t_bx, self.t_by, self.t_out, self.p_thick,
                    self.p_blur_h, self.p_blur_v, self.p_comp):  # fmt: skip
            obj.release()


def _setup(size: tuple[int, int]) -> tuple[Any, Renderer, HandWritten, dict[str, Any]]:
    ctx = shared_context()
    folder = Path(tempfile.mkdtemp(prefix="fxlab-overhead-"))
    (folder / "effect.yaml").write_text(EFFECT)
    for name, text in FILES.items():
        (folder / name).write_text(text)
    k = np.arange(11) - 5
    weights = np.exp(-(k**2) / (2 * 2.5**2))
    weights /= weights.sum()
    values = {"weights": tuple(weights.tolist())}
    return ctx, Renderer(ctx, load_effect(folder), size), HandWritten(ctx, size, weights), values


def count_calls(size: tuple[int, int] = (16, 16), frames: int = 50, warmup: int = 5) -> dict[str, float]:
    """Function calls per frame of each path (cProfile's count, Python and C), after `warmup` frames."""
    ctx, fx, hand, values = _setup(size)
    paths = {"fxlab": lambda n: fx.render(values, FrameInputs(frame=n)), "hand": lambda n: hand.frame()}
    try:
        for n in range(warmup):
            for run in paths.values():
                run(n)
        counts = {}
        for name, run in paths.items():
            profile = cProfile.Profile()
            profile.enable()
            for n in range(warmup, warmup + frames):
                run(n)
            profile.disable()
            total = sum(row[1] for row in pstats.Stats(profile).stats.values())  # type: ignore[attr-defined]
            counts[name] = total / frames - 1  # less the lambda
        return counts
    finally:
        ctx.finish()
        fx.release()
        hand.release()


def measure(size: tuple[int, int], frames: int, warmup: int = 3) -> dict[str, Any]:
    ctx, fx, hand, values = _setup(size)
    times: dict[str, list[float]] = {"fxlab": [], "hand": [], "fxlab_cpu": [], "hand_cpu": []}
    try:

        def one(which: str, n: int) -> None:
            t0 = time.perf_counter()
            if which == "fxlab":
                fx.render(values, FrameInputs(frame=n))
            else:
                hand.frame()
            t1 = time.perf_counter()
            ctx.finish()
            t2 = time.perf_counter()
            if n >= warmup:
                times[which].append((t2 - t0) * 1000.0)
                times[f"{which}_cpu"].append((t1 - t0) * 1000.0)

        ctx.finish()
        for n in range(warmup + frames):
            order = ("fxlab", "hand") if n % 2 == 0 else ("hand", "fxlab")
            for which in order:
                one(which, n)
        diff = int(np.abs(fx.output_image().astype(int) - hand.image().astype(int)).max())
    finally:
        fx.release()
        hand.release()
    med = {k: statistics.median(v) for k, v in times.items()}
    # Each fxlab frame is paired with the hand-written frame next to it in time, so load from other
    # processes (a shared machine) mostly cancels in the pair's ratio; the median pair is reported.
    ratio = statistics.median(a / b for a, b in zip(times["fxlab"], times["hand"], strict=True))
    return {
        "size": list(size), "frames": frames, "warmup": warmup,
        "renderer": ctx.info["GL_RENDERER"],
        "fxlab_ms": med["fxlab"], "hand_ms": med["hand"], "ratio": ratio,
        "overhead_percent": (ratio - 1.0) * 100.0,
        "ratio_of_medians": med["fxlab"] / med["hand"],
        "fxlab_cpu_ms": med["fxlab_cpu"], "hand_cpu_ms": med["hand_cpu"],
        "cpu_overhead_ms": med["fxlab_cpu"] - med["hand_cpu"],
        "image_max_difference": diff,
        "method": "wall time per frame, glFinish after each; fxlab and hand-written frames interleaved and "
                  "paired; ratio = median of the per-pair ratios",
    }  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", default="512x512", help="WxH (default 512x512)")
    ap.add_argument("--frames", type=int, default=40)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--calls", action="store_true", help="count function calls per frame at 16x16 instead of timing")
    args = ap.parse_args(argv)
    if args.calls:
        counts = count_calls()
        print(json.dumps(counts) if args.json else
              f"calls per frame at 16x16: fxlab {counts['fxlab']:.0f}, hand-written {counts['hand']:.0f}")
        return 0
    w, _, h = args.size.partition("x")
    r = measure((int(w), int(h or w)), max(1, args.frames))
    fixed = measure((16, 16), max(1, args.frames))  # almost no pixels: what is left is per-frame CPU cost
    r["fixed_cost_ms"] = fixed["fxlab_ms"] - fixed["hand_ms"]
    r["fixed_cost_sizes"] = "16x16"
    if args.json:
        print(json.dumps(r, indent=2))
    else:
        print(f"executor overhead at {r['size'][0]}x{r['size'][1]}, {r['frames']} frames each, on {r['renderer']}")
        print(f"  fxlab Renderer : {r['fxlab_ms']:8.3f} ms/frame  (cpu until return {r['fxlab_cpu_ms']:.3f} ms)")
        print(f"  hand-written   : {r['hand_ms']:8.3f} ms/frame  (cpu until return {r['hand_cpu_ms']:.3f} ms)")
        print(f"  ratio {r['ratio']:.4f} = {r['overhead_percent']:+.2f}% overhead (target < 5%; "
              f"ratio of the medians {r['ratio_of_medians']:.4f})")
        print(f"  fixed cost per frame (same passes at 16x16): {r['fixed_cost_ms']:+.3f} ms "
              f"({fixed['fxlab_ms']:.3f} vs {fixed['hand_ms']:.3f} ms)")
        print(f"  images differ by at most {r['image_max_difference']} (of 255)")
        print(f"  [{r['method']}]")
    return 0 if r["image_max_difference"] <= 1 else 1


if __name__ == "__main__":
    sys.exit(main())

"""The eye's benchmark next to the talk's figure (TECHNIQUES §3: full-screen eye at 1280x1024,
17 fps on a GeForce 7800 GTX, 8.5 fps on a 6800 GT).

    .venv/bin/python tools/bench_eye.py                  # both framings at 1280x1024, plus the floor
    .venv/bin/python tools/bench_eye.py --effect /tmp/old/iris --effect iris --rounds 3
    .venv/bin/python tools/bench_eye.py --frames 10 --json

Two framings: "full-screen", the camera close enough (distance 2.4) that the traced eyeball
covers every pixel, face off, as in the talk's figure; and "in the face", the effect's own camera
and defaults. Every pass runs, the 1024x1024 shadow map included; per-pass figures are
`fxlab bench`'s. On a machine shared with other work, wall times swing with the load, so each
figure is the median over `--rounds` rounds that take the effects in turn (compare effects
side by side in one run), and the CPU time of the process per frame (all of the software
rasterizer's threads) is given too: it counts the work, whatever else runs. Per pass, the wall
time and the process CPU time between the glFinish fences around it. `LP_NUM_THREADS=1` (one
rasterizer thread) makes the CPU figures steadier still on a loaded machine.

"floor" is a full-screen pass over the same eyeball mesh doing only the sphere intersection and
one environment-cube fetch, written to the same two targets (RGBA16F + RGBA8): what any eye costs
on this renderer before it is shaded.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fxlab.effects import Effect, load_effect  # noqa: E402
from fxlab.gl.context import finish  # noqa: E402
from fxlab.runtime.bench import bench_effect  # noqa: E402
from fxlab.runtime.executor import Renderer  # noqa: E402
from fxlab.runtime.frame import FrameInputs  # noqa: E402
from fxlab.runtime.render import shared_context  # noqa: E402

TALK = {"GeForce 7800 GTX": 17.0, "GeForce 6800 GT": 8.5}
FULL_SCREEN_DISTANCE = 2.4

FLOOR_YAML = """\
name: eye_floor
camera: {type: perspective, fov: 30, distance: 2.4, yaw: 0, pitch: 0, near: 0.5, far: 20}
meshes:
  eyeball: {generator: sphere, segments: [50, 50], radius: 1.004}
resources:
  hdr: {kind: 2d, format: rgba16f}
  depth: {kind: depth}
  env: {kind: cube, format: rgba16f, generator: env_studio, mipmaps: true, args: {size: 64}}
passes:
  - name: eye
    vertex: floor.vert
    fragment: floor.frag
    draw: {meshes: [eyeball]}
    reads: {envMap: env}
    writes: {color: [hdr, output], depth: depth}
    clear: {color: [0, 0, 0, 1], depth: 1.0}
    cull: back
"""
FLOOR_VERT = """\
in vec3 a_position;
uniform mat4 u_viewProjection;
out vec3 v_worldPos;
void main() {
    v_worldPos = a_position;
    gl_Position = u_viewProjection * vec4(a_position, 1.0);
}
"""
FLOOR_FRAG = """\
in vec3 v_worldPos;
layout(location = 0) out vec4 fragColor;
layout(location = 1) out vec4 displayColor;
uniform vec3 u_cameraPosition;
uniform samplerCube envMap;
void main() {
    vec3 ro = u_cameraPosition;
    vec3 rd = normalize(v_worldPos - ro);
    float b = dot(ro, rd);
    float disc = b * b - (dot(ro, ro) - 1.0);
    if (disc < 0.0) discard;
    vec3 n = ro + (-b - sqrt(disc)) * rd;
    fragColor = texture(envMap, reflect(rd, n));
    displayColor = fragColor;
}
"""


def _floor_effect(folder: Path) -> Effect:
    for name, text in (("effect.yaml", FLOOR_YAML), ("floor.vert", FLOOR_VERT), ("floor.frag", FLOOR_FRAG)):
        (folder / name).write_text(text)
    return load_effect(folder)


def _framed(effect: Effect, distance: float | None) -> Effect:
    if distance is not None:
        camera = dataclasses.replace(effect.spec.camera, distance=distance)
        effect.spec = dataclasses.replace(effect.spec, camera=camera)
    return effect


def _cpu_ms(ctx: Any, effect: Effect, values: dict[str, Any], size: tuple[int, int], frames: int) -> float:
    """Process CPU milliseconds per finished frame (every thread of the software rasterizer)."""
    renderer = Renderer(ctx, effect, size)
    try:
        renderer.render(values, FrameInputs(frame=0, time=0.0))
        finish(ctx)
        start = time.process_time()
        for n in range(frames):
            renderer.render(values, FrameInputs(frame=n + 1, time=(n + 1) / 60.0))
            finish(ctx)
        return (time.process_time() - start) / frames * 1000.0
    finally:
        renderer.release()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="1280x1024")
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--warmup", type=int, default=1)
    ap.add_argument("--rounds", type=int, default=2, help="rounds over all effects; figures are medians")
    ap.add_argument("--effect", action="append", help="effect name or folder (repeatable; default: iris)")
    ap.add_argument("--no-floor", action="store_true", help="skip the floor pass")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.lower().split("x"))
    ctx = shared_context()
    refs = args.effect or ["iris"]
    cases: list[tuple[str, str, float | None, dict[str, Any]]] = []
    for ref in refs:
        cases.append((ref, "full-screen", FULL_SCREEN_DISTANCE, {"showFace": False}))
        cases.append((ref, "in the face", None, {}))
    with tempfile.TemporaryDirectory() as tmp:
        if not args.no_floor:
            cases.append((tmp, "floor", None, {}))
            _floor_effect(Path(tmp))
        passes: dict[tuple[str, str], dict[str, list[float]]] = {}
        pass_cpu: dict[tuple[str, str], dict[str, list[float]]] = {}
        frame_ms: dict[tuple[str, str], list[float]] = {}
        cpu: dict[tuple[str, str], list[float]] = {}
        for _ in range(args.rounds):
            for ref, framing, distance, values in cases:
                key = (ref, framing)
                report = bench_effect(ctx, _framed(load_effect(ref), distance), values, (w, h), args.frames,
                                      args.warmup)  # fmt: skip
                for p in report.passes:
                    passes.setdefault(key, {}).setdefault(p.name, []).append(p.gpu_ms)
                    pass_cpu.setdefault(key, {}).setdefault(p.name, []).append(p.process_ms)
                frame_ms.setdefault(key, []).append(report.frame_ms)
                cpu.setdefault(key, []).append(_cpu_ms(ctx, _framed(load_effect(ref), distance), values, (w, h),
                                                       args.frames))  # fmt: skip
    results = []
    for ref, framing, _, _ in cases:
        key = (ref, framing)
        frame = statistics.median(frame_ms[key])
        results.append({"effect": "floor" if framing == "floor" else ref, "framing": framing,
                        "passes_ms": {n: statistics.median(v) for n, v in passes[key].items()},
                        "passes_cpu_ms": {n: statistics.median(v) for n, v in pass_cpu[key].items()},
                        "frame_ms": frame, "fps": 1000.0 / frame if frame > 0 else 0.0,
                        "cpu_ms_per_frame": statistics.median(cpu[key])})  # fmt: skip
    if args.json:
        print(json.dumps({"size": [w, h], "rounds": args.rounds, "frames": args.frames, "talk_fps": TALK,
                          "runs": results}, indent=2))  # fmt: skip
        return 0
    print(f"{w}x{h}, median of {args.rounds} rounds x {args.frames} frames; per pass: wall ms / CPU ms "
          "(glFinish around it)")  # fmt: skip
    for r in results:
        per_pass = ", ".join(f"{n} {ms:.1f}/{r['passes_cpu_ms'][n]:.1f}" for n, ms in r["passes_ms"].items())
        print(f"{r['effect']} [{r['framing']}]: frame {r['frame_ms']:.1f} ms = {r['fps']:.2f} fps, "
              f"CPU {r['cpu_ms_per_frame']:.1f} ms/frame; {per_pass}")  # fmt: skip
    talk = ", ".join(f"{fps:g} fps on a {gpu}" for gpu, fps in TALK.items())
    print(f"talk (full-screen eye, {w}x{h}): {talk}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

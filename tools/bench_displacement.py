"""Displacement throughput: Mpixel/s of the distance-map pass next to the talk's figures.

    .venv/bin/python tools/bench_displacement.py [--size 1280x720] [--frames 10] [--json]

Renders effects/displacement with the panel covering the whole screen (view angle 30°,
bricks, R8 volume 256x256x16, 16 iterations) and times its one pass with fxlab's bench
(GPU timer queries on real GPUs; on llvmpipe the wall time between glFinish before and after
the pass, TECHNIQUES §0.1). Every method of the switch is timed, plus the self-shadowed
variant, and a bare march: a fullscreen pass that does nothing but 16 dependent fetches from
the same R8 volume, the floor any 16-step tracer on this machine stands on. Mpixel/s counts
the pixels the surface covers (all of them here) over the pass's median time.

The talk: 90 Mpixel/s on a GeForce 6800 GT, 180 Mpixel/s on a 7800 GTX (16 steps, R8 volume).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from fxlab.effects import load_effect
from fxlab.gl.context import renderer_info
from fxlab.params.spec import Value
from fxlab.runtime.bench import bench_effect
from fxlab.runtime.executor import Renderer
from fxlab.runtime.render import shared_context

REPO_ROOT = Path(__file__).resolve().parent.parent

EFFECT = REPO_ROOT / "effects" / "displacement"
TALK = {"GeForce 6800 GT": 90.0, "GeForce 7800 GTX": 180.0}
BASE: dict[str, Value] = {"heightField": 0, "viewAngle": 30.0, "iterations": 16, "selfShadow": False,
                          "debugView": 0, "method": 0}  # fmt: skip
CASES: list[tuple[str, dict[str, Value]]] = [
    ("distance map, 16 iterations", {}),
    ("distance map, 16 iterations + self-shadow trace", {"selfShadow": True}),
    ("distance map, 8 iterations", {"iterations": 8}),
    ("parallax, offset limiting", {"method": 1}),
    ("normal mapping", {"method": 2}),
    ("brute-force march, 1024 steps", {"method": 3}),
]

BARE_FRAG = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler3D vol;
void main() {
    vec3 offset = normalize(vec3(0.3, 0.2, -1.0)) * vec3(16.0 / 256.0, 16.0 / 256.0, 1.0);
    vec3 tc = vec3(v_uv * 6.0, 1.0);
    for (int i = 0; i < 16; ++i) tc += texture(vol, tc).r * offset;
    fragColor = vec4(tc, 1.0);
}
"""


def _bare_effect(folder: Path) -> Path:
    (folder / "bare.frag").write_text(BARE_FRAG)
    (folder / "effect.yaml").write_text("""
name: bare_march
resources:
  vol: {kind: 3d, format: r8, wrap: repeat, generator: distmap,
         args: {height: {generator: bricks, args: {size: 256}}, depth: 16}}
passes:
  - {name: march, fragment: bare.frag, reads: {vol: vol}, writes: [output]}
""")
    return folder


def coverage(ctx: Any, values: dict[str, Value], size: tuple[int, int]) -> float:
    """Share of the screen the panel covers (pixels that are not the clear colour)."""
    renderer = Renderer(ctx, load_effect(EFFECT), size)
    try:
        renderer.render(values)
        img = renderer.output_image()[..., :3].astype(np.int16)
    finally:
        renderer.release()
    clear = np.array([23, 23, 26])  # 0.09, 0.09, 0.1
    return float(np.any(np.abs(img - clear) > 1, axis=-1).mean())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, _, h = args.size.partition("x")
    size = (int(w), int(h))
    ctx = shared_context()
    effect = load_effect(EFFECT)
    cover = coverage(ctx, BASE, size)
    pixels = size[0] * size[1]
    rows: list[dict[str, Any]] = []
    for label, extra in CASES:
        rep = bench_effect(ctx, effect, {**BASE, **extra}, size, frames=args.frames)
        ms = rep.passes[0].gpu_ms
        rows.append({"case": label, "pass_ms": ms, "mpixel_s": pixels * cover / ms / 1e3, "method": rep.method,
                     "frame_ms": rep.frame_ms})  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        bare = load_effect(_bare_effect(Path(tmp)))
        rep = bench_effect(ctx, bare, None, size, frames=args.frames)
        ms = rep.passes[0].gpu_ms
        rows.append({"case": "bare 16-step R8 3D-texture march (fullscreen)", "pass_ms": ms,
                     "mpixel_s": pixels / ms / 1e3, "method": rep.method, "frame_ms": rep.frame_ms})  # fmt: skip
    info = renderer_info(ctx).as_dict()
    if args.json:
        print(json.dumps({"size": size, "coverage": cover, "renderer": info, "rows": rows, "talk": TALK}, indent=2))
        return 0
    print(f"renderer: {info.get('renderer')} ({info.get('version')}); {size[0]}x{size[1]}, "
          f"surface covers {100 * cover:.1f}% of the screen; {args.frames} frames, median")  # fmt: skip
    print(f"{'case':52s} {'pass ms':>9s} {'Mpixel/s':>9s}  method")
    for r in rows:
        print(f"{r['case']:52s} {r['pass_ms']:9.2f} {r['mpixel_s']:9.1f}  {r['method']}")
    for gpu, figure in TALK.items():
        print(f"{'talk: ' + gpu + ' (16 steps, R8)':52s} {'':9s} {figure:9.1f}  [talk]")
    return 0


if __name__ == "__main__":
    sys.exit(main())

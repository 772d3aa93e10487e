"""Cost of the two-layer depth of field against the same scene drawn as one sharp pass.

    .venv/bin/python tools/bench_dof.py [--size 1280x720] [--frames 8] [--preset NAME] [--json]

The focus effect keeps its `scene` pass (the host pass the chain re-renders) in the plan, so
one profiled frame times the sharp pass and every pass of the chain side by side. Three
figures, next to the talk's (about 1.1x fragments, 1.3x vertices):

- scene fragments: pixels the scene shader leaves visible in each layer (depth < 1 read back
  after the layer's pass), far layer + near layer over the sharp pass; overdraw not counted;
- all fragments: the same plus every full-screen pass at its target size;
- time: per-pass wall time (`finish` method on software GL, timer queries on a GPU), the
  chain's passes over the sharp pass; and vertices: scene draws per frame (each draws every mesh).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from pathlib import Path
from typing import Any

os.environ.setdefault("EGL_PLATFORM", "surfaceless")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from fxlab.app.opening import load_values  # noqa: E402
from fxlab.app.usage import parse_size  # noqa: E402
from fxlab.effects import load_effect  # noqa: E402
from fxlab.gl.context import renderer_info  # noqa: E402
from fxlab.runtime.executor import Renderer, default_timing  # noqa: E402
from fxlab.runtime.frame import FrameInputs  # noqa: E402
from fxlab.runtime.render import shared_context  # noqa: E402

SHARP = "scene"
LAYERS = {"dof.far": "dof.farDepth", "dof.near": "dof.nearDepth", "dof.near_3": "dof.nearDepth",
          "dof.near_seam": "dof.nearDepth", "dof.front": "dof.frontDepth"}  # fmt: skip


def measure(size: tuple[int, int], frames: int, preset: str | None) -> dict[str, Any]:
    ctx = shared_context()
    effect = load_effect("focus")
    values, _ = load_values(effect, preset)
    method = default_timing(ctx)
    renderer = Renderer(ctx, effect, size, keep=(SHARP,), timing=method)
    captures = [SHARP, *LAYERS]  # passes: each one's targets are read back right after it runs
    times: dict[str, list[float]] = {}
    try:
        for n in range(frames + 1):  # frame 0 compiles shaders and uploads meshes: not timed
            result = renderer.render(values, FrameInputs(frame=n), capture=captures if n == 0 else ())
            if n == 0:
                shot = result
                continue
            for t in result.timings:
                times.setdefault(t.name, []).append(t.gpu_ms)
        plan = renderer.plan
        skipped = set(shot.skipped)
        fragments: dict[str, int] = {}
        for p in plan.passes:
            name = p.spec.name
            if name in skipped:
                continue
            key = f"{name}:{p.spec.depth_write}"
            if p.spec.draw.kind == "meshes" and key in shot.captures:
                fragments[name] = int((shot.captures[key][..., 0] < 1.0).sum())
            else:
                w, h = p.target_size.resolve(size)[:2]
                fragments[name] = w * h
    finally:
        renderer.release()
    ms = {name: statistics.median(v) for name, v in times.items()}
    chain = [p.spec.name for p in plan.passes if p.spec.name != SHARP and p.spec.name not in skipped]
    scene_passes = [n for n in chain if n in LAYERS]
    sharp_frags = fragments[SHARP]
    return {
        "size": list(size), "frames": frames, "preset": preset or "defaults", "timing_method": method,
        "renderer": renderer_info(ctx).as_dict(),
        "pass_ms": ms, "fragments": fragments,
        "scene_fragment_ratio": sum(fragments[n] for n in scene_passes) / sharp_frags,
        "all_fragment_ratio": sum(fragments[n] for n in chain) / sharp_frags,
        "time_ratio": sum(ms[n] for n in chain) / ms[SHARP],
        "time_ratio_without_tonemap": sum(ms[n] for n in chain if not n.startswith("tone.")) / ms[SHARP],
        "vertex_ratio": float(len(scene_passes)),
        "talk": {"fragments": 1.1, "vertices": 1.3},
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", type=parse_size, default=(1280, 720), metavar="WxH")
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--preset", default=None)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    r = measure(args.size, max(1, args.frames), args.preset)
    if args.json:
        print(json.dumps(r, indent=2))
        return 0
    print(f"focus at {r['size'][0]}x{r['size'][1]}, preset {r['preset']}, {r['frames']} frames, "
          f"{r['renderer']['renderer']}, per-pass method {r['timing_method']}")  # fmt: skip
    print(f"  {'pass':16} {'ms':>9} {'fragments':>10}")
    for name, frags in r["fragments"].items():
        print(f"  {name:16} {r['pass_ms'].get(name, 0.0):9.2f} {frags:10d}")
    print(f"scene-shader fragments, far + near layer / sharp pass: {r['scene_fragment_ratio']:.2f}x "
          f"(talk: ~{r['talk']['fragments']}x)")  # fmt: skip
    print(f"all fragments incl. full-screen passes / sharp pass:   {r['all_fragment_ratio']:.2f}x")
    print(f"time, chain passes / sharp pass:                       {r['time_ratio']:.2f}x "
          f"({r['time_ratio_without_tonemap']:.2f}x without the tone map)")  # fmt: skip
    print(f"vertices, scene draws per frame / sharp pass:          {r['vertex_ratio']:.2f}x "
          f"(talk: ~{r['talk']['vertices']}x)")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Hair benchmark: frames per second at 1280x720 and where the frame goes.

    .venv/bin/python tools/bench_hair.py [--size 1280x720] [--frames 8] [--json]

Runs `fxlab bench`'s measurement (fxlab.runtime.bench) on the shipped hair presets and splits
each frame into geometry (morph + skin of the head, the strands pass that rebuilds every hair
point, and the ribbons' vertex work), shading (the ribbon pass's rasterisation and fragment
shading), shadow slices (the opacity shadow map pass) and the head. The ribbons' vertex cost is
measured by one more run with hairs narrower than a hundredth of a pixel, which keeps every
vertex and drops nearly every fragment; shading is the ribbon pass minus that. Strand and
segment counts come from the strands pass itself (hairs that show, and all rows it computes).
Per-pass figures name their method (on llvmpipe: finish, which serialises the frame).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import numpy as np

from fxlab.app.opening import load_values
from fxlab.effects import load_effect
from fxlab.params.values import coerce_value
from fxlab.runtime.bench import bench_effect
from fxlab.runtime.executor import Renderer
from fxlab.runtime.render import shared_context

CASES = (("default", "luna", {}), ("luna-marschner", "luna", {}), ("mike", "mike", {}))


def _values(effect: Any, preset: str, extra: dict[str, object]) -> dict[str, Any]:
    vals, _ = load_values(effect, preset, strict=True)
    specs = {p.name: p for p in effect.params}
    return {**vals, **{k: coerce_value(specs[k], v) for k, v in extra.items()}}


def _counts(ctx: Any, effect: Any, values: dict[str, Any], who: str) -> tuple[int, int, int]:
    r = Renderer(ctx, effect, (64, 64), keep=(f"strands_{who}",))
    try:
        pts = np.asarray(r.render(values, capture=(f"strands_{who}",)).captures[f"strands_{who}"])
    finally:
        r.release()
    rows = int((pts[:, 0, 3] >= 0).sum())
    return int((pts[:, 0, 3] > 0.5).sum()), rows, pts.shape[1] - 1


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    w, h = (int(x) for x in args.size.lower().split("x"))
    ctx = shared_context()
    effect = load_effect("hair")
    results = []
    for preset, who, extra in CASES:
        values = _values(effect, preset, extra)
        full = bench_effect(ctx, effect, values, (w, h), frames=args.frames)
        narrow = {**values, "hairWidth": 1e-5, "tipWidth": 1.0, "minPixels": 1e-3}  # not widened to a pixel
        thin = bench_effect(ctx, effect, narrow, (w, h), frames=args.frames)
        ms = {p.name: p.gpu_ms for p in full.passes}
        thin_ms = {p.name: p.gpu_ms for p in thin.passes}
        shown, rows, segments = _counts(ctx, effect, values, who)
        ribbon_vertex = thin_ms[f"hair_{who}"]
        results.append({
            "preset": preset, "fps": full.fps, "frame_ms": full.frame_ms, "method": full.method,
            "strands_shown": shown, "strands_computed": rows, "segments": segments,
            "ribbon_triangles": rows * segments * 2,
            "geometry_ms": ms["deform"] + ms[f"strands_{who}"] + ribbon_vertex,
            "shading_ms": ms[f"hair_{who}"] - ribbon_vertex,
            "shadow_ms": ms[f"shadow_{who}"], "head_ms": ms["head"],
            "passes_ms": ms, "renderer": full.renderer,
        })  # fmt: skip
    if args.json:
        print(json.dumps(results, indent=2))
        return 0
    r0 = results[0]["renderer"]
    print(f"hair at {w}x{h}, {args.frames} frames; renderer {r0.get('renderer')} / {r0.get('version')}")
    print(f"per-pass method: {results[0]['method']}; fps from unprofiled frames finished with glFinish")
    print("| preset | fps | frame ms | strands shown / computed | segments | geometry ms | shading ms "
          "| shadow slices ms | head ms |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        strands = f"{r['strands_shown']} / {r['strands_computed']}"
        cells = [r["preset"], f"{r['fps']:.2f}", f"{r['frame_ms']:.0f}", strands, str(r["segments"])]
        cells += [f"{r[k]:.0f}" for k in ("geometry_ms", "shading_ms", "shadow_ms", "head_ms")]
        print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

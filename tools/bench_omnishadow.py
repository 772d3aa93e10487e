"""Omnidirectional shadows: the six atlas faces against the real depth cube, and the lookups of each method.

    .venv/bin/python tools/bench_omnishadow.py [--size 1280x720] [--rounds 7] [--json]

Renders effects/omnishadow (the hard_virtual preset's light) in every configuration, round
after round, and reports per-pass figures (timer queries on a GPU, glFinish around each pass
on llvmpipe, as `fxlab bench` does; the method is printed): the six `atlas_*` face passes together, the
indirection cube, the real cube's six faces, the fill light's atlas and cube together, and the
camera pass `scene` (which looks up both lights' maps). The lookup cost of a
method is its scene pass minus the scene pass with method None (the same shading, no shadow
lookup). The talk's figure [talk, GeForce 6/7]: about 6 instructions per virtual-cube lookup,
16 for 4 taps.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from typing import Any

from fxlab.effects import load_effect
from fxlab.gl.context import renderer_info
from fxlab.params.spec import Value
from fxlab.runtime.bench import METHOD_NOTES
from fxlab.runtime.executor import Renderer, default_timing
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.render import shared_context

LIGHT: dict[str, Value] = {"lightPos": (1.3, 1.0, 0.9)}
CONFIGS: list[tuple[str, dict[str, Value]]] = [
    ("none (no lookup)", {"method": 4}),
    ("virtual RG16F, 1 tap", {"method": 0, "indirection": 0, "pcf": 0}),
    ("virtual RG16F, 4 taps", {"method": 0, "indirection": 0, "pcf": 1}),
    ("virtual RG16F, 16 taps", {"method": 0, "indirection": 0, "pcf": 2}),
    ("virtual RG32F, 1 tap", {"method": 0, "indirection": 1, "pcf": 0}),
    ("virtual exact, 1 tap", {"method": 0, "indirection": 2, "pcf": 0}),
    ("real cube, 1 tap", {"method": 1, "pcf": 0}),
    ("real cube, 4 taps", {"method": 1, "pcf": 1}),
    ("real cube, 16 taps", {"method": 1, "pcf": 2}),
]
FACES = tuple(f"atlas_{n}" for n in ("px", "nx", "py", "ny", "pz", "nz"))
FILL = tuple(f"fill_{n}" for n in ("px", "nx", "py", "ny", "pz", "nz")) + ("fill_cube",)


def run(size: tuple[int, int], rounds: int) -> dict[str, Any]:
    """Interleaved: each round renders every configuration once, so load from other processes
    falls on all of them alike; per pass the minimum over rounds (noise only ever adds) and the median."""
    ctx = shared_context()
    effect = load_effect("omnishadow")
    method = default_timing(ctx)
    samples: dict[str, dict[str, list[float]]] = {label: {} for label, _ in CONFIGS}
    renderer = Renderer(ctx, effect, size, timing=method)
    try:
        for n in range(rounds + 1):  # round 0 warms up (shader JIT, first uploads)
            for label, values in CONFIGS:
                result = renderer.render({**LIGHT, **values}, FrameInputs(frame=n))
                if n == 0:
                    continue
                ms = {t.name: t.gpu_ms for t in result.timings}
                per_pass = samples[label]
                for key, value in (("atlas_faces", sum(ms[f] for f in FACES)), ("indirection", ms["indirection"]),
                                   ("real_cube", ms["real_cube"]), ("fill_maps", sum(ms[f] for f in FILL)),
                                   ("scene", ms["scene"])):  # fmt: skip
                    per_pass.setdefault(key, []).append(value)
    finally:
        renderer.release()
    rows: list[dict[str, Any]] = []
    for label, _ in CONFIGS:
        row: dict[str, Any] = {"config": label}
        for key, times in samples[label].items():
            row[f"{key}_ms"] = min(times)
            row[f"{key}_ms_median"] = statistics.median(times)
        rows.append(row)
    base = rows[0]["scene_ms"]
    for row in rows:
        row["lookup_ms"] = row["scene_ms"] - base
    return {"size": list(size), "rounds": rounds, "method": method, "method_note": METHOD_NOTES[method],
            "renderer": str(renderer_info(ctx).as_dict().get("renderer")), "rows": rows}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        print(f"bench_omnishadow: --size must be WxH, not '{args.size}'", file=sys.stderr)
        return 2
    result = run((w, h), max(1, args.rounds))
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"omnishadow at {w}x{h}, {result['rounds']} interleaved rounds, {result['renderer']}, "
          f"per-pass method: {result['method']} ({result['method_note']})")
    print(f"{'config':24} {'6 atlas faces':>13} {'indirection':>11} {'real cube':>9} {'fill maps':>9} {'scene':>8} "
          f"{'lookups':>8} {'scene median':>12}  (ms; minimum over rounds unless marked)")  # fmt: skip
    for r in result["rows"]:
        print(f"{r['config']:24} {r['atlas_faces_ms']:13.2f} {r['indirection_ms']:11.2f} {r['real_cube_ms']:9.2f} "
              f"{r['fill_maps_ms']:9.2f} "
              f"{r['scene_ms']:8.2f} {r['lookup_ms']:8.2f} {r['scene_ms_median']:12.2f}")  # fmt: skip
    print("talk [GeForce 6/7]: about 6 instructions per virtual-cube lookup, 16 for 4 taps")
    return 0


if __name__ == "__main__":
    sys.exit(main())

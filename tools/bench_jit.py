"""Steady frame time and first-frame latency with llvmpipe's optimiser on and off, side by side.

Mesa reads GALLIVM_PERF once per process, so every figure comes from a fresh child process:
`nopt` (what the workbench asks for) against the default optimised JIT (headless renders,
bench, snapshot). Runs alternate between the two settings so machine load hits both alike.

    .venv/bin/python tools/bench_jit.py --size 1280x1024 --runs 3 lookdev suit iris
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

_CHILD = """
import json, sys, time
t0 = time.perf_counter()
from fxlab.app.opening import open_effect
from fxlab.gl.context import finish
from fxlab.runtime.bench import bench_effect
from fxlab.runtime.render import render_effect, shared_context
ctx = shared_context()
opened = open_effect(sys.argv[1], None)
w, h = int(sys.argv[2]), int(sys.argv[3])
t1 = time.perf_counter()
render_effect(opened.effect, opened.values, (w, h), ctx=ctx)
finish(ctx)
t2 = time.perf_counter()
report = bench_effect(ctx, opened.effect, opened.values, (w, h), frames=int(sys.argv[4]), warmup=2)
print(json.dumps({"first_ms": (t2 - t1) * 1000, "frame_ms": report.frame_ms}))
"""

SETTINGS = {"nopt": "nopt", "optimised": ""}


def measure(effect: str, size: tuple[int, int], frames: int, setting: str) -> dict[str, float]:
    env = dict(os.environ, GALLIVM_PERF=SETTINGS[setting], EGL_PLATFORM=os.environ.get("EGL_PLATFORM", "surfaceless"))
    out = subprocess.run([sys.executable, "-c", _CHILD, effect, str(size[0]), str(size[1]), str(frames)],
                         env=env, capture_output=True, text=True, check=True)  # fmt: skip
    result: dict[str, float] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("effects", nargs="+")
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    w, _, h = args.size.partition("x")
    size = (int(w), int(h or w))
    rows = []
    for effect in args.effects:
        got: dict[str, list[dict[str, float]]] = {s: [] for s in SETTINGS}
        for _ in range(args.runs):
            for s in SETTINGS:
                got[s].append(measure(effect, size, args.frames, s))
        row: dict[str, object] = {"effect": effect, "size": list(size)}
        for s, runs in got.items():
            row[f"{s}_frame_ms"] = min(r["frame_ms"] for r in runs)
            row[f"{s}_frame_ms_median"] = statistics.median(r["frame_ms"] for r in runs)
            row[f"{s}_first_ms"] = min(r["first_ms"] for r in runs)
        rows.append(row)
    if args.json:
        print(json.dumps({"load": os.getloadavg(), "rows": rows}, indent=2))
        return 0
    print(f"load average {os.getloadavg()[0]:.1f}; min of {args.runs} runs each, alternating")
    print(f"{'effect':14} {'size':>10} {'frame nopt':>11} {'frame opt':>10} {'speed-up':>8} "
          f"{'first nopt':>11} {'first opt':>10}")
    for r in rows:
        print(f"{r['effect']!s:14} {size[0]}x{size[1]:<5} {r['nopt_frame_ms']:9.1f}ms {r['optimised_frame_ms']:8.1f}ms "
              f"{float(r['nopt_frame_ms']) / float(r['optimised_frame_ms']):7.2f}x {r['nopt_first_ms']:9.0f}ms "
              f"{r['optimised_first_ms']:8.0f}ms")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())

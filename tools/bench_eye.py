"""The eye's benchmark next to the talk's figure (TECHNIQUES §3: full-screen eye at 1280x1024,
17 fps on a GeForce 7800 GTX, 8.5 fps on a 6800 GT).

    .venv/bin/python tools/bench_eye.py                  # both framings at 1280x1024
    .venv/bin/python tools/bench_eye.py --frames 10 --json

Two framings: "full-screen", the camera close enough (distance 2.4) that the traced eyeball
covers every pixel, face off, as in the talk's figure; and "in the face", the effect's own camera
and defaults. Every pass runs, the 1024x1024 shadow map included; figures are `fxlab bench`'s.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fxlab.effects import load_effect  # noqa: E402
from fxlab.runtime.bench import bench_effect, format_report  # noqa: E402
from fxlab.runtime.render import shared_context  # noqa: E402

TALK = {"GeForce 7800 GTX": 17.0, "GeForce 6800 GT": 8.5}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="1280x1024")
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--warmup", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.lower().split("x"))
    ctx = shared_context()
    results = {}
    for name, distance, values in (("full-screen", 2.4, {"showFace": False}), ("in the face", None, {})):
        effect = load_effect("iris")
        if distance is not None:
            camera = dataclasses.replace(effect.spec.camera, distance=distance)
            effect.spec = dataclasses.replace(effect.spec, camera=camera)
        report = bench_effect(ctx, effect, values, (w, h), args.frames, args.warmup)
        results[name] = report.as_dict()
        if not args.json:
            print(f"== {name}")
            print(format_report(report))
    if args.json:
        print(json.dumps({"talk_fps": TALK, "runs": results}, indent=2))
    else:
        talk = ", ".join(f"{fps:g} fps on a {gpu}" for gpu, fps in TALK.items())
        print(f"talk (full-screen eye, {w}x{h}): {talk}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

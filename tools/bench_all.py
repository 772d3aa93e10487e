"""Every shipped effect benchmarked in one run, plus start-up and snapshot-suite times: one table.

    .venv/bin/python tools/bench_all.py [--scale 0.5] [--frames 5] [--snapshot] [--json] [--markdown FILE]

Each effect renders its default values at the talk's resolution (1280x1024 for the eye, 1280x720
for the rest; `--scale` shrinks both sides) through `fxlab.runtime.bench.bench_effect`: frame
milliseconds (median, glFinish per frame, no profiling), Mpixel/s of output, and the three most
expensive passes (finish-fenced per-pass timing on software GL). Beside it: the talk's figure
where the talk gives one, `fxlab --help` and `fxlab list` wall time (fresh processes, min of 5),
and with `--snapshot` the whole snapshot suite at `--jobs 1` and `--jobs 2`. Everything runs in
one process after another on the same machine, so ratios between rows are comparable; the load
average at start and end is printed, because on a shared machine it moves every figure.
`--markdown FILE` writes the table with the date and machine (docs/performance.md).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent

BEGIN, END = "<!-- bench_all -->", "<!-- /bench_all -->"
"""--markdown replaces only what lies between these markers when the file has them."""

TALK_SIZE = {"iris": (1280, 1024)}
"""The talk's resolutions: the eye ran at 1280x1024; the other demos are compared at 720p."""

TALK = {
    "iris": "17 fps (58.8 ms) on a 7800 GTX, 1280x1024",
    "indirect": "cube work (radiance, shadow, blurs of a 96² cube) 2.9-3.4 ms on a 7800 GTX",
}


def _cli_ms(args: list[str], runs: int = 5) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "fxlab.cli", *args], cwd=ROOT, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, check=True)  # fmt: skip
        times.append((time.perf_counter() - t) * 1000)
    return min(times)


def _snapshot_s(jobs: int) -> float:
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "fxlab.cli", "snapshot", "--jobs", str(jobs)], cwd=ROOT,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)  # fmt: skip
    return time.perf_counter() - t


def bench_effects(names: list[str], scale: float, frames: int) -> list[dict[str, Any]]:
    from fxlab.app.opening import open_effect
    from fxlab.runtime.bench import bench_effect
    from fxlab.runtime.render import shared_context

    ctx = shared_context()
    rows = []
    for name in names:
        w, h = TALK_SIZE.get(name, (1280, 720))
        size = (max(1, round(w * scale)), max(1, round(h * scale)))
        opened = open_effect(name)
        r = bench_effect(ctx, opened.effect, opened.values, size, frames=frames, warmup=2)
        passes = sorted(r.passes, key=lambda p: -p.gpu_ms)
        rows.append({
            "effect": name, "size": list(size), "frame_ms": r.frame_ms, "fps": r.fps,
            "mpixel_s": size[0] * size[1] / (r.frame_ms * 1000.0), "method": r.method,
            "passes": [{"name": p.name, "ms": p.gpu_ms} for p in passes],
            "talk": TALK.get(name, ""),
        })  # fmt: skip
    return rows


def machine() -> dict[str, Any]:
    from fxlab.gl.context import renderer_info
    from fxlab.runtime.render import shared_context

    info = renderer_info(shared_context()).as_dict()
    jit = os.environ.get("GALLIVM_PERF") or "unset (optimised JIT)"
    return {"renderer": info["renderer"], "gl": info["version"], "cpus": os.cpu_count(),
            "python": platform.python_version(), "GALLIVM_PERF": jit}  # fmt: skip


def table(result: dict[str, Any]) -> str:
    lines = ["| effect | size | ms/frame | fps | Mpixel/s | costliest passes (ms) | talk |",
             "|---|---|---|---|---|---|---|"]
    for r in result["effects"]:
        top = ", ".join(f"{p['name']} {p['ms']:.1f}" for p in r["passes"][:3])
        lines.append(f"| {r['effect']} | {r['size'][0]}x{r['size'][1]} | {r['frame_ms']:.1f} | {r['fps']:.1f} | "
                     f"{r['mpixel_s']:.1f} | {top} | {r['talk']} |")  # fmt: skip
    lines += ["", "| start-up and suite | figure |", "|---|---|"]
    for k, v in result["other"].items():
        lines.append(f"| {k} | {v} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("effects", nargs="*", help="effects to bench (default: every shipped effect)")
    ap.add_argument("--scale", type=float, default=1.0, help="scale of the talk's resolutions (default 1)")
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--snapshot", action="store_true", help="also time the snapshot suite at --jobs 1 and 2")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--markdown", type=Path, metavar="FILE", help="write the table with date and machine")
    args = ap.parse_args(argv)
    os.environ.setdefault("EGL_PLATFORM", "surfaceless")
    from fxlab.project import current_project

    project = current_project()
    names = args.effects or sorted({*project.own_effects(), *project.library_effects()})
    load_start = os.getloadavg()
    result: dict[str, Any] = {"date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
                              "machine": machine()}  # fmt: skip
    other: dict[str, str] = {
        "`fxlab --help` (min of 5, fresh process)": f"{_cli_ms(['--help']):.0f} ms",
        "`fxlab list` (min of 5, fresh process)": f"{_cli_ms(['list']):.0f} ms",
    }
    result["effects"] = bench_effects(names, args.scale, args.frames)
    if args.snapshot:
        one, two = _snapshot_s(1), _snapshot_s(2)
        other["snapshot suite, --jobs 1"] = f"{one:.1f} s"
        other["snapshot suite, --jobs 2"] = f"{two:.1f} s ({one / two:.2f}x)"
    load_end = os.getloadavg()
    load = f"{load_start[0]:.1f} / {load_end[0]:.1f} on {os.cpu_count()} cores"
    other["load average (1 min) at start / end"] = load
    result["other"] = other
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(table(result), end="")
    if args.markdown:
        m = result["machine"]
        flags = (" --snapshot" if args.snapshot else "") + (f" --scale {args.scale}" if args.scale != 1 else "")
        head = (f"# Performance\n\nMeasured {result['date']} with `python tools/bench_all.py{flags}"
                f" --frames {args.frames} --markdown docs/performance.md`"
                f" on {m['renderer']} ({m['gl']}), {m['cpus']} CPU cores, Python {m['python']}, "
                f"GALLIVM_PERF {m['GALLIVM_PERF']}. Default values of each effect; per-pass figures are "
                "finish-fenced (software GL). The machine is shared: compare ratios within one run, not across "
                "runs.\n\n")  # fmt: skip
        body = head + table(result)
        old = args.markdown.read_text(encoding="utf-8") if args.markdown.exists() else ""
        start, end = old.find(BEGIN), old.find(END)
        if 0 <= start < end:  # keep the hand-written sections around the generated table
            body = old[:start] + BEGIN + "\n" + body.removeprefix("# Performance\n\n") + old[end:]
        args.markdown.write_text(body, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

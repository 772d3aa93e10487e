"""Every shipped effect benchmarked in one run beside this machine's limits, plus overhead, reload and suite times.

    .venv/bin/python tools/bench_all.py [EFFECT ...] [--scale 0.5] [--frames 5] [--snapshot] [--reload EFFECT ...]
        [--edits 3] [--identical] [--no-startup] [--no-overhead] [--json] [--markdown FILE]

Each effect renders its default values at the talk's resolution (1280x1024 for the eye, 1280x720
for the rest; `--scale` shrinks both sides) through `fxlab.runtime.bench.bench_effect`: frame
milliseconds (median, glFinish per frame, no profiling), Mpixel/s of output, and the three most
expensive passes (finish-fenced per-pass timing on software GL). Beside it, measured in the same
run: the machine anchors of fxlab.runtime.anchors (fill rate, a six-light Blinn-Phong pass, a bare
16-step 3D-texture march) as a share of their rate, and the talk's figure where the talk gives one.
Then: the executor overhead at 512² and 16² (tools/bench_overhead.py: fxlab's Renderer against the
same draws in plain moderngl), the reload latency of a shader edit split into fxlab / fxlab's
error-check compile / driver compile and link / JIT at the first draw / first frame, under
`GALLIVM_PERF=nopt` (the window's setting) and optimised, each in a fresh process; `--identical`
checks that every effect renders the same bytes both ways; `fxlab --help` and `fxlab list` wall
time (fresh processes, min of 5) and with `--snapshot` the whole snapshot suite at `--jobs 1` and
`--jobs 2`. Ratios between rows of one run are comparable; the load average at start and end is
printed, because on a shared machine it moves every figure. `--json` prints everything for
machines; `--markdown FILE` writes the tables with the date and machine (docs/performance.md).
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
    "displacement": "90 Mpixel/s on a 6800 GT, 180 Mpixel/s on a 7800 GTX (16 steps, R8 volume)",
    "focus": "about 1.1x the fragment cost, 1.3x the vertex cost of a single pass",
    "iris": "17 fps (58.8 ms) on a 7800 GTX, 1280x1024",
    "indirect": "cube work (radiance, shadow, blurs of a 96² cube) 2.9-3.4 ms on a 7800 GTX",
}
"""The talk's figures (TECHNIQUES.md); the talk gives none for the other demos."""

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


def bench_anchors(scale: float, frames: int) -> list[dict[str, Any]]:
    """The machine's anchors (fxlab.runtime.anchors) at 720p times `scale`, in this run."""
    from fxlab.runtime.anchors import measure_anchors
    from fxlab.runtime.render import shared_context

    size = (max(1, round(1280 * scale)), max(1, round(720 * scale)))
    return [a.as_dict() for a in measure_anchors(shared_context(), size, frames=frames)]


def executor_overhead(frames: int) -> dict[str, Any]:
    """tools/bench_overhead.py at 512² and 16²: fxlab's Renderer against the same draws in plain moderngl."""
    sys.path.insert(0, str(ROOT / "tools"))
    import bench_overhead

    out = {}
    for side, n in ((512, frames), (16, max(frames, 200))):  # 16²: almost no pixels, many cheap frames
        r = bench_overhead.measure((side, side), n)
        out[f"{side}x{side}"] = {k: r[k] for k in ("fxlab_ms", "hand_ms", "ratio", "overhead_percent",
                                                   "fxlab_cpu_ms", "hand_cpu_ms", "image_max_difference")}
    out["goal"] = "<= 3% at 512x512, <= 10% at 16x16"
    out["method"] = r["method"]
    return out


_RELOAD_CHILD = r"""
import json, re, shutil, sys, tempfile, time
from pathlib import Path
import fxlab.gl.rawgl as rawgl
import fxlab.runtime.executor as executor
from fxlab.app.session import Session
from fxlab.effects import resolve_effect
from fxlab.gl.context import finish
from fxlab.runtime.render import shared_context

spent = {"check": 0.0, "build": 0.0}
def timed(key, fn):
    def wrapper(*a, **k):
        t = time.perf_counter()
        try:
            return fn(*a, **k)
        finally:
            spent[key] += time.perf_counter() - t
    return wrapper
rawgl.compile_error = timed("check", rawgl.compile_error)  # fxlab's compile of each stage to catch errors
executor.build_program = timed("build", executor.build_program)  # that check + glCompile/glLink (moderngl)

name, w, h, edits = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
ctx = shared_context()
tmp = Path(tempfile.mkdtemp(prefix="fxlab-reload-"))
folder = resolve_effect(name)
# the whole library folder, so an effect that reads a sibling's files (omnishadow: ../indirect) finds them
shutil.copytree(folder.parent, tmp / "lib", ignore=lambda d, names: [n for n in names if n == ".fxlab-cache"
                and Path(d).name != name])
root = tmp / "lib" / name
s = Session(ctx, root, size=(w, h), watch=False)
for _ in range(3):
    s.render(force=True)
finish(ctx)
# the last pass whose shader is the copy's own (a used chain's files lie outside it and stay untouched)
for p in reversed(s.effect.spec.passes):
    frag = (root / p.fragment).resolve()
    if frag.is_relative_to(root.resolve()) and "void main()" in frag.read_text():
        break
else:
    sys.exit(f"no fragment shader of {name} lies in its own folder")
original = frag.read_text()
out = re.search(r"^\s*(?:layout\s*\([^)]*\)\s*)?out\s+vec4\s+(\w+)\s*;", original, re.M)
renamed = original.replace("void main()", "void fxlabBenchMain()", 1)
rows = []
salt = time.time_ns() % 999_983 * 1e-11
for i in range(edits):
    scale = 1.0 + (i + 1) * 1e-3 + salt  # new machine code every time: no shader cache can serve it
    frag.write_text(renamed + f"\nvoid main() {{ fxlabBenchMain(); {out[1]}.rgb *= {scale:.11f}; }}\n")
    spent["check"] = spent["build"] = 0.0
    t0 = time.perf_counter()
    ok = s.reload_effect(["edit"])
    t1 = time.perf_counter()
    s.render(force=True); finish(ctx)
    t2 = time.perf_counter()
    s.render(force=True); finish(ctx)
    t3 = time.perf_counter()
    assert ok and not s.broken, s.errors
    driver = spent["build"] - spent["check"]
    first, steady = t2 - t1, t3 - t2
    rows.append({"reload_ms": (t1 - t0) * 1e3, "fxlab_ms": (t1 - t0 - driver - spent["check"]) * 1e3,
                 "check_compile_ms": spent["check"] * 1e3, "driver_compile_ms": driver * 1e3,
                 "jit_ms": max(0.0, first - steady) * 1e3, "first_frame_ms": first * 1e3,
                 "steady_frame_ms": steady * 1e3, "edit_to_first_frame_ms": (t2 - t0) * 1e3})
shutil.rmtree(tmp, ignore_errors=True)
print(json.dumps(rows))
"""

RELOAD_SETTINGS = {"nopt": "nopt", "optimised": ""}
"""GALLIVM_PERF in the child: the workbench window's `nopt`, and the headless default."""


def reload_split(effect: str, size: tuple[int, int], edits: int, settings: list[str]) -> dict[str, Any]:
    """Edit the last fragment shader of a copy of `effect` in a headless workbench session, `edits` times.

    Per edit: fxlab (load_effect, plan, uniforms, resources, parameter model: the reload minus
    the driver's calls), fxlab's own per-stage error check (a compile of each stage it then
    compiles again through moderngl), the driver's compile and link, the JIT at the first draw
    (first frame minus the steady frame after it) and the first frame; the median edit is
    reported. Mesa reads GALLIVM_PERF once per process, so each setting runs in a fresh child.
    """
    import statistics

    out: dict[str, Any] = {"effect": effect, "size": list(size), "edits": edits}
    for setting in settings:
        env = dict(os.environ, GALLIVM_PERF=RELOAD_SETTINGS[setting])
        env.setdefault("EGL_PLATFORM", "surfaceless")
        done = subprocess.run([sys.executable, "-c", _RELOAD_CHILD, effect, str(size[0]), str(size[1]), str(edits)],
                              cwd=ROOT, env=env, capture_output=True, text=True, check=False)  # fmt: skip
        if done.returncode != 0:
            out[setting] = {"error": (done.stderr.strip().splitlines() or ["no output"])[-1]}
            continue
        rows = json.loads(done.stdout.strip().splitlines()[-1])
        out[setting] = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
    return out


_IMAGE_CHILD = r"""
import hashlib, sys
from fxlab.app.opening import open_effect
from fxlab.runtime.render import render_effect
opened = open_effect(sys.argv[1])
image = render_effect(opened.effect, opened.values, (int(sys.argv[2]), int(sys.argv[3]))).image
print(hashlib.sha256(image.tobytes()).hexdigest())
"""


def jit_identical(effect: str, size: tuple[int, int]) -> bool | str:
    """Whether `effect` renders the same bytes with llvmpipe's optimiser off and on (fresh processes,
    Mesa's shader cache off so that neither can reuse the other's machine code)."""
    digests = []
    for setting in RELOAD_SETTINGS.values():
        env = dict(os.environ, GALLIVM_PERF=setting, MESA_SHADER_CACHE_DISABLE="true")
        env.setdefault("EGL_PLATFORM", "surfaceless")
        done = subprocess.run([sys.executable, "-c", _IMAGE_CHILD, effect, str(size[0]), str(size[1])], cwd=ROOT,
                              env=env, capture_output=True, text=True, check=False)  # fmt: skip
        if done.returncode != 0:
            return "failed: " + (done.stderr.strip().splitlines() or ["no output"])[-1]
        digests.append(done.stdout.strip().splitlines()[-1])
    return digests[0] == digests[1]


def machine() -> dict[str, Any]:
    from fxlab.gl.context import renderer_info
    from fxlab.runtime.render import shared_context

    info = renderer_info(shared_context()).as_dict()
    jit = os.environ.get("GALLIVM_PERF") or "unset (optimised JIT)"
    return {"renderer": info["renderer"], "gl": info["version"], "cpus": os.cpu_count(),
            "python": platform.python_version(), "GALLIVM_PERF": jit}  # fmt: skip


def _anchor_cell(row: dict[str, Any], anchors: dict[str, dict[str, Any]]) -> str:
    cells = [f"{100 * row['mpixel_s'] / a['mpixel_s']:.0f}% {label}" for key, label in
             (("fill", "fill"), ("blinn_phong", "6-light"), ("march", "march")) if (a := anchors.get(key))]  # fmt: skip
    return ", ".join(cells)


def table(result: dict[str, Any]) -> str:
    anchors = {a["name"]: a for a in result.get("anchors", [])}
    lines = []
    if anchors:
        lines += ["| machine anchor (same run) | size | ms/frame | Mpixel/s |", "|---|---|---|---|"]
        for a in anchors.values():
            size = f"{a['size'][0]}x{a['size'][1]}"
            lines.append(f"| {a['description']} | {size} | {a['ms']:.1f} | {a['mpixel_s']:.1f} |")
        lines.append("")
    lines += ["| effect | size | ms/frame | fps | Mpixel/s | of the anchors' rate | costliest passes (ms) | talk |",
              "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in result["effects"]:
        top = ", ".join(f"{p['name']} {p['ms']:.1f}" for p in r["passes"][:3])
        lines.append(f"| {r['effect']} | {r['size'][0]}x{r['size'][1]} | {r['frame_ms']:.1f} | {r['fps']:.1f} | "
                     f"{r['mpixel_s']:.1f} | {_anchor_cell(r, anchors)} | {top} | "
                     f"{r['talk'] or '(none given)'} |")  # fmt: skip
    if "overhead" in result:
        o = result["overhead"]
        lines += ["", f"| executor overhead (goal {o['goal']}) | fxlab ms/frame | moderngl ms/frame | overhead |",
                  "|---|---|---|---|"]  # fmt: skip
        for key, v in o.items():
            if isinstance(v, dict):
                lines.append(f"| {key} | {v['fxlab_ms']:.3f} | {v['hand_ms']:.3f} | {v['overhead_percent']:+.1f}% |")
    for rs in result.get("reload", []):
        lines += ["", f"| reload of {rs['effect']} at {rs['size'][0]}x{rs['size'][1]} (median of {rs['edits']} edits) "
                  "| fxlab | fxlab's error check | driver compile + link | JIT (first draw) | first frame "
                  "| edit to first frame | steady frame |", "|---|---|---|---|---|---|---|---|"]  # fmt: skip
        for setting in RELOAD_SETTINGS:
            v = rs.get(setting)
            if v is None:
                continue
            if "error" in v:
                lines.append(f"| GALLIVM_PERF {setting} | failed: {v['error']} |||||||")
                continue
            lines.append(f"| GALLIVM_PERF {setting} | {v['fxlab_ms']:.1f} ms | {v['check_compile_ms']:.1f} ms | "
                         f"{v['driver_compile_ms']:.1f} ms | {v['jit_ms']:.1f} ms | {v['first_frame_ms']:.1f} ms | "
                         f"{v['edit_to_first_frame_ms']:.1f} ms | {v['steady_frame_ms']:.1f} ms |")  # fmt: skip
    if "identical" in result:
        side = result["identical_size"]
        same = [n for n, v in result["identical"].items() if v is True]
        other = {n: v for n, v in result["identical"].items() if v is not True}
        lines += ["", f"Bit-identical with GALLIVM_PERF=nopt and optimised ({side[0]}x{side[1]}, default values, "
                  f"shader cache off): {', '.join(same) or 'none'}"
                  + (f"; differing or failed: {other}" if other else "") + "."]  # fmt: skip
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
    ap.add_argument("--reload", nargs="*", metavar="EFFECT", default=None,
                    help="effects whose reload latency is split (default lookdev suit iris; none: skip)")
    ap.add_argument("--edits", type=int, default=3, help="edits per reload measurement (default 3)")
    ap.add_argument("--no-startup", action="store_true", help="skip the `fxlab --help` / `fxlab list` timing")
    ap.add_argument("--identical", action="store_true",
                    help="check that every effect renders bit-identically with GALLIVM_PERF=nopt and optimised")
    ap.add_argument("--no-overhead", action="store_true", help="skip the executor overhead")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--markdown", type=Path, metavar="FILE", help="write the table with date and machine")
    args = ap.parse_args(argv)
    os.environ.setdefault("EGL_PLATFORM", "surfaceless")
    from fxlab.project import current_project

    project = current_project()
    names = args.effects or sorted({*project.own_effects(), *project.library_effects()})
    reload_names = ["lookdev", "suit", "iris"] if args.reload is None else args.reload
    load_start = os.getloadavg()
    result: dict[str, Any] = {"date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
                              "machine": machine()}  # fmt: skip
    other: dict[str, str] = {}
    if not args.no_startup:
        other["`fxlab --help` (min of 5, fresh process)"] = f"{_cli_ms(['--help']):.0f} ms"
        other["`fxlab list` (min of 5, fresh process)"] = f"{_cli_ms(['list']):.0f} ms"
    result["anchors"] = bench_anchors(args.scale, args.frames)
    result["effects"] = bench_effects(names, args.scale, args.frames)
    if not args.no_overhead:
        result["overhead"] = executor_overhead(max(args.frames, 20))
    w, h = round(1280 * args.scale) or 1, round(720 * args.scale) or 1
    result["reload"] = [reload_split(n, (w, h), max(1, args.edits), list(RELOAD_SETTINGS)) for n in reload_names]
    if args.identical:
        side = max(16, round(256 * args.scale))
        result["identical"] = {n: jit_identical(n, (side, side)) for n in names}
        result["identical_size"] = [side, side]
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
        flags += (" --reload " + " ".join(reload_names)) if args.reload is not None else ""
        flags += f" --edits {args.edits}" + (" --identical" if args.identical else "")
        head = (f"# Performance\n\nMeasured {result['date']} with `python tools/bench_all.py{flags}"
                f" --frames {args.frames} --markdown docs/performance.md`"
                f" on {m['renderer']} ({m['gl']}), {m['cpus']} CPU cores, Python {m['python']}, "
                f"GALLIVM_PERF {m['GALLIVM_PERF']}. Default values of each effect; per-pass figures are "
                "finish-fenced (software GL). The machine is shared: compare ratios within one run, not across "
                f"runs (load average {load}).\n\n")  # fmt: skip
        body = head + table(result)
        old = args.markdown.read_text(encoding="utf-8") if args.markdown.exists() else ""
        start, end = old.find(BEGIN), old.find(END)
        if 0 <= start < end:  # keep the hand-written sections around the generated table
            body = old[:start] + BEGIN + "\n" + body.removeprefix("# Performance\n\n") + old[end:]
        args.markdown.write_text(body, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Indirect, translucency and suit costs, before and after, beside this machine's own limits.

    .venv/bin/python tools/bench_costs.py --before 8472842            # 1280x720, 3 rounds
    .venv/bin/python tools/bench_costs.py --before 8472842 --json

Each round benchmarks every effect of the "before" tree (the shipped effects of a git revision,
unpacked with `git archive`) and then of this tree, interleaved, so both see the same load; the
figures are the minimum over the rounds. Two clocks: wall time (what a user waits; on a shared
machine it grows with the load) and process CPU time (every llvmpipe thread of this process;
nearly independent of the load, since software GL is CPU work). Per-pass figures are
finish-fenced, as in `fxlab bench`.

Reported: the whole frame and the indirect cube work (radiance, shadow, downsample, blurs);
translucency per pass; the suit's Mpixel/s per covered pixel (covered pixels from its depth
buffer over its pass time) against a six-light Blinn-Phong full-screen pass; and the anchors that
bound them, measured in the same run: fill rate (a constant into RGBA8), bilinear fetch rate (one
RG32F fetch per pixel), trilinear fetch rate (one mip-mapped RGBA8 fetch), seamless cube fetch
rate (one RGBA16F fetch) and the Blinn-Phong pass itself.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tarfile
import tempfile
import time
import types
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import fxlab.gl.timing as timing_module  # noqa: E402
import fxlab.runtime.bench as bench_module  # noqa: E402
from fxlab.effects import load_effect  # noqa: E402
from fxlab.gl.context import renderer_info  # noqa: E402
from fxlab.runtime.bench import bench_effect  # noqa: E402
from fxlab.runtime.executor import Renderer  # noqa: E402
from fxlab.runtime.render import shared_context  # noqa: E402

EFFECTS = ("indirect", "translucency", "suit")
CUBE_PASSES = ("radiance", "shadow", "downsample", "blur_x", "blur_y", "irradiance")
CLOCKS = {"wall": time, "cpu": types.SimpleNamespace(perf_counter=time.process_time, process_time=time.process_time)}

_VS = ("#version 330 core\nvoid main() { vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);"
       " gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }")
_HEAD = "#version 330 core\nout vec4 o;\nuniform vec2 u_size;\n"
ANCHORS = {
    "fill (constant -> rgba8)": ("rgba8", "", "o = vec4(0.5, 0.25, 0.75, 1.0);"),
    "bilinear fetch (rg32f)": ("rgba8", "uniform sampler2D t;",
                               "o = vec4(texture(t, (gl_FragCoord.xy + 0.3) / u_size).rg, 0.0, 1.0);"),
    "trilinear fetch (rgba8, mipmaps)": ("rgba8", "uniform sampler2D m;",
                                         "o = texture(m, gl_FragCoord.xy / u_size * 3.0, 0.5);"),
    "seamless cube fetch (rgba16f)": ("rgba8", "uniform samplerCube c;",
                                      "vec2 q = gl_FragCoord.xy / u_size * 2.0 - 1.0; o = texture(c, vec3(q, 0.7));"),
    "six-light Blinn-Phong (-> rgba16f)": ("rgba16f", "", """
        vec2 q = gl_FragCoord.xy / u_size * 2.0 - 1.0;
        vec3 N = normalize(vec3(q, 1.0 - 0.5 * dot(q, q)));
        vec3 P = vec3(q, 0.0), V = normalize(vec3(0.0, 0.0, 3.0) - P), c = vec3(0.0);
        for (int i = 0; i < 6; ++i) {
            float a = float(i) * 1.047;
            vec3 L = normalize(vec3(2.0 * cos(a), 2.0 * sin(a), 2.0) - P);
            vec3 H = normalize(L + V);
            c += vec3(0.2 + 0.1 * float(i)) * (max(dot(N, L), 0.0) + pow(max(dot(N, H), 0.0), 32.0));
        }
        o = vec4(c, 1.0);"""),
}  # fmt: skip


def unpack(rev: str, into: Path) -> Path:
    """The effects and chains of a git revision, as files."""
    data = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "effects", "chains"], check=True,
                          capture_output=True).stdout  # fmt: skip
    archive = into / "tree.tar"
    archive.write_bytes(data)
    with tarfile.open(archive) as tar:
        tar.extractall(into, filter="data")
    return into


def bench_tree(ctx: Any, effects: Path, size: tuple[int, int], clock: str) -> dict[str, Any]:
    timing_module.time = bench_module.time = CLOCKS[clock]  # type: ignore[assignment]
    try:
        out = {}
        for name in EFFECTS:
            r = bench_effect(ctx, load_effect(effects / name), None, size, frames=3, warmup=1)
            out[name] = {"frame": r.frame_ms, "passes": {p.name: p.gpu_ms for p in r.passes}}
        return out
    finally:
        timing_module.time = bench_module.time = time  # type: ignore[assignment]


def suit_covered(ctx: Any, effects: Path, size: tuple[int, int], name: str = "suit") -> int:
    r = Renderer(ctx, load_effect(effects / name), size, keep=("suit",))
    try:
        depth = r.render(None, capture=("suit",)).captures["suit:depth"]
    finally:
        r.release()
    return int((np.asarray(depth).reshape(size[1], size[0], -1)[..., 0] < 1.0).sum())


def big_triangle_suit(effects: Path, into: Path) -> Path:
    """This tree's suit with its figure swapped for a sphere that fills the view: the same pass
    and shader on triangles about 90 pixels across (the ball and ring are hidden inside it)."""
    import shutil

    folder = into / "suit_big_triangles"
    shutil.copytree(effects / "suit", folder)
    yaml = (folder / "effect.yaml").read_text()
    start = yaml.index("  hero:")
    end = yaml.index("\n", start)
    yaml = (
        yaml[:start]
        + "  hero: {generator: sphere, radius: 2.2, segments: [64, 48], translate: [0.6, 0.9, 0.0]}"
        + yaml[end:]
    )
    (folder / "effect.yaml").write_text(yaml)
    return folder


def bench_anchors(ctx: Any, size: tuple[int, int], repeats: int) -> dict[str, dict[str, float]]:
    import moderngl

    w, h = size
    rng = np.random.default_rng(1)
    rg = ctx.texture(size, 2, rng.random((h, w, 2), dtype=np.float32).tobytes(), dtype="f4")
    rg.filter = (moderngl.LINEAR, moderngl.LINEAR)
    mip = ctx.texture((512, 512), 4, (rng.random((512, 512, 4)) * 255).astype(np.uint8).tobytes())
    mip.build_mipmaps()
    mip.repeat_x = mip.repeat_y = True
    cube = ctx.texture_cube((96, 96), 4, dtype="f2")
    cube.filter = (moderngl.LINEAR, moderngl.LINEAR)
    targets = {fmt: ctx.framebuffer([ctx.texture(size, 4, dtype="f1" if fmt == "rgba8" else "f2")])
               for fmt in ("rgba8", "rgba16f")}  # fmt: skip
    out: dict[str, dict[str, float]] = {}
    for name, (fmt, decl, body) in ANCHORS.items():
        prog = ctx.program(vertex_shader=_VS, fragment_shader=f"{_HEAD}{decl}\nvoid main() {{ {body} }}")
        for uniform, unit in (("t", 0), ("m", 1), ("c", 2)):
            if uniform in prog:
                prog[uniform].value = unit
        if "u_size" in prog:
            prog["u_size"].value = (float(w), float(h))
        rg.use(0), mip.use(1), cube.use(2)
        vao = ctx.vertex_array(prog, [])
        targets[fmt].use()
        vao.render(vertices=3)
        ctx.finish()
        best = {"wall": float("inf"), "cpu": float("inf")}
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            vao.render(vertices=3)
            ctx.finish()
            best["wall"] = min(best["wall"], (time.perf_counter() - t0) * 1000.0)
            best["cpu"] = min(best["cpu"], (time.process_time() - c0) * 1000.0)
        out[name] = {"wall_ms": best["wall"], "cpu_ms": best["cpu"], "mpix_s_wall": w * h / best["wall"] / 1000.0,
                     "mpix_s_cpu": w * h / best["cpu"] / 1000.0}  # fmt: skip
        vao.release()
        prog.release()
    for t in (rg, mip, cube):
        t.release()
    return out


def minimum(runs: list[dict[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name in EFFECTS:
        passes: dict[str, float] = {}
        for run in runs:
            for p, ms in run[name]["passes"].items():
                passes[p] = min(passes.get(p, float("inf")), ms)
        frame = min(run[name]["frame"] for run in runs)
        out[name] = {"frame": frame, "passes": passes,
                     "cube_work": sum(ms for p, ms in passes.items() if p in CUBE_PASSES)
                     if name == "indirect" else None}  # fmt: skip
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", help="git revision to compare with (its effects/ and chains/)")
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.lower().split("x"))
    size = (w, h)
    ctx = shared_context()
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"after": ROOT / "effects"}
        if args.before:
            trees = {"before": unpack(args.before, Path(tmp)) / "effects", **trees}
        load = [round(x, 2) for x in __import__("os").getloadavg()]
        runs: dict[tuple[str, str], list[dict[str, Any]]] = {(t, c): [] for t in trees for c in CLOCKS}
        for _ in range(args.rounds):
            for tree, path in trees.items():
                for clock in CLOCKS:
                    runs[(tree, clock)].append(bench_tree(ctx, path, size, clock))
        covered = {tree: suit_covered(ctx, path, size) for tree, path in trees.items()}
        big = big_triangle_suit(trees["after"], Path(tmp))
        big_covered = suit_covered(ctx, big.parent, size, big.name)
        big_ms = {}
        for clock in CLOCKS:
            timing_module.time = bench_module.time = CLOCKS[clock]  # type: ignore[assignment]
            try:
                reps = [bench_effect(ctx, load_effect(big), None, size, frames=3, warmup=1) for _ in range(args.rounds)]
            finally:
                timing_module.time = bench_module.time = time  # type: ignore[assignment]
            big_ms[clock] = min(p.gpu_ms for r in reps for p in r.passes if p.name == "suit")
    anchors = bench_anchors(ctx, size, 5)
    for clock, ms in big_ms.items():
        anchors.setdefault("suit shader on big triangles (per covered pixel)", {})
        anchors["suit shader on big triangles (per covered pixel)"].update(
            {f"{'wall' if clock == 'wall' else 'cpu'}_ms": ms, f"mpix_s_{clock}": big_covered / ms / 1000.0}
        )
    result = {
        "size": list(size), "rounds": args.rounds, "before": args.before, "renderer": renderer_info(ctx).as_dict(),
        "load_average": {"start": load, "end": [round(x, 2) for x in __import__("os").getloadavg()]},
        "anchors": anchors, "suit_covered_pixels": covered,
        "trees": {f"{t}/{c}": minimum(rs) for (t, c), rs in runs.items()},
    }  # fmt: skip
    bp = anchors["six-light Blinn-Phong (-> rgba16f)"]
    for key, tree in result["trees"].items():
        t, clock = key.split("/")
        suit_ms = tree["suit"]["passes"]["suit"]
        rate = covered[t] / suit_ms / 1000.0
        tree["suit"]["mpix_s_per_covered_pixel"] = rate
        tree["suit"]["share_of_blinn_phong"] = rate / bp[f"mpix_s_{clock}"]
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"{w}x{h}, min of {args.rounds} rounds, {result['renderer'].get('renderer')}; "
          f"load average {load} -> {result['load_average']['end']}")  # fmt: skip
    print("\nanchors (one full-screen pass each)      wall ms  Mpix/s |  cpu ms  Mpix/s")
    for name, a in anchors.items():
        print(f"  {name:38s} {a['wall_ms']:7.2f} {a['mpix_s_wall']:7.1f} | {a['cpu_ms']:7.2f} {a['mpix_s_cpu']:7.1f}")
    for name in EFFECTS:
        print(f"\n{name}")
        for key, tree in result["trees"].items():
            e = tree[name]
            extra = f"  cube work {e['cube_work']:.1f} ms" if e["cube_work"] is not None else ""
            if name == "suit":
                share = 100 * e["share_of_blinn_phong"]
                extra = (f"  {e['mpix_s_per_covered_pixel']:.1f} Mpix/s per covered pixel "
                         f"({covered[key.split('/')[0]]} px) = {share:.0f}% of Blinn-Phong")  # fmt: skip
            passes = " ".join(f"{p} {ms:.1f}" for p, ms in e["passes"].items())
            print(f"  {key:12s} frame {e['frame']:6.1f} ms{extra}\n               {passes}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""The workbench's still frame before and after settled frames, side by side in one run.

This process plays the window: GALLIVM_PERF=nopt (set before its GL context, as the window
does), a headless workbench Session per effect at the given size, and the real
SettledFrames controller with its optimised render process. Per effect, rounds alternate:

- "window (nopt)": the Session renders the state itself (what every frame was before);
- "optimised, shown": a new state (the camera turned by 0.001 degree, same build) goes to the
  process; measured from sending it until its pixels are in the window's output texture
  (the process's render and read-back, the pipe, the copy out of shared memory, the upload).

Also: settle to shown for the first state of each effect (the process builds its optimised
Renderer: compile, link and JIT with LLVM's optimiser), the process's own render time, the
copy and upload, and the resident memory of both processes. CPU times are process CPU
(every llvmpipe thread), read from /proc: they barely move with the machine's load.

    EGL_PLATFORM=surfaceless .venv/bin/python tools/bench_settle.py --size 1280x720 --rounds 3
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path
from typing import Any

EFFECTS = ("displacement", "focus", "hair", "indirect", "iris", "lookdev", "omnishadow", "suit", "translucency")


def cpu_s(pid: int | None = None) -> float:
    """utime + stime of a process (all its threads), in seconds."""
    fields = Path(f"/proc/{pid or os.getpid()}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def rss_mb(pid: int | None = None) -> float:
    for line in Path(f"/proc/{pid or os.getpid()}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return 0.0


def wait_shown(s: Any, sf: Any, timeout: float) -> float:
    """Step like the window's loop until an optimised frame is uploaded; the time it took."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout:
        if sf.step(s):
            return time.perf_counter() - t0
        time.sleep(0.001)
    raise RuntimeError(f"no optimised frame within {timeout} s: {sf.report(s)}")


def bench_effect(name: str, size: tuple[int, int], rounds: int, sf: Any, ctx: Any) -> dict[str, Any]:
    from fxlab.app.session import Session
    from fxlab.gl.context import finish

    s = Session(ctx, name, size=size, watch=False)
    try:
        s.playing = False
        s.render()
        finish(ctx)
        sf.forget()
        pid = sf.hello.pid
        c0 = cpu_s(pid)
        first = wait_shown(s, sf, 600.0)  # the due state: the process builds, then renders
        first_cpu = cpu_s(pid) - c0
        first_build = sf.stats.last_build_ms
        t = time.perf_counter()
        while not sf.stats.steady and time.perf_counter() - t < 600:  # after a build it draws the frame again
            sf.step(s)
            time.sleep(0.005)
        identical = sf.stats.digest
        own_ms: list[float] = []
        own_cpu: list[float] = []
        opt_ms: list[float] = []
        opt_cpu: list[float] = []
        child_ms: list[float] = []
        upload_ms: list[float] = []
        for _ in range(rounds):
            s.camera.orbit(0.001, 0.0)  # a new state of the same build
            c, t = time.process_time(), time.perf_counter()
            assert s.render(force=True)
            finish(ctx)
            own_ms.append((time.perf_counter() - t) * 1000.0)
            own_cpu.append((time.process_time() - c) * 1000.0)
            c = cpu_s(pid)
            opt_ms.append(wait_shown(s, sf, 600.0) * 1000.0)
            opt_cpu.append((cpu_s(pid) - c) * 1000.0)
            child_ms.append(sf.stats.last_render_ms)
            upload_ms.append(sf.stats.last_upload_ms)
        assert s.renderer is not None
        own = s.renderer.textures[s.renderer.plan.effect.output]
        s.render(force=True)  # the window's own frame of the last state, against the process's bytes
        import hashlib

        same = hashlib.sha256(own.read_raw()).hexdigest() == sf.stats.digest
        return {"effect": name, "settle_to_shown_ms": first * 1000.0, "first_build_ms": first_build,
                "first_process_cpu_ms": first_cpu * 1000.0, "window_ms": own_ms, "window_cpu_ms": own_cpu,
                "optimised_shown_ms": opt_ms, "process_cpu_ms": opt_cpu, "process_render_ms": child_ms,
                "upload_ms": upload_ms, "identical": same and identical is not None,
                "process_rss_mb": sf.stats.rss_kb / 1024.0, "window_rss_mb": rss_mb()}
    finally:
        s.close()


def table(data: dict[str, Any]) -> str:
    """The run as a markdown table (medians over the rounds)."""
    med, mean = statistics.median, statistics.fmean
    (w, h), load = data["size"], data["load"]
    lines = [f"{w}x{h}, {data['rounds']} rounds, load {load[0]:.1f}; the process started in "
             f"{data['process_start_ms']:.0f} ms (median), {data['process_idle_rss_mb']:.0f} MB resident before its "
             "first effect; a fresh process per effect",
             "",
             "| effect | window frame (nopt): wall / CPU | optimised frame shown: wall / process CPU | CPU ratio "
             "| process render | copy + upload | settle to shown (first state: build + frame) | process RSS "
             "| same bytes |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in data["effects"]:
        own_cpu, opt_cpu = mean(r["window_cpu_ms"]), mean(r["process_cpu_ms"])  # /proc counts 10 ms ticks: a mean
        lines.append(f"| {r['effect']} | {med(r['window_ms']):.0f} / {own_cpu:.0f} ms "
                     f"| {med(r['optimised_shown_ms']):.0f} / {opt_cpu:.0f} ms "
                     f"| {own_cpu / max(opt_cpu, 1e-9):.2f}x "
                     f"| {med(r['process_render_ms']):.0f} ms | {med(r['upload_ms']):.1f} ms "
                     f"| {r['settle_to_shown_ms']:.0f} ms ({r['first_build_ms']:.0f} build) "
                     f"| {r['process_rss_mb']:.0f} MB | {'yes' if r['identical'] else 'NO'} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("effects", nargs="*", default=list(EFFECTS))
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", type=Path, metavar="PATH", help="also write the figures as JSON")
    ap.add_argument("--table", type=Path, metavar="JSON", help="print the table of an earlier --json run")
    args = ap.parse_args(argv)
    if args.table:
        print(table(json.loads(args.table.read_text())))
        return 0
    w, _, h = args.size.partition("x")
    size = (int(w), int(h))
    os.environ["GALLIVM_PERF"] = "nopt"  # the window's setting, before the driver loads
    from fxlab.app.settled import SettledFrames
    from fxlab.gl.context import create_headless_context

    ctx = create_headless_context()
    rows = []
    starts: list[float] = []
    idle: list[float] = []
    for name in args.effects:  # a fresh process per effect: its resident memory is that effect's cost
        sf = SettledFrames(1e-6, lambda level, text: print(f"[{level}] {text}", file=sys.stderr))
        try:
            t0 = time.perf_counter()
            sf.start()
            if not sf.wait_started(120.0):  # the workbench starts it when it opens; a user settles later
                raise SystemExit("the render process did not start")
            assert sf.hello is not None
            starts.append((time.perf_counter() - t0) * 1000.0)
            idle.append(rss_mb(sf.hello.pid))
            rows.append(bench_effect(name, size, args.rounds, sf, ctx))
        finally:
            sf.close()
        print(f"{name}: done", file=sys.stderr)
    start_ms, idle_rss = statistics.median(starts), statistics.median(idle)
    data = {"size": size, "rounds": args.rounds, "load": os.getloadavg(), "process_start_ms": start_ms,
            "process_idle_rss_mb": idle_rss, "effects": rows}
    if args.json:
        args.json.write_text(json.dumps(data, indent=1))
    print(table(data))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

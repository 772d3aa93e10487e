"""Benchmark: time from a shader file being written to the first workbench frame that shows it.

Opens the real workbench window (under a private Xvfb when DISPLAY is unset) on a copy of an
effect, then saves the last pass's fragment shader N times, cycling through the save patterns
of plain writes, Vim, gedit and JetBrains. Each edit scales the output by a different constant,
so every save compiles to new machine code (Mesa's shader cache cannot serve it, as it would an
edit that only touches a comment or an unused constant). For each save it steps the frame loop
until the reload has been presented and records

    latency  = first frame presented with the change - end of the write
    debounce = reload applied - first file event      (watcher quiet time)
    rebuild  = effect reload (load + compile + link) in the frame loop
    present  = render + UI + swap after the reload

Usage: .venv/bin/python tools/bench_reload.py [EFFECT] [--edits 50] [--size 1280x720] [--out FILE.json]
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))


def start_xvfb() -> subprocess.Popen[bytes] | None:
    if os.environ.get("DISPLAY"):
        return None
    exe = shutil.which("Xvfb")
    if exe is None:
        sys.exit("bench_reload: no DISPLAY and no Xvfb (apt-get install xvfb)")
    n = next(n for n in range(120, 400) if not Path(f"/tmp/.X11-unix/X{n}").exists())
    proc = subprocess.Popen([exe, f":{n}", "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(200):
        if Path(f"/tmp/.X11-unix/X{n}").exists():
            break
        time.sleep(0.05)
    os.environ["DISPLAY"] = f":{n}"
    return proc


def save(path: Path, text: str, pattern: str) -> None:
    if pattern == "vim":
        backup = path.with_name(path.name + "~")
        os.rename(path, backup)
        path.write_text(text)
        backup.unlink()
    elif pattern == "gedit":
        tmp = path.with_name(".goutputstream-BENCH1")
        tmp.write_text(text)
        os.replace(tmp, path)
    elif pattern == "jetbrains":
        tmp, old = path.with_name(path.name + "___jb_tmp___"), path.with_name(path.name + "___jb_old___")
        tmp.write_text(text)
        os.rename(path, old)
        os.rename(tmp, path)
        old.unlink()
    else:
        path.write_text(text)


def pct(values: list[float], q: float) -> float:
    s = sorted(values)
    k = (len(s) - 1) * q
    lo = int(k)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("effect", nargs="?", default="lookdev")
    ap.add_argument("--edits", type=int, default=50)
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--no-shader-cache", action="store_true", help="set MESA_SHADER_CACHE_DISABLE (cold compiles)")
    args = ap.parse_args()
    if args.no_shader_cache:
        os.environ["MESA_SHADER_CACHE_DISABLE"] = "true"
    # the edits come faster than the settle delay; a settled-frame process building in the
    # background would only compete with the reloads being timed
    os.environ.setdefault("FXLAB_SETTLE_S", "off")
    w, _, h = args.size.partition("x")
    xvfb = start_xvfb()
    from fxlab.effects import resolve_effect
    from fxlab.gl.context import renderer_info
    from fxlab.ui.app import Workbench

    tmp = Path(tempfile.mkdtemp(prefix="fxlab-bench-"))
    effect_dir = tmp / "effect"
    shutil.copytree(resolve_effect(args.effect), effect_dir)
    wb = Workbench(effect_dir, render_size=(int(w), int(h)), paused=True)
    try:
        for _ in range(5):
            wb.step()
        s = wb.session
        assert s.renderer is not None
        # the last pass whose shader is the copy's own: a used chain's file lies outside it and stays untouched
        owned = [(effect_dir / p.fragment).resolve() for p in s.effect.spec.passes]
        owned = [f for f in owned if f.is_relative_to(effect_dir.resolve())]
        if not owned:
            sys.exit(f"bench_reload: no fragment shader of {args.effect} lies in its own folder")
        frag = owned[-1]
        original = frag.read_text()
        out = re.search(r"^\s*(?:layout\s*\([^)]*\)\s*)?out\s+vec4\s+(\w+)\s*;", original, re.M)
        if "void main()" not in original or out is None:
            sys.exit(f"bench_reload: {frag} needs 'void main()' and an 'out vec4' colour")
        renamed = original.replace("void main()", "void fxlabBenchMain()", 1)
        patterns = ("write", "vim", "gedit", "jetbrains")
        salt = random.randrange(1, 999_999) * 1e-10
        rows: list[dict[str, float | str]] = []
        for i in range(args.edits):
            scale = 1.0 + (i + 1) * 1e-3 + salt  # new in every run too: the disk cache never has it
            text = renamed + f"\nvoid main() {{ fxlabBenchMain(); {out[1]}.rgb *= {scale:.9f}; }}\n"
            pattern = patterns[i % len(patterns)]
            before = s.reloads
            save(frag, text, pattern)
            written = time.monotonic()
            deadline = written + 10.0
            while time.monotonic() < deadline:
                wb.step()
                rec = s.last_reload
                if s.reloads > before and rec is not None and rec.presented is not None:
                    break
            else:
                print(f"edit {i}: no reload within 10 s", file=sys.stderr)
                continue
            assert rec is not None and rec.presented is not None and rec.first_event is not None
            rows.append({
                "pattern": pattern,
                "latency_ms": (rec.presented - written) * 1000,
                "debounce_ms": (rec.applied - rec.first_event) * 1000,
                "present_ms": (rec.presented - rec.applied) * 1000,
            })
            for _ in range(3):  # settle
                wb.step()
        info = renderer_info(wb.ctx).as_dict()
    finally:
        wb.close()
        shutil.rmtree(tmp, ignore_errors=True)
        if xvfb is not None:
            xvfb.terminate()
    lat = [float(r["latency_ms"]) for r in rows]
    summary = {
        "effect": args.effect, "size": args.size, "edits": len(rows), "renderer": info,
        "cpu_count": os.cpu_count(), "shader_cache": not args.no_shader_cache,
        "latency_ms": {"median": statistics.median(lat), "p95": pct(lat, 0.95), "min": min(lat), "max": max(lat)},
        "debounce_ms_median": statistics.median(float(r["debounce_ms"]) for r in rows),
        "reload_and_present_ms_median": statistics.median(float(r["present_ms"]) for r in rows),
        "by_pattern_median_ms": {p: statistics.median(float(r["latency_ms"]) for r in rows if r["pattern"] == p)
                                 for p in sorted({str(r["pattern"]) for r in rows})},
    }
    print(json.dumps(summary, indent=2))
    if args.out:
        args.out.write_text(json.dumps({"summary": summary, "edits": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

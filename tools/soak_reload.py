"""Soak: the real workbench through thousands of random shader edits, checked after every one.

Starts `fxlab open` (the console script, under a private Xvfb when DISPLAY is unset) on a small
generated effect whose colour is written in its shaders as exact 8-bit values, and drives it
only through files on disk, as an editor would. Each cycle makes one random edit:

    good      a new colour, written in place
    partial   a new colour written in two halves with a pause (a slow editor or a copy)
    rename    a new colour written to a temp file and renamed over (gedit, fxlab itself)
    vim       a new colour saved as Vim does (probe file, backup rename, fresh write)
    recreate  the file deleted, then written anew a moment later
    include   a new value in the included file
    broken    an undeclared name on a known line of the main shader
    badinc    an undeclared name on a known line of the included file

and then checks that the window is alive (the process runs and answers), that a good edit
shows exactly the colour written, and that a broken one leaves the last good frame on screen
with an error naming file:line. The workbench's resident memory (VmRSS) is sampled at the
start, every --every cycles and at the end.

Usage: .venv/bin/python tools/soak_reload.py [--cycles 200] [--seed 1] [--every 500] [--out FILE.json]
Exit status 0 when every cycle passed, 1 otherwise; a JSON summary goes to stdout.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from tests.ui.kit import HookClient  # noqa: E402 - the same client the windowed tests use

FXLAB = Path(sys.executable).with_name("fxlab")
MAIN_LINES = 5  # line of the colour expression in main.frag (1-based)
GOOD_KINDS = ("good", "partial", "rename", "vim", "recreate", "include")
KINDS = (*GOOD_KINDS, "broken", "badinc")
WEIGHTS = (3, 2, 2, 2, 2, 2, 2, 1)


def main_frag(r: int, g: int, broken: bool = False) -> str:
    # u_time keeps the workbench animating, so its loop never sleeps between hook calls;
    # step(-1, t) is 1 for every t >= 0, so the colour does not depend on it.
    expr = "undeclaredName" if broken else f"{r / 255:.6f}"
    return ("#version 330\n"
            '#include "common.glsl"\n'
            "uniform float u_time;\n"
            "out vec4 color;\n"
            f"void main() {{ color = step(-1.0, u_time) * vec4({expr}, {g / 255:.6f}, base(), 1.0); }}\n")


def common_glsl(b: int, broken: bool = False) -> str:
    expr = "undeclaredBase" if broken else f"{b / 255:.6f}"
    return f"float base() {{ return {expr}; }}\n"


def start_xvfb() -> tuple[subprocess.Popen[bytes] | None, str]:
    if os.environ.get("DISPLAY"):
        return None, os.environ["DISPLAY"]
    exe = shutil.which("Xvfb")
    if exe is None:
        sys.exit("soak_reload: no DISPLAY and no Xvfb (apt-get install xvfb)")
    n = next(n for n in range(150, 400) if not Path(f"/tmp/.X11-unix/X{n}").exists())
    proc = subprocess.Popen([exe, f":{n}", "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(200):
        if Path(f"/tmp/.X11-unix/X{n}").exists():
            break
        time.sleep(0.05)
    return proc, f":{n}"


def rss_kb(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0


class Soak:
    def __init__(self, folder: Path, client: HookClient) -> None:
        self.folder = folder
        self.client = client
        self.colour = (0, 0, 0)
        self.shot = folder.parent / "shot.png"
        self.n = 0

    # -- edits ------------------------------------------------------------------------------

    def write(self, name: str, text: str, kind: str) -> None:
        path = self.folder / name
        if kind == "partial":
            half = len(text) // 2
            with open(path, "w") as f:
                f.write(text[:half])
                f.flush()
                time.sleep(0.03)
                f.write(text[half:])
        elif kind == "rename":
            self.n += 1
            tmp = path.with_name(f".{name}.{self.n}.swp")
            tmp.write_text(text)
            os.replace(tmp, path)
        elif kind == "vim":
            probe = path.with_name("4913")
            probe.write_bytes(b"")
            probe.unlink()
            backup = path.with_name(name + "~")
            os.rename(path, backup)
            path.write_text(text)
            backup.unlink()
        elif kind == "recreate":
            path.unlink()
            time.sleep(0.03)
            path.write_text(text)
        else:
            path.write_text(text)

    # -- checks -----------------------------------------------------------------------------

    def pixel(self) -> tuple[int, int, int]:
        reply = self.client.call("screenshot", what="viewport", path=str(self.shot))
        if not reply.get("ok"):
            raise AssertionError(f"screenshot failed: {reply}")
        with Image.open(self.shot) as img:
            arr = np.asarray(img.convert("RGB"))
        h, w = arr.shape[:2]
        r, g, b = (int(v) for v in arr[h // 2, w // 2])
        return r, g, b

    def wait(self, since: float, broken: bool, timeout: float = 10.0) -> dict[str, Any]:
        """The state once a reload of events after `since` (a monotonic time) has the expected outcome.

        CLOCK_MONOTONIC is one clock for every process, so the workbench's event times compare
        with this process's write times.
        """
        deadline = time.monotonic() + timeout

        def settled(st: dict[str, Any]) -> bool:
            rec = st["last_reload"]
            return (rec is not None and (rec["first_event"] or 0.0) >= since and rec["ok"] != broken
                    and bool(st["broken"]) == broken and (bool(st["errors"]) or not broken))

        st = self.client.state()
        while not settled(st):
            if time.monotonic() > deadline:
                raise AssertionError(f"no {'failed' if broken else 'good'} reload within {timeout} s: "
                                     f"last reload {st['last_reload']}, broken {st['broken']}, "
                                     f"errors {st['errors'][:2]}")
            time.sleep(0.01)
            st = self.client.state()
        return st

    def cycle(self, kind: str, rng: random.Random) -> None:
        since = time.monotonic()
        r, g, b = self.colour
        if kind in GOOD_KINDS:
            # always a different value: a save that leaves the text as it was is not a reload
            if kind == "include":
                b = rng.choice([v for v in range(256) if v != b])
                self.write("common.glsl", common_glsl(b), "good")
            else:
                r = rng.choice([v for v in range(256) if v != r])
                g = rng.randrange(256)
                self.write("main.frag", main_frag(r, g), kind)
            self.wait(since, broken=False)
            want = (r, g, b)
            deadline = time.monotonic() + 5.0
            while (got := self.pixel()) != want:  # a partial write may land a reload early
                if time.monotonic() > deadline:
                    raise AssertionError(f"{kind}: shows {got}, wrote {want}")
                time.sleep(0.05)
            self.colour = want
            return
        name, line = ("main.frag", MAIN_LINES) if kind == "broken" else ("common.glsl", 1)
        self.write(name, main_frag(r, g, broken=True) if kind == "broken" else common_glsl(b, broken=True), "good")
        st = self.wait(since, broken=True)
        text = "\n".join(st["errors"])
        if not re.search(rf"{re.escape(name)}:{line}\b", text):
            raise AssertionError(f"{kind}: errors do not name {name}:{line}: {text[:300]}")
        if (got := self.pixel()) != self.colour:
            raise AssertionError(f"{kind}: the last good frame {self.colour} was not kept (shows {got})")
        # repair it again so the next cycle starts from a good effect
        since = time.monotonic()
        if kind == "broken":
            self.write("main.frag", main_frag(r, g), "good")
        else:
            self.write("common.glsl", common_glsl(b), "good")
        self.wait(since, broken=False)


def make_effect(folder: Path) -> None:
    folder.mkdir(parents=True)
    (folder / "effect.yaml").write_text("name: soak\npasses:\n  - name: main\n    fragment: main.frag\n")
    (folder / "main.frag").write_text(main_frag(0, 0))
    (folder / "common.glsl").write_text(common_glsl(0))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cycles", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--every", type=int, default=500, help="sample RSS every N cycles")
    ap.add_argument("--size", default="32x32", help="render size (default 32x32)")
    ap.add_argument("--max-failures", type=int, default=5, help="stop after this many failed cycles")
    ap.add_argument("--out", type=Path, help="also write the summary here")
    args = ap.parse_args()

    xvfb, display = start_xvfb()
    tmp = Path(tempfile.mkdtemp(prefix="fxlab-soak-"))
    folder, hook = tmp / "soak", tmp / "hook"
    make_effect(folder)
    hook.mkdir()
    env = dict(os.environ, DISPLAY=display, EGL_PLATFORM=os.environ.get("EGL_PLATFORM", "surfaceless"))
    env.pop("WAYLAND_DISPLAY", None)
    log = open(tmp / "workbench.log", "wb")  # noqa: SIM115 - closed below
    proc = subprocess.Popen([str(FXLAB), "open", str(folder), "--size", args.size, "--window", "640x480",
                             "--hook", str(hook)], env=env, stdout=log, stderr=subprocess.STDOUT, cwd=tmp)
    client = HookClient(hook, proc)
    rng = random.Random(args.seed)
    failures: list[str] = []
    samples: dict[int, int] = {}
    counts = dict.fromkeys(KINDS, 0)
    start = time.monotonic()
    done = 0
    try:
        client.wait_for(lambda s: s["rendered_frames"] >= 1 and not s["broken"], timeout=60)
        soak = Soak(folder, client)
        samples[0] = rss_kb(proc.pid)
        for i in range(1, args.cycles + 1):
            kind = rng.choices(KINDS, WEIGHTS)[0]
            counts[kind] += 1
            try:
                soak.cycle(kind, rng)
            except AssertionError as exc:
                failures.append(f"cycle {i} ({kind}): {exc}")
                if proc.poll() is not None or len(failures) >= args.max_failures:
                    break
            done = i
            if i % args.every == 0:
                samples[i] = rss_kb(proc.pid)
        if proc.poll() is None:
            samples[done] = rss_kb(proc.pid)
    finally:
        alive = proc.poll() is None
        if alive:
            try:
                client.call("quit", timeout=5)
                proc.wait(timeout=10)
            except (AssertionError, subprocess.TimeoutExpired):
                proc.kill()
        log.close()
        tail = (tmp / "workbench.log").read_text(errors="replace").splitlines()[-20:]
        shutil.rmtree(tmp, ignore_errors=True)
        if xvfb is not None:
            xvfb.terminate()
    mb = {str(k): round(v / 1024, 1) for k, v in sorted(samples.items())}
    summary = {
        "cycles": done, "requested": args.cycles, "seed": args.seed, "seconds": round(time.monotonic() - start, 1),
        "kinds": counts, "failures": failures, "alive_at_end": alive, "rss_mb": mb,
        "workbench_log_tail": tail if failures or not alive else [],
    }
    print(json.dumps(summary, indent=2))
    if args.out:
        args.out.write_text(json.dumps(summary, indent=2) + "\n")
    return 0 if not failures and alive and done == args.cycles else 1


if __name__ == "__main__":
    sys.exit(main())

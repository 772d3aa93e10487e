"""`fxlab bench EFFECT`: per-pass GPU and CPU milliseconds and frames per second (fxlab.runtime.bench)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from fxlab.app.usage import parse_size
from fxlab.runtime import TIMING_METHODS


def cmd_bench(args: argparse.Namespace) -> int:
    from fxlab.app.opening import open_effect
    from fxlab.runtime.bench import bench_effect, format_report
    from fxlab.runtime.render import shared_context

    opened = open_effect(args.effect, args.preset)
    for w in opened.warnings:
        print(f"warning: {w}", file=sys.stderr)
    report = bench_effect(shared_context(), opened.effect, opened.values, args.size, args.frames, args.warmup,
                          args.method)
    if args.json:
        print(json.dumps(report.as_dict(), indent=2))
    else:
        print(format_report(report), end="")
    return 0


def _count(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got '{text}'") from None
    if n < 0 or n > 100000:
        raise argparse.ArgumentTypeError(f"{n} is outside 0..100000")
    return n


def _frames(text: str) -> int:
    n = _count(text)
    if n < 1:
        raise argparse.ArgumentTypeError("--frames must be at least 1")
    return n


def register(subparsers: Any) -> None:
    """Add `fxlab bench` to the command line."""
    text = "time an effect: per-pass GPU and CPU milliseconds and frames per second"
    p = subparsers.add_parser("bench", help=text, description=text)
    p.add_argument("effect")
    p.add_argument("--preset", help="preset name of the effect or a path to a preset file")
    p.add_argument("--size", type=parse_size, default=(512, 512), metavar="WxH")
    p.add_argument("--frames", type=_frames, default=20, help="profiled frames (default 20)")
    p.add_argument("--warmup", type=_count, default=2, help="untimed frames first (default 2)")
    p.add_argument("--method", choices=("auto", *TIMING_METHODS), default="auto",
                   help="per-pass timing: auto = finish on software GL, timer-query elsewhere")  # fmt: skip
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=cmd_bench)

"""`fxlab open`: the workbench window, with flags that make it scriptable (screenshots, timed quit)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any


def _size(text: str) -> tuple[int, int]:
    from fxlab.app.usage import parse_size

    return parse_size(text)


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "open", help="open the live workbench window on an effect",
        description="Open the live workbench: every parameter a widget, every shader save reloaded at once.",
    )
    p.add_argument("effect", help="effect name (a folder under effects/) or path to an effect folder")
    p.add_argument("--preset", help="preset name of the effect or a path to a preset file")
    p.add_argument("--size", type=_size, default=(640, 360), metavar="WxH",
                   help="render resolution, independent of the window (default 640x360)")
    p.add_argument("--window", type=_size, default=(1280, 800), metavar="WxH", help="window size (default 1280x800)")
    p.add_argument("--paused", action="store_true", help="start with the clock stopped")
    p.add_argument("--ss", type=int, choices=(1, 2, 4), default=1, metavar="N",
                   help="supersample: render at N times the render size (1, 2 or 4); screenshots are averaged down")
    p.add_argument("--screenshot-after", type=float, metavar="SECONDS",
                   help="save a screenshot of the whole window this long after opening")
    p.add_argument("--screenshot-path", type=Path, metavar="PNG", help="where --screenshot-after writes "
                   "(default out/workbench.png)")
    p.add_argument("--quit-after", type=float, metavar="SECONDS", help="close the window after this long")
    p.add_argument("--log", action="store_true", help="echo the log panel to stderr")
    p.add_argument("--recover", action="store_true",
                   help="bring back the unsaved values (and view) kept when the last session crashed or was stopped")
    p.add_argument("--discard-recovery", action="store_true",
                   help="remove the unsaved values kept from the last session, then open as usual")
    p.add_argument("--settle", metavar="SECONDS",
                   help="once the image has stood still this long, an optimised render process draws it again "
                        "(default 1, or FXLAB_SETTLE_S; 0 or off: the window draws every frame itself)")
    p.add_argument("--hook", type=Path, help=argparse.SUPPRESS)  # test/benchmark control channel
    p.set_defaults(func=cmd_open)


def cmd_open(args: argparse.Namespace) -> int:
    from fxlab.ui.app import run_workbench

    for flag in ("screenshot_after", "quit_after"):
        value = getattr(args, flag)
        if value is not None and value < 0:
            from fxlab.app.usage import CliError

            raise CliError(f"--{flag.replace('_', '-')} must be >= 0, got {value}")
    from fxlab.app.usage import CliError
    from fxlab.runtime.supersample import SupersampleError, supersampled_size

    try:
        supersampled_size(args.size, args.ss)
    except SupersampleError as exc:
        raise CliError(str(exc)) from None
    if args.recover and args.discard_recovery:
        raise CliError("--recover and --discard-recovery exclude each other")
    from fxlab.app.settled import SettleError, resolve_delay

    try:
        settle = resolve_delay("env" if args.settle is None else args.settle)
    except SettleError as exc:
        raise CliError(f"--settle: {exc}") from None
    hook = args.hook or (Path(os.environ["FXLAB_UI_HOOK"]) if os.environ.get("FXLAB_UI_HOOK") else None)
    return run_workbench(
        args.effect, args.preset, render_size=args.size, window_size=args.window, paused=args.paused,
        hook_dir=hook, echo_log=args.log, ss=args.ss, settle=settle, quit_after=args.quit_after,
        screenshot_after=args.screenshot_after, screenshot_path=args.screenshot_path,
        recover=args.recover, discard_recovery=args.discard_recovery,
    )

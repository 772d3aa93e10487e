"""`fxlab sweep`: render an effect over a grid of parameter values (wedges) into a contact sheet and a page.

Imported by every `fxlab` invocation, so the heavy parts are imported lazily.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from fxlab.app.usage import CliError, finite_float, parse_size
from fxlab.commands.snapshot import _cluster, _jobs, _timeout


def register(subparsers: Any) -> None:
    help_text = "render an effect over a grid of parameter values into a contact sheet and an HTML page"
    p = subparsers.add_parser("sweep", help=help_text, description=help_text + " (docs/sweep.md)")
    p.add_argument("effect", metavar="EFFECT")
    p.add_argument("--vary", action="append", default=[], metavar="NAME=a..b:n",
                   help="a parameter (or camera.yaw, camera.pitch, camera.distance, camera.fov, time) from a to b "
                   "in n steps, or NAME=v1,v2,...; repeat for more axes")
    p.add_argument("--zip", action="store_true", help="pair the axes' values in order instead of the full grid")
    p.add_argument("--preset", help="the preset the sweep starts from")
    p.add_argument("--camera", action="append", default=[], metavar="yaw=Y,pitch=P",
                   help="a camera view (orbit fields yaw, pitch, distance, fov); repeat for an axis of views")
    p.add_argument("--turntable", type=int, metavar="N",
                   help="N views a full turn apart for every cell: the sheet's columns, and one animated PNG per row")
    p.add_argument("--turntable-format", choices=("png", "webp", "both"), default="png",
                   help="turntables as animated PNG (default), animated WebP (lossless, smaller) or both")
    p.add_argument("--size", type=parse_size, default=(128, 128), metavar="WxH", help="size of each image (128x128)")
    p.add_argument("--time", type=finite_float, default=0.0, help="the clock (seconds) for every image")
    p.add_argument("--frames", type=int, default=1, help="frames run before each capture (default 1)")
    p.add_argument("--columns", type=int, metavar="N", help="images per row of the sheet (default: the last axis)")
    p.add_argument("--out", type=Path, metavar="DIR", help="output folder (default out/sweep-EFFECT)")
    p.add_argument("--force", action="store_true", help="write into an output folder that is not empty")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=_jobs, default=1, metavar="N",
                       help="render in N local processes (0: one per core)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="render on the Dask scheduler at ADDRESS (tcp://host:8786)")
    where.add_argument("--cluster", type=_cluster, metavar="local:N",
                       help="render on a Dask cluster of N local workers")
    p.add_argument("--timeout", type=_timeout, default=None, metavar="S",
                   help="with --jobs: fail an image that renders for longer than S seconds")
    p.set_defaults(func=cmd_sweep)


def cmd_sweep(args: argparse.Namespace) -> int:
    from fxlab.app.opening import open_effect
    from fxlab.sweep.axes import SweepError, parse_camera, parse_vary, turntable_axis
    from fxlab.sweep.run import dask_engine, local_engine, plan_sweep, run_sweep
    from fxlab.testing.cluster import ClusterError

    opened = open_effect(args.effect, args.preset)
    for w in opened.warnings:
        print(f"warning: {w}", file=sys.stderr)
    if not 1 <= args.frames <= 10_000:
        raise CliError("--frames must be 1..10000")
    if args.columns is not None and args.columns < 1:
        raise CliError("--columns must be >= 1")
    try:
        axes = [parse_vary(v, opened.effect.params) for v in args.vary]
        if args.camera:
            from fxlab.sweep.axes import Axis

            axes.append(Axis("cameras", tuple(dict.fromkeys(parse_camera(c) for c in args.camera))))
        turntable = None
        if args.turntable is not None:
            turntable = turntable_axis(args.turntable, float(opened.effect.spec.camera.yaw))
        plan = plan_sweep(opened, axes, zipped=args.zip, size=args.size, time=args.time, frames=args.frames,
                          turntable=turntable, columns=args.columns)
    except SweepError as exc:
        raise CliError(str(exc)) from None
    folder = args.out or Path("out") / f"sweep-{opened.effect.name}"
    if folder.exists() and (not folder.is_dir() or any(folder.iterdir())) and not args.force:
        raise CliError(f"{folder} exists and is not empty; pass --force to write into it, or choose --out")
    if args.scheduler or args.cluster:
        engine = dask_engine(args.scheduler, args.cluster or 0)
    else:
        engine = local_engine(args.jobs, args.timeout)
    from fxlab.app.progress import Progress

    progress = Progress(len(plan.cases), sys.stderr, 2, unit="image") if sys.stderr.isatty() else None
    start = time.perf_counter()
    try:
        formats = ("png", "webp") if args.turntable_format == "both" else (args.turntable_format,)
        result = run_sweep(plan, folder, engine, on_done=progress.finished if progress else None,
                           turntable_formats=formats)
    except ClusterError as exc:
        raise CliError(str(exc)) from None
    finally:
        if progress:
            progress.close()
    for n, r in enumerate(result.rendered):
        if r.error:
            print(f"FAILED {n:04d} ({plan.cells[n]}): {r.error.splitlines()[0]}", file=sys.stderr)
    seconds = time.perf_counter() - start
    print(f"sweep: {len(plan.cases)} images ({len(result.failed)} failed) in {seconds:.1f}s; "
          f"sheet {result.files['sheet']}, page {result.files['page']}")
    return 1 if result.failed else 0

"""`fxlab snapshot`: render every effect with every preset and compare with the goldens.

On a terminal a progress line shows the case, the time spent and an estimate of the time left,
and a table sums up the run; elsewhere (CI logs) only problems and one summary line are printed.
This module is imported by every `fxlab` invocation, so it imports the heavy parts lazily.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:
    from fxlab.app.progress import Progress


def _jobs(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--jobs takes a whole number, got '{text}'") from None
    if n < 0:
        raise argparse.ArgumentTypeError("--jobs must be >= 0 (0: one per CPU core)")
    return n or (os.cpu_count() or 1)


def _timeout(text: str) -> float:
    try:
        seconds = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--timeout takes seconds, got '{text}'") from None
    if not seconds >= 0 or seconds == float("inf"):
        raise argparse.ArgumentTypeError("--timeout must be a number of seconds >= 0 (0: no timeout)")
    return seconds


def _cluster(text: str) -> int:
    kind, _, n = text.partition(":")
    if kind != "local" or not n.isdigit() or int(n) < 1:
        raise argparse.ArgumentTypeError(f"--cluster takes local:N (N worker processes on this machine), got '{text}'")
    return int(n)


def _size(text: str) -> tuple[int, int]:
    from fxlab.app.usage import parse_size

    return parse_size(text)


def _ss(text: str) -> int:
    from fxlab.runtime.supersample import SS_FACTORS

    if not text.isdigit() or int(text) not in SS_FACTORS:
        raise argparse.ArgumentTypeError(f"must be one of {', '.join(map(str, SS_FACTORS))}, not {text!r}")
    return int(text)


def register(subparsers: Any) -> None:
    help_text = "render every effect x preset headlessly and compare with the golden images"
    p = subparsers.add_parser("snapshot", help=help_text, description=help_text + " (docs/testing.md)")
    p.add_argument("effects", nargs="*", metavar="EFFECT", help="effects to test (default: all)")
    p.add_argument("--update", action="store_true", help="bless failed and new renders as goldens, drop stale ones")
    p.add_argument("--force", action="store_true", help="with --update: bless even on a non-reference renderer")
    p.add_argument("--report", type=Path, metavar="DIR",
                   help="folder for the HTML report and failure images (default out/snapshot-report on failure)")
    p.add_argument("--jobs", type=_jobs, default=None, metavar="N",
                   help="render in N processes (0 or unset: one per core, unless the project sets snapshot.jobs)")
    p.add_argument("--timeout", type=_timeout, default=None, metavar="S",
                   help="fail a case that renders for longer than S seconds (default 120; 0: none, and "
                   "render in this process when --jobs is 1)")
    cluster = p.add_mutually_exclusive_group()
    cluster.add_argument("--scheduler", metavar="ADDRESS",
                         help="render on the Dask scheduler at ADDRESS instead of local processes (docs/sweep.md)")
    cluster.add_argument("--cluster", type=_cluster, metavar="local:N",
                         help="render on a Dask cluster of N worker processes started here")
    p.add_argument("--size", type=_size, metavar="WxH",
                   help="size for effects and presets that set no snapshot size (default 128x128)")
    p.add_argument("--ss", type=_ss, default=None, metavar="N",
                   help="supersample every case: render at N times the size and average N x N blocks (1, 2 "
                   "or 4); with --update it is recorded per golden, and later runs render those goldens so")
    p.add_argument("--accept-renderer", action="store_true",
                   help="let goldens blessed on another renderer be advisory on the reference rasterizer too")
    p.add_argument("--golden-dir", type=Path, metavar="DIR", help="golden folder (default tests/golden)")
    p.add_argument("--sheet", nargs="?", const=True, default=None, metavar="PNG",
                   help="draw golden, candidate and difference of every case on one contact sheet "
                   "(default: sheet.png in the report folder)")
    p.add_argument("--drift", type=int, metavar="N",
                   help="measure run-to-run drift over N renders per case (and N more with --jobs) instead")
    p.set_defaults(func=cmd_snapshot)


def cmd_snapshot(args: argparse.Namespace) -> int:
    from fxlab.project import current_project
    from fxlab.testing.cluster import ClusterError
    from fxlab.testing.compare import SnapshotSettingsError
    from fxlab.testing.runner import DEFAULT_TIMEOUT
    from fxlab.testing.settings import DEFAULT_SIZE
    from fxlab.testing.suite import SnapshotRefused, collect_cases, run_suite

    defaults = current_project().snapshot
    size = args.size or defaults.size or DEFAULT_SIZE
    if args.jobs is None:
        args.jobs = _jobs(str(defaults.jobs if defaults.jobs is not None else 0))
    if args.timeout is None and defaults.timeout is not None:
        args.timeout = defaults.timeout
    if args.drift is not None:
        return _drift(args, size)
    tty = sys.stderr.isatty()
    progress: Progress | None = None
    if tty:
        total = len(collect_cases(args.effects, size)[0])
        from fxlab.app.progress import Progress

        progress = Progress(total, sys.stderr, args.jobs)
    engine = None
    if args.scheduler or args.cluster:
        from fxlab.testing.cluster import dask_engine

        engine = dask_engine(args.scheduler, args.cluster or 0)
    start = time.perf_counter()
    try:
        result = run_suite(
            args.effects, golden_dir=args.golden_dir, update=args.update, force=args.force, jobs=args.jobs,
            timeout=DEFAULT_TIMEOUT if args.timeout is None else args.timeout,
            default_size=size, report_dir=args.report, always_report=args.report is not None,
            on_start=progress.started if progress else None, on_done=progress.finished if progress else None,
            accept_renderer=args.accept_renderer,
            engine=engine, ss=args.ss,
        )
    except (SnapshotRefused, SnapshotSettingsError, ClusterError) as exc:
        print(f"fxlab snapshot: {exc}", file=sys.stderr)
        return 2
    finally:
        if progress:
            progress.close()
    _print_result(result, time.perf_counter() - start, sys.stdout, table=sys.stdout.isatty() or tty)
    if args.sheet is not None:
        from fxlab.testing.report import relative_link
        from fxlab.testing.sheet import write_snapshot_sheet
        from fxlab.testing.suite import default_report_dir

        target = Path(args.sheet) if args.sheet is not True else (args.report or default_report_dir()) / "sheet.png"
        print(f"sheet: {relative_link(write_snapshot_sheet(result.outcomes, target))}")
    return 0 if result.ok else 1


def _print_result(result: Any, seconds: float, out: TextIO, table: bool) -> None:
    advisories = {o.advisory for o in result.outcomes if o.advisory}
    for o in result.outcomes:
        if o.status in ("failed", "new", "advisory"):
            print(f"{o.status.upper()} {o.key}: " + "; ".join(o.reasons).replace("\n", "\n    "), file=out)
        elif o.status == "updated":
            print(f"updated {o.golden}", file=out)
        for note in o.notes:
            print(f"note: {o.key}: {note}", file=out)
    for why in sorted(advisories):
        print(f"note: comparisons were advisory: {why}", file=out)
    if result.forced:
        print(f"note: blessed with --force: {result.forced}", file=out)
    for path in result.stale:
        verb = "removed" if path in result.removed else "stale (no preset renders it; --update removes it)"
        print(f"golden {verb}: {path}", file=out)
    counts = result.counts()
    if table:
        _print_table(result, out)
    line = ", ".join(f"{counts[s]} {s}" for s in ("passed", "failed", "new", "advisory"))
    if counts.get("updated"):
        line += f", {counts['updated']} updated"
    loose = sum(1 for o in result.outcomes if not o.binding)
    if loose:
        line += f"; {loose} of {len(result.outcomes)} not really compared (a difference could not fail the run)"
    print(f"snapshot: {line} ({seconds:.1f}s)", file=out)
    if result.report is not None:
        from fxlab.testing.report import relative_link

        print(f"report: {relative_link(result.report)}", file=out)


def _print_table(result: Any, out: TextIO) -> None:
    cols = ("passed", "failed", "new", "advisory", "updated")
    rows: dict[str, dict[str, int]] = {}
    for o in result.outcomes:
        effect = o.key.split("/", 1)[0]
        rows.setdefault(effect, dict.fromkeys(cols, 0))[o.status] += 1
    total = {c: sum(r[c] for r in rows.values()) for c in cols}
    shown = [c for c in cols if c != "updated" or total["updated"]]
    width = max([len("effect"), len("total"), *map(len, rows)])
    print("effect".ljust(width) + "".join(c.rjust(10) for c in shown), file=out)
    for name in sorted(rows):
        print(name.ljust(width) + "".join(str(rows[name][c]).rjust(10) for c in shown), file=out)
    print("total".ljust(width) + "".join(str(total[c]).rjust(10) for c in shown), file=out)


def _drift(args: argparse.Namespace, size: tuple[int, int]) -> int:
    from fxlab.testing.suite import collect_cases, measure_drift, suggested_tolerance

    if args.drift < 2:
        print("fxlab snapshot: --drift needs at least 2 renders per case", file=sys.stderr)
        return 2
    cases, _ = collect_cases(args.effects, size)
    drifts = measure_drift(cases, args.drift, args.jobs)
    width = max([len("case"), *(len(d.key) for d in drifts)])
    print("case".ljust(width) + "  renders  max  differing   rms", file=sys.stdout)
    for d in drifts:
        if d.error:
            print(f"{d.key.ljust(width)}  error: {d.error.splitlines()[0]}")
            continue
        print(f"{d.key.ljust(width)}  {d.renders:7d}  {d.max_diff:3d}  {100 * d.share_differing:8.4f}%  "
              f"{d.rms:.4f}")
    tol = suggested_tolerance(drifts)
    print(f"suggested tolerance (about twice the drift, never below the defaults): "
          f"{{channel: {tol.channel}, share: {tol.share:g}, max: {tol.max}, rms: {tol.rms:g}}}")
    return 1 if any(d.error for d in drifts) else 0

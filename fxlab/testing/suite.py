"""A whole snapshot run: collect cases, render, judge, bless on update, report. Used by `fxlab snapshot`.

Effects that fail to load, and cases with bad settings, become failing cases rather than
aborting the run, so one broken effect never hides the state of the others.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from fxlab.app.opening import open_effect
from fxlab.effects import EffectError, resolve_effect
from fxlab.project import current_project
from fxlab.testing.compare import Tolerance, difference
from fxlab.testing.golden import REPORTED, Outcome, bless, golden_path, judge
from fxlab.testing.manifest import Blessing, Manifest
from fxlab.testing.report import Report
from fxlab.testing.runner import Progress, Rendered, render_cases, start_workers, uses_workers
from fxlab.testing.settings import DEFAULT_SIZE, Case, effect_cases

STATUSES = ("passed", "failed", "new", "advisory", "updated")


def default_golden_dir() -> Path:
    """The project's golden folder (tests/golden/ without a project file)."""
    return current_project().golden_dir


def default_report_dir() -> Path:
    return current_project().snapshot.report or Path("out") / "snapshot-report"


class SnapshotRefused(Exception):
    """`--update` on a renderer that may not bless goldens (without `--force`)."""


@dataclass
class SuiteResult:
    outcomes: list[Outcome]
    renderer: Blessing
    stale: list[Path] = field(default_factory=list)
    removed: list[Path] = field(default_factory=list)
    report: Path | None = None
    forced: str = ""  # why the update needed --force, when it did

    @property
    def ok(self) -> bool:
        return not any(o.failing for o in self.outcomes)

    def counts(self) -> dict[str, int]:
        found = dict.fromkeys(STATUSES, 0)
        for o in self.outcomes:
            found[o.status] = found.get(o.status, 0) + 1
        return found


def collect_cases(refs: Sequence[str], default_size: tuple[int, int] = DEFAULT_SIZE,
                  effects: dict[Path, Any] | None = None) -> tuple[list[Case], set[str]]:  # fmt: skip
    """Cases of the named effects (the project's own when none are named) and the effects that loaded.

    `effects` receives each loaded effect by its folder, so a renderer in this process need not load it again.

    An unknown effect name raises EffectError (a usage mistake); an effect that exists but
    does not load becomes one failing case carrying the loader's messages.
    """
    folders = [resolve_effect(r) for r in refs] if refs else list(current_project().own_effects().values())
    cases: list[Case] = []
    loaded: set[str] = set()
    seen: set[Path] = set()
    for folder in folders:
        if folder in seen:
            continue
        seen.add(folder)
        try:
            effect = open_effect(folder).effect
        except EffectError as exc:
            cases.append(Case(folder.name, folder, None, None, "(effect)", default_size, problem=str(exc)))
            continue
        loaded.add(effect.name)
        if effects is not None:
            effects[effect.ref] = effect
        cases += effect_cases(effect, default_size)
    return cases, loaded


def _stale(golden_dir: Path, cases: Sequence[Case], effects: set[str]) -> list[Path]:
    """Goldens in the folders of `effects` that no case renders any more (a renamed or removed preset)."""
    wanted = {golden_path(golden_dir, c.key) for c in cases}
    found = []
    for name in sorted(effects):
        folder = golden_dir / name
        if folder.is_dir():
            found += [p for p in sorted(folder.glob("*.png")) if p not in wanted]
    return found


def run_suite(
    refs: Sequence[str] = (),
    *,
    golden_dir: Path | None = None,
    update: bool = False,
    force: bool = False,
    jobs: int = 1,
    timeout: float | None = None,
    default_size: tuple[int, int] = DEFAULT_SIZE,
    report_dir: Path | None = None,
    always_report: bool = False,
    on_start: Callable[[int, Case], None] | None = None,
    on_done: Progress | None = None,
    accept_renderer: bool = False,
    engine: Callable[[Sequence[Case], Progress | None], list[Rendered]] | None = None,
    ss: int | None = None,
) -> SuiteResult:
    """Render and judge every case; with `update`, bless failed, new and advisory ones.

    `accept_renderer` lets goldens blessed on another renderer be advisory even here on the
    reference rasterizer (see fxlab.testing.manifest).

    `timeout` (seconds per case) renders in worker processes that are killed when a case runs
    past it (see render_cases). `engine` renders the cases instead (a Dask cluster: see
    fxlab.testing.cluster), calling `on_done` as each finishes. `ss` supersamples every case
    (an update records it per golden); None renders each case as its golden was blessed. The
    report (default out/snapshot-report) is written when something is reported, or always with
    `always_report`.
    """
    from fxlab.gl.context import renderer_info
    from fxlab.runtime.render import shared_context

    golden_dir = Path(golden_dir or default_golden_dir())
    workers = start_workers(jobs) if engine is None and uses_workers(jobs, timeout) else None
    try:
        effects: dict[Path, Any] = {}  # loaded here, for a render in this process
        found = workers.collect(refs, default_size) if workers is not None else None  # loaded there
        cases, loaded = found if found is not None else collect_cases(refs, default_size, effects)
        manifest = Manifest(golden_dir)
        manifest.accept_renderer = manifest.accept_renderer or accept_renderer
        cases = [replace(c, ss=ss if ss is not None else manifest.ss_for(c.key)) for c in cases]
        current = Blessing.from_info(renderer_info(shared_context()).as_dict())  # GLUnavailable surfaces here
        forced = ""
        if update:
            allowed, why = manifest.may_bless(current)
            if not allowed and not force:
                raise SnapshotRefused(f"refusing to update goldens: {why}. Bless them on the reference "
                                      "rasterizer, or pass --force to bless on this one")
            forced = "" if allowed else why

        if engine is not None:
            rendered = engine(cases, on_done)
        else:
            rendered = render_cases(cases, jobs, on_done, on_start=on_start, timeout=timeout, effects=effects,
                                    workers=workers)
    finally:
        if workers is not None:
            workers.stop()  # those render_cases did not take (a refused update, an error)
    outcomes = []
    for case, r in zip(cases, rendered, strict=True):
        details = {"effect": case.effect, "preset": case.preset, "case": case.name, "time": case.time,
                   "frames": case.frames, "size": list(case.size), "ss": case.ss}
        outcome = judge(case.key, r, golden_path(golden_dir, case.key), case.tolerance, manifest, details)
        blessed_ss = manifest.ss_for(case.key)
        if case.ss != blessed_ss and outcome.golden.is_file():
            outcome.notes.append(f"rendered at --ss {case.ss}; the golden was blessed at --ss {blessed_ss}")
        outcomes.append(outcome)
    result = SuiteResult(outcomes, current, forced=forced)
    ok_effects = loaded - {c.effect for c in cases if c.problem}
    result.stale = _stale(golden_dir, cases, ok_effects)
    if update:
        with Manifest.updating(golden_dir) as fresh:  # another run may have blessed since we read it
            _apply_update(result, fresh, golden_dir)
    reported = [o for o in outcomes if o.status in REPORTED]
    report = Report(Path(report_dir) if report_dir is not None else default_report_dir())
    report.reset()  # a report shows this run only
    for o in reported:
        report.add(o)
    if reported or always_report:
        result.report = report.write_index()
    return result


def _apply_update(result: SuiteResult, manifest: Manifest, golden_dir: Path) -> None:
    for o in result.outcomes:
        extra: dict[str, Any] = {k: o.details[k] for k in ("size", "time", "frames") if k in o.details}
        if o.details.get("ss", 1) != 1:
            extra["ss"] = o.details["ss"]  # a plain run renders this golden supersampled again
        if o.status in REPORTED and o.rendered.error is None and o.rendered.image is not None:
            bless(o, manifest, extra)
        elif o.status == "passed" and o.key not in manifest.goldens and o.golden.is_file():
            manifest.record(o.key, o.golden, result.renderer, extra)
    for path in result.stale:
        path.unlink(missing_ok=True)
        manifest.forget(path.relative_to(golden_dir).with_suffix("").as_posix())
        result.removed.append(path)
    for key in [k for k in manifest.goldens if not golden_path(golden_dir, k).is_file()]:
        manifest.forget(key)


@dataclass
class Drift:
    key: str
    renders: int
    max_diff: int
    share_differing: float
    rms: float
    error: str | None = None


def measure_drift(cases: Sequence[Case], repeats: int, jobs: int = 1) -> list[Drift]:
    """Render every case `repeats` times serially, and as many again across `jobs` processes when
    jobs > 1, and measure how far each render strays from the first: the calibration of tolerances."""
    runs = [render_cases(cases, 1) for _ in range(max(1, repeats))]
    if jobs > 1:
        runs += [render_cases(cases, jobs) for _ in range(max(1, repeats))]
    found = []
    for i, case in enumerate(cases):
        first = runs[0][i]
        if first.image is None:
            found.append(Drift(case.key, len(runs), 0, 0.0, 0.0, first.error))
            continue
        worst, share, rms = 0, 0.0, 0.0
        for run in runs[1:]:
            other = run[i].image
            if other is None or other.shape != first.image.shape:
                found_err = run[i].error or "size changed between renders"
                found.append(Drift(case.key, len(runs), 255, 1.0, 255.0, found_err))
                break
            d = difference(other, first.image)
            per_pixel = d.max(axis=2)
            worst = max(worst, int(per_pixel.max()))
            share = max(share, float(np.count_nonzero(per_pixel)) / per_pixel.size)
            rms = max(rms, float(np.sqrt(np.mean(d.astype(np.float64) ** 2))))
        else:
            found.append(Drift(case.key, len(runs), worst, share, rms))
    return found


def suggested_tolerance(drifts: Sequence[Drift]) -> Tolerance:
    """About twice the worst drift measured; the defaults where they are looser than that."""
    base = Tolerance()
    worst = max((d.max_diff for d in drifts if d.error is None), default=0)
    rms = max((d.rms for d in drifts if d.error is None), default=0.0)
    share = max((d.share_differing for d in drifts if d.error is None), default=0.0)
    return Tolerance(channel=max(base.channel, 2 * worst), share=min(base.share, max(0.0, 1.0 - 2 * share)),
                     max=max(base.max, 2 * worst), rms=max(base.rms, round(2 * rms, 3)))

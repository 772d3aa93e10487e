"""pytest plugin (entry point `pytest11`): golden-image tests for your own effects.

    def test_my_look(fxlab_snapshot):
        fxlab_snapshot.check("effects/glow", "warm")   # renders, compares with golden/glow/warm.png

The fixture renders through the same path and gates as `fxlab snapshot`, honours the effect's
and the preset's `snapshot:` settings, writes failure artefacts into the same HTML report and
blesses goldens with `--fxlab-update-goldens`. It is loaded into every pytest run of an
environment with fxlab installed, so this module imports nothing heavy: numpy and GL load only
when a test uses the fixture, and without a GL context those tests skip (or fail where
FXLAB_REQUIRE_GL is set) instead of breaking the run. Worked example: docs/testing.md.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    import numpy as np

    from fxlab.project import Project
    from fxlab.testing.golden import Outcome
    from fxlab.testing.settings import Case

DEFAULT_REPORT = Path("out") / "snapshot-report"


class SnapshotAdvisory(UserWarning):
    """A golden differs on a renderer that did not bless it: reported, not failed."""


@dataclass
class _State:
    report_dir: Path
    update: bool
    force: bool
    golden_dir: str
    reported: int = 0
    started: bool = False  # the fixture was used in this run (so the report was cleared)


_STATE = pytest.StashKey[_State]()


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("fxlab", "fxlab golden images")
    group.addoption("--fxlab-update-goldens", action="store_true", default=False,
                    help="write renders that fail or have no golden as the new goldens")
    group.addoption("--fxlab-force", action="store_true", default=False,
                    help="with --fxlab-update-goldens: bless even on a renderer other than the reference")
    group.addoption("--fxlab-accept-renderer", action="store_true", default=False,
                    help="let goldens blessed on another renderer be advisory on the reference rasterizer too")
    group.addoption("--fxlab-report", metavar="DIR", default=None,
                    help=f"folder for the snapshot report and failure images (default: <rootdir>/{DEFAULT_REPORT})")
    parser.addini("fxlab_golden_dir", "golden image folder, relative to the rootdir "
                  "(default: a 'golden' folder beside each test file)", default="")


def pytest_configure(config: pytest.Config) -> None:
    raw = config.getoption("--fxlab-report")
    root = Path(raw) if raw else Path(config.rootpath) / DEFAULT_REPORT
    config.stash[_STATE] = _State(root.resolve(), bool(config.getoption("--fxlab-update-goldens")),
                                  bool(config.getoption("--fxlab-force")), str(config.getini("fxlab_golden_dir")))


def _is_worker(config: pytest.Config) -> bool:
    return hasattr(config, "workerinput")  # a pytest-xdist worker: the controller owns the index


def _start_report(config: pytest.Config, state: _State) -> None:
    """At the first use of the fixture in a run: clear the last run's artefacts from the report.

    Runs that never use the fixture never touch the folder (it is also `fxlab snapshot`'s). Under
    pytest-xdist workers leave clearing alone, so that none deletes what another has written.
    """
    if state.started:
        return
    state.started = True
    if not _is_worker(config) and state.report_dir.is_dir():
        from fxlab.testing.report import Report

        Report(state.report_dir).reset()


def pytest_sessionfinish(session: pytest.Session) -> None:
    state = session.config.stash[_STATE]
    if _is_worker(session.config) or not state.report_dir.is_dir():
        return
    if state.reported or (state.started and any(state.report_dir.rglob("metrics.json"))):
        from fxlab.testing.report import Report

        Report(state.report_dir, "fxlab snapshot report (pytest)").write_index()


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
    state = config.stash[_STATE]
    index = state.report_dir / "index.html"
    if state.reported and index.is_file():
        terminalreporter.write_line(f"fxlab snapshot report: {index} ({state.reported} image(s) reported)")


def _project(config: pytest.Config) -> Project:
    """The fxlab project of this run: $FXLAB_PROJECT, else the one found from pytest's rootdir upward."""
    from fxlab.project import current_project, discover

    return current_project() if os.environ.get("FXLAB_PROJECT") else discover(Path(config.rootpath))


class Snapshot:
    """What the `fxlab_snapshot` fixture gives a test: render effects and compare them with goldens."""

    def __init__(self, request: pytest.FixtureRequest, state: _State) -> None:
        self._request = request
        self._state = state
        _start_report(request.config, state)
        self.test_dir = Path(request.path).parent
        self.project = _project(request.config)
        if state.golden_dir:
            self.golden_dir = Path(request.config.rootpath) / state.golden_dir
        elif self.project.config is not None:  # a project file names the golden folder
            self.golden_dir = self.project.golden_dir
        else:
            self.golden_dir = self.test_dir / "golden"
        self._default_size = self.project.snapshot.size

    # -- rendering ---------------------------------------------------------------------------

    def _gl(self) -> Any:
        from fxlab.gl.context import GLUnavailable
        from fxlab.runtime.render import shared_context

        try:
            return shared_context()
        except GLUnavailable as exc:
            if os.environ.get("FXLAB_REQUIRE_GL"):
                pytest.fail(f"FXLAB_REQUIRE_GL is set but there is no GL context: {exc}", pytrace=False)
            pytest.skip(f"no GL context: {exc}")

    def _effect_ref(self, effect: str | Path) -> str | Path:
        local = self.test_dir / effect
        return local if (local / "effect.yaml").is_file() or local.name == "effect.yaml" else effect

    def cases(self, effect: str | Path, preset: str | None = None, *, size: tuple[int, int] | None = None,
              tolerance: dict[str, Any] | None = None) -> list[Case]:
        """The cases `fxlab snapshot` would render for this effect and preset (several if it lists times)."""
        from dataclasses import replace

        from fxlab.app.opening import find_preset, open_effect
        from fxlab.testing.settings import DEFAULT_SIZE, DEFAULTS_CASE, Case, effect_settings, preset_cases

        eff = open_effect(self._effect_ref(effect), project=self.project).effect
        base_size, tol = effect_settings(eff, self._default_size or DEFAULT_SIZE)
        if preset is None:
            cases = [Case(eff.name, eff.root, None, None, DEFAULTS_CASE, base_size, tolerance=tol)]
        else:
            local = self.test_dir / preset
            path = find_preset(eff, str(local) if local.is_file() else preset)
            cases = preset_cases(eff, path.stem, path, base_size, tol)
        if size is not None:
            cases = [replace(c, size=size) for c in cases]
        if tolerance:
            cases = [replace(c, tolerance=c.tolerance.updated(tolerance, lambda key: f"tolerance={tolerance!r}"))
                     for c in cases]
        return cases

    def render(self, effect: str | Path, preset: str | None = None, *, size: tuple[int, int] | None = None,
               time: float | None = None, frames: int | None = None) -> np.ndarray:
        """One render as RGBA uint8 in GL order (row 0 at the bottom); fails the test on any error."""
        from dataclasses import replace

        from fxlab.testing.runner import render_case

        case = self.cases(effect, preset, size=size)[0]
        case = replace(case, time=case.time if time is None else time, frames=case.frames if frames is None else frames)
        rendered = render_case(case, ctx=self._gl())
        if rendered.error is not None or rendered.image is None:
            pytest.fail(f"{case.key}: render failed: {rendered.error}", pytrace=False)
        return rendered.image

    # -- comparing ---------------------------------------------------------------------------

    def check(self, effect: str | Path, preset: str | None = None, *, name: str | None = None,
              size: tuple[int, int] | None = None, tolerance: dict[str, Any] | None = None) -> list[Outcome]:
        """Render every case of `effect` x `preset` and compare each with `<golden dir>/<name>.png`.

        `name` defaults to `<effect>/<preset>` (with the time/frame suffix of each case); the
        tolerance defaults to the effect's and preset's settings, and `tolerance` overrides keys.
        """
        from dataclasses import replace

        from fxlab.testing.manifest import Manifest
        from fxlab.testing.runner import render_case

        ctx = self._gl()
        outcomes = []
        for case in self.cases(effect, preset, size=size, tolerance=tolerance):
            key = case.key if name is None else name + case.name.removeprefix(case.preset or case.name)
            case = replace(case, ss=Manifest(self.golden_dir).ss_for(key))  # as the golden was blessed
            rendered = render_case(case, ctx=ctx)
            details = {"effect": case.effect, "preset": case.preset, "case": case.name, "time": case.time,
                       "frames": case.frames, "size": list(case.size), "test": self._request.node.nodeid,
                       "ss": case.ss}
            outcomes.append(self._judge(key, rendered, case.tolerance, details))
        self._conclude(outcomes)
        return outcomes

    def assert_matches(self, image: np.ndarray, name: str, *, tolerance: dict[str, Any] | None = None) -> Outcome:
        """Compare any image you rendered yourself (GL order, uint8 or 0..1 floats) with `<name>.png`."""
        from fxlab.gl.context import renderer_info
        from fxlab.testing.compare import Tolerance, as_rgba8
        from fxlab.testing.runner import Rendered

        tol = Tolerance().updated(tolerance, lambda key: f"tolerance={tolerance!r}") if tolerance else Tolerance()
        rendered = Rendered(name, as_rgba8(image), renderer=renderer_info(self._gl()).as_dict())
        outcome = self._judge(name, rendered, tol, {"test": self._request.node.nodeid})
        self._conclude([outcome])
        return outcome

    def _judge(self, key: str, rendered: Any, tol: Any, details: dict[str, Any]) -> Outcome:
        from fxlab.testing.golden import REPORTED, bless, golden_path, judge
        from fxlab.testing.manifest import Blessing, Manifest
        from fxlab.testing.report import Report

        manifest = Manifest(self.golden_dir)
        manifest.accept_renderer = manifest.accept_renderer or bool(
            self._request.config.getoption("--fxlab-accept-renderer"))
        outcome = judge(key, rendered, golden_path(self.golden_dir, key), tol, manifest, details)
        if self._state.update and outcome.status in REPORTED and rendered.error is None:
            allowed, why = manifest.may_bless(Blessing.from_info(rendered.renderer))
            if not allowed and not self._state.force:
                pytest.fail(f"refusing to update {outcome.golden}: {why}; pass --fxlab-force to bless anyway",
                            pytrace=False)
            with Manifest.updating(self.golden_dir) as fresh:  # other xdist workers may bless too
                extra: dict[str, Any] = {k: details[k] for k in ("size", "time", "frames") if k in details}
                if details.get("ss", 1) != 1:
                    extra["ss"] = details["ss"]
                bless(outcome, fresh, extra)
        elif outcome.status in REPORTED:
            Report(self._state.report_dir).add(outcome)
            self._state.reported += 1
        return outcome

    def _conclude(self, outcomes: list[Outcome]) -> None:
        for o in outcomes:
            if o.status == "advisory":
                warnings.warn(SnapshotAdvisory(f"{o.key}: {'; '.join(o.reasons)} ({o.advisory})"), stacklevel=3)
        failing = [o for o in outcomes if o.failing]
        if failing:
            where = self._state.report_dir / "index.html"
            lines = [f"{o.key} {o.status}: " + "; ".join(o.reasons) for o in failing]
            lines.append(f"artefacts: {self._state.report_dir} (index {where} at the end of the run); "
                         "bless with --fxlab-update-goldens")
            pytest.fail("\n".join(lines), pytrace=False)


@pytest.fixture
def fxlab_snapshot(request: pytest.FixtureRequest) -> Snapshot:
    """Render effects and compare them with golden images (see fxlab.testing.plugin.Snapshot)."""
    return Snapshot(request, request.config.stash[_STATE])

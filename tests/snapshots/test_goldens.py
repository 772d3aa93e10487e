"""The golden-image suite of the shipped effects, and the meta-test that keeps it complete.

Every effect under effects/ has at least one preset, every case a preset declares has a golden
blessed on the reference rasterizer (recorded in tests/golden/manifest.json), no golden is left
over, every render matches its golden, and no float target holds NaN or Inf. An effect added
without goldens fails here with the command that blesses them.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest

from fxlab.effects import EffectError, load_effect
from fxlab.testing.settings import Case, effect_cases, effect_presets

REPO_ROOT = Path(__file__).resolve().parents[2]
GOLDEN = REPO_ROOT / "tests" / "golden"
REPORT = REPO_ROOT / "out" / "snapshot-report"


def _shipped() -> dict[str, Path]:
    base = REPO_ROOT / "effects"
    return {p.name: p for p in sorted(base.iterdir()) if (p / "effect.yaml").is_file()} if base.is_dir() else {}


def _cases() -> list[Case]:
    """Collected without raising: an effect that does not load is one failing case."""
    found: list[Case] = []
    for name, folder in _shipped().items():
        try:
            found += effect_cases(load_effect(folder))
        except EffectError as exc:
            found.append(Case(name, folder, None, None, "(effect)", problem=str(exc)))
    return found


SHIPPED = _shipped()
CASES = _cases()
BLESS = "run `fxlab snapshot --update {effect}` on the reference rasterizer (Mesa llvmpipe) to bless it"


def _manifest() -> dict[str, dict[str, object]]:
    path = GOLDEN / "manifest.json"
    return dict(json.loads(path.read_text())["goldens"]) if path.is_file() else {}


def test_effects_are_shipped() -> None:
    assert {"lookdev", "iris"} <= set(SHIPPED)


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_every_shipped_effect_has_a_preset(name: str) -> None:
    effect = load_effect(SHIPPED[name])
    presets = effect_presets(effect)
    assert presets, f"effect '{name}' has no presets: add presets/{name}/default.yaml"


@pytest.mark.parametrize("case", CASES, ids=[c.key for c in CASES])
def test_every_case_has_a_blessed_golden(case: Case) -> None:
    assert case.problem is None, case.problem
    golden = GOLDEN / f"{case.key}.png"
    assert golden.is_file(), f"no golden {golden.relative_to(REPO_ROOT)}: " + BLESS.format(effect=case.effect)
    record = _manifest().get(case.key)
    assert record is not None, f"{case.key} is not in tests/golden/manifest.json: " + BLESS.format(effect=case.effect)
    assert "llvmpipe" in str(record["renderer"]), f"{case.key} was blessed on {record['renderer']}, not llvmpipe"
    assert record["size"] == list(case.size), (f"{case.key} was blessed at {record['size']}, the case renders "
                                               f"{list(case.size)}: " + BLESS.format(effect=case.effect))


def test_no_golden_is_left_over() -> None:
    wanted = {GOLDEN / f"{c.key}.png" for c in CASES}
    extra = sorted(p.relative_to(REPO_ROOT).as_posix() for p in GOLDEN.rglob("*.png") if p not in wanted)
    assert not extra, (f"goldens no case renders (removed or renamed presets): {extra}; "
                       "`fxlab snapshot --update` drops them")


@pytest.fixture(scope="module")
def suite() -> dict[str, object]:
    from fxlab.testing.suite import run_suite

    result = run_suite([str(f) for f in SHIPPED.values()], golden_dir=GOLDEN, report_dir=REPORT)
    return {o.key: o for o in result.outcomes}


@pytest.mark.gl
@pytest.mark.parametrize("case", CASES, ids=[c.key for c in CASES])
def test_render_matches_its_golden(case: Case, suite: dict[str, object]) -> None:
    from fxlab.testing.golden import Outcome

    outcome = suite[case.key]
    assert isinstance(outcome, Outcome)
    if outcome.status == "advisory":
        warnings.warn(f"{case.key}: {'; '.join(outcome.reasons)} (advisory: {outcome.advisory})", stacklevel=1)
        return
    hint = f"; report: {REPORT / 'index.html'}" if outcome.status in ("failed", "new") else ""
    assert outcome.status == "passed", f"{case.key} {outcome.status}: " + "; ".join(outcome.reasons) + hint


@pytest.mark.gl
@pytest.mark.parametrize("case", CASES, ids=[c.key for c in CASES])
def test_float_targets_hold_no_nan_or_inf(case: Case) -> None:
    from fxlab.app.opening import load_values
    from fxlab.runtime.frame import FrameInputs
    from fxlab.testing.finite import non_finite_targets

    assert case.problem is None, case.problem
    effect = load_effect(case.effect_root)
    values, _ = load_values(effect, str(case.preset_path)) if case.preset_path else ({}, [])
    problems, checked = non_finite_targets(effect, values, case.size, FrameInputs(time=case.time), case.frames)
    assert checked, "no float target was checked"  # the output is always promoted to a float target
    assert not problems, f"{case.key}:\n" + "\n".join(problems)

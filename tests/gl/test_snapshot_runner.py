"""The snapshot runner and settings on real renders: determinism, --jobs, times and frames, overrides."""

from __future__ import annotations

from pathlib import Path
from textwrap import dedent

import numpy as np
import pytest

from fxlab import imageio
from fxlab.effects import load_effect
from fxlab.testing.compare import Tolerance
from fxlab.testing.finite import non_finite_targets
from fxlab.testing.runner import render_cases
from fxlab.testing.settings import Case, effect_cases, snapshot_problems
from fxlab.testing.suite import collect_cases, measure_drift, run_suite, suggested_tolerance

pytestmark = pytest.mark.gl

ANIMATED = """\
in vec2 v_uv;
out vec4 fragColor;
uniform float u_time;
uniform int u_frame;
uniform float speed = 0.5;  // @range(0, 2)
void main() { fragColor = vec4(fract(u_time * speed), float(u_frame) / 8.0, v_uv.x, 1.0); }
"""


def _effect(root: Path, name: str = "anim", yaml_extra: str = "", frag: str = ANIMATED) -> Path:
    folder = root / name
    (folder / "presets").mkdir(parents=True)
    (folder / "effect.yaml").write_text(f"description: test effect\n{yaml_extra}passes:\n"
                                        "  - name: main\n    fragment: main.frag\n")
    (folder / "main.frag").write_text(frag)
    return folder


def _preset(folder: Path, name: str, body: str = "") -> Path:
    path = folder / "presets" / f"{name}.yaml"
    path.write_text(f"effect: {folder.name}\nversion: 1\n{dedent(body)}values: {{speed: 0.5}}\n")
    return path


def _two_effects() -> list[Case]:
    """lookdev's presets and two of the eye's (its seven multi-pass cases would only add time)."""
    cases, _ = collect_cases(["iris", "lookdev"])
    return [c for c in cases if c.key not in {f"iris/{n}" for n in ("blue", "brown", "dilated", "side_light", "photo")}]

def test_jobs_render_exactly_what_a_serial_run_renders() -> None:
    cases = _two_effects()
    serial = render_cases(cases, jobs=1)
    parallel = render_cases(cases, jobs=2)
    assert [r.key for r in parallel] == [c.key for c in cases]
    for a, b in zip(serial, parallel, strict=True):
        assert a.error is None and b.error is None
        assert a.image is not None and b.image is not None and np.array_equal(a.image, b.image)
        assert a.renderer == b.renderer


def test_drift_between_renders_and_processes_fits_twice_within_the_defaults() -> None:
    cases = _two_effects()
    drifts = measure_drift(cases, repeats=2, jobs=2)
    assert [d.renders for d in drifts] == [4] * len(cases) and not any(d.error for d in drifts)
    defaults = Tolerance()
    for d in drifts:  # the defaults must be at least about twice the measured drift
        assert 2 * d.max_diff <= defaults.channel and 2 * d.rms <= defaults.rms, d
        assert 2 * d.share_differing <= 1 - defaults.share, d
    assert suggested_tolerance(drifts) == defaults


def test_times_and_frames_a_preset_declares_become_cases(tmp_path: Path) -> None:
    folder = _effect(tmp_path)
    _preset(folder, "still")
    _preset(folder, "moving", """\
        snapshot:
          size: [32, 16]
          times: [0, 1.5]
          frames: [1, 3]
        """)
    cases = effect_cases(load_effect(folder))
    assert [c.name for c in cases] == ["moving@t0-f1", "moving@t0-f3", "moving@t1.5-f1", "moving@t1.5-f3", "still"]
    assert {c.size for c in cases} == {(32, 16), (128, 128)}
    images = {c.name: r.image for c, r in zip(cases, render_cases(cases), strict=True)}
    red = {k: int(v[0, 0, 0]) for k, v in images.items() if v is not None}
    green = {k: int(v[0, 0, 1]) for k, v in images.items() if v is not None}
    # u_time: the first frame is at the declared time, each further frame 1/60 s later
    assert red["moving@t0-f1"] == 0 and red["moving@t1.5-f1"] == round(255 * 0.75)
    assert red["moving@t1.5-f3"] == round(255 * ((1.5 + 2 / 60) * 0.5 % 1.0))
    # u_frame counts the frames run: 3 frames end on frame index 2
    assert green["moving@t0-f1"] == 0 and green["moving@t0-f3"] == round(255 * 2 / 8)
    assert images["moving@t0-f1"].shape == (16, 32, 4)


def test_bad_settings_fail_their_case_naming_file_and_line(tmp_path: Path) -> None:
    folder = _effect(tmp_path)
    path = _preset(folder, "typo", """\
        snapshot:
          tolerence: {rms: 2}
        """)
    _preset(folder, "fine")
    _preset(folder, "sizes", "snapshot: {size: [0, 12]}\n")
    cases = {c.name: c for c in effect_cases(load_effect(folder))}
    assert cases["fine"].problem is None
    assert cases["typo"].problem == (f"{path}:4: unknown preset snapshot key 'tolerence'; did you mean 'tolerance'?")
    assert "snapshot 'size' must be a whole number or [width, height]" in (cases["sizes"].problem or "")
    # what `fxlab check` reports: the same messages, the fine preset and the effect's defaults silent
    assert snapshot_problems(load_effect(folder)) == [cases["sizes"].problem, cases["typo"].problem]

    bad_effect = _effect(tmp_path, "bad", yaml_extra="snapshot:\n  size: 64\n  tolerance: {share: 2}\n")
    _preset(bad_effect, "p")
    [case] = effect_cases(load_effect(bad_effect))
    assert case.problem is not None and case.problem.startswith(f"{bad_effect / 'effect.yaml'}:4: tolerance 'share'")
    assert snapshot_problems(load_effect(bad_effect)) == [case.problem]


def test_effect_and_preset_tolerances_override_the_defaults(tmp_path: Path) -> None:
    golden = tmp_path / "golden"
    folder = _effect(tmp_path, "loose", yaml_extra="snapshot:\n  size: 24\n  tolerance: {channel: 12, rms: 12}\n")
    _preset(folder, "a")
    _preset(folder, "b", "snapshot:\n  tolerance: {rms: 0.5}\n")
    first = run_suite([str(folder)], golden_dir=golden, update=True, report_dir=tmp_path / "rep")
    assert first.counts()["updated"] == 2
    for name in ("a", "b"):  # shift every blessed pixel by 10 levels
        png = golden / "loose" / f"{name}.png"
        img = np.rint(imageio.load_image(png) * 255).astype(np.uint8)
        img[..., :3] = np.clip(img[..., :3].astype(int) + 10, 0, 255).astype(np.uint8)
        imageio.save_png(png, img)
    result = run_suite([str(folder)], golden_dir=golden, report_dir=tmp_path / "rep")
    status = {o.key: o.status for o in result.outcomes}
    assert status == {"loose/a": "passed", "loose/b": "failed"}  # b's rms 0.5 overrides the effect's 12
    b = next(o for o in result.outcomes if o.key == "loose/b")
    assert b.tolerance == Tolerance(channel=12, share=0.9995, max=32, rms=0.5)
    assert any("RMS" in r for r in b.reasons) and "hand" in " ".join(b.notes)  # golden replaced outside --update


def test_an_effect_that_does_not_load_fails_alone(tmp_path: Path) -> None:
    good = _effect(tmp_path, "good")
    _preset(good, "p")
    broken = _effect(tmp_path, "broken")
    (broken / "effect.yaml").write_text("passes:\n  - name: main\n    fragment: missing.frag\n")
    golden = tmp_path / "golden"
    run_suite([str(good)], golden_dir=golden, update=True, report_dir=tmp_path / "rep")
    result = run_suite([str(good), str(broken)], golden_dir=golden, report_dir=tmp_path / "rep")
    status = {o.key: o.status for o in result.outcomes}
    assert status == {"good/p": "passed", "broken/(effect)": "failed"}
    failed = next(o for o in result.outcomes if o.status == "failed")
    assert "missing.frag" in failed.reasons[0]
    assert result.report is not None and result.report.is_file()


def test_nan_and_inf_are_found_in_float_targets_and_in_the_output(tmp_path: Path) -> None:
    folder = tmp_path / "nan"
    folder.mkdir()
    (folder / "effect.yaml").write_text(dedent("""\
        resources:
          tmp: {kind: 2d, format: rgba16f}
        passes:
          - name: a
            fragment: a.frag
            writes: [tmp]
          - name: b
            fragment: b.frag
            reads: {u_tmp: tmp}
        """))
    (folder / "a.frag").write_text("in vec2 v_uv; out vec4 fragColor; uniform float zero = 0.0;\n"
                                   "void main() { fragColor = vec4(v_uv, 0.0, 1.0);\n"
                                   "  if (v_uv.x > 0.9 && v_uv.y > 0.9) fragColor.r = log(zero - 1.0); }\n")
    (folder / "b.frag").write_text("in vec2 v_uv; out vec4 fragColor; uniform sampler2D u_tmp;\n"
                                   "uniform float zero = 0.0; uniform bool divide = true;\n"
                                   "void main() { fragColor = vec4(texture(u_tmp, v_uv).gb, 0.0, 1.0);\n"
                                   "  if (divide && v_uv.x < 0.1) fragColor.g = 1.0 / zero; }\n")
    effect = load_effect(folder)
    problems, checked = non_finite_targets(effect, {}, (40, 40))
    assert checked == ["a:tmp", "b:output"]
    assert len(problems) == 2
    assert problems[0].startswith("frame 0: pass 'a' wrote 16 non-finite values (16 NaN, 0 Inf)")
    assert "to 'tmp'" in problems[0]
    assert problems[1].startswith("frame 0: pass 'b' wrote 160 non-finite values (0 NaN, 160 Inf)")
    # with the division switched off only the NaN in the intermediate target remains
    assert non_finite_targets(effect, {"divide": False}, (40, 40))[0] == problems[:1]



# llvmpipe caps a shader's loop iterations (65535 in all), so a truly endless loop ends there; a
# long loop on a big target is what hangs a software rasterizer for minutes (and a real endless
# loop on a hardware driver). This one takes about a minute at 512x512 on llvmpipe with 2 cores.
SLOW = """\
in vec2 v_uv;
out vec4 fragColor;
uniform int count = 60000;  // @range(1, 65535)
void main() {
  float acc = v_uv.x;
  for (int i = 0; i < count; i++) acc = sin(acc * 1.7 + v_uv.y);
  fragColor = vec4(acc, 0.0, 0.0, 1.0);
}
"""


def test_a_case_past_its_timeout_fails_alone_and_its_worker_is_replaced(tmp_path: Path) -> None:
    good = _effect(tmp_path, "good")
    _preset(good, "a")
    _preset(good, "b")
    slow = _effect(tmp_path, "slow", yaml_extra="snapshot: {size: 512}\n", frag=SLOW)
    cases, _ = collect_cases([str(good), str(slow)])
    cases = [cases[0], cases[2], cases[1]]  # good/a, slow/defaults, good/b: the slow one in the middle
    started: list[str] = []
    done: list[str] = []
    results = render_cases(cases, jobs=1, timeout=1.5, on_start=lambda i, c: started.append(c.key),
                           on_done=lambda i, c, r: done.append(c.key))
    assert [r.key for r in results] == ["good/a", "slow/defaults", "good/b"] == started == done
    assert results[0].error is None and results[2].error is None  # the case after it ran in a new worker
    assert results[1].error is not None and "timed out after 1.5 s" in results[1].error
    assert results[0].image is not None and results[2].image is not None
    assert np.array_equal(results[0].image, render_cases(cases[:1])[0].image)  # same as in-process

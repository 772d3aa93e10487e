"""The workbench's session without a window: live reload rules on the real renderer and watcher.

Runs on the headless EGL context, so these checks hold even where no X server is available.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from fxlab.app.session import Session
from fxlab.live.policy import ReloadPlan
from tests.ui.kit import copy_effect

pytestmark = [pytest.mark.ui, pytest.mark.gl]


@pytest.fixture
def session(gl_ctx: Any, tmp_path: Path) -> Iterator[Session]:
    s = Session(gl_ctx, copy_effect(tmp_path / "fx"), size=(96, 64))
    assert s.render(), [str(e) for e in s.log.entries]
    yield s
    s.close()


def poll_until(s: Session, done: Callable[[ReloadPlan], bool], timeout: float = 5.0) -> ReloadPlan:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        plan = s.poll()
        if plan is not None and done(plan):
            return plan
        time.sleep(0.02)
    raise AssertionError("no matching reload within the timeout")


def output(s: Session) -> np.ndarray:
    s.render()
    assert s.renderer is not None
    return s.renderer.output_image().astype(np.int16)


def test_a_missing_include_keeps_the_last_good_image_until_the_file_appears(session: Session) -> None:
    root = session.effect.root
    good = output(session)
    frag = root / "lookdev.frag"
    frag.write_text(frag.read_text().replace('#include "common/lighting.glsl"\n',
                                             '#include "common/lighting.glsl"\n#include "common/tint.glsl"\n', 1)
                    .replace("fragColor = vec4(color, 1.0);", "fragColor = vec4(tint(color), 1.0);"))
    poll_until(session, lambda p: p.effect)
    assert session.broken and any("tint.glsl" in str(e) for e in session.errors)
    assert np.array_equal(output(session), good)
    (root / "common" / "tint.glsl").write_text("vec3 tint(vec3 c) { return c.bgr; }\n")
    plan = poll_until(session, lambda p: p.effect)
    assert "retrying the broken effect" in plan.reasons[0]
    assert not session.broken
    ball = output(session)[26:38, 42:54]
    assert np.abs(ball[..., 0] - good[26:38, 42:54, 2]).max() <= 1  # the ball's channels swapped by the include
    assert np.abs(ball[..., 2] - good[26:38, 42:54, 0]).max() <= 1
    (root / "common" / "tint.glsl").write_text("vec3 tint(vec3 c) { return c * 0.5; }\n")
    plan = poll_until(session, lambda p: p.effect)  # now a real dependency: followed by the include graph
    assert plan.reasons == ["common/tint.glsl changed (pass main)"]


def test_an_effect_that_starts_broken_opens_and_builds_once_fixed(gl_ctx: Any, tmp_path: Path) -> None:
    root = copy_effect(tmp_path / "fx")
    frag = root / "lookdev.frag"
    good = frag.read_text()
    frag.write_text(good.replace("vec3 V = -dir;", "vec3 V = -nope;"))
    s = Session(gl_ctx, root, size=(64, 48))
    try:
        assert s.renderer is None and s.broken and not s.render()
        line = good.splitlines().index(next(ln for ln in good.splitlines() if "vec3 V = -dir;" in ln)) + 1
        assert any(e.location == f"lookdev.frag:{line}" for e in s.errors)
        frag.write_text(good)
        poll_until(s, lambda p: p.effect)
        assert s.renderer is not None and s.render() and not s.errors
    finally:
        s.close()


def test_a_changed_texture_file_is_read_again(session: Session) -> None:
    session.model.set("mapAmount", 1.0)  # albedo = base colour x map
    before = output(session)
    tex = session.effect.root / "textures" / "checker.png"
    Image.new("RGB", (8, 8), (0, 255, 0)).save(tex)
    plan = poll_until(session, lambda p: bool(p.textures))
    assert plan.reasons == ["textures/checker.png changed (texture)"]
    after = output(session)
    ball = (slice(24, 40), slice(40, 56))
    assert after[ball][..., 0].mean() < before[ball][..., 0].mean() - 20  # a green map: the red is gone


def test_an_effect_yaml_edit_reloads_and_resets_the_camera(session: Session) -> None:
    yaml = session.effect.root / "effect.yaml"
    session.model.set("stage", False)  # the plain ball on the gradient: its size is the bright pixels
    session.camera.orbit(40, 0)
    before = output(session)
    yaml.write_text(yaml.read_text().replace("distance: 8.0", "distance: 14.0"))
    plan = poll_until(session, lambda p: p.effect)
    assert plan.reasons == ["effect.yaml changed"]
    assert session.camera.distance == 14.0 and session.camera.yaw == 25
    after = output(session)
    assert (after[..., :3].max(axis=2) > 60).sum() < (before[..., :3].max(axis=2) > 60).sum() * 0.6  # smaller
    session.model.set("stage", True)


def test_values_survive_and_passes_can_be_switched_off(session: Session) -> None:
    session.model.set("keyIntensity", 3.0)
    lit = output(session)
    frag = session.effect.root / "lookdev.frag"
    frag.write_text(frag.read_text() + "\n// a comment changes the content\n")
    poll_until(session, lambda p: p.effect)
    assert session.model.get("keyIntensity") == 3.0
    assert np.array_equal(output(session), lit)
    session.disabled.add("main")
    assert output(session).max() == 0  # the only pass off: the output is cleared
    session.disabled.clear()
    assert np.array_equal(output(session), lit)


def test_render_size_and_screenshot(session: Session, tmp_path: Path) -> None:
    assert session.resize((40, 30))
    assert output(session).shape[:2] == (30, 40)
    assert not session.resize((0, 30)) and session.size == (40, 30)
    assert any("cannot render at 0x30" in e.text for e in session.log.entries)
    shot = session.screenshot(tmp_path / "shot.png")
    assert shot is not None and Image.open(shot).size == (40, 30)


def test_nothing_rerenders_when_nothing_changed(session: Session) -> None:
    n = session.rendered_frames
    assert not session.render() and session.rendered_frames == n
    session.camera.zoom(0.9)
    assert session.render()
    session.model.set("wrap", 0.3)
    assert session.render() and session.rendered_frames == n + 2


def test_build_errors_become_one_entry_per_diagnostic() -> None:
    from fxlab.app.logbook import parse_messages

    root = "/work/fx"
    msgs = ["pass 'main': shader build failed:\n/work/fx/main.frag:12: error: `x' undeclared\n"
            "/work/fx/common/a.glsl:3: warning: unused\nerror: link failed",
            "/work/fx/effect.yaml:7: unknown key 'pases'"]
    entries = parse_messages(msgs, lambda p: p.removeprefix(root + "/"))
    assert [(e.level, e.location, e.text) for e in entries] == [
        ("error", None, "pass 'main': shader build failed"),
        ("error", "main.frag:12", "`x' undeclared"),
        ("warning", "common/a.glsl:3", "warning: unused"),
        ("error", None, "error: link failed"),
        ("error", "effect.yaml:7", "unknown key 'pases'"),
    ]


def test_an_edit_without_a_render_yet_is_pending(session: Session) -> None:
    assert not session.needs_render()
    session.model.set("wrap", 0.35)  # what a key press or a hook command does between frames
    assert session.needs_render()  # the frame loop must not sleep before drawing it
    assert session.render() and not session.needs_render()


def test_pooled_resources_are_named_together() -> None:
    from fxlab.ui.panels import pooled_with

    a, b = object(), object()
    textures = {"env": a, "blurX": b, "blurY": a, "depth": object()}
    assert pooled_with(textures, "env") == ["blurY"] and pooled_with(textures, "blurX") == []
    assert pooled_with(textures, "missing") == []


def test_save_without_a_preset_says_how(session: Session) -> None:
    assert session.model.preset_name is None
    assert session.save_preset() is None
    assert "press Save as" in session.log.entries[-1].text


def test_opening_compiles_each_pass_once(gl_ctx: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The active flags come from the renderer's own programs, not from a second compile."""
    from fxlab.gl import program
    from fxlab.runtime import executor, introspect

    built: list[str] = []

    def counting(ctx: Any, vertex: Any, fragment: Any, geometry: Any = None) -> Any:
        built.append(fragment.files[0])
        return program.build_program(ctx, vertex, fragment, geometry)

    monkeypatch.setattr(executor, "build_program", counting)
    monkeypatch.setattr(introspect, "build_program", counting)
    s = Session(gl_ctx, copy_effect(tmp_path / "fx"), size=(32, 32), watch=False)
    try:
        assert len(built) == len(s.effect.spec.passes)
        monkeypatch.undo()
        separately, note = introspect.mark_effect_active(s.effect, gl_ctx)  # its own compile, for comparison
        assert not note and [p.active for p in s.model.params] == [p.active for p in separately]
    finally:
        s.close()


def test_undo_of_a_preset_load_gives_back_the_camera_the_preset_set(session: Session) -> None:
    presets = session.effect.root / "presets"
    (presets / "framed.yaml").write_text(
        "effect: uitest\nversion: 1\nvalues:\n  keyIntensity: 1.2\n"
        "camera: {yaw: -60, pitch: 40, distance: 5.5, target: [0, 0.1, 0], fov: 30}\n")
    session.camera.orbit(10, 5)  # the designer's own view before the load
    mine = session.camera.view_state()
    assert session.switch_preset("framed")
    assert (session.camera.yaw, session.camera.pitch, session.camera.distance) == (-60, 40, 5.5)
    assert session.model.undo() == "load preset framed"
    assert session.camera.view_state() == mine and session.model.preset_name is None
    assert session.model.redo() == "load preset framed"
    assert session.camera.fov == 30 and session.camera.yaw == -60
    assert session.switch_preset("warm")  # a preset without a camera leaves the view, and its undo too
    assert session.model.undo() == "load preset warm" and session.camera.yaw == -60

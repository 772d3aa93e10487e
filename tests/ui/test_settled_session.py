"""The optimised render process against a real session (headless EGL): bytes, fall-back, failures.

Each test starts one real process (multiprocessing spawn, its own EGL context), as the
workbench does; a small render size keeps them cheap.
"""

from __future__ import annotations

import hashlib
import os
import signal
import time
from collections.abc import Iterator
from multiprocessing.shared_memory import SharedMemory
from pathlib import Path
from typing import Any

import pytest

from fxlab.app.session import Session
from fxlab.app.settled import SettledFrames
from tests.ui.kit import copy_effect

pytestmark = [pytest.mark.ui, pytest.mark.gl]


def output(s: Session) -> bytes:
    assert s.renderer is not None
    return s.renderer.textures[s.renderer.plan.effect.output].read_raw()


def settle(s: Session, sf: SettledFrames, timeout: float = 60.0) -> None:
    """Step like the window's loop until an optimised frame is uploaded."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s.render()
        if sf.step(s):
            return
        time.sleep(0.02)
    raise AssertionError(f"no optimised frame within {timeout} s: {sf.report(s)}")


@pytest.fixture
def session(gl_ctx: Any, tmp_path: Path) -> Iterator[Session]:
    s = Session(gl_ctx, copy_effect(tmp_path / "fx"), size=(128, 72), watch=False)
    s.playing = False
    yield s
    s.close()


def test_the_process_draws_the_state_byte_for_byte_and_gives_way_to_any_change(session: Session) -> None:
    s = session
    logged: list[str] = []
    sf = SettledFrames(0.05, lambda _level, text: logged.append(text))
    try:
        s.model.set("keyIntensity", 1.7)
        s.camera.orbit(20.0, -5.0)
        assert s.render()
        own = output(s)
        s.renderer.textures[s.renderer.plan.effect.output].write_raw(bytes(len(own)))  # type: ignore[union-attr]
        settle(s, sf)
        assert output(s) == own  # uploaded over the zeros: the process's bytes, equal to the in-process render
        assert sf.status(s) == "optimised" and sf.showing(s)
        assert sf.hello is not None and sf.hello.pid != os.getpid() and "nopt" not in (sf.hello.perf or "")
        assert sf.stats.builds == 1 and sf.stats.rss_kb > 0
        deadline = time.monotonic() + 60
        while not sf.stats.steady and time.monotonic() < deadline:  # after a build: the frame again, timed
            sf.step(s)
            time.sleep(0.02)
        assert sf.tag(s) == f"optimised {sf.stats.last_render_ms:.0f} ms" and output(s) == own
        first = sf.stats.requests

        s.model.set("keyIntensity", 0.4)  # any change: the window's own frame at once
        assert s.render()
        sf.step(s)
        assert sf.status(s) != "optimised" and not sf.showing(s)
        own = output(s)
        s.renderer.textures[s.renderer.plan.effect.output].write_raw(bytes(len(own)))  # type: ignore[union-attr]
        settle(s, sf)
        assert output(s) == own
        assert sf.stats.requests == first + 1 and sf.stats.builds == 1  # same generation: no rebuild
        assert not logged
    finally:
        block = sf.block.name if sf.block else None
        proc = sf.proc
        sf.close()
    assert proc is not None and not proc.is_alive()
    assert block is not None
    with pytest.raises(FileNotFoundError):
        SharedMemory(name=block)  # unlinked


def test_a_failed_build_a_crash_and_a_hang_each_leave_the_window_its_frames(session: Session, tmp_path: Path) -> None:
    s = session
    logged: list[str] = []
    sf = SettledFrames(0.05, lambda _level, text: logged.append(text))
    try:
        assert s.render()
        frag = tmp_path / "fx" / "lookdev.frag"
        good = frag.read_text()
        frag.write_text(good.replace("void main", "void main_broken", 1))  # saved, not yet reloaded by the window
        deadline = time.monotonic() + 60
        while not logged and time.monotonic() < deadline:
            s.render()
            assert not sf.step(s)
            time.sleep(0.02)
        assert len(logged) == 1 and "could not draw this build" in logged[0], logged
        assert sf.status(s) == "window"
        s.model.set("keyIntensity", 1.1)
        for _ in range(4):  # not asked again for this build (the delay is 0.05 s)
            s.render()
            sf.step(s)
            time.sleep(0.06)
        assert sf.stats.requests == 1
        frag.write_text(good)
        assert s.reload_effect(["lookdev.frag"])  # what the watcher does on the save: a new build
        settle(s, sf)
        assert sf.hello is not None
        os.kill(sf.hello.pid, signal.SIGKILL)
        s.model.set("keyIntensity", 1.3)
        deadline = time.monotonic() + 30
        while len(logged) < 2 and time.monotonic() < deadline:
            assert s.render() or True
            sf.step(s)
            time.sleep(0.02)
        assert "the render process exited" in logged[1], logged
        assert sf.status(s) != "optimised"
        settle(s, sf)  # started again, lazily, for the next still image
        assert sf.stats.starts == 2

        assert sf.hello is not None
        sf.hang_s = 1.0  # after the first answers: imports and the first build are behind it
        os.kill(sf.hello.pid, signal.SIGSTOP)  # hangs: never answers
        s.model.set("keyIntensity", 1.5)
        deadline = time.monotonic() + 30
        while len(logged) < 3 and time.monotonic() < deadline:
            s.render()
            sf.step(s)
            time.sleep(0.05)
        assert "did not answer" in logged[2], logged
        assert not sf.alive() and sf.status(s) == "window"
    finally:
        sf.close()


def test_after_an_effect_switch_only_the_new_effect_s_frames_are_shown(gl_ctx: Any, tmp_path: Path) -> None:
    a = Session(gl_ctx, copy_effect(tmp_path / "a", "fxa"), size=(128, 72), watch=False)
    fx_b = copy_effect(tmp_path / "b", "fxb")
    frag = fx_b / "lookdev.frag"
    frag.write_text(frag.read_text().replace("uniform float keyIntensity = 1.2;", "uniform float keyIntensity = 2.5;"))
    b = Session(gl_ctx, fx_b, size=(128, 72), watch=False)
    sf = SettledFrames(0.01, lambda _level, _text: None)
    try:
        for s in (a, b):
            s.playing = False
        assert a.render()
        a_bytes = output(a)
        assert b.render()
        b_bytes = output(b)
        assert a_bytes != b_bytes
        assert a.image_key() == b.image_key()  # the sessions' own keys are equal: only the effect tells them apart
        assert sf.start() and sf.wait_started(60)
        sf.step(a)
        time.sleep(0.02)
        sf.step(a)  # a's state goes out (it stood still for the delay) ...
        assert sf.pending is not None
        sf.forget()  # ... and the window switches to b before the answer comes
        settle(b, sf)
        assert output(b) == b_bytes
        assert sf.stats.digest == hashlib.sha256(b_bytes).hexdigest()  # the process drew b, not a
        assert sf.stats.builds == 1  # a's answer (a build too) was left unread
    finally:
        sf.close()
        a.close()
        b.close()

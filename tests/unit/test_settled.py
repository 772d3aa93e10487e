"""The settled-frame protocol without GL: the delay option, the driver flags, the clock, the fingerprint."""

from __future__ import annotations

import pickle
import shutil
from pathlib import Path

import pytest

from fxlab.app.opening import open_effect
from fxlab.app.settled import (
    DEFAULT_DELAY_S,
    Clock,
    Reply,
    Request,
    SettleError,
    effect_fingerprint,
    optimised_perf,
    resolve_delay,
    settle_delay,
)
from fxlab.effects import load_effect
from fxlab.runtime.frame import FrameInputs
from fxlab.scene.camera import OrbitCamera

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(("text", "want"), [(None, DEFAULT_DELAY_S), ("", DEFAULT_DELAY_S), ("0.25", 0.25),
                                            ("2", 2.0), ("0", None), ("off", None), (" OFF ", None)])
def test_the_delay_reads_seconds_and_off(text: str | None, want: float | None) -> None:
    assert settle_delay(text) == want


@pytest.mark.parametrize("text", ["soon", "-1", "nan", "1e9"])
def test_a_bad_delay_says_what_it_wants(text: str) -> None:
    with pytest.raises(SettleError, match="settle delay"):
        settle_delay(text)


def test_the_environment_sets_the_delay_unless_given(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FXLAB_SETTLE_S", "0.3")
    assert resolve_delay("env") == 0.3
    assert resolve_delay(2.0) == 2.0
    assert resolve_delay(0) is None
    monkeypatch.setenv("FXLAB_SETTLE_S", "off")
    assert resolve_delay("env") is None


@pytest.mark.parametrize(("window", "child"), [("nopt", None), (None, None), ("nopt,brilinear", "brilinear"),
                                               ("no_filter_hacks, nopt", "no_filter_hacks")])
def test_the_process_drops_only_nopt(window: str | None, child: str | None) -> None:
    # flags that change images stay, or the two processes would not draw the same bytes
    assert optimised_perf(window) == child


def test_the_clock_is_due_once_the_key_stood_still_for_the_delay() -> None:
    c = Clock(1.0)
    assert c.observe(("a",), 10.0)
    assert not c.due(10.9) and c.remaining(10.5) == pytest.approx(0.5)
    assert not c.observe(("a",), 10.95)  # the same key does not restart the clock
    assert c.due(11.0)
    assert c.observe(("b",), 11.2)  # any change starts it again
    assert not c.due(12.1) and c.due(12.2)
    c.observe(None, 13.0)  # nothing to settle (animating, compare view, ...)
    assert not c.due(100.0)


def test_the_fingerprint_follows_the_shader_text(tmp_path: Path) -> None:
    fx = tmp_path / "fx"
    shutil.copytree(REPO / "effects" / "lookdev", fx)
    a, b = effect_fingerprint(load_effect(fx)), effect_fingerprint(load_effect(fx))
    assert a == b  # a fresh load (as the process makes) of the same files matches
    frag = fx / "lookdev.frag"
    frag.write_text(frag.read_text() + "\n// edited\n")
    assert effect_fingerprint(load_effect(fx)) != a


def test_requests_and_replies_travel_pickled() -> None:
    opened = open_effect("lookdev")
    cam = OrbitCamera.from_spec(opened.effect.spec.camera)
    cam.orbit(12.0, 3.0)
    req = Request(7, (3, (1.0, 2.0), frozenset({"x"})), 2, str(opened.effect.ref), opened.project,
                  effect_fingerprint(opened.effect), {}, {}, dict(opened.values), FrameInputs(time=1.5, camera=cam),
                  (128, 72), frozenset({"x"}), "psm_test", 4096)
    back = pickle.loads(pickle.dumps(req))
    assert back.key == req.key and back.values == req.values and back.project == req.project
    assert back.inputs.camera.yaw == cam.yaw and back.inputs.time == 1.5
    reply = Reply(7, req.key, True, nbytes=100, built=True)
    assert pickle.loads(pickle.dumps(reply)) == reply

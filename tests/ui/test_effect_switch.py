"""Switching effects in the real window: to a broken shader (it opens, with its errors), to a broken
effect.yaml (the current effect stays), and back through the recent list. xdotool clicks throughout."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from tests.ui.test_compare import click, opened
from tests.ui.test_editor_jump import BROKEN
from tests.ui.test_wipe import EFFECT, FRAG

pytestmark = pytest.mark.ui


def _effect(root: Path, name: str, yaml: str, frag: str) -> None:
    (root / name).mkdir(parents=True)
    (root / name / "effect.yaml").write_text(yaml.replace("two_looks", name))
    (root / name / "fill.frag").write_text(frag)


def test_the_effect_menu_switches_effects_and_survives_broken_ones(xvfb: str, tmp_path: Path,
                                                                   xdo: Callable[..., None]) -> None:
    effects = tmp_path / "effects"  # a folder without fxlab.toml: its effects/ is the project's
    _effect(effects, "first", EFFECT, FRAG)
    _effect(effects, "cracked", EFFECT, BROKEN)
    _effect(effects, "badyaml", "name: badyaml\npasses: [oops\n", FRAG)

    def choose(st: dict, key: str) -> dict:
        click(xdo, st, st["effect_rects"]["button"])
        st = client.wait_for(lambda s: key in s["effect_rects"])
        click(xdo, st, st["effect_rects"][key])
        return st

    with opened(xvfb, tmp_path, "first", "--size", "64x64") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and "button" in s["effect_rects"], timeout=60)
        assert st["effect"] == "first"
        choose(st, "effect:cracked")
        st = client.wait_for(lambda s: s["effect"] == "cracked", timeout=30)
        assert st["broken"] and any("no_such_value" in e for e in st["errors"])  # open, with its errors
        choose(st, "effect:badyaml")
        st = client.wait_for(lambda s: any("cannot switch to badyaml" in e["text"] for e in s["log"]), timeout=30)
        assert st["effect"] == "cracked"  # the window stays on the effect it had
        choose(st, "recent:first")
        st = client.wait_for(lambda s: s["effect"] == "first" and s["rendered_frames"] >= 1, timeout=30)
        assert not st["broken"] and st["values"]["level"] == [1.0, 0.0, 0.0]

"""A shipped effect's `default` preset is a look of its own: never the same values as another preset.

Two names for one look (indirect's default was small_room, translucency's default was skin) made
the preset list and the goldens say there were more looks than there are (item 7 of #21).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.app.opening import load_values
from fxlab.effects import load_effect
from tests.helpers import REPO

PRESETS = REPO / "presets"


def _resolved(effect_name: str, preset: Path) -> dict[str, object]:
    effect = load_effect(REPO / "effects" / effect_name)
    values, _ = load_values(effect, str(preset), strict=True)
    return {p.name: values.get(p.name, p.default) for p in effect.params}


@pytest.mark.parametrize("folder", sorted(p for p in PRESETS.iterdir() if (p / "default.yaml").exists()),
                         ids=lambda p: p.name)
def test_the_default_preset_differs_from_every_other(folder: Path) -> None:
    default = _resolved(folder.name, folder / "default.yaml")
    for other in sorted(folder.glob("*.yaml")):
        if other.name == "default.yaml":
            continue
        assert other.resolve() != (folder / "default.yaml").resolve(), f"{other.name} is default under another name"
        assert _resolved(folder.name, other) != default, f"{folder.name}: default and {other.stem} are the same look"


def test_the_duplicates_are_gone() -> None:
    assert not (PRESETS / "indirect" / "default.yaml").exists()
    assert not (PRESETS / "translucency" / "default.yaml").exists()
    assert (PRESETS / "indirect" / "small_room.yaml").is_file() and (PRESETS / "translucency" / "skin.yaml").is_file()

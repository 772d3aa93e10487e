"""Host presets built on a used chain's presets (`uses: {dof: portrait-lens}`): real files, no GL."""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.effects import load_effect
from fxlab.presets.model import PresetError, dump_preset, load_preset
from fxlab.presets.store import save_preset
from tests.helpers import REPO as REPO_ROOT

LENS = REPO_ROOT / "chains" / "dof" / "presets" / "portrait-lens.yaml"


def test_a_host_preset_takes_the_chain_preset_values_and_overrides_them(tmp_path: Path) -> None:
    effect = load_effect("focus")
    path = tmp_path / "mine.yaml"
    path.write_text("effect: focus\nversion: 1\nuses:\n  dof: portrait-lens\nvalues:\n  fStop: 4.0\n"
                    "  focusDistance: 6.0\n")  # fmt: skip
    preset, issues = load_preset(path, effect.params, "focus")
    assert not [i for i in issues if i.severity == "error"]
    assert preset.values["focalLength"] == 85.0 and preset.values["farSpread"] == 1.5  # from the chain preset
    assert preset.values["fStop"] == 4.0  # this file wins over portrait-lens's 1.4
    assert dict(preset.uses) == {"dof": "portrait-lens"}
    text = dump_preset(preset, effect.params)
    assert "uses:\n  dof: portrait-lens\n" in text and "focalLength" not in text and "fStop: 4.0" in text
    save_preset(preset.with_values({"zSplit": 9.0}), effect.params, tmp_path / "again.yaml")
    again, _ = load_preset(tmp_path / "again.yaml", effect.params, "focus")
    assert dict(again.values) == {**preset.values, "zSplit": 9.0} and dict(again.uses) == dict(preset.uses)


def test_shipped_presets_build_on_the_chain_presets() -> None:
    effect = load_effect("focus")
    preset, _ = load_preset(REPO_ROOT / "presets" / "focus" / "three-layer.yaml", effect.params, "focus")
    assert preset.values["threeLayer"] is True and preset.values["frontSplit"] == 4.6


def test_a_missing_chain_preset_names_the_line_and_what_exists(tmp_path: Path) -> None:
    effect = load_effect("focus")
    path = tmp_path / "bad.yaml"
    path.write_text("effect: focus\nversion: 1\nuses:\n  dof: portrait-lense\nvalues: {}\n")
    with pytest.raises(PresetError) as exc:
        load_preset(path, effect.params, "focus")
    (issue,) = exc.value.errors
    assert issue.line == 4 and "no preset 'portrait-lense'" in issue.message and "portrait-lens" in issue.message


def test_a_bad_value_in_the_chain_preset_names_the_chain_preset_file(tmp_path: Path) -> None:
    effect = load_effect("focus")
    chain = tmp_path / "mydof"
    (chain / "presets").mkdir(parents=True)
    (chain / "chain.yaml").write_text((REPO_ROOT / "chains" / "dof" / "chain.yaml").read_text())
    (chain / "presets" / "wide.yaml").write_text("effect: mydof\nversion: 1\nvalues:\n  fStop: yes please\n")
    path = tmp_path / "host.yaml"
    path.write_text("effect: focus\nversion: 1\nuses:\n  mydof: wide\nvalues: {}\n")
    with pytest.raises(PresetError) as exc:
        load_preset(path, effect.params, "focus")
    (issue,) = exc.value.errors
    assert issue.path == str(chain / "presets" / "wide.yaml") and issue.line == 4 and issue.key == "fStop"

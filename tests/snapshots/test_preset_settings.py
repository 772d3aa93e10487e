"""The preset `snapshot:` block: accepted by the preset model, kept when a preset is saved."""

from __future__ import annotations

import pytest

from fxlab.effects import load_effect
from fxlab.presets.model import PresetError, dump_preset, parse_preset

TEXT = """\
effect: iris
version: 1
description: Moving eye
snapshot:
  size: [96, 64]
  times: [0, 1.5]
  tolerance: {channel: 3, rms: 1.5}
values:
  eta: 0.72
"""


def test_snapshot_settings_survive_a_save() -> None:
    params = load_effect("iris").params
    preset, issues = parse_preset(TEXT, "p.yaml", params, "iris", strict=True)
    assert not [i for i in issues if i.severity == "error"]
    assert dict(preset.snapshot) == {"size": [96, 64], "times": [0, 1.5], "tolerance": {"channel": 3, "rms": 1.5}}
    text = dump_preset(preset.with_values({"eta": 0.73}), params)
    assert "snapshot:\n  size: [96, 64]\n  times: [0, 1.5]\n" in text
    again, _ = parse_preset(text, "p.yaml", params, "iris", strict=True)
    assert dict(again.snapshot) == dict(preset.snapshot) and again.values["eta"] == pytest.approx(0.73)


def test_a_snapshot_that_is_not_a_mapping_names_its_line() -> None:
    params = load_effect("iris").params
    with pytest.raises(PresetError, match=r"p.yaml:3: error: 'snapshot' must be a mapping"):
        parse_preset("effect: iris\nversion: 1\nsnapshot: [1, 2]\nvalues: {}\n", "p.yaml", params, "iris")


def test_every_shipped_snapshot_block_is_valid() -> None:
    from fxlab.effects import list_effects
    from fxlab.testing.settings import snapshot_problems

    for name in list_effects():
        assert snapshot_problems(load_effect(name)) == [], name

"""The workbench's parameter model on the real lookdev parameter list: undo, presets, A/B, reloads."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from fxlab.app.params_model import ParamModel
from fxlab.effects import load_effect
from fxlab.params.spec import ParamSpec


@pytest.fixture(scope="module")
def params() -> list[ParamSpec]:
    return load_effect("lookdev").params


def test_starts_at_defaults_and_clean(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    assert m.get("rimPower") == 5.0 and not m.dirty and not m.can_undo
    assert m.diff_from_defaults() == []


def test_one_drag_is_one_undo_step(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    for v in (5.1, 5.5, 6.0, 7.25):
        m.set("rimPower", v, gesture=True)
    m.end_gesture()
    m.set("rimPower", 3.0, gesture=True)  # a second drag
    m.end_gesture()
    assert m.undo() == "change rimPower"
    assert m.get("rimPower") == 7.25
    assert m.undo() == "change rimPower"
    assert m.get("rimPower") == 5.0
    assert m.undo() is None
    assert m.redo() and m.get("rimPower") == 7.25
    assert m.redo() and m.get("rimPower") == 3.0
    assert not m.can_redo


def test_drags_of_different_parameters_do_not_merge(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    m.set("rimPower", 6.0, gesture=True)
    m.set("rimBias", 0.5, gesture=True)
    m.undo()
    assert m.get("rimBias") == 0.05 and m.get("rimPower") == 6.0


def test_a_new_edit_clears_redo_and_setting_the_same_value_is_no_step(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    assert not m.set("rimPower", 5.0)
    m.set("rimPower", 6.0)
    m.undo()
    m.set("rimBias", 0.2)
    assert not m.can_redo


def test_dirty_follows_the_baseline_not_the_history(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    m.set("wrap", 0.4)
    assert m.dirty
    m.set("wrap", 0.2)  # back to the default by hand
    assert not m.dirty and m.can_undo


def test_preset_load_save_and_revert(params: list[ParamSpec], tmp_path: Path) -> None:
    m = ParamModel(params)
    m.set("rimPower", 2.0)
    m.apply_preset("porcelain", tmp_path / "porcelain.yaml", {"specExponent": 900.0, "mapAmount": 0.0})
    assert m.get("rimPower") == 5.0  # unmentioned: back to default
    assert m.get("specExponent") == 900.0 and not m.dirty
    m.set("specExponent", 500.0)
    assert m.dirty and m.diff_from_baseline() == [("specExponent", 900.0, 500.0)]
    assert m.revert() and m.get("specExponent") == 900.0 and not m.dirty
    m.undo()  # undo the revert
    assert m.get("specExponent") == 500.0
    save = m.values_to_save()
    assert save["specExponent"] == 500.0 and save["mapAmount"] == 0.0 and "rimPower" not in save
    m.mark_saved("mine", tmp_path / "mine.yaml")
    assert not m.dirty and m.preset_name == "mine"


def test_reset_parameter_group_and_diff_from_defaults(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    m.set("rimBias", 0.5)
    m.set("rimScale", 1.5)
    m.set("wrap", 0.5)
    assert {n for n, _, _ in m.diff_from_defaults()} == {"rimBias", "rimScale", "wrap"}
    m.reset_group("Rim")
    assert {n for n, _, _ in m.diff_from_defaults()} == {"wrap"}
    m.undo()
    assert m.get("rimScale") == 1.5
    m.reset("wrap")
    assert m.get("wrap") == 0.2


def test_a_b_switch_compares_two_looks(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    m.set("baseColor", (0.1, 0.2, 0.9))
    assert m.switch_slot() == "B"  # B starts as a copy of A
    assert m.get("baseColor") == (0.1, 0.2, 0.9)
    m.set("baseColor", (0.9, 0.1, 0.1))
    assert m.switch_slot() == "A" and m.get("baseColor") == (0.1, 0.2, 0.9)
    assert m.switch_slot() == "B" and m.get("baseColor") == (0.9, 0.1, 0.1)
    m.store_slot("A", {"rimPower": 2.0}, label="preset x")
    assert m.switch_slot() == "A" and m.get("rimPower") == 2.0 and m.get("baseColor") == (0.80, 0.32, 0.18)
    with pytest.raises(ValueError):
        m.store_slot("C")


def test_a_look_put_into_the_active_slot_is_applied_and_kept(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    m.store_slot("A", {"rimPower": 2.0}, label="preset x")  # A is the one on screen
    assert m.get("rimPower") == 2.0 and m.can_undo
    m.set("rimPower", 5.0)
    assert m.switch_slot() == "B" and m.get("rimPower") == 5.0  # B starts as a copy of what was shown
    assert m.switch_slot() == "A" and m.get("rimPower") == 5.0 and m.slot_labels["A"] == "preset x (edited)"


def test_values_survive_a_reload_new_uniforms_arrive_and_removed_ones_return(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    m.set("rimPower", 7.0)
    m.set("wrap", 0.5)
    extra = dataclasses.replace(params[0], name="sheen", default=(0.5, 0.5, 0.5))
    reloaded = [p for p in params if p.name != "wrap"] + [extra]
    added, removed = m.adopt(reloaded)
    assert added == ["sheen"] and removed == ["wrap"]
    assert m.get("rimPower") == 7.0 and m.get("sheen") == (0.5, 0.5, 0.5)
    assert not any(n == "wrap" for n in m.names())
    m.undo()  # an edit of a vanished parameter is skipped, not an error
    added, removed = m.adopt(params)
    assert m.get("wrap") == 0.5 and added == [] and removed == ["sheen"]


def test_a_type_change_resets_to_the_new_default(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    m.set("rimPower", 7.0)
    spec = next(p for p in params if p.name == "rimPower")
    as_int = dataclasses.replace(spec, type="int", default=3, minimum=1, maximum=8)
    m.adopt([as_int if p.name == "rimPower" else p for p in params])
    assert m.get("rimPower") == 3


def test_revision_moves_on_every_change(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    r = m.revision
    m.set("wrap", 0.3)
    m.undo()
    m.redo()
    assert m.revision == r + 3
    with pytest.raises(KeyError):
        m.set("nope", 1.0)


def test_a_b_labels_say_what_each_slot_holds(params: list[ParamSpec]) -> None:
    m = ParamModel(params)
    assert m.slot_label("A") == "defaults" and m.slot_label("B") == "empty"
    m.switch_slot()  # B starts as a copy of A
    assert m.slot_label("B") == "defaults" and m.slot_label("A") == "defaults"
    m.apply_preset("chrome", Path("chrome.yaml"), {"rimPower": 2.0})  # a preset loaded while B is on
    assert m.slot_label("B") == "chrome"
    m.switch_slot()
    assert m.slot_label("B") == "chrome" and m.slot_label("A") == "defaults"  # not "copy of A"
    assert m.preset_name is None and not m.dirty and m.get("rimPower") == 5.0
    m.set("rimPower", 3.0)
    assert m.slot_label("A") == "defaults (edited)"
    m.switch_slot()  # back on B: chrome again, and Save would go to chrome's file
    assert (m.preset_name, m.preset_path, m.get("rimPower"), m.dirty) == ("chrome", Path("chrome.yaml"), 2.0, False)
    assert m.slot_label("A") == "defaults (edited)"
    m.store_slot("A", {"rimPower": 7.0}, label="glossy", path=Path("glossy.yaml"))
    assert m.slot_label("A") == "glossy"
    m.switch_slot()
    assert (m.preset_name, m.get("rimPower"), m.dirty) == ("glossy", 7.0, False)


def test_a_preset_load_over_unsaved_edits_is_undone_with_the_preset(params: list[ParamSpec]) -> None:
    m = ParamModel(params, {"rimPower": 4.0}, preset_name="mine", preset_path=Path("mine.yaml"))
    m.set("rimPower", 6.5)
    m.set("wrap", 0.4)
    dropped = m.apply_preset("warm", Path("warm.yaml"), {"rimBias": 0.3})
    assert sorted(n for n, _, _ in dropped) == ["rimPower", "wrap"]
    assert m.preset_name == "warm" and not m.dirty and m.get("rimPower") == 5.0
    assert m.undo() == "load preset warm"
    assert (m.preset_name, m.preset_path) == ("mine", Path("mine.yaml"))
    assert m.get("rimPower") == 6.5 and m.get("wrap") == 0.4 and m.dirty  # the edits, on the preset they were made on
    assert m.values_to_save()["rimPower"] == 6.5
    m.redo()
    assert m.preset_name == "warm" and not m.dirty
    assert m.apply_preset("warm", Path("warm.yaml"), {"rimBias": 0.3}) == []  # nothing unsaved: nothing dropped


def _spec(name: str, group: str, passes: tuple[str, ...], order: float | None = None) -> ParamSpec:
    from fxlab.params.spec import Widget

    return ParamSpec(name=name, type="float", default=0.0, widget=Widget.SLIDER, group=group, passes=passes,
                     order=order)


def test_groups_follow_the_first_parameter_of_one_pass_and_order_wins() -> None:
    from fxlab.app.params_model import group_order

    # the first pass includes a shared header whose environment map sits in "Layer 3"
    params = [_spec("envExposure", "Layer 3", ("background", "suit")), _spec("level", "View", ("background",)),
              _spec("diffuse", "Layer 1", ("suit",)), _spec("reflect", "Layer 3", ("suit",)),
              _spec("shared", "Shared", ("background", "suit"))]
    assert group_order(params) == ["View", "Layer 1", "Layer 3", "Shared"]
    params[2] = _spec("diffuse", "Layer 1", ("suit",), order=1)
    params[3] = _spec("reflect", "Layer 3", ("suit",), order=2)
    assert group_order(params) == ["Layer 1", "Layer 3", "View", "Shared"]
    m = ParamModel(params)
    assert list(m.groups()) == ["Layer 1", "Layer 3", "View", "Shared"]
    assert [p.name for p in m.groups()["Layer 3"]] == ["envExposure", "reflect"]  # declaration order inside
    assert "Shared" not in m.groups(leave_out={"shared"})


def test_the_suit_opens_on_its_first_layer() -> None:
    groups = list(ParamModel(load_effect("suit").params).groups())
    assert groups[0] == "Layer 1", groups
    assert groups.index("Layer 1") < groups.index("Layer 2") < groups.index("Layer 3")

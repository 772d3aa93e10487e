"""Preset load, validation, dump and lookup: every user mistake names key and line."""

from __future__ import annotations

import hashlib
import keyword
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fxlab import yamlio
from fxlab.params.spec import GLSL_TYPES, ParamSpec, Value, Widget
from fxlab.presets.model import (
    SCHEMA_VERSION,
    Preset,
    PresetError,
    PresetIssue,
    dump_preset,
    load_preset,
    parse_preset,
)
from fxlab.presets.store import list_presets, preset_dirs, resolve_preset, save_preset

PARAMS = [
    ParamSpec("specExp", "float", 4000.0, Widget.SLIDER, minimum=1.0, maximum=8000.0, group="Cornea"),
    ParamSpec("irisColor", "vec3", (0.25, 0.45, 0.8), Widget.COLOR, group="Cornea"),
    ParamSpec("marchMode", "int", 1, Widget.COMBO, choices=("Parallax", "Distance")),
    ParamSpec("wrap", "float", 0.2, Widget.SLIDER, minimum=0.0, maximum=1.0, group="Skin"),
    ParamSpec("showVeins", "bool", True, Widget.CHECKBOX, group="Skin"),
    ParamSpec("gain", "float", 2.0, Widget.SLIDER, minimum=0.0, maximum=4.0, range_inferred=True),
]

GOOD = """\
effect: suit
version: 1
description: Polished chrome
values:
  specExp: 4000.0
  irisColor: [0.25, 0.45, 0.8]
  marchMode: Distance
"""


def parse(text: str, strict: bool = True) -> tuple[Preset, list[PresetIssue]]:
    return parse_preset(text, "presets/suit/chrome.yaml", PARAMS, "suit", strict)


def errors_of(text: str, strict: bool = True) -> list[PresetIssue]:
    with pytest.raises(PresetError) as info:
        parse(text, strict)
    return info.value.errors


def test_good_preset() -> None:
    preset, issues = parse(GOOD)
    assert issues == []
    assert preset.effect == "suit"
    assert preset.name == "chrome"
    assert preset.description == "Polished chrome"
    assert preset.version == SCHEMA_VERSION
    assert dict(preset.values) == {"specExp": 4000.0, "irisColor": (0.25, 0.45, 0.8), "marchMode": 1}


def test_values_are_read_only_and_copied() -> None:
    source = {"wrap": 0.5}
    preset = Preset("suit", "x", source)
    source["wrap"] = 0.9
    assert preset.values["wrap"] == 0.5
    with pytest.raises(TypeError):
        preset.values["wrap"] = 0.1  # type: ignore[index]
    changed = preset.with_values({"gain": 3.0})
    assert dict(changed.values) == {"wrap": 0.5, "gain": 3.0}
    assert dict(preset.values) == {"wrap": 0.5}
    assert hash(preset) == hash(Preset("suit", "x", {"wrap": 0.7}))  # hashable; values not hashed


def test_issue_str() -> None:
    assert str(PresetIssue("a.yaml", 3, "k", "bad", "error")) == "a.yaml:3: error: bad"
    assert str(PresetIssue("a.yaml", None, None, "gone", "warning")) == "a.yaml: warning: gone"
    err = PresetError([PresetIssue("a.yaml", 1, None, "one"), PresetIssue("a.yaml", 2, None, "two")])
    assert str(err) == "a.yaml:1: error: one\na.yaml:2: error: two"


def test_all_errors_at_once_with_lines() -> None:
    text = """\
effect: suit
version: 1
valuse: {}
values:
  specExpp: 1.0
  irisColor: [1, 2]
  marchMode: Distanse
  wrap: 1.7
  gain: 50.0
  showVeins: 1
"""
    errs = errors_of(text)
    got = {(e.line, e.key) for e in errs}
    assert got == {
        (3, "valuse"),
        (5, "specExpp"),
        (6, "irisColor"),
        (7, "marchMode"),
        (8, "wrap"),
        (10, "showVeins"),
    }  # gain: inferred range is soft
    by_key = {e.key: str(e) for e in errs}
    assert "did you mean 'values'?" in by_key["valuse"]
    assert by_key["specExpp"].startswith("presets/suit/chrome.yaml:5: error:")
    assert "did you mean 'specExp'?" in by_key["specExpp"]
    assert "vec3: a list of 3 numbers" in by_key["irisColor"]
    assert "did you mean 'Distance'?" in by_key["marchMode"]
    assert "1.7 is above the maximum 1.0 of @range(0, 1)" in by_key["wrap"]
    assert "bool: true or false" in by_key["showVeins"]


def test_list_item_line() -> None:
    params = [ParamSpec("w", "float", (0.0,) * 3, Widget.DRAG, array_size=3)]
    text = "effect: e\nversion: 1\nvalues:\n  w:\n    - 1.0\n    - oops\n    - 3.0\n"
    with pytest.raises(PresetError) as info:
        parse_preset(text, "p.yaml", params, "e")
    (issue,) = info.value.errors
    assert issue.line == 6
    assert "item 1" in issue.message


def test_lenient_loads_what_fits() -> None:
    text = """\
effect: suit
version: 1
values:
  specExp: 10.0
  oldWrap: 0.5
  irisColor: red
  wrap: 3.0
"""
    preset, issues = parse(text, strict=False)
    assert dict(preset.values) == {"specExp": 10.0}
    assert all(i.severity == "warning" for i in issues)
    msgs = [str(i) for i in issues]
    assert any("skipped 'oldWrap' (line 5): no such parameter; closest is 'wrap'" in m for m in msgs)
    assert any("skipped 'irisColor' (line 6)" in m for m in msgs)
    assert any("skipped 'wrap' (line 7)" in m for m in msgs)


def test_lenient_still_refuses_header_errors() -> None:
    errs = errors_of("effect: other\nversion: 1\nvalues: {}\n", strict=False)
    assert [e.key for e in errs] == ["effect"]
    assert "'other', not 'suit'" in errs[0].message


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("effect: suit\nversion: 2\nvalues: {}\n", 2, "newer than this fxlab supports"),
        ("effect: suit\nversion: zero\nvalues: {}\n", 2, "whole number"),
        ("effect: suit\nversion: true\nvalues: {}\n", 2, "whole number"),
        ("version: 1\nvalues: {}\n", 1, "missing 'effect'"),
        ("effect: suit\nversion: 1\nvalues: [1, 2]\n", 3, "must be a mapping"),
        ("effect: suit\nversion: 1\ndescription: [1]\n", 3, "must be text"),
        ("- 1\n- 2\n", 1, "must be a mapping"),
    ],
)
def test_header_errors(text: str, line: int, fragment: str) -> None:
    errs = errors_of(text)
    assert len(errs) == 1
    assert errs[0].line == line
    assert fragment in errs[0].message


def test_missing_version_and_values_warn() -> None:
    preset, issues = parse("effect: suit\n")
    assert dict(preset.values) == {}
    assert sorted(i.key or "" for i in issues) == ["values", "version"]
    assert all(i.severity == "warning" for i in issues)


# --- malformed files on disk: named key and line, file untouched -------------------------

MALFORMED = {
    "wrong_type": ("effect: suit\nversion: 1\nvalues:\n  specExp: loud\n", 4, "'specExp'"),
    "unknown_key": ("effect: suit\nversion: 1\nvalues:\n  irisColour: [0, 0, 0]\n", 4, "irisColor"),
    "alias": ("effect: suit\nversion: 1\nvalues:\n  wrap: &w 0.5\n  gain: *w\n", 4, "anchors"),
    "duplicate": ("effect: suit\nversion: 1\nvalues:\n  wrap: 0.5\n  wrap: 0.6\n", 5, "duplicate key 'wrap'"),
    "syntax": ("effect: suit\nversion: 1\nvalues:\n  wrap: [0.5\n  gain: 1\n", 5, ""),
    "tab_indent": ("effect: suit\nvalues:\n\twrap: 0.5\n", 3, ""),
    "bad_date": ("effect: suit\nversion: 1\nvalues:\n  wrap: 2001-13-45\n", 4, "2001-13-45"),
    "control_char": ("effect: suit\nversion: 1\nvalues:\n  wrap: \x01\n", 4, "#x0001"),
    "deep": ("effect: suit\nvalues:\n  wrap: " + "[" * 5000 + "]" * 5000 + "\n", 3, "nested deeper"),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_file(tmp_path: Path, case: str) -> None:
    text, line, fragment = MALFORMED[case]
    path = tmp_path / f"{case}.yaml"
    path.write_text(text, encoding="utf-8")
    before = hashlib.sha256(path.read_bytes()).hexdigest(), path.stat().st_mtime_ns
    with pytest.raises(PresetError) as info:
        load_preset(path, PARAMS, "suit", strict=True)
    (issue,) = info.value.errors
    assert issue.path == str(path)
    assert issue.line == line, str(info.value)
    assert fragment in str(info.value)
    assert f"{path}:{line}: error:" in str(info.value)
    # Lenient: value problems become warnings on the same line, YAML problems stay errors.
    try:
        _, issues = load_preset(path, PARAMS, "suit", strict=False)
    except PresetError as exc:
        issues = exc.issues
    assert any(i.line == line and fragment in i.message for i in issues)
    assert (hashlib.sha256(path.read_bytes()).hexdigest(), path.stat().st_mtime_ns) == before


def test_huge_file(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    path.write_text("effect: suit\n# " + "x" * (yamlio.MAX_YAML_BYTES + 10) + "\n", encoding="utf-8")
    with pytest.raises(PresetError, match="byte limit"):
        load_preset(path, PARAMS, "suit")
    with pytest.raises(PresetError, match="byte limit"):
        parse_preset(path.read_text(), str(path), PARAMS, "suit")


def test_unreadable_files(tmp_path: Path) -> None:
    with pytest.raises(PresetError, match="cannot read"):
        load_preset(tmp_path / "missing.yaml", PARAMS, "suit")
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(b"effect: caf\xe9\n")
    with pytest.raises(PresetError, match="not UTF-8"):
        load_preset(bad, PARAMS, "suit")


def test_exponent_without_dot() -> None:
    preset, _ = parse("effect: suit\nversion: 1\nvalues:\n  specExp: 4e3\n  wrap: 5E-1\n")
    assert preset.values == {"specExp": 4000.0, "wrap": 0.5}


# --- dump --------------------------------------------------------------------------------


def test_dump_layout() -> None:
    preset, _ = parse(GOOD)
    preset = preset.with_values({"wrap": 0.5, "showVeins": False, "gain": 1.0})
    assert dump_preset(preset, PARAMS) == (
        "effect: suit\n"
        "version: 1\n"
        "description: Polished chrome\n"
        "values:\n"
        "  # Cornea\n"
        "  specExp: 4000.0\n"
        "  irisColor: [0.25, 0.45, 0.8]\n"
        "  # Parameters\n"
        "  marchMode: Distance\n"
        "  gain: 1.0\n"
        "  # Skin\n"
        "  wrap: 0.5\n"
        "  showVeins: false\n"
    )


def test_dump_empty_and_extras() -> None:
    assert dump_preset(Preset("suit", "x"), PARAMS) == "effect: suit\nversion: 1\nvalues: {}\n"
    text = dump_preset(Preset("suit", "x", {"gone": (1.0, 2.0)}), PARAMS)
    assert "  # not parameters of this effect\n  gone: [1.0, 2.0]\n" in text


# --- round trip over random specs and values ---------------------------------------------

YAML_WORDS = {"on", "off", "yes", "no", "true", "false", "null", "y", "n"}
NAMES = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,11}", fullmatch=True).filter(
    lambda s: not keyword.iskeyword(s)
)
TYPES = sorted(GLSL_TYPES)
TEXT = st.text(st.characters(codec="utf-8"), min_size=1, max_size=20)


def _component(base: str) -> st.SearchStrategy[Value]:
    if base == "float":
        return st.floats(allow_nan=False, allow_infinity=False, min_value=-3.4e38, max_value=3.4e38)
    if base == "int":
        return st.integers(-(2**31), 2**31 - 1)
    if base == "uint":
        return st.integers(0, 2**32 - 1)
    return st.booleans()


@st.composite
def spec_and_value(draw: st.DrawFn, name: str) -> tuple[ParamSpec, Value]:
    type_ = draw(st.sampled_from(TYPES))
    t = GLSL_TYPES[type_]
    choices: tuple[str, ...] = ()
    widget = Widget.DRAG
    if type_ == "int" and draw(st.booleans()):
        labels = draw(st.lists(TEXT, min_size=1, max_size=5, unique_by=str.lower))
        choices = tuple(labels)
        widget = Widget.COMBO
    elif type_ in ("vec3", "vec4") and draw(st.booleans()):
        widget = Widget.COLOR
    array_size = draw(st.none() | st.integers(1, 3))
    group = draw(st.sampled_from(["Parameters", "Skin", "Cornea #1"]))

    def element() -> st.SearchStrategy[Value]:
        if choices:
            return st.integers(0, len(choices) - 1)
        if t.is_sampler:
            return st.none() | TEXT.filter(lambda s: bool(s.strip()))
        if t.components == 1:
            return _component(t.base)
        return st.tuples(*[_component(t.base)] * t.components)

    one = element()
    value = draw(one if array_size is None else st.tuples(*[one] * array_size))
    return ParamSpec(name, type_, None, widget, array_size, choices=choices, group=group), value


@st.composite
def presets(draw: st.DrawFn) -> tuple[list[ParamSpec], Preset]:
    names = draw(st.lists(NAMES | st.sampled_from(sorted(YAML_WORDS)), min_size=0, max_size=6, unique=True))
    pairs = [draw(spec_and_value(n)) for n in names]
    params = [p for p, _ in pairs]
    chosen = draw(st.lists(st.sampled_from(names), unique=True)) if names else []
    values = {p.name: v for p, v in pairs if p.name in chosen}
    description = draw(st.just("") | TEXT)
    return params, Preset(draw(NAMES | TEXT), "random", values, SCHEMA_VERSION, description)


def same(a: Value, b: Value) -> bool:
    """Equal and of the same types all the way down (1 == 1.0 == True is not good enough)."""
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    return type(a) is type(b) and a == b


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(presets())
def test_round_trip(case: tuple[list[ParamSpec], Preset]) -> None:
    params, preset = case
    text = dump_preset(preset, params)
    back, issues = parse_preset(text, "random.yaml", params, preset.effect)
    assert [i for i in issues if i.severity == "error"] == []
    assert back.description == preset.description
    assert set(back.values) == set(preset.values)
    for name, value in preset.values.items():
        assert same(back.values[name], value), (name, value, back.values[name], text)
    assert dump_preset(back, params) == text  # stable


# --- store: lookup -----------------------------------------------------------------------


def _tree(tmp_path: Path) -> tuple[Path, Path]:
    effect_dir = tmp_path / "effects" / "suit"
    repo = tmp_path / "presets"
    (effect_dir / "presets").mkdir(parents=True)
    (repo / "suit").mkdir(parents=True)
    (effect_dir / "presets" / "chrome.yaml").write_text(GOOD)
    (repo / "suit" / "chrome.yaml").write_text(GOOD)
    (repo / "suit" / "matte.yml").write_text(GOOD)
    (repo / "suit" / ".matte.yml.0123.tmp").write_text("half")
    (repo / "suit" / "notes.txt").write_text("not a preset")
    return effect_dir, repo


def test_list_and_resolve(tmp_path: Path) -> None:
    effect_dir, repo = _tree(tmp_path)
    assert preset_dirs(effect_dir, repo) == [effect_dir / "presets", repo / "suit"]
    assert preset_dirs(effect_dir, None) == [effect_dir / "presets"]
    found = list_presets("suit", effect_dir, repo)
    assert found == {"chrome": effect_dir / "presets" / "chrome.yaml", "matte": repo / "suit" / "matte.yml"}
    assert resolve_preset("matte", "suit", effect_dir, repo) == repo / "suit" / "matte.yml"
    direct = str(repo / "suit" / "chrome.yaml")
    assert resolve_preset(direct, "suit", effect_dir, repo) == Path(direct)
    with pytest.raises(PresetError) as info:
        resolve_preset("mate", "suit", effect_dir, repo)
    assert "did you mean 'matte'?" in str(info.value)
    assert "available: chrome, matte" in str(info.value)
    with pytest.raises(PresetError, match="no such preset file"):
        resolve_preset(str(tmp_path / "nope" / "x.yaml"), "suit", effect_dir, repo)
    with pytest.raises(PresetError, match="has no presets"):
        resolve_preset("x", "other", tmp_path / "other", repo)


def test_save_then_load(tmp_path: Path) -> None:
    preset, _ = parse(GOOD)
    target = tmp_path / "new" / "dir" / "chrome.yaml"
    save_preset(preset, PARAMS, target)
    back, issues = load_preset(target, PARAMS, "suit")
    assert issues == []
    assert back.values == preset.values
    assert back.path == target


def test_save_refuses_invalid(tmp_path: Path) -> None:
    target = tmp_path / "p.yaml"
    target.write_text(GOOD)
    bad = Preset("suit", "p", {"wrap": 9.0, "nope": 1.0})
    with pytest.raises(PresetError) as info:
        save_preset(bad, PARAMS, target)
    assert {i.key for i in info.value.errors} == {"wrap", "nope"}
    assert target.read_text() == GOOD
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml"]


CAMERA = GOOD.replace("values:", "camera: {yaw: 40, pitch: -12.5, distance: 2.5, target: [0, 0.1, 0]}\nvalues:")


def test_a_preset_keeps_the_camera_it_was_saved_with() -> None:
    preset, issues = parse(CAMERA)
    assert issues == []
    assert dict(preset.camera) == {"yaw": 40.0, "pitch": -12.5, "distance": 2.5, "target": [0.0, 0.1, 0.0]}
    again, _ = parse(dump_preset(preset, PARAMS))
    assert dict(again.camera) == dict(preset.camera) and again.values == preset.values
    assert "camera" not in dump_preset(parse(GOOD)[0], PARAMS)  # no camera saved: none written


@pytest.mark.parametrize(
    ("camera", "fragment"),
    [
        ("{yaw: left}", "camera.yaw must be a number"),
        ("{distance: 0}", "camera.distance must be > 0"),
        ("{target: [0, 1]}", "camera.target must be a list of 3 numbers"),
        ("{yaww: 3}", "did you mean 'yaw'?"),
        ("[1, 2]", "'camera' must be a mapping"),
    ],
)
def test_a_bad_camera_is_an_error_with_its_line(camera: str, fragment: str) -> None:
    text = GOOD.replace("values:", f"camera: {camera}\nvalues:")
    (error,) = errors_of(text, strict=False)  # lenient loads refuse it too: a camera is not a value
    assert fragment in error.message and error.line == 4, error

"""From declarations to ParamSpecs: widgets, defaults, inferred ranges, merging, activity, docs."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from fxlab.params.build import build_params, humanize, infer_range, mark_active, merge_params
from fxlab.params.spec import GLSL_TYPES, ParamSpec, SourceLocation, Value, Widget
from fxlab.shaders.annotations import KNOWN_ANNOTATIONS, ParseWarning
from fxlab.shaders.builtins import BUILTINS
from fxlab.shaders.uniforms import parse_uniforms

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"


def params(text: str, pass_name: str = "") -> tuple[list[ParamSpec], list[ParseWarning]]:
    decls, warnings = parse_uniforms(text, ("fx.frag",))
    assert warnings == [], [str(w) for w in warnings]
    built: list[ParseWarning] = []
    return build_params(decls, built, pass_name), built


def param(text: str) -> ParamSpec:
    (p,), warnings = params(text)
    assert warnings == [], [str(w) for w in warnings]
    return p


# ------------------------------------------------------------------ labels


@pytest.mark.parametrize(
    ("name", "label"),
    [
        ("specExp", "Spec Exp"),
        ("u_spec_exp", "Spec Exp"),
        ("uSpecExp", "Spec Exp"),
        ("spec_exp", "Spec Exp"),
        ("HDRScale", "HDR Scale"),
        ("n1", "N1"),
        ("wrap", "Wrap"),
        ("_", "_"),
        ("u", "U"),
        ("irisColor2", "Iris Color2"),
    ],
)
def test_humanize(name: str, label: str) -> None:
    assert humanize(name) == label


# ------------------------------------------------------------------ range inference


@pytest.mark.parametrize(
    ("type_name", "default", "color", "expected"),
    [
        ("float", 4.0, False, (0.0, 8.0)),
        ("float", -0.5, False, (-1.0, 0.0)),
        ("float", 0.0, False, (0.0, 1.0)),
        ("vec3", (0.25, 0.5, 1.0), False, (0.0, 2.0)),
        ("vec2", (0.1, -0.3), False, (-0.6, 0.6)),
        ("vec3", (0.0, -1.0, 0.0), False, (-2.0, 2.0)),
        ("vec4", (0.0, 0.0, 0.0, 0.0), False, (0.0, 1.0)),
        ("vec3", (0.25, 0.5, 0.75), True, (0.0, 1.0)),
        ("vec4", (4.0, 2.0, 1.0, 1.0), True, (0.0, 4.0)),
        ("int", 2, False, (0, 10)),
        ("int", 64, False, (0, 128)),
        ("int", -3, False, (-10, 0)),
        ("int", -40, False, (-80, 0)),
        ("int", 0, False, (0, 10)),
        ("uint", 7, False, (0, 14)),
        ("ivec2", (4, 8), False, (0, 16)),
        ("ivec3", (-1, 2, 30), False, (-60, 60)),
        ("bool", True, False, None),
        ("sampler2D", None, False, None),
        ("mat3", (1.0,) * 9, False, None),
    ],
)
def test_infer_range(
    type_name: str, default: Value, color: bool, expected: tuple[float, float] | None
) -> None:
    assert infer_range(GLSL_TYPES[type_name], default, color) == expected


def test_inferred_range_is_flagged() -> None:
    p = param("uniform float n1 = 16.0;")
    assert (p.minimum, p.maximum, p.range_inferred, p.widget) == (0.0, 32.0, True, Widget.SLIDER)
    p = param("uniform float n1 = 16.0;  // @range(2, 64)")
    assert (p.minimum, p.maximum, p.range_inferred) == (2.0, 64.0, False)
    assert isinstance(p.minimum, float)


def test_array_range_covers_every_element() -> None:
    p = param("uniform float w[3] = float[](0.5, -2.0, 1.0);")
    assert (p.minimum, p.maximum) == (-4.0, 4.0)


# ------------------------------------------------------------------ widgets and defaults


@pytest.mark.parametrize(
    ("decl", "widget", "default"),
    [
        ("uniform float x;", Widget.SLIDER, 0.0),
        ("uniform int x;", Widget.SLIDER, 0),
        ("uniform uint x;", Widget.SLIDER, 0),
        ("uniform float x; // @soft", Widget.DRAG, 0.0),
        ("uniform bool x;", Widget.CHECKBOX, False),
        ("uniform bvec3 x;", Widget.VECTOR, (False, False, False)),
        ("uniform vec2 x;", Widget.VECTOR, (0.0, 0.0)),
        ("uniform ivec4 x;", Widget.VECTOR, (0, 0, 0, 0)),
        ("uniform vec3 x;", Widget.VECTOR, (0.0, 0.0, 0.0)),
        ("uniform vec3 x; // @color", Widget.COLOR, (1.0, 1.0, 1.0)),
        ("uniform vec4 x; // @color", Widget.COLOR, (1.0, 1.0, 1.0, 1.0)),
        ("uniform vec3 x = vec3(0.1, 0.2, 0.3); // @color", Widget.COLOR, (0.1, 0.2, 0.3)),
        ("uniform mat2 x;", Widget.MATRIX, (1.0, 0.0, 0.0, 1.0)),
        ("uniform mat2x3 x;", Widget.MATRIX, (1.0, 0.0, 0.0, 0.0, 1.0, 0.0)),
        ("uniform mat3x2 x;", Widget.MATRIX, (1.0, 0.0, 0.0, 1.0, 0.0, 0.0)),
        ("uniform int x; // @enum(A, B)", Widget.COMBO, 0),
        ("uniform sampler2D x;", Widget.TEXTURE, None),
        ('uniform sampler2D x; // @texture("t/a.png")', Widget.TEXTURE, "t/a.png"),
        ("uniform samplerCube x;", Widget.TEXTURE, None),
        ("uniform float x = 2.0; // @hidden", Widget.NONE, 2.0),
        ("uniform vec3 x; // @color @hidden", Widget.NONE, (1.0, 1.0, 1.0)),
        ("uniform float x[3];", Widget.VECTOR, (0.0, 0.0, 0.0)),
        ("uniform bool x[2];", Widget.VECTOR, (False, False)),
        ("uniform int x[2]; // @enum(A, B)", Widget.COMBO, (0, 0)),
        ("uniform vec3 x[2]; // @color", Widget.COLOR, ((1.0,) * 3, (1.0,) * 3)),
        ("uniform vec2 x[2];", Widget.VECTOR, ((0.0, 0.0), (0.0, 0.0))),
        ("uniform mat2 x[2];", Widget.MATRIX, ((1.0, 0.0, 0.0, 1.0),) * 2),
        ("uniform sampler2D x[2];", Widget.TEXTURE, (None, None)),
    ],
)
def test_widget_and_default(decl: str, widget: Widget, default: Value) -> None:
    p = param(decl)
    assert (p.widget, p.default) == (widget, default)
    assert p.hidden == (widget is Widget.NONE)


def test_enum() -> None:
    p = param("uniform int marchMode = 1;  // @enum(Parallax, Distance)")
    assert p.choices == ("Parallax", "Distance")
    assert (p.minimum, p.maximum, p.step, p.range_inferred) == (0, 1, 1, False)


def test_enum_default_out_of_choices_becomes_zero() -> None:
    (p,), warnings = params("uniform int m = 5;  // @enum(A, B)")
    assert p.default == 0
    assert "not one of its 2 choices" in warnings[0].message


def test_steps() -> None:
    assert param("uniform int n = 4;").step == 1
    assert param("uniform float f;").step is None
    p = param("uniform float f; // @step(1)")
    assert p.step == 1.0 and isinstance(p.step, float)
    assert param("uniform int n; // @step(2)").step == 2


def test_log() -> None:
    p = param("uniform float n2 = 128.0;  // @range(32, 1024) @log")
    assert p.log
    (p,), warnings = params("uniform float n2 = 128.0;  // @log")
    assert not p.log and "min > 0" in warnings[0].message
    (p,), warnings = params("uniform float n2 = 1.0;  // @range(0, 4) @log")
    assert not p.log and len(warnings) == 1


@pytest.mark.parametrize(
    ("decl", "dropped"),
    [
        ("uniform float x; // @color", "color"),
        ("uniform vec2 x; // @color", "color"),
        ("uniform ivec3 x; // @color", "color"),
        ("uniform float x; // @enum(A, B)", "enum"),
        ("uniform ivec2 x; // @enum(A, B)", "enum"),
        ('uniform vec3 x; // @texture("a.png")', "texture"),
        ("uniform bool x; // @range(0, 1)", "range"),
        ("uniform sampler2D x; // @step(1)", "step"),
        ("uniform bool x; // @log", "log"),
        ("uniform int x; // @enum(A, B) @range(0, 5)", "range"),
    ],
)
def test_annotation_that_does_not_apply_warns(decl: str, dropped: str) -> None:
    (p,), warnings = params(decl)
    assert len(warnings) == 1
    assert warnings[0].message.startswith(f"@{dropped} ") and "ignored" in warnings[0].message
    assert str(warnings[0]).startswith("fx.frag:1: warning: ")


def test_default_outside_range_warns_but_is_kept() -> None:
    (p,), warnings = params("uniform float x = 5.0; // @range(0, 1)")
    assert p.default == 5.0 and "outside @range" in warnings[0].message


def test_labels_groups_and_tips() -> None:
    p = param("uniform float specExp = 1.0;")
    assert (p.label, p.group, p.tip) == ("Spec Exp", "Parameters", "")
    p = param('uniform float specExp = 1.0; // @label("Specular exponent") @group(Cornea) Sharpness')
    assert (p.label, p.group, p.tip) == ("Specular exponent", "Cornea", "Sharpness")
    p = param('uniform float x; // prose loses @tip("Tip, with commas")')
    assert p.tip == "Tip, with commas"


def test_location_and_passes() -> None:
    (p,), _ = params("\n\nuniform float x;", pass_name="blur")
    assert p.location == SourceLocation("fx.frag", 3)
    assert p.passes == ("blur",)
    assert param("uniform float x;").passes == ()


def test_builtins_are_not_params() -> None:
    ps, warnings = params("uniform float u_time;\nuniform mat4 u_faceViews[6];\nuniform float gain;")
    assert [p.name for p in ps] == ["gain"]
    assert warnings == []


def test_builtin_with_wrong_type_warns() -> None:
    ps, warnings = params("uniform int u_time;\nuniform mat4 u_faceViews;")
    assert ps == []
    assert ["u_time" in warnings[0].message, "mat4[6]" in warnings[1].message] == [True, True]


def test_stages_of_one_pass_share_a_uniform() -> None:
    vert, _ = parse_uniforms("uniform float gain = 1.0;\nuniform vec3 tint;", ("a.vert",))
    frag, _ = parse_uniforms("uniform float gain = 2.0;\nuniform vec4 tint;", ("a.frag",))
    warnings: list[ParseWarning] = []
    ps = build_params(vert + frag, warnings, "main")
    assert [(p.name, p.type, p.default) for p in ps] == [
        ("gain", "float", 1.0),
        ("tint", "vec3", (0.0, 0.0, 0.0)),
    ]
    assert len(warnings) == 1 and str(warnings[0]).startswith("a.frag:2: warning: 'tint' is a vec4 here")


def test_every_non_builtin_uniform_is_a_param() -> None:
    text = "".join(f"uniform {t} p_{k};\n" for k, t in enumerate(sorted(GLSL_TYPES)))
    ps, _ = params(text)
    assert [p.type for p in ps] == sorted(GLSL_TYPES)


# ------------------------------------------------------------------ merge and activity


def test_merge_params() -> None:
    first, _ = params("uniform float gain = 1.0;\nuniform vec3 tint;", "blur")
    second, _ = params("uniform float gain = 2.0;  // @range(0, 9)\nuniform float extra;", "composite")
    third, _ = params("uniform int tint;\nuniform float gain;", "blur")
    warnings: list[ParseWarning] = []
    merged = merge_params([first, second, third], warnings)
    assert [(p.name, p.passes) for p in merged] == [
        ("gain", ("blur", "composite")),
        ("tint", ("blur",)),
        ("extra", ("composite",)),
    ]
    assert merged[0].default == 1.0 and merged[0].maximum == 2.0  # the first declaration wins
    assert len(warnings) == 1 and "'tint' is a int here but a vec3 in blur" in warnings[0].message
    assert merge_params([first, third]) == merge_params([first, third], [])  # warnings are optional


def test_merge_keeps_a_param_active_if_any_pass_uses_it() -> None:
    a = mark_active(params("uniform float g;", "a")[0], [])
    b = mark_active(params("uniform float g;", "b")[0], ["g"])
    (m,) = merge_params([a, b])
    assert m.active and m.inactive_reason == "" and m.passes == ("a", "b")
    (m,) = merge_params([a, a])
    assert not m.active and m.inactive_reason


def test_mark_active() -> None:
    ps, _ = params("uniform float a;\nuniform float b;\nuniform float w[4];\nuniform sampler2D t;")
    marked = mark_active(ps, {"a", "w[0]", "t"})
    assert [(p.name, p.active) for p in marked] == [("a", True), ("b", False), ("w", True), ("t", True)]
    assert marked[1].inactive_reason == "optimised out by the shader compiler"
    again = mark_active(marked, {"b"}, reason="dead branch")
    assert [(p.active, p.inactive_reason) for p in again] == [
        (False, "dead branch"),
        (True, ""),
        (False, "dead branch"),
        (False, "dead branch"),
    ]
    assert mark_active(ps, {"w"})[2].active


# ------------------------------------------------------------------ docs cannot drift


def test_builtins_doc_lists_exactly_the_table() -> None:
    rows = re.findall(
        r"^\| `(\w+)` \| `([\w\[\]]+)` \| (.+) \|$", (ROOT / "docs" / "builtins.md").read_text(), re.M
    )
    documented = [(name, type_) for name, type_, _ in rows]
    table = [(b.name, b.type + (f"[{b.array_size}]" if b.array_size else "")) for b in BUILTINS]
    assert sorted(documented) == sorted(table)
    assert len(documented) == len(set(documented))


def test_annotations_doc_covers_the_vocabulary() -> None:
    text = (ROOT / "docs" / "annotations.md").read_text()
    assert [name for name in KNOWN_ANNOTATIONS if f"`@{name}" not in text] == []


# ------------------------------------------------------------------ the all-forms fixture

# name: (type, widget, default, array_size, minimum, maximum, extra attributes)
EXPECTED: dict[str, tuple[str, Widget, Value, int | None, float | None, float | None, dict[str, object]]] = {
    "specExp": ("float", Widget.SLIDER, 4000.0, None, 1.0, 8000.0,
                {"log": True, "group": "Cornea", "label": "Specular exponent"}),
    "wrap": ("float", Widget.SLIDER, 0.2, None, 0.0, 1.0, {"step": 0.01, "tip": "Wrap lighting, 0 to 1"}),
    "gain": ("float", Widget.SLIDER, 1.0, None, 0.0, 2.0,
             {"tip": "Overall gain of the effect", "range_inferred": True}),
    "bias": ("float", Widget.SLIDER, 0.5, None, 0.0, 1.0, {}),
    "tiny": ("float", Widget.SLIDER, 0.001, None, 0.0, 0.002, {}),
    "suffixed": ("float", Widget.SLIDER, 2.0, None, 0.0, 4.0, {}),
    "negative": ("float", Widget.SLIDER, -0.25, None, -0.5, 0.0, {}),
    "zero": ("float", Widget.SLIDER, 0.0, None, 0.0, 1.0, {}),
    "twoPi": ("float", Widget.SLIDER, 6.28318, None, 0.0, 12.56636, {}),
    "tau": ("float", Widget.SLIDER, 6.28318, None, 0.0, 12.56636, {}),
    "marchMode": ("int", Widget.COMBO, 1, None, 0, 1, {"choices": ("Parallax", "Distance")}),
    "quality": ("int", Widget.COMBO, 2, None, 0, 2, {"choices": ("Low", "Medium", "High")}),
    "steps": ("int", Widget.SLIDER, 31, None, 0, 62, {"step": 1}),
    "seed": ("uint", Widget.SLIDER, 3, None, 0, 10, {}),
    "offsetPx": ("int", Widget.SLIDER, -4, None, -10, 0, {}),
    "showVeins": ("bool", Widget.CHECKBOX, True, None, None, None, {"group": "Skin"}),
    "debugView": ("bool", Widget.NONE, False, None, None, None, {"hidden": True}),
    "drift": ("float", Widget.DRAG, 0.5, None, 0.0, 1.0, {}),
    "noiseFreq": ("float", Widget.SLIDER, 16.0, None, 8.0, 64.0,
                  {"step": 1.0, "group": "Noise", "tip": "Noise frequency of layer one.",
                   "label": "Noise Freq"}),
    "a": ("float", Widget.SLIDER, 1.0, None, 0.0, 5.0, {}),
    "b": ("float", Widget.SLIDER, 0.0, None, 0.0, 5.0, {}),
    "c": ("float", Widget.SLIDER, 2.0, None, 0.0, 5.0, {}),
    "located": ("float", Widget.SLIDER, 0.75, None, 0.0, 1.5, {}),
    "highValue": ("float", Widget.SLIDER, 1.5, None, 0.0, 3.0, {"label": "High Value"}),
    "tint": ("vec3", Widget.COLOR, (0.5, 0.5, 0.5), None, 0.0, 1.0, {}),
    "veinMap": ("sampler2D", Widget.TEXTURE, "textures/veins.png", None, None, None,
                {"texture": "textures/veins.png"}),
    "envMap": ("samplerCube", Widget.TEXTURE, None, None, None, None, {"texture": None}),
    "shadowMap": ("sampler2DShadow", Widget.NONE, None, None, None, None, {"hidden": True}),
    "irisColor": ("vec3", Widget.COLOR, (0.25, 0.45, 0.8), None, 0.0, 1.0, {"group": "Eye"}),
    "glow": ("vec4", Widget.COLOR, (2.0, 2.0, 2.0, 0.5), None, 0.0, 2.0, {}),
    "rimColor": ("vec4", Widget.COLOR, (1.0, 1.0, 1.0, 1.0), None, 0.0, 1.0, {}),
    "offset": ("vec2", Widget.VECTOR, (0.1, -0.3), None, -0.6, 0.6, {}),
    "cells": ("ivec2", Widget.VECTOR, (4, 8), None, 0, 16, {}),
    "counts": ("uvec3", Widget.VECTOR, (1, 2, 3), None, 0, 10, {}),
    "flags": ("bvec2", Widget.VECTOR, (True, False), None, None, None, {}),
    "basis": ("mat3", Widget.MATRIX, (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0), None, None, None, {}),
    "scale2": ("mat2", Widget.MATRIX, (2.0, 0.0, 0.0, 2.0), None, None, None, {}),
    "xform": ("mat4", Widget.MATRIX, tuple(float(i % 5 == 0) for i in range(16)), None, None, None, {}),
    "shear": ("mat2x3", Widget.MATRIX, (1.0, 2.0, 3.0, 4.0, 5.0, 6.0), None, None, None, {}),
    "weights": ("float", Widget.VECTOR, (0.1, 0.2, 0.4, 0.2, 0.1), 5, 0.0, 0.8, {}),
    "taps": ("float", Widget.VECTOR, (1.0, 2.0, 3.0), 3, 0.0, 6.0, {}),
    "palette": ("vec3", Widget.COLOR, ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)), 2, 0.0, 1.0, {}),
    "kernel": ("float", Widget.VECTOR, (0.0, 0.0, 0.0, 0.0), 4, 0.0, 1.0, {}),
    "pair": ("float", Widget.VECTOR, (1.0, 2.0), 2, 0.0, 4.0, {}),
    "multi": ("vec4", Widget.VECTOR, (0.1, 0.2, 0.3, 0.4), None, 0.0, 1.0, {"range_inferred": False}),
    "detail": ("float", Widget.SLIDER, 1.0, None, 0.0, 2.0, {}),
    "hqOnly": ("float", Widget.SLIDER, 3.0, None, 0.0, 10.0, {"label": "Hq Only"}),
    "swizzled": ("float", Widget.SLIDER, 0.0, None, 0.0, 1.0, {}),
    "typo": ("float", Widget.SLIDER, 1.0, None, 0.0, 2.0, {}),
}  # fmt: skip

EXPECTED_WARNINGS = [
    (89, "uniform of type 'Light' cannot become a parameter"),
    (90, "uniform block 'Lights' skipped"),
    (91, "@range needs two numbers"),
    (91, "default of 'swizzled' not evaluated (swizzles and member access are not evaluated)"),
    (92, "unknown annotation @rnage; did you mean @range?"),
]


def test_all_forms_fixture() -> None:
    text = (DATA / "all_forms.glsl").read_text()
    decls, warnings = parse_uniforms(text, ("effects/test/all_forms.glsl",))
    assert [d.name for d in decls][:2] == ["u_time", "u_resolution"]
    ps = build_params(decls, warnings, "main")
    assert [p.name for p in ps] == list(EXPECTED)
    lines = text.splitlines()
    for p in ps:
        type_name, widget, default, array_size, lo, hi, extra = EXPECTED[p.name]
        assert (p.type, p.widget, p.array_size) == (type_name, widget, array_size), p.name
        assert p.default == default, p.name
        assert (p.minimum, p.maximum) == (lo, hi), p.name
        for key, value in extra.items():
            assert getattr(p, key) == value, (p.name, key)
        assert p.passes == ("main",)
        assert p.location is not None and p.location.path == "effects/test/all_forms.glsl"
        assert re.search(rf"\b{p.name}\b", lines[p.location.line - 1]), p.name
    got = [(w.location.line, w.message) for w in warnings]
    assert len(got) == len(EXPECTED_WARNINGS), [str(w) for w in warnings]
    for (line, message), (want_line, want) in zip(got, EXPECTED_WARNINGS, strict=True):
        assert line == want_line and want in message, (line, message)


def test_hdr_colours_take_their_top_intensity_and_need_a_colour() -> None:
    from fxlab.params.build import build_params
    from fxlab.params.colour import hdr_join, hdr_split, srgb_hex
    from fxlab.shaders.uniforms import parse_uniforms

    src = ("uniform vec3 light = vec3(4.0, 2.0, 1.0);  // @color @hdr(64)\n"
           "uniform vec3 sky = vec3(0.5);  // @color @hdr\n"
           "uniform float gain = 1.0;  // @hdr\n"
           "uniform vec3 bad = vec3(1.0);  // @color @hdr(0)\n")
    warnings: list[ParseWarning] = []
    decls, parse_warnings = parse_uniforms(src, ("x.frag",))
    warnings.extend(parse_warnings)
    specs = {p.name: p for p in build_params(decls, warnings)}
    assert specs["light"].hdr == 64.0 and (specs["light"].minimum, specs["light"].maximum) == (0.0, 64.0)
    assert specs["sky"].hdr == 16.0 and not specs["sky"].range_inferred
    assert specs["gain"].hdr is None and specs["bad"].hdr is None
    text = [w.message for w in warnings]
    assert any("@hdr needs @color" in m for m in text), text
    assert any("max intensity must be positive" in m for m in text), text
    assert hdr_split((4.0, 2.0, 1.0)) == ((1.0, 0.5, 0.25), 4.0)
    assert hdr_split((0.5, 0.2, 0.1, 0.7)) == ((0.5, 0.2, 0.1, 0.7), 1.0)  # ordinary colours stay as they are
    assert hdr_join((1.0, 0.5, 0.25), 4.0) == (4.0, 2.0, 1.0)
    assert srgb_hex((1.0, 0.2159, 0.0)) == "#FF8000" and srgb_hex((5.0, -1.0, 0.5)) == "#FF00BC"


def test_direction_parameters_are_unit_vectors_turned_by_angles() -> None:
    import math

    from fxlab.params.build import build_params
    from fxlab.params.direction import drag, from_angles, gizmo_tip, normalise, to_angles
    from fxlab.shaders.uniforms import parse_uniforms

    src = ("uniform vec3 sunDir = vec3(0.0, 1.0, 1.0);  // @direction\n"
           "uniform float notOne = 1.0;  // @direction\n")
    decls, parse_warnings = parse_uniforms(src, ("x.frag",))
    warnings = list(parse_warnings)
    specs = {p.name: p for p in build_params(decls, warnings)}
    assert specs["sunDir"].direction and (specs["sunDir"].minimum, specs["sunDir"].maximum) == (-1.0, 1.0)
    assert not specs["notOne"].direction
    assert any("@direction needs a vec3" in w.message for w in warnings)
    assert normalise((0.0, 3.0, 4.0)) == pytest.approx((0.0, 0.6, 0.8)) and normalise((0, 0, 0)) == (0.0, 0.0, 1.0)
    az, el = to_angles((1.0, 1.0, 0.0))
    assert (az, el) == pytest.approx((math.pi / 2, math.pi / 4))
    assert from_angles(0.0, 0.0) == (0.0, 0.0, 1.0)
    turned = drag((0.0, 0.0, 1.0), 100 * math.pi / 2, 0.0, rad_per_px=0.01)  # a quarter turn to the right
    assert turned == pytest.approx((1.0, 0.0, 0.0), abs=1e-12)
    up = drag((0.0, 0.0, 1.0), 0.0, -1000.0)  # dragging up raises it, never past the pole
    assert up[1] == pytest.approx(math.sin(math.radians(89.9))) and abs(math.hypot(*up) - 1) < 1e-12
    assert gizmo_tip((0.0, 1.0, 0.0), 20.0) == (0.0, -20.0, True) and gizmo_tip((0, 0, -1), 20.0)[2] is False

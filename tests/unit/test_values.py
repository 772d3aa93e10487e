"""coerce_value / check_range / to_yaml_value: what each GLSL type accepts and refuses."""

from __future__ import annotations

import math

import pytest

from fxlab.params.spec import ParamSpec, Value, Widget
from fxlab.params.values import (
    ParamValueError,
    check_range,
    closest_name,
    coerce_value,
    expected_text,
    to_yaml_value,
)


def spec(type_: str, widget: Widget = Widget.DRAG, **kw: object) -> ParamSpec:
    return ParamSpec("p", type_, None, widget, **kw)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("type_", "raw", "want"),
    [
        ("float", 1.5, 1.5),
        ("float", 2, 2.0),
        ("float", "1e3", 1000.0),  # PyYAML 1.1 leaves `1e3` a string
        ("float", -0.0, -0.0),
        ("int", 3, 3),
        ("int", 3.0, 3),
        ("int", -(2**31), -(2**31)),
        ("uint", 0, 0),
        ("uint", 2**32 - 1, 2**32 - 1),
        ("bool", True, True),
        ("bool", False, False),
        ("vec2", [1, 2.5], (1.0, 2.5)),
        ("vec3", (0.1, 0.2, 0.3), (0.1, 0.2, 0.3)),
        ("ivec3", [1, 2.0, -3], (1, 2, -3)),
        ("uvec2", [0, 7], (0, 7)),
        ("bvec2", [True, False], (True, False)),
        ("mat2", [1, 2, 3, 4], (1.0, 2.0, 3.0, 4.0)),
        ("mat2", [[1, 2], [3, 4]], (1.0, 2.0, 3.0, 4.0)),
        ("mat2x3", [[1, 2, 3], [4, 5, 6]], (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)),
        ("mat3x2", [[1, 2], [3, 4], [5, 6]], (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)),
        ("sampler2D", "textures/veins.png", "textures/veins.png"),
        ("samplerCube", None, None),
    ],
)
def test_accepts(type_: str, raw: object, want: Value) -> None:
    got = coerce_value(spec(type_), raw)
    assert got == want
    assert type(got) is type(want)
    if isinstance(want, tuple):
        assert isinstance(got, tuple)
        assert [type(x) for x in got] == [type(x) for x in want]


@pytest.mark.parametrize(
    ("type_", "raw", "fragment"),
    [
        ("float", "abc", "'abc' (text)"),
        ("float", True, "true (a boolean)"),
        ("float", None, "nothing (null)"),
        ("float", math.nan, "not a finite number"),
        ("float", math.inf, "not a finite number"),
        ("float", 1e39, "32-bit float"),
        ("float", 10**400, "32-bit float"),
        ("float", [1.0], "a list of 1 item"),
        ("int", 1.5, "not a whole number"),
        ("int", 2**31, "outside the int range"),
        ("int", "3", "'3' (text)"),
        ("uint", -1, "outside the uint range"),
        ("bool", 1, "expected bool: true or false, got 1"),
        ("bool", "true", "'true' (text)"),
        ("bool", "yes", "'yes' (text)"),
        ("vec3", 0.5, "a list of 3 numbers, got 0.5"),  # no splat
        ("vec3", [1, 2], "got a list of 2 items"),
        ("vec3", [1, "x", 3], "component 1: expected a number, got 'x' (text)"),
        ("vec3", {"x": 1}, "got a mapping"),
        ("vec2", [1, math.nan], "component 1"),
        ("ivec2", [1, 1.5], "component 1"),
        ("uvec2", [1, -1], "component 1"),
        ("bvec2", [1, 0], "component 0"),
        ("mat2", [1, 2, 3], "got a list of 3 items"),
        ("mat2", [[1, 2], [3]], "column 1 has 1 numbers, not 2"),
        ("mat2", [[1, 2], [3, "x"]], "expected a number"),
        ("sampler2D", "", "texture path"),
        ("sampler2D", 3, "texture path"),
    ],
)
def test_refuses(type_: str, raw: object, fragment: str) -> None:
    with pytest.raises(ParamValueError) as info:
        coerce_value(spec(type_), raw)
    assert fragment in str(info.value)
    assert info.value.expected == expected_text(spec(type_))


def test_hex_colours() -> None:
    c3 = spec("vec3", Widget.COLOR)
    c4 = spec("vec4", Widget.COLOR)
    assert coerce_value(c3, "#ff8800") == (1.0, 0x88 / 255, 0.0)
    assert coerce_value(c3, "#F80") == (1.0, 0x88 / 255, 0.0)
    assert coerce_value(c4, "#ff880080") == (1.0, 0x88 / 255, 0.0, 0x80 / 255)
    assert coerce_value(c4, "#ff8800") == (1.0, 0x88 / 255, 0.0, 1.0)  # alpha defaults to opaque
    assert coerce_value(c3, [0.1, 0.2, 0.3]) == (0.1, 0.2, 0.3)
    with pytest.raises(ParamValueError, match="has an alpha"):
        coerce_value(c3, "#ff880080")
    with pytest.raises(ParamValueError):
        coerce_value(c3, "#ff88")  # 4 digits: #rgba, which a vec3 has no room for
    with pytest.raises(ParamValueError):
        coerce_value(c3, "#gg8800")
    with pytest.raises(ParamValueError):  # only @color vectors read hex
        coerce_value(spec("vec3"), "#ff8800")
    assert "hex colour" in expected_text(c3)


def test_enum() -> None:
    e = spec("int", Widget.COMBO, choices=("Parallax", "Distance"))
    assert coerce_value(e, "Distance") == 1
    assert coerce_value(e, "distance") == 1
    assert coerce_value(e, 0) == 0
    assert coerce_value(e, 1.0) == 1
    assert to_yaml_value(e, 1) == "Distance"
    with pytest.raises(ParamValueError) as info:
        coerce_value(e, "Distanse")
    assert "Parallax, Distance" in info.value.message
    assert "did you mean 'Distance'?" in info.value.message
    with pytest.raises(ParamValueError, match="out of range"):
        coerce_value(e, 2)
    with pytest.raises(ParamValueError):
        coerce_value(e, True)


def test_enum_prefers_exact_case() -> None:
    e = spec("int", Widget.COMBO, choices=("low", "Low"))
    assert coerce_value(e, "Low") == 1
    assert coerce_value(e, "low") == 0
    with pytest.raises(ParamValueError):
        coerce_value(e, "LOW")  # ambiguous without an exact match


def test_arrays() -> None:
    a = spec("float", array_size=3)
    assert coerce_value(a, [1, 2, 3]) == (1.0, 2.0, 3.0)
    with pytest.raises(ParamValueError, match="a list of 2 items"):
        coerce_value(a, [1, 2])
    with pytest.raises(ParamValueError) as info:
        coerce_value(a, [1, "x", 3])
    assert info.value.index == 1
    assert "item 1" in info.value.message
    v = spec("vec2", array_size=2)
    assert coerce_value(v, [[1, 2], [3, 4]]) == ((1.0, 2.0), (3.0, 4.0))
    assert to_yaml_value(v, ((1.0, 2.0), (3.0, 4.0))) == [[1.0, 2.0], [3.0, 4.0]]
    m = spec("mat2", array_size=1)
    assert to_yaml_value(m, ((1.0, 2.0, 3.0, 4.0),)) == [[[1.0, 2.0], [3.0, 4.0]]]
    assert expected_text(a) == "float[3]: a list of 3 items, each a number"


def test_expected_text() -> None:
    assert expected_text(spec("vec3")) == "vec3: a list of 3 numbers"
    assert expected_text(spec("float")) == "float: a number"
    assert expected_text(spec("bool")) == "bool: true or false"
    assert "columns" in expected_text(spec("mat3"))


def test_to_yaml_matrix_columns() -> None:
    assert to_yaml_value(spec("mat2x3"), (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)) == [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]
    assert to_yaml_value(spec("vec2"), (1.0, 2.0)) == [1.0, 2.0]
    assert to_yaml_value(spec("float"), 0.5) == 0.5


def test_check_range() -> None:
    s = spec("float", Widget.SLIDER, minimum=0.0, maximum=1.0)
    assert check_range(s, 0.5) is None
    assert check_range(s, 1.0) is None
    assert check_range(s, 1.7) == "1.7 is above the maximum 1.0 of @range(0, 1)"
    assert check_range(s, -0.5) == "-0.5 is below the minimum 0.0 of @range(0, 1)"
    inferred = spec("float", Widget.SLIDER, minimum=0.0, maximum=1.0, range_inferred=True)
    assert check_range(inferred, 50.0) is None
    v = spec("vec3", Widget.COLOR, minimum=0.0, maximum=1.0)
    assert check_range(v, (0.0, 2.0, 0.0)) == "component 1 (2.0) is above the maximum 1.0 of @range(0, 1)"
    i = spec("int", Widget.SLIDER, minimum=0, maximum=10)
    assert check_range(i, 12) == "12 is above the maximum 10 of @range(0, 10)"
    assert (
        check_range(spec("float", minimum=2.0), 1.0) == "1.0 is below the minimum 2.0 of the declared range"
    )
    assert check_range(spec("bool", minimum=0.0, maximum=1.0), True) is None


def test_closest_name() -> None:
    assert closest_name("specexp", ["specExp", "wrap"]) == "specExp"
    assert closest_name("specExpp", ["specExp", "wrap"]) == "specExp"
    assert closest_name("zzzz", ["specExp", "wrap"]) is None

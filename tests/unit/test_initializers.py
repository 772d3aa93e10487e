"""Stripping uniform initializers keeps declarations, lines and everything else intact."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from fxlab.shaders.initializers import strip_uniform_initializers


def test_initializers_go_and_declarations_stay() -> None:
    src = (
        "uniform float a = 1.0, b, c = vec2(1, 2).x;  // @range(0, 5) = x;\n"
        "uniform vec3 tint = vec3(0.5,\n   0.2, 0.1);  // @color\n"
        "layout(location = 3) uniform float located = 0.75;\n"
        "uniform float w[3] = float[](1.0, 2.0, 3.0);\n"
        "/* uniform float z = 2.0; */\n"
        "uniform Lights { vec4 p[4]; } lights;\n"
        "float keep = 2.0;\n"
    )
    out = strip_uniform_initializers(src)
    assert "uniform float a, b, c;  // @range(0, 5) = x;" in out
    assert "uniform vec3 tint\n;" in out
    assert "layout(location = 3) uniform float located;" in out
    assert "uniform float w[3];" in out
    assert "/* uniform float z = 2.0; */" in out
    assert "uniform Lights { vec4 p[4]; } lights;" in out
    assert "float keep = 2.0;" in out
    assert out.count("\n") == src.count("\n")


@given(st.text(alphabet="uniform floatvec3()=,;{}/*\n 0.5abc", max_size=200))
def test_never_raises_and_keeps_line_count(text: str) -> None:
    out = strip_uniform_initializers(text)
    assert out.count("\n") == text.count("\n")


def test_only_the_named_uniforms_lose_their_initializers() -> None:
    text = "uniform float a = 1.0, b = 2.0;\nuniform vec2 c[2] = vec2[2](vec2(1), vec2(2));\nuniform int d = 3;\n"
    out = strip_uniform_initializers(text, names={"b", "c"})
    assert out == "uniform float a = 1.0, b;\nuniform vec2 c[2];\nuniform int d = 3;\n"
    assert strip_uniform_initializers(text, names=()) == text

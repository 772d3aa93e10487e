"""`fxlab lift`: tokenizer, which literals become uniforms, names, annotations, the command."""

from __future__ import annotations

from pathlib import Path
from textwrap import dedent

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fxlab.cli import main
from fxlab.lift import LiftError, lift_file, lift_source
from fxlab.lift.scan import is_math_constant
from fxlab.lift.tokens import number_info, tokenize
from fxlab.params.build import build_params
from fxlab.shaders.uniforms import parse_uniforms

PLAIN = dedent("""\
    #version 330
    // a plain shader, as a user brings it
    #define STEPS 8
    #define GAIN 1.5
    in vec2 v_uv;
    out vec4 fragColor;
    const float SPEED = 2.5;
    const float PI = 3.14159265;
    const int N = 4;
    const vec3 TINT = vec3(0.9, 0.6, 0.3);
    const float SIZE = 3.0;
    float arr[int(SIZE)];
    uniform float u_time;
    uniform float gain = 0.75;

    float wave(float x) {
        return sin(x * 12.0 + u_time * SPEED) * 0.5 + 0.5;
    }

    void main() {
        vec3 col = vec3(0.2, 0.4, 0.8);
        float a = 0.2, b = -0.35;
        for (float t = 0.0; t < 4.5; t += 0.5) { a += 0.01; }
        int i = 3;
        while (a < 2.5) { a *= 1.5; }
        col *= wave(v_uv.x * -3.0) * 1e-1 + TINT * .25;
        col = mix(col, vec3(1.0), smoothstep(0.3, 0.7, v_uv.y));
        const float local = 4.0;
        fragColor.rgb = pow(col, vec3(1.0 / 2.2)) * 2.f * local + arr[i] * 1.5lf;
        fragColor.a = clamp(a, -1.0, 1.0);
    }
""")


def lifted_params(text: str) -> dict[str, object]:
    decls, warnings = parse_uniforms(text, ("lifted.frag",))
    assert warnings == []
    collected: list[object] = []
    params = build_params(decls, collected)  # type: ignore[arg-type]
    assert collected == []
    return {p.name: p for p in params}


# -- tokenizer ----------------------------------------------------------------------------------


def test_tokens_cover_the_source_exactly_and_numbers_are_single_tokens() -> None:
    toks = tokenize(PLAIN)
    assert "".join(t.text for t in toks) == PLAIN
    nums = [t.text for t in toks if t.kind == "num"]
    for literal in ("1e-1", ".25", "2.f", "1.5lf", "-3.0"[1:], "3.14159265"):
        assert literal in nums
    swizzle = [t.text for t in tokenize("v.xy + 1.0.x")]
    assert swizzle == ["v", ".", "xy", " ", "+", " ", "1.0", ".", "x"]
    assert [t.kind for t in tokenize("#define A 1.5\n  # if A\nx")][:4] == ["directive", "nl", "ws", "directive"]


def test_number_kinds() -> None:
    assert number_info("1e-3").is_float and number_info("1e-3").value == pytest.approx(0.001)
    assert number_info("2.f").plain == "2.0" and number_info(".5").plain == "0.5"
    assert number_info("1.5lf").is_double and not number_info("1.5lf").is_float
    for text, value in (("017", 15), ("0x1Fu", 31), ("3u", 3), ("42", 42)):
        info = number_info(text)
        assert not info.is_float and info.value == value


def test_unterminated_comment_names_file_and_line() -> None:
    with pytest.raises(LiftError, match=r"bad\.frag:2: unterminated"):
        lift_source("void main() {}\n/* open", "bad.frag")


@settings(max_examples=60, deadline=None)
@given(st.text(alphabet=" \t\n+-*/.,;(){}[]#0123456789abcefxXuUlLF_=/*", max_size=80))
def test_any_text_round_trips_or_fails_cleanly(text: str) -> None:
    try:
        toks = tokenize(text)
    except LiftError:
        assert "/*" in text
        return
    assert "".join(t.text for t in toks) == text


# -- what is lifted -----------------------------------------------------------------------------


def test_tunable_literals_become_uniforms_and_the_rest_stays() -> None:
    result = lift_source(PLAIN, "plain.frag")
    by_name = {x.name: x for x in result.lifted}
    reasons = {(s.line, s.text): s.reason for s in result.skipped}
    assert reasons[(23, "4.5")] == reasons[(23, "0.0")] == "loop bound"
    assert reasons[(25, "2.5")] == "loop bound"  # a while condition
    assert reasons[(28, "4.0")] == "const"
    assert reasons[(29, "1.5lf")] == "double"
    assert reasons[(14, "0.75")] == "uniform default"
    assert reasons[(4, "1.5")] == "#define"
    assert reasons[(11, "SIZE")] == "const used in a constant expression"
    assert reasons[(30, "-1.0"[1:])] == "0, 1 or -1"
    assert (8, "3.14159265") in reasons  # pi is not a look
    # the body of the for loop is ordinary code
    assert by_name["k_main_a_2"].initializer == "0.01"
    # integers are never touched
    assert "int i = 3;" in result.text and "float arr[int(SIZE)];" in result.text
    # global consts become uniforms in place, the others stay const
    assert "uniform float SPEED = 2.5;  // @range(0, 5)" in result.text
    assert "uniform vec3 TINT = vec3(0.9, 0.6, 0.3);" in result.text
    assert "const float PI" in result.text and "const float SIZE = 3.0;" in result.text
    assert "const int N = 4;" in result.text


def test_names_come_from_function_variable_and_callee() -> None:
    result = lift_source(PLAIN, "plain.frag")
    names = [x.name for x in result.lifted if x.function]
    assert names == [
        "k_wave_sin", "k_wave_1", "k_wave_2",
        "k_main_col_1", "k_main_a_1", "k_main_b", "k_main_a_2", "k_main_a_3",
        "k_main_col_wave", "k_main_col_2", "k_main_col_3",
        "k_main_col_smoothstep_1", "k_main_col_smoothstep_2",
        "k_main_fragColor_vec3", "k_main_fragColor",
    ]  # fmt: skip
    assert lift_source(PLAIN, "plain.frag").text == result.text  # deterministic


def test_unary_minus_and_vectors_and_exponents_keep_their_value() -> None:
    result = lift_source(PLAIN, "plain.frag")
    by_name = {x.name: x for x in result.lifted}
    assert by_name["k_main_b"].value == (-0.35,) and (by_name["k_main_b"].minimum, by_name["k_main_b"].maximum) == (
        pytest.approx(-0.7), 0.0)  # fmt: skip
    assert "* k_main_col_wave)" in result.text  # the minus went into the value
    col = by_name["k_main_col_1"]
    assert col.type == "vec3" and col.value == (0.2, 0.4, 0.8) and col.color
    assert "vec3 col = k_main_col_1;" in result.text
    assert by_name["k_main_col_2"].initializer == "1e-1"
    assert by_name["k_main_fragColor"].initializer == "2.0"  # 2.f without its suffix


def test_lifted_uniforms_parse_back_with_their_defaults_ranges_and_groups() -> None:
    result = lift_source(PLAIN, "plain.frag")
    params = lifted_params(result.text)
    for item in result.lifted:
        p = params[item.name]
        default = p.default if isinstance(p.default, tuple) else (p.default,)
        np.testing.assert_allclose(default, item.value)
        assert (p.minimum, p.maximum) == (pytest.approx(item.minimum), pytest.approx(item.maximum))
        assert not p.range_inferred  # lift writes the range down
        assert p.group == (f"{item.function}()" if item.function else "Constants")
    assert params["k_wave_sin"].tip.startswith("line 17: return sin(x * 12.0")
    assert params["gain"].default == 0.75  # existing uniforms untouched


def test_lifting_twice_changes_nothing_more() -> None:
    once = lift_source(PLAIN, "plain.frag").text
    again = lift_source(once, "plain.frag")
    assert again.text == once and again.lifted == []


def test_generated_names_never_collide_with_the_shader() -> None:
    src = "float k_main_v;\nvoid main() { float v = 0.3 + k_main_v; float w = 0.25; }\n"
    result = lift_source(src)
    assert [x.name for x in result.lifted] == ["k_main_v_2", "k_main_w"]


def test_all_flag_lifts_structure_too() -> None:
    src = "void main() { float a = clamp(x, 0.0, 1.0) * 3.14159265; }\n"
    assert lift_source(src).lifted == []
    assert len(lift_source(src, lift_all=True).lifted) == 3


def test_uniforms_go_after_version_extensions_and_precision() -> None:
    src = "#version 300 es\n#extension GL_EXT_foo : enable\nprecision highp float;\n#ifdef X\n#endif\n" \
          "void main() { float a = 0.5; }\n"  # fmt: skip
    text = lift_source(src).text
    assert text.index("uniform float k_main_a") > text.index("precision highp float;")
    assert text.index("uniform float k_main_a") < text.index("#ifdef X")


@settings(max_examples=80, deadline=None)
@given(st.floats(min_value=1e-6, max_value=1e6, allow_nan=False).filter(lambda v: abs(v - 1) > 1e-9),
       st.sampled_from(["{:.6g}", "{:.3e}", "{:.9f}", "{!r}"]), st.booleans())  # fmt: skip
def test_any_float_literal_keeps_its_exact_value(value: float, fmt: str, negative: bool) -> None:
    literal = fmt.format(value)
    if "." not in literal and "e" not in literal:
        literal += ".0"
    src = f"out vec4 c;\nvoid main() {{ float v = 2.5 * {'-' if negative else ''}{literal}; c = vec4(v); }}\n"
    result = lift_source(src)
    expected = float(literal) * (-1 if negative else 1)
    if expected in (0.0, 1.0, -1.0) or is_math_constant(expected):
        return  # structural and well-known constants are left in place by design
    assert len(result.lifted) == 2
    p = lifted_params(result.text)["k_main_v_2"]
    assert np.float32(p.default) == np.float32(expected)


# -- the command --------------------------------------------------------------------------------


def test_command_writes_the_file_and_reports(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "plain.frag"
    src.write_text(PLAIN)
    out = tmp_path / "lifted.frag"
    assert main(["lift", str(src), "--out", str(out), "--no-render"]) == 0
    assert out.read_text() == lift_file(src).text
    err = capsys.readouterr().err
    assert "lifted 15 literal(s)" in err and "4 loop bound" in err and f"wrote {out}" in err
    assert main(["lift", str(src), "--no-render"]) == 0
    assert capsys.readouterr().out == out.read_text()


@pytest.mark.parametrize(("args", "message"), [
    (["lift", "missing.frag"], "missing.frag: no such file"),
    (["lift", "{src}", "--prefix", "9x"], "--prefix must be a GLSL identifier"),
    (["lift", "{src}", "--out", "{tmp}/no/such/dir/x.frag"], "does not exist"),
])  # fmt: skip
def test_command_errors_are_messages(tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str],
                                     message: str) -> None:  # fmt: skip
    src = tmp_path / "plain.frag"
    src.write_text(PLAIN)
    argv = [a.format(src=src, tmp=tmp_path) for a in args]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("fxlab lift: ") and message in err and "Traceback" not in err


def test_hash_noise_literals_stay_as_written() -> None:
    src = """float rand(vec2 co) { return fract(sin(dot(co, vec2(12.9898, 78.233))) * 43758.5453); }
float hash12(vec2 p) { vec3 p3 = fract(vec3(p.xyx) * 0.1031); p3 += dot(p3, p3.yzx + 33.33); return p3.x; }
void mainImage(out vec4 c, in vec2 f) {
    float n = fract(sin(f.x * 7.31) * 0.37);
    c = vec4(rand(f) * 0.8, hash12(f), n, 1.0) * 0.5;
}
"""
    result = lift_source(src)
    assert [x.initializer for x in result.lifted] == ["0.8", "0.5"]
    noise = sorted(s.text for s in result.skipped if s.reason == "hash noise")
    assert noise == sorted(["12.9898", "78.233", "43758.5453", "0.1031", "33.33", "7.31", "0.37"])


def test_only_keeps_the_chosen_candidates_and_an_isf_header_stays_first() -> None:
    src = '/*{"ISFVSN": "2", "INPUTS": []}*/\nvoid main() { gl_FragColor = vec4(0.2, 0.3, 0.4, 1.0) * 0.7 + 0.05; }\n'
    everything = lift_source(src)
    assert [x.initializer for x in everything.lifted] == ["vec4(0.2, 0.3, 0.4, 1.0)", "0.7", "0.05"]
    some = lift_source(src, only=[1], why={2: "changes pixels as a uniform"})
    assert [x.initializer for x in some.lifted] == ["0.7"]
    assert some.text.startswith('/*{"ISFVSN"') and "vec4(0.2, 0.3, 0.4, 1.0) * k_main_gl_FragColor + 0.05" in some.text
    reasons = {s.text: s.reason for s in some.skipped}
    assert reasons["0.05"] == "changes pixels as a uniform" and reasons["vec4(0.2, 0.3, 0.4, 1.0)"] == "over the cap"

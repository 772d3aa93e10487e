"""Uniform declaration parsing: every declaration form, locations, and that bad input only warns."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fxlab.params.spec import GLSL_TYPES, SourceLocation, Value
from fxlab.shaders.builtins import BUILTIN_NAMES
from fxlab.shaders.uniforms import Annotation, ParseWarning, UniformDecl, parse_uniforms


def decls(text: str, files: tuple[str, ...] = ("main.frag",)) -> list[UniformDecl]:
    found, warnings = parse_uniforms(text, files)
    assert warnings == [], [str(w) for w in warnings]
    return found


def one(text: str) -> UniformDecl:
    (decl,) = decls(text)
    return decl


def notes(decl: UniformDecl) -> dict[str, tuple[object, ...]]:
    return {a.name: a.args for a in decl.annotations}


# ------------------------------------------------------------------ declaration forms


@pytest.mark.parametrize("type_name", sorted(GLSL_TYPES))
def test_every_type(type_name: str) -> None:
    decl = one(f"uniform {type_name} x;")
    assert (decl.name, decl.type, decl.array_size, decl.default) == ("x", type_name, None, None)
    assert decl.location == SourceLocation("main.frag", 1)


@pytest.mark.parametrize(
    "text",
    [
        "layout(location = 3) uniform float x;",
        "layout(binding=2) uniform float x;",
        "layout(std140, binding = 1) uniform float x;",
        "uniform highp float x;",
        "uniform mediump float x;",
        "uniform lowp float x;",
        "uniform layout(location=0) highp float x;",
    ],
)
def test_qualifiers(text: str) -> None:
    decl = one(text)
    assert (decl.name, decl.type) == ("x", "float")


def test_sampler_with_binding() -> None:
    decl = one("layout(binding=2) uniform sampler2D t;")
    assert (decl.name, decl.type, decl.default) == ("t", "sampler2D", None)


@pytest.mark.parametrize(
    ("init", "type_name", "expected"),
    [
        ("1.0", "float", 1.0),
        ("1.", "float", 1.0),
        (".5", "float", 0.5),
        ("1e-3", "float", 0.001),
        ("1.5E+2", "float", 150.0),
        ("2.0f", "float", 2.0),
        ("2.0F", "float", 2.0),
        ("-0.25", "float", -0.25),
        ("- 2.0", "float", -2.0),
        ("1", "float", 1.0),
        ("0x1F", "int", 31),
        ("0X1f", "int", 31),
        ("017", "int", 15),
        ("-4", "int", -4),
        ("3u", "uint", 3),
        ("3", "uint", 3),
        ("0x10u", "uint", 16),
        ("true", "bool", True),
        ("false", "bool", False),
        ("3.14159 * 2.0", "float", 3.14159 * 2.0),
        ("1.0 + 2.0 * 3.0", "float", 7.0),
        ("(1.0 + 2.0) * 3.0", "float", 9.0),
        ("7 / 2", "int", 3),
        ("-7 / 2", "int", -3),
        ("7 % 3", "int", 1),
        ("1.0 / 4.0", "float", 0.25),
        ("radians(180.0)", "float", math.pi),
        ("pow(2.0, 10.0)", "float", 1024.0),
        ("clamp(5.0, 0.0, 1.0)", "float", 1.0),
        ("float(3)", "float", 3.0),
        ("int(2.7)", "int", 2),
        ("vec3(0.2, 0.4, 0.8)", "vec3", (0.2, 0.4, 0.8)),
        ("vec3(0.5)", "vec3", (0.5, 0.5, 0.5)),
        ("vec3(1, 2, 3)", "vec3", (1.0, 2.0, 3.0)),
        ("vec4(vec3(1.0), 0.5)", "vec4", (1.0, 1.0, 1.0, 0.5)),
        ("vec4(vec2(1.0, 2.0), vec2(3.0, 4.0))", "vec4", (1.0, 2.0, 3.0, 4.0)),
        ("vec2(vec4(1.0, 2.0, 3.0, 4.0))", "vec2", (1.0, 2.0)),
        ("vec3(1.0, 2.0, 3.0) * 2.0", "vec3", (2.0, 4.0, 6.0)),
        ("0.5 * vec2(1.0, -2.0) + vec2(1.0)", "vec2", (1.5, 0.0)),
        ("-vec2(1.0, 2.0)", "vec2", (-1.0, -2.0)),
        ("normalize(vec3(3.0, 0.0, 4.0))", "vec3", (0.6, 0.0, 0.8)),
        ("ivec2(4, 8)", "ivec2", (4, 8)),
        ("ivec2(4)", "ivec2", (4, 4)),
        ("uvec3(1u, 2u, 3u)", "uvec3", (1, 2, 3)),
        ("bvec2(true, false)", "bvec2", (True, False)),
        ("bvec3(true)", "bvec3", (True, True, True)),
        ("mat2(1.0, 2.0, 3.0, 4.0)", "mat2", (1.0, 2.0, 3.0, 4.0)),
        ("mat2(vec2(1.0, 2.0), vec2(3.0, 4.0))", "mat2", (1.0, 2.0, 3.0, 4.0)),
        ("mat3(1.0)", "mat3", (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)),
        ("mat2(2.0)", "mat2", (2.0, 0.0, 0.0, 2.0)),
        ("mat2x3(1.0)", "mat2x3", (1.0, 0.0, 0.0, 0.0, 1.0, 0.0)),
        ("mat3x2(1, 2, 3, 4, 5, 6)", "mat3x2", (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)),
        ("mat2(mat3(2.0))", "mat2", (2.0, 0.0, 0.0, 2.0)),
        ("mat3(mat2(2.0))", "mat3", (2.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0)),
        ("mat2(1.0) * 3.0", "mat2", (3.0, 0.0, 0.0, 3.0)),
    ],
)
def test_initializers(init: str, type_name: str, expected: Value) -> None:
    decl = one(f"uniform {type_name} x = {init};")
    assert decl.default == pytest.approx(expected)
    assert type(decl.default) is type(expected)
    if isinstance(expected, tuple):
        assert isinstance(decl.default, tuple)
        assert [type(c) for c in decl.default] == [type(c) for c in expected]


@pytest.mark.parametrize(
    ("text", "size", "expected"),
    [
        ("uniform float w[5];", 5, None),
        ("uniform float w[5] = float[](1.0, 2.0, 3.0, 4.0, 5.0);", 5, (1.0, 2.0, 3.0, 4.0, 5.0)),
        ("uniform float w[3] = float[3](1, 2, 3);", 3, (1.0, 2.0, 3.0)),
        ("uniform float w[] = float[](0.5, 0.25);", 2, (0.5, 0.25)),
        ("uniform float[2] w = float[2](1.0, 2.0);", 2, (1.0, 2.0)),
        ("uniform float[] w = float[](1.0, 2.0, 3.0);", 3, (1.0, 2.0, 3.0)),
        ("#define N 2\nuniform float w[N];", 2, None),
        ("#define N 2\nuniform float w[N * 2];", 4, None),
        ("uniform vec2 w[2] = vec2[](vec2(1.0), vec2(2.0, 3.0));", 2, ((1.0, 1.0), (2.0, 3.0))),
        ("uniform sampler2D w[4];", 4, None),
    ],
)
def test_arrays(text: str, size: int, expected: Value) -> None:
    decl = one(text)
    assert decl.name == "w"
    assert decl.array_size == size
    assert decl.default == expected


def test_several_names_share_annotations() -> None:
    found = decls("uniform float a = 1.0, b, c = 2.0;  // @range(0, 5)")
    assert [(d.name, d.default) for d in found] == [("a", 1.0), ("b", None), ("c", 2.0)]
    assert all(notes(d) == {"range": (0, 5)} for d in found)


def test_several_names_with_constructors_and_arrays() -> None:
    found = decls("uniform vec2 p = vec2(1.0, 2.0), q[2], r = vec2(0.5);")
    assert [(d.name, d.array_size, d.default) for d in found] == [
        ("p", None, (1.0, 2.0)),
        ("q", 2, None),
        ("r", None, (0.5, 0.5)),
    ]


def test_multi_line_declaration() -> None:
    text = (
        "uniform\n  vec3\n  tint =\n  vec3(0.1,\n       0.2,  // @color\n       0.3);  // Tint of the glass\n"
    )
    decl = one(text)
    assert decl.default == (0.1, 0.2, 0.3)
    assert decl.location.line == 3
    assert notes(decl) == {"color": (), "comment": ("Tint of the glass",)}


def test_declarations_are_in_source_order_with_lines() -> None:
    text = "uniform float a;\n\nuniform vec2 b;\nvoid f() {}\nuniform int c;\n"
    assert [(d.name, d.location.line) for d in decls(text)] == [("a", 1), ("b", 3), ("c", 5)]


# ------------------------------------------------------------------ comments


def test_uniform_inside_comments_is_not_a_declaration() -> None:
    text = (
        "// uniform float a;\n"
        "/* uniform float b;\n   uniform float c; */\n"
        "uniform float /* uniform float d; */ e; // uniform float f;\n"
        "/// uniform float g;\n"
        "uniform float h;\n"
    )
    assert [d.name for d in decls(text)] == ["e", "h"]


def test_uniform_inside_function_or_struct_is_not_a_parameter() -> None:
    text = "struct S { float uniformish; };\nvoid main() {\n  float uniform_ = 1.0;\n}\nuniform float real;\n"
    assert [d.name for d in decls(text)] == ["real"]


def test_doc_lines_above_accumulate() -> None:
    text = (
        "/// @group(Unrelated)\n"
        "\n"
        "/// Frequency of the noise.\n"
        "/// @range(8, 64)\n"
        '///   @step(1) @group("Noise")\n'
        "uniform float freq = 16.0;  // @log\n"
    )
    decl = one(text)
    assert notes(decl) == {
        "range": (8, 64),
        "step": (1,),
        "group": ("Noise",),
        "log": (),
        "comment": ("Frequency of the noise.",),
    }
    by_name = {a.name: a for a in decl.annotations}
    assert by_name["range"].location.line == 4
    assert by_name["log"].location.line == 6


def test_plain_comment_lines_above_do_not_count() -> None:
    found = decls("// @range(0, 9)\nuniform float x;\n//// @color\nuniform vec3 y;\n")
    assert [notes(d) for d in found] == [{}, {}]


def test_trailing_comment_belongs_to_the_last_declaration_on_the_line() -> None:
    found = decls("uniform float a; uniform float b;  // @range(0, 2)\n")
    assert [notes(d) for d in found] == [{}, {"range": (0, 2)}]


def test_block_comment_after_declaration() -> None:
    decl = one('uniform vec4 c; /* @color @group("Look") */\n')
    assert notes(decl) == {"color": (), "group": ("Look",)}


def test_repeated_identical_annotation_is_quiet() -> None:
    decl = one('/// @group("Rim")\nuniform float x; // @range(0, 1) @group("Rim")\n')
    assert notes(decl) == {"group": ("Rim",), "range": (0, 1)}


def test_duplicate_annotation_last_wins() -> None:
    found, warnings = parse_uniforms("/// @range(0, 1)\nuniform float x; // @range(0, 2)\n")
    assert notes(found[0]) == {"range": (0, 2)}
    assert [w.location.line for w in warnings] == [2]
    assert "twice" in warnings[0].message


# ------------------------------------------------------------------ #line and #if


def test_line_directives_map_to_original_files() -> None:
    text = (
        "#version 330 core\n"
        "uniform float a;\n"
        "#line 1 1\n"
        "// header of common.glsl\n"
        "uniform float b;  // @rnage(0, 1)\n"
        "#line 4 0\n"
        "uniform float c;\n"
        "#line 20\n"
        "uniform float d;\n"
        "#line 7 5\n"
        "uniform float e;\n"
    )
    found, warnings = parse_uniforms(text, ("main.frag", "lib/common.glsl"))
    assert [(d.name, str(d.location)) for d in found] == [
        ("a", "main.frag:2"),
        ("b", "lib/common.glsl:2"),
        ("c", "main.frag:4"),
        ("d", "main.frag:20"),
        ("e", "<source 5>:7"),
    ]
    assert [str(w).split(" warning")[0] for w in warnings] == ["lib/common.glsl:2:"]


def test_line_directive_under_legacy_version_counts_one_more() -> None:
    text = "#version 120\n#line 9 1\nuniform float b;\n"
    (decl,) = decls(text, ("main.frag", "inc.glsl"))
    assert str(decl.location) == "inc.glsl:10"


def test_line_directive_with_encoded_source_number() -> None:
    text = "#version 330\n#line 100012 1\nuniform float b;\n#line 3000005 3\nuniform float c;\n"
    found = decls(text, ("main.frag", "a.glsl", "b.glsl", "c.glsl"))
    assert [str(d.location) for d in found] == ["a.glsl:12", "c.glsl:5"]
    found, _ = parse_uniforms("#line 1000012 1\nuniform float b;\n", ("m", "a"), line_stride=1_000_000)
    assert str(found[0].location) == "a:12"


def test_continued_directive_lines_are_counted() -> None:
    found = decls("#define LONG 1 + \\\n   2\nuniform float x = LONG;\n")
    assert (found[0].default, found[0].location.line) == (3.0, 3)


def test_all_preprocessor_branches_are_read() -> None:
    text = (
        "#ifdef HQ\n"
        "uniform float detail = 2.0;  // @range(0, 4)\n"
        "uniform float hqOnly;\n"
        "#else\n"
        "uniform float detail = 2.0;\n"
        "uniform float lqOnly;\n"
        "#endif\n"
        "#if 0\n"
        "uniform float dead;\n"
        "#endif\n"
    )
    found = decls(text)
    assert [d.name for d in found] == ["detail", "hqOnly", "lqOnly", "dead"]
    assert notes(found[0]) == {"range": (0, 4)}  # the first declaration is kept


def test_differing_redeclaration_keeps_the_first_with_a_warning() -> None:
    text = "#ifdef HQ\nuniform vec4 c;\n#else\nuniform vec3 c;\n#endif\n"
    found, warnings = parse_uniforms(text)
    assert [(d.name, d.type) for d in found] == [("c", "vec4")]
    assert len(warnings) == 1 and warnings[0].location.line == 4
    assert "keeping the first" in warnings[0].message


def test_defines_and_consts_in_initializers() -> None:
    text = (
        "#define PI 3.14159\n"
        "#define TWO_PI (PI * 2.0)\n"
        "#define F(x) (x)\n"
        "const float HALF = 0.5;\n"
        "const int COUNT = 3;\n"
        "uniform float a = TWO_PI;\n"
        "uniform float b = HALF * 3.0;\n"
        "uniform float w[COUNT];\n"
    )
    found = decls(text)
    assert [d.default for d in found[:2]] == [pytest.approx(6.28318), 1.5]
    assert found[2].array_size == 3


def test_builtins_are_returned() -> None:
    found = decls("uniform float u_time;\nuniform vec2 u_resolution;\n")
    assert [d.name for d in found] == ["u_time", "u_resolution"]


# ------------------------------------------------------------------ problems are warnings


@pytest.mark.parametrize(
    ("text", "names", "message"),
    [
        ("uniform Camera { mat4 view; } cam;\nuniform float x;", ["x"], "uniform block 'Camera'"),
        ("layout(std140) uniform Camera { mat4 view; };\nuniform float x;", ["x"], "uniform block"),
        ("struct L { vec3 p; };\nuniform L light;\nuniform float x;", ["x"], "type 'L'"),
        ("uniform double d;\nuniform float x;", ["x"], "type 'double'"),
        ("uniform image2D img;\nuniform float x;", ["x"], "type 'image2D'"),
        ("uniform float w[];\nuniform float x;", ["x"], "unsized array"),
        ("uniform float w[N];\nuniform float x;", ["x"], "array size"),
        ("uniform float w[2][3];\nuniform float x;", ["x"], "arrays of arrays"),
        ("uniform float x;\nuniform float y = 1.0", ["x"], "missing its ';'"),
        ("uniform float x junk;", [], "unexpected 'junk'"),
        ("uniform float;\nuniform float x;", ["x"], None),
        ("uniform float x; /* unterminated", ["x"], "unterminated /* comment"),
        ("#line nonsense\nuniform float x;", ["x"], "cannot read '#line nonsense'"),
    ],
)
def test_problems_warn(text: str, names: list[str], message: str | None) -> None:
    found, warnings = parse_uniforms(text, ("fx.frag",))
    assert [d.name for d in found] == names
    if message is not None:
        assert any(message in w.message for w in warnings), [str(w) for w in warnings]
        assert all(str(w).startswith("fx.frag:") for w in warnings)


@pytest.mark.parametrize(
    ("init", "why"),
    [
        ("someFunction(1.0)", "not evaluated"),
        ("vec2(1.0, 2.0).y", "swizzles"),
        ("UNKNOWN", "not a known constant"),
        ("1.0 / 0.0", "division by zero"),
        ("vec3(1.0, 2.0)", "needs 3 components"),
        ("vec2(1.0)", "cannot initialise a float"),
        ("1e999", "not finite"),
        ("mat2(1.0) * mat2(2.0)", "matrix products"),
        ("true + 1", "bool"),
        ("sqrt(-1.0)", "sqrt"),
    ],
)
def test_unevaluable_default_is_none_with_a_warning(init: str, why: str) -> None:
    found, warnings = parse_uniforms(f"uniform float x = {init};  // @range(0, 2)\n")
    assert [(d.name, d.default) for d in found] == [("x", None)]
    assert notes(found[0]) == {"range": (0, 2)}  # the rest of the declaration still parses
    assert len(warnings) == 1 and why in warnings[0].message, warnings


def test_float_into_int_is_refused() -> None:
    found, warnings = parse_uniforms("uniform int n = 2.5;")
    assert found[0].default is None
    assert "no implicit conversion" in warnings[0].message


def test_array_count_mismatch() -> None:
    found, warnings = parse_uniforms("uniform float w[3] = float[](1.0, 2.0);")
    assert (found[0].array_size, found[0].default) == (3, None)
    assert "given 2 elements" in warnings[0].message


def test_parse_warning_str() -> None:
    w = ParseWarning(SourceLocation("x.glsl", 7), "bad")
    assert str(w) == "x.glsl:7: warning: bad"


def test_annotation_class_is_shared() -> None:
    from fxlab.shaders import annotations

    assert Annotation is annotations.Annotation and ParseWarning is annotations.ParseWarning


# ------------------------------------------------------------------ property tests

_RESERVED = set(GLSL_TYPES) | set(BUILTIN_NAMES) | {
    "uniform", "layout", "const", "true", "false", "struct", "in", "out", "inout", "if", "else", "for",
    "do", "while", "void", "flat", "highp", "lowp", "mediump", "precise", "invariant", "smooth",
    "centroid", "coherent", "volatile", "restrict", "readonly", "writeonly", "noperspective",
    "return", "break", "discard", "switch", "case", "default", "precision", "sample", "patch",
}  # fmt: skip

NAMES = st.from_regex(r"[a-zA-Z_][a-zA-Z0-9_]{0,10}", fullmatch=True).filter(
    lambda n: n not in _RESERVED and not n.startswith("gl_") and "__" not in n
)
FLOATS = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)
INTS = st.integers(min_value=-100_000, max_value=100_000)
UINTS = st.integers(min_value=0, max_value=100_000)
TEXT = st.text(st.characters(min_codepoint=32, max_codepoint=126, blacklist_characters='\\"@/*'), max_size=20)
VALUE_TYPES = [t for t in sorted(GLSL_TYPES) if not GLSL_TYPES[t].is_sampler] + ["sampler2D", "samplerCube"]


def _literal(base: str, value: bool | int | float, draw: st.DrawFn) -> str:
    if base == "float":
        return repr(float(value)) + draw(st.sampled_from(["", "f"]))
    if base == "uint":
        return f"{value}{draw(st.sampled_from(['', 'u']))}"
    if base == "bool":
        return "true" if value else "false"
    return str(value)


def _scalars(base: str) -> st.SearchStrategy[bool | int | float]:
    return {"float": FLOATS, "int": INTS, "uint": UINTS, "bool": st.booleans()}[base]


@st.composite
def _element(draw: st.DrawFn, type_name: str) -> tuple[str, Value]:
    """GLSL text for a value of the type, and the value the parser must give back."""
    t = GLSL_TYPES[type_name]
    if t.components == 1:
        v = draw(_scalars(t.base))
        value: Value = float(v) if t.base == "float" else v
        text = _literal(t.base, v, draw)
        return (f"{type_name}({text})" if draw(st.booleans()) else text), value
    if t.is_matrix and draw(st.booleans()):
        s = draw(FLOATS)
        rows = t.components // t.columns
        diag = tuple(float(s) if c == r else 0.0 for c in range(t.columns) for r in range(rows))
        return f"{type_name}({_literal('float', s, draw)})", diag
    if not t.is_matrix and draw(st.booleans()):
        v = draw(_scalars(t.base))
        conv = float(v) if t.base == "float" else v
        return f"{type_name}({_literal(t.base, v, draw)})", (conv,) * t.components
    comps = draw(st.lists(_scalars(t.base), min_size=t.components, max_size=t.components))
    conv_comps = tuple(float(c) if t.base == "float" else c for c in comps)
    return f"{type_name}({', '.join(_literal(t.base, c, draw) for c in comps)})", conv_comps


@st.composite
def _declaration(draw: st.DrawFn, name: str) -> dict[str, object]:
    type_name = draw(st.sampled_from(VALUE_TYPES))
    t = GLSL_TYPES[type_name]
    array = draw(st.none() | st.integers(1, 4)) if not t.is_sampler or draw(st.booleans()) else None
    default: Value = None
    init = ""
    if not t.is_sampler and draw(st.booleans()):
        if array is None:
            init, default = draw(_element(type_name))
        else:
            parts = [draw(_element(type_name)) for _ in range(array)]
            size = draw(st.sampled_from(["", str(array)]))
            init = f"{type_name}[{size}]({', '.join(p[0] for p in parts)})"
            default = tuple(p[1] for p in parts)
    annotations: dict[str, tuple[object, ...]] = {}
    numeric = t.base in ("float", "int", "uint")
    if numeric and draw(st.booleans()):
        lo = draw(st.integers(-1000, 1000))
        annotations["range"] = (lo, lo + draw(st.integers(1, 1000)))
    if numeric and draw(st.booleans()):
        annotations["step"] = (draw(st.integers(1, 10)),)
    if t.base == "float" and t.components in (3, 4) and not t.is_matrix and draw(st.booleans()):
        annotations["color"] = ()
    if t.base in ("int", "uint") and t.components == 1 and "range" not in annotations and draw(st.booleans()):
        annotations["enum"] = tuple(
            draw(st.lists(st.from_regex(r"[A-Z][a-z]{0,5}", fullmatch=True), min_size=1))
        )
    for key in ("group", "label", "tip"):
        if draw(st.booleans()):
            annotations[key] = (draw(TEXT.filter(lambda s: s.strip() == s and s != "")),)
    if t.is_sampler and draw(st.booleans()):
        annotations["texture"] = ("textures/" + draw(st.from_regex(r"[a-z]{1,6}", fullmatch=True)) + ".png",)
    if draw(st.booleans()):
        annotations["hidden"] = ()
    return {
        "name": name,
        "type": type_name,
        "array": array,
        "init": init,
        "default": default,
        "notes": annotations,
    }


def _render_annotation(name: str, args: tuple[object, ...]) -> str:
    if not args:
        return f"@{name}"
    if name in ("range", "step", "enum"):
        return f"@{name}({', '.join(str(a) for a in args)})"
    return f'@{name}("{args[0]}")'


SEPARATORS = st.sampled_from([" ", "  ", "\t", "\n", " \n  ", " /* uniform float zz; */ ", "\n/*\n*/ "])


@st.composite
def _program(draw: st.DrawFn) -> tuple[str, list[dict[str, object]], list[tuple[str, int]]]:
    names = draw(st.lists(NAMES, min_size=1, max_size=6, unique=True))
    specs = [draw(_declaration(n)) for n in names]
    chunks: list[str] = ["#version 330 core\n"]
    expected_lines: list[tuple[str, int]] = []
    files = ["main.frag", "inc.glsl", "lib/noise.glsl"]
    for spec in specs:
        if draw(st.booleans()):
            chunks.append(
                draw(st.sampled_from(["void f() { float uniform_ = 1.0; }\n", "// uniform int no;\n"]))
            )
        source, line = draw(st.integers(0, 2)), draw(st.integers(1, 5000))
        chunks.append(f"#line {line} {source}\n")
        annotation_text = [_render_annotation(k, v) for k, v in spec["notes"].items()]  # type: ignore[attr-defined]
        above = draw(st.booleans())
        text = ""
        if above and annotation_text:
            split = draw(st.integers(0, len(annotation_text)))
            for piece in (annotation_text[:split], annotation_text[split:]):
                if piece:
                    text += "/// " + " ".join(piece) + "\n"
        tokens = [
            draw(st.sampled_from(["uniform", "layout(location = 1) uniform", "uniform highp"])),
            str(spec["type"]),
            str(spec["name"]),
        ]
        if spec["array"] is not None:
            tokens.append(f"[{spec['array']}]")
        if spec["init"]:
            tokens += ["=", str(spec["init"])]
        tokens.append(";")
        body = ""
        name_line = text.count("\n")
        for k, tok in enumerate(tokens):
            if k == 2:
                name_line += body.count("\n")
            body += tok + (draw(SEPARATORS) if k < len(tokens) - 2 else "")
        text += body
        if not above and annotation_text:
            text += "  // " + " ".join(annotation_text)
        chunks.append(text + "\n")
        expected_lines.append((files[source], line + name_line))
    return "".join(chunks), specs, expected_lines


@settings(max_examples=200, deadline=None)
@given(_program())
def test_round_trip(program: tuple[str, list[dict[str, object]], list[tuple[str, int]]]) -> None:
    from fxlab.params.build import build_params, infer_range

    text, specs, lines = program
    found, warnings = parse_uniforms(text, ("main.frag", "inc.glsl", "lib/noise.glsl"))
    assert warnings == [], [str(w) for w in warnings]
    assert [d.name for d in found] == [s["name"] for s in specs]
    for decl, spec, (path, line) in zip(found, specs, lines, strict=True):
        assert decl.type == spec["type"]
        assert decl.array_size == spec["array"]
        assert decl.default == spec["default"]
        assert (decl.location.path, decl.location.line) == (path, line)
        written = {k: v for k, v in notes(decl).items() if k != "comment"}
        assert written == spec["notes"]
    build_warnings: list[ParseWarning] = []
    params = build_params(found, build_warnings)
    for param, spec in zip(params, specs, strict=True):
        marks: dict[str, tuple[object, ...]] = spec["notes"]  # type: ignore[assignment]
        t = GLSL_TYPES[param.type]
        if "enum" in marks:
            assert (param.minimum, param.maximum) == (0, len(marks["enum"]) - 1)
        elif "range" in marks:
            assert (param.minimum, param.maximum) == marks["range"] and not param.range_inferred
        elif t.is_matrix or t.base in ("bool", "sampler"):
            assert (param.minimum, param.maximum) == (None, None)
        else:
            assert (param.minimum, param.maximum) == infer_range(t, param.default, "color" in marks)
            assert param.range_inferred
            if t.components == 1 and param.array_size is None and t.base == "float":
                d = float(param.default)  # type: ignore[arg-type]
                assert (param.minimum, param.maximum) == (
                    (0.0, 2 * d) if d > 0 else (2 * d, 0.0) if d < 0 else (0.0, 1.0)
                )
        assert param.hidden == ("hidden" in marks)
        if "label" in marks:
            assert param.label == marks["label"][0]
        if "tip" in marks:
            assert param.tip == marks["tip"][0]


_GLSLISH = st.sampled_from(
    [
        "uniform", "float", "vec3", "mat2", "sampler2D", "int", "x", "y2", "=", ";", ",", "(", ")", "[", "]",
        "{", "}", "1.0", "-", "*", "/", "0x", "3u", ".", "//", "///", "/*", "*/", "\n", " ", "#line 2 1\n",
        "#line\n", "#define N 2\n", "#version 120\n", "@range(", "@enum(", '"', "layout(", "N", "const",
        "float[](", "\\\n", "@", "\t", "mat3(", "1e999", "true",
    ]
)  # fmt: skip


@settings(max_examples=300, deadline=None)
@given(
    st.lists(_GLSLISH, max_size=60).map(" ".join) | st.lists(_GLSLISH, max_size=60).map("".join) | st.text()
)
def test_never_raises(text: str) -> None:
    from fxlab.params.build import build_params

    found, warnings = parse_uniforms(text, ("a.glsl", "b.glsl"))
    assert all(isinstance(d, UniformDecl) for d in found)
    assert all(isinstance(w, ParseWarning) and str(w) for w in warnings)
    build_params(found, warnings)


def test_deep_nesting_does_not_raise() -> None:
    found, warnings = parse_uniforms("uniform float x = " + "(" * 5000 + "1.0" + ")" * 5000 + ";")
    assert found[0].default in (None, 1.0)


@pytest.mark.parametrize("literal", ["2.0u", "1.5eu", "1e", "09", "0x", "1.0.0"])
def test_malformed_literals_are_warnings_not_crashes(literal: str) -> None:
    decls, warnings = parse_uniforms(f"uniform float x = {literal};\n")
    assert [d.name for d in decls] == ["x"] and decls[0].default is None
    assert warnings and "x" in str(warnings[0])

"""Tests for fxlab.shaders.errors against captured driver logs (see data/logs/README.md); no GL."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fxlab.params.spec import SourceLocation
from fxlab.shaders.errors import Diagnostic, detect_stage, format_diagnostics, notes_of, parse_log
from fxlab.shaders.source import ExpandedSource, expand, expand_text

LOGS = Path(__file__).parent / "data" / "logs"
CASE = LOGS / "include_case"
MAIN = str(CASE / "main.frag")
COMMON = str(CASE / "lib" / "common.glsl")
NOISE = str(CASE / "lib" / "noise.glsl")


def log(name: str) -> str:
    return (LOGS / name).read_text()


def case_source(**defines: object) -> ExpandedSource:
    return expand(CASE / "main.frag", defines={"GAIN": 2.0, **defines})


def where(diags: list[Diagnostic]) -> list[tuple[str, str | None, int | None]]:
    return [
        (d.severity, d.location.path if d.location else None, d.location.line if d.location else None)
        for d in diags
    ]


# --- the captured Mesa logs ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("defines", "stem"),
    [({}, "mesa_include_semantic"), ({"BREAK_NOISE": True}, "mesa_include_syntax")],
)
def test_fixture_expansion_is_what_was_compiled(defines: dict[str, object], stem: str) -> None:
    """The logs are only meaningful for the exact text they were captured from."""
    assert case_source(**defines).text == log(f"{stem}.expanded.glsl")


def test_mesa_error_inside_include_maps_to_the_include() -> None:
    """Mesa drops the source number here ('0:100007'); the line still carries the file."""
    diags = parse_log(log("mesa_include_semantic.txt"), case_source())
    assert where(diags) == [
        ("error", COMMON, 7),
        ("error", COMMON, 7),
        ("error", COMMON, 7),
        ("warning", MAIN, 10),
    ]
    first = diags[0]
    assert first.message == "`undefined_scale' undeclared"
    assert first.column == 23 and first.stage == "fragment"
    assert first.raw == "0:100007(23): error: `undefined_scale' undeclared"
    assert str(first) == f"{COMMON}:7: error: `undefined_scale' undeclared"
    assert "undefined_scale" in CASE.joinpath("lib/common.glsl").read_text().split("\n")[6]
    assert str(diags[3]) == f"{MAIN}:10: warning: `unset' used uninitialized"


def test_mesa_syntax_error_in_nested_include() -> None:
    diags = parse_log(log("mesa_include_syntax.txt"), case_source(BREAK_NOISE=True))
    assert where(diags) == [("error", NOISE, 5)]
    assert diags[0].message.startswith("syntax error, unexpected NEW_IDENTIFIER")
    assert "oops" in CASE.joinpath("lib/noise.glsl").read_text().split("\n")[4]


def _legacy(tmp_path: Path, body: str) -> ExpandedSource:
    (tmp_path / "pp.glsl").write_text(body)
    text = '#version 120\n#include "pp.glsl"\nvoid main() { int i = 1.5; }\n'
    return expand_text(text, "legacy.frag", tmp_path)


def test_mesa_legacy_version_preprocessor_and_compiler_lines(tmp_path: Path) -> None:
    """Before GLSL 3.30 Mesa's compiler and preprocessor disagree by one about '#line'."""
    pp = _legacy(tmp_path, "// pp\n#error stop here\n")
    diags = parse_log(log("mesa_legacy_preprocessor.txt"), pp)
    assert where(diags) == [("error", str(tmp_path / "pp.glsl"), 2)]
    assert diags[0].message == "#error stop here"
    cc = _legacy(tmp_path, "// pp\nint bad() { return 1.5; }\n")
    assert where(parse_log(log("mesa_legacy_compile.txt"), cc)) == [
        ("error", str(tmp_path / "pp.glsl"), 2),
        ("error", "legacy.frag", 3),
    ]


def test_mesa_root_errors_and_warnings_without_source() -> None:
    diags = parse_log(log("mesa_root_multi.txt"))
    assert where(diags) == [
        ("error", "<source 0>", 3),
        ("error", "<source 0>", 3),
        ("warning", "<source 0>", 4),
        ("error", "<source 0>", 5),
    ]
    assert [d.column for d in diags] == [14, 14, 20, 2]


def test_mesa_link_errors_have_no_location() -> None:
    diags = parse_log(log("mesa_link_varying.txt"), case_source())
    assert len(diags) == 1
    d = diags[0]
    assert d.location is None and d.severity == "error" and d.stage == "link"
    assert str(d) == (
        "error: vertex shader output `v_uv' declared as type `vec2', "
        "but fragment shader input declared as type `vec3'"
    )
    assert where(parse_log(log("mesa_link_nomain.txt"))) == [("error", None, None)]


def test_stage_from_moderngl_banner_overrides_argument() -> None:
    diags = parse_log(log("mesa_vertex.txt"), stage="fragment")
    assert [d.stage for d in diags] == ["vertex"]
    assert parse_log("0:1(1): error: x", stage="geometry")[0].stage == "geometry"
    assert detect_stage(log("mesa_vertex.txt")) == "vertex"
    assert detect_stage(log("mesa_link_nomain.txt")) == "link"
    assert detect_stage(log("mesa_include_semantic.txt")) == "fragment"
    assert detect_stage("0:1(1): error: x") is None


def test_mesa_preprocessor_error_shape() -> None:
    [d] = parse_log("0:2(1): preprocessor error: #if with no expression")
    assert (d.severity, d.message, d.location) == (
        "error",
        "#if with no expression",
        SourceLocation("<source 0>", 2),
    )
    [w] = parse_log("0:2(1): preprocessor warning: odd")
    assert w.severity == "warning"


# --- other vendors ---------------------------------------------------------------------------


def test_glslang_shape_maps_and_drops_summary() -> None:
    diags = parse_log(log("glslang_include_semantic.txt"), case_source())
    assert where(diags) == [("error", COMMON, 7)] * 3
    assert diags[0].message == "'undefined_scale' : undeclared identifier"
    assert "compilation errors" not in format_diagnostics(diags)


def test_glslang_warning() -> None:
    diags = parse_log(log("glslang_root_warning.txt"))
    assert where(diags) == [
        ("warning", "<source 0>", 3),
        ("error", "<source 0>", 4),
        ("error", "<source 0>", 4),
    ]


def test_nvidia_shape() -> None:
    diags = parse_log(log("nvidia_include_semantic.txt"), case_source())
    assert where(diags) == [("warning", MAIN, 10), ("error", COMMON, 7)]
    assert diags[1].code == "C1008" and diags[1].message == 'undefined variable "undefined_scale"'
    assert diags[0].code == "C7050"


def test_nvidia_link_sections() -> None:
    diags = parse_log(log("nvidia_link.txt"))
    assert [(d.stage, d.code, d.location) for d in diags] == [
        ("vertex", "C1008", SourceLocation("<source 0>", 2)),
        ("fragment", "C5145", None),
    ]


def test_nvidia_syntax_error_shape() -> None:
    [d] = parse_log('0(12) : error C0000: syntax error, unexpected identifier, expecting "::" at token "x"')
    assert d.location == SourceLocation("<source 0>", 12) and d.code == "C0000"
    assert d.message.startswith("syntax error")


def test_amd_codes_and_summary() -> None:
    diags = parse_log(log("amd_root.txt"))
    assert where(diags) == [("error", "<source 0>", 3), ("warning", "<source 0>", 4)]
    assert diags[0].code == "#143" and diags[0].message == "Undeclared identifier: a"
    assert diags[1].code == "#402"


def test_apple_and_angle_shape() -> None:
    [d] = parse_log(log("apple_root.txt"))
    assert (d.severity, d.message, d.location) == (
        "error",
        "Use of undeclared identifier 'a'",
        SourceLocation("<source 0>", 3),
    )
    [w] = parse_log("WARNING: 0:7: 'foo' : extension is not supported")
    assert w.severity == "warning" and w.location == SourceLocation("<source 0>", 7)


def test_generic_shape_with_a_file_name() -> None:
    [d] = parse_log("ERROR: blur.frag:12: 'x' : undeclared identifier", case_source())
    assert d.location == SourceLocation("blur.frag", 12)


def test_generic_error_without_location() -> None:
    [d] = parse_log("ERROR: Linking fragment stage: Missing entry point: Each stage requires one entry point")
    assert d.location is None and d.severity == "error"


# --- robustness and formatting ---------------------------------------------------------------


def test_empty_and_banner_only_logs() -> None:
    assert parse_log("") == []
    assert parse_log("GLSL Compiler failed\n\nfragment_shader\n===============\n\n") == []


def test_indented_lines_continue_the_previous_message() -> None:
    diags = parse_log(
        "0:5(10): error: no matching function for call to `f(float)'; candidates are:\n    float f(vec2)\n"
    )
    assert len(diags) == 1
    assert diags[0].message.endswith("candidates are:\nfloat f(vec2)")
    assert diags[0].raw.endswith("\n    float f(vec2)")


def test_unknown_lines_are_kept() -> None:
    diags = parse_log("Vertex shader(s) failed to link, fragment shader(s) failed to link.\nsomething odd\n")
    assert [(d.severity, d.location) for d in diags] == [("error", None), ("note", None)]


def test_str_without_location() -> None:
    assert str(Diagnostic("error", "linking with uncompiled/unspecialized shader", None, "")) == (
        "error: linking with uncompiled/unspecialized shader"
    )


def test_format_diagnostics_removes_exact_repeats() -> None:
    diags = parse_log(log("mesa_root_multi.txt"), expand_text("", "a.frag", Path()))
    assert format_diagnostics(diags).split("\n") == [
        "a.frag:3: error: `a' undeclared",
        "a.frag:3: error: value of type int cannot be assigned to variable of type error",
        "a.frag:4: warning: `q' used uninitialized",
        "a.frag:5: error: value of type vec3 cannot be assigned to variable of type vec4",
    ]
    assert format_diagnostics([*diags, diags[0]]) == format_diagnostics(diags)
    assert format_diagnostics([]) == ""


def test_notes_of_reports_dropped_version(tmp_path: Path) -> None:
    (tmp_path / "v.glsl").write_text("#version 450\n")
    source = expand_text('#version 330 core\n#include "v.glsl"\n', "m.frag", tmp_path)
    [note] = notes_of(source)
    assert note.severity == "note" and note.location == SourceLocation(str(tmp_path / "v.glsl"), 1)
    assert str(note).endswith("note: '#version 450' in an included file was dropped")


_LINE = st.one_of(
    st.text(alphabet=st.characters(blacklist_categories=("Cs", "Cc", "Zl", "Zp")), max_size=60),
    st.from_regex(r"\A(ERROR|WARNING|error|warning): (0:[0-9]{1,7}: )?[a-z' ]{0,20}\Z"),
    st.from_regex(r"\A[0-9]{1,2}:[0-9]{1,7}\([0-9]{1,3}\): (error|warning): [a-z` ]{0,20}\Z"),
    st.from_regex(r"\A[0-9]?\([0-9]{1,7}\) : (error|warning) C[0-9]{4}: [a-z ]{0,20}\Z"),
)


@given(st.lists(_LINE, max_size=12))
def test_parse_log_never_raises_and_loses_no_line(lines: list[str]) -> None:
    lines = [ln for ln in lines if not set(ln.strip()) <= set("=-") and "\x0b" not in ln and "\x0c" not in ln]
    diags = parse_log("\n".join(lines), case_source())
    assert all(d.severity in ("error", "warning", "note") for d in diags)
    raw = "\n".join(d.raw for d in diags)
    for line in lines:
        text = line.strip()
        noise = "compilation error" in text.lower() or text.startswith(("GLSL Compiler", "GLSL Linker"))
        if text and not noise:
            assert text in raw


@given(st.integers(0, 2), st.integers(1, 99_999), st.integers(1, 200))
def test_mesa_lines_round_trip_through_locate(source: int, line: int, column: int) -> None:
    expanded = case_source()
    encoded = source * expanded.line_stride + line
    for reported in (0, source):  # whether or not the driver kept the source number
        [d] = parse_log(f"{reported}:{encoded}({column}): error: boom", expanded)
        assert d.location == SourceLocation(expanded.files[source], line) and d.column == column

"""The one GLSL scanner: lossless tokens for rewriting, and the uniform parser's scan, agree on directives."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from fxlab.export.glsl_source import _scan as bake_scan
from fxlab.shaders.glsl_scan import Scan, tokenize
from fxlab.shaders.initializers import strip_uniform_initializers

SPLICED = "#define A 1 // note \\\nuniform float hidden = 2.0;\nuniform float shown = 3.0;\n"


def test_tokens_cover_the_text_and_an_open_comment_is_marked_not_raised() -> None:
    text = "uniform float a = 1.5e-3; /* open\n comment"
    tokens = tokenize(text)
    assert "".join(t.text for t in tokens) == text
    assert tokens[-1].kind == "comment" and tokens[-1].unterminated and tokens[-1].line == 1
    assert [t.text for t in tokens if t.kind == "num"] == ["1.5e-3"]


def test_a_backslash_after_a_line_comment_splices_the_directive_for_every_user() -> None:
    [directive, *_] = tokenize(SPLICED)
    assert directive.kind == "directive" and directive.text.endswith("hidden = 2.0;")
    scan = Scan(SPLICED, ["a.glsl"], None)
    assert "hidden" not in [t.text for t in scan.tokens] and "shown" in [t.text for t in scan.tokens]
    tokens, _ = bake_scan(SPLICED)
    assert "hidden" not in [t.text for t in tokens] and tokens[0].line == 2  # lines 0-based there
    assert strip_uniform_initializers(SPLICED) == SPLICED.replace("shown = 3.0", "shown")


@given(st.text(alphabet="ab1.e-+/*#\\\n ;=u", max_size=60))
def test_lossless_on_any_text(text: str) -> None:
    assert "".join(t.text for t in tokenize(text)) == text


def test_blank_comments_keeps_lines_columns_and_quoted_names() -> None:
    from fxlab.shaders.glsl_scan import blank_comments

    text = '#include "a//b.glsl" // note\nfloat x; /* one\ntwo */ float y;\n// #include "gone.glsl"\n/* open'
    out = blank_comments(text)
    assert len(out) == len(text) and out.count("\n") == text.count("\n")
    lines = out.split("\n")
    assert lines[0].rstrip() == '#include "a//b.glsl"'
    assert lines[1].rstrip() == "float x;" and lines[2].strip() == "float y;"
    assert lines[3].strip() == "" and lines[4].strip() == ""  # a commented include and an unterminated /*

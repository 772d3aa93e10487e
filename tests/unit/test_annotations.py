"""Annotation parsing: the vocabulary, its argument forms, and that mistakes only warn."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fxlab.params.spec import SourceLocation
from fxlab.shaders.annotations import KNOWN_ANNOTATIONS, ParseWarning, parse_annotations

LOC = SourceLocation("fx/main.frag", 12)


def parse(text: str) -> dict[str, tuple[object, ...]]:
    result = parse_annotations(text, LOC)
    assert result.warnings == (), result.warnings
    return {a.name: a.args for a in result.annotations}


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("@range(1, 8000)", {"range": (1, 8000)}),
        ("@range(-0.5, .5)", {"range": (-0.5, 0.5)}),
        ("@range( 1e-3 , 2.0f )", {"range": (0.001, 2.0)}),
        ("@step(0.01)", {"step": (0.01,)}),
        ("@log", {"log": ()}),
        ("@soft", {"soft": ()}),
        ("@color", {"color": ()}),
        ("@hidden", {"hidden": ()}),
        ("@enum(Parallax, Distance)", {"enum": ("Parallax", "Distance")}),
        ("@enum(\"Low\", 'Very high', Max)", {"enum": ("Low", "Very high", "Max")}),
        ('@group("Cornea")', {"group": ("Cornea",)}),
        ("@group(Skin)", {"group": ("Skin",)}),
        ('@label("Specular exponent")', {"label": ("Specular exponent",)}),
        ('@tip("Text with, commas")', {"tip": ("Text with, commas",)}),
        ("@tip(bare text, with commas)", {"tip": ("bare text, with commas",)}),
        ('@tip("a \\"quoted\\" word (really)")', {"tip": ('a "quoted" word (really)',)}),
        ('@texture("textures/veins.png")', {"texture": ("textures/veins.png",)}),
        (
            '@range(1, 8000) @log @group("Cornea") @label("Specular exponent")',
            {"range": (1, 8000), "log": (), "group": ("Cornea",), "label": ("Specular exponent",)},
        ),
        ("@range (0, 1)@step(0.5)", {"range": (0, 1), "step": (0.5,)}),
        ("@order(2)", {"order": (2,)}),
        ("@order(-1.5)", {"order": (-1.5,)}),
    ],
)
def test_vocabulary(text: str, expected: dict[str, tuple[object, ...]]) -> None:
    assert parse(text) == expected


def test_range_keeps_int_and_float_apart() -> None:
    args = parse("@range(1, 2.5)")["range"]
    assert args == (1, 2.5)
    assert isinstance(args[0], int) and isinstance(args[1], float)


def test_location_is_the_comments() -> None:
    (a,) = parse_annotations("@color", LOC).annotations
    assert a.location == LOC


def test_prose_is_returned_without_annotations() -> None:
    result = parse_annotations(" Overall gain @range(0, 2)  of the   effect ", LOC)
    assert result.text == "Overall gain of the effect"
    assert [a.name for a in result.annotations] == ["range"]


@pytest.mark.parametrize("text", ["/< member doc", "! qt style", "* starred"])
def test_prose_drops_doc_markers(text: str) -> None:
    assert parse_annotations(text, LOC).text == text.lstrip("/<!* ")


def test_at_inside_a_word_is_not_an_annotation() -> None:
    result = parse_annotations("ask me@example.com or @ 2x", LOC)
    assert result.annotations == () and result.warnings == ()
    assert result.text == "ask me@example.com or @ 2x"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("@range(1)", "@range needs two numbers"),
        ("@range(a, b)", "expected a number"),
        ("@range(5, 1)", "min must be less than max"),
        ("@range(1, 1)", "min must be less than max"),
        ("@range", "@range needs two numbers"),
        ("@range(0, 1", "unclosed parenthesis"),
        ("@step(0)", "step must be positive"),
        ("@step(-1)", "step must be positive"),
        ("@step(1, 2)", "needs one number"),
        ("@enum()", "needs at least one choice"),
        ("@enum(A,,B)", "empty choice"),
        ("@label", "needs a text argument"),
        ('@group("")', None),
        ("@rnage(0, 1)", "did you mean @range?"),
        ("@wibble", "unknown annotation @wibble"),
    ],
)
def test_malformed_annotations_warn(text: str, message: str | None) -> None:
    result = parse_annotations(text, LOC)
    if message is None:  # an empty quoted group is allowed: it is a (blank) string
        assert result.warnings == ()
        return
    assert len(result.warnings) == 1
    warning = result.warnings[0]
    assert message in warning.message
    assert str(warning).startswith("fx/main.frag:12: warning: ")
    assert all(a.name != text[1:].split("(")[0] for a in result.annotations)


def test_flag_with_arguments_is_kept_with_a_warning() -> None:
    result = parse_annotations("@log(10)", LOC)
    assert [a.name for a in result.annotations] == ["log"]
    assert "takes no arguments" in result.warnings[0].message


def test_bad_annotation_does_not_hide_the_others() -> None:
    result = parse_annotations("@range(5, 1) @color @nope @step(0.1)", LOC)
    assert [a.name for a in result.annotations] == ["color", "step"]
    assert len(result.warnings) == 2


def test_unclosed_paren_keeps_later_annotations() -> None:
    result = parse_annotations("@range(0, 1 @log", LOC)
    assert [a.name for a in result.annotations] == ["log"]
    assert len(result.warnings) == 1


def test_parse_warning_str() -> None:
    assert str(ParseWarning(SourceLocation("a/b.glsl", 3), "oops")) == "a/b.glsl:3: warning: oops"


def test_comment_is_not_in_the_vocabulary() -> None:
    assert "comment" not in KNOWN_ANNOTATIONS
    assert parse_annotations("@comment(x)", LOC).warnings


@given(st.text())
def test_never_raises(text: str) -> None:
    result = parse_annotations(text, LOC)
    assert all(isinstance(w, ParseWarning) for w in result.warnings)
    assert all(a.name in KNOWN_ANNOTATIONS for a in result.annotations)


_FRAGMENTS = st.sampled_from(
    [
        "@range",
        "@step",
        "@enum",
        "@tip",
        "@log",
        "@x",
        "(",
        ")",
        ",",
        '"',
        "'",
        "\\",
        "1",
        "-2.5",
        "a",
        " ",
        "@",
    ]
)


@given(st.lists(_FRAGMENTS, max_size=30).map("".join))
def test_never_raises_on_annotation_like_text(text: str) -> None:
    result = parse_annotations(text, LOC)
    for a in result.annotations:
        if a.name == "range":
            lo, hi = a.args
            assert isinstance(lo, int | float) and isinstance(hi, int | float) and lo < hi

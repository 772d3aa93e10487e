"""The uniform parser and the initializer stripper's blanker read an edited text on from what it
shares with a text read before: the result must be exactly that of reading it whole."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from fxlab.shaders import uniforms
from fxlab.shaders.glsl_scan import common_prefix, tokenize
from fxlab.shaders.initializers import _blank_comments
from fxlab.shaders.source import expand
from fxlab.shaders.uniforms import _Parser, parse_uniforms

ROOT = Path(__file__).resolve().parents[2]
FILES = ("main.frag", "lib.glsl")
# Edits that change what the part before them means: a later #define (initializers use every one),
# an unclosed comment or block, a #version that changes #line counting, annotations and doc lines.
PIECES = [
    "#define N 4\n", "#define N 5\n", "# define TAU 6.28\n", "const int K = 3;\n", "uniform float w[K];\n",
    "uniform float w[N];\n", "uniform float gain = 2.0; // @range(0, 4)\n", "/// @range(0, 1)\n", "/*", "*/",
    "//", "\n", ";", "{", "}", "uniform Block {", "x;\n", "#version 120\n", "#line 7 1\n", "#line 100009 1\n",
    "uniform vec3 tint = vec3(1, 0, 0);\n", "uniform float gain = 3.0;\n", "\\\n", "1e-", " uniform", "float ",
    "uniform float big[100000000];\n", "/* @range(0, 2) */", "uniform sampler2D img;\n",
]  # fmt: skip


def _result(parser: _Parser) -> tuple[list[uniforms.UniformDecl], list[uniforms.ParseWarning]]:
    decls = parser.run()
    return decls, list(parser.warnings)


def _edit(text: str, rnd: random.Random) -> str:
    at = rnd.randrange(len(text) + 1)
    cut = rnd.choice((0, 0, 1, 5))
    return text[:at] + "".join(rnd.choice(PIECES) for _ in range(rnd.randrange(0, 3))) + text[at + cut :]


def _bases() -> list[str]:
    shipped = [p for d in ("effects", "fxlab") for p in sorted((ROOT / d).rglob("*"))
               if p.suffix in (".glsl", ".frag", ".vert")]  # fmt: skip
    texts = [p.read_text() for p in shipped[::3]]
    texts += [expand(ROOT / "effects/suit/suit.frag").text, expand(ROOT / "effects/lookdev/lookdev.frag").text]
    rnd = random.Random(11)
    texts += ["".join(rnd.choice(PIECES) for _ in range(rnd.randrange(1, 12))) for _ in range(300)]
    return texts


def test_reading_on_from_an_earlier_parse_equals_a_whole_parse() -> None:
    rnd = random.Random(5)
    resumed = 0
    for base in _bases():
        prior = _Parser(base, FILES, None)
        prior.run()
        for _ in range(3):
            text = _edit(base, rnd)
            again = _Parser(text, FILES, None, prior)
            resumed += again.start > 0
            assert _result(again) == _result(_Parser(text, FILES, None)), repr(text[:200])
            prior = again  # a chain of edits, each resumed from the last
    assert resumed > 100  # the shared part was really skipped, not parsed again


def test_an_edit_at_the_end_of_a_stage_reads_only_the_end() -> None:
    text = expand(ROOT / "effects/suit/suit.frag").text
    prior = _Parser(text, FILES, None)
    prior.run()
    edited = text + "\nuniform float added = 0.5; // @range(0, 1)\n"
    again = _Parser(edited, FILES, None, prior)
    assert again.start > 0.9 * len(prior.scan.tokens)
    decls, warnings = _result(again)
    assert [d.name for d in decls] == [d.name for d in prior.decls.values()] + ["added"]
    assert (decls, warnings) == _result(_Parser(edited, FILES, None))


def test_a_define_added_after_the_shared_part_changes_what_came_before() -> None:
    base = "uniform float w[N];\nuniform float k = N * 2.0;\n"
    decls, _ = parse_uniforms(base)
    assert [(d.name, d.default) for d in decls] == [("k", None)]  # w skipped: its size is unknown
    decls, _ = parse_uniforms(base + "#define N 3\n")
    assert [(d.name, d.array_size, d.default) for d in decls] == [("w", 3, None), ("k", None, 6.0)]


def test_the_array_limit_in_force_is_part_of_what_is_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    text = "uniform float w[64];\nuniform float g;\n"
    assert [d.name for d in parse_uniforms(text)[0]] == ["w", "g"]
    monkeypatch.setenv("FXLAB_MAX_UNIFORM_ARRAY", "8")
    assert [d.name for d in parse_uniforms(text)[0]] == ["g"]
    assert [d.name for d in parse_uniforms(text + "uniform float h;\n")[0]] == ["g", "h"]


def test_blanking_an_edited_text_on_from_a_kept_one_follows_the_tokenizer() -> None:
    rnd = random.Random(9)
    for base in _bases()[::2]:
        text = base
        for _ in range(3):
            text = _edit(text, rnd)
            expected = "".join("".join(" " if ch != "\n" else ch for ch in t.text)
                               if t.kind in ("comment", "directive") else t.text for t in tokenize(text))  # fmt: skip
            assert _blank_comments(text) == expected, repr(text[:200])


def test_common_prefix() -> None:
    assert [common_prefix(a, b) for a, b in [("", "x"), ("abc", "abd"), ("abc", "abc"), ("ab", "abc")]] == [0, 2, 3, 2]


def test_an_effect_reloaded_after_edits_before_and_after_the_shared_part(tmp_path: Path) -> None:
    """Through load_effect, as a reload does: each load must show what a fresh parse shows."""
    from fxlab.effects import load_effect

    (tmp_path / "effect.yaml").write_text("name: resumed\npasses:\n  - {name: main, fragment: main.frag}\n")
    lib = tmp_path / "lib.glsl"
    main = tmp_path / "main.frag"
    lib.write_text("uniform float gain = 1.0; // @range(0, 2)\n")
    body = '#include "lib.glsl"\nout vec4 fragColor;\nvoid main() { fragColor = vec4(gain); }\n'
    main.write_text(body)

    def seen() -> list[tuple[str, object]]:
        return [(d.name, d.default) for d in load_effect(tmp_path).uniforms["main"]]

    assert seen() == [("gain", 1.0)]
    main.write_text(body + "uniform float late = 0.5;\n")  # read on from the end of main()
    assert seen() == [("gain", 1.0), ("late", 0.5)]
    lib.write_text("uniform float gain = 1.5; // @range(0, 2)\n")  # same size, inside the shared part
    assert seen() == [("gain", 1.5), ("late", 0.5)]
    main.write_text(body + "uniform float late = K;\n#define K 0.25\n")  # a #define after its use
    assert seen() == [("gain", 1.5), ("late", 0.25)]

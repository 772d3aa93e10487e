"""Expanded shaders are kept between loads, and handed out again only while every file they read
says the same and every include search finds the same file; the fast scanners equal the tokenizer."""

from __future__ import annotations

import os
import random
from pathlib import Path

import pytest

from fxlab.shaders.glsl_scan import Scan, tokenize
from fxlab.shaders.initializers import _blank_comments
from fxlab.shaders.source import ShaderSourceError, expand, files_read_once

MAIN = '#version 330 core\n#include "tint.glsl"\nout vec4 c;\nvoid main() { c = vec4(tint(), 1.0); }\n'
TINT = "vec3 tint() { return vec3(0.9, 0.2, 0.1); }\n"


def _setup(tmp_path: Path) -> tuple[Path, Path, Path]:
    (tmp_path / "shader").mkdir()
    (tmp_path / "lib").mkdir()
    main = tmp_path / "shader" / "main.frag"
    main.write_text(MAIN)
    tint = tmp_path / "lib" / "tint.glsl"
    tint.write_text(TINT)
    return main, tint, tmp_path / "lib"


def test_an_unchanged_shader_is_handed_out_again(tmp_path: Path) -> None:
    main, _, lib = _setup(tmp_path)
    first = expand(main, [lib])
    assert expand(main, [lib]) is first  # kept: the reload of an unchanged pass does not expand it again
    assert expand(main, [lib], defines={"K": 1}) is not first  # other defines, another expansion


def test_an_include_rewritten_with_the_same_size_and_time_is_read_again(tmp_path: Path) -> None:
    main, tint, lib = _setup(tmp_path)
    assert "0.9, 0.2, 0.1" in expand(main, [lib]).text
    st = tint.stat()
    tint.write_text(TINT.replace("0.9, 0.2, 0.1", "0.1, 0.2, 0.9"))
    os.utime(tint, ns=(st.st_atime_ns, st.st_mtime_ns))  # a stamp alone would not tell
    assert tint.stat().st_size == st.st_size
    assert "0.1, 0.2, 0.9" in expand(main, [lib]).text


def test_a_new_file_that_shadows_an_include_is_found(tmp_path: Path) -> None:
    main, _, lib = _setup(tmp_path)
    assert "0.9, 0.2, 0.1" in expand(main, [lib]).text
    (main.parent / "tint.glsl").write_text("vec3 tint() { return vec3(0.0); }\n")  # the includer's folder comes first
    assert "vec3(0.0)" in expand(main, [lib]).text


def test_a_removed_include_fails_again(tmp_path: Path) -> None:
    main, tint, lib = _setup(tmp_path)
    expand(main, [lib])
    tint.unlink()
    with pytest.raises(ShaderSourceError, match="cannot find include"):
        expand(main, [lib])


def test_a_symlink_pointed_elsewhere_is_followed(tmp_path: Path) -> None:
    main, tint, lib = _setup(tmp_path)
    other = tmp_path / "other.glsl"
    other.write_text("vec3 tint() { return vec3(0.5); }\n")
    link = lib / "link.glsl"
    link.symlink_to(tint)
    main.write_text(MAIN.replace("tint.glsl", "link.glsl"))
    assert "0.9, 0.2, 0.1" in expand(main, [lib]).text
    link.unlink()
    link.symlink_to(other)
    assert "vec3(0.5)" in expand(main, [lib]).text


def test_an_include_limit_lowered_since_applies(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    main, _, lib = _setup(tmp_path)
    expand(main, [lib])
    monkeypatch.setenv("FXLAB_MAX_SHADER_BYTES", "10")
    with pytest.raises(ShaderSourceError, match="FXLAB_MAX_SHADER_BYTES"):
        expand(main, [lib])


def test_one_load_checks_each_file_once_and_the_next_load_looks_again(tmp_path: Path) -> None:
    main, tint, lib = _setup(tmp_path)
    other = main.parent / "other.frag"
    other.write_text(MAIN.replace("out vec4 c;", "out vec4 c; // other"))
    first, second = expand(main, [lib]), expand(other, [lib])
    with files_read_once():  # as load_effect runs: every stage of every pass, sharing tint.glsl
        assert expand(main, [lib]) is first
        tint.write_text(TINT.replace("0.9", "0.3"))  # written while the load runs
        assert expand(other, [lib]) is second  # this load saw tint.glsl as it was when it looked
    assert "0.3, 0.2, 0.1" in expand(main, [lib]).text  # the next load (the watcher's) looks again
    assert "0.3, 0.2, 0.1" in expand(other, [lib]).text
    with files_read_once():
        tint.write_text(TINT)
        assert "0.9, 0.2, 0.1" in expand(main, [lib]).text  # a first look inside the block is fresh


def _texts() -> list[str]:
    """Every shipped shader and a few thousand random splices of the lexer's hard cases."""
    root = Path(__file__).resolve().parents[2] / "fxlab"
    texts = [p.read_text() for p in sorted(root.rglob("*")) if p.suffix in (".glsl", ".frag", ".vert", ".geom")]
    pieces = ["#", "# define X 1\n", "#line 100003 1\n", "/*", "*/", "//", "///", "\n", " ", "\t", "\\\n", "a",
              "/", "*", "x /= 2;", "uniform float k = 1f;", "  #if A\n", "/* a\nb */", "\r\n", "\f", "1e-3", "0x",
              '"//"']  # fmt: skip
    rnd = random.Random(7)
    texts += ["".join(rnd.choice(pieces) for _ in range(rnd.randrange(1, 14))) for _ in range(3000)]
    return texts


def test_blanking_comments_and_directives_follows_the_tokenizer() -> None:
    for text in _texts():
        expected = "".join("".join(" " if ch != "\n" else ch for ch in t.text)
                           if t.kind in ("comment", "directive") else t.text for t in tokenize(text))  # fmt: skip
        assert _blank_comments(text) == expected, repr(text)


def test_the_uniform_scan_sees_the_tokenizers_tokens_and_comments() -> None:
    for text in _texts():
        scan = Scan(text, ("a", "b"), None)
        tokens = tokenize(text, forgiving=True)
        code = [(t.text, "p" if t.kind == "op" else t.kind, t.start) for t in tokens if t.code]
        assert [(t.text, t.kind, t.pos) for t in scan.tokens] == code, repr(text)
        assert [c.pos for c in scan.comments] == [t.start for t in tokens if t.kind == "comment"], repr(text)
        assert [t.order for t in scan.tokens] == list(range(len(scan.tokens)))

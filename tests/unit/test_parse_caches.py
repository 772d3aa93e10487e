"""Parsers that keep recent results (YAML documents, uniform declarations, stripped initializers)
hand out results that callers can change without changing what the next caller gets."""

from __future__ import annotations

import pytest

from fxlab import yamlio
from fxlab.shaders.initializers import strip_uniform_initializers
from fxlab.shaders.uniforms import parse_uniforms

DOC = "name: demo\npasses:\n  - {name: a, fragment: a.frag}\nresources:\n  t: {format: r16f}\n"


def test_a_kept_yaml_document_is_a_fresh_copy_with_its_lines() -> None:
    first = yamlio.loads(DOC, "demo.yaml")
    first["name"] = "changed"
    first["passes"][0]["name"] = "changed"
    second = yamlio.loads(DOC, "demo.yaml")
    assert second["name"] == "demo" and second["passes"][0]["name"] == "a"
    assert isinstance(second, yamlio.LinedDict) and second.line_of("resources") == 4
    assert second["resources"]["t"].line_of("format") == 5
    assert second is not first and second["passes"] is not first["passes"]


def test_yaml_errors_are_raised_every_time() -> None:
    for _ in range(2):
        with pytest.raises(yamlio.YamlError, match="bad.yaml"):
            yamlio.loads("a: [1, 2\n", "bad.yaml")


def test_the_same_text_under_another_path_reports_that_path() -> None:
    for name in ("one.yaml", "two.yaml"):
        with pytest.raises(yamlio.YamlError, match=name):
            yamlio.loads("a: {\n", name)


def test_parsed_uniforms_can_be_changed_by_the_caller() -> None:
    text = "uniform float gain = 2.0;\nuniform vec3 tint;\n"
    decls, _ = parse_uniforms(text)
    names = [d.name for d in decls]
    decls.clear()
    again, _ = parse_uniforms(text)
    assert [d.name for d in again] == names == ["gain", "tint"]


def test_stripping_depends_on_the_set_of_names_not_their_order() -> None:
    text = "uniform float a = 1.0;\nuniform float b = 2.0;\nuniform float c = 3.0;\n"
    assert strip_uniform_initializers(text, ["a", "b"]) == strip_uniform_initializers(text, ("b", "a"))
    only_a = "uniform float a;\nuniform float b = 2.0;\nuniform float c = 3.0;\n"
    assert strip_uniform_initializers(text, ["a"]) == only_a
    assert strip_uniform_initializers(text) == "uniform float a;\nuniform float b;\nuniform float c;\n"


def _shape(value: object) -> object:
    """Value, type and every line a document remembers, for comparing two parses exactly."""
    if isinstance(value, yamlio.LinedDict):
        return ("map", value.line, dict(value.key_lines), {k: _shape(v) for k, v in value.items()})
    if isinstance(value, yamlio.LinedList):
        return ("seq", value.line, list(value.item_lines), [_shape(v) for v in value])
    return (type(value).__name__, value)


def test_every_shipped_document_comes_back_from_the_cache_as_parsed() -> None:
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    docs = [p for d in ("effects", "chains", "presets") for p in sorted((root / d).glob("**/*.yaml"))]
    assert len(docs) > 20
    for path in docs:
        text = path.read_text()
        fresh = yamlio._loads(text, str(path))  # no cache involved
        yamlio.loads(text, str(path))
        assert _shape(yamlio.loads(text, str(path))) == _shape(fresh), path


def test_line_records_of_a_kept_document_are_copies() -> None:
    text = "a: x\nb: [1, {c: 2}]\nd: 2024-01-02\n"
    first = yamlio.loads(text, "odd.yaml")
    first.key_lines["b"] = 99
    first["b"].item_lines[0] = 99
    first["b"][1]["c"] = 3
    second = yamlio.loads(text, "odd.yaml")
    assert second.line_of("b") == 2 and second["b"].line_of(0) == 2
    assert second["b"][1]["c"] == 2 and str(second["d"]) == "2024-01-02"


def test_kept_parameters_come_with_their_warnings_every_time_and_as_a_fresh_list() -> None:
    from fxlab.params.build import _build, build_params
    from fxlab.shaders.annotations import ParseWarning

    text = "uniform float gain = 9.0; // @range(0, 1)\nuniform vec3 tint;\nuniform float gain;\n"
    decls, _ = parse_uniforms(text)
    for _ in range(2):
        warnings: list[ParseWarning] = []
        params = build_params(decls, warnings, pass_name="p")
        assert [p.name for p in params] == ["gain", "tint"]
        assert warnings and "gain" in str(warnings[0])  # the default outside its range, again
        params.clear()
    twice = [decls[0], decls[0]]  # the same object twice is built twice, as without keeping
    assert [p.name for p in build_params(twice)] == [p.name for p in _build(twice, "")[0]] == ["gain", "gain"]

"""MSAA targets (`samples`) and `alpha_to_coverage` in effect.yaml: loading, validation, the plan."""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.graph.compile import compile_plan
from fxlab.graph.errors import GraphError
from fxlab.graph.spec import load_effect_spec
from tests.unit.test_graph_spec import load_errors, write_effect

SCENE = """\
meshes:
  ball: {generator: sphere}
resources:
  output: {samples: 4}
  depth: {kind: depth, samples: 4}
  blurred: {format: rgba16f}
passes:
  - name: scene
    vertex: a.vert
    fragment: a.frag
    draw: {mesh: ball}
    writes: {color: [output], depth: depth}
    alpha_to_coverage: true
  - name: post
    fragment: b.frag
    reads: {u_depth: depth, u_colour: output}
    writes: [blurred]
"""


def test_samples_and_alpha_to_coverage_load_and_reach_the_plan(tmp_path: Path) -> None:
    spec = load_effect_spec(write_effect(tmp_path, SCENE))
    assert spec.resources["output"].samples == 4 and spec.resources["depth"].samples == 4
    assert spec.resources["blurred"].samples == 1 and not spec.resources["blurred"].multisampled
    assert spec.passes[0].alpha_to_coverage and not spec.passes[1].alpha_to_coverage
    plan = compile_plan(spec, keep=("post",))
    scene, post = plan.passes
    assert scene.samples == 4 and post.samples == 1
    text = plan.describe((64, 64))
    assert "4x MSAA, resolved after the pass" in text and "alpha to coverage" in text
    assert "rgba8 x4" in text and "depth24 x4" in text
    # the renderbuffer counts in the memory total: 4 samples of 4 bytes beside the 4-byte texture
    assert spec.resources["output"].byte_size((64, 64)) == 64 * 64 * 4 * 5


@pytest.mark.parametrize("value, words", [
    ("3", "must be one of 1, 2, 4, 8"),
    ("16", "must be one of 1, 2, 4, 8"),
    ("true", "must be one of 1, 2, 4, 8"),
    ("four", "must be one of 1, 2, 4, 8"),
])  # fmt: skip
def test_a_bad_sample_count_names_the_resource_and_its_line(tmp_path: Path, value: str, words: str) -> None:
    text = SCENE.replace("output: {samples: 4}", f"output: {{samples: {value}}}")
    diags = load_errors(tmp_path, text)
    assert len(diags) == 1 and diags[0].line == 4
    assert "resource 'output'" in diags[0].message and words in diags[0].message


@pytest.mark.parametrize("decl, words", [
    ("{kind: cube, size: 64, samples: 4}", "no multisample cube"),
    ("{kind: 3d, size: [8, 8, 8], samples: 4}", "no multisample 3d"),
    ("{kind: 2d_array, layers: 4, samples: 2}", "no multisample 2d_array"),
    ("{kind: depth_cube, size: 64, samples: 4}", "no multisample depth_cube"),
    ("{file: t.png, samples: 4}", "an input"),
    ("{persistent: true, samples: 4}", "persistent"),
    ("{kind: depth, format: depth32f, samples: 4}", "depth24"),
])  # fmt: skip
def test_samples_gl_cannot_do_are_refused_with_the_reason(tmp_path: Path, decl: str, words: str) -> None:
    text = SCENE.replace("  blurred: {format: rgba16f}", f"  blurred: {{format: rgba16f}}\n  odd: {decl}")
    diags = load_errors(tmp_path, text)
    assert len(diags) == 1 and diags[0].line == 7, diags
    assert "resource 'odd'" in diags[0].message and words in diags[0].message


def test_a_pass_mixing_sample_counts_is_an_error_naming_the_pass(tmp_path: Path) -> None:
    spec = load_effect_spec(write_effect(tmp_path, SCENE.replace("{kind: depth, samples: 4}", "{kind: depth}")))
    with pytest.raises(GraphError) as info:
        compile_plan(spec)
    (diag,) = [d for d in info.value.diagnostics if d.severity == "error"]
    assert diag.passes == ("scene",) and diag.line == 12
    assert "mix sample counts: output (4 samples), depth (1 sample)" in diag.message


def test_alpha_to_coverage_on_a_single_sample_pass_is_a_warning(tmp_path: Path) -> None:
    text = SCENE.replace("output: {samples: 4}", "output: {}").replace("{kind: depth, samples: 4}", "{kind: depth}")
    plan = compile_plan(load_effect_spec(write_effect(tmp_path, text)))
    (w,) = plan.warnings
    assert w.passes == ("scene",) and w.line == 13 and "alpha_to_coverage does nothing" in w.message


def test_a_multisampled_target_cannot_be_ping_ponged(tmp_path: Path) -> None:
    text = SCENE + """\
  - name: again
    fragment: c.frag
    reads: {u_prev: output}
    writes: [output]
    repeat: 2
"""
    spec = load_effect_spec(write_effect(tmp_path, text))
    with pytest.raises(GraphError) as info:
        compile_plan(spec)
    msgs = [d.message for d in info.value.diagnostics if d.passes == ("again",)]
    assert any("reads and writes the multisampled 'output'" in m for m in msgs), msgs


def test_multisampled_and_plain_targets_never_share_a_pool_slot(tmp_path: Path) -> None:
    text = """\
resources:
  a: {samples: 4}
  b: {}
  c: {}
passes:
  - {name: one, fragment: a.frag, writes: [a]}
  - {name: two, fragment: a.frag, reads: {u: a}, writes: [c]}
  - {name: three, fragment: a.frag, reads: {u: c}, writes: [b]}
  - {name: four, fragment: a.frag, reads: {u: b}, writes: [output]}
"""
    plan = compile_plan(load_effect_spec(write_effect(tmp_path, text)))
    assert plan.pool_slots["a"] != plan.pool_slots["b"]
    same = compile_plan(load_effect_spec(write_effect(tmp_path, text.replace("a: {samples: 4}", "a: {}"))))
    assert same.pool_slots["a"] == same.pool_slots["b"]  # without samples they would share


def test_exports_carry_samples_and_alpha_to_coverage(tmp_path: Path) -> None:
    """A flattened chain keeps its MSAA targets and pass state; the Unity pass asks for AlphaToMask."""
    from fxlab.export.flatten import _pass, _resource
    from fxlab.export.unity_shader import _state

    spec = load_effect_spec(write_effect(tmp_path, SCENE))
    assert _resource(spec.resources["output"])["samples"] == 4
    assert "samples" not in _resource(spec.resources["blurred"])
    scene, post = spec.passes
    assert _pass(scene)["alpha_to_coverage"] is True and "alpha_to_coverage" not in _pass(post)
    assert "AlphaToMask On" in _state(scene) and "AlphaToMask On" not in _state(post)

"""`enabled_by` conditions: `NAME` / `!NAME` on passes and on meshes, loaded, checked and evaluated."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from fxlab.graph.compile import compile_plan
from fxlab.graph.errors import GraphError
from fxlab.graph.spec import MESH_GENERATORS, condition_holds, condition_param, load_effect_spec
from fxlab.scene.primitives import GENERATORS

SCENE = """
    meshes:
      hand: {generator: hand, length: 2.0, enabled_by: "!oracle"}
      ball: {generator: sphere, segments: [8, 8], enabled_by: oracle}
    passes:
      - name: a
        vertex: m.vert
        fragment: a.frag
        draw: {meshes: [hand, ball]}
        enabled_by: "!fast"
"""


def _write(folder: Path, text: str) -> Path:
    for name in ("m.vert", "a.frag"):
        (folder / name).write_text("// test\n")
    (folder / "effect.yaml").write_text(textwrap.dedent(text))
    return folder


def test_conditions_load_on_passes_and_meshes(tmp_path: Path) -> None:
    spec = load_effect_spec(_write(tmp_path, SCENE))
    assert spec.meshes["hand"].enabled_by == "!oracle"
    assert spec.meshes["ball"].enabled_by == "oracle"
    assert spec.meshes["hand"].generator == "hand" and dict(spec.meshes["hand"].args) == {"length": 2.0}
    assert spec.passes[0].enabled_by == "!fast"
    plan = compile_plan(spec, bool_params={"oracle", "fast"})
    assert [p.spec.name for p in plan.passes] == ["a"]


@pytest.mark.parametrize("bad", ["!!oracle", "not oracle", "!", "a-b"])
def test_a_malformed_condition_names_its_line(tmp_path: Path, bad: str) -> None:
    text = SCENE.replace('enabled_by: "!fast"', f'enabled_by: "{bad}"')
    with pytest.raises(GraphError) as info:
        load_effect_spec(_write(tmp_path, text))
    (d,) = info.value.diagnostics
    assert d.line == 10 and "'enabled_by' must be a bool parameter's name or !name" in d.message


def test_unknown_parameters_in_conditions_are_reported_with_a_suggestion(tmp_path: Path) -> None:
    spec = load_effect_spec(_write(tmp_path, SCENE))
    with pytest.raises(GraphError) as info:
        compile_plan(spec, bool_params={"oracleSphere", "fastPath"})
    messages = sorted(d.message for d in info.value.diagnostics)
    assert any("mesh 'ball': enabled_by 'oracle' is not a bool parameter" in m for m in messages)
    assert any("mesh 'hand': enabled_by '!oracle' is not a bool parameter (did you mean 'oracleSphere'?)"
               in m for m in messages)  # fmt: skip
    assert any("pass 'a': enabled_by '!fast' is not a bool parameter (did you mean 'fastPath'?)" in m
               for m in messages)  # fmt: skip
    lines = {d.message.split(":")[0]: d.line for d in info.value.diagnostics}
    assert lines["mesh 'hand'"] == 3 and lines["mesh 'ball'"] == 4


def test_condition_semantics() -> None:
    values = {"on": True, "off": False}
    assert condition_holds(None, values) and condition_holds("", values)
    assert condition_holds("on", values) and not condition_holds("off", values)
    assert condition_holds("!off", values) and not condition_holds("!on", values)
    assert condition_holds("missing", values) and condition_holds("!missing", values)
    assert condition_param("!on") == "on" and condition_param("on") == "on"


def test_every_scene_generator_can_be_named_in_effect_yaml() -> None:
    assert set(MESH_GENERATORS) == set(GENERATORS)

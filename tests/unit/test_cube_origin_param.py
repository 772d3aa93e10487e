"""`cube_origin_param`: a cube pass whose origin is a vec3 parameter (loading and its errors)."""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.effects import EffectError, load_effect
from fxlab.graph.errors import GraphError
from fxlab.graph.spec import load_effect_spec

SHADER = """\
out vec4 fragColor;
uniform vec3 lightPos = vec3(0.0, 1.0, 0.0);
uniform vec4 tint = vec4(1.0);
uniform float strength = 1.0;
void main() { fragColor = tint * strength + vec4(lightPos, 0.0); }
"""


def write(folder: Path, pass_keys: str) -> Path:
    """An effect whose pass 'faces' (line 4) writes a cube; `pass_keys` start at line 7."""
    (folder / "cube.frag").write_text(SHADER)
    keys = "".join(f"    {line}\n" for line in pass_keys.splitlines())
    (folder / "effect.yaml").write_text(
        "resources:\n"
        "  env: {kind: cube, format: rgba16f, size: 16}\n"
        "passes:\n"
        "  - name: faces\n"
        "    fragment: cube.frag\n"
        "    writes: [env]\n"
        f"{keys}"
        "  - name: show\n"
        "    fragment: cube.frag\n"
        "    writes: [output]\n"
    )
    return folder


def test_the_parameter_name_is_kept(tmp_path: Path) -> None:
    spec = load_effect_spec(write(tmp_path, "cube_origin_param: lightPos"))
    faces = spec.pass_named("faces")
    assert faces is not None and faces.cube_origin_param == "lightPos" and faces.cube_origin is None
    assert load_effect(tmp_path).param("lightPos") is not None


def test_a_missing_or_non_vec3_parameter_names_the_pass_and_line(tmp_path: Path) -> None:
    with pytest.raises(EffectError) as info:
        load_effect(write(tmp_path, "cube_origin_param: lightPoss"))
    (message,) = info.value.messages
    assert "effect.yaml:7:" in message and "pass 'faces'" in message
    assert "did you mean 'lightPos'" in message
    with pytest.raises(EffectError) as info:
        load_effect(write(tmp_path, "cube_origin_param: strength"))
    assert "'strength' is not a vec3 parameter" in info.value.messages[0]
    assert "(vec3 parameters: lightPos)" in info.value.messages[0]


def test_origin_and_origin_param_exclude_each_other(tmp_path: Path) -> None:
    with pytest.raises(GraphError) as info:
        load_effect_spec(write(tmp_path, "cube_origin: [0, 1, 0]\ncube_origin_param: lightPos"))
    assert any("not both" in d.message and d.line == 8 for d in info.value.diagnostics)


def test_the_value_must_be_a_name(tmp_path: Path) -> None:
    with pytest.raises(GraphError) as info:
        load_effect_spec(write(tmp_path, "cube_origin_param: [1, 2, 3]"))
    assert any("cube_origin_param" in d.message and d.line == 7 for d in info.value.diagnostics)

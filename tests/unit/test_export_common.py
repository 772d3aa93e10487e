"""Shared export checks: value validation before any export, number text, and test helpers.

The helpers (`every_kind_effect`, `shipped_jobs`, `random_values`) are imported by the other
export test files: one effect declaring every GLSL type fxlab handles, the shipped effects'
presets, and a hypothesis strategy for in-range values of any parameter.
"""

from __future__ import annotations

import math
import struct
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from fxlab.effects import Effect, list_effects, load_effect
from fxlab.export.common import ExportError, ExportJob, float32_text, prepare
from fxlab.params.spec import ParamSpec, Value
from fxlab.presets.model import load_preset
from fxlab.presets.store import list_presets
from fxlab.project import current_project
from tests.helpers import write_effect

EVERY_KIND_FRAG = """
#version 330 core
in vec2 v_uv;
out vec4 fragColor;
uniform float u_time;
uniform float gain = 0.5;             // @range(0, 1) @step(0.05) @group("Look")
uniform float spec = 64.0;            // @range(2, 4000) @log @group("Look") @label("Spec \\"exp\\"")
uniform float soft = 2.0;             // @tip("No range: inferred 0..4")
uniform int steps = 4;                // @range(1, 16) @group("Counts")
uniform int count = 3;                // @group("Counts")
uniform uint seed = 7u;               // @group("Counts")
uniform int mode = 1;                 // @enum(Off, "Soft light", Hard) @group("Counts")
uniform bool on = true;
uniform vec2 offset = vec2(0.1, -0.2);
uniform vec3 tint = vec3(0.2, 0.4, 0.6);       // @color @group("Look")
uniform vec4 glow = vec4(2.0, 1.5, 1.0, 1.0);  // @color @group("Look")
uniform ivec2 cells = ivec2(3, -4);
uniform uvec3 mask = uvec3(1u, 2u, 3u);
uniform bvec2 flags = bvec2(true, false);
uniform mat2 rot2 = mat2(1.0, 2.0, 3.0, 4.0);
uniform mat3 rot3 = mat3(0.9, 0.1, 0.0, -0.1, 0.9, 0.0, 0.0, 0.0, 1.0);
uniform mat4 xform = mat4(1.0);
uniform mat2x3 skew = mat2x3(1.0, 0.5, 0.25, 0.125, 1.0, 0.5);
uniform float weights[3] = float[3](0.25, 0.5, 0.25);
uniform vec3 points[2] = vec3[2](vec3(1.0, 0.5, 0.25), vec3(0.5));
uniform int ids[2] = int[2](1, 2);
uniform sampler2D ramp;   // @texture("textures/ramp.png") @group("Maps")
uniform samplerCube env;  // @texture("textures/env.png") @group("Maps")
uniform sampler2D noiseMap;  // bound to a resource by the graph: a slot with no file
uniform sampler2D photoMap;  // bound by the graph to a resource read from a file
uniform float hiddenScale = 1.0;  // @hidden

void main() {
    vec2 uv = (rot2 * v_uv + offset) * gain;
    vec3 p = rot3 * vec3(uv, 1.0) + (xform * vec4(uv, 0.0, 1.0)).xyz * 0.1 + skew * uv * 0.05;
    float s = weights[0] * p.x + weights[1] * p.y + weights[2] * p.z;
    s += 0.01 * float(steps + count + ids[0] * ids[1]) + 0.001 * float(seed + mask.x + mask.y + mask.z);
    s += 0.02 * float(cells.x - cells.y) + (flags.x ? 0.05 : 0.0) + (flags.y ? 0.07 : 0.0);
    s += log(spec) * 0.01 + soft * 0.02 + hiddenScale * 0.01 + dot(points[0], points[1]) * 0.05;
    vec3 c = tint * (0.5 + 0.5 * sin(s * 6.0)) + glow.rgb * 0.1 * glow.a;
    if (mode == 0) c = c.bgr;
    else if (mode == 2) c = 1.0 - c;
    if (!on) c *= 0.5;
    c *= texture(ramp, v_uv).rgb * 0.5 + 0.5;
    c += texture(env, vec3(v_uv * 2.0 - 1.0, 1.0)).rgb * 0.05 + texture(noiseMap, v_uv).r * 0.05
         + texture(photoMap, v_uv.yx).rgb * 0.05;
    fragColor = vec4(clamp(c, 0.0, 1.0), 1.0);
}
"""


def every_kind_effect(folder: Path) -> Effect:
    """An effect (one fullscreen pass) with a parameter of every shape fxlab supports."""
    write_effect(folder, {
        "effect.yaml": """
            description: every kind of parameter
            resources:
              noise: {generator: noise, args: {size: 16, frequency: 2}}
              photo: {file: textures/ramp.png}
            passes:
              - {name: main, fragment: main.frag, reads: {noiseMap: noise, photoMap: photo}}
        """,
        "main.frag": EVERY_KIND_FRAG,
    })  # fmt: skip
    (folder / "textures").mkdir(exist_ok=True)
    ramp = np.zeros((8, 16, 3), dtype=np.uint8)
    ramp[..., 0] = np.linspace(0, 255, 16, dtype=np.uint8)[None, :]
    ramp[..., 1] = 128
    Image.fromarray(ramp).save(folder / "textures" / "ramp.png")
    cross = np.zeros((12, 16, 3), dtype=np.uint8)  # a 4x3 horizontal cross of 4x4 faces
    cross[..., 2] = np.arange(16, dtype=np.uint8)[None, :] * 16
    Image.fromarray(cross).save(folder / "textures" / "env.png")
    effect = load_effect(folder)
    assert not effect.warnings, effect.warnings
    return effect


@cache
def shipped_effect(name: str) -> Effect:
    """Shipped effects loaded once per test run (hypothesis draws many examples)."""
    return load_effect(name)


def shipped_presets() -> list[tuple[str, str | None]]:
    """(effect, preset) for every shipped effect and each of its presets (None: the defaults)."""
    out: list[tuple[str, str | None]] = []
    for name, folder in list_effects().items():
        out.append((name, None))
        out += [(name, p) for p in list_presets(name, folder, current_project().preset_roots(folder))]
    return out


def shipped_job(effect_name: str, preset: str | None) -> ExportJob:
    effect = load_effect(effect_name)
    if preset is None:
        return prepare(effect, {}, "defaults")
    path = list_presets(effect.name, effect.root, effect.preset_roots)[preset]
    loaded, _ = load_preset(path, effect.params, effect.name, strict=True)
    return prepare(effect, loaded.values, preset, loaded.description)


def _float(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def value_strategy(spec: ParamSpec) -> st.SearchStrategy[Value]:
    """In-range values of one parameter (a declared or inferred range; textures keep theirs)."""
    t = spec.glsl
    if t.is_sampler:
        return st.just(spec.texture)
    lo = spec.minimum if spec.minimum is not None else -1000.0
    hi = spec.maximum if spec.maximum is not None else 1000.0
    element: st.SearchStrategy[Any]
    if spec.choices:
        element = st.integers(0, len(spec.choices) - 1)
    elif t.base == "bool":
        element = st.booleans()
    elif t.base in ("int", "uint"):
        element = st.integers(math.ceil(lo), math.floor(hi))
    else:
        element = _float(lo, hi)
    if t.components > 1:
        element = st.tuples(*([element] * t.components))
    if spec.array_size is not None:
        element = st.tuples(*([element] * spec.array_size))
    return element


def random_values(effect: Effect) -> st.SearchStrategy[dict[str, Value]]:
    return st.fixed_dictionaries({p.name: value_strategy(p) for p in effect.params})


# -- tests -----------------------------------------------------------------------------------


def test_prepare_fills_defaults_and_resolves_default_textures(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "kinds")
    job = prepare(effect, {"gain": 0.25, "ramp": None}, "p")
    assert job.values["gain"] == 0.25
    assert job.values["ramp"] == "textures/ramp.png"
    assert job.values["tint"] == (0.2, 0.4, 0.6)
    assert set(job.values) == {p.name for p in effect.params}


@pytest.mark.parametrize(
    ("key", "raw", "words"),
    [
        ("gain", 1.5, "above the maximum"),
        ("steps", 0, "below the minimum"),
        ("tint", "red", "vec3"),
        ("on", 1, "true or false"),
        ("mode", "Loud", "not one of"),
        ("steps", 2.5, "whole number"),
        ("weights", [1.0, 2.0], "float[3]"),
    ],
)
def test_prepare_refuses_bad_values_naming_the_key(tmp_path: Path, key: str, raw: object, words: str) -> None:
    effect = every_kind_effect(tmp_path / "kinds")
    with pytest.raises(ExportError) as exc:
        prepare(effect, {"soft": 1.0, key: raw}, "p")
    assert len(exc.value.messages) == 1
    assert exc.value.messages[0].startswith(f"'{key}':"), exc.value.messages
    assert words in exc.value.messages[0]


def test_prepare_refuses_unknown_names_with_a_suggestion(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "kinds")
    with pytest.raises(ExportError, match="'gian': not a parameter.*did you mean 'gain'"):
        prepare(effect, {"gian": 0.5}, "p")


@given(st.floats(allow_nan=False, allow_infinity=False, width=32))
def test_float32_text_is_the_shortest_exact_spelling(x: float) -> None:
    text = float32_text(x)
    assert any(c in text for c in ".e"), text  # a GLSL / C float literal, never an int
    assert struct.pack("<f", float(np.float32(text))) == struct.pack("<f", x)
    assert len(text.lstrip("-").split("e")[0].replace(".", "").strip("0")) <= 9

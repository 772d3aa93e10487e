"""The hero suit (TECHNIQUES §4) on real GL: its oracles, its sliders and its presets."""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.app.opening import load_values
from fxlab.effects import Effect, load_effect
from fxlab.params.spec import ParamSpec, Value
from fxlab.runtime.executor import Renderer
from fxlab.runtime.introspect import mark_effect_active
from fxlab.runtime.render import render_effect
from fxlab.scene.primitives import generate
from fxlab.scene.transforms import model_matrix
from tests.helpers import REPO, write_effect

pytestmark = pytest.mark.gl

SUIT = REPO / "effects" / "suit"
PRESETS = ("default", "chrome", "gunmetal", "gold_leaf")
LAYER2 = ("metalColor", "spec2Strength", "spec2Exponent", "layer2Bump",
          *(f"light{i}{k}" for i in (4, 5, 6) for k in ("Dir", "Color", "Power")))  # fmt: skip
VIEW = {"Final": 0, "Layer 1": 1, "Layer 2": 2, "Layers 1+2": 3, "Layer 3 weight": 4}


@pytest.fixture(scope="module")
def suit() -> Effect:
    return load_effect("suit")


@pytest.fixture(scope="module")
def small(suit: Effect, gl_ctx: Any) -> Iterator[Renderer]:
    renderer = Renderer(gl_ctx, suit, (64, 64))
    yield renderer
    renderer.release()


def frame(renderer: Renderer, values: dict[str, Value] | None = None) -> np.ndarray:
    renderer.render(values or {})
    return renderer.output_image().astype(np.int16)


# -- structure ----------------------------------------------------------------------------------


def test_eight_samplers_are_active_and_parameters_are_grouped(suit: Effect, gl_ctx: Any) -> None:
    assert suit.warnings == []
    params, note = mark_effect_active(suit, gl_ctx)
    assert note == ""
    samplers = [p for p in params if p.glsl.is_sampler and "suit" in p.passes]
    assert len(samplers) == 8 and all(p.active for p in samplers), [(p.name, p.active) for p in samplers]
    assert {p.type for p in samplers} == {"sampler2D", "samplerCube"}
    groups: dict[str, list[str]] = {}
    for p in params:
        groups.setdefault(p.group, []).append(p.name)
    for name in ("Layer 1", "Layer 2", "Layer 3", "Lights"):
        assert len(groups[name]) >= 5, groups
    lights = [n for n in groups["Lights"] if n.endswith("Dir")]
    assert len(lights) == 6  # three Blinn-Phong lights per specular layer
    by_name = {p.name: p for p in params}
    assert (by_name["spec1Exponent"].minimum, by_name["spec1Exponent"].maximum) == (2.0, 64.0)
    assert by_name["spec2Exponent"].log and (by_name["spec2Exponent"].minimum, by_name["spec2Exponent"].maximum) == (
        32.0, 1024.0)  # fmt: skip
    assert all(p.active for p in params), [p.name for p in params if not p.active]


def test_textures_are_what_the_script_makes() -> None:
    spec = importlib.util.spec_from_file_location("make_suit_textures", REPO / "tools" / "make_suit_textures.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--check"]) == 0
    assert len(list((SUIT / "textures").glob("*.png"))) == 7  # + the generated cube = 8 textures


# -- every constant is a live slider ------------------------------------------------------------


def _extremes(p: ParamSpec) -> list[Value]:
    """Values across the parameter's range: its ends, or every choice of a menu."""
    if p.choices:
        return list(range(len(p.choices)))
    assert p.minimum is not None and p.maximum is not None, p.name
    if p.type == "float":
        return [p.minimum, p.maximum]
    n = p.glsl.components
    return [(float(p.minimum),) * n, (float(p.maximum),) * n]


def test_every_parameter_changes_the_image(suit: Effect, small: Renderer) -> None:
    still: list[str] = []
    for p in suit.params:
        if p.glsl.is_sampler:
            continue
        images = [frame(small, {p.name: v}) for v in _extremes(p)]
        if all(np.array_equal(images[0], im) for im in images[1:]):
            still.append(p.name)
    assert still == []


def test_ratio_zero_shows_layer_one_alone(small: Renderer) -> None:
    zero: dict[str, Value] = {"layerRatio": 0.0}
    layer1 = frame(small, {**zero, "viewMode": VIEW["Layer 1"]})
    composite = frame(small, {**zero, "viewMode": VIEW["Layers 1+2"]})
    np.testing.assert_array_equal(composite, layer1)
    assert not np.array_equal(frame(small, {"viewMode": VIEW["Layers 1+2"]}), layer1)
    # and nothing of layer 2 reaches the final image any more
    base = frame(small, zero)
    for name in LAYER2:
        p = small.effect.param(name)
        assert p is not None
        for v in _extremes(p):
            np.testing.assert_array_equal(frame(small, {**zero, name: v}), base, err_msg=name)


# -- numerical oracle on a flat quad with 1x1 textures ------------------------------------------

N_PIX = 33  # odd: the centre pixel looks straight down the normal, N.V = 1
COLORS = {"colorMap": (0.8, 0.6, 0.4, 1.0), "specColorMap": (0.9, 0.8, 1.0, 1.0)}
SCALARS = {"specAmountMap": 0.7, "specNoiseMap": 0.3, "ratioMap": 0.6, "reflectMaskMap": 0.75}
ENV = (0.3, 0.5, 0.7)
TILT = np.array([0.25, -0.15, 0.0])
TILT[2] = np.sqrt(1 - TILT[0] ** 2 - TILT[1] ** 2)
VALUES: dict[str, Value] = {
    "textureScale": 3.0, "baseColor": (0.5, 0.55, 0.7), "diffuseAmount": 0.8, "ambientColor": (0.1, 0.05, 0.02),
    "bumpStrength": 1.3, "spec1Strength": 0.6, "spec1Exponent": 20.0, "noiseAmount": 1.2, "noiseFrequency": 24.0,
    "metalColor": (0.9, 0.7, 0.4), "spec2Strength": 2.0, "spec2Exponent": 200.0, "layerRatio": 0.7,
    "layer2Bump": 0.4, "reflectColor": (0.9, 1.0, 0.8), "reflectBias": 0.12, "reflectScale": 0.8,
    "reflectPower": 2.5, "reflectBlur": 0.0, "maskStrength": 0.6, "envExposure": 1.5, "exposure": 1.2,
    "light1Dir": (0.3, 0.4, 1.0), "light1Color": (1.0, 0.9, 0.8), "light1Power": 1.1,
    "light2Dir": (-0.6, 0.1, 0.5), "light2Color": (0.6, 0.7, 1.0), "light2Power": 0.7,
    "light3Dir": (0.2, -0.9, -0.4), "light3Color": (1.0, 1.0, 1.0), "light3Power": 0.9,  # behind the quad
    "light4Dir": (0.1, 0.2, 1.0), "light4Color": (1.0, 1.0, 0.9), "light4Power": 1.0,
    "light5Dir": (-0.4, -0.3, 0.8), "light5Color": (0.8, 0.9, 1.0), "light5Power": 0.6,
    "light6Dir": (0.5, 0.5, 0.6), "light6Color": (0.9, 0.9, 0.9), "light6Power": 0.8,
    "lightingAmount": 0.4, "lightWrap": 0.3,
}  # fmt: skip


def quad_effect(folder: Path, tilt: np.ndarray) -> Effect:
    rel = os.path.relpath(SUIT / "suit.frag", folder)
    res = [f"  {k}: {{kind: 2d, format: rgba32f, generator: constant, args: {{color: {list(v)}}}}}"
           for k, v in COLORS.items()]  # fmt: skip
    res += [f"  {k}: {{kind: 2d, format: r32f, generator: constant, args: {{color: [{v}]}}}}"
            for k, v in SCALARS.items()]  # fmt: skip
    normal = [float(x) for x in 0.5 + 0.5 * tilt] + [1.0]
    res.append(f"  normalMap: {{kind: 2d, format: rgba32f, generator: constant, args: {{color: {normal}}}}}")
    env = f"{{size: 8, boxes: [], top: {list(ENV)}, horizon: {list(ENV)}, bottom: {list(ENV)}}}"
    res.append(f"  env: {{kind: cube, format: rgba32f, generator: env_studio, args: {env}}}")
    reads = ", ".join(f"{k}: {k}" for k in [*COLORS, *SCALARS, "normalMap"]) + ", envMap: env"
    yaml = f"""
output: out
allow_outside: true  # the shipped effect's shader, from a test folder
camera: {{type: orthographic, extent: [-1, 1, -1, 1], distance: 3, yaw: 0, pitch: 0, near: 0.1, far: 10}}
meshes:
  quad: {{generator: plane, size: [2, 2], rotate: [90, 0, 0]}}
resources:
  out: {{kind: 2d, format: rgba32f, size: [{N_PIX}, {N_PIX}]}}
  depth: {{kind: depth, size: [{N_PIX}, {N_PIX}]}}
{chr(10).join(res)}
passes:
  - name: suit
    vertex: fxlab/mesh.vert
    fragment: {rel}
    draw: {{mesh: quad}}
    reads: {{{reads}}}
    writes: {{color: [out], depth: depth}}
"""
    return load_effect(write_effect(folder, {"effect.yaml": yaml}))


def _norm(v: np.ndarray) -> np.ndarray:
    return np.asarray(v / np.linalg.norm(v, axis=-1, keepdims=True))


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.asarray(np.sum(a * b, axis=-1, keepdims=True))


def oracle(values: dict[str, Value], tilt: np.ndarray) -> dict[str, np.ndarray]:
    """float64 numpy of TECHNIQUES §4 as the suit implements it, per pixel of the quad."""
    v = {k: np.asarray(x, dtype=np.float64) for k, x in values.items()}
    c = (np.arange(N_PIX) + 0.5) / N_PIX * 2 - 1
    xx, yy = np.meshgrid(c, c)  # row 0 is the bottom (GL order)
    P = np.stack([xx, yy, np.zeros_like(xx)], axis=-1)
    V = _norm(np.array([0.0, 0.0, 3.0]) - P)
    mesh = generate("plane", {"size": [2, 2]})
    m = model_matrix((0.0, 0.0, 0.0), (90.0, 0.0, 0.0), (1.0, 1.0, 1.0))[:3, :3]
    N = _norm(np.linalg.inv(m).T @ mesh.normals[0])
    t = _norm(m @ mesh.tangents[0, :3])
    T = _norm(t - N * (N @ t))
    B = np.cross(N, T) * np.sign(mesh.tangents[0, 3])

    def bumped(b: float) -> np.ndarray:
        return _norm(T * tilt[0] * b + B * tilt[1] * b + N * tilt[2])

    N1, N2 = bumped(float(v["bumpStrength"])), bumped(float(v["layer2Bump"]))

    def bp(n: np.ndarray, L: np.ndarray, e: float) -> np.ndarray:
        return np.maximum(_dot(n, _norm(L + V)), 0.0) ** e

    albedo = v["baseColor"] * np.asarray(COLORS["colorMap"][:3])
    sheen = v["spec1Strength"] * SCALARS["specAmountMap"] * np.asarray(COLORS["specColorMap"][:3]) * (
        1 + v["noiseAmount"] * (SCALARS["specNoiseMap"] - 0.5))  # fmt: skip
    layer1 = v["ambientColor"] * albedo + np.zeros_like(P)
    for i in (1, 2, 3):
        L = _norm(v[f"light{i}Dir"])
        C = v[f"light{i}Color"] * v[f"light{i}Power"]
        layer1 = layer1 + C * (v["diffuseAmount"] * albedo * np.maximum(N1 @ L, 0.0) + sheen * bp(
            N1[None, None], L, float(v["spec1Exponent"])))  # fmt: skip
    layer2 = np.zeros_like(P)
    for i in (4, 5, 6):
        L = _norm(v[f"light{i}Dir"])
        layer2 = layer2 + v[f"light{i}Color"] * v[f"light{i}Power"] * bp(N2[None, None], L, float(v["spec2Exponent"]))
    layer2 = layer2 * v["spec2Strength"] * v["metalColor"]
    ratio = v["layerRatio"] * SCALARS["ratioMap"]
    c12 = layer1 + (layer2 - layer1) * ratio
    ndv = _dot(N1[None, None], V)
    alpha = np.clip(v["reflectBias"] + v["reflectScale"] * (1 - np.maximum(ndv, 0.0)) ** v["reflectPower"], 0, 1)
    env = np.asarray(ENV) * v["envExposure"] * v["reflectColor"]
    mask = 1 + (SCALARS["reflectMaskMap"] - 1) * v["maskStrength"]
    c123 = c12 + (env - c12) * alpha * mask
    L1 = _norm(v["light1Dir"])
    wrap = np.maximum(0.0, (N1 @ L1 + v["lightWrap"]) / (1 + v["lightWrap"]))
    x = np.maximum(c123 * (1 + (wrap - 1) * v["lightingAmount"]) * v["exposure"], 0.0)
    final = np.clip((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0)
    return {"Final": final, "Layer 1": layer1, "Layer 2": layer2, "Layers 1+2": c12,
            "Layer 3 weight": np.broadcast_to(alpha, P.shape)}  # fmt: skip


@pytest.mark.parametrize("tilted", [False, True], ids=["flat", "bumped"])
def test_blinn_phong_layers_on_a_flat_quad_match_numpy(tmp_path: Path, gl_ctx: Any, tilted: bool) -> None:
    tilt = TILT if tilted else np.array([0.0, 0.0, 1.0])
    effect = quad_effect(tmp_path / "quad", tilt)
    expected = oracle(VALUES, tilt)
    renderer = Renderer(gl_ctx, effect, (N_PIX, N_PIX))
    try:
        for view, index in VIEW.items():
            renderer.render({**VALUES, "viewMode": index})
            got = renderer.output_image()[..., :3].astype(np.float64)
            assert np.isfinite(got).all()
            err = np.abs(got - expected[view]).max()
            assert err <= 1 / 255, f"{view}: max error {err:.2e}"
        assert expected["Layer 2"].max() > 0.5 and expected["Layer 1"].max() > 0.5  # highlights are in view
    finally:
        renderer.release()


def test_reflection_weight_is_the_bias_where_n_dot_v_is_one(tmp_path: Path, gl_ctx: Any) -> None:
    effect = quad_effect(tmp_path / "quad", np.array([0.0, 0.0, 1.0]))
    centre = N_PIX // 2
    for bias in (0.0, 0.12, 0.5):
        values: dict[str, Value] = {**VALUES, "viewMode": VIEW["Layer 3 weight"], "reflectBias": bias,
                                    "reflectPower": 1.0, "reflectScale": 1.0}  # fmt: skip
        alpha = render_effect(effect, values, (N_PIX, N_PIX), ctx=gl_ctx).image[..., 0]
        assert alpha[centre, centre] == pytest.approx(bias, abs=1e-6)
        corner = 1 / N_PIX - 1  # the first pixel centre, x = y
        assert alpha[0, 0] == pytest.approx(bias + 1 - 3 / np.sqrt(2 * corner**2 + 9), abs=1e-5)  # rises off-axis
    plain = render_effect(effect, {**VALUES, "viewMode": VIEW["Layer 3 weight"], "falloffMode": 1},
                          (N_PIX, N_PIX), ctx=gl_ctx).image[..., 0]  # fmt: skip
    assert plain[centre, centre] == pytest.approx(1.0, abs=1e-6)  # plain N.V: strongest facing the camera


# -- presets: distinct metals -------------------------------------------------------------------


@pytest.fixture(scope="module")
def preset_renders(suit: Effect, gl_ctx: Any) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per preset: (rgb as float 0..1, mesh mask) at 96x96."""
    renderer = Renderer(gl_ctx, suit, (96, 96), keep=("suit",))
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    try:
        for name in PRESETS:
            values, warnings = load_values(suit, name, strict=True)
            assert warnings == []
            result = renderer.render(values, capture=("suit",))
            depth = result.captures["suit:depth"][..., 0]
            out[name] = (renderer.output_image()[..., :3] / 255.0, depth < 1.0)
    finally:
        renderer.release()
    return out


def test_presets_are_distinct_metals(preset_renders: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
    stats = {}
    for name, (rgb, mesh) in preset_renders.items():
        assert 0.1 < mesh.mean() < 0.6  # the scene is framed: the suit fills a good part of the view
        px = rgb[mesh]
        stats[name] = (px.mean(axis=0), px.std())
    names = list(preset_renders)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            diff = np.abs(preset_renders[a][0] - preset_renders[b][0]).mean()
            assert diff > 0.02, f"{a} and {b} look alike ({diff:.3f})"
    gold, chrome, gun = stats["gold_leaf"][0], stats["chrome"][0], stats["gunmetal"][0]
    assert gold[0] > 1.5 * gold[2]  # warm
    assert abs(chrome[0] - chrome[2]) < 0.05 and abs(gun[0] - gun[2]) < 0.05  # neutral
    assert stats["chrome"][1] > stats["gunmetal"][1]  # a mirror has more contrast than blurred gunmetal
    assert stats["default"][0][2] > stats["default"][0][0]  # the hero suit is blue


def test_background_is_the_cube(suit: Effect, gl_ctx: Any) -> None:
    result = render_effect(suit, size=(96, 54), capture_pass="background", ctx=gl_ctx)
    background = result.image
    final = render_effect(suit, size=(96, 54), ctx=gl_ctx).image
    corners = [(0, 0), (0, -1), (-1, 0), (-1, -1)]
    for r, c in corners:
        # the background pass writes linear HDR; the tone map (a pass-through by default) quantises it
        np.testing.assert_array_equal(final[r, c], np.round(np.clip(background[r, c], 0, 1) * 255))
    assert background[..., :3].std() > 5 / 255  # the studio gradient, not a flat fill (linear floats now)

"""The lookdev shader-ball stage against its oracles, on a float copy of the output read back from GL.

The grey sphere is 18% Lambert (albedo * N.L * light, no 1/pi: the ball's convention); the chart's
patches are the published sRGB values of the ColorChecker classic made linear; the ground is darker
in the ball's contact shadow than in the open. Every slider (the stage toggles included) moves the image.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import Effect, load_effect
from fxlab.params.spec import ParamSpec, Value
from fxlab.runtime.executor import Renderer
from fxlab.runtime.frame import FrameInputs
from fxlab.scene.camera import OrbitCamera

pytestmark = pytest.mark.gl

EFFECT = Path(__file__).resolve().parents[2] / "effects" / "lookdev"
SIZE = 256
GREY = np.array([1.52, 0.35 - 1.0, 0.18])  # the shader's grey sphere (ball radius 1), radius 0.35
GREY_R = 0.35
CHART_ORIGIN = np.array([-2.78, -1.0, 0.19])  # bottom-left corner on the ground
CHART_RIGHT = np.array([0.906308, 0.0, -0.422618])
CHART_W, CHART_H = 1.4, 0.93
# ColorChecker classic, sRGB (D65) 8-bit, row by row from dark skin to black (X-Rite / BabelColor).
COLORCHECKER_SRGB = [
    (115, 82, 68),
    (194, 150, 130),
    (98, 122, 157),
    (87, 108, 67),
    (133, 128, 177),
    (103, 189, 170),
    (214, 126, 44),
    (80, 91, 166),
    (193, 90, 99),
    (94, 60, 108),
    (157, 188, 64),
    (224, 163, 46),
    (56, 61, 150),
    (70, 148, 73),
    (175, 54, 60),
    (231, 199, 31),
    (187, 86, 149),
    (8, 133, 161),
    (243, 243, 242),
    (200, 200, 200),
    (160, 160, 160),
    (122, 122, 121),
    (85, 85, 85),
    (52, 52, 52),
]


def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    c = np.asarray(c, dtype=np.float64) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


@pytest.fixture(scope="module")
def float_effect(tmp_path_factory: pytest.TempPathFactory) -> Effect:
    """The shipped effect with its output declared rgba32f (the shader is the same file)."""
    folder = tmp_path_factory.mktemp("stage") / "lookdev"
    shutil.copytree(EFFECT, folder)
    yaml = folder / "effect.yaml"
    yaml.write_text(yaml.read_text() + "resources:\n  output: {kind: 2d, format: rgba32f, size: 1.0}\n")
    return load_effect(folder)


@pytest.fixture(scope="module")
def renderer(gl_ctx: Any, float_effect: Effect) -> Iterator[Renderer]:
    r = Renderer(gl_ctx, float_effect, (SIZE, SIZE))
    yield r
    r.release()


def _frame(r: Renderer, values: Mapping[str, Value]) -> np.ndarray:
    r.render(dict(values))
    image = np.asarray(r.output_image(), dtype=np.float64)
    assert image.dtype == np.float64 and np.isfinite(image).all()
    return image


def _pixel(effect: Effect, point: np.ndarray) -> tuple[int, int]:
    """(row, column) in GL order (row 0 at the bottom) where the default camera sees a world point."""
    cam = OrbitCamera.from_spec(effect.spec.camera)
    clip = cam.projection(1.0) @ cam.view() @ np.append(point, 1.0)
    ndc = clip[:2] / clip[3]
    assert np.all(np.abs(ndc) < 0.95), f"{point} is out of the frame"
    return int((ndc[1] * 0.5 + 0.5) * SIZE), int((ndc[0] * 0.5 + 0.5) * SIZE)


def _toward_camera(effect: Effect, point: np.ndarray) -> np.ndarray:
    d = OrbitCamera.from_spec(effect.spec.camera).eye() - point
    return np.asarray(d / np.linalg.norm(d))


def test_the_grey_sphere_is_18_percent_lambert(renderer: Renderer, float_effect: Effect) -> None:
    # the key light comes from the camera, so the sphere's point facing the camera is lit at N = L
    L = _toward_camera(float_effect, GREY)
    base = {"keyDirection": tuple(L), "keyColor": (1.0, 1.0, 1.0), "keyIntensity": 1.5, "ambientIntensity": 0.0}
    row, col = _pixel(float_effect, GREY + GREY_R * L)
    window = (slice(row - 2, row + 3), slice(col - 2, col + 3))
    diffuse = _frame(renderer, {**base, "viewMode": 2})
    assert np.abs(diffuse[window][..., :3].max(axis=(0, 1)) - 0.18 * 1.5).max() < 0.002
    lit = _frame(renderer, {**base, "viewMode": 0})
    assert np.abs(lit[row, col, :3] - diffuse[row, col, :3]).max() < 1e-6  # no ambient: lit is the Lambert term
    assert np.abs(lit[row, col, :3] - 0.27).max() < 0.01
    albedo = _frame(renderer, {**base, "viewMode": 5})
    assert np.allclose(albedo[row, col, :3], 0.18, atol=1e-6)
    hidden = _frame(renderer, {**base, "viewMode": 2, "showGrey": False})
    assert abs(hidden[row, col, :3].max() - 0.27) > 0.05, "the grey sphere toggle should take it away"


def _patch_centre(row: int, col: int) -> np.ndarray:
    """World position of a patch's centre (row 0 at the top, as printed)."""
    up = np.array([0.0, CHART_H * (1 - (row + 0.5) / 4), 0.0])
    return np.asarray(CHART_ORIGIN + CHART_RIGHT * CHART_W * (col + 0.5) / 6 + up)


def test_the_chart_patches_read_their_linear_values(renderer: Renderer, float_effect: Effect) -> None:
    albedo = _frame(renderer, {"viewMode": 5})
    expected = srgb_to_linear(np.array(COLORCHECKER_SRGB))
    got = []
    for n in range(24):
        row, col = divmod(n, 6)
        r, c = _pixel(float_effect, _patch_centre(row, col))
        got.append(albedo[r, c, :3])
    assert np.abs(np.array(got) - expected).max() < 1e-4
    off = _frame(renderer, {"viewMode": 5, "showChart": False})
    r, c = _pixel(float_effect, _patch_centre(0, 0))
    assert np.abs(off[r, c, :3] - expected[0]).max() > 0.01


def test_the_ground_is_darker_in_the_contact_shadow(renderer: Renderer, float_effect: Effect) -> None:
    refs_off = {"showGrey": False, "showChrome": False, "showChart": False}
    toward = _toward_camera(float_effect, np.zeros(3)) * np.array([1.0, 0.0, 1.0])
    toward /= np.linalg.norm(toward)
    beside = np.array([0.0, -1.0, 0.0]) + 1.05 * toward  # just in front of the ball's contact point
    away = np.array([0.5, -1.0, 2.0])  # open ground, as far in front
    # sky light only: the ball's occlusion darkens the ground around its contact
    sky = _frame(renderer, {**refs_off, "keyIntensity": 0.0})
    b, a = sky[_pixel(float_effect, beside)][:3], sky[_pixel(float_effect, away)][:3]
    assert (a > 0.01).all() and (b < 0.8 * a).all(), (b, a)
    # the key light: the ground behind the ball, on the far side from the light, is in its umbra
    L = np.array([-0.5, 0.7, 0.6]) / np.linalg.norm([-0.5, 0.7, 0.6])
    behind = -L / L[1] + 0.8 * np.array([0.64, 0.0, -0.77])
    lit = _frame(renderer, {**refs_off, "ambientIntensity": 0.0})
    s, o = lit[_pixel(float_effect, behind)][:3], lit[_pixel(float_effect, away)][:3]
    assert (o > 0.05).all() and (s < 0.05 * o).all(), (s, o)
    plain = _frame(renderer, {**refs_off, "ambientIntensity": 0.0, "stage": False})
    assert not np.allclose(plain[_pixel(float_effect, behind)][:3], s), "stage off should drop the ground"


def _far(p: ParamSpec) -> Value:
    if p.type == "bool":
        return not p.default
    if p.choices:
        return 1 if p.default == 0 else 0
    if isinstance(p.default, tuple):
        lo, hi = (p.minimum, p.maximum) if p.minimum is not None and p.maximum is not None else (0.0, 1.0)
        return tuple(float(hi) if abs(float(d) - float(hi)) > 0.2 else float(lo) for d in p.default)
    assert p.minimum is not None and p.maximum is not None and isinstance(p.default, int | float), p.name
    return float(p.maximum) if abs(float(p.default) - float(p.maximum)) > 1e-6 else float(p.minimum)


def test_every_lookdev_parameter_moves_the_image(gl_ctx: Any) -> None:
    effect = load_effect(EFFECT)
    r = Renderer(gl_ctx, effect, (64, 64))
    inputs = FrameInputs(time=1.0)  # the orbiting key light needs a time other than 0
    try:

        def frame(values: dict[str, Value]) -> np.ndarray:
            r.render(values, inputs)
            return np.asarray(r.output_image()).copy()

        base = frame({})
        still = []
        for p in effect.params:
            if p.hidden:
                continue
            value: Value = "../suit/textures/color.png" if p.glsl.is_sampler else _far(p)
            if np.array_equal(base, frame({p.name: value})):
                still.append(p.name)
        assert still == []
    finally:
        r.release()

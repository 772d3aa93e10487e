"""effects/omnishadow as a whole: every parameter moves the image, PCF tap counts, debug views.

The numerical oracles of the shadow maps are in test_omnishadow_oracles.py; here the shipped
effect is rendered as the workbench runs it (small sizes: the shadow maps keep their own sizes).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import Effect, load_effect
from fxlab.params.spec import Value
from fxlab.runtime.executor import Renderer
from fxlab.runtime.frame import FrameInputs
from fxlab.scene import virtual_cube as vc
from fxlab.scene.camera import OrbitCamera, cube_direction

pytestmark = pytest.mark.gl

ORACLE = Path(__file__).resolve().parent / "data" / "omnishadow_oracle"
LOW = {"lightPos": (1.3, 1.0, 0.9)}  # the hard_virtual preset's light: the marker is in view
PITFALL = {"lightPos": (0.2, 2.6, -0.9), "pcf": 0, "indirection": 1}
# parameter -> (context values, changed value); a parameter left out is changed in the default look
CHANGES: dict[str, tuple[dict[str, Value], Value]] = {
    "blurHalfAngle": ({"method": 2, **LOW}, 10.0),
    "blurTaps": ({"method": 2, **LOW}, 5),
    "blurSigma": ({"method": 2, **LOW}, 1.5),
    "atlasFactor": ({}, 0.95),
    "atlasFov": ({}, 96.0),
    "indirection": ({"view": 2}, 1),  # RG16F -> RG32F: sub-texel, so seen in the atlas-texel view
    "offsetFactor": ({"view": 1}, 8.0),
    "offsetUnits": ({"view": 1, "offsetFactor": 0.0}, 64.0),
    "shadowBias": ({"view": 1}, 0.002),
    "pcf": ({"view": 1}, 2),
    "method": ({}, 2),
    "seamlessLookup": (PITFALL, True),
    "view": ({}, 3),
    "mapView": ({}, 1),
    "debugFace": ({"mapView": 2}, 4),
    "debugRange": ({"mapView": 1}, 2.0),
    "lampRadius": (LOW, 0.15),
    "lightPos": ({}, (-0.5, 2.3, 1.2)),
}


@pytest.fixture(scope="module")
def effect() -> Effect:
    return load_effect("omnishadow")


def _changed(value: Value) -> Value:
    """A clearly different value of the same type."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, tuple):
        return tuple(0.5 * float(v) + 0.3 for v in value)
    if isinstance(value, int):
        return value + 1
    assert isinstance(value, float)
    return value * 0.5 + 0.1


def test_every_parameter_moves_the_image(gl_ctx: Any, effect: Effect) -> None:
    renderer = Renderer(gl_ctx, effect, (96, 72))
    still: list[str] = []
    before: dict[tuple[str, bool], np.ndarray] = {}
    front = OrbitCamera.from_spec(effect.spec.camera)
    back = dataclasses.replace(front, yaw=front.yaw + 180.0)  # the +X and +Z walls are behind the camera
    try:
        for p in effect.params:
            if p.glsl.is_sampler or p.name.startswith("u_"):
                continue
            context, new = CHANGES.get(p.name, ({}, _changed(p.default)))
            turned = p.name in ("wallRightColor", "wallFrontColor")
            inputs = FrameInputs(camera=back if turned else front)
            key = (repr(sorted(context.items())), turned)
            if key not in before:  # one reference image per context: most parameters share the default
                renderer.render(dict(context), inputs)
                before[key] = renderer.output_image().copy()
            renderer.render({**context, p.name: new}, inputs)
            if np.array_equal(before[key], renderer.output_image()):
                still.append(p.name)
    finally:
        renderer.release()
    assert not still, f"these parameters leave the image unchanged: {still}"


def _render(ctx: Any, effect: Effect, values: dict[str, Value], passes: tuple[str, ...],
            size: tuple[int, int] = (128, 128)) -> dict[str, np.ndarray]:  # fmt: skip
    renderer = Renderer(ctx, effect, size, keep=passes)
    try:
        caps = renderer.render(values, capture=passes).captures
    finally:
        renderer.release()
    for key, data in caps.items():
        assert np.all(np.isfinite(data)), key
    return caps


@pytest.mark.parametrize(("pcf", "taps"), [(0, 1), (1, 4), (2, 16)])
def test_pcf_averages_one_four_or_sixteen_compares(gl_ctx: Any, pcf: int, taps: int) -> None:
    """Across the edge of a ball's shadow every lit value is a multiple of 1/taps, and all appear."""
    centre, r = np.array([1.7, 1.48, 0.08]), 0.3
    axis = centre - np.array([0.3, 1.2, -0.2])
    cone = float(np.arcsin(r / np.linalg.norm(axis)))
    values: dict[str, Value] = {"lightPos": (0.3, 1.2, -0.2), "offsetFactor": 0.0, "offsetUnits": 0.0,
                                "shadowBias": 0.0, "pcf": pcf, "showBall": True, "queryMode": 1,
                                "coneAxis": tuple(axis), "coneMax": 1.02 * cone, "queryFar": 6.0}  # fmt: skip
    # the cone's last 2% in polar angle: about 4 texels either side of the shadow's edge
    caps = _render(gl_ctx, load_effect(ORACLE), values, ("query",))
    lit = caps["query:qShadow"][..., :3].reshape(-1, 3).astype(np.float64)
    levels = lit * taps
    assert np.allclose(levels, np.round(levels), atol=1e-4)
    for m in range(3):  # virtual RG32F, virtual exact, real cube
        seen = set(np.round(levels[:, m]).astype(int).tolist())
        assert seen <= set(range(taps + 1))
        assert len(seen) >= min(taps + 1, 5), (m, sorted(seen))


def test_map_views_show_the_atlas_faces_and_the_indirection_cube(gl_ctx: Any, effect: Effect) -> None:
    """Debug views against the raw atlas read back from the same frame, and the numpy indirection."""
    size = (96, 96)
    base: dict[str, Value] = {"debugRange": 5.0}
    atlas = _render(gl_ctx, effect, base, ("atlas_nz",), size)["atlas_nz:atlas"][..., 0].astype(np.float64)
    for face in (0, 4):
        caps = _render(gl_ctx, effect, {**base, "mapView": 2, "debugFace": face}, ("maps",), size)
        shown = caps["maps"][..., 0].astype(np.float64) / 255.0
        tile = vc.face_view(atlas, face)
        idx = ((np.arange(size[0]) + 0.5) / size[0] * vc.FACE_SIZE).astype(int)
        depth = tile[np.ix_(idx, idx)]
        dist = np.where(depth >= 1.0, 5.0, vc.face_distance(depth, 0.05, 20.0))
        want = np.clip(dist / 5.0, 0.0, 1.0) ** (1.0 / 2.2)
        a = np.abs(((np.arange(size[0]) + 0.5) / size[0]) * 2.0 - 1.0)
        band = np.maximum(a[:, None], a[None, :]) > 0.989
        assert np.abs(shown - want)[~band].max() <= 1.5 / 255.0, face
    caps = _render(gl_ctx, effect, {"mapView": 3, "debugFace": 2}, ("maps",), size)
    shown = caps["maps"][..., :2].astype(np.float64) / 255.0
    c = (np.arange(size[0]) + 0.5) / size[0]
    s, t = np.meshgrid(c, c)
    want_uv = vc.atlas_uv(cube_direction(2, s, t))
    assert np.abs(shown - want_uv).max() <= 1.5 / 255.0


def test_the_fill_light_maps_are_the_main_lights_maps_from_its_position(gl_ctx: Any, effect: Effect) -> None:
    """With both lights in one place the fill light's atlas and cube equal the main light's, texel for texel."""
    spot: dict[str, Value] = {"lightPos": (0.4, 1.6, 0.7), "fillPos": (0.4, 1.6, 0.7)}
    passes = ("atlas_nz", "real_cube", "fill_nz", "fill_cube")
    caps = _render(gl_ctx, effect, spot, passes, (32, 32))
    assert np.array_equal(caps["fill_nz:fillAtlas"], caps["atlas_nz:atlas"])
    assert np.array_equal(caps["fill_cube:fillCube"], caps["real_cube:lightCube"])
    moved = _render(gl_ctx, effect, {**spot, "fillPos": (-1.5, 2.3, -1.9)}, ("fill_nz",), (32, 32))
    assert not np.array_equal(moved["fill_nz:fillAtlas"], caps["atlas_nz:atlas"])


def test_the_default_face_fov_matches_the_default_factor(effect: Effect) -> None:
    """tan(fov/2) = 1/k: otherwise every lookup lands a little off the texel the face drew."""
    defaults = {p.name: p.default for p in effect.params}
    assert isinstance(defaults["atlasFov"], float) and isinstance(defaults["atlasFactor"], float)
    assert abs(defaults["atlasFov"] - vc.guard_band_fov(defaults["atlasFactor"])) < 1e-3

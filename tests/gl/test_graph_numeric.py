"""Multi-pass graphs checked against numpy on headless llvmpipe (float targets read back).

The effects live in tests/gl/data/; each names the TECHNIQUES.md oracle it implements.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import ndimage

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer, RenderError
from fxlab.runtime.frame import FrameInputs
from fxlab.scene.camera import cube_faces_for_directions, cube_texel_directions

pytestmark = pytest.mark.gl

DATA = Path(__file__).parent / "data"


def angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    return np.degrees(np.arccos(np.clip((a * b).sum(-1), -1.0, 1.0)))


# -- thickness (fp16 additive), separable blur, composite ----------------------------------


def _chord(x: np.ndarray, y: np.ndarray, cx: float, cy: float, r: float) -> tuple[np.ndarray, np.ndarray]:
    """Chord length through a sphere along z, and (distance from its axis / radius)^2."""
    q = ((x - cx) ** 2 + (y - cy) ** 2) / r**2
    return np.where(q < 1, 2 * r * np.sqrt(np.maximum(1 - q, 0)), 0.0), q


def test_thickness_blur_composite_matches_numpy(gl_ctx: Any) -> None:
    n = 128
    renderer = Renderer(gl_ctx, load_effect(DATA / "thickness_blur"), (n, n))
    k = np.arange(11) - 5
    weights = np.exp(-(k**2) / (2 * 2.5**2)) * (1 + 0.05 * k)  # lopsided on purpose: a mirrored tap shows
    weights /= weights.sum()
    values = {"weights": tuple(weights.tolist()), "gain": 1.5, "mode": 1, "flip": True}
    try:
        result = renderer.render(values, capture=["thickness", "blur_h", "blur_v"])
        thick = result.captures["thickness"][..., 0].astype(np.float64)
        assert np.isfinite(thick).all()
        # 1. method B against the analytic chords (TECHNIQUES §1 oracles 1 and 2): two spheres add up
        c = -2 + (np.arange(n) + 0.5) * 4 / n  # orthographic extent [-2, 2], texel centres
        x, y = np.meshgrid(c, c)
        big, qb = _chord(x, y, -0.6, 0.0, 1.0)
        small, qs = _chord(x, y, 0.7, 0.2, 0.7)
        inside = ((qb < 0.81) & ((qs < 0.81) | (qs > 1.2))) | ((qs < 0.81) & (qb > 1.2))
        outside = (qb > 1.05) & (qs > 1.05)
        assert inside.sum() > 3000
        assert np.abs(thick - (big + small))[inside].max() < 0.02  # faceting 0.011 + fp16 steps
        assert np.all(thick[outside] == 0.0)
        both = (qb < 0.81) & (qs < 0.81)  # where both spheres cover a pixel, both chords count
        assert both.sum() > 100 and np.all(thick[both] > np.maximum(big, small)[both] + 0.5)
        # 2. each blur pass equals scipy's correlation with the same taps, edges clamped
        bx = ndimage.correlate1d(thick, weights, axis=1, mode="nearest")
        np.testing.assert_allclose(result.captures["blur_h"][..., 0], bx, atol=2e-6)
        blurred = result.captures["blur_v"][..., 0].astype(np.float64)
        by = ndimage.correlate1d(result.captures["blur_h"][..., 0].astype(np.float64), weights, axis=0,
                                 mode="nearest")  # fmt: skip
        np.testing.assert_allclose(blurred, by, atol=2e-6)
        np.testing.assert_allclose(blurred, ndimage.correlate1d(bx, weights, axis=0, mode="nearest"), atol=5e-6)
        # 3. the composite: gain * b, b^2 (mode 1), raw thickness, 1 - b (flip)
        out = renderer.output_image().astype(np.float64)
        want = np.stack([1.5 * blurred, blurred**2, thick, 1.0 - blurred], axis=-1)
        np.testing.assert_allclose(out, want, atol=1e-6)
    finally:
        renderer.release()


# -- cube targets ----------------------------------------------------------------------------


def test_cube_faces_hold_their_directions_and_sample_back_within_a_fifth_of_a_degree(gl_ctx: Any) -> None:
    renderer = Renderer(gl_ctx, load_effect(DATA / "cube_dirs"), (64, 64), keep=("layered",))
    try:
        result = renderer.render(capture=["box_faces", "face_rays", "layered", "probe"])
        cap = result.captures
        # every texel of every face, three ways of drawing it (box per face, rays per face, layered)
        for name, size in (("box_faces", 96), ("face_rays", 96), ("layered", 32)):
            faces = cap[name]
            assert faces.shape == (6, size, size, 4)  # +X, -X, +Y, -Y, +Z, -Z
            assert angle_deg(faces[..., :3], cube_texel_directions(size)).max() < 0.05, name
        for face in range(6):
            assert np.all(cap["box_faces"][face, ..., 3] == face)  # u_face per face
        # GL lookups at 4096 directions (spherical Fibonacci) land within 0.2 degrees (§0.1: 0.13 at 96^2)
        used = cap["probe:used"][..., :3].reshape(-1, 3)
        n = used.shape[0]
        i = np.arange(n)
        z = 1 - (2 * i + 1) / n
        assert np.abs(used[:, 2] - z).max() < 1e-4  # the probe covered the sphere as planned
        assert len(np.unique(cube_faces_for_directions(used.astype(np.float64))[0])) == 6
        for key in ("probe:output", "probe:looked"):
            err = angle_deg(cap[key][..., :3].reshape(-1, 3), used)
            assert err.max() < 0.2, (key, err.max())
    finally:
        renderer.release()


# -- persistent resources and ping-pong ------------------------------------------------------


def test_persistent_resources_carry_the_previous_frame(gl_ctx: Any) -> None:
    renderer = Renderer(gl_ctx, load_effect(DATA / "persistent"), (4, 4))
    try:
        order = [p.name for p in renderer.plan.passes]
        assert order.index("step") < order.index("store")  # reads last frame's state before it is written
        for frame in range(5):
            renderer.render(inputs=FrameInputs(frame=frame))
            out = renderer.output_image()
            # state starts at its clear value 5; acc is ping-ponged twice a frame (+1 each, g += 1 + 2)
            np.testing.assert_array_equal(out[..., 0], 6 + frame)
            np.testing.assert_array_equal(out[..., 1], 2 * (frame + 1))
            np.testing.assert_array_equal(out[..., 2], 3 * (frame + 1))
            np.testing.assert_array_equal(out[..., 3], frame)
        renderer.resize((8, 8))  # new textures: the counters start again from their clear values
        renderer.render()
        np.testing.assert_array_equal(renderer.output_image()[..., :3], np.broadcast_to([6, 2, 3], (4, 4, 3)))
    finally:
        renderer.release()


@pytest.mark.parametrize("count", [2, 7, 8])
def test_repeat_ping_pongs_exactly_n_times(gl_ctx: Any, tmp_path: Path, count: int) -> None:
    root = tmp_path / "repeat"
    root.mkdir()
    for f in (DATA / "repeat").iterdir():
        text = f.read_text()
        (root / f.name).write_text(text.replace("repeat: 7", f"repeat: {count}") if f.name == "effect.yaml" else text)
    renderer = Renderer(gl_ctx, load_effect(root), (8, 8))
    try:
        for _ in range(2):  # twice: the second frame starts again from init, whichever texture holds acc
            renderer.render()
            out = renderer.output_image()
            np.testing.assert_array_equal(out[..., 0], count)  # one +1 per iteration
            np.testing.assert_array_equal(out[..., 1], count - 1)  # u_iteration of the last one
            np.testing.assert_array_equal(out[..., 2], count * (count - 1) / 2)  # sum of u_iteration
    finally:
        renderer.release()


def test_pooled_targets_share_textures_without_mixing_contents(gl_ctx: Any) -> None:
    renderer = Renderer(gl_ctx, load_effect(DATA / "pool_chain"), (32, 32))
    try:
        slots = renderer.plan.pool_slots
        assert slots["a"] == slots["c"] and slots["b"] == slots["d"] and slots["a"] != slots["b"]
        assert renderer.textures["a"] is renderer.textures["c"]
        start = np.arange(16) + 0.5  # gl_FragCoord.x of the 16-pixel-wide targets
        for _ in range(2):
            result = renderer.render(capture=["pa", "pc"])
            np.testing.assert_array_equal(renderer.output_image()[0, :, 0], start + 1111)
            np.testing.assert_array_equal(result.captures["pa"][0, :, 0], start + 1)  # read before c reused it
            np.testing.assert_array_equal(result.captures["pc"][0, :, 0], start + 111)
        np.testing.assert_array_equal(renderer.read("c")[0, :, 0], start + 111)
        with pytest.raises(RenderError, match="'a' shares its texture with 'c'"):
            renderer.read("a")  # its texture now holds c: refused rather than wrong
    finally:
        renderer.release()
    kept = Renderer(gl_ctx, load_effect(DATA / "pool_chain"), (32, 32), keep=("a",))
    try:
        assert "a" not in kept.plan.pool_slots  # a kept resource gets its own texture
        kept.render()
        np.testing.assert_array_equal(kept.read("a")[0, :, 0], start + 1)
    finally:
        kept.release()

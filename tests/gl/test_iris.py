"""The ray-traced eye (TECHNIQUES §3) against a float64 numpy ray tracer, on float read-backs.

A test-only effect renders the shipped eye.frag into an rgba32f target under the iris effect's
own camera; its debug views expose the refracted direction, the iris hit, the Fresnel weight
and the limbus blend, which are compared with the same maths in numpy.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import pytest

from fxlab.effects import Effect, load_effect
from fxlab.params.spec import Value
from fxlab.runtime.render import render_effect
from fxlab.scene.camera import OrbitCamera
from tests.helpers import REPO, write_effect

pytestmark = pytest.mark.gl

IRIS = REPO / "effects" / "iris"
SIZE = 64
VIEWS = {"Refracted direction": 1, "Iris uv": 2, "Fresnel": 3, "Limbus blend": 4}


@pytest.fixture(scope="module")
def probe(tmp_path_factory: pytest.TempPathFactory) -> Effect:
    folder = tmp_path_factory.mktemp("iris_probe")
    cam = load_effect(IRIS).spec.camera
    yaml = f"""
output: out
allow_outside: true  # the shipped effect's shader, from a test folder
camera: {{type: perspective, fov: {cam.fov}, distance: {cam.distance}, yaw: {cam.yaw}, pitch: {cam.pitch}}}
resources:
  out: {{kind: 2d, format: rgba32f, size: [{SIZE}, {SIZE}]}}
passes:
  - name: eye
    fragment: {os.path.relpath(IRIS / "eye.frag", folder)}
    writes: [out]
"""
    return load_effect(write_effect(folder, {"effect.yaml": yaml}))


def _view(effect: Effect, ctx: Any, view: str, **values: Value) -> np.ndarray:
    img = render_effect(effect, {**values, "debugView": VIEWS[view]}, (SIZE, SIZE), ctx=ctx).image
    return np.asarray(img[..., :3], dtype=np.float64)


def _norm(v: np.ndarray) -> np.ndarray:
    return np.asarray(v / np.linalg.norm(v, axis=-1, keepdims=True))


def trace(effect: Effect, threshold: float = 0.805, eta: float = 0.727, dome: float = 0.06,
          delta: float = 0.01) -> dict[str, np.ndarray]:  # fmt: skip
    """float64 eye tracer, default gaze (eye +Y looks at the camera on +Z): per pixel, in eye space."""
    cam = OrbitCamera.from_spec(effect.spec.camera)
    inv = np.linalg.inv(cam.projection(1.0) @ cam.view())
    c = (np.arange(SIZE) + 0.5) / SIZE * 2 - 1
    x, y = np.meshgrid(c, c)  # row 0 at the bottom, GL order
    far = np.stack([x, y, np.ones_like(x), np.ones_like(x)], -1) @ inv.T
    ro = cam.eye()
    rd = _norm(far[..., :3] / far[..., 3:] - ro)
    b = rd @ ro
    disc = b * b - (ro @ ro - 1.0)
    hit = disc > 0
    world = ro + (-b - np.sqrt(np.clip(disc, 0, None)))[..., None] * rd
    to_eye = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # rows: right, gaze, -up
    p, d = world @ to_eye.T, rd @ to_eye.T
    n = _norm(p)
    ndi = np.sum(n * d, -1, keepdims=True)
    k = 1 - eta**2 * (1 - ndi**2)
    assert (k[hit] > 0).all()  # eta < 1: refraction never fails on a correct eye
    t_dir = eta * d - (eta * ndi + np.sqrt(np.clip(k, 0, None))) * n
    rim = np.sqrt(1 - threshold**2)
    r2 = (rim**2 + dome**2) / (2 * dome)
    centre = np.array([0.0, threshold + dome - r2, 0.0])
    bb = np.sum(t_dir * (p - centre), -1)
    cc = np.sum((p - centre) ** 2, -1) - r2**2
    q = p + (-bb - np.sqrt(np.clip(bb * bb - cc, 0, None)))[..., None] * t_dir
    s = np.clip((n[..., 1] - threshold + delta) / (2 * delta), 0, 1)
    cos_v = np.clip(-ndi[..., 0], 0, 1)
    return {"hit": hit, "p": p, "n": n, "d": d, "T": t_dir, "q": q, "rim": np.asarray(rim), "beta": s * s * (3 - 2 * s),
            "F": 0.025 + 0.975 * (1 - cos_v) ** 5}  # fmt: skip


def test_refraction_matches_numpy_and_obeys_snell(probe: Effect, gl_ctx: Any) -> None:
    eta = 1 / 1.376
    want = trace(probe, eta=eta)
    got = _view(probe, gl_ctx, "Refracted direction", eta=eta) * 2 - 1
    hit = want["hit"]
    assert hit.mean() > 0.3
    assert np.abs(got - want["T"])[hit].max() <= 2e-4
    sin_i = np.linalg.norm(np.cross(want["n"], want["d"]), axis=-1)
    sin_t = np.linalg.norm(np.cross(want["n"], got), axis=-1)
    assert np.abs(sin_i - 1.376 * sin_t)[hit].max() <= 5e-4


@pytest.mark.parametrize("threshold", [0.75, 0.805, 0.86])
def test_iris_sphere_passes_through_the_limbus_ring(probe: Effect, gl_ctx: Any, threshold: float) -> None:
    """The iris uv follows the traced hit q on a sphere through the ring at any threshold: at the
    ring itself q is the cornea point, so the uv radius is 1 there (no jump at the limbus)."""
    want = trace(probe, threshold=threshold)
    got = _view(probe, gl_ctx, "Iris uv", irisThreshold=threshold)[..., :2]
    iris = want["hit"] & (want["n"][..., 1] > threshold)
    assert iris.sum() > 100
    expected = 0.5 + 0.5 * want["q"][..., [0, 2]] / want["rim"]
    assert np.abs(got - expected)[iris].max() <= 1e-3
    ring = iris & (want["n"][..., 1] < threshold + 0.02)
    assert ring.sum() > 8
    radius = np.linalg.norm(got[ring] * 2 - 1, axis=-1)
    on_cornea = np.linalg.norm(want["p"][ring][:, [0, 2]], axis=-1) / want["rim"]  # 1 exactly at the ring
    assert np.abs(radius - on_cornea).max() <= 0.02 and radius.max() <= 1.0


def test_fresnel_and_limbus_blend(probe: Effect, gl_ctx: Any) -> None:
    want = trace(probe)
    hit = want["hit"]
    fresnel = _view(probe, gl_ctx, "Fresnel")[..., 0]
    assert np.abs(fresnel - want["F"])[hit].max() <= 3e-4
    assert fresnel[SIZE // 2, SIZE // 2] == pytest.approx(0.025, abs=2e-4)  # F0 at normal incidence
    beta = _view(probe, gl_ctx, "Limbus blend")[..., 0]
    assert np.abs(beta - want["beta"])[hit].max() <= 1e-3
    assert {0.0, 1.0} <= set(np.unique(beta[hit]))

"""effects/omnishadow's shadow maps against the TECHNIQUES §7 oracles, on float read-backs.

The test-only effect tests/gl/data/omnishadow_oracle runs the effect's own face, indirection
and lookup shaders around scenes with known answers (an inward box, balls, the indirect room)
and writes 128x128 queries: the vector L from the light, the atlas uv each indirection gives,
d_ref, and the lit fraction from every method.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import Effect, load_effect
from fxlab.params.spec import Value
from fxlab.runtime.executor import Renderer
from fxlab.scene import virtual_cube as vc
from fxlab.scene.camera import cube_faces_for_directions

pytestmark = pytest.mark.gl

ORACLE = Path(__file__).resolve().parent / "data" / "omnishadow_oracle"
LIGHT = np.array([0.3, 1.2, -0.2])
NEAR, FAR = 0.05, 20.0  # omni.glsl SHADOW_NEAR / SHADOW_FAR, the real cube's cube_near / cube_far
IND_SIZE = 64
BASE: dict[str, Value] = {"lightPos": tuple(LIGHT), "offsetFactor": 0.0, "offsetUnits": 0.0, "shadowBias": 0.0,
                          "pcf": 0}  # fmt: skip
BALLS = {"ball": (np.array([1.7, 1.48, 0.08]), 0.3), "ball2": (np.array([1.1, 2.0, 0.4]), 0.25)}


@pytest.fixture(scope="module")
def oracle() -> Effect:
    return load_effect(ORACLE)


def _run(ctx: Any, effect: Effect, values: Mapping[str, Value], passes: tuple[str, ...] = ("query",)
         ) -> dict[str, np.ndarray]:  # fmt: skip
    renderer = Renderer(ctx, effect, (128, 128), keep=passes)
    try:
        caps = renderer.render({**BASE, **values}, capture=passes).captures
    finally:
        renderer.release()
    for key, data in caps.items():
        assert np.all(np.isfinite(data)), key
    return caps


def _queries(caps: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The query read-backs as flat float64 arrays."""
    flat = {k.split(":")[1]: v.reshape(-1, 4).astype(np.float64) for k, v in caps.items() if k.startswith("query:")}
    return {"L": flat["qDir"][:, :3], "uv32": flat["qUV"][:, :2], "uv16": flat["qUV"][:, 2:],
            "exact": flat["qExact"][:, :2], "dref": flat["qExact"][:, 2], "face": flat["qExact"][:, 3],
            "lit32": flat["qShadow"][:, 0], "lit_exact": flat["qShadow"][:, 1], "lit_real": flat["qShadow"][:, 2],
            "lit16": flat["qShadow"][:, 3]}  # fmt: skip


def _interior(L: np.ndarray) -> np.ndarray:
    """Queries between the indirection cube's outermost texel centres (not its outer half texel)."""
    _, s, t = cube_faces_for_directions(L)
    edge = np.minimum(np.minimum(s, 1.0 - s), np.minimum(t, 1.0 - t))
    return np.asarray(edge > 0.5 / IND_SIZE)


def uv_errors_texels(uv: np.ndarray, L: np.ndarray) -> np.ndarray:
    """Atlas texels between a GPU uv and the exact float64 indirection value."""
    return np.asarray(np.max(np.abs(uv - vc.atlas_uv(L)) * np.array(vc.ATLAS_SIZE), axis=-1))


def indirection_is_sound(q: Mapping[str, np.ndarray]) -> tuple[bool, str]:
    """The RG32F indirection oracle: ≤ 0.01 texel inside, ≤ half an indirection texel (8 atlas texels) at borders."""
    err = uv_errors_texels(q["uv32"], q["L"])
    inner = _interior(q["L"])
    half_texel = 0.5 * vc.FACE_SIZE / IND_SIZE
    report = f"interior max {err[inner].max():.4g}, border max {err[~inner].max():.4g} texels"
    return bool(err[inner].max() <= 0.01 and err[~inner].max() <= half_texel + 0.5), report


@pytest.fixture(scope="module")
def room_queries(gl_ctx: Any, oracle: Effect) -> dict[str, Any]:
    caps = _run(gl_ctx, oracle, {"showRoom": True}, ("query", "atlas_nz", "real_cube"))
    return {"q": _queries(caps), "atlas": caps["atlas_nz:atlas"][..., 0].astype(np.float64),
            "cube": caps["real_cube:lightCube"][..., 0].astype(np.float64)}


def test_indirection_uv_matches_numpy(room_queries: dict[str, Any]) -> None:
    q = room_queries["q"]
    assert len(q["L"]) >= 10_000
    ok, report = indirection_is_sound(q)
    assert ok, report
    inner = _interior(q["L"])
    # RG16F: about a texel of jitter inside [measured 0.8 in the notes; 1.5 here at u near 1]
    assert uv_errors_texels(q["uv16"], q["L"])[inner].max() < 2.0
    # the exact alternative has no border band at all
    assert uv_errors_texels(q["exact"], q["L"]).max() <= 0.01


def test_seamless_filtering_ruins_the_indirection(gl_ctx: Any, oracle: Effect,
                                                   room_queries: dict[str, Any]) -> None:  # fmt: skip
    """The measured pitfall: seamless on mixes atlas coordinates of two faces at every face border."""
    assert indirection_is_sound(room_queries["q"])[0]
    q = _queries(_run(gl_ctx, oracle, {"showRoom": True, "querySeamless": True}))
    ok, report = indirection_is_sound(q)
    assert not ok, f"seamless filtering on should break the indirection lookup ({report})"
    err = uv_errors_texels(q["uv32"], q["L"])
    assert err[~_interior(q["L"])].max() > 100.0, report  # hundreds of texels: another face's tile
    assert err[_interior(q["L"])].max() <= 0.01  # the interior is untouched: only borders go wrong


def test_d_ref_matches_numpy_on_every_face(room_queries: dict[str, Any]) -> None:
    q = room_queries["q"]
    assert np.abs(q["dref"] - vc.depth_ref(q["L"], NEAR, FAR)).max() < 1e-6
    faces, _, _ = cube_faces_for_directions(q["L"])
    assert np.array_equal(q["face"].astype(int), faces)
    assert set(faces.tolist()) == set(range(6))


def test_d_ref_equals_the_depth_each_face_writes(gl_ctx: Any, oracle: Effect) -> None:
    """An inward box centred on the light: every face sees a wall at distance h along its axis."""
    caps = _run(gl_ctx, oracle, {"showWalls": True}, ("atlas_nz", "real_cube"))
    h = 1.2
    want = float(vc.depth_ref(np.array([h, 0.0, 0.0]), NEAR, FAR))
    atlas = caps["atlas_nz:atlas"][..., 0].astype(np.float64)
    n = vc.FACE_SIZE
    centres = (np.arange(n) + 0.5) / n * 2.0 - 1.0  # NDC of texel centres
    inside = np.abs(centres) < vc.TALK_FACTOR - 2.0 / n  # the 90° square, a texel clear of its edge
    for face in range(6):
        tile = vc.face_view(atlas, face)[np.ix_(inside, inside)]
        assert np.abs(tile - want).max() < 1e-6, (face, np.abs(tile - want).max())
    cube = caps["real_cube:lightCube"][..., 0].astype(np.float64)
    assert cube.shape == (6, 1024, 1024)
    assert np.abs(cube - want).max() < 1e-6


def _neighbourhood_range(img: np.ndarray, row: np.ndarray, col: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Min and max over the 3x3 texels around (row, col), clamped to the image."""
    lo = np.full(row.shape, np.inf)
    hi = np.full(row.shape, -np.inf)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            r = np.clip(row + dr, 0, img.shape[-2] - 1)
            c = np.clip(col + dc, 0, img.shape[-1] - 1)
            v = img[r, c]
            lo, hi = np.minimum(lo, v), np.maximum(hi, v)
    return lo, hi


def test_virtual_cube_agrees_with_the_real_depth_cube(room_queries: dict[str, Any]) -> None:
    """≥ 99.9% agreement on 16,384 random (direction, depth) queries outside depth ties and the band."""
    q, atlas, cube = room_queries["q"], room_queries["atlas"], room_queries["cube"]
    L, dref = q["L"], q["dref"]
    # ties: the reference falls between the depths stored around the query in either map
    row, col = vc.atlas_texel(vc.atlas_uv(L))
    a_lo, a_hi = _neighbourhood_range(atlas, row, col)
    face, s, t = cube_faces_for_directions(L)
    n = cube.shape[1]
    crow, ccol = np.minimum((t * n).astype(int), n - 1), np.minimum((s * n).astype(int), n - 1)
    c_lo = np.full(len(L), np.inf)
    c_hi = np.full(len(L), -np.inf)
    for f in range(6):
        sel = face == f
        c_lo[sel], c_hi[sel] = _neighbourhood_range(cube[f], crow[sel], ccol[sel])
    eps = 1e-6
    tie = ((dref >= a_lo - eps) & (dref <= a_hi + eps)) | ((dref >= c_lo - eps) & (dref <= c_hi + eps))
    assert tie.mean() < 0.02, tie.mean()
    lit = q["lit_real"]
    assert set(np.unique(np.concatenate([lit, q["lit_exact"], q["lit32"]])).tolist()) <= {0.0, 1.0}  # one compare
    assert 0.2 < lit.mean() < 0.8  # both answers are well represented
    keep = ~tie
    assert keep.sum() >= 10_000
    assert (q["lit_exact"][keep] == lit[keep]).mean() >= 0.999
    band = keep & _interior(L)  # the RG32F cube clamps in its outer half texel: the guard band of the lookup
    assert (q["lit32"][band] == lit[band]).mean() >= 0.999
    # and every query the numpy depth test decides (atlas texel vs d_ref) matches the exact lookup
    stored = atlas[row, col]
    assert np.array_equal((dref <= stored)[keep].astype(float), q["lit_exact"][keep])


@pytest.mark.parametrize("ball", sorted(BALLS))
def test_sphere_shadows_exactly_its_cone(gl_ctx: Any, oracle: Effect, ball: str) -> None:
    """A sphere of radius r at distance D shadows the cone asin(r/D), within a texel, in every method.

    `ball` faces +X; `ball2` sits across the +X/+Y edge, so its cone spans two faces of the atlas.
    """
    centre, r = BALLS[ball]
    axis = centre - LIGHT
    dist = float(np.linalg.norm(axis))
    cone = float(np.arcsin(r / dist))
    other = {"ball": "ball2", "ball2": "ball"}[ball]
    far_other = np.arccos(np.dot(axis, BALLS[other][0] - LIGHT) / dist / np.linalg.norm(BALLS[other][0] - LIGHT))
    assert far_other > 3 * cone  # the other ball stays out of this cone
    q = _queries(_run(gl_ctx, oracle, {"showBall": True, "queryMode": 1, "coneAxis": tuple(axis),
                                       "coneMax": 2.0 * cone, "queryFar": 6.0}))  # fmt: skip
    L = q["L"]
    theta = np.arccos(np.clip(L @ axis / np.linalg.norm(L, axis=1) / dist, -1.0, 1.0))
    texel = 2.0 / (vc.FACE_SIZE * vc.TALK_FACTOR)  # the widest angle a texel spans (at a face centre)
    inside, outside = theta < cone - texel, theta > cone + texel
    assert inside.sum() > 4000 and outside.sum() > 4000
    methods = ["lit_exact", "lit_real"] + (["lit32"] if ball == "ball" else [])
    for m in methods:
        assert np.all(q[m][inside] == 0.0), (m, q[m][inside].max())
        assert np.all(q[m][outside] == 1.0), (m, q[m][outside].min())
    if ball == "ball2":  # across the edge the RG32F cube holds up away from its clamped half texel
        band = _interior(L)
        assert np.all(q["lit32"][inside & band] == 0.0) and np.all(q["lit32"][outside & band] == 1.0)
    # the boundary really is at asin(r/D): the lit fraction changes within a texel of it
    ring = np.abs(theta - cone) <= texel
    assert 0.0 < q["lit_exact"][ring].mean() < 1.0

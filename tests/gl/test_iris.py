"""The ray-traced eye (TECHNIQUES §3) against a float64 numpy ray tracer, on float read-backs.

Test-only effects render the shipped shaders (the shadow pass, the 50x50 eyeball mesh traced in
eye.frag) into an rgba32f target under a known camera; the debug views expose the refracted
direction, the traced hit q, the Fresnel weight, the limbus blend, the specular lobe and the spot
shadow computed from p and from q, which are compared with the same maths in numpy. A square
occluder with a straight edge stands between the spot and the eye for the shadow oracles.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import Effect, load_effect
from fxlab.params.spec import Value
from fxlab.runtime.render import render_effect
from fxlab.scene.camera import OrbitCamera
from fxlab.scene.transforms import model_matrix
from tests.helpers import REPO, write_effect

pytestmark = pytest.mark.gl

IRIS = REPO / "effects" / "iris"
SIZE = 96
VIEWS = {"Final": 0, "Refracted direction": 1, "Iris uv": 2, "Fresnel": 3, "Limbus blend": 4, "Traced hit q": 5,
         "Shadow from q": 6, "Shadow from p": 7, "Specular": 9, "Iris albedo": 10}  # fmt: skip
TO_EYE = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # default gaze; rows: right, gaze, -up

# The shadow scene: the spot above the camera, a 4x4 square perpendicular to its axis whose lower
# edge crosses the light ray through the iris centre (so the edge lies across the iris).
SPOT = np.array([0.0, 3.5, 3.5])
SPOT_ANGLE = 22.0
AXIS = -SPOT / np.linalg.norm(SPOT)
OCC_ROTATE = (45.0, 25.0, 0.0)  # the XZ plane's +Y normal turned towards the spot, the edge askew
_IRIS_CENTRE = np.array([0.0, 0.0, 0.85])
_R = model_matrix((0, 0, 0), OCC_ROTATE, 1.0)[:3, :3]
OCC_NORMAL, OCC_X, OCC_Z = _R @ [0.0, 1.0, 0.0], _R @ [1.0, 0.0, 0.0], _R @ [0.0, 0.0, 1.0]
_PLANE_POINT = SPOT + 2.2 * AXIS
_to_iris = _IRIS_CENTRE - SPOT
_EDGE_POINT = SPOT + _to_iris * (np.dot(_PLANE_POINT - SPOT, OCC_NORMAL) / np.dot(_to_iris, OCC_NORMAL))
OCC_CENTRE = _EDGE_POINT - 2.0 * OCC_Z * np.sign(np.dot(OCC_Z, [0.0, 1.0, 0.0]))  # the square lies above the edge
SHADOW_VALUES: dict[str, Value] = {"spotPosition": tuple(SPOT), "spotTarget": (0.0, 0.0, 0.0), "spotAngle": SPOT_ANGLE}


def _probe(folder: Path, fov: float = 30.0, distance: float = 4.6, filter_: str = "linear", parts: bool = False,
           bake_filter: str = "linear") -> Effect:  # fmt: skip
    """The eye in one pass (EYE_PART 0, every term per pixel), or, with `parts`, as shipped: the
    sclera and iris parts, the iris part's shadows from the grids baked with the iris (q) and by the
    shadow_bake pass (p), sampled with `bake_filter`."""
    rel = os.path.relpath(IRIS, folder)
    t = ", ".join(f"{v:.9f}" for v in OCC_CENTRE)
    yaml = f"""
output: out
allow_outside: true  # the shipped effect's shaders, from a test folder
camera: {{type: perspective, fov: {fov}, distance: {distance}, yaw: 0, pitch: 0, near: 0.5, far: 20}}
meshes:
  eyeball: {{generator: sphere, segments: [50, 50], radius: 1.004}}
  occluder: {{generator: plane, size: [4, 4], translate: [{t}], rotate: {list(OCC_ROTATE)}}}
resources:
  out: {{kind: 2d, format: rgba32f}}
  depth: {{kind: depth}}
  shadowMap: {{kind: depth, size: 1024, compare: less_equal, filter: {filter_}}}
  veinTex: {{kind: 2d, format: r8, generator: veins, args: {{size: 64}}, wrap: repeat, mipmaps: true}}
  env: {{kind: cube, format: rgba16f, generator: env_studio, args: {{size: 16}}}}
  irisPattern: {{kind: 2d, format: rgba16f, size: 320, filter: {bake_filter}}}
  shadowBake: {{kind: 2d, format: rg16f, size: 256, filter: {bake_filter}}}
passes:
  - name: shadow
    vertex: {rel}/shadow.vert
    fragment: {rel}/shadow.frag
    defines: {{OCCLUDER_MESH: 1}}
    draw: {{meshes: [occluder]}}
    writes: {{depth: shadowMap}}
    cull: none
  - name: iris_pattern
    fragment: {rel}/iris_pattern.frag
    reads: {{shadowMap: shadowMap}}
    writes: [irisPattern]
  - name: shadow_bake
    fragment: {rel}/shadow_bake.frag
    reads: {{shadowMap: shadowMap}}
    writes: [shadowBake]
"""
    reads = ("{shadowMap: shadowMap, envMap: env, veinMap: veinTex, irisPatternMap: irisPattern, "
             "shadowBakeMap: shadowBake}")  # fmt: skip
    eyes = [("sclera", "{EYE_PART: 1}"), ("eye", "{EYE_PART: 2, SHADOW_BAKE: 1, ENV_LOD: 1}")] if parts else [
        ("eye", "{EYE_PART: 0}")]  # fmt: skip
    for n, (name, defines) in enumerate(eyes):
        yaml += f"""  - name: {name}
    vertex: {rel}/eye.vert
    fragment: {rel}/eye.frag
    defines: {defines}
    draw: {{meshes: [eyeball]}}
    reads: {reads}
    writes: {{color: [out], depth: depth}}
    cull: back
"""
        if n == 0:
            yaml += "    clear: {color: [0, 0, 0, 0], depth: 1.0}\n"
    return load_effect(write_effect(folder, {"effect.yaml": yaml}))


@pytest.fixture(scope="module")
def probe(tmp_path_factory: pytest.TempPathFactory) -> Effect:
    return _probe(tmp_path_factory.mktemp("iris_probe"))


def _view(effect: Effect, ctx: Any, view: str, size: int = SIZE, **values: Value) -> np.ndarray:
    img = render_effect(effect, {**values, "debugView": VIEWS[view]}, (size, size), ctx=ctx).image
    return np.asarray(img[..., :3], dtype=np.float64)


def _norm(v: np.ndarray) -> np.ndarray:
    return np.asarray(v / np.linalg.norm(v, axis=-1, keepdims=True))


def trace(effect: Effect, size: int = SIZE, threshold: float = 0.805, eta: float = 0.727, dome: float = 0.06,
          delta: float = 0.01) -> dict[str, np.ndarray]:  # fmt: skip
    """float64 eye tracer, default gaze (eye +Y looks at the camera on +Z): per pixel, in eye space."""
    cam = OrbitCamera.from_spec(effect.spec.camera)
    inv = np.linalg.inv(cam.projection(1.0) @ cam.view())
    c = (np.arange(size) + 0.5) / size * 2 - 1
    x, y = np.meshgrid(c, c)  # row 0 at the bottom, GL order
    far = np.stack([x, y, np.ones_like(x), np.ones_like(x)], -1) @ inv.T
    ro = cam.eye()
    rd = _norm(far[..., :3] / far[..., 3:] - ro)
    b = rd @ ro
    disc = b * b - (ro @ ro - 1.0)
    hit = disc > 0
    world = ro + (-b - np.sqrt(np.clip(disc, 0, None)))[..., None] * rd
    p, d = world @ TO_EYE.T, rd @ TO_EYE.T
    n = _norm(p)
    ndi = np.sum(n * d, -1, keepdims=True)
    k = 1 - eta**2 * (1 - ndi**2)
    t_dir = eta * d - (eta * ndi + np.sqrt(np.clip(k, 0, None))) * n
    rim = np.sqrt(1 - threshold**2)
    r2 = (rim**2 + dome**2) / (2 * dome)
    centre = np.array([0.0, threshold + dome - r2, 0.0])
    bb = np.sum(t_dir * (p - centre), -1)
    cc = np.sum((p - centre) ** 2, -1) - r2**2
    q = p + (-bb - np.sqrt(np.clip(bb * bb - cc, 0, None)))[..., None] * t_dir
    s = np.clip((n[..., 1] - threshold + delta) / (2 * delta), 0, 1)
    cos_v = np.clip(-ndi[..., 0], 0, 1)
    return {"hit": hit, "p": p, "n": n, "d": d, "T": t_dir, "q": q, "rim": np.asarray(rim), "k": k[..., 0],
            "beta": s * s * (3 - 2 * s), "F": 0.025 + 0.975 * (1 - cos_v) ** 5, "world": world, "rd": rd,
            "q_world": q @ TO_EYE}  # fmt: skip


def test_traced_hit_and_refraction_match_float64_and_obey_snell(probe: Effect, gl_ctx: Any) -> None:
    eta = 1 / 1.376
    want = trace(probe, eta=eta)
    hit = want["hit"]
    assert hit.mean() > 0.3 and (want["k"][hit] > 0).all()  # eta < 1: refraction never fails on a correct eye
    got_t = _view(probe, gl_ctx, "Refracted direction", eta=eta) * 2 - 1
    # float32 positions err by ~1e-7; refraction amplifies that by 1/cos(incidence), so 1e-5 holds
    # wherever cos >= 0.2 (incidence up to 78 degrees, the iris cap and most of the sclera) and 1e-4
    # at the silhouette
    front = hit & (-np.sum(want["n"] * want["d"], -1) >= 0.2)
    err = np.abs(got_t - want["T"]).max(-1)
    assert err[front].max() <= 1e-5 and err[hit].max() <= 1e-4
    sin_i = np.linalg.norm(np.cross(want["n"], want["d"]), axis=-1)
    sin_t = np.linalg.norm(np.cross(want["n"], got_t), axis=-1)
    assert np.abs(sin_i - 1.376 * sin_t)[front].max() <= 1e-5
    iris = hit & (want["n"][..., 1] > 0.805)
    assert iris.sum() > 500
    got_q = _view(probe, gl_ctx, "Traced hit q", eta=eta) * 2 - 1
    assert np.abs(got_q - want["q"])[iris].max() <= 1e-4


@pytest.mark.parametrize("threshold", [0.75, 0.805, 0.86])
def test_iris_sphere_passes_through_the_limbus_ring(probe: Effect, gl_ctx: Any, threshold: float) -> None:
    """The iris uv follows the traced hit q on a sphere through the ring at any threshold: at the
    ring itself q is the cornea point, so the uv radius is 1 there (no jump at the limbus)."""
    want = trace(probe, threshold=threshold)
    got = _view(probe, gl_ctx, "Iris uv", irisThreshold=threshold)[..., :2]
    iris = want["hit"] & (want["n"][..., 1] > threshold)
    assert iris.sum() > 100
    expected = 0.5 + 0.5 * want["q"][..., [0, 2]] / want["rim"]
    assert np.abs(got - expected)[iris].max() <= 1e-4
    ring = iris & (want["n"][..., 1] < threshold + 0.02)
    assert ring.sum() > 8
    radius = np.linalg.norm(got[ring] * 2 - 1, axis=-1)
    on_cornea = np.linalg.norm(want["p"][ring][:, [0, 2]], axis=-1) / want["rim"]  # 1 exactly at the ring
    assert np.abs(radius - on_cornea).max() <= 0.02 and radius.max() <= 1.0


def test_fresnel_and_limbus_blend(probe: Effect, gl_ctx: Any) -> None:
    want = trace(probe)
    hit = want["hit"]
    fresnel = _view(probe, gl_ctx, "Fresnel")[..., 0]
    front = hit & (-np.sum(want["n"] * want["d"], -1) >= 0.4)  # (1 - cos)^5 amplifies float error at grazing
    assert np.abs(fresnel - want["F"])[front].max() <= 1e-5 and np.abs(fresnel - want["F"])[hit].max() <= 5e-4
    assert fresnel[SIZE // 2, SIZE // 2] == pytest.approx(0.025, abs=1e-4)  # F0 at normal incidence
    beta = _view(probe, gl_ctx, "Limbus blend")[..., 0]
    assert np.abs(beta - want["beta"])[hit].max() <= 1e-4
    assert {0.0, 1.0} <= set(np.unique(beta[hit]))
    # beta(0.805) = 0.5, and along a meridian it rises smoothly: no step larger than the
    # smoothstep's slope allows between neighbouring pixels
    y_n = want["n"][..., 1]
    on_ring = hit & (np.abs(y_n - 0.805) < 2e-3)
    assert on_ring.sum() > 4
    slope, at_ring = np.polyfit(y_n[on_ring] - 0.805, beta[on_ring], 1)
    assert at_ring == pytest.approx(0.5, abs=2e-3) and slope == pytest.approx(75.0, rel=0.05)  # 1.5 / (2 delta)
    meridian = beta[:, SIZE // 2][hit[:, SIZE // 2]]
    dy = np.abs(np.diff(y_n[:, SIZE // 2][hit[:, SIZE // 2]]))
    assert (np.abs(np.diff(meridian)) <= 1.5 * dy / 0.01 + 1e-6).all()


def test_no_light_cannot_leave_pixels_and_the_check_is_live(probe: Effect, gl_ctx: Any) -> None:
    """The talk's blue marks a failed refraction: never on a correct eye (eta < 1), but with eta
    forced to 1.376 (inverted) it appears where the gaze turns the cornea to grazing angles."""

    def blue(eta: float) -> int:
        img = _view(probe, gl_ctx, "Final", eta=eta, gaze=(50.0, 0.0))
        return int(np.all(img == [0.0, 0.0, 1.0], axis=-1).sum())

    assert blue(0.727) == 0 and blue(1 / 1.376) == 0
    assert blue(1.376) > 20


def test_specular_is_six_times_pow_4000_and_half_at_1_07_degrees(tmp_path: Path, gl_ctx: Any) -> None:
    narrow = _probe(tmp_path / "narrow", fov=8.0)  # about 2.6 pixels per degree of normal
    spot = np.array([0.6, 0.5, 5.0])
    # specularAA 0: the talk's unfiltered lobe
    got = _view(narrow, gl_ctx, "Specular", spotPosition=tuple(spot), specularAA=0.0)[..., 0]
    want = trace(narrow)
    world_n = want["n"] @ TO_EYE
    light = _norm(spot - want["world"])
    half = _norm(light - want["rd"])
    angle = np.degrees(np.arccos(np.clip(np.sum(world_n * half, -1), -1, 1)))
    iris = want["hit"] & (want["beta"] == 1.0)
    near = iris & (angle < 2.0)
    assert near.sum() > 30
    expected = 6.0 * np.cos(np.radians(angle)) ** 4000
    assert np.abs(got[near] / expected[near] - 1).max() <= 0.01
    assert 6.0 * np.cos(np.radians(1.07)) ** 4000 == pytest.approx(3.0, rel=0.01)
    ring = near & (np.abs(angle - 1.07) < 0.1)
    assert ring.sum() >= 3 and np.abs(got[ring] - 3.0).max() <= 3.0 * 0.15  # 0.1 degree moves it by 13%


def _occluder_distance(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance (in shadow-map texels, positive inside) from where the ray point -> spot
    crosses the occluder's plane to the square's boundary; and whether the crossing is between."""
    to_spot = SPOT - points
    t = np.sum((OCC_CENTRE - points) * OCC_NORMAL, -1) / np.sum(to_spot * OCC_NORMAL, -1)
    cross = points + t[..., None] * to_spot
    local = cross - OCC_CENTRE
    lx, lz = np.abs(local @ OCC_X), np.abs(local @ OCC_Z)
    inside = -np.maximum(lx - 2.0, lz - 2.0)
    depth = np.sum((cross - SPOT) * AXIS, -1)
    texel = 2 * depth * np.tan(np.radians(SPOT_ANGLE * 1.1)) / 1024
    return inside / texel, (t > 0) & (t < 1)


def test_pcf_is_sixteen_comparisons_on_a_straight_edge(tmp_path: Path, gl_ctx: Any) -> None:
    nearest = _probe(tmp_path / "nearest", filter_="nearest")
    shadow = _view(nearest, gl_ctx, "Shadow from q", pcfBilinear=False, **SHADOW_VALUES)[..., 0]
    want = trace(nearest)
    iris = want["hit"] & (want["n"][..., 1] > 0.815)
    k = shadow[iris] * 16
    assert np.abs(k - np.rint(k)).max() <= 1e-6  # every value is k/16
    partial = (k > 0.5) & (k < 15.5)
    assert partial.sum() >= 10 and len(np.unique(np.rint(k[partial]))) >= 5  # the edge shows the steps
    assert (k < 0.5).sum() > 50 and (k > 15.5).sum() > 50
    # the early-out (4 corner taps first) is a speed switch: on a straight edge it changes nothing
    exact = _view(nearest, gl_ctx, "Shadow from q", pcfBilinear=False, pcfEarlyOut=False, **SHADOW_VALUES)[..., 0]
    assert np.array_equal(exact, shadow)
    # the shipped mode: 4 LINEAR compare fetches at texel corners are those 16 comparisons exactly
    linear = _probe(tmp_path / "linear")
    fast = _view(linear, gl_ctx, "Shadow from q", **SHADOW_VALUES)[..., 0]
    assert np.array_equal(fast[iris], shadow[iris])
    # (with a NEAREST map the corner fetches are single comparisons: quarters, not sixteenths)
    quarters = _view(nearest, gl_ctx, "Shadow from q", **SHADOW_VALUES)[..., 0][iris] * 4
    assert np.abs(quarters - np.rint(quarters)).max() <= 1e-6


def test_the_shadow_edge_lies_where_q_not_p_predicts(probe: Effect, gl_ctx: Any) -> None:
    from_q = _view(probe, gl_ctx, "Shadow from q", **SHADOW_VALUES)[..., 0]
    taps16 = _view(probe, gl_ctx, "Shadow from q", pcfBilinear=False, **SHADOW_VALUES)[..., 0]
    assert np.array_equal(taps16, _view(probe, gl_ctx, "Shadow from q", pcfBilinear=False, pcfEarlyOut=False,
                                        **SHADOW_VALUES)[..., 0])  # fmt: skip
    from_p = _view(probe, gl_ctx, "Shadow from p", **SHADOW_VALUES)[..., 0]
    want = trace(probe)
    iris = want["hit"] & (want["n"][..., 1] > 0.815)
    dq, between_q = _occluder_distance(want["q_world"])
    dp, between_p = _occluder_distance(want["world"])
    assert between_q[iris].all() and between_p[iris].all()
    margin = 3.5  # PCF reaches 2 texels plus the bilinear one, and the bias
    lit_q, dark_q = iris & (dq < -margin), iris & (dq > margin)
    assert lit_q.sum() > 50 and dark_q.sum() > 50
    assert from_q[lit_q].min() >= 0.999 and from_q[dark_q].max() <= 0.001
    lit_p, dark_p = iris & (dp < -margin), iris & (dp > margin)
    assert from_p[lit_p].min() >= 0.999 and from_p[dark_p].max() <= 0.001
    # where the two predictions disagree, the traced shadow follows q
    disagree = (lit_q & dark_p) | (dark_q & lit_p)
    assert disagree.sum() > 30
    assert np.abs(from_q[disagree] - (dq[disagree] < 0)).max() <= 0.001


def test_the_baked_shadows_are_the_sixteen_comparisons(tmp_path: Path, gl_ctx: Any) -> None:
    """As shipped, the iris part's PCF at q is computed once a frame on the iris texture's grid: the
    bake holds the same 16 comparisons (k/16 with a NEAREST map, the 4 LINEAR fetches equal to the
    16 taps), and the eye, sampling it NEAREST, shows those values at q on the straight edge."""
    nearest = _probe(tmp_path / "nearest", filter_="nearest", parts=True, bake_filter="nearest")

    def bake(effect: Effect, **values: Value) -> np.ndarray:
        img = render_effect(effect, {**SHADOW_VALUES, **values}, (SIZE, SIZE), capture_pass="iris_pattern:irisPattern",
                            ctx=gl_ctx).image  # fmt: skip
        return np.asarray(img[..., 3], dtype=np.float64)  # a: the 4x4 PCF at q

    taps = bake(nearest, pcfBilinear=False)
    k = taps * 16
    assert np.abs(k - np.rint(k)).max() <= 1e-6
    partial = (k > 0.5) & (k < 15.5)
    assert partial.sum() >= 100 and len(np.unique(np.rint(k[partial]))) >= 10  # the edge crosses the grid
    linear = _probe(tmp_path / "linear", parts=True, bake_filter="nearest")
    assert np.array_equal(bake(linear), taps)  # 4 LINEAR corner fetches: those 16 NEAREST comparisons

    shadow = _view(nearest, gl_ctx, "Shadow from q", pcfBilinear=False, **SHADOW_VALUES)[..., 0]
    want = trace(nearest)
    iris = want["hit"] & (want["n"][..., 1] > 0.815)
    k = shadow[iris] * 16
    assert np.abs(k - np.rint(k)).max() <= 1e-6
    steps = (k > 0.5) & (k < 15.5)
    assert steps.sum() >= 10 and len(np.unique(np.rint(k[steps]))) >= 5
    assert (k < 0.5).sum() > 50 and (k > 15.5).sum() > 50


def test_the_baked_shadow_edge_lies_where_q_not_p_predicts(tmp_path: Path, gl_ctx: Any) -> None:
    """The shipped (baked, LINEAR) shadows keep the edge where q predicts, and the shadow from p
    where p does; the bake's bilinear step adds at most one grid texel (about a shadow-map texel)."""
    probe = _probe(tmp_path / "baked", parts=True)
    from_q = _view(probe, gl_ctx, "Shadow from q", **SHADOW_VALUES)[..., 0]
    from_p = _view(probe, gl_ctx, "Shadow from p", **SHADOW_VALUES)[..., 0]
    want = trace(probe)
    iris = want["hit"] & (want["n"][..., 1] > 0.815)
    dq, _ = _occluder_distance(want["q_world"])
    dp, _ = _occluder_distance(want["world"])
    margin = 4.5  # PCF reaches 2 texels plus the bilinear one, the bias, and the grid's texel
    lit_q, dark_q = iris & (dq < -margin), iris & (dq > margin)
    assert lit_q.sum() > 50 and dark_q.sum() > 50
    assert from_q[lit_q].min() >= 0.999 and from_q[dark_q].max() <= 0.001
    lit_p, dark_p = iris & (dp < -margin), iris & (dp > margin)
    assert from_p[lit_p].min() >= 0.999 and from_p[dark_p].max() <= 0.001
    disagree = (lit_q & dark_p) | (dark_q & lit_p)
    assert disagree.sum() > 30
    assert np.abs(from_q[disagree] - (dq[disagree] < 0)).max() <= 0.001
    # and it is the per-pixel PCF, resampled: a staircase of sixteenths (one row of four comparisons
    # flips per texel crossed), so within a step of four sixteenths, and close on average
    direct = _view(_probe(tmp_path / "direct"), gl_ctx, "Shadow from q", **SHADOW_VALUES)[..., 0]
    err = np.abs(from_q - direct)[iris]
    assert err.max() <= 4 / 16 + 1e-3 and err.mean() <= 0.01


def test_iris_pattern_has_no_seam_at_angle_zero(probe: Effect, gl_ctx: Any) -> None:
    """Straight on, the pattern's angle wraps on the horizontal line left of the pupil. Coarse
    fibres make neighbouring rows nearly equal everywhere, so a seam would stand out there."""
    size = 192
    albedo = _view(probe, gl_ctx, "Iris albedo", size=size, fibreDetail=8.0, limbalDarkening=0.0)
    want = trace(probe, size=size)
    r = np.linalg.norm(want["q"][..., [0, 2]], axis=-1) / want["rim"]
    band = want["hit"] & (want["n"][..., 1] > 0.815) & (r > 0.45) & (r < 0.9)
    mid = size // 2  # rows mid-1 and mid straddle y = 0
    cols = np.arange(size)
    left = band[mid] & band[mid - 1] & (cols < mid)
    right = band[mid] & band[mid - 1] & (cols >= mid)
    step = np.abs(albedo[mid] - albedo[mid - 1]).sum(-1)
    assert left.sum() > 10 and right.sum() > 10
    assert step[left].mean() <= 2.0 * step[right].mean() + 1e-3
    # and the pattern is not flat: a row step elsewhere across the iris is comparable
    assert step[right].mean() > 0


def test_hdr_highlight_survives_to_the_tone_map(gl_ctx: Any) -> None:
    """The eye writes RGBA16F (the HDR target after the last pass, the lashes): the x6 highlight
    stays above 1 until the tone map, which is
    ACES (Narkowicz) then sRGB, per channel."""
    eye = load_effect(IRIS)
    size = (128, 128)
    hdr = render_effect(eye, {}, size, capture_pass="lashes:hdr", ctx=gl_ctx).image[..., :3].astype(np.float64)
    out = render_effect(eye, {}, size, ctx=gl_ctx).image[..., :3].astype(np.float64) / 255.0
    assert np.isfinite(hdr).all() and hdr.max() > 2.0
    x = np.maximum(hdr, 0)
    aces = np.clip(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0, 1)
    srgb = np.where(aces <= 0.0031308, aces * 12.92, 1.055 * aces ** (1 / 2.4) - 0.055)
    assert np.abs(out - srgb).max() <= 1.5 / 255


def _whole_ball(folder: Path) -> Effect:
    """The shipped eye with the ball in one pass (EYE_PART 0): every term per pixel, no bake."""
    import shutil

    shutil.copytree(IRIS, folder)
    text = (folder / "effect.yaml").read_text()
    text = text[: text.index("  - name: sclera\n")] + text[text.index("  - name: eye\n") :]
    parts = "defines: {EYE_PART: 2, SHADOW_BAKE: 1, ENV_LOD: 1}"
    assert parts in text
    (folder / "effect.yaml").write_text(text.replace(parts, "defines: {EYE_PART: 0}"))
    return load_effect(folder)


@pytest.mark.parametrize(("gaze", "distance"), [((0.0, 0.0), 4.6), ((55.0, -20.0), 4.6), ((20.0, 10.0), 2.4)])
def test_the_parts_draw_the_whole_ball(tmp_path: Path, gl_ctx: Any, gaze: tuple[float, float],
                                       distance: float) -> None:  # fmt: skip
    """The shipped eye draws the ball in two parts split at the limbus (sclera: no refraction; iris:
    no veins, shadows baked), each rasterizing only its part: the traced hit is the one-pass eye's
    at every pixel (none missing, also with the gaze turned far, the limbus near the silhouette,
    and full screen), and so is the image, but for the baked shadows' interpolation and the
    reflection's per-vertex mip level (its silhouette pixels)."""
    import dataclasses

    def framed(effect: Effect) -> Effect:  # 2.4: the benchmark's full-screen eye
        camera = dataclasses.replace(effect.spec.camera, distance=distance)
        effect.spec = dataclasses.replace(effect.spec, camera=camera)
        return effect

    whole = framed(_whole_ball(tmp_path / "iris"))
    size = (160, 128)

    def hdr(effect: Effect, view: int) -> np.ndarray:
        values: dict[str, Value] = {"gaze": gaze, "showFace": False, "debugView": view}
        img = render_effect(effect, values, size, capture_pass="eye:hdr", ctx=gl_ctx).image[..., :3]
        return np.asarray(img, dtype=np.float64)

    parts_q, one_q = hdr(framed(load_effect(IRIS)), 5), hdr(whole, 5)
    assert (one_q.max(-1) > 0).mean() > 0.3
    assert np.abs(parts_q - one_q).max() <= 1e-6
    parts, one = hdr(framed(load_effect(IRIS)), 0), hdr(whole, 0)
    err = np.abs(parts - one).max(-1) / one.max()
    assert err.mean() <= 2e-4 and np.quantile(err, 0.99) <= 1e-3

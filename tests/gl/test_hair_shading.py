"""Hair shading functions of effects/hair on the GPU against numpy (TECHNIQUES §8 oracles).

Kajiya-Kay from common/light.glsl: diffuse Kd sqrt(1 - (T.L)^2), and specular exactly Ks on the
reflection cone (T.V = -T.L). Opacity shadow maps from common/osm.glsl: a stack of j quads of
alpha a puts a * (quads nearer than the boundary) in each slice, Omega = j a behind them all,
and the lookup interpolates linearly between slices.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer
from tests.helpers import REPO, write_effect

pytestmark = pytest.mark.gl

HAIR = REPO / "effects" / "hair"


def _with_common(folder: Path) -> Path:
    shutil.copytree(HAIR / "common", folder / "common")
    return folder


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_kajiya_kay_matches_numpy_and_peaks_at_ks_on_the_reflection_cone(gl_ctx: Any, tmp_path: Path) -> None:
    n = 32
    rng = np.random.default_rng(5)
    t = _unit(rng.normal(size=(n, n, 3)))
    light = _unit(rng.normal(size=(n, n, 3)))
    view = _unit(rng.normal(size=(n, n, 3)))
    # Left half: V on the reflection cone of L about T (mirror L's component along T, spin about T).
    tl = np.sum(t * light, -1, keepdims=True)
    perp = light - tl * t
    angle = rng.uniform(0, 2 * np.pi, size=(n, n, 1))
    spun = perp * np.cos(angle) + np.cross(t, perp) * np.sin(angle)
    view[:, : n // 2] = (spun - tl * t)[:, : n // 2]
    folder = _with_common(tmp_path / "kk")
    for name, arr in (("t", t), ("l", light), ("v", view)):
        np.save(folder / f"{name}.npy", np.concatenate([arr, np.ones((n, n, 1))], -1).astype(np.float32))
    write_effect(folder, {
        "effect.yaml": f"""
            resources:
              T: {{file: t.npy, format: rgba32f, filter: nearest}}
              L: {{file: l.npy, format: rgba32f, filter: nearest}}
              V: {{file: v.npy, format: rgba32f, filter: nearest}}
              out: {{format: rg32f, size: {n}, filter: nearest}}
            output: out
            passes:
              - name: kk
                fragment: kk.frag
                reads: {{tT: T, tL: L, tV: V}}
                writes: [out]
            """,
        "kk.frag": """
            #include "common/light.glsl"
            uniform sampler2D tT;
            uniform sampler2D tL;
            uniform sampler2D tV;
            out vec4 fragColor;
            void main() {
                ivec2 p = ivec2(gl_FragCoord.xy);
                vec3 T = texelFetch(tT, p, 0).xyz, L = texelFetch(tL, p, 0).xyz, V = texelFetch(tV, p, 0).xyz;
                fragColor = vec4(kajiyaKay(T, L, V, 0.7, 0.45, 37.0), 0.0, 1.0);
            }
            """,
    })  # fmt: skip
    r = Renderer(gl_ctx, load_effect(folder), (n, n))
    try:
        got = np.asarray(r.render({}, capture=("kk",)).captures["kk"], np.float64)
    finally:
        r.release()
    tl, tv = np.sum(t * light, -1), np.sum(t * view, -1)
    sl, sv = np.sqrt(np.clip(1 - tl**2, 0, None)), np.sqrt(np.clip(1 - tv**2, 0, None))
    assert np.abs(got[..., 0] - 0.7 * sl).max() < 1e-5
    spec = 0.45 * np.maximum(0, sl * sv - tl * tv) ** 37.0
    assert np.abs(got[..., 1] - spec).max() < 1e-4
    assert np.abs(got[:, : n // 2, 1] - 0.45).max() < 1e-4  # Ks exactly on the cone
    off = got[:, n // 2 :, 1]
    assert off.max() <= 0.45 + 1e-4 and np.median(off) < 0.1  # never above Ks, mostly far below off it


def test_opacity_shadow_map_slices_hold_j_times_alpha(gl_ctx: Any, tmp_path: Path) -> None:
    alpha, depths = 0.15, [0.1, 0.27, 0.5, 0.61, 0.9]
    folder = _with_common(tmp_path / "osm")
    passes = "".join(
        f"""
              - name: quad{i}
                fragment: quad.frag
                defines: {{QUAD_DEPTH: {d}}}
                writes: [o0, o1, o2, o3]
                blend: add
                clear: {"{color: [0, 0, 0, 0]}" if i == 0 else "false"}"""
        for i, d in enumerate(depths)
    )
    write_effect(folder, {
        "effect.yaml": f"""
            resources:
              o0: {{format: rgba32f, size: 8, filter: nearest}}
              o1: {{format: rgba32f, size: 8, filter: nearest}}
              o2: {{format: rgba32f, size: 8, filter: nearest}}
              o3: {{format: rgba32f, size: 8, filter: nearest}}
              omega: {{format: r32f, size: [200, 1], filter: nearest}}
            output: omega
            passes:{passes}
              - name: read
                fragment: read.frag
                reads: {{o0: o0, o1: o1, o2: o2, o3: o3}}
                writes: [omega]
            """,
        "quad.frag": f"""
            #include "common/osm.glsl"
            layout(location = 0) out vec4 s0;
            layout(location = 1) out vec4 s1;
            layout(location = 2) out vec4 s2;
            layout(location = 3) out vec4 s3;
            void main() {{ sliceContributions(float(QUAD_DEPTH), {alpha}, s0, s1, s2, s3); }}
            """,
        "read.frag": """
            #include "common/osm.glsl"
            uniform sampler2D o0;
            uniform sampler2D o1;
            uniform sampler2D o2;
            uniform sampler2D o3;
            out vec4 fragColor;
            void main() {  // light along +z: light depth z maps to world z = range - 2 range z
                float z = gl_FragCoord.x / 200.0;
                vec3 world = vec3(0.0, 0.0, shadowRange - 2.0 * shadowRange * z);
                fragColor = vec4(opacityAt(o0, o1, o2, o3, world, vec3(0.0, 0.0, 1.0)));
            }
            """,
    })  # fmt: skip
    r = Renderer(gl_ctx, load_effect(folder), (8, 8), keep=tuple(f"quad{i}" for i in range(len(depths))))
    try:
        res = r.render({}, capture=("read",))
        slices = np.concatenate([r.read(f"o{k}")[0, 0] for k in range(4)]).astype(np.float64)
        omega = np.asarray(res.captures["read"], np.float64)[0, :, 0]
    finally:
        r.release()
    bounds = (np.arange(16) + 1) / 16
    expected = alpha * (np.asarray(depths)[None, :] <= bounds[:, None]).sum(1)
    assert np.abs(slices - expected).max() < 1e-6
    assert slices[-1] == pytest.approx(len(depths) * alpha, abs=1e-6)  # Omega = j a behind the stack
    z = (np.arange(200) + 0.5) / 200
    ref = np.interp(z, np.concatenate([[0.0], bounds]), np.concatenate([[0.0], expected]))
    assert np.abs(omega - ref).max() < 1e-5


@pytest.mark.parametrize("theta_d", [0.0, 0.35])
def test_each_marschner_m_lobe_sampled_from_its_table_integrates_to_one(
    gl_ctx: Any, tmp_path: Path, theta_d: float
) -> None:
    width = 4096
    folder = tmp_path / "m"
    write_effect(folder, {
        "effect.yaml": f"""
            resources:
              mTable: {{generator: marschner_m, format: rgba32f, args: {{size: 256, alpha_r: -7.5, beta_r: 7.5}}}}
              lobes: {{format: rgba32f, size: [{width}, 1], filter: nearest}}
            output: lobes
            passes:
              - name: sample
                fragment: sample.frag
                reads: {{mTable: mTable}}
                writes: [lobes]
            """,
        "sample.frag": f"""
            uniform sampler2D mTable;
            out vec4 fragColor;
            void main() {{  // theta_h across the valid range, theta_d fixed
                float d = {theta_d};
                float th = -1.5707963 + d + (gl_FragCoord.x / {width}.0) * (3.1415927 - 2.0 * d);
                vec2 s = vec2(sin(th - d), sin(th + d));
                fragColor = texture(mTable, s * 0.5 + 0.5);
            }}
            """,
    })  # fmt: skip
    r = Renderer(gl_ctx, load_effect(folder), (8, 8))
    try:
        m = np.asarray(r.render({}, capture=("sample",)).captures["sample"], np.float64)[0]
    finally:
        r.release()
    th = -np.pi / 2 + theta_d + (np.arange(width) + 0.5) / width * (np.pi - 2 * theta_d)
    for k, name in enumerate(("R", "TT", "TRT")):
        assert np.trapezoid(m[:, k], th) == pytest.approx(1.0, abs=1e-3), name
    mid = np.abs(th) < 1.0  # a = cos theta_d (away from the poles, where sin is too flat to resolve)
    assert np.abs(m[mid, 3] - np.cos(theta_d)).max() < 2e-3

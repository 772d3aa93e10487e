"""Machine anchors: what this GL does per pixel on three reference passes, measured beside the effects.

An effect's Mpixel/s means little alone on a software rasterizer whose speed moves with the
machine's load; beside it, in the same run, stand three full-screen passes that bound what any
effect can reach on this machine:

- fill: a trivial pass that writes one uniform colour (the fill rate),
- blinn_phong: six point lights, Blinn-Phong, per pixel (the shading rate a lit surface is
  compared with),
- march: a bare 16-step march of dependent fetches from an R8 3D texture (the 256x256x16
  distance volume of the displacement effect): the floor any 16-step tracer stands on.

Each anchor is an ordinary fxlab effect (written into a temporary folder), timed through
`fxlab.runtime.bench.bench_effect` exactly like the effects it stands beside.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fxlab.effects import Effect, load_effect
from fxlab.runtime.bench import bench_effect

FILL_FRAG = """
out vec4 fragColor;
uniform vec4 colour = vec4(0.25, 0.5, 0.75, 1.0);
void main() { fragColor = colour; }
"""

LIGHTS = np.array([[-1.5, -1.0, 1.0], [1.5, -1.0, 1.2], [0.0, 1.5, 0.8],
                   [-0.8, 0.6, 2.0], [0.9, 0.7, 1.6], [0.0, -0.2, 3.0]])  # fmt: skip
LIGHT_COLOURS = np.array([[1.20, 0.80, 0.40], [0.40, 1.00, 1.20], [0.80, 0.80, 0.80],
                          [0.60, 0.20, 0.80], [0.20, 0.80, 0.40], [0.80, 0.60, 0.60]])  # fmt: skip
ALBEDO = (0.8, 0.7, 0.6)
SHININESS = 32.0


def _vec3s(rows: np.ndarray) -> str:
    return ", ".join(f"vec3({a:.2f}, {b:.2f}, {c:.2f})" for a, b, c in rows)


BLINN_PHONG_FRAG = f"""
in vec2 v_uv;
out vec4 fragColor;
const vec3 LIGHT_POS[6] = vec3[6]({_vec3s(LIGHTS)});
const vec3 LIGHT_COLOUR[6] = vec3[6]({_vec3s(LIGHT_COLOURS)});
uniform vec3 albedo = vec3{ALBEDO};
uniform float shininess = {SHININESS:.1f};
void main() {{
    vec2 q = v_uv * 2.0 - 1.0;
    vec3 p = vec3(q, 0.0);
    vec3 n = normalize(vec3(0.5 * q, 1.0));
    vec3 v = normalize(vec3(0.0, 0.0, 3.0) - p);
    vec3 c = vec3(0.0);
    for (int i = 0; i < 6; ++i) {{
        vec3 d = LIGHT_POS[i] - p;
        vec3 l = normalize(d);
        vec3 h = normalize(l + v);
        float falloff = 1.0 / (1.0 + dot(d, d));
        c += LIGHT_COLOUR[i] * falloff * (albedo * max(dot(n, l), 0.0) + pow(max(dot(n, h), 0.0), shininess));
    }}
    fragColor = vec4(c, 1.0);
}}
"""

MARCH_FRAG = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler3D vol;
void main() {
    vec3 offset = normalize(vec3(0.3, 0.2, -1.0)) * vec3(16.0 / 256.0, 16.0 / 256.0, 1.0);
    vec3 tc = vec3(v_uv * 6.0, 1.0);
    for (int i = 0; i < 16; ++i) tc += texture(vol, tc).r * offset;
    fragColor = vec4(fract(tc.xy), tc.z, 1.0);
}
"""

_EFFECTS = {
    "fill": ("trivial full-screen pass (one uniform colour)", FILL_FRAG, ""),
    "blinn_phong": ("six-light Blinn-Phong full-screen pass", BLINN_PHONG_FRAG, ""),
    "march": ("bare 16-step R8 3D-texture march (full-screen)", MARCH_FRAG, """
resources:
  vol: {kind: 3d, format: r8, wrap: repeat, generator: distmap,
        args: {height: {generator: bricks, args: {size: 256}}, depth: 16}}
"""),
}  # fmt: skip
ANCHORS = tuple(_EFFECTS)


@dataclass(frozen=True)
class AnchorFigure:
    name: str
    description: str
    size: tuple[int, int]
    ms: float  # median finished frame
    mpixel_s: float  # output pixels per second over that time

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "description": self.description, "size": list(self.size), "ms": self.ms,
                "mpixel_s": self.mpixel_s}  # fmt: skip


def write_anchor(name: str, folder: Path) -> Path:
    """Write the anchor effect `name` into `folder` (made if missing) and return the folder."""
    _, frag, resources = _EFFECTS[name]
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "anchor.frag").write_text(frag, encoding="utf-8")
    reads = "reads: {vol: vol}, " if resources else ""
    passes = f"passes:\n  - {{name: {name}, fragment: anchor.frag, {reads}writes: [output]}}\n"
    (folder / "effect.yaml").write_text(f"name: anchor_{name}\n{resources}{passes}", encoding="utf-8")
    return folder


def with_anchor(name: str, use: Callable[[Effect], Any]) -> Any:
    """Load the anchor effect `name` from a temporary folder and hand it to `use`."""
    with tempfile.TemporaryDirectory(prefix="fxlab-anchor-") as tmp:
        return use(load_effect(write_anchor(name, Path(tmp))))


def measure_anchors(ctx: Any, size: tuple[int, int], frames: int = 5,
                    names: tuple[str, ...] = ANCHORS) -> list[AnchorFigure]:  # fmt: skip
    """Each anchor's median frame at `size` (after two warm-up frames that include its JIT)."""
    out = []
    for name in names:
        report = with_anchor(name, lambda eff: bench_effect(ctx, eff, None, size, frames=frames, warmup=2))
        ms = report.frame_ms
        out.append(AnchorFigure(name, _EFFECTS[name][0], size, ms, size[0] * size[1] / (ms * 1000.0)))
    return out


def blinn_phong_reference(size: tuple[int, int]) -> np.ndarray:
    """The Blinn-Phong anchor's image computed with numpy (float RGB, GL row order), for its test."""
    w, h = size
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    q = np.stack(np.meshgrid(u * 2 - 1, v * 2 - 1), axis=-1)  # (h, w, 2)
    p = np.concatenate([q, np.zeros((h, w, 1))], axis=-1)
    n = np.concatenate([0.5 * q, np.ones((h, w, 1))], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    view = np.array([0.0, 0.0, 3.0]) - p
    view /= np.linalg.norm(view, axis=-1, keepdims=True)
    c = np.zeros((h, w, 3))
    for pos, colour in zip(np.round(LIGHTS, 2), np.round(LIGHT_COLOURS, 2), strict=True):
        d = pos - p
        lv = d / np.linalg.norm(d, axis=-1, keepdims=True)
        hv = lv + view
        hv /= np.linalg.norm(hv, axis=-1, keepdims=True)
        falloff = 1.0 / (1.0 + (d * d).sum(-1, keepdims=True))
        diffuse = np.maximum((n * lv).sum(-1, keepdims=True), 0.0) * np.array(ALBEDO)
        spec = np.maximum((n * hv).sum(-1, keepdims=True), 0.0) ** SHININESS
        c += colour * falloff * (diffuse + spec)
    return c

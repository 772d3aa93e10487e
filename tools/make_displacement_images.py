"""The pictures of docs/displacement.md, rendered headlessly from the shipped effect.

    .venv/bin/python tools/make_displacement_images.py [--size 320]

Writes docs/images/displacement-*.png: the presets (supersampled 4x), distance map against parallax at a
grazing angle (with a magnified crop), the debug views, and the height fields with the
normal and colour maps made from them.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image

from fxlab.effects import load_effect
from fxlab.imageio import save_png
from fxlab.params.spec import Value
from fxlab.presets.model import load_preset
from fxlab.runtime.executor import Renderer
from fxlab.runtime.render import render_effect, shared_context
from fxlab.scene.textures import generate_texture

REPO_ROOT = Path(__file__).resolve().parent.parent

OUT = REPO_ROOT / "docs" / "images"
PRESETS = REPO_ROOT / "presets" / "displacement"


PNG_BUDGET = 300_000  # bytes: the repository keeps its pictures small


def _within_budget(path: Path) -> None:
    """A picture over the budget is stored with 256 dithered colours (the supersampled noise of a
    textured look does not compress losslessly)."""
    if path.stat().st_size > PNG_BUDGET:
        Image.open(path).convert("RGB").quantize(256, dither=Image.Dither.FLOYDSTEINBERG).save(path, optimize=True)


def _row(images: list[np.ndarray], gap: int = 4) -> np.ndarray:
    h = max(i.shape[0] for i in images)
    pad = np.full((h, gap, images[0].shape[2]), 255, np.uint8)
    parts: list[np.ndarray] = []
    for k, img in enumerate(images):
        parts += ([pad] if k else []) + [img]
    return np.concatenate(parts, axis=1)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=int, default=320)
    n = ap.parse_args(argv).size
    effect = load_effect(REPO_ROOT / "effects" / "displacement")
    renderer = Renderer(shared_context(), effect, (n, n))

    def shot(values: dict[str, Value]) -> np.ndarray:
        renderer.render(values)
        return np.asarray(renderer.output_image()[..., :3])

    def preset(name: str) -> dict[str, Value]:
        p, _ = load_preset(PRESETS / f"{name}.yaml", effect.params, "displacement")
        return dict(p.values)

    def antialiased(values: dict[str, Value]) -> np.ndarray:
        """The look as `--ss 4` shows it; the method comparisons below stay 1x to show their stepping."""
        image = render_effect(effect, values, size=(n, n), ctx=shared_context(), ss=4).image
        return np.asarray(image[..., :3])

    names = ["bricks", "rivets", "rock", "grazing", "parallax-compare", "floor-and-wall"]
    shots = [antialiased(preset(p)) for p in names]
    gap = np.full((4, 3 * n + 8, 3), 255, np.uint8)
    save_png(OUT / "displacement-presets.png", np.concatenate([_row(shots[3:]), gap, _row(shots[:3])], axis=0))
    _within_budget(OUT / "displacement-presets.png")
    grazing, parallax = shot(preset("grazing")), shot(preset("parallax-compare"))
    brute = shot({**preset("grazing"), "method": 3})
    normal = shot({**preset("grazing"), "method": 2})
    save_png(OUT / "displacement-grazing.png", _row([grazing, parallax, normal, brute]))
    # A magnified strip of the far bricks (GL rows run bottom-up: the far floor is high up).
    y0, y1, x0, x1 = int(n * 0.45), int(n * 0.62), int(n * 0.3), int(n * 0.7)

    def crop(img: np.ndarray) -> np.ndarray:
        return np.repeat(np.repeat(img[y0:y1, x0:x1], 3, axis=0), 3, axis=1)

    save_png(OUT / "displacement-grazing-zoom.png", _row([crop(grazing), crop(parallax)]))
    debug = {**preset("grazing"), "iterations": 16}
    save_png(OUT / "displacement-debug.png", _row([shot({**debug, "debugView": v}) for v in (1, 2, 3)]))
    fields = []
    for name in ("bricks", "rivets", "rock"):
        h = generate_texture(name, {"size": 192})[..., 0]
        c = generate_texture(name, {"size": 192, "output": "color"})
        nm = generate_texture("normal_from_height", {"height": {"generator": name, "args": {"size": 192}},
                                                     "depth": 0.06})  # fmt: skip
        fields.append(np.concatenate([np.repeat(h[..., None], 3, -1), c, nm[..., :3]], axis=1))
    gap = np.full((4, fields[0].shape[1], 3), 1.0, np.float32)
    save_png(OUT / "displacement-fields.png", np.concatenate([fields[2], gap, fields[1], gap, fields[0]], axis=0))
    vol = renderer.read("distFields")[:16, ..., 0]  # layer 0 (bricks) of the uint8 R8 volumes [d][h][w]
    slices = [np.repeat(vol[z, :128, :128, None], 3, -1) for z in (3, 6, 9, 12, 15)]
    save_png(OUT / "displacement-slices.png", _row([np.clip(s.astype(np.int32) * 4, 0, 255).astype(np.uint8)
                                                    for s in slices]))  # fmt: skip
    renderer.release()
    for p in sorted(Path(OUT).glob("displacement-*.png")):
        print(f"wrote {p.relative_to(REPO_ROOT)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

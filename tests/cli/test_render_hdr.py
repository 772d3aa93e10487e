"""`fxlab render` of a float output: the PNG through the view transform, the linear image as EXR/.npy."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fxlab import imageio
from fxlab.cli import main
from tests.helpers import run_fxlab, write_effect

pytestmark = pytest.mark.gl

LEVEL = (3.0, 0.75, 0.05)


def _hdr_effect(root: Path) -> Path:
    return write_effect(root / "hdr_out", {
        "effect.yaml": """
            name: hdr_out
            resources:
              output: {format: rgba32f}
            passes:
              - name: fill
                fragment: fill.frag
                writes: [output]
            """,
        "fill.frag": """
            out vec4 fragColor;
            uniform vec3 level = vec3(3.0, 0.75, 0.05);  // @range(0, 8)
            void main() { fragColor = vec4(level, 1.0); }
            """,
    })


def _srgb(v: float) -> float:
    v = min(max(v, 0.0), 1.0)
    return 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055


def test_the_png_of_a_known_hdr_value_is_the_view_transform_formula(tmp_path: Path) -> None:
    effect = _hdr_effect(tmp_path)
    aces = [(x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14) for x in (v * 2 ** -1.5 for v in LEVEL)]
    cases = {
        "plain.png": ([], [_srgb(v) for v in LEVEL]),  # a float output is always shown as a picture
        "aces.png": (["--tonemap", "aces", "--exposure", "-1.5"], [_srgb(min(a, 1.0)) for a in aces]),
        "reinhard.png": (["--tonemap", "reinhard"], [_srgb(v / (1 + v)) for v in LEVEL]),
    }
    for name, (options, want) in cases.items():
        out = tmp_path / name
        assert main(["render", str(effect), "--size", "16x16", "--out", str(out), *options]) == 0
        pixel = np.asarray(Image.open(out).convert("RGB"))[8, 8].tolist()
        assert pixel == [round(255 * w) for w in want], (name, pixel)
    assert main(["render", str(effect), "--size", "16x16", "--out", str(tmp_path / "fc.png"), "--false-colour"]) == 0
    assert np.asarray(Image.open(tmp_path / "fc.png").convert("RGB"))[8, 8].tolist() == [255, 0, 0]  # 3.0 clips
    r = run_fxlab("render", str(effect), "--size", "16x16", "--tonemap", "agx", cwd=tmp_path)
    assert r.returncode == 2 and "invalid choice" in r.stderr


def test_the_linear_image_goes_out_as_exr_and_npy_unmapped(tmp_path: Path) -> None:
    effect = _hdr_effect(tmp_path)
    for name in ("linear.exr", "linear.npy"):
        out = tmp_path / name
        assert main(["render", str(effect), "--size", "24x16", "--out", str(out), "--exposure", "3"]) == 0
        data = imageio.load_exr(out) if name.endswith(".exr") else np.load(out)
        assert data.shape == (16, 24, 4) and data.dtype == np.float32
        assert data[..., :3].reshape(-1, 3)[0].tolist() == pytest.approx(LEVEL, abs=1e-7)  # exposure is a view


def test_save_exr_keeps_rows_in_gl_order_and_channels(tmp_path: Path) -> None:
    ramp = np.zeros((3, 2, 4), np.float32)
    ramp[..., 0] = np.arange(3)[:, None] * 10.0  # row 0 (GL bottom) is 0
    ramp[..., 3] = 1.0
    out = imageio.save_exr(tmp_path / "ramp.exr", ramp)
    back = imageio.load_exr(out)
    assert np.array_equal(back, ramp)
    grey = imageio.load_exr(imageio.save_exr(tmp_path / "grey.exr", ramp[..., :1]))
    assert grey.shape == (3, 2, 1) and np.array_equal(grey[..., 0], ramp[..., 0])

"""Turntables as animated WebP (#23) besides APNG: lossless, so the frames read back with Pillow
are the 8-bit images of the sweep, frame for frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.helpers import run_fxlab

pytestmark = pytest.mark.gl


def _frames(path: Path) -> list[np.ndarray]:
    with Image.open(path) as anim:
        out = []
        for k in range(anim.n_frames):
            anim.seek(k)
            out.append(np.asarray(anim.convert("RGBA")))
        return out


def test_both_formats_hold_the_rendered_frames(tmp_path: Path) -> None:
    out = tmp_path / "sw"
    res = run_fxlab("sweep", "lookdev", "--vary", "rimPower=1,8", "--turntable", "4", "--turntable-format", "both",
                    "--size", "32x32", "--out", str(out))  # fmt: skip
    assert res.returncode == 0, res.stderr
    images = [np.asarray(Image.open(p).convert("RGBA")) for p in sorted((out / "images").glob("*.png"))]
    assert len(images) == 8
    for row in range(2):
        webp, apng = out / "turntables" / f"{row:03d}.webp", out / "turntables" / f"{row:03d}.png"
        with Image.open(webp) as anim:
            assert anim.format == "WEBP" and anim.is_animated and anim.info.get("loop") == 0
        frames = _frames(webp)
        assert len(frames) == 4
        for k, frame in enumerate(frames):
            assert np.array_equal(frame, images[row * 4 + k]), (row, k)
            assert np.array_equal(frame, _frames(apng)[k])
    assert not np.array_equal(_frames(out / "turntables" / "000.webp")[0], _frames(out / "turntables" / "000.webp")[1])


def test_webp_alone_writes_no_png(tmp_path: Path) -> None:
    out = tmp_path / "sw"
    res = run_fxlab("sweep", "lookdev", "--turntable", "3", "--turntable-format", "webp", "--size", "16x16",
                    "--out", str(out))  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in (out / "turntables").iterdir()) == ["000.webp"]
    assert len(_frames(out / "turntables" / "000.webp")) == 3

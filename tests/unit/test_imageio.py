"""PNG files: GL row order at the boundary, atomic writes with the usual file mode."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from fxlab import imageio


def test_png_round_trip_flips_rows_once(tmp_path: Path) -> None:
    img = np.zeros((4, 3, 4), dtype=np.uint8)
    img[0, 0] = (255, 0, 0, 255)  # GL row 0 is the bottom row of the file
    img[..., 3] = 255
    path = imageio.save_png(tmp_path / "x.png", img)
    back = imageio.load_image(path)
    np.testing.assert_array_equal(imageio.to_uint8(back), img)
    from PIL import Image

    top_down = np.asarray(Image.open(path))
    assert tuple(top_down[-1, 0]) == (255, 0, 0, 255)


def test_png_is_written_with_the_umask_mode_and_no_temp_left(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        path = imageio.save_png(tmp_path / "out" / "x.png", np.full((2, 2, 3), 0.5, dtype=np.float32))
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == 0o644
    assert [p.name for p in path.parent.iterdir()] == ["x.png"]

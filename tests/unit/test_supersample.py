"""Supersampling's block average: linear light for 8-bit display images, plain for float."""

from __future__ import annotations

import numpy as np
import pytest

from fxlab.runtime.supersample import SupersampleError, downsample, supersampled_size


def test_an_8_bit_edge_is_averaged_in_linear_light() -> None:
    image = np.zeros((4, 4, 4), np.uint8)
    image[:, :, 3] = 255
    image[0::2, 0::2, :3] = 255  # one white sample in each 2x2 block
    out = downsample(image, 2)
    assert out.shape == (2, 2, 4) and out.dtype == np.uint8
    # a quarter of the light: sRGB(0.25) = 137, not the 64 a mean of codes would give
    assert np.all(out[..., :3] == 137) and np.all(out[..., 3] == 255)
    half = np.zeros((2, 2, 3), np.uint8)
    half[0] = 255
    assert downsample(half, 2)[0, 0].tolist() == [188, 188, 188]  # sRGB(0.5)


def test_float_images_and_layers_are_averaged_as_they_are() -> None:
    data = np.arange(2 * 4 * 8 * 1, dtype=np.float32).reshape(2, 4, 8, 1)  # two layers
    out = downsample(data, 4)
    assert out.shape == (2, 1, 2, 1) and out.dtype == np.float32
    assert out[0, 0, 0, 0] == pytest.approx(data[0, :, :4].mean())
    assert downsample(data, 1) is data


def test_sizes_and_factors_are_checked() -> None:
    assert supersampled_size((320, 180), 4) == (1280, 720)
    with pytest.raises(SupersampleError, match="one of 1, 2, 4"):
        supersampled_size((64, 64), 3)
    with pytest.raises(SupersampleError, match="over the 8192 pixel limit"):
        supersampled_size((4096, 64), 4)
    with pytest.raises(SupersampleError, match="does not divide"):
        downsample(np.zeros((5, 4, 3), np.float32), 2)


def test_render_refuses_a_supersampled_target_over_the_limit(capsys: pytest.CaptureFixture[str]) -> None:
    from fxlab.cli import main

    assert main(["render", "lookdev", "--size", "4000x100", "--ss", "4", "--out", "never.png"]) == 2
    err = capsys.readouterr().err
    assert "16000x400 target, over the 8192 pixel limit" in err and "Traceback" not in err
    with pytest.raises(SystemExit) as exit_info:  # argparse: only 1, 2 or 4
        main(["render", "lookdev", "--ss", "3"])
    assert exit_info.value.code == 2

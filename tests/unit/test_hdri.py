"""Reading the designer's HDRI files: Radiance .hdr and EXR give the same linear picture, row 0 up."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import OpenEXR
import pytest

from fxlab.presets.model import PresetError, dump_preset, load_preset
from fxlab.scene.hdri import HdriError, environment_chain, read_equirect


def _picture() -> np.ndarray:
    img = np.full((16, 32, 3), 0.25, np.float32)
    img[2, 24] = [8.0, 4.0, 2.0]  # near the top, u = 0.77: up and to the right (+X)
    return img


def test_hdr_and_exr_read_the_same_linear_picture(tmp_path: Path) -> None:
    img = _picture()
    assert cv2.imwrite(str(tmp_path / "sky.hdr"), np.ascontiguousarray(img[..., ::-1]))  # OpenCV writes BGR
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, {"RGB": img}) as f:
        f.write(str(tmp_path / "sky.exr"))
    hdr, exr = read_equirect(tmp_path / "sky.hdr"), read_equirect(tmp_path / "sky.exr")
    np.testing.assert_allclose(exr, img)
    np.testing.assert_allclose(hdr, img, rtol=1e-2)  # RGBE keeps 8 bits of mantissa
    chain = environment_chain(tmp_path / "sky.exr", 8, intensity=2.0)
    assert [c.shape for c in chain] == [(6, n, n, 4) for n in (8, 4, 2, 1)]
    assert np.unravel_index(int(chain[0][..., 0].argmax()), chain[0].shape[:3])[0] in (0, 2)  # +X or +Y face


def test_bad_files_and_arguments_are_refused_with_the_file_named(tmp_path: Path) -> None:
    (tmp_path / "bad.exr").write_bytes(b"not an exr")
    with pytest.raises(HdriError, match="bad.exr: cannot read it as an image"):
        read_equirect(tmp_path / "bad.exr")
    with pytest.raises(HdriError, match="no such file"):
        read_equirect(tmp_path / "none.hdr")
    with pytest.raises(HdriError, match=r"\.hdr \(Radiance\) or \.exr"):
        read_equirect(tmp_path / "x.png")
    with pytest.raises(HdriError, match="power of two"):
        environment_chain(tmp_path / "none.hdr", 48)


def test_a_presets_environments_survive_a_save(tmp_path: Path) -> None:
    path = tmp_path / "look.yaml"
    path.write_text("effect: suit\nenvironments:\n  env: {file: hdri/sky.hdr, rotation: 90, intensity: 0.5}\n"
                    "  other: studio.exr\n")
    preset, _ = load_preset(path, [], "suit")
    assert dict(preset.environments) == {"env": {"file": "hdri/sky.hdr", "rotation": 90, "intensity": 0.5},
                                         "other": "studio.exr"}
    again = tmp_path / "again.yaml"
    again.write_text(dump_preset(preset, []))
    assert dict(load_preset(again, [], "suit")[0].environments) == dict(preset.environments)
    path.write_text("effect: suit\nenvironments: {env: 3}\n")
    with pytest.raises(PresetError, match="environments.env must be a file path"):
        load_preset(path, [], "suit", strict=True)

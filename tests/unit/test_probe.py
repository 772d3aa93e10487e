"""The pixel probe's mapping from the mouse to a texel of the image drawn in the viewport."""

from __future__ import annotations

from fxlab.ui.viewport import Probe, texel_under

RECT = (100.0, 50.0, 420.0, 230.0)  # a 320x180 texture drawn at 1:1


def test_corners_map_to_gl_texels_and_outside_is_none() -> None:
    assert texel_under(RECT, (100.0, 50.0), (320, 180)) == (0, 179)  # top left on screen: the last GL row
    assert texel_under(RECT, (419.9, 229.9), (320, 180)) == (319, 0)
    assert texel_under(RECT, (260.0, 140.0), (320, 180)) == (160, 89)
    assert texel_under(RECT, (99.0, 60.0), (320, 180)) is None
    assert texel_under(RECT, (200.0, 230.0), (320, 180)) is None


def test_a_scaled_image_maps_through_its_scale() -> None:
    assert texel_under(RECT, (260.0, 140.0), (1280, 720)) == (640, 359)  # ss 4: four texels per screen pixel
    assert texel_under((0, 0, 512, 512), (511.0, 0.0), (64, 64)) == (63, 63)


def test_the_probe_says_where_and_what() -> None:
    assert Probe("hdr", 3, 4, None, (1.5, 0.25, 0.0, 1.0)).text() == "hdr [3, 4] = (1.5, 0.25, 0, 1)"
    assert Probe("env", 0, 0, 2, (8.0,)).text() == "env [0, 0] layer 2 = (8)"

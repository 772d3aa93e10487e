"""What the window puts on screen, checked headlessly on the real EGL context: UI geometry with
scissor clips, and resource previews (cube faces, 3d slices, depth, float ranges, NaN)."""

from __future__ import annotations

import struct
from typing import Any

import numpy as np
import pytest

from fxlab.gl.present import DrawCommand, DrawList, PreviewSettings, ResourcePreview, UiDrawer, value_range
from fxlab.gl.textures import create_texture

pytestmark = [pytest.mark.ui, pytest.mark.gl]


def _quad(x0: float, y0: float, x1: float, y1: float, rgba: tuple[int, int, int, int]) -> tuple[bytes, bytes]:
    verts = b"".join(struct.pack("4f4B", x, y, 0.5, 0.5, *rgba) for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)))
    return verts, struct.pack("6I", 0, 1, 2, 0, 2, 3)


def _target(ctx: Any, w: int, h: int) -> tuple[Any, Any]:
    tex = ctx.texture((w, h), 4)
    return tex, ctx.framebuffer(color_attachments=[tex])


def _read(tex: Any) -> np.ndarray:
    w, h = tex.size
    return np.frombuffer(tex.read(), np.uint8).reshape(h, w, 4)[::-1]  # row 0 = top, as on screen


def test_ui_geometry_lands_where_the_ui_put_it_and_clips(gl_ctx: Any) -> None:
    drawer = UiDrawer(gl_ctx)
    white = drawer.create_texture(1, 1, bytes([255, 255, 255, 255]))
    out, fbo = _target(gl_ctx, 64, 48)
    v, i = _quad(8, 4, 40, 20, (255, 0, 0, 255))  # display coordinates: y grows downwards
    v2, i2 = _quad(0, 0, 64, 48, (0, 255, 0, 255))
    lists = [DrawList(v, i, [DrawCommand(white, (0, 0, 64, 48), 6, 0)]),
             DrawList(v2, i2, [DrawCommand(white, (50, 30, 60, 40), 6, 0)])]  # clipped to a 10x10 box
    drawer.draw(lists, (0, 0), (64, 48), (64, 48), clear=(0, 0, 0, 1), framebuffer=fbo)
    img = _read(out)
    red = (img[..., 0] > 200) & (img[..., 1] < 50)
    green = img[..., 1] > 200
    ys, xs = np.nonzero(red)
    assert (ys.min(), ys.max(), xs.min(), xs.max()) == (4, 19, 8, 39)
    ys, xs = np.nonzero(green)
    assert (ys.min(), ys.max(), xs.min(), xs.max()) == (30, 39, 50, 59)
    drawer.release()


def test_a_display_scaled_to_a_larger_framebuffer(gl_ctx: Any) -> None:
    drawer = UiDrawer(gl_ctx)
    white = drawer.create_texture(1, 1, bytes([255] * 4))
    out, fbo = _target(gl_ctx, 128, 96)  # a HiDPI window: framebuffer twice the display size
    v, i = _quad(8, 4, 40, 20, (0, 0, 255, 255))
    drawer.draw([DrawList(v, i, [DrawCommand(white, (0, 0, 24, 48), 6, 0)])], (0, 0), (64, 48), (128, 96),
                clear=(0, 0, 0, 1), framebuffer=fbo)
    ys, xs = np.nonzero(_read(out)[..., 2] > 200)
    assert (ys.min(), ys.max(), xs.min(), xs.max()) == (8, 39, 16, 47)
    drawer.release()


def _pixel(preview: ResourcePreview, tex: Any, **kw: Any) -> np.ndarray:
    handle = preview.render(tex, PreviewSettings(**kw))
    w, h = handle.size
    img = np.frombuffer(handle.read(), np.uint8).reshape(h, w, 4)
    return img[h // 2, w // 2, :3].astype(int)


def test_each_cube_face_and_each_3d_slice_can_be_shown(gl_ctx: Any) -> None:
    preview = ResourcePreview(gl_ctx)
    cube = create_texture(gl_ctx, "cube", "rgba16f", (8, 8))
    faces = np.zeros((6, 8, 8, 4), np.float32)
    for f in range(6):
        faces[f] = (f / 5.0, 1.0 - f / 5.0, 0.5, 1.0)
    cube.write(faces)
    for f in range(6):
        expect = np.rint(np.array([f / 5.0, 1.0 - f / 5.0, 0.5]) * 255)
        assert np.abs(_pixel(preview, cube, face=f) - expect).max() <= 1, f
    vol = create_texture(gl_ctx, "3d", "r32f", (4, 4, 5), filter="nearest")
    vol.write(np.arange(5, dtype=np.float32).reshape(5, 1, 1, 1) * np.ones((5, 4, 4, 1), np.float32))
    for z in range(5):  # grey = slice index mapped 0..4 -> black..white
        assert _pixel(preview, vol, slice=z, lo=0.0, hi=4.0).tolist() == [round(z / 4 * 255)] * 3
    preview.release()


def test_float_ranges_depth_and_nan(gl_ctx: Any) -> None:
    preview = ResourcePreview(gl_ctx)
    hdr = create_texture(gl_ctx, "2d", "rgba32f", (4, 4), filter="nearest")
    data = np.full((4, 4, 4), 12.0, np.float32)
    data[0, 0] = (-4.0, -4.0, -4.0, 1.0)
    hdr.write(data)
    st = PreviewSettings()
    st.lo, st.hi = value_range(hdr, st)
    assert (st.lo, st.hi) == (-4.0, 12.0)
    assert _pixel(preview, hdr, lo=st.lo, hi=st.hi).tolist() == [255, 255, 255]
    assert _pixel(preview, hdr, lo=-4.0, hi=20.0).tolist() == [round(16 / 24 * 255)] * 3
    data[2, 2] = np.nan
    hdr.write(data)
    assert _pixel(preview, hdr).tolist() == [255, 0, 255]  # NaN stands out in magenta
    depth = create_texture(gl_ctx, "depth", "depth32f", (4, 4), compare="less_equal")
    depth.write(np.full((4, 4, 1), 0.75, np.float32))
    assert _pixel(preview, depth, lo=0.5, hi=1.0).tolist() == [128] * 3  # values, not comparisons
    assert depth.handle.compare_func == "<="  # the resource's own sampling is left as it was
    preview.release()


def test_a_cube_unfolds_as_a_cross_with_every_face_in_its_cell(gl_ctx: Any) -> None:
    preview = ResourcePreview(gl_ctx)
    cube = create_texture(gl_ctx, "cube", "rgba16f", (8, 8), filter="nearest")
    faces = np.zeros((6, 8, 8, 4), np.float32)
    for f in range(6):
        faces[f] = (f / 5.0, 1.0 - f / 5.0, 0.5, 1.0)
    cube.write(faces)
    st = PreviewSettings(cross=True)
    assert preview.size_for(cube, st) == (32, 24)
    st.lo, st.hi = value_range(cube, st)  # the range of all six faces
    assert (st.lo, st.hi) == (0.0, 1.0)
    img = _read(preview.render(cube, st))[..., :3].astype(int)  # row 0 = top
    cells = {(1, 0): 2, (0, 1): 1, (1, 1): 4, (2, 1): 0, (3, 1): 5, (1, 2): 3}  # (column, row) -> face
    for (cx, cy), f in cells.items():
        expect = np.rint(np.array([f / 5.0, 1.0 - f / 5.0, 0.5]) * 255)
        assert np.abs(img[cy * 8 + 1:cy * 8 + 7, cx * 8 + 1:cx * 8 + 7] - expect).max() <= 1, (cx, cy, f)
    for cx, cy in ((0, 0), (2, 0), (3, 0), (0, 2), (3, 2)):  # no face there: the panel's grey
        assert img[cy * 8 + 4, cx * 8 + 4].tolist() == [33, 33, 36]
    assert _pixel(preview, cube, face=4).tolist() == np.rint(np.array([0.8, 0.2, 0.5]) * 255).tolist()  # one face
    preview.release()


def test_the_cross_is_seamless_where_faces_meet(gl_ctx: Any) -> None:
    """A cube holding its own direction per texel: neighbouring cells agree across every fold."""
    n = 16
    preview = ResourcePreview(gl_ctx)
    cube = create_texture(gl_ctx, "cube", "rgba32f", (n, n), filter="nearest")
    st_ = (np.arange(n) + 0.5) / n * 2 - 1
    s, t = np.meshgrid(st_, st_)  # s across, t down each face image as GL stores it
    one = np.ones_like(s)
    dirs = [(one, -t, -s), (-one, -t, s), (s, one, t), (s, -one, -t), (s, -t, one), (-s, -t, -one)]
    faces = np.zeros((6, n, n, 4), np.float32)
    for f, (x, y, z) in enumerate(dirs):
        d = np.stack([x, y, z], -1)
        faces[f, ..., :3] = (d / np.linalg.norm(d, axis=-1, keepdims=True) + 1) / 2
        faces[f, ..., 3] = 1
    cube.write(faces)
    img = _read(preview.render(cube, PreviewSettings(cross=True)))[..., :3].astype(int)
    assert np.abs(img[n - 1, n:2 * n] - img[n, n:2 * n]).max() <= 12  # +Y over +Z
    assert np.abs(img[2 * n - 1, n:2 * n] - img[2 * n, n:2 * n]).max() <= 12  # +Z over -Y
    for c in (n, 2 * n, 3 * n):  # the middle row: -X|+Z, +Z|+X, +X|-Z
        assert np.abs(img[n:2 * n, c - 1] - img[n:2 * n, c]).max() <= 12, c
    preview.release()


def test_exposure_in_stops_and_the_srgb_encoding_follow_their_formulas(gl_ctx: Any) -> None:
    preview = ResourcePreview(gl_ctx)
    hdr = create_texture(gl_ctx, "2d", "rgba32f", (4, 4), filter="nearest")
    hdr.write(np.full((4, 4, 4), (0.25, 1.0, 4.0, 1.0), np.float32))
    assert _pixel(preview, hdr).tolist() == [64, 255, 255]  # 0..1, clipped
    assert _pixel(preview, hdr, exposure=-2.0).tolist() == [16, 64, 255]  # x 2^-2
    srgb = [round(255 * (1.055 * v ** (1 / 2.4) - 0.055)) for v in (0.25 / 4, 1.0 / 4)]
    assert _pixel(preview, hdr, exposure=-2.0, srgb=True).tolist() == [*srgb, 255]
    st = PreviewSettings(exposure=-2.0)
    assert value_range(hdr, st) == (0.0625, 1.0)  # the auto range of what the exposure gives
    preview.release()


def test_the_preview_tone_maps_and_false_colour_match_the_view_transform(gl_ctx: Any) -> None:
    from fxlab.viewtransform import TONEMAPS, View, apply_view

    preview = ResourcePreview(gl_ctx)
    hdr = create_texture(gl_ctx, "2d", "rgba32f", (4, 4), filter="nearest")
    level = (0.3, 1.7, 6.0, 1.0)
    hdr.write(np.full((4, 4, 4), level, np.float32))
    for name in TONEMAPS:
        want = np.rint(apply_view(np.array([[level]]), View(exposure=0.5, tonemap=name))[0, 0, :3] * 255)
        got = _pixel(preview, hdr, exposure=0.5, tonemap=name, srgb=True)
        assert np.abs(got - want).max() <= 1, (name, got, want)
    assert _pixel(preview, hdr, tonemap="clamp", false_colour=True).tolist() == [255, 0, 0]  # 1.7 and 6 clip
    hdr.write(np.zeros((4, 4, 4), np.float32))
    assert _pixel(preview, hdr, false_colour=True).tolist() == [0, 0, 255]  # crushed
    preview.release()


def test_single_channels_luminance_and_linearised_depth(gl_ctx: Any) -> None:
    from fxlab.gl.present import shown_values
    from fxlab.scene.camera import linear_depth

    preview = ResourcePreview(gl_ctx)
    tex = create_texture(gl_ctx, "2d", "rgba32f", (4, 4), filter="nearest")
    tex.write(np.full((4, 4, 4), (0.2, 0.4, 0.6, 0.8), np.float32))
    for channel, v in (("red", 0.2), ("green", 0.4), ("blue", 0.6), ("alpha", 0.8),
                       ("luminance", 0.2126 * 0.2 + 0.7152 * 0.4 + 0.0722 * 0.6)):
        assert _pixel(preview, tex, channel=channel).tolist() == [round(v * 255)] * 3, channel
    depth = create_texture(gl_ctx, "depth", "depth32f", (4, 4))
    d = np.full((4, 4, 1), 1.0, np.float32)  # the clear value around two drawn depths
    d[1, 1], d[2, 2] = 0.9, 0.99
    depth.write(d)
    lin = (0.1, 100.0, True)
    z = linear_depth(np.array([0.9, 0.99]), 0.1, 100.0)
    assert value_range(depth, PreviewSettings(linear_depth=lin)) == pytest.approx((z[0], z[1]), rel=1e-5)
    assert np.isnan(shown_values(d, PreviewSettings(linear_depth=lin), depth=True)[0, 0, 0])  # clear left out
    handle = preview.render(depth, PreviewSettings(linear_depth=lin, lo=float(z[0]), hi=float(z[1])))
    img = np.frombuffer(handle.read(), np.uint8).reshape(4, 4, 4)
    assert img[1, 1, 0] == 0 and img[2, 2, 0] == 255  # near drawn point black, far one white
    assert linear_depth(0.5, 1.0, 3.0, perspective=False) == pytest.approx(2.0)
    assert linear_depth(0.0, 0.1, 100.0) == pytest.approx(0.1) and linear_depth(1.0, 0.1, 100.0) == pytest.approx(100)


def test_one_channel_of_an_rgba_target_is_shown_alone_with_its_own_range(gl_ctx: Any) -> None:
    """Opacity shadow slices are packed four to a texel: each channel can be viewed as grey by itself."""
    preview = ResourcePreview(gl_ctx)
    osm = create_texture(gl_ctx, "2d", "rgba32f", (4, 4), filter="nearest")
    data = np.zeros((4, 4, 4), np.float32)
    data[..., 0], data[..., 1], data[..., 2], data[..., 3] = 0.25, 0.5, 3.0, 1.0
    data[0, 0, 2] = 1.0
    osm.write(data)
    for channel, value in zip(("red", "green", "blue", "alpha"), (0.25, 0.5, 3.0, 1.0), strict=True):
        assert _pixel(preview, osm, channel=channel, lo=0.0, hi=4.0).tolist() == [round(value / 4 * 255)] * 3
    st = PreviewSettings(channel="blue")
    assert value_range(osm, st) == (1.0, 3.0)  # the auto range of that channel alone
    assert _pixel(preview, osm, lo=0.0, hi=4.0).tolist() == [16, 32, 191]  # all channels: the colour
    grey = create_texture(gl_ctx, "2d", "r32f", (4, 4))
    grey.write(np.full((4, 4, 1), 2.0, np.float32))
    assert _pixel(preview, grey, channel="red", lo=0.0, hi=4.0).tolist() == [128] * 3  # a one-channel format
    preview.release()

"""A rebuild keeps the input textures it did not change: a shader edit or a resize uploads nothing again."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer

pytestmark = pytest.mark.gl

EFFECT = """
name: inputs
resources:
  photo: {file: photo.png, format: rgba8, filter: nearest}
  noise: {generator: noise, args: {size: 32, frequency: 4}, format: rgba8}
passes:
  - {name: show, fragment: show.frag, reads: {photo: photo, noise: noise}, writes: [output]}
"""
SHOW = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D photo;
uniform sampler2D noise;
void main() { fragColor = vec4(texture(photo, v_uv).rgb * GAIN + 0.1 * texture(noise, v_uv).rrr, 1.0); }
"""


def _write(folder: Path, gain: str = "1.0", colour: tuple[int, int, int] = (200, 40, 10)) -> None:
    (folder / "effect.yaml").write_text(EFFECT)
    (folder / "show.frag").write_text(SHOW.replace("GAIN", gain))
    pixels = np.zeros((8, 8, 3), np.uint8)
    pixels[:, :4] = colour
    Image.fromarray(pixels).save(folder / "photo.png")


def _fresh(ctx: Any, folder: Path, size: tuple[int, int] = (16, 16)) -> np.ndarray:
    r = Renderer(ctx, load_effect(folder), size)
    try:
        r.render()
        return np.array(r.output_image())
    finally:
        r.release()


def test_a_shader_edit_keeps_the_inputs_and_draws_what_a_fresh_build_draws(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        before = dict(r.resources.inputs)
        (tmp_path / "show.frag").write_text(SHOW.replace("GAIN", "0.5"))
        assert r.reload(load_effect(tmp_path)) == []
        assert all(r.resources.inputs[n] is t for n, t in before.items())  # nothing uploaded again
        r.render()
        edited = np.array(r.output_image())
        r.resize((24, 20))
        assert all(r.resources.inputs[n] is t for n, t in before.items())
        r.render()
        resized = np.array(r.output_image())
    finally:
        r.release()
    assert np.array_equal(edited, _fresh(gl_ctx, tmp_path))
    assert np.array_equal(resized, _fresh(gl_ctx, tmp_path, (24, 20)))


def test_an_edited_texture_file_is_read_again(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        photo, noise = r.resources.inputs["photo"], r.resources.inputs["noise"]
        r.render()
        old = np.array(r.output_image())
        _write(tmp_path, colour=(10, 220, 90))
        st = (tmp_path / "photo.png").stat()
        os.utime(tmp_path / "photo.png", ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))  # a later save
        assert r.reload(load_effect(tmp_path)) == []
        assert r.resources.inputs["photo"] is not photo and r.resources.inputs["noise"] is noise
        r.render()
        new = np.array(r.output_image())
    finally:
        r.release()
    assert not np.array_equal(old, new)
    assert np.array_equal(new, _fresh(gl_ctx, tmp_path))


def test_a_failed_reload_leaves_the_running_build_whole(gl_ctx: Any, tmp_path: Path) -> None:
    _write(tmp_path)
    r = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
    try:
        r.render()
        good = np.array(r.output_image())
        broken = EFFECT.replace("file: photo.png", "file: junk.png")  # noise is lent, photo fails
        (tmp_path / "junk.png").write_bytes(b"not an image")
        (tmp_path / "effect.yaml").write_text(broken)  # its inputs are lent to the new build, which then fails
        errors = r.reload(load_effect(tmp_path))
        assert errors and "junk" in " ".join(errors)
        r.render()  # its textures were lent to the failed build, not given away
        assert np.array_equal(np.array(r.output_image()), good)
    finally:
        r.release()

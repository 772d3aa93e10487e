"""Renderers that borrow input textures from a pool draw exactly what fresh ones draw, look after look."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.params.spec import Value
from fxlab.runtime.executor import Renderer, RenderError
from fxlab.runtime.texture_pool import TexturePool

pytestmark = pytest.mark.gl

EFFECT = """
name: textured
resources:
  photo: {file: photo.npy, format: rgba32f, filter: nearest}
  noise: {generator: noise, args: {size: 32, frequency: 4}, format: rgba8, mipmaps: true}
passes:
  - {name: show, fragment: show.frag, reads: {photo: photo, noise: noise}, writes: [output]}
"""
SHOW = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D photo;
uniform sampler2D noise;
uniform float gain = 1.0;
uniform float lod = 0.0;
void main() { fragColor = vec4(texture(photo, v_uv).rgb * gain + 0.5 * textureLod(noise, v_uv * 3.0, lod).rrr, 1.0); }
"""


def _effect(folder: Path, colour: tuple[float, float, float] = (0.8, 0.1, 0.05)) -> Any:
    (folder / "effect.yaml").write_text(EFFECT)
    (folder / "show.frag").write_text(SHOW)
    photo = np.zeros((8, 8, 4), np.float32)
    photo[:, :5] = (*colour, 1.0)
    np.save(folder / "photo.npy", photo)
    return load_effect(folder)


def _render(ctx: Any, effect: Any, values: dict[str, Value], pool: TexturePool | None) -> np.ndarray:
    renderer = Renderer(ctx, effect, (40, 24), textures=pool)
    try:
        renderer.render(values)
        return np.array(renderer.output_image())
    finally:
        renderer.release()


LOOKS: list[dict[str, Value]] = [{}, {"gain": 0.5, "lod": 2.0}, {"lod": 4.0}, {}]


def test_pooled_renders_equal_fresh_ones_look_after_look(gl_ctx: Any, tmp_path: Path) -> None:
    effect = _effect(tmp_path)
    pool = TexturePool(gl_ctx)
    try:
        pooled = [_render(gl_ctx, effect, v, pool) for v in LOOKS]
        assert (pool.built, pool.reused) == (2, 6)  # two inputs made once, lent to three later Renderers
        r = Renderer(gl_ctx, effect, (8, 8), textures=pool)
        lent = list(r.resources.inputs.values())
        r.release()  # leaves the pool's textures alone
        assert pool.reused == 8 and len(lent) == 2 and all(pool.owns(t) for t in lent)
        again = _render(gl_ctx, effect, {}, pool)  # draws with them still
    finally:
        pool.release()
    fresh = [_render(gl_ctx, effect, v, None) for v in LOOKS]
    for a, b in zip(pooled, fresh, strict=True):
        assert np.array_equal(a, b)
    assert not np.array_equal(fresh[0], fresh[1]) and not np.array_equal(fresh[1], fresh[2])  # mip levels differ
    assert np.array_equal(fresh[0], fresh[3]) and np.array_equal(again, fresh[0])


def test_an_edited_texture_file_gets_its_own_texture(gl_ctx: Any, tmp_path: Path) -> None:
    pool = TexturePool(gl_ctx)
    try:
        old = _render(gl_ctx, _effect(tmp_path), {}, pool)
        photo = tmp_path / "photo.npy"
        st = photo.stat()
        effect = _effect(tmp_path, colour=(0.1, 0.9, 0.3))
        os.utime(photo, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))  # a later save, the same size
        new = _render(gl_ctx, effect, {}, pool)
        assert (pool.built, pool.reused) == (3, 1)  # the photo again; the noise is kept
        assert not np.array_equal(old, new)
        assert np.array_equal(new, _render(gl_ctx, effect, {}, None))
    finally:
        pool.release()


def test_a_failed_build_leaves_the_pool_working(gl_ctx: Any, tmp_path: Path) -> None:
    pool = TexturePool(gl_ctx)
    try:
        good = _effect(tmp_path)
        _render(gl_ctx, good, {}, pool)
        (tmp_path / "show.frag").write_text(SHOW.replace("gain = 1.0", "gain 1.0"))
        with pytest.raises(RenderError, match="show"):
            Renderer(gl_ctx, load_effect(tmp_path), (16, 16), textures=pool)
        (tmp_path / "junk.npy").write_bytes(b"not an array")
        (tmp_path / "effect.yaml").write_text(EFFECT.replace("file: photo.npy", "file: junk.npy"))
        (tmp_path / "show.frag").write_text(SHOW)
        with pytest.raises(RenderError, match="photo"):
            Renderer(gl_ctx, load_effect(tmp_path), (16, 16), textures=pool)  # the noise is lent, then the photo fails
        assert np.array_equal(_render(gl_ctx, good, {}, pool), _render(gl_ctx, good, {}, None))
    finally:
        pool.release()


def test_only_the_last_folders_are_kept(gl_ctx: Any, tmp_path: Path) -> None:
    pool = TexturePool(gl_ctx, folders=2)
    try:
        effects = []
        for name in ("a", "b", "c"):
            (tmp_path / name).mkdir()
            effects.append(_effect(tmp_path / name))
        r = Renderer(gl_ctx, effects[0], (8, 8), textures=pool)
        first = list(r.resources.inputs.values())
        r.release()
        assert all(pool.owns(t) for t in first)
        for e in effects[1:]:
            _render(gl_ctx, e, {}, pool)
        assert not any(pool.owns(t) for t in first)  # a's textures were released with its folder
        assert (pool.built, pool.reused) == (6, 0)
        assert np.array_equal(_render(gl_ctx, effects[0], {}, pool), _render(gl_ctx, effects[0], {}, None))
    finally:
        pool.release()

"""A second Renderer of an effect reuses its generated meshes and textures and draws the same image."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer
from fxlab.runtime.generated import STORE

pytestmark = pytest.mark.gl

DATA = Path(__file__).parent / "data"


def _render(ctx: Any, name: str) -> np.ndarray:
    renderer = Renderer(ctx, load_effect(DATA / name), (32, 32))
    try:
        renderer.render()
        return np.array(renderer.output_image())
    finally:
        renderer.release()


@pytest.mark.parametrize("name", ["draws", "indirect_seams"])  # generated meshes; a generated cube texture
def test_second_renderer_builds_nothing_again(gl_ctx: Any, name: str) -> None:
    STORE.clear()
    first = _render(gl_ctx, name)
    built = STORE.misses
    hits = STORE.hits
    second = _render(gl_ctx, name)
    assert built > 0 and STORE.misses == built  # nothing was generated twice
    assert STORE.hits - hits == built + hits  # every lookup of the first render is served from the store
    assert np.array_equal(first, second)


STRANDS_EFFECT = """
name: strands
resources:
  strands: {generator: hair_strands, format: rgba32f, filter: nearest,
            args: {style: style.hair, segments: 4, strands: 512, region: [0.25, 0.75, 0.075, 0.35], cell: 2}}
passes:
  - {name: show, fragment: show.frag, reads: {strands: strands}, writes: [output]}
"""
SHOW = """
out vec4 fragColor;
uniform sampler2D strands;
void main() { fragColor = vec4(abs(texelFetch(strands, ivec2(gl_FragCoord.xy), 0).xyz), 1.0); }
"""


def test_a_generator_that_reads_a_file_is_kept_until_the_file_changes(gl_ctx: Any, tmp_path: Path) -> None:
    style = Path(__file__).resolve().parents[2] / "effects" / "hair" / "styles" / "mike.hair"
    (tmp_path / "effect.yaml").write_text(STRANDS_EFFECT)
    (tmp_path / "show.frag").write_text(SHOW)
    (tmp_path / "style.hair").write_text(style.read_text())

    def render() -> np.ndarray:
        renderer = Renderer(gl_ctx, load_effect(tmp_path), (16, 16))
        try:
            renderer.render()
            return np.array(renderer.output_image())
        finally:
            renderer.release()

    STORE.clear()
    first = render()
    assert STORE.misses == 1
    assert np.array_equal(render(), first) and STORE.misses == 1  # the second build reads it from the store
    lines = style.read_text().splitlines()
    guides = [ln for ln in lines if ln and not ln.startswith("#")]
    (tmp_path / "style.hair").write_text("\n".join([*lines[:2], *reversed(guides)]) + "\n")  # same guides, new order
    changed = render()
    assert STORE.misses == 2  # an edited style file is a new key
    assert not np.array_equal(changed, first)

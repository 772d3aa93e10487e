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

"""The displacement height fields: tileable, in 0..1, and their colour maps share the layout."""

from __future__ import annotations

import numpy as np
import pytest

from fxlab.scene.heightfields import FIELDS
from fxlab.scene.mesh import SceneError
from fxlab.scene.textures import generate_texture


@pytest.mark.parametrize("name", FIELDS)
def test_fields_tile_and_span_a_useful_range(name: str) -> None:
    h = generate_texture(name, {"size": 128})[..., 0]
    assert h.shape == (128, 128) and h.min() >= 0.0 and h.max() <= 1.0
    assert h.max() - h.min() > 0.4, "a relief needs depth to displace"
    # Seamless: the jump across the wrap is no larger than the largest jump inside the tile.
    inner = max(np.abs(np.diff(h, axis=0)).max(), np.abs(np.diff(h, axis=1)).max())
    assert np.abs(h[:, 0] - h[:, -1]).max() <= inner + 1e-6
    assert np.abs(h[0, :] - h[-1, :]).max() <= inner + 1e-6


@pytest.mark.parametrize("name", FIELDS)
def test_colour_follows_the_height_layout(name: str) -> None:
    h = generate_texture(name, {"size": 64})[..., 0]
    c = generate_texture(name, {"size": 64, "output": "color"})
    assert c.shape == (64, 64, 3)
    low, high = h < np.quantile(h, 0.1), h > np.quantile(h, 0.9)
    assert np.abs(c[low].mean(axis=0) - c[high].mean(axis=0)).max() > 0.03


def test_arguments_move_the_field_and_typos_are_named() -> None:
    base = generate_texture("bricks", {"size": 64})
    for args in ({"rows": 4}, {"columns": 8}, {"mortar": 0.15}, {"bevel": 0.2}, {"seed": 3}):
        assert not np.array_equal(base, generate_texture("bricks", {"size": 64, **args})), args
    rivets = generate_texture("rivets", {"size": 64})
    for args in ({"panels": 3}, {"seam": 0.08}, {"rivets": 3}, {"radius": 0.05}, {"seed": 1}):
        assert not np.array_equal(rivets, generate_texture("rivets", {"size": 64, **args})), args
    rock = generate_texture("rock", {"size": 64})
    for args in ({"frequency": 8}, {"octaves": 2}, {"sharpness": 4.0}, {"seed": 2}):
        assert not np.array_equal(rock, generate_texture("rock", {"size": 64, **args})), args
    with pytest.raises(SceneError, match="did you mean 'rows'"):
        generate_texture("bricks", {"rowz": 3})
    with pytest.raises(SceneError, match="output"):
        generate_texture("rock", {"output": "colour"})


def test_stack_makes_array_layers_of_equal_size_and_names_mistakes() -> None:
    layers = [{"generator": "bricks", "args": {"size": 32, "output": "color"}},
              {"generator": "rock", "args": {"size": 32}}]  # fmt: skip
    a = generate_texture("stack", {"layers": layers})
    assert a.shape == (2, 32, 32, 3)
    np.testing.assert_array_equal(a[0], generate_texture("bricks", {"size": 32, "output": "color"}))
    np.testing.assert_array_equal(a[1], np.repeat(generate_texture("rock", {"size": 32}), 3, axis=-1))
    with pytest.raises(SceneError, match="one size"):
        generate_texture("stack", {"layers": [layers[0], {"generator": "rock", "args": {"size": 16}}]})
    with pytest.raises(SceneError, match="did you mean 'rock'"):
        generate_texture("stack", {"layers": [{"generator": "rok"}]})
    with pytest.raises(SceneError, match="list"):
        generate_texture("stack", {"layers": "rock"})

"""Procedural textures: determinism, tiling, the ramp oracle, normal maps, seamless cube maps."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from fxlab.scene.camera import cube_direction, cube_faces_for_directions, cube_texel_directions
from fxlab.scene.mesh import SceneError
from fxlab.scene.textures import (
    TEXTURE_GENERATORS,
    fbm,
    generate_texture,
    hash_u32,
    is_cube_generator,
    normal_from_height,
    room_radiance,
    studio_radiance,
    to_channels,
    veins_field,
)

SMALL: dict[str, dict[str, object]] = {
    "constant": {"color": [0.2, 0.4, 0.6]},
    "ramp": {},
    "checker": {"size": 32},
    "noise": {"size": 64},
    "veins": {"size": 64},
    "normal_from_height": {"height": {"generator": "noise", "args": {"size": 32}}},
    "env_studio": {"size": 16},
    "env_room": {"size": 16},
    "bricks": {"size": 32},
    "rivets": {"size": 32, "output": "color"},
    "rock": {"size": 32},
    "stack": {"layers": [{"generator": "noise", "args": {"size": 16}}, {"generator": "checker", "args": {"size": 16}}]},
}


@pytest.mark.parametrize("name", sorted(TEXTURE_GENERATORS))
def test_every_generator_is_deterministic_float32(name: str) -> None:
    a = generate_texture(name, SMALL[name])
    b = generate_texture(name, dict(SMALL[name]))
    assert a.dtype == np.float32 and a.flags.c_contiguous
    assert a.tobytes() == b.tobytes()
    assert np.isfinite(a).all() and a.min() >= 0.0
    if is_cube_generator(name):
        assert a.shape[:3] == (6, 16, 16)
    elif name == "stack":
        assert a.shape == (2, 16, 16, 4) and a.max() <= 1.0
    else:
        assert a.ndim == 3 and a.max() <= 1.0


def test_hash_is_fixed_and_well_spread() -> None:
    h = hash_u32(np.arange(4096), 7, seed=3)
    assert h.dtype == np.uint32
    assert len(np.unique(h)) == 4096
    assert int(hash_u32(1, 2, seed=0)[0]) == int(hash_u32(1, 2, seed=0)[0])
    assert int(hash_u32(1, 2, seed=0)[0]) != int(hash_u32(2, 1, seed=0)[0])
    bits = np.unpackbits(h.view(np.uint8)).mean()
    assert 0.48 < bits < 0.52


def test_seeds_change_noise() -> None:
    a = generate_texture("noise", {"size": 32, "seed": 1})
    b = generate_texture("noise", {"size": 32, "seed": 2})
    assert not np.array_equal(a, b)


@pytest.mark.parametrize("kind", ["gradient", "value"])
def test_fbm_is_periodic_over_the_tile(kind: str) -> None:
    rng = np.random.default_rng(0)
    u, v = rng.uniform(-3, 3, 500), rng.uniform(-3, 3, 500)
    base = fbm(u, v, 5, 4, 0.5, 2.0, 9, kind)
    for du, dv in ((1, 0), (0, 1), (-2, 3)):
        assert np.allclose(fbm(u + du, v + dv, 5, 4, 0.5, 2.0, 9, kind), base, atol=1e-9)
    assert base.min() >= 0.0 and base.max() <= 1.0


def test_veins_field_is_periodic() -> None:
    rng = np.random.default_rng(1)
    u, v = rng.uniform(0, 1, 300), rng.uniform(0, 1, 300)
    assert np.allclose(veins_field(u + 1, v - 1), veins_field(u, v), atol=1e-9)


@pytest.mark.parametrize("name", ["noise", "veins"])
def test_tiled_texture_has_no_seam(name: str) -> None:
    img = generate_texture(name, {"size": 128})[..., 0].astype(np.float64)
    step_x = np.abs(np.diff(img, axis=1))
    step_y = np.abs(np.diff(img, axis=0))
    seam_x = np.abs(img[:, 0] - img[:, -1])
    seam_y = np.abs(img[0, :] - img[-1, :])
    # The wrap-around step behaves like any in-tile step.
    assert seam_x.max() <= step_x.max() + 1e-6 and seam_y.max() <= step_y.max() + 1e-6
    assert seam_x.mean() < 2.0 * step_x.mean() + 1e-6 and seam_y.mean() < 2.0 * step_y.mean() + 1e-6


def test_two_colour_ramp_under_linear_sampling_is_the_lerp() -> None:
    """TECHNIQUES §1 oracle 4: LINEAR + CLAMP sampling of the ramp at t gives lerp(thin, thick, t)."""
    thin, thick = np.array([1.0, 0.75, 0.55]), np.array([0.45, 0.03, 0.02])
    tex = generate_texture("ramp", {"thin": thin.tolist(), "thick": thick.tolist()})
    assert tex.shape == (1, 256, 4) and np.all(tex[..., 3] == 1.0)
    t = np.linspace(0.0, 1.0, 1001)
    for c in range(3):
        sampled = ndimage.map_coordinates(
            tex[0, :, c].astype(np.float64), [t * 256 - 0.5], order=1, mode="nearest"
        )
        assert np.abs(sampled - (thin[c] + (thick[c] - thin[c]) * t)).max() < 1.0 / 255


def test_ramp_stops_and_errors() -> None:
    tex = generate_texture(
        "ramp", {"thin": [0, 0, 0], "thick": [1, 1, 1], "stops": [[0.5, [1, 0, 0]]], "width": 4}
    )
    # texel centres 0.125, 0.375, 0.625, 0.875
    assert np.allclose(tex[0, :, 0], [0.25, 0.75, 1.0, 1.0])
    assert np.allclose(tex[0, :, 1], [0.0, 0.0, 0.25, 0.75])
    with pytest.raises(SceneError, match="stops"):
        generate_texture("ramp", {"stops": [0.5]})
    with pytest.raises(SceneError, match="increasing"):
        generate_texture("ramp", {"stops": [[0.7, [1, 0, 0]], [0.3, [0, 1, 0]]]})


def test_checker_first_square_is_a() -> None:
    tex = generate_texture("checker", {"size": 8, "squares": 2, "a": [1, 0, 0], "b": [0, 0, 1]})
    assert tex.shape == (8, 8, 4)
    assert np.allclose(tex[0, 0], [1, 0, 0, 1]) and np.allclose(tex[0, 4], [0, 0, 1, 1])
    assert np.allclose(tex[4, 4], [1, 0, 0, 1])


def test_constant_and_channels() -> None:
    c = generate_texture("constant", {"color": [0.1, 0.2, 0.3, 0.4], "size": [3, 2]})
    assert c.shape == (2, 3, 4) and np.allclose(c[1, 2], [0.1, 0.2, 0.3, 0.4])
    g = generate_texture("noise", {"size": 8, "channels": 4})
    assert g.shape == (8, 8, 4) and np.array_equal(g[..., 0], g[..., 2]) and np.all(g[..., 3] == 1)
    assert generate_texture("ramp", {"channels": 3}).shape == (1, 256, 3)
    assert to_channels(np.ones((2, 2, 2)), 4)[0, 0].tolist() == [1, 1, 0, 1]


def test_normal_from_height_slopes() -> None:
    flat = normal_from_height(np.full((8, 8), 0.3))
    assert np.allclose(flat[..., :3], [0.5, 0.5, 1.0]) and np.allclose(flat[..., 3], 0.3)
    # Height rising along +u with slope 1 per tile: n = normalize(-depth, 0, 1).
    u = (np.arange(32) + 0.5) / 32
    h = np.tile(u, (16, 1))
    nm = normal_from_height(h, depth=0.5, wrap="clamp")
    n = nm[..., :3] * 2 - 1
    expected = np.array([-0.5, 0.0, 1.0]) / np.linalg.norm([-0.5, 0.0, 1.0])
    assert np.allclose(n[:, 1:-1], expected, atol=1e-6)
    assert np.allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-6)
    # Rising along +v (rows) tilts the normal towards -y.
    nv = normal_from_height(h.T.copy(), depth=0.5, wrap="clamp")[..., :3] * 2 - 1
    assert np.all(nv[1:-1, :, 1] < -0.4)


def test_normal_from_height_of_a_nested_generator_tiles() -> None:
    nm = generate_texture("normal_from_height", {"height": {"generator": "noise", "args": {"size": 64}}})
    assert nm.shape == (64, 64, 4)
    n = nm[..., :3].astype(np.float64) * 2 - 1
    assert np.allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-5)
    with pytest.raises(SceneError, match="env_studio"):
        generate_texture("normal_from_height", {"height": {"generator": "env_studio"}})


# --- cube environments --------------------------------------------------------------------


@pytest.mark.parametrize(("name", "fn"), [("env_studio", studio_radiance), ("env_room", room_radiance)])
def test_env_texels_hold_the_radiance_of_their_direction(name: str, fn: object) -> None:
    n = 24
    cube = generate_texture(name, {"size": n})
    assert cube.shape == (6, n, n, 4) and np.all(cube[..., 3] == 1.0)
    dirs = cube_texel_directions(n)
    assert np.allclose(cube[..., :3], fn(dirs), atol=1e-6)  # type: ignore[operator]
    # Sampling back with GL face selection (nearest texel) returns the analytic value.
    rng = np.random.default_rng(2)
    d = rng.normal(size=(400, 3))
    f, s, t = cube_faces_for_directions(d)
    texel = cube[f, np.minimum((t * n).astype(int), n - 1), np.minimum((s * n).astype(int), n - 1), :3]
    centre = dirs[f, np.minimum((t * n).astype(int), n - 1), np.minimum((s * n).astype(int), n - 1)]
    assert np.allclose(texel, fn(centre), atol=1e-6)  # type: ignore[operator]


def _edge_steps(cube: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every border texel: the jump to the texel across the face edge, and the step to its
    in-face neighbour one texel further in."""
    n = cube.shape[1]
    cross, inner = [], []
    c = (np.arange(n) + 0.5) / n
    for face in range(6):
        for s_out, t_out, s_in, t_in, s_edge, t_edge in (
            (np.full(n, -0.5 / n), c, np.full(n, 1.5 / n), c, np.full(n, 0.5 / n), c),
            (np.full(n, 1 + 0.5 / n), c, np.full(n, 1 - 1.5 / n), c, np.full(n, 1 - 0.5 / n), c),
            (c, np.full(n, -0.5 / n), c, np.full(n, 1.5 / n), c, np.full(n, 0.5 / n)),
            (c, np.full(n, 1 + 0.5 / n), c, np.full(n, 1 - 1.5 / n), c, np.full(n, 1 - 0.5 / n)),
        ):

            def value(f: np.ndarray | int, s: np.ndarray, t: np.ndarray) -> np.ndarray:
                col = np.clip((s * n).astype(int), 0, n - 1)
                row = np.clip((t * n).astype(int), 0, n - 1)
                return cube[f, row, col, :3]

            edge = value(face, s_edge, t_edge)
            f2, s2, t2 = cube_faces_for_directions(cube_direction(face, s_out, t_out))
            assert np.all(f2 != face)
            cross.append(np.abs(value(f2, s2, t2) - edge).max(axis=-1))
            inner.append(np.abs(value(face, s_in, t_in) - edge).max(axis=-1))
    return np.concatenate(cross), np.concatenate(inner)


@pytest.mark.parametrize("name", ["env_studio", "env_room"])
def test_env_cube_edges_have_no_seams(name: str) -> None:
    """TECHNIQUES §5 seam oracle on the generated data: jumps across the 12 edges look like
    ordinary one-texel steps inside a face."""
    cube = generate_texture(name, {"size": 48}).astype(np.float64)
    cross, inner = _edge_steps(cube)
    assert np.median(cross) <= 1.5 * np.median(inner) + 1e-3
    assert np.percentile(cross, 99) <= 1.5 * np.percentile(inner, 99) + 1e-2


def test_env_studio_is_hdr_with_soft_boxes() -> None:
    cube = generate_texture("env_studio", {"size": 32})
    assert cube.max() > 3.0  # soft boxes are much brighter than the background
    dark = generate_texture("env_studio", {"size": 8, "boxes": []})
    assert dark[..., :3].max() < 1.0
    one = generate_texture(
        "env_studio", {"size": 16, "boxes": [{"direction": [0, 0, 1], "size": [40, 40], "intensity": 10}]}
    )
    assert one[4, ..., :3].max() > 9.0 and one[5, ..., :3].max() < 1.0  # +Z face lit, -Z face not


def test_env_room_sees_the_red_toolbox_and_the_ceiling_light() -> None:
    n = 64
    cube = generate_texture("env_room", {"size": n})[..., :3]
    d = np.array([1.2, 0.125 - 1.0, -1.5])  # eye (0, 1, 0) to the toolbox centre
    f, s, t = cube_faces_for_directions(d)
    rgb = cube[f[()], int(t * n), int(s * n)]
    assert rgb[0] > 3 * rgb[1] and rgb[0] > 3 * rgb[2]
    up = cube[2]
    assert up.max() > 3.0
    without = generate_texture("env_room", {"size": n, "toolbox": False})[..., :3]
    assert not np.allclose(without[f[()], int(t * n), int(s * n)], rgb)
    with pytest.raises(SceneError, match="not inside the room"):
        generate_texture("env_room", {"size": 8, "eye": [0, 5, 0]})


# --- errors -------------------------------------------------------------------------------


def test_unknown_generator_and_argument_messages() -> None:
    with pytest.raises(
        SceneError, match=r"unknown texture generator 'nosie' \(did you mean 'noise'\?\); valid: "
    ):
        generate_texture("nosie", {})
    with pytest.raises(SceneError, match=r"'frequncy' \(did you mean 'frequency'\?\)"):
        generate_texture("noise", {"frequncy": 3})
    with pytest.raises(SceneError, match="'octaves' must be >= 1"):
        generate_texture("noise", {"octaves": 0})
    with pytest.raises(SceneError, match=r"'kind' must be one of gradient, value"):
        generate_texture("noise", {"kind": "perlin"})
    with pytest.raises(SceneError, match="'channels' must be <= 4"):
        generate_texture("checker", {"channels": 5})
    with pytest.raises(
        SceneError, match=r"box 0: unknown argument 'intensty' \(did you mean 'intensity'\?\)"
    ):
        generate_texture("env_studio", {"size": 4, "boxes": [{"direction": [0, 1, 0], "intensty": 3}]})
    with pytest.raises(SceneError, match="'size' must have 2 numbers"):
        generate_texture("noise", {"size": [1, 2, 3]})

"""Deterministic procedural textures: the inputs an effect can declare with ``generator:`` instead of a file.

``generate_texture(name, args)`` returns float32 numpy arrays in GL texel order (row 0 is
v = 0, the bottom of the image; see fxlab.gl.textures): 2d textures ``[h][w][c]`` in 0..1,
cube maps ``[6][n][n][c]`` (faces +X, -X, +Y, -Y, +Z, -Z; row = t*n, column = s*n), HDR
(values above 1) for environments. Texel (row, col) of a cube face holds the value of the
direction ``cube_texel_directions`` gives it, the inverse of ``cube_face_for_direction``, so
a sampled cube reproduces the analytic environment and edges between faces match.

Everything is a pure function of the arguments: an integer hash (no global random state)
drives the noise, so the same arguments give the same bytes on every machine.

Every generator takes ``channels`` (1-4): the output is cut or padded to that many (grey
spreads to rgb, alpha pads with 1), so it fits the resource's format.

==================== ===========================================================================
generator            arguments (defaults)
==================== ===========================================================================
constant             color [1, 1, 1, 1] (1-4 numbers), size 1 (n or [w, h]); channels = len(color)
ramp                 thin [1, 0.75, 0.55] (t = 0), thick [0.45, 0.03, 0.02] (t = 1), stops [] (list
                     of [position, colour] in between), width 256, height 1; channels 4.
                     Texel i holds the colour at its centre (i + 0.5) / width, so LINEAR sampling
                     at t reproduces the piecewise-linear ramp exactly between the end texels
checker              size 256, squares 8 (n or [nx, ny]), a [1, 1, 1], b [0, 0, 0]; channels 4;
                     the square at uv (0, 0) is a
noise                size 256, frequency 8 (lattice cells per tile, integer), octaves 4,
                     persistence 0.5, lacunarity 2 (octave frequencies rounded to integers),
                     seed 0, kind gradient|value; channels 1; tiles seamlessly, values in 0..1
veins                size 256, frequency 4, octaves 3, width 0.06 (line width in noise units),
                     warp 0.6, seed 0, branches 0.6 (strength of the finer vein layer);
                     channels 1; 1 on a vein, 0 between; tiles seamlessly
normal_from_height   height {generator: noise, args: {...}} (a nested generator, or a numpy array
                     [h][w] when called from Python), depth 0.05 (bump height in tile widths),
                     wrap repeat|clamp; channels 4: rgb = 0.5 + 0.5 * tangent-space normal
                     (x along u, y along v, z out), a = height
env_studio           size 64, exposure 1, top, horizon, bottom (background gradient colours),
                     boxes (list of {direction, size [w, h] degrees, intensity, color,
                     softness}; default: key, fill, rim and top soft boxes); channels 4; cube
env_room             size 64, room [5, 3, 5] (floor at y = 0, centred on x and z), eye [0, 1, 0],
                     floor, wall, ceiling colours, light 5 (ceiling panel radiance), window true
                     (a bright window in the -Z wall), toolbox true, toolbox_position [1.2, 0,
                     -1.5], toolbox_size [0.5, 0.25, 0.22], toolbox_color [0.75, 0.06, 0.04];
                     channels 4; cube
==================== ===========================================================================

The hair effect's raw-data generators (head_rig, hair_strands, marschner_m, marschner_n: floats
in any range, not colours; hair_strands reads a style file of the effect folder) are listed in
fxlab.scene.hair_generators and dispatched through DATA_TEXTURE_GENERATORS below.

The noise building blocks live in fxlab.scene.noise_fields, the 2d generators in
fxlab.scene.patterns and the cube environments in fxlab.scene.environments; this module
re-exports them all and holds the generator table that parses effect.yaml arguments.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.environments import (
    DEFAULT_SOFTBOXES,
    SoftBox,
    env_room,
    env_studio,
    room_radiance,
    studio_radiance,
)
from fxlab.scene.hair_generators import gen_hair_strands, gen_head_rig, gen_marschner_m, gen_marschner_n
from fxlab.scene.heightfields import generate_field
from fxlab.scene.mesh import ArgReader, SceneError, unknown_name_message
from fxlab.scene.noise_fields import (
    U32,
    fbm,
    gradient_noise,
    hash_u32,
    octave_frequencies,
    texel_grid,
    value_noise,
    veins_field,
)
from fxlab.scene.patterns import (
    checker,
    constant,
    noise,
    normal_from_height,
    ramp,
    to_channels,
    veins,
)

__all__ = [
    "DEFAULT_SOFTBOXES",
    "F32",
    "F64",
    "MAX_SIZE",
    "TEXTURE_GENERATORS",
    "U32",
    "SoftBox",
    "checker",
    "constant",
    "env_room",
    "env_studio",
    "fbm",
    "generate_texture",
    "gradient_noise",
    "hash_u32",
    "is_cube_generator",
    "noise",
    "normal_from_height",
    "octave_frequencies",
    "ramp",
    "room_radiance",
    "studio_radiance",
    "texel_grid",
    "to_channels",
    "value_noise",
    "veins",
    "veins_field",
]

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]

MAX_SIZE = 8192


def _size2(r: ArgReader, key: str, default: int | tuple[int, int]) -> tuple[int, int]:
    d = (default, default) if isinstance(default, int) else default
    if r.has(key) and not isinstance(r.raw(key), Sequence | np.ndarray):
        n = r.integer(key, d[0], lo=1, hi=MAX_SIZE)
        return n, n
    w, h = r.ints(key, d, 2, lo=1)
    if w > MAX_SIZE or h > MAX_SIZE:
        raise r.error(key, f"must be at most {MAX_SIZE}, got {[w, h]}")
    return w, h


def _color(r: ArgReader, key: str, default: Sequence[float]) -> tuple[float, ...]:
    return r.vec(key, default, (1, 2, 3, 4), scalar=True)


def _gen_constant(r: ArgReader) -> tuple[F32, int]:
    color = _color(r, "color", (1.0, 1.0, 1.0, 1.0))
    size = _size2(r, "size", 1)
    r.finish()
    return constant(color, size), len(color)


def _gen_ramp(r: ArgReader) -> tuple[F32, int]:
    thin = _color(r, "thin", (1.0, 0.75, 0.55))
    thick = _color(r, "thick", (0.45, 0.03, 0.02))
    raw = r.raw("stops", [])
    if not isinstance(raw, Sequence) or isinstance(raw, str):
        raise r.error("stops", f"must be a list of [position, colour], got {raw!r}")
    stops: list[tuple[float, tuple[float, ...]]] = []
    for k, item in enumerate(raw):
        if isinstance(item, str) or not isinstance(item, Sequence) or len(item) != 2:
            raise r.error("stops", f"item {k} must be [position, colour], got {item!r}")
        sub = ArgReader(f"{r.what} stop {k}", {"position": item[0], "color": item[1]})
        stops.append((sub.number("position", 0.0, lo=0.0, hi=1.0), _color(sub, "color", (0.0,))))
    width = r.integer("width", 256, lo=1, hi=MAX_SIZE)
    height = r.integer("height", 1, lo=1, hi=MAX_SIZE)
    r.finish()
    return ramp(thin, thick, stops, width, height), 4


def _gen_checker(r: ArgReader) -> tuple[F32, int]:
    size = _size2(r, "size", 256)
    squares = tuple(r.ints("squares", (8, 8), 2, scalar=True, lo=1))
    a = _color(r, "a", (1.0, 1.0, 1.0))
    b = _color(r, "b", (0.0, 0.0, 0.0))
    r.finish()
    return checker(size, (squares[0], squares[1]), a, b), 4


def _noise_common(r: ArgReader, frequency: int, octaves: int) -> tuple[tuple[int, int], int, int, int]:
    return (
        _size2(r, "size", 256),
        r.integer("frequency", frequency, lo=1, hi=4096),
        r.integer("octaves", octaves, lo=1, hi=12),
        r.integer("seed", 0),
    )


def _gen_noise(r: ArgReader) -> tuple[F32, int]:
    size, freq, octaves, seed = _noise_common(r, 8, 4)
    persistence = r.number("persistence", 0.5, lo=0.0, hi=1.0)
    lacunarity = r.number("lacunarity", 2.0, lo=1.0, hi=8.0)
    kind = r.choice("kind", "gradient", ("gradient", "value"))
    r.finish()
    return noise(size, freq, octaves, persistence, lacunarity, seed, kind), 1


def _gen_veins(r: ArgReader) -> tuple[F32, int]:
    size, freq, octaves, seed = _noise_common(r, 4, 3)
    width = r.number("width", 0.06, positive=True)
    warp = r.number("warp", 0.6, lo=0.0, hi=4.0)
    branches = r.number("branches", 0.6, lo=0.0, hi=1.0)
    r.finish()
    return veins(size, freq, octaves, width, warp, seed, branches), 1


def _gen_normal_from_height(r: ArgReader) -> tuple[F32, int]:
    src = r.raw("height", {"generator": "noise", "args": {}})
    depth = r.number("depth", 0.05)
    wrap = r.choice("wrap", "repeat", ("repeat", "clamp"))
    r.finish()
    if isinstance(src, np.ndarray):
        height = src
    elif isinstance(src, Mapping):
        sub = ArgReader(f"{r.what} height", src)
        name = sub.choice("generator", "noise", [n for n in TEXTURE_GENERATORS if n not in _CUBE_GENERATORS])
        args = sub.raw("args", {})
        sub.finish()
        if not isinstance(args, Mapping):
            raise r.error("height", f"args must be a mapping, got {args!r}")
        height = generate_texture(name, args)
    else:
        raise r.error("height", f"must be {{generator: name, args: {{...}}}} or an array, got {src!r}")
    return normal_from_height(height, depth, wrap), 4


def _gen_env_studio(r: ArgReader) -> tuple[F32, int]:
    size = r.integer("size", 64, lo=1, hi=4096)
    exposure = r.number("exposure", 1.0, lo=0.0)
    top = _color(r, "top", (0.35, 0.37, 0.4))
    horizon = _color(r, "horizon", (0.18, 0.18, 0.2))
    bottom = _color(r, "bottom", (0.04, 0.04, 0.045))
    boxes: list[SoftBox] | tuple[SoftBox, ...] = DEFAULT_SOFTBOXES
    raw = r.raw("boxes")
    if raw is not None:
        if not isinstance(raw, Sequence) or isinstance(raw, str):
            raise r.error("boxes", f"must be a list of soft boxes, got {raw!r}")
        boxes = []
        for k, item in enumerate(raw):
            if not isinstance(item, Mapping):
                raise r.error("boxes", f"item {k} must be a mapping, got {item!r}")
            sub = ArgReader(f"{r.what} box {k}", item)
            direction = sub.vec("direction", (0.0, 1.0, 0.0), 3)
            if np.linalg.norm(direction) == 0:
                raise sub.error("direction", "must not be zero")
            boxes.append(
                SoftBox(
                    direction,
                    sub.vec("size", (30.0, 30.0), 2, scalar=True, positive=True, hi=179.0),
                    sub.number("intensity", 4.0, lo=0.0),
                    _color(sub, "color", (1.0, 1.0, 1.0)),
                    sub.number("softness", 0.15, lo=0.0, hi=1.0),
                )
            )
            sub.finish()
    r.finish()
    return env_studio(size, top, horizon, bottom, boxes, exposure), 4


def _gen_env_room(r: ArgReader) -> tuple[F32, int]:
    size = r.integer("size", 64, lo=1, hi=4096)
    kw: dict[str, object] = {
        "room": r.vec("room", (5.0, 3.0, 5.0), 3, positive=True),
        "eye": r.vec("eye", (0.0, 1.0, 0.0), 3),
        "floor": _color(r, "floor", (0.36, 0.25, 0.17)),
        "wall": _color(r, "wall", (0.62, 0.6, 0.56)),
        "ceiling": _color(r, "ceiling", (0.8, 0.8, 0.8)),
        "light": r.number("light", 5.0, lo=0.0),
        "window": r.flag("window", True),
        "toolbox": r.flag("toolbox", True),
        "toolbox_position": r.vec("toolbox_position", (1.2, 0.0, -1.5), 3),
        "toolbox_size": r.vec("toolbox_size", (0.5, 0.25, 0.22), 3, positive=True),
        "toolbox_color": _color(r, "toolbox_color", (0.75, 0.06, 0.04)),
    }
    r.finish()
    return env_room(size, **kw), 4


def _gen_stack(r: ArgReader) -> tuple[F32, int]:
    """Layers of a 2d_array: each a 2d generator of the same size, padded to the widest channel count."""
    raw = r.raw("layers")
    r.finish()
    if not isinstance(raw, Sequence) or isinstance(raw, str) or not 1 <= len(raw) <= 256:
        raise r.error("layers", f"must be a list of 1-256 {{generator: NAME, args: {{...}}}}, got {raw!r}")
    images = []
    for k, item in enumerate(raw):
        if not isinstance(item, Mapping):
            raise r.error("layers", f"item {k} must be {{generator: NAME, args: {{...}}}}, got {item!r}")
        sub = ArgReader(f"{r.what} layer {k}", item)
        name = sub.choice("generator", "constant", [n for n in TEXTURE_GENERATORS if n not in _CUBE_GENERATORS
                                                    and n != "stack"])  # fmt: skip
        args = sub.raw("args", {})
        sub.finish()
        if not isinstance(args, Mapping):
            raise r.error("layers", f"item {k}: args must be a mapping, got {args!r}")
        images.append(generate_texture(name, args))
    if len({img.shape[:2] for img in images}) != 1:
        raise r.error("layers", f"every layer must have one size, got {[img.shape[1::-1] for img in images]}")
    channels = max(img.shape[2] for img in images)
    return np.stack([to_channels(img, channels) for img in images]), channels


TEXTURE_GENERATORS: dict[str, Callable[[ArgReader], tuple[F32, int]]] = {
    "constant": _gen_constant,
    "ramp": _gen_ramp,
    "checker": _gen_checker,
    "noise": _gen_noise,
    "veins": _gen_veins,
    "normal_from_height": _gen_normal_from_height,
    "env_studio": _gen_env_studio,
    "env_room": _gen_env_room,
    # Height fields for displacement (fxlab.scene.heightfields): `output: height | color`.
    "bricks": lambda r: generate_field("bricks", r),
    "rivets": lambda r: generate_field("rivets", r),
    "rock": lambda r: generate_field("rock", r),
    "stack": _gen_stack,  # [n][h][w][c] for a 2d_array: one 2d generator per layer
}
# Generators of raw float data rather than colours (any range), called with the effect folder
# for those that read files in it (a hairstyle); fxlab.scene.hair_generators documents them.
DATA_TEXTURE_GENERATORS: dict[str, Callable[[ArgReader, Path], tuple[F32, int]]] = {
    "head_rig": gen_head_rig,
    "hair_strands": gen_hair_strands,
    "marschner_m": gen_marschner_m,
    "marschner_n": gen_marschner_n,
}
GENERATOR_FILE_ARGS: dict[str, tuple[str, ...]] = {"hair_strands": ("style",)}
"""Arguments that name a file of the effect folder the generator reads: what else its output depends on."""
_CUBE_GENERATORS = frozenset({"env_studio", "env_room"})


def is_cube_generator(name: str) -> bool:
    """Whether `name` makes a cube map ([6][n][n][c]) rather than a 2d texture."""
    return name in _CUBE_GENERATORS


def generate_texture(name: str, args: Mapping[str, object] | None = None, root: Path | None = None) -> F32:
    """Run texture generator `name` with `args`: float32 [h][w][c] (2d) or [6][n][n][c] (cube).

    `root` is the effect folder, for the generators that read files in it.
    """
    if name in DATA_TEXTURE_GENERATORS:
        data_reader = ArgReader(f"texture generator '{name}'", args)
        data_reader.integer("channels", 4, lo=1, hi=4)
        data, _ = DATA_TEXTURE_GENERATORS[name](data_reader, root or Path.cwd())
        return data
    if name not in TEXTURE_GENERATORS:
        known = [*TEXTURE_GENERATORS, *DATA_TEXTURE_GENERATORS]
        raise SceneError(unknown_name_message("texture generator", str(name), known))
    reader = ArgReader(f"texture generator '{name}'", args)
    # Read channels first so a bad value is reported before any work.
    channels_given = reader.has("channels")
    channels = reader.integer("channels", 4, lo=1, hi=4)
    img, default_channels = TEXTURE_GENERATORS[name](reader)
    return to_channels(img, channels if channels_given else default_channels)

"""GPU textures of every kind fxlab's graph declares, with upload and read-back to numpy.

Read-backs keep GL's texel order: row 0 is v = 0 (the bottom of an image, t = 0 of a cube
face). Image files are flipped at the file boundary (fxlab.imageio), never here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import moderngl
import numpy as np

from fxlab.gl import rawgl
from fxlab.gl.formats import Format, get_format

KINDS = ("2d", "cube", "3d", "depth", "depth_cube", "2d_array")
_COMPARE = {
    "none": "",
    "less_equal": "<=",
    "less": "<",
    "greater": ">",
    "greater_equal": ">=",
    "equal": "==",
    "not_equal": "!=",
    "always": "1",
    "never": "0",
}


@dataclass(eq=False)
class GpuTexture:
    """One GL texture plus what fxlab knows about it."""

    kind: str
    fmt: Format
    size: tuple[int, ...]  # (w, h) for 2d/cube/depth, (w, h, d) for 3d and arrays
    handle: Any  # moderngl.Texture | TextureCube | Texture3D | TextureArray
    mipmaps: bool = False
    label: str = ""
    _gl_target: int = field(default=rawgl.GL_TEXTURE_2D, repr=False)

    @property
    def glo(self) -> int:
        return int(self.handle.glo)

    @property
    def width(self) -> int:
        return self.size[0]

    @property
    def height(self) -> int:
        return self.size[1]

    @property
    def attach_kind(self) -> str:
        """How rawgl attaches this texture: 2d, cube, array or 3d."""
        return {
            "2d": "2d",
            "depth": "2d",
            "cube": "cube",
            "depth_cube": "cube",
            "3d": "3d",
            "2d_array": "array",
        }[self.kind]

    @property
    def faces(self) -> int:
        return 6 if self.kind in ("cube", "depth_cube") else 1

    @property
    def layers(self) -> int:
        return self.size[2] if len(self.size) > 2 else 1

    def use(self, unit: int) -> None:
        self.handle.use(location=unit)

    def binder(self, unit: int) -> Callable[[], None]:
        """`use(unit)` as a call to make later (a replayed frame binds its textures with these)."""
        return partial(self.handle.mglo.use, unit)  # the texture's use(), less moderngl's Python wrapper

    def build_mipmaps(self) -> None:
        if self.mipmaps and not self.fmt.depth:
            self.handle.build_mipmaps()

    def read(self, face: int | None = None) -> np.ndarray:
        """Texel data as float32 (float and depth formats) or uint8 (8-bit formats).

        2d: [h][w][c]; cube: face given -> [h][w][c], else [6][h][w][c] in +X..-Z order;
        3d and arrays: [d][h][w][c].
        """
        w, h = self.size[0], self.size[1]
        c = self.fmt.components
        if self.kind in ("cube", "depth_cube"):
            if face is None:
                return np.stack([self.read(f) for f in range(6)])
            raw = self.handle.read(face)
            return self._decode(raw, (h, w, c))
        if self.kind in ("3d", "2d_array"):
            return self._decode(self.handle.read(), (self.size[2], h, w, c))
        return self._decode(self.handle.read(), (h, w, c))

    def _decode(self, raw: bytes, shape: tuple[int, ...]) -> np.ndarray:
        if self.fmt.depth:
            return np.frombuffer(raw, dtype=np.float32).reshape(shape).copy()
        dtype = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}[self.fmt.dtype]
        arr = np.frombuffer(raw, dtype=dtype).reshape(shape)
        return arr.astype(np.float32) if dtype == np.float16 else arr.copy()

    def write(self, data: np.ndarray, face: int | None = None) -> None:
        """Upload texels in the layout read() returns (floats for float formats, 0..1 or uint8 for 8-bit)."""
        arr = _encode(np.asarray(data), self.fmt)
        if self.kind in ("cube", "depth_cube"):
            if face is None:
                for f in range(6):
                    self.handle.write(f, _encode(np.asarray(data)[f], self.fmt).tobytes())
            else:
                self.handle.write(face, arr.tobytes())
        else:
            self.handle.write(arr.tobytes())
        self.build_mipmaps()

    def raw_size(self) -> int:
        """Bytes of a 2d texture's level 0 as read_raw gives them."""
        return self.size[0] * self.size[1] * self.fmt.bytes_per_texel

    def read_raw(self) -> bytes:
        """A 2d texture's level 0 as GL stores it (no conversion): what write_raw puts back bit for bit."""
        if self.kind not in ("2d", "depth"):
            raise ValueError(f"texture '{self.label}': raw texels only for 2d textures, not {self.kind}")
        return bytes(self.handle.read())

    def write_raw(self, data: bytes) -> None:
        """Replace a 2d texture's level 0 with bytes read_raw gave (of a texture of the same size and format)."""
        if self.kind != "2d" or len(data) != self.raw_size():
            raise ValueError(f"texture '{self.label}': {len(data)} raw bytes for a {self.kind} of {self.raw_size()}")
        self.handle.write(data)
        self.build_mipmaps()

    def write_cube_levels(self, levels: list[np.ndarray]) -> None:
        """Upload a cube with its own mip chain (level m is [6][n >> m][n >> m][4] floats), not a built one."""
        if self.kind != "cube" or not self.mipmaps or self.fmt.components != 4:
            raise ValueError(f"texture '{self.label}': own mip levels need an rgba cube with mipmaps")
        self.write(levels[0])  # allocates every level (build_mipmaps); the prefiltered ones replace them
        for level, data in enumerate(levels[1:], start=1):
            for face in range(6):
                rawgl.write_cube_level(self.glo, face, level, np.asarray(data[face]))

    def release(self) -> None:
        self.handle.release()


def _encode(arr: np.ndarray, fmt: Format) -> np.ndarray:
    if fmt.dtype == "f1":
        if arr.dtype != np.uint8:
            arr = np.clip(np.rint(np.asarray(arr, dtype=np.float64) * 255.0), 0, 255).astype(np.uint8)
        return np.ascontiguousarray(arr)
    if fmt.dtype == "f2":
        return np.ascontiguousarray(arr.astype(np.float16))
    return np.ascontiguousarray(arr.astype(np.float32))


def create_texture(
    ctx: moderngl.Context,
    kind: str,
    format_name: str,
    size: tuple[int, ...],
    *,
    filter: str = "linear",
    wrap: str = "clamp",
    mipmaps: bool = False,
    compare: str = "none",
    label: str = "",
) -> GpuTexture:
    """Allocate a texture; contents start as zeros (depth as 1.0 after the first clear)."""
    if kind not in KINDS:
        raise ValueError(f"unknown texture kind '{kind}' (valid: {', '.join(KINDS)})")
    fmt = get_format(format_name)
    if fmt.depth != kind.startswith("depth"):
        raise ValueError(f"format '{format_name}' does not fit a '{kind}' texture")
    want = 3 if kind in ("3d", "2d_array") else 2
    if len(size) < want or any(int(v) < 1 for v in size[:want]):
        raise ValueError(f"a {kind} texture needs {want} sides of at least 1 pixel, got {tuple(size)}")
    w, h = int(size[0]), int(size[1])
    target = rawgl.GL_TEXTURE_2D
    handle: Any
    if kind == "2d":
        handle = ctx.texture((w, h), fmt.components, dtype=fmt.dtype)
    elif kind == "depth":
        handle = ctx.depth_texture((w, h))
        if fmt.gl_internal:
            rawgl.make_depth32f_storage(handle.glo, w, h)
    elif kind == "cube":
        handle = ctx.texture_cube((w, h), fmt.components, dtype=fmt.dtype)
        target = rawgl.GL_TEXTURE_CUBE_MAP
    elif kind == "depth_cube":
        handle = ctx.depth_texture_cube((w, h))
        target = rawgl.GL_TEXTURE_CUBE_MAP
        if fmt.gl_internal:
            rawgl.make_depth32f_storage(handle.glo, w, h, cube=True)
    elif kind == "3d":
        handle = ctx.texture3d((w, h, int(size[2])), fmt.components, dtype=fmt.dtype)
        target = rawgl.GL_TEXTURE_3D
    else:
        handle = ctx.texture_array((w, h, int(size[2])), fmt.components, dtype=fmt.dtype)
        target = rawgl.GL_TEXTURE_2D_ARRAY
    tex = GpuTexture(kind, fmt, tuple(int(s) for s in size), handle, mipmaps, label, target)
    configure_sampling(tex, filter=filter, wrap=wrap, compare=compare)
    return tex


def configure_sampling(tex: GpuTexture, *, filter: str, wrap: str, compare: str = "none") -> None:
    handle = tex.handle
    if tex.fmt.depth:
        handle.compare_func = _COMPARE.get(compare, "")
    lin = filter == "linear"
    if tex.mipmaps and not tex.fmt.depth:
        handle.filter = (
            moderngl.LINEAR_MIPMAP_LINEAR if lin else moderngl.NEAREST_MIPMAP_NEAREST,
            moderngl.LINEAR if lin else moderngl.NEAREST,
        )
    else:
        handle.filter = (moderngl.LINEAR, moderngl.LINEAR) if lin else (moderngl.NEAREST, moderngl.NEAREST)
    if tex.kind in ("cube", "depth_cube"):
        return  # cube maps always clamp; seamless filtering is context state
    if wrap == "mirror":
        rawgl.set_mirrored_wrap(tex._gl_target, tex.glo)
        return
    rep = wrap == "repeat"
    handle.repeat_x = rep
    handle.repeat_y = rep
    if tex.kind == "3d":
        handle.repeat_z = rep

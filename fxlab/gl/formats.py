"""Texture formats fxlab supports, and what GL needs to know about each."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Format:
    name: str
    components: int
    dtype: str  # moderngl dtype: f1 (unorm8), f2 (half), f4 (float)
    bytes_per_texel: int
    depth: bool = False
    gl_internal: int = 0  # only where moderngl's default is not what we want

    @property
    def is_float(self) -> bool:
        return self.dtype in ("f2", "f4")


FORMATS: dict[str, Format] = {
    "r8": Format("r8", 1, "f1", 1),
    "rg8": Format("rg8", 2, "f1", 2),
    "rgba8": Format("rgba8", 4, "f1", 4),
    "r16f": Format("r16f", 1, "f2", 2),
    "rg16f": Format("rg16f", 2, "f2", 4),
    "rgba16f": Format("rgba16f", 4, "f2", 8),
    "r32f": Format("r32f", 1, "f4", 4),
    "rg32f": Format("rg32f", 2, "f4", 8),
    "rgba32f": Format("rgba32f", 4, "f4", 16),
    "depth24": Format("depth24", 1, "f4", 4, depth=True),
    "depth32f": Format("depth32f", 1, "f4", 4, depth=True, gl_internal=0x8CAC),
}


def get_format(name: str) -> Format:
    try:
        return FORMATS[name]
    except KeyError:
        raise ValueError(f"unknown texture format '{name}' (valid: {', '.join(FORMATS)})") from None

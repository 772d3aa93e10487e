"""Size limits on what fxlab reads or allocates, each with the one way to raise it.

A hostile or mistaken input (a 50 MB shader, a sphere of 100000² segments, a 30000² image)
must end in a message, not in minutes of work and gigabytes of memory. Every limit has a
default sized far above what a real effect needs, and an environment variable that raises
it for the rare user who needs more; the message names both.
"""

from __future__ import annotations

import os
from dataclasses import dataclass


class LimitError(ValueError):
    """An input over one of fxlab's size limits; the message names the limit and how to raise it."""


@dataclass(frozen=True)
class Limit:
    """One cap: `what` it counts, its default and the variable that overrides it."""

    what: str
    default: int
    env: str

    @property
    def value(self) -> int:
        """The default, or a positive integer from the environment variable."""
        raw = os.environ.get(self.env, "").strip().replace("_", "")
        if raw.isdigit() and int(raw) > 0:
            return int(raw)
        return self.default

    def message(self, subject: str, actual: int) -> str:
        return (
            f"{subject} is {actual:,} {self.what}, over the limit of {self.value:,} "
            f"(set {self.env} to raise it)"
        )

    def check(self, subject: str, actual: int) -> None:
        """Raise LimitError when `actual` is over the limit."""
        if actual > self.value:
            raise LimitError(self.message(subject, actual))


SHADER_BYTES = Limit("bytes", 1_000_000, "FXLAB_MAX_SHADER_BYTES")
"""One shader or include file (the same size as YAML's limit)."""

EXPANDED_SHADER_BYTES = Limit("bytes after expanding includes", 8_000_000, "FXLAB_MAX_EXPANDED_SHADER_BYTES")
"""One pass's shader after every include is spliced in (repeated unguarded includes multiply)."""

INCLUDE_DEPTH = Limit("levels of nested #include", 64, "FXLAB_MAX_INCLUDE_DEPTH")
"""Include chains deeper than this are almost surely a mistake (and recursion has limits)."""

INCLUDES = Limit("#include directives expanded", 10_000, "FXLAB_MAX_INCLUDES")
"""Per shader: a file included many times without a guard multiplies (8 includes of 8 of 8...)."""

MESH_VERTICES = Limit("vertices", 4_000_000, "FXLAB_MAX_MESH_VERTICES")
"""One generated or loaded mesh (4M vertices is about 130 MB of attributes)."""

MESH_FILE_BYTES = Limit("bytes", 256_000_000, "FXLAB_MAX_MESH_FILE_BYTES")
"""One OBJ/glTF/GLB file (trimesh reads it whole, several times its size in memory)."""

ARRAY_VALUES = Limit("values", 4 * 16384 * 16384, "FXLAB_MAX_ARRAY_VALUES")
"""One .npy texture: as many values as a 16384² RGBA image (a 3d volume is counted the same way)."""

IMAGE_PIXELS = Limit("pixels", 16384 * 16384, "FXLAB_MAX_IMAGE_PIXELS")
"""One image file; 16384 per side is fxlab's limit on any target (graph.spec.MAX_SIDE)."""

HDRI_FILE_BYTES = Limit("bytes", 512_000_000, "FXLAB_MAX_HDRI_FILE_BYTES")
"""An environment image (.hdr, .exr) read into a cube map: checked before it is decoded."""

TEXT_INPUT_BYTES = Limit("bytes", 1_000_000, "FXLAB_MAX_INPUT_BYTES")
"""Other text files fxlab reads whole (a shader given to `fxlab lift`, engine files to import)."""

UNIFORM_ARRAY_ELEMENTS = Limit("elements", 16_384, "FXLAB_MAX_UNIFORM_ARRAY")
"""One uniform array that becomes a parameter: far above what GL lets a shader declare (a few
thousand vec4s), so only a typo or a hostile shader reaches it; a billion would take minutes
and gigabytes of defaults before GL said no."""

"""The designer's own HDRI as an effect's environment cube (`fxlab render --env`, preset `environments:`).

An override turns one input cube resource of effect.yaml (such as the suit's `env`, made by
`generator: env_studio`) into `generator: equirect` with the file, rotation and intensity:
fxlab.scene.hdri converts the equirect image and the runtime uploads its roughness-prefiltered
chain as the cube's mip levels. The cube keeps its name, so every pass that samples it (the
reflection, the background) sees the HDRI. Size: the override's, else the cube's own `size`
argument, else 128.

Folder rule (as for meshes, fxlab.app.mesh_override): the sandbox guards files an effect names;
an override is the user's own file and may lie anywhere. What applies: the .hdr/.exr suffixes,
the file-bytes and pixel limits (fxlab.limits) and the cube size limit.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from fxlab.effects import Effect
from fxlab.scene.equirect import MAX_CUBE_SIZE
from fxlab.scene.hdri import SUFFIXES

DEFAULT_SIZE = 128


class EnvOverrideError(ValueError):
    """An override names no environment cube of the effect, or a file that is no HDRI format."""


@dataclass(frozen=True)
class EnvOverride:
    """One cube resource drawn from an HDRI file."""

    file: str
    rotation: float = 0.0  # degrees about +Y, counter-clockwise seen from above
    intensity: float = 1.0
    size: int | None = None  # cube face side (a power of two); None: the cube's own

    def as_data(self) -> dict[str, object]:
        """The preset form: only what differs from the defaults besides the file."""
        out: dict[str, object] = {"file": self.file}
        if self.rotation:
            out["rotation"] = self.rotation
        if self.intensity != 1.0:
            out["intensity"] = self.intensity
        if self.size is not None:
            out["size"] = self.size
        return out


def environment_cubes(effect: Effect) -> list[str]:
    """The input cube resources of the effect (file or generator): what an HDRI can replace."""
    return [name for name, res in effect.spec.resources.items() if res.kind == "cube" and res.is_input]


def parse_override(where: str, raw: object) -> EnvOverride:
    """An override from a path string or {file, rotation, intensity, size}; EnvOverrideError names the field."""
    if isinstance(raw, str):
        raw = {"file": raw}
    if not isinstance(raw, Mapping):
        raise EnvOverrideError(f"{where} must be a file path or {{file: x.hdr, rotation: 90, intensity: 1}}")
    unknown = sorted(set(map(str, raw)) - {"file", "rotation", "intensity", "size"})
    if unknown:
        raise EnvOverrideError(f"{where}: unknown key(s) {', '.join(unknown)}; known: file, rotation, intensity, size")
    file = raw.get("file")
    if not isinstance(file, str) or not file.strip():
        raise EnvOverrideError(f"{where}.file must be a file path, not {file!r}")

    def number(key: str, default: float, lo: float | None = None) -> float:
        v = raw.get(key, default)
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or (lo is not None and v < lo):
            raise EnvOverrideError(f"{where}.{key} must be a finite number{f' >= {lo:g}' if lo is not None else ''}, "
                                   f"not {v!r}")
        return float(v)

    size = raw.get("size")
    if size is not None and (isinstance(size, bool) or not isinstance(size, int) or not 1 <= size <= MAX_CUBE_SIZE
                             or size & (size - 1)):
        raise EnvOverrideError(f"{where}.size must be a power of two in 1..{MAX_CUBE_SIZE}, not {size!r}")
    return EnvOverride(file, number("rotation", 0.0), number("intensity", 1.0, 0.0), size)


def check_override(effect: Effect, resource: str, override: EnvOverride) -> None:
    """Raise EnvOverrideError when `resource` is no input cube of the effect or the file no HDRI format."""
    cubes = environment_cubes(effect)
    if resource not in cubes:
        valid = ", ".join(cubes) or "none (this effect declares no environment cube)"
        what = "is not an environment cube" if resource in effect.spec.resources else "is not a resource"
        raise EnvOverrideError(f"{resource!r} {what} of {effect.name}; its environment cubes: {valid}")
    if Path(override.file).suffix.lower() not in SUFFIXES:
        raise EnvOverrideError(f"environment file {override.file}: unsupported format '{Path(override.file).suffix}'; "
                               f"supported: {', '.join(SUFFIXES)}")


def env_file(effect: Effect, path: str) -> Path:
    """Where an override's path points: absolute, or relative to the effect folder (like mesh overrides)."""
    p = Path(path).expanduser()
    return p if p.is_absolute() else effect.root / p


def with_environments(effect: Effect, overrides: Mapping[str, EnvOverride]) -> Effect:
    """The effect with each overridden cube made from its HDRI file (prefiltered mip levels)."""
    if not overrides:
        return effect
    resources = dict(effect.spec.resources)
    for name, ov in overrides.items():
        check_override(effect, name, ov)
        res = resources[name]
        own = res.args.get("size") if res.generator else None
        size = ov.size or (own if isinstance(own, int) and own >= 1 and not own & (own - 1) else DEFAULT_SIZE)
        args = {"file": str(env_file(effect, ov.file)), "size": min(size, MAX_CUBE_SIZE),
                "rotation": ov.rotation, "intensity": ov.intensity}
        fmt = res.format if res.format in ("rgba16f", "rgba32f") else "rgba16f"
        resources[name] = dataclasses.replace(res, file=None, generator="equirect", args=args, mipmaps=True,
                                              format=fmt)
    spec = dataclasses.replace(effect.spec, resources=resources)
    return dataclasses.replace(effect, spec=spec)

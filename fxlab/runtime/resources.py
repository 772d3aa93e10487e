"""GPU resources of a compiled plan: targets (pooled), inputs from files and generators, meshes."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fxlab import imageio
from fxlab.gl.formats import get_format
from fxlab.gl.textures import GpuTexture, create_texture
from fxlab.graph.plan import Plan
from fxlab.graph.spec import MeshSpec, ResourceSpec
from fxlab.scene.loaders import load_mesh
from fxlab.scene.mesh import MeshData
from fxlab.scene.primitives import generate
from fxlab.scene.textures import generate_texture
from fxlab.scene.transforms import model_matrix

MAX_TARGET_SIDE = 16384


class ResourceError(Exception):
    """A resource that cannot be created (bad file, impossible size); names the resource."""


def texture_size(res: ResourceSpec, output: tuple[int, int]) -> tuple[int, ...]:
    size = tuple(int(s) for s in res.size.resolve(output))
    if res.kind == "2d_array" and len(size) == 2:
        size = (*size, max(1, res.layers))
    if res.kind in ("cube", "depth_cube") and len(size) == 2 and size[0] != size[1]:
        raise ResourceError(f"resource '{res.name}': cube faces must be square, got {size[0]}x{size[1]}")
    if any(s < 1 or s > MAX_TARGET_SIDE for s in size):
        raise ResourceError(f"resource '{res.name}': size {size} is outside 1..{MAX_TARGET_SIDE}")
    return size


def allocate(ctx: Any, res: ResourceSpec, size: tuple[int, ...]) -> GpuTexture:
    return create_texture(
        ctx, res.kind, res.format, size, filter=res.filter, wrap=res.wrap,
        mipmaps=res.mipmaps, compare=res.compare, label=res.name,
    )


def _fit_components(data: np.ndarray, components: int) -> np.ndarray:
    """Pad (alpha = 1, others 0) or trim the last axis to the format's channel count."""
    have = data.shape[-1]
    if have == components:
        return data
    if have > components:
        return data[..., :components]
    pad_shape = (*data.shape[:-1], components - have)
    pad = np.zeros(pad_shape, dtype=data.dtype)
    if components == 4:
        pad[..., -1] = 1.0
    return np.concatenate([data, pad], axis=-1)


def load_input(ctx: Any, res: ResourceSpec, root: Path) -> GpuTexture:
    """An input resource from its files or generator, uploaded once."""
    fmt = get_format(res.format)
    try:
        data = _input_data(res, root, fmt.components)
    except (OSError, ValueError) as exc:
        raise ResourceError(f"resource '{res.name}' (effect.yaml:{res.line}): {exc}") from None
    data = _fit_components(np.asarray(data, dtype=np.float32), fmt.components)
    if res.kind in ("cube", "depth_cube"):
        size: tuple[int, ...] = (data.shape[2], data.shape[1])
    elif res.kind in ("3d", "2d_array"):
        size = (data.shape[2], data.shape[1], data.shape[0])
    else:
        size = (data.shape[1], data.shape[0])
    tex = allocate(ctx, res, size)
    tex.write(data)
    return tex


def _input_data(res: ResourceSpec, root: Path, components: int) -> np.ndarray:
    if res.generator:
        return generate_texture(res.generator, {**res.args, "channels": components})
    files = [root / f for f in (res.file or ())]
    if res.kind in ("cube", "depth_cube"):
        if len(files) == 6:
            return np.stack([imageio.load_cube_face(f, components) for f in files])
        return imageio.load_cross(files[0], components)
    path = files[0]
    if path.suffix == ".npy":
        arr = np.load(path, allow_pickle=False)
        spatial = 3 if res.kind in ("3d", "2d_array") else 2
        if arr.ndim == spatial:
            arr = arr[..., None]
        if arr.ndim != spatial + 1:
            raise ValueError(f"{path.name}: expected a {spatial}-d array (+ channels), got shape {arr.shape}")
        return np.asarray(arr, dtype=np.float32)
    return imageio.load_image(path, components)


@dataclass(eq=False)
class SceneMesh:
    name: str
    data: MeshData
    model: np.ndarray
    geometry: Any  # fxlab.gl.draw.Geometry


def build_mesh(spec: MeshSpec, root: Path) -> tuple[MeshData, np.ndarray]:
    data = load_mesh(root / spec.file) if spec.file else generate(spec.generator or "", spec.args)
    return data, model_matrix(spec.translate, spec.rotate, spec.scale)


def plan_bytes(plan: Plan, output: tuple[int, int]) -> int:
    return sum(r.byte_size(output) for r in plan.resources.values())

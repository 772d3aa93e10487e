"""The `distmap` input of the render graph: a 3d resource built from a heightmap on first use.

```yaml
resources:
  dist: {kind: 3d, format: r8, generator: distmap, wrap: repeat,
         args: {height: {generator: bricks, args: {rows: 8}}, depth: 16}}
  cliff: {kind: 3d, format: r16f, generator: distmap, args: {height: textures/cliff.png, depth: 32}}
```

`height` is a heightmap file relative to the effect folder (PNG 8/16-bit or .npy) or a
nested 2d texture generator (its first channel), or a list of those: their volumes are then
stacked along the depth, layer 0 at the bottom (one sampler for several height fields, see
trace.glsl's volumeLayer); `depth` is D of each (2-256, default 16); `tile`
(default: true when the resource wraps with repeat) builds a volume that continues across
the wrap; `exact` uses scipy's EDT. The volume is cached beside the effect (fxlab.distmap.cache).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from fxlab.distmap.build import DistmapError, build_volume, check_depth, check_height
from fxlab.distmap.cache import cached_volume, volume_key
from fxlab.distmap.heightmap import load_heightmap
from fxlab.scene.mesh import ArgReader, SceneError

GENERATOR = "distmap"


@dataclass(frozen=True)
class VolumeRequest:
    """What a `distmap` resource asks for, parsed and checked: one heightmap per layer."""

    heights: tuple[NDArray[np.float64], ...]
    depth: int
    tile: bool
    exact: bool


def height_files(args: Mapping[str, object]) -> list[str]:
    """The heightmap files a distmap resource reads (live reload watches them)."""
    h = args.get("height")
    items = h if isinstance(h, list | tuple) else [h]
    return [x for x in items if isinstance(x, str)]


def _height(r: ArgReader, src: object, root: Path) -> NDArray[np.float64]:
    from fxlab.scene.textures import generate_texture

    if isinstance(src, str) and src:
        return load_heightmap(root / src)
    if isinstance(src, Mapping):
        sub = ArgReader(f"texture generator '{GENERATOR}' height", src)
        name = sub.raw("generator")
        sub_args = sub.raw("args", {})
        sub.finish()
        if not isinstance(name, str) or not isinstance(sub_args, Mapping):
            raise r.error("height", "must be {generator: NAME, args: {...}}")
        return check_height(generate_texture(name, {**sub_args, "channels": 1}))
    raise r.error("height", f"must be a heightmap file or {{generator: NAME, args: {{...}}}} (or a list), got {src!r}")


def parse_request(args: Mapping[str, object], root: Path, wrap: str) -> VolumeRequest:
    r = ArgReader(f"texture generator '{GENERATOR}'", args, ignore=("channels",))
    src = r.raw("height")
    depth = r.integer("depth", 16, lo=2, hi=256)
    tile = r.flag("tile", wrap == "repeat")
    exact = r.flag("exact", False)
    r.finish()
    sources = list(src) if isinstance(src, list | tuple) else [src]
    if not 1 <= len(sources) <= 64:
        raise r.error("height", f"a list of heightmaps must have 1-64 entries, got {len(sources)}")
    heights = tuple(_height(r, s, root) for s in sources)
    if len({h.shape for h in heights}) != 1:
        raise r.error("height", f"stacked heightmaps must have one size, got {[h.shape[::-1] for h in heights]}")
    check_depth(depth * len(heights), heights[0].shape)
    return VolumeRequest(heights, depth, tile, exact)


def distance_input(args: Mapping[str, object], root: Path, wrap: str) -> NDArray[np.float32]:
    """[n·d][h][w][1] distance volume(s) for a `distmap` resource, each from the cache or built."""
    try:
        req = parse_request(args, root, wrap)
        layers = []
        for height in req.heights:
            key = volume_key(height, req.depth, req.tile, req.exact)
            shape = (req.depth, height.shape[0], height.shape[1])
            vol, _ = cached_volume(root, key, shape, partial(build_volume, height, req.depth, tile=req.tile,
                                                             exact=req.exact))  # fmt: skip
            layers.append(vol)
    except (DistmapError, SceneError) as exc:
        raise ValueError(str(exc)) from None
    return np.concatenate(layers, axis=0)[..., None]

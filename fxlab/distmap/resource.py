"""The `distmap` input of the render graph: a 3d resource built from a heightmap on first use.

```yaml
resources:
  dist: {kind: 3d, format: r8, generator: distmap, wrap: repeat,
         args: {height: {generator: bricks, args: {rows: 8}}, depth: 16}}
  cliff: {kind: 3d, format: r16f, generator: distmap, args: {height: textures/cliff.png, depth: 32}}
```

`height` is a heightmap file relative to the effect folder (PNG 8/16-bit or .npy) or a
nested 2d texture generator (its first channel); `depth` is D (2-256, default 16); `tile`
(default: true when the resource wraps with repeat) builds a volume that continues across
the wrap; `exact` uses scipy's EDT. The volume is cached beside the effect (fxlab.distmap.cache).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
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
    """What a `distmap` resource asks for, parsed and checked."""

    height: NDArray[np.float64]
    depth: int
    tile: bool
    exact: bool
    source: str  # the file or generator, for messages


def height_file(args: Mapping[str, object]) -> str | None:
    """The heightmap file a distmap resource reads, if any (live reload watches it)."""
    h = args.get("height")
    return h if isinstance(h, str) else None


def parse_request(args: Mapping[str, object], root: Path, wrap: str) -> VolumeRequest:
    from fxlab.scene.textures import generate_texture

    r = ArgReader(f"texture generator '{GENERATOR}'", args, ignore=("channels",))
    src = r.raw("height")
    depth = r.integer("depth", 16, lo=2, hi=256)
    tile = r.flag("tile", wrap == "repeat")
    exact = r.flag("exact", False)
    r.finish()
    if isinstance(src, str) and src:
        height = load_heightmap(root / src)
        source = src
    elif isinstance(src, Mapping):
        sub = ArgReader(f"texture generator '{GENERATOR}' height", src)
        name = sub.raw("generator")
        sub_args = sub.raw("args", {})
        sub.finish()
        if not isinstance(name, str) or not isinstance(sub_args, Mapping):
            raise r.error("height", "must be {generator: NAME, args: {...}}")
        height = check_height(generate_texture(name, {**sub_args, "channels": 1}))
        source = f"generator '{name}'"
    else:
        raise r.error("height", f"must be a heightmap file or {{generator: NAME, args: {{...}}}}, got {src!r}")
    check_depth(depth, height.shape)
    return VolumeRequest(height, depth, tile, exact, source)


def distance_input(args: Mapping[str, object], root: Path, wrap: str) -> NDArray[np.float32]:
    """[d][h][w][1] distance volume for a `distmap` resource, from the cache or freshly built."""
    try:
        req = parse_request(args, root, wrap)
        key = volume_key(req.height, req.depth, req.tile, req.exact)
        shape = (req.depth, *req.height.shape)
        vol, _ = cached_volume(root, key, (shape[0], shape[1], shape[2]),
                               lambda: build_volume(req.height, req.depth, tile=req.tile, exact=req.exact))
    except (DistmapError, SceneError) as exc:
        raise ValueError(str(exc)) from None
    return vol[..., None]

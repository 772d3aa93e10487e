"""Distance volumes for displacement mapping (TECHNIQUES §2, docs/displacement.md).

What the package offers: `build_volume` (heightmap to a [d][h][w] distance volume, Danielsson
propagation or the exact EDT, optionally tiled), `load_heightmap` (8/16-bit PNG, .npy), the
content-hash cache beside an effect (`cache`), the `distmap` input of the render graph
(`resource.distance_input`), the numpy tracer that is the oracle of effects/displacement's
trace.glsl (`trace`), and the `fxlab distmap` command (`command`). Pure numpy; no GL.
"""

from fxlab.distmap.build import DistmapError, build_volume
from fxlab.distmap.heightmap import load_heightmap

__all__ = ["DistmapError", "build_volume", "load_heightmap"]

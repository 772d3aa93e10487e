"""`fxlab distmap`: a heightmap to a distance volume `.npy` [d][h][w] float32 (docs/displacement.md).

The file is what a `kind: 3d` resource with `file: x.npy` loads (format r8, r16f or r32f is
chosen there); effects can also declare `generator: distmap` and let fxlab build and cache
the volume itself. Bad input ends in one message and exit code 2; an existing output is
kept unless --force.
"""

from __future__ import annotations

import argparse
import io
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

if TYPE_CHECKING:  # numpy and the builders load when the command runs, not for `fxlab --help`
    import numpy as np


class ProgressBar:
    """A one-line progress bar on stderr that appears only once a build has run for `after` seconds."""

    def __init__(self, label: str, stream: TextIO | None = None, after: float = 1.0, width: int = 30) -> None:
        self.label, self.stream, self.after, self.width = label, stream or sys.stderr, after, width
        self.start = time.perf_counter()
        self.shown = False
        self.percent = -1

    def __call__(self, done: int, total: int) -> None:
        elapsed = time.perf_counter() - self.start
        if elapsed < self.after and done < total:
            return
        if not self.shown and done == total and elapsed < self.after:
            return  # finished before it was worth a bar
        percent = 100 * done // max(total, 1)
        if percent == self.percent:
            return  # redraw once per percent
        self.shown, self.percent = True, percent
        filled = round(self.width * done / max(total, 1))
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {percent:3d}% {elapsed:5.1f} s")
        if done == total:
            self.stream.write("\n")
        self.stream.flush()


def _height(args: argparse.Namespace) -> np.ndarray:
    import numpy as np

    from fxlab.distmap.build import DistmapError
    from fxlab.distmap.heightmap import load_heightmap

    if args.generator:
        from fxlab.scene.textures import generate_texture

        return np.asarray(generate_texture(args.generator, {"size": args.size, "channels": 1})[..., 0], np.float64)
    if not args.heightmap:
        raise DistmapError("give a heightmap file (PNG 8/16-bit or .npy) or --generator NAME")
    return load_heightmap(Path(args.heightmap))


def cmd_distmap(args: argparse.Namespace) -> int:
    import numpy as np

    from fxlab.atomic import atomic_write_bytes
    from fxlab.distmap.build import DistmapError, build_volume, danielsson, exact_distance, solid_voxels
    from fxlab.scene.mesh import SceneError

    out = Path(args.out)
    if out.suffix != ".npy":
        print(f"fxlab distmap: --out must name a .npy file, got '{out}'", file=sys.stderr)
        return 2
    if out.exists() and not args.force:
        print(f"fxlab distmap: {out} exists; pass --force to replace it", file=sys.stderr)
        return 2
    try:
        height = _height(args)
        start = time.perf_counter()
        progress = None if args.quiet else ProgressBar(f"distmap {height.shape[1]}x{height.shape[0]}x{args.depth}")
        vol = build_volume(height, args.depth, tile=args.tile, exact=args.exact, progress=progress)
        seconds = time.perf_counter() - start
        line = (f"{vol.shape[2]}x{vol.shape[1]}x{vol.shape[0]} volume ({'exact EDT' if args.exact else 'Danielsson'}"
                f"{', tiled' if args.tile else ''}) in {seconds:.2f} s")  # fmt: skip
        if args.check and not args.exact:
            solid = solid_voxels(np.tile(height, (3, 3)) if args.tile else height, args.depth)
            diff = danielsson(solid) - exact_distance(solid)
            line += (f"; against the exact EDT: max {diff.max():.3f} voxel, min {diff.min():.3f}, "
                     f"{100 * np.mean(np.abs(diff) < 1e-9):.2f}% identical")  # fmt: skip
    except (DistmapError, SceneError) as exc:
        print(f"fxlab distmap: {exc}", file=sys.stderr)
        return 2
    buffer = io.BytesIO()
    np.save(buffer, vol, allow_pickle=False)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(out, buffer.getvalue())
    except OSError as exc:
        print(f"fxlab distmap: cannot write {out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(f"wrote {out}: {line}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add `distmap` to the fxlab command line."""
    p = subparsers.add_parser("distmap", help="build a distance volume (.npy) from a heightmap",
                              description="Heightmap (PNG 8/16-bit or .npy floats, or a height-field "
                                          "generator) to a W x H x D distance volume for displacement "
                                          "(docs/displacement.md).")  # fmt: skip
    p.add_argument("heightmap", nargs="?", help="PNG (8 or 16 bit), float EXR or .npy [h][w] heights in 0..1")
    p.add_argument("--generator", choices=("bricks", "rivets", "rock"), help="use a height-field generator instead")
    p.add_argument("--size", type=int, default=256, help="generator size in texels (default 256)")
    p.add_argument("--depth", "-D", type=int, default=16, help="volume depth D (default 16)")
    p.add_argument("--tile", action="store_true", help="the map tiles: distances continue across the wrap")
    p.add_argument("--exact", action="store_true", help="scipy's exact EDT instead of Danielsson propagation")
    p.add_argument("--check", action="store_true", help="also report the difference to the exact EDT")
    p.add_argument("--out", "-o", required=True, help="output .npy file ([d][h][w] float32)")
    p.add_argument("--force", action="store_true", help="replace an existing output file")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_distmap)

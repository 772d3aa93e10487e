"""`fxlab snapshot --sheet`: golden, candidate and difference of every case on one contact sheet.

One row per case: the golden as blessed, this run's render, and their per-channel difference
scaled by DIFF_GAIN (black where they agree), each labelled; a case without a golden or
without a render shows an empty tile that says so.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from fxlab import imageio
from fxlab.sweep.sheet import Sheet, Tile, contact_sheet
from fxlab.testing.compare import difference
from fxlab.testing.golden import Outcome, load_golden

DIFF_GAIN = 4


def _blank(like: np.ndarray | None) -> np.ndarray:
    h, w = (like.shape[:2] if like is not None else (64, 64))
    return np.full((h, w, 4), (60, 60, 64, 255), dtype=np.uint8)


def snapshot_sheet(outcomes: Sequence[Outcome]) -> Sheet:
    tiles = []
    for o in outcomes:
        candidate = o.rendered.image
        golden = o.expected
        if golden is None and o.golden.is_file():
            try:
                golden = load_golden(o.golden)
            except (OSError, ValueError):
                golden = None
        status = o.status if o.status != "updated" else "updated (now the golden)"
        tiles.append(Tile(golden if golden is not None else _blank(candidate),
                          (o.key, "golden" if golden is not None else "no golden")))
        tiles.append(Tile(candidate if candidate is not None else _blank(golden),
                          ("candidate", status if candidate is not None else "render failed")))
        if golden is not None and candidate is not None and golden.shape == candidate.shape:
            diff = np.clip(difference(candidate, golden).astype(np.int32) * DIFF_GAIN, 0, 255).astype(np.uint8)
            diff[..., 3] = 255
            most = int(difference(candidate, golden).max())
            tiles.append(Tile(diff, (f"difference x{DIFF_GAIN}", f"max {most}")))
        else:
            why = "sizes differ" if golden is not None and candidate is not None else "nothing to compare"
            tiles.append(Tile(_blank(candidate if candidate is not None else golden), ("difference", why)))
    return contact_sheet(tiles, 3)


def write_snapshot_sheet(outcomes: Sequence[Outcome], path: Path) -> Path:
    return imageio.save_png(path, snapshot_sheet(outcomes).image)

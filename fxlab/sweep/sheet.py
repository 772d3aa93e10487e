"""Contact sheets: many images on one page in a grid, each with its label lines beneath it.

Used by `fxlab sweep` (one tile per cell, labelled with the varied values) and by
`fxlab snapshot --sheet` (golden, candidate and difference per case). Images are RGBA uint8
in GL order (row 0 at the bottom) like every image inside fxlab; the sheet comes back the same
way, with the rectangle of every tile, so that callers and tests can find each image on it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from PIL import Image, ImageDraw, ImageFont

BACKGROUND = (28, 28, 30)
TEXT = (235, 235, 235)
PAD = 6
LINE = 13  # pixels per label line with Pillow's built-in font


@dataclass(frozen=True)
class Tile:
    """One image and the lines printed under it."""

    image: np.ndarray  # [h][w][1..4] uint8, GL order
    lines: tuple[str, ...] = ()


@dataclass(frozen=True)
class Placed:
    """Where a tile's image landed on the sheet, in file (top-down) pixel coordinates."""

    x: int
    y: int
    width: int
    height: int
    row: int
    column: int
    lines: tuple[str, ...]


@dataclass
class Sheet:
    image: np.ndarray  # RGB uint8, GL order
    placed: list[Placed]
    columns: int
    rows: int
    cell: tuple[int, int]  # width, height of one grid cell


def _rgb_top_down(image: np.ndarray) -> Image.Image:
    arr = np.asarray(image)
    if arr.ndim == 2:
        arr = arr[:, :, None]
    if arr.shape[2] == 1:
        arr = np.repeat(arr, 3, axis=2)
    elif arr.shape[2] == 2:
        arr = np.concatenate([arr, np.zeros_like(arr[:, :, :1])], axis=2)
    return Image.fromarray(np.ascontiguousarray(arr[::-1, :, :3].astype(np.uint8)), "RGB")


def contact_sheet(tiles: Sequence[Tile], columns: int) -> Sheet:
    """Tiles row by row, `columns` to a row; every cell is as large as the largest image and label."""
    if not tiles:
        raise ValueError("a contact sheet needs at least one image")
    columns = max(1, min(columns, len(tiles)))
    rows = -(-len(tiles) // columns)
    font = ImageFont.load_default()
    measure = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    text_w = max((measure.textlength(line, font=font) for t in tiles for line in t.lines), default=0.0)
    lines = max(len(t.lines) for t in tiles)
    img_w = max(t.image.shape[1] for t in tiles)
    img_h = max(t.image.shape[0] for t in tiles)
    cell_w = max(img_w, int(np.ceil(text_w))) + 2 * PAD
    cell_h = img_h + lines * LINE + 2 * PAD + (2 if lines else 0)
    page = Image.new("RGB", (columns * cell_w, rows * cell_h), BACKGROUND)
    draw = ImageDraw.Draw(page)
    placed = []
    for n, tile in enumerate(tiles):
        row, col = divmod(n, columns)
        x, y = col * cell_w + PAD, row * cell_h + PAD
        picture = _rgb_top_down(tile.image)
        page.paste(picture, (x, y))
        for k, line in enumerate(tile.lines):
            draw.text((x, y + img_h + 2 + k * LINE), line, fill=TEXT, font=font)
        placed.append(Placed(x, y, picture.width, picture.height, row, col, tile.lines))
    top_down = np.asarray(page, dtype=np.uint8)
    return Sheet(np.ascontiguousarray(top_down[::-1]), placed, columns, rows, (cell_w, cell_h))

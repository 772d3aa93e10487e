"""Image files at the boundary: PNG out, PNG/JPEG in, through Pillow.

Inside fxlab images are numpy arrays in GL texel order (row 0 at the bottom). Files are
top-down, so every read and write here flips rows; nothing else in fxlab should.
"""

from __future__ import annotations

import io
import os
import stat
import warnings
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from fxlab import limits
from fxlab.atomic import atomic_write_bytes


def to_uint8(image: np.ndarray) -> np.ndarray:
    """Quantise 0..1 floats (or pass uint8 through) with round-to-nearest, as GL does for unorm8."""
    if image.dtype == np.uint8:
        return image
    return np.clip(np.rint(np.nan_to_num(image.astype(np.float64)) * 255.0), 0, 255).astype(np.uint8)


def save_png(path: str | Path, image_gl: np.ndarray) -> Path:
    """Write [h][w][c] (c = 1..4, GL order) atomically; 2-channel data is padded to RGB."""
    p = Path(path)
    data = to_uint8(np.asarray(image_gl))
    if data.ndim == 2:
        data = data[:, :, None]
    if data.shape[2] == 2:
        data = np.concatenate([data, np.zeros_like(data[:, :, :1])], axis=2)
    mode = {1: "L", 3: "RGB", 4: "RGBA"}[data.shape[2]]
    img = Image.fromarray(np.ascontiguousarray(data[::-1, :, :] if mode != "L" else data[::-1, :, 0]), mode)
    buffer = io.BytesIO()
    img.save(buffer, format="PNG")
    atomic_write_bytes(p, buffer.getvalue(), make_parents=True)
    return p


def save_npy(path: str | Path, data: np.ndarray) -> Path:
    """Write an array as .npy atomically (as save_png does), creating the folder when needed."""
    p = Path(path)
    buffer = io.BytesIO()
    np.save(buffer, data, allow_pickle=False)
    atomic_write_bytes(p, buffer.getvalue(), make_parents=True)
    return p


def save_exr(path: str | Path, image_gl: np.ndarray) -> Path:
    """Write linear float data [h][w][c] (c = 1..4) as a 32-bit float OpenEXR file, atomically.

    Channels are named Y (one), Y and A (two), R G B, or R G B A; the file is top-down as
    EXR viewers expect. Through the reference OpenEXR bindings, which write to a path: the
    file is made in a private folder and its bytes written into place.
    """
    import tempfile

    import OpenEXR

    data = np.asarray(image_gl)
    if data.ndim == 2:
        data = data[:, :, None]
    data = data.astype(np.float32) / (255.0 if data.dtype == np.uint8 else 1.0)
    top_down = np.ascontiguousarray(data[::-1])
    names = {1: ("Y",), 2: ("Y", "A"), 3: ("R", "G", "B"), 4: ("R", "G", "B", "A")}[top_down.shape[2]]
    channels = {n: np.ascontiguousarray(top_down[:, :, i]) for i, n in enumerate(names)}
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with tempfile.TemporaryDirectory(prefix="fxlab-exr-") as tmp:
        scratch = Path(tmp) / "image.exr"
        with OpenEXR.File(header, channels) as exr:
            exr.write(str(scratch))
        payload = scratch.read_bytes()
    p = Path(path)
    atomic_write_bytes(p, payload, make_parents=True)
    return p


def load_exr(path: str | Path) -> np.ndarray:
    """An EXR written by save_exr (or any with R G B [A] or Y) as float32 [h][w][c] in GL order."""
    import OpenEXR

    with OpenEXR.File(str(path), separate_channels=True) as exr:
        channels = exr.channels()
        order = [n for n in ("R", "G", "B", "A") if n in channels] or [n for n in ("Y", "A") if n in channels]
        if not order:
            raise ValueError(f"{path}: no R, G, B, A or Y channel")
        data = np.stack([np.asarray(channels[n].pixels, dtype=np.float32) for n in order], axis=-1)
    return np.ascontiguousarray(data[::-1])


def save_linear(path: str | Path, image_gl: np.ndarray) -> Path:
    """The linear image unmapped: .exr (32-bit float) or .npy (the array as it is, floats as float32)."""
    p = Path(path)
    if p.suffix.lower() == ".exr":
        return save_exr(p, image_gl)
    if p.suffix.lower() == ".npy":
        data = np.asarray(image_gl)
        return save_npy(p, data if data.dtype == np.uint8 else data.astype(np.float32))
    raise ValueError(f"{p}: a linear image is written as .exr or .npy")
def require_regular_file(path: str | Path, what: str = "image") -> None:
    """Refuse a FIFO, device or socket before opening it: reading one blocks or never ends."""
    mode = os.stat(path).st_mode  # a missing file raises FileNotFoundError, as open would
    if not stat.S_ISREG(mode):
        kind = ("a folder" if stat.S_ISDIR(mode) else "a FIFO" if stat.S_ISFIFO(mode)
                else "a socket" if stat.S_ISSOCK(mode) else "a device")  # fmt: skip
        raise ValueError(f"{path} is {kind}, not a regular file ({what}s are read from files)")


def _open_checked(path: str | Path) -> Image.Image:
    """Open an image, refusing one over fxlab's pixel limit (not Pillow's own, lower one).

    Pillow's decompression-bomb guard stops at about 179M pixels with an exception fxlab does
    not expect, below the 16384² that fxlab allows for any target; fxlab's limit replaces it.
    """
    require_regular_file(path)
    limit = limits.IMAGE_PIXELS
    Image.MAX_IMAGE_PIXELS = limit.value
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            img = Image.open(path)
    except Image.DecompressionBombError:
        raise limits.LimitError(f"{path}: image is over the limit of {limit.value:,} pixels "
                                f"(set {limit.env} to raise it)") from None  # fmt: skip
    except UnidentifiedImageError:
        raise ValueError(f"{path}: not an image Pillow can read") from None
    w, h = img.size
    if w * h > limit.value:
        img.close()
        raise limits.LimitError(f"{path}: image is {w}x{h} = {limit.message('', w * h)[4:]}")
    return img


def load_image(path: str | Path, components: int = 4) -> np.ndarray:
    """Read an image as float32 0..1 [h][w][components] in GL order.

    Raises ValueError for images fxlab refuses and OSError for files it cannot read.
    """
    with _open_checked(path) as img:
        try:
            img.load()
        except Image.DecompressionBombError:  # pragma: no cover - _open_checked set the limit
            raise limits.LimitError(f"{path}: image is over the pixel limit") from None
        mode = {1: "L", 2: "LA", 3: "RGB", 4: "RGBA"}[components]
        rgba = np.asarray(img.convert(mode), dtype=np.float32) / 255.0
    if rgba.ndim == 2:
        rgba = rgba[:, :, None]
    return np.ascontiguousarray(rgba[::-1])


def load_cube_face(path: str | Path, components: int = 4) -> np.ndarray:
    """One cube face file as [n][n][c], top row first (t = 0 is the top of a face image)."""
    return np.ascontiguousarray(load_image(path, components)[::-1])


def load_cross(path: str | Path, components: int = 4) -> np.ndarray:
    """A horizontal-cross cube image (4x3 faces) as [6][n][n][c] in +X, -X, +Y, -Y, +Z, -Z order.

    Cube faces follow the RenderMan convention GL inherited: t = 0 is the top row of a face
    image as seen in a file, so faces are sliced top-down and uploaded without a flip.
    """
    img = load_image(path, components)[::-1]  # back to top-down: file order is face order
    h, w = img.shape[:2]
    n = w // 4
    if w != 4 * n or h != 3 * n:
        raise ValueError(f"{path}: a horizontal cross must be 4n x 3n pixels, got {w}x{h}")
    cells = {0: (1, 2), 1: (1, 0), 2: (0, 1), 3: (2, 1), 4: (1, 1), 5: (1, 3)}  # face -> (row, col)
    faces = [img[r * n : (r + 1) * n, c * n : (c + 1) * n] for r, c in (cells[f] for f in range(6))]
    return np.ascontiguousarray(np.stack(faces))


def _frames(frames_gl: list[np.ndarray]) -> list[Image.Image]:
    if not frames_gl:
        raise ValueError("an animation needs at least one frame")
    return [Image.fromarray(np.ascontiguousarray(to_uint8(np.asarray(f))[::-1]), "RGBA" if f.shape[2] == 4
                            else "RGB") for f in frames_gl]


def save_animated_png(path: str | Path, frames_gl: list[np.ndarray], frame_ms: int = 100) -> Path:
    """Frames (GL order, same size) as one looping animated PNG, written atomically."""
    images = _frames(frames_gl)
    buffer = io.BytesIO()
    images[0].save(buffer, format="PNG", save_all=True, append_images=images[1:], duration=frame_ms, loop=0)
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(p, buffer.getvalue())
    return p


def save_animated_webp(path: str | Path, frames_gl: list[np.ndarray], frame_ms: int = 100) -> Path:
    """Frames as one looping animated WebP, lossless and exact (the 8-bit pixels of the PNG frames).

    Smaller than APNG and played by every browser; libwebp merges a frame identical to the one
    before it into a longer one, so a still turntable may hold fewer frames than it was given.
    """
    images = _frames(frames_gl)
    buffer = io.BytesIO()
    images[0].save(buffer, format="WEBP", save_all=True, append_images=images[1:], duration=frame_ms, loop=0,
                   lossless=True, exact=True, quality=100, method=4)  # fmt: skip
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(p, buffer.getvalue())
    return p

"""One entry point: a peer-format file or folder -> PeerEffect, by the format `detect` finds."""

from __future__ import annotations

from pathlib import Path

from fxlab.peer import glslviewer, isf, shadertoy
from fxlab.peer.common import PeerEffect, PeerFormatError
from fxlab.peer.detect import detect

MAX_SHADER_BYTES = 4 << 20  # a peer shader larger than this is refused before reading


def translate(path: Path) -> PeerEffect:
    """Raises PeerFormatError naming file:line for what cannot be translated."""
    kind = detect(path)
    files = list(path.iterdir()) if path.is_dir() else [path]
    for f in files:
        if f.is_file() and f.stat().st_size > MAX_SHADER_BYTES:
            raise PeerFormatError([f"{f}: error: {f.stat().st_size} bytes is over the {MAX_SHADER_BYTES} byte limit"])
    try:
        if kind == "isf":
            return isf.translate(path)
        if kind == "shadertoy":
            return shadertoy.translate(path)
        if kind == "glslviewer":
            return glslviewer.translate(path)
    except (OSError, UnicodeDecodeError) as exc:
        raise PeerFormatError([f"{path}: error: cannot read: {exc}"]) from None
    raise PeerFormatError([f"{path}: error: not an ISF, Shadertoy or glslViewer shader"])

"""Which peer format a shader file (or folder) is written in, judged from its name and first bytes.

Cheap and pure (no parsing beyond a sniff), so project discovery can list peer shaders beside
effect folders. The translators (fxlab.peer.isf, .shadertoy, .glslviewer) do the real reading.
"""

from __future__ import annotations

import re
from pathlib import Path

SHADER_SUFFIXES = (".fs", ".frag", ".fsh", ".glsl")
SNIFF_BYTES = 1 << 20  # a shader larger than this is not sniffed (and not listed)
_MAIN_IMAGE = re.compile(r"\bvoid\s+mainImage\s*\(")
_MAIN = re.compile(r"\bvoid\s+main\s*\(")
_ISF_HEAD = re.compile(r"\A\s*/\*\s*\{")
SHADERTOY_TABS = ("common", "buffer a", "buffer b", "buffer c", "buffer d", "image")


def tab_files(folder: Path) -> dict[str, Path]:
    """A Shadertoy folder's tabs by lower-case name ('image', 'buffer a', 'common'...), '_' read as ' '."""
    out: dict[str, Path] = {}
    try:
        children = sorted(folder.iterdir())
    except OSError:
        return out
    for child in children:
        if child.suffix.lower() in SHADER_SUFFIXES and child.is_file():
            tab = child.stem.lower().replace("_", " ").replace("-", " ")
            if tab in SHADERTOY_TABS:
                out.setdefault(tab, child)
    return out


def detect(path: Path) -> str | None:
    """'isf', 'shadertoy' or 'glslviewer' for a peer-format file or Shadertoy folder, else None."""
    if path.is_dir():
        if (path / "effect.yaml").exists() or (path / "chain.yaml").exists():
            return None
        return "shadertoy" if "image" in tab_files(path) else None
    if path.suffix.lower() not in SHADER_SUFFIXES or not path.is_file():
        return None
    try:
        with path.open("rb") as f:
            text = f.read(SNIFF_BYTES).decode("utf-8", errors="replace")
    except OSError:
        return None
    if _ISF_HEAD.match(text):
        return "isf"
    if _MAIN_IMAGE.search(text):
        return "shadertoy"
    if _MAIN.search(text):
        return "glslviewer"
    return None

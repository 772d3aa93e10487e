"""Camera bookmarks: a few named views of an effect, kept in `views.json` beside its presets.

A view is what a preset's `camera:` holds (OrbitCamera.view_state: yaw, pitch, distance,
target, fov or extent), so a bookmark and a preset camera are the same thing under a name.
The file is small JSON, written atomically; a file that cannot be read is reported and left
as it is (nothing is written over it until the designer stores a view, which replaces it).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fxlab.atomic import atomic_write_text

FILE_NAME = "views.json"
MAX_VIEWS = 32
MAX_BYTES = 64 * 1024
_KEYS = {"yaw": 1, "pitch": 1, "distance": 1, "fov": 1, "target": 3, "extent": 4}


class BookmarkError(ValueError):
    """A views file fxlab cannot use; the message names the file and what is wrong."""


def _check_view(where: str, view: Any) -> dict[str, Any]:
    if not isinstance(view, Mapping) or not view:
        raise BookmarkError(f"{where}: a view is a mapping of {', '.join(_KEYS)}")
    out: dict[str, Any] = {}
    for key, value in view.items():
        n = _KEYS.get(str(key))
        if n is None:
            raise BookmarkError(f"{where}: unknown key {key!r} (known: {', '.join(_KEYS)})")
        numbers = [value] if n == 1 else value
        if not isinstance(numbers, list) or len(numbers) != n or not all(
                isinstance(v, int | float) and not isinstance(v, bool) for v in numbers):
            raise BookmarkError(f"{where}: {key} must be {'a number' if n == 1 else f'{n} numbers'}")
        out[str(key)] = float(value) if n == 1 else [float(v) for v in numbers]
    if "distance" in out and out["distance"] <= 0:
        raise BookmarkError(f"{where}: distance must be > 0")
    return out


def load_views(path: Path) -> dict[str, dict[str, Any]]:
    """Name -> view from a views file ({} when there is none); BookmarkError when it is unusable."""
    if not path.is_file():
        return {}
    if path.stat().st_size > MAX_BYTES:
        raise BookmarkError(f"{path}: over {MAX_BYTES // 1024} KiB; not a views file")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise BookmarkError(f"{path}: cannot read it as JSON ({exc})") from None
    views = data.get("views") if isinstance(data, dict) else None
    if not isinstance(views, dict):
        raise BookmarkError(f"{path}: expected {{\"views\": {{NAME: VIEW, ...}}}}")
    if len(views) > MAX_VIEWS:
        raise BookmarkError(f"{path}: {len(views)} views, at most {MAX_VIEWS}")
    return {str(name): _check_view(f"{path}: view {name!r}", view) for name, view in views.items()}


def store_view(path: Path, views: Mapping[str, Mapping[str, Any]], name: str, view: Mapping[str, Any]
               ) -> dict[str, dict[str, Any]]:
    """The views with `name` set to `view` (replacing one of that name), written to `path`."""
    name = name.strip()
    if not name:
        raise BookmarkError("a view needs a name")
    updated = {k: dict(v) for k, v in views.items()}
    if name not in updated and len(updated) >= MAX_VIEWS:
        raise BookmarkError(f"at most {MAX_VIEWS} views; remove one first")
    updated[name] = _check_view(f"view {name!r}", dict(view))
    _write(path, updated)
    return updated


def remove_view(path: Path, views: Mapping[str, Mapping[str, Any]], name: str) -> dict[str, dict[str, Any]]:
    updated = {k: dict(v) for k, v in views.items() if k != name}
    _write(path, updated)
    return updated


def _write(path: Path, views: Mapping[str, Any]) -> None:
    atomic_write_text(path, json.dumps({"views": views}, indent=1) + "\n", make_parents=True, force=True)

"""The system clipboard for the workbench: "Paste values" (Ctrl+V) reads it through glfw."""

from __future__ import annotations

from typing import TYPE_CHECKING

import glfw

from fxlab.app.paste import paste_values

if TYPE_CHECKING:
    from fxlab.app.session import Session


def clipboard_text() -> str | None:
    """The clipboard's text (X11 selection, Wayland or Win32, as glfw reads it), or None."""
    window = glfw.get_current_context()
    raw = glfw.get_clipboard_string(window) if window else None
    if raw is None:
        return None
    return raw.decode("utf-8", errors="replace") if isinstance(raw, bytes) else str(raw)


def paste_from_clipboard(session: Session) -> bool:
    return paste_values(session, clipboard_text())

"""A second X client that owns the clipboard (what a browser is after a click on a sweep page).

Run as `python clip_owner.py SECONDS < text`: it takes the CLIPBOARD selection with glfw,
prints `ready`, and answers requests for it until SECONDS have passed.
"""

from __future__ import annotations

import sys
import time

import glfw

if __name__ == "__main__":
    if not glfw.init():
        sys.exit("glfw cannot open the display")
    glfw.window_hint(glfw.VISIBLE, glfw.FALSE)
    glfw.window_hint(glfw.CLIENT_API, glfw.NO_API)
    window = glfw.create_window(16, 16, "clipboard owner", None, None)
    glfw.set_clipboard_string(window, sys.stdin.read())
    print("ready", flush=True)
    end = time.monotonic() + float(sys.argv[1])
    while time.monotonic() < end:
        glfw.wait_events_timeout(0.05)
    glfw.terminate()

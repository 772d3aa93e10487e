"""The workbench window: one frame loop that polls reloads, renders the effect and draws the panels.

The renderer draws into its own textures at render resolution; this loop presents the
chosen texture as an image inside the viewport panel, so the window size never changes
what is rendered. When nothing animates and no input arrives the loop sleeps in
glfw.wait_events_timeout; the file watcher wakes it with an empty event, so a save shows
up at once without burning a core while the designer thinks.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import glfw
import numpy as np
from imgui_bundle import imgui

from fxlab.app.opening import OpenedEffect
from fxlab.app.session import Session
from fxlab.app.settled import SettledFrames, resolve_delay
from fxlab.gl.present import UiDrawer, read_screen, wrap_window_context
from fxlab.ui.backend import ImguiPlatform, open_window
from fxlab.ui.clipboard import paste_from_clipboard
from fxlab.ui.effect_menu import EffectMenu
from fxlab.ui.env_slots import EnvSlots
from fxlab.ui.hooks import Hook
from fxlab.ui.last_resort import LastResort
from fxlab.ui.mesh_slots import MeshSlots
from fxlab.ui.panels import LogPanel, PassesPanel, PresetsPanel, ViewerState
from fxlab.ui.params_panel import ParamsPanel
from fxlab.ui.preset_thumbs import PresetThumbs
from fxlab.ui.viewport import Viewport


def _clamp(v: float, lo: float, hi: float) -> int:
    return int(min(max(v, lo), hi))

FIXED = imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize | imgui.WindowFlags_.no_collapse
IDLE_WAIT_S = 0.25
MAX_FPS = 60.0


class Workbench:
    def __init__(
        self,
        effect: str | Path | OpenedEffect,
        preset: str | None = None,
        *,
        render_size: tuple[int, int] = (640, 360),
        window_size: tuple[int, int] = (1280, 800),
        paused: bool = False,
        hook_dir: Path | None = None,
        echo_log: bool = False,
        ss: int = 1,
        settle: float | str | None = "env",
    ) -> None:
        self.window = open_window("fxlab", window_size)
        self.ctx = wrap_window_context()
        self.drawer = UiDrawer(self.ctx)
        self.platform = ImguiPlatform(self.window, self.drawer)
        try:
            self.session = Session(self.ctx, effect, preset=preset, size=render_size, wake=glfw.post_empty_event,
                                   ss=ss)
        except BaseException:
            self._close_window()
            raise
        self.session.playing = not paused
        if echo_log:
            self.session.log.echo = lambda e: print(f"[{e.level}] {e}", file=sys.stderr)
            for e in self.session.log.entries:
                print(f"[{e.level}] {e}", file=sys.stderr)
        self._panels()
        self.nav = EffectMenu()
        self.nav.opened(str(self.session.effect.root))
        glfw.set_drop_callback(self.window, self._on_drop)  # type: ignore[arg-type]  # pyGLFW's stub lists the C signature; it hands over a list of paths
        self.hook = Hook(hook_dir, self) if hook_dir else None
        self.frames = 0
        self.quit = False
        self._last = time.monotonic()
        self._idle = 0
        self.ref = str(effect if not isinstance(effect, OpenedEffect) else self.session.effect.name)
        self.recovered: Path | None = None  # a recovery file applied at start (fxlab.app.recovery)
        # a still image is drawn again by an optimised process (fxlab.app.settled); "env": FXLAB_SETTLE_S
        self.settled = SettledFrames(resolve_delay(settle), lambda level, text: self.session.log.add(level, text),
                                     glfw.post_empty_event)
        self.settled.start()

    def _panels(self) -> None:
        glfw.set_window_title(self.window, f"fxlab - {self.session.effect.name}")
        self.viewer = ViewerState()
        self.params = ParamsPanel(self.session, self.drawer)
        self.thumbs = PresetThumbs(self.session, self.drawer)
        self.presets = PresetsPanel(self.session, self.thumbs)
        self.passes = PassesPanel(self.session, self.viewer)
        self.meshes = MeshSlots(self.session)
        self.environments = EnvSlots(self.session)
        self.logs = LogPanel(self.session)
        self.viewport = Viewport(self.session, self.drawer, self.viewer)

    def _on_drop(self, window: Any, paths: list[str]) -> None:
        """Files dropped on the window go to the mesh slots of the effect shown now (rebuilt on a switch)."""
        self.meshes.on_drop(window, paths)

    def switch_effect(self, ref: str) -> bool:
        """Put another effect in the window; one that cannot be opened leaves the current one (reason logged)."""
        from fxlab.app.opening import open_effect

        old = self.session
        try:
            new = Session(self.ctx, open_effect(ref, project=old.project), size=old.size,
                          wake=glfw.post_empty_event, ss=old.ss)
        except Exception as exc:  # noqa: BLE001 - a broken effect.yaml or a missing effect must not close the window
            old.log.add("error", f"cannot switch to {ref}: {exc}")
            return False
        new.log.echo, new.playing = old.log.echo, old.playing
        old.close()
        self.viewport.release()
        self.thumbs.release()
        self.params.forget_thumbnails()
        self.session = new
        self.settled.forget()
        self._panels()
        self.nav.opened(str(new.effect.root))
        return True

    # -- window facts (hooks and tests) ---------------------------------------------------

    def window_pos(self) -> tuple[int, int]:
        x, y = glfw.get_window_pos(self.window)
        return int(x), int(y)

    def window_size(self) -> tuple[int, int]:
        w, h = glfw.get_framebuffer_size(self.window)
        return int(w), int(h)

    def read_window(self) -> np.ndarray:
        return read_screen(self.ctx, self.window_size())

    # -- the loop ---------------------------------------------------------------------------

    def step(self) -> bool:
        """One frame; False once the window should close."""
        if self.quit or glfw.window_should_close(self.window):
            return False
        if self.nav.pending is not None:  # between frames: the panels drawn belong to the session replaced
            ref, self.nav.pending = self.nav.pending, None
            self.switch_effect(ref)
        busy = self.session.animating or self._idle < 3 or imgui.is_any_item_active()
        if busy:
            glfw.poll_events()
        else:
            hint = self.settled.wait_hint(time.monotonic())  # wake when the image has stood still long enough
            glfw.wait_events_timeout(IDLE_WAIT_S if hint is None else min(IDLE_WAIT_S, max(hint, 0.01)))
        now = time.monotonic()
        dt, self._last = now - self._last, now
        plan = self.session.poll()
        self.meshes.apply()
        self.environments.apply()
        if plan is not None and plan.textures:
            self.params.forget_thumbnails()
        self.session.advance(dt)
        t0 = time.perf_counter()
        rendered = self.session.render()
        self.settled.step(self.session, self.viewer.resource is None)
        self.viewport.tag = self.settled.tag(self.session)
        if self.hook is not None:  # after the render: a reported state is what the output shows
            self.hook.poll()
        self.platform.new_frame()
        self._shortcuts()
        self._layout()
        self.platform.render()
        if not imgui.is_any_item_active():
            # a drag is over once nothing is held; this also ends drags of array elements and
            # matrix columns, where the widget asked about deactivation is only the last one
            self.session.model.end_gesture()
        if self.hook is not None:
            self.hook.after_draw()
        glfw.swap_buffers(self.window)
        self.session.presented()
        self.viewport.frame_ms = (time.perf_counter() - t0) * 1000.0
        if self.viewport.screenshot_requested:
            self.viewport.screenshot_requested = False
            self.session.screenshot()
        self.frames += 1
        io = imgui.get_io()
        interacting = (rendered or io.mouse_delta.x or io.mouse_delta.y or any(io.mouse_down) or plan is not None
                       or self.session.needs_render())  # a key or hook edit: draw it now, not after a wait
        self._idle = 0 if interacting else self._idle + 1
        if busy:
            spare = 1.0 / MAX_FPS - (time.monotonic() - now)
            if spare > 0:
                time.sleep(spare)
        return True

    def run(self, quit_after: float | None = None, screenshot_after: float | None = None,
            screenshot_path: Path | None = None) -> int:
        start = time.monotonic()
        shot_done = screenshot_after is None
        with LastResort(self.session, self.ref, self.recovered) as guard, contextlib.ExitStack() as closing:
            closing.callback(self.close)
            while True:
                elapsed = time.monotonic() - start
                if not shot_done and screenshot_after is not None and elapsed >= screenshot_after:
                    self._screenshot_window(screenshot_path or Path("out/workbench.png"))
                    shot_done = True
                if quit_after is not None and elapsed >= quit_after:
                    break
                if not self.step():
                    break
        return guard.code

    def _screenshot_window(self, path: Path) -> None:
        """Draw one more frame and save the whole window as the user sees it."""
        self._idle = 0
        self.step()
        from fxlab import imageio

        self.platform.new_frame()
        self._layout()
        self.platform.render()
        out = imageio.save_png(path, self.read_window())
        glfw.swap_buffers(self.window)
        self.session.log.add("info", f"window screenshot {out}")

    # -- UI -----------------------------------------------------------------------------------

    def _shortcuts(self) -> None:
        """Ctrl+Z undo, Ctrl+Shift+Z / Ctrl+Y redo, Ctrl+S save, F12 screenshot, F5 reload, Ctrl+V paste values."""
        if imgui.get_io().want_text_input:  # the text field has the keys (its own undo included)
            return
        m = self.session.model
        for key, mods in self.platform.key_presses:
            ctrl = bool(mods & (glfw.MOD_CONTROL | glfw.MOD_SUPER))
            shift = bool(mods & glfw.MOD_SHIFT)
            if ctrl and (key == glfw.KEY_Y or (key == glfw.KEY_Z and shift)):
                m.redo()
            elif ctrl and key == glfw.KEY_Z:
                m.undo()
            elif ctrl and key == glfw.KEY_S:
                self.session.save_preset()
            elif key == glfw.KEY_F12:
                self.session.screenshot()
            elif key == glfw.KEY_F5:
                self.session.reload_effect(["F5"])
            elif ctrl and key == glfw.KEY_V:
                paste_from_clipboard(self.session)

    def _layout(self) -> None:
        """Side panels scale with the window (within limits); the viewport takes the rest."""
        w, h = glfw.get_window_size(self.window)
        left, right = _clamp(w * 0.27, 240, 380), _clamp(w * 0.22, 180, 320)
        log_h = _clamp(h * 0.25, 110, 220)
        centre = max(w - left - right, 160)
        split = int(h * 0.62)
        self._panel("Parameters", (0, 0), (left, split), self._parameters)
        self._panel("Presets", (0, split), (left, h - split), self.presets.draw)
        self._panel(f"Viewport - {self.session.effect.name}", (left, 0), (centre, h - log_h),
                    self.viewport.draw, imgui.WindowFlags_.no_scrollbar | imgui.WindowFlags_.no_scroll_with_mouse)
        self._panel("Log", (left, h - log_h), (centre, log_h), self.logs.draw)
        self._panel("Passes", (left + centre, 0), (right, h), self._passes_and_meshes)

    def _passes_and_meshes(self) -> None:
        self.passes.draw()
        self.meshes.draw()
        self.environments.draw()

    def _parameters(self) -> None:
        self.nav.draw(self.session.effect.name, self.session.project)
        self.params.draw()

    def _panel(self, title: str, pos: tuple[float, float], size: tuple[float, float], body: Any,
               flags: int = 0) -> None:
        imgui.set_next_window_pos(pos)
        imgui.set_next_window_size(size)
        if imgui.begin(f"{title}###{title.split(' ')[0]}", None, FIXED | flags)[0]:
            body()
        imgui.end()

    # -- shutdown -------------------------------------------------------------------------------

    def close(self) -> None:
        self.settled.close()
        self.session.close()
        self.viewport.release()
        self.thumbs.release()
        self.params.forget_thumbnails()
        self.platform.shutdown()
        self.drawer.release()
        self._close_window()

    def _close_window(self) -> None:
        glfw.destroy_window(self.window)
        glfw.terminate()


def display_problem() -> str | None:
    """Why no window can open here (None when a display is set)."""
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None
    return ("no display: DISPLAY is not set. Run under a desktop session, or headless with "
            "'xvfb-run -a fxlab open EFFECT' (Debian package xvfb); 'fxlab render' needs no display.")


def window_problem() -> str | None:
    """Why the workbench cannot open a window here, or None: a display is set and glfw reaches it."""
    problem = display_problem()
    if problem:
        return problem
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # glfw reports the failure as a warning; we return it instead
        opened = glfw.init()
    if not opened:
        return f"glfw cannot open the display {os.environ.get('DISPLAY') or os.environ.get('WAYLAND_DISPLAY')}"
    glfw.terminate()
    return None


def run_workbench(effect: str, preset: str | None = None, **options: Any) -> int:
    """Open the workbench on an effect (fxlab start and fxlab open call this)."""
    problem = display_problem()
    if problem:
        print(f"fxlab: {problem}", file=sys.stderr)
        return 2
    from fxlab.app.opening import open_effect
    from fxlab.app.recovery import offer_recovery

    recover, discard = bool(options.pop("recover", False)), bool(options.pop("discard_recovery", False))
    opened = open_effect(effect, preset)  # an unknown or broken effect or preset fails here, before a window opens
    found, opened = offer_recovery(effect, opened, recover=recover, discard=discard)
    run_opts = {k: options.pop(k) for k in ("quit_after", "screenshot_after", "screenshot_path") if k in options}
    bench = Workbench(opened, **options)
    bench.ref = effect
    if found is not None:
        bench.recovered = found.apply(bench.session)
    return bench.run(**run_opts)

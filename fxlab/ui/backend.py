"""The window and Dear ImGui's platform/renderer plumbing, without PyOpenGL.

glfw provides the window, its GL context and input; input events are fed to imgui the way
imgui_bundle's Python glfw backend does it. Drawing goes through fxlab.gl.present.UiDrawer
(moderngl), so imgui's draw data is converted here to plain bytes, and imgui's own textures
(the font atlas) are created and updated through the drawer.
"""

from __future__ import annotations

import ctypes
from typing import Any

import glfw
from imgui_bundle import imgui

from fxlab.gl.context import GLUnavailable, prefer_fast_shader_compiles
from fxlab.gl.present import DrawCommand, DrawList, UiDrawer

_KEYS: dict[int, Any] = {}


def _key_map() -> dict[int, Any]:
    if _KEYS:
        return _KEYS
    k = imgui.Key
    named = {
        glfw.KEY_TAB: k.tab, glfw.KEY_BACKSPACE: k.backspace, glfw.KEY_ENTER: k.enter,
        glfw.KEY_ESCAPE: k.escape, glfw.KEY_INSERT: k.insert, glfw.KEY_DELETE: k.delete,
        glfw.KEY_SPACE: k.space, glfw.KEY_LEFT: k.left_arrow, glfw.KEY_RIGHT: k.right_arrow,
        glfw.KEY_UP: k.up_arrow, glfw.KEY_DOWN: k.down_arrow, glfw.KEY_PAGE_UP: k.page_up,
        glfw.KEY_PAGE_DOWN: k.page_down, glfw.KEY_HOME: k.home, glfw.KEY_END: k.end,
        glfw.KEY_KP_ENTER: k.keypad_enter, glfw.KEY_LEFT_CONTROL: k.left_ctrl,
        glfw.KEY_RIGHT_CONTROL: k.right_ctrl, glfw.KEY_LEFT_SHIFT: k.left_shift,
        glfw.KEY_RIGHT_SHIFT: k.right_shift, glfw.KEY_LEFT_ALT: k.left_alt, glfw.KEY_RIGHT_ALT: k.right_alt,
        glfw.KEY_LEFT_SUPER: k.left_super, glfw.KEY_RIGHT_SUPER: k.right_super,
        glfw.KEY_MINUS: k.minus, glfw.KEY_PERIOD: k.period, glfw.KEY_COMMA: k.comma,
        glfw.KEY_SLASH: k.slash, glfw.KEY_EQUAL: k.equal,
    }
    for i in range(26):
        named[glfw.KEY_A + i] = getattr(k, chr(ord("a") + i))
    for i in range(10):
        named[glfw.KEY_0 + i] = getattr(k, f"_{i}")
    for i in range(12):
        named[glfw.KEY_F1 + i] = getattr(k, f"f{i + 1}")
    _KEYS.update(named)
    return _KEYS


_MODIFIERS = {
    glfw.KEY_LEFT_CONTROL: "mod_ctrl", glfw.KEY_RIGHT_CONTROL: "mod_ctrl",
    glfw.KEY_LEFT_SHIFT: "mod_shift", glfw.KEY_RIGHT_SHIFT: "mod_shift",
    glfw.KEY_LEFT_ALT: "mod_alt", glfw.KEY_RIGHT_ALT: "mod_alt",
    glfw.KEY_LEFT_SUPER: "mod_super", glfw.KEY_RIGHT_SUPER: "mod_super",
}


def open_window(title: str, size: tuple[int, int], visible: bool = True) -> Any:
    """A glfw window with a current GL 3.3 core context, or GLUnavailable saying why not."""
    prefer_fast_shader_compiles()  # before the driver loads: reloads compile much faster on llvmpipe
    if not glfw.init():
        raise GLUnavailable("glfw could not initialise: is DISPLAY set to a running X server?")
    glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
    glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
    glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
    glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
    glfw.window_hint(glfw.VISIBLE, visible)
    window = glfw.create_window(int(size[0]), int(size[1]), title, None, None)
    if not window:
        glfw.terminate()
        raise GLUnavailable("could not open a window with an OpenGL 3.3 core context")
    glfw.make_context_current(window)
    glfw.swap_interval(0)  # fxlab paces frames itself; vsync would stall llvmpipe under Xvfb
    return window


class ImguiPlatform:
    """Feeds glfw input to imgui and draws imgui's output through a UiDrawer."""

    def __init__(self, window: Any, drawer: UiDrawer) -> None:
        self.window = window
        self.drawer = drawer
        imgui.create_context()
        self.io = imgui.get_io()
        self.io.set_ini_filename("")  # a fixed layout; never write imgui.ini into the user's folder
        self.io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        pio = imgui.get_platform_io()
        pio.renderer_texture_max_width = pio.renderer_texture_max_height = 8192
        self._time = glfw.get_time()
        glfw.set_key_callback(window, self._on_key)
        glfw.set_char_callback(window, self._on_char)
        glfw.set_cursor_pos_callback(window, self._on_cursor)
        glfw.set_mouse_button_callback(window, self._on_button)
        glfw.set_scroll_callback(window, self._on_scroll)
        self.scroll = 0.0  # wheel movement this frame (the viewport zooms with it)
        self.key_presses: list[tuple[int, int]] = []  # (glfw key, glfw mods) since the last frame

    # -- input ------------------------------------------------------------------------------

    def _on_key(self, _win: Any, key: int, _scancode: int, action: int, mods: int) -> None:
        if action in (glfw.PRESS, glfw.REPEAT):
            # shortcuts are matched here, with the modifiers glfw saw at the key press: inside
            # one frame a fast chord may already have released Ctrl before imgui looks
            self.key_presses.append((key, mods))
        mapped = _key_map().get(key)
        if mapped is None:
            return
        down = action != glfw.RELEASE
        self.io.add_key_event(mapped, down)
        mod = _MODIFIERS.get(key)
        if mod:
            self.io.add_key_event(getattr(imgui.Key, mod), down)

    def _on_char(self, _win: Any, char: int) -> None:
        if 0 < char < 0x10000:
            self.io.add_input_character(char)

    def _on_cursor(self, _win: Any, x: float, y: float) -> None:
        self.io.add_mouse_pos_event(x, y)

    def _on_button(self, _win: Any, button: int, action: int, _mods: int) -> None:
        if 0 <= button < 5:
            self.io.add_mouse_button_event(button, action == glfw.PRESS)

    def _on_scroll(self, _win: Any, dx: float, dy: float) -> None:
        self.io.add_mouse_wheel_event(dx, dy)
        self.scroll += dy

    # -- frames -----------------------------------------------------------------------------

    def new_frame(self) -> None:
        w, h = glfw.get_window_size(self.window)
        fw, fh = glfw.get_framebuffer_size(self.window)
        self.io.display_size = imgui.ImVec2(w, h)
        if w > 0 and h > 0:
            self.io.display_framebuffer_scale = imgui.ImVec2(fw / w, fh / h)
        now = glfw.get_time()
        self.io.delta_time = max(now - self._time, 1e-4)
        self._time = now
        imgui.new_frame()

    def render(self) -> None:
        """End the imgui frame and draw it into the window's back buffer."""
        imgui.render()
        self._sync_textures()
        data = imgui.get_draw_data()
        fb = glfw.get_framebuffer_size(self.window)
        lists = [_convert(cl) for cl in data.cmd_lists]
        self.drawer.draw(lists, (data.display_pos.x, data.display_pos.y),
                         (data.display_size.x, data.display_size.y), fb)
        self.scroll = 0.0
        self.key_presses.clear()

    def _sync_textures(self) -> None:
        status = imgui.ImTextureStatus
        for tex in imgui.get_platform_io().textures:
            if tex.status == status.want_create:
                name = self.drawer.create_texture(tex.width, tex.height, tex.get_pixels_array().tobytes())
                tex.set_tex_id(name)
                tex.status = status.ok
            elif tex.status == status.want_updates:
                self.drawer.update_texture(tex.tex_id, tex.get_pixels_array().tobytes())
                tex.status = status.ok
            elif tex.status == status.want_destroy and tex.unused_frames > 0:
                self.drawer.destroy_texture(tex.tex_id)
                tex.set_tex_id(0)
                tex.status = status.destroyed

    def shutdown(self) -> None:
        imgui.destroy_context()


def _convert(cl: Any) -> DrawList:
    vsize = cl.vtx_buffer.size() * imgui.VERTEX_SIZE
    isize = cl.idx_buffer.size() * imgui.INDEX_SIZE
    vertices = ctypes.string_at(cl.vtx_buffer.data_address(), vsize)
    indices = ctypes.string_at(cl.idx_buffer.data_address(), isize)
    commands = []
    for cmd in cl.cmd_buffer:
        x0, y0, x1, y1 = cmd.clip_rect.x, cmd.clip_rect.y, cmd.clip_rect.z, cmd.clip_rect.w
        commands.append(DrawCommand(int(cmd.get_tex_id()), (x0, y0, x1, y1), int(cmd.elem_count),
                                    int(cmd.idx_offset)))
    return DrawList(vertices, indices, commands)

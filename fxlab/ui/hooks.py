"""A file-based control channel into a running workbench, for tests and benchmarks.

Enabled with `--hook DIR` (or FXLAB_UI_HOOK=DIR). A client drops `cmd-<id>.json` into DIR;
at the start of each frame the workbench executes it through the same code paths the
widgets use (the parameters panel's `edit`, the session's preset and screenshot calls) and
answers with `reply-<id>.json`. `state` reports what a test needs to aim real mouse input
(widget rectangles in window pixels) and to check results (values, log, reloads).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from imgui_bundle import imgui

from fxlab import imageio
from fxlab.gl.present import CHANNELS
from fxlab.params.values import ParamValueError, coerce_value

if TYPE_CHECKING:
    from fxlab.ui.app import Workbench


def _plain(v: Any) -> Any:
    if isinstance(v, tuple | list):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, Path):
        return str(v)
    return v


def _write_json(path: Path, data: Any) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(data, indent=1))
    os.replace(tmp, path)


class Hook:
    def __init__(self, directory: Path, app: Workbench) -> None:
        self.dir = Path(directory)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.app = app
        self._after_draw: list[tuple[str, dict[str, Any]]] = []
        self._fault: str | None = None

    def poll(self) -> None:
        """Run queued commands (called once per frame before the UI is built)."""
        for f in sorted(self.dir.glob("cmd-*.json")):
            ident = f.stem.removeprefix("cmd-")
            try:
                cmd = json.loads(f.read_text())
            except (OSError, ValueError):
                continue  # still being written: next frame
            f.unlink(missing_ok=True)
            if cmd.get("op") == "screenshot" and cmd.get("what", "window") == "window":
                self._after_draw.append((ident, cmd))  # the window is read after it is drawn
                continue
            self._reply(ident, self._run(cmd))
        if self._fault is not None:  # `fault`: an error escaping the frame loop, as a bug would raise it
            message, self._fault = self._fault, None
            raise RuntimeError(message)

    def after_draw(self) -> None:
        """Window screenshots: read the back buffer once the frame is drawn, before the swap."""
        for ident, cmd in self._after_draw:
            image = self.app.read_window()
            out = imageio.save_png(Path(cmd["path"]), image)
            self._reply(ident, {"ok": True, "path": str(out), "size": [image.shape[1], image.shape[0]]})
        self._after_draw.clear()

    def _reply(self, ident: str, data: dict[str, Any]) -> None:
        _write_json(self.dir / f"reply-{ident}.json", data)

    def _run(self, cmd: dict[str, Any]) -> dict[str, Any]:
        app, s = self.app, self.app.session
        op = cmd.get("op")
        try:
            if op == "state":
                return {"ok": True, **self.state(digest=bool(cmd.get("digest")))}
            if op == "set":
                name, value = cmd["name"], cmd["value"]
                spec = s.model.spec(name)
                if spec is None:
                    return {"ok": False, "error": f"no parameter {name!r}"}
                changed = app.params.edit(name, coerce_value(spec, value))
                s.model.end_gesture()
                return {"ok": True, "changed": changed}
            if op in ("undo", "redo"):
                label = s.model.undo() if op == "undo" else s.model.redo()
                return {"ok": True, "label": label}
            if op == "screenshot":  # what == "viewport": the output at render resolution (no path: as F12 does)
                out = s.screenshot(Path(cmd["path"]) if cmd.get("path") else None)
                return {"ok": out is not None, "path": str(out)}
            if op == "load_preset":
                return {"ok": s.switch_preset(cmd["name"])}
            if op == "save_preset":
                out = s.save_preset(cmd.get("name"))
                return {"ok": out is not None, "path": str(out)}
            if op == "view":  # what the passes panel's click does: show a resource in the viewport
                v = app.viewer
                res = cmd.get("resource")
                if res is not None and (s.renderer is None or res not in s.renderer.textures):
                    return {"ok": False, "error": f"no resource {res!r}"}
                v.resource = res
                v.settings.face = int(cmd.get("face", 0))
                v.settings.slice = int(cmd.get("slice", 0))
                channel = str(cmd.get("channel", "rgb"))  # the view row's channel
                if channel not in CHANNELS:
                    return {"ok": False, "error": f"no channel {channel!r} (one of {', '.join(CHANNELS)})"}
                app.viewport.controls.channel = channel
                v.auto_range = True
                v._range_frame = -1
                return {"ok": True}
            if op == "switch_slot":  # what the A/B buttons do
                return {"ok": True, "active": s.model.switch_slot()}
            if op == "store_slot":  # a preset's right-click "Put into slot"
                values = s.preset_values(cmd["preset"])
                if values is None:
                    return {"ok": False, "error": f"no preset {cmd['preset']!r}"}
                s.model.store_slot(cmd["slot"], values, label=cmd["preset"], path=s.presets().get(cmd["preset"]))
                return {"ok": True}
            if op == "camera":  # the viewport's mouse orbit and zoom, as numbers; save_camera: the checkbox
                for key in ("yaw", "pitch", "distance"):
                    if key in cmd:
                        setattr(s.camera, key, float(cmd[key]))
                if "save_camera" in cmd:
                    s.save_camera = bool(cmd["save_camera"])
                return {"ok": True}
            if op == "histogram":  # the viewport's Histogram box
                app.viewport.show_histogram = bool(cmd.get("value", True))
                return {"ok": True}
            if op == "drop":  # what glfw's drop callback hands over: files dropped onto the window
                app.meshes.on_drop(app.window, [str(p) for p in cmd["paths"]])
                return {"ok": True}
            if op == "mesh_target":  # the Meshes section's radio button
                app.meshes.target = str(cmd["slot"])
                return {"ok": True}
            if op == "settle":  # the optimised process on or off; off shows the window's own frame again
                app.settled.delay = float(cmd.get("delay", 1.0)) if cmd.get("value", True) else None
                if app.settled.delay is None:
                    s.render(force=True)
                return {"ok": True}
            if op == "pause":
                s.playing = not cmd.get("value", True)
                return {"ok": True}
            if op == "fault":
                self._fault = str(cmd.get("message", "fault injected through the hook"))
                return {"ok": True}
            if op == "quit":
                app.quit = True
                return {"ok": True}
        except (KeyError, TypeError, ValueError, ParamValueError) as exc:
            return {"ok": False, "error": f"{type(exc).__name__}: {exc}"}
        return {"ok": False, "error": f"unknown op {op!r}"}

    def _output_digest(self) -> str | None:
        """sha256 of the output texture's bytes: what the viewport shows (the settled frame or the window's own)."""
        r = self.app.session.renderer
        out = None if r is None else r.textures.get(r.plan.effect.output)
        if out is None or out.kind != "2d":
            return None
        return hashlib.sha256(out.read_raw()).hexdigest()

    def state(self, digest: bool = False) -> dict[str, Any]:
        """What tests check; `digest` adds the sha256 of the output's bytes (a read-back) to `settled`."""
        app, s = self.app, self.app.session
        scopes = app.viewport.scopes
        rec = s.last_reload
        out: dict[str, Any] = _plain({
            "frame": app.frames,
            "rendered_frames": s.rendered_frames,
            "values": dict(s.model.values),
            "preset": s.model.preset_name,
            "dirty": s.model.dirty,
            "can_undo": s.model.can_undo,
            "reloads": s.reloads,
            "broken": s.broken,
            "errors": [str(e) for e in s.errors],
            "log": [e.as_dict() for e in s.log.entries[-80:]],
            "last_reload": None if rec is None else {
                "ok": rec.ok, "reasons": rec.reasons, "latency_ms": rec.latency_ms,
                "first_event": rec.first_event, "presented": rec.presented},
            "rects": {k: list(v) for k, v in app.params.rects.items()},
            "preset_rects": {k: list(v) for k, v in app.presets.rects.items()},
            "widgets": dict(app.params.drawn),
            "inactive": [p.name for p in s.model.params if not p.active],
            "picker": {k: list(v) for k, v in app.params.picker.rects.items()},
            "mesh_rects": {k: list(v) for k, v in app.meshes.rects.items()},
            "mesh_picker": {k: list(v) for k, v in app.meshes.picker.rects.items()},
            "meshes": dict(s.mesh_overrides),
            "env_rects": {k: list(v) for k, v in app.environments.rects.items()},
            "env_picker": {k: list(v) for k, v in app.environments.picker.rects.items()},
            "environments": {k: v.as_data() for k, v in s.env_overrides.items()},
            "image_rect": list(app.viewport.image_rect),
            "window_pos": list(app.window_pos()),
            "window_size": list(app.window_size()),
            "render_size": list(s.size),
            "camera": {"yaw": s.camera.yaw, "pitch": s.camera.pitch, "distance": s.camera.distance},
            "save_camera": s.save_camera,
            "histogram": None if app.viewport.histogram is None else dataclasses.asdict(app.viewport.histogram),
            "probe": None if app.viewport.probe is None else dataclasses.asdict(app.viewport.probe),
            "view": dataclasses.asdict(s.view),
            "effect": s.effect.name,
            "thumbnails": dict(app.thumbs.shown),
            "thumbnail_rects": {k: list(v) for k, v in app.thumbs.rects.items()},
            "thumbnail_renders": s.thumbnails.renders,
            "effect_rects": {k: list(v) for k, v in app.nav.rects.items()},
            "log_rects": {k: list(v) for k, v in app.logs.rects.items()},
            "camera_rects": {k: list(v) for k, v in app.viewport.camera_row.rects.items()},
            "views": s.views,
            "turntable": s.turntable,
            "compare": {"mode": s.compare.mode, "wipe": s.compare.wipe, "showing": s.compare.showing(s.model),
                        "rects": {k: list(v) for k, v in app.viewport.compare.rects.items()}},
            "view_rects": {k: list(v) for k, v in app.viewport.controls.rects.items()},
            "channel": app.viewport.controls.channel,
            "gizmo_rects": {k: list(v) for k, v in app.params.gizmos.rects.items()},
            "colour_rects": {k: list(v) for k, v in app.params.colours.rects.items()},
            "waveform": None if scopes.waveform is None else scopes.waveform.counts.tolist(),
            "parade": None if scopes.parade is None else [w.counts.tolist() for w in scopes.parade],
            "rgb_histogram": None if scopes.histograms is None else {
                k: list(h.counts) for k, h in scopes.histograms.items()},
            "slots": {slot: s.model.slot_label(slot) for slot in ("A", "B")},
            "active_slot": s.model.active_slot,
            "watch_mode": s.watcher.mode if s.watcher else None,
            "want_text_input": bool(imgui.get_io().want_text_input),
            "passes": [p.spec.name for p in s.renderer.plan.passes] if s.renderer else [],
            "readouts": dict(app.passes.readouts_drawn),  # label -> the text the passes panel drew
            "settled": {**app.settled.report(s), "output_digest": self._output_digest() if digest else None},
            "viewer": {"resource": app.viewer.resource, "channel": app.viewer.settings.channel,
                       "slice": app.viewer.settings.slice, "lo": app.viewer.settings.lo,
                       "hi": app.viewer.settings.hi},
        })
        return out

"""One open effect in the workbench: renderer, parameter model, presets, watcher and log.

Everything the window does that is not a widget lives here, so it runs (and is tested) the
same with or without a window: the GL thread calls `poll()` once per frame to apply file
changes the watcher queued, then `render()`, which re-renders only when something that
affects the image changed. A failed load or build never replaces the last good programs;
its errors go to the log and to `errors` (the viewport overlay) at the original file:line.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fxlab import imageio
from fxlab.app import bookmarks
from fxlab.app.compare import Compare
from fxlab.app.editor import EditorError, open_in_editor
from fxlab.app.env_override import EnvOverride, EnvOverrideError, environment_cubes, with_environments
from fxlab.app.env_override import check_override as check_env_override
from fxlab.app.logbook import LogBook, LogEntry, parse_messages
from fxlab.app.mesh_override import MeshOverrideError, check_override, with_meshes
from fxlab.app.opening import (
    OpenedEffect,
    effect_presets,
    open_effect,
    preset_camera,
    preset_env_overrides,
    read_preset,
)
from fxlab.app.params_model import ParamModel
from fxlab.app.readouts import Readout
from fxlab.app.readouts import evaluate as evaluate_readouts
from fxlab.app.thumbnails import ThumbnailCache, shrink, thumbnail_key
from fxlab.effects import Effect, EffectError, load_effect
from fxlab.gl.present import bind_screen
from fxlab.gl.timing import PassTiming
from fxlab.live.deps import DependencyMap, effect_dependencies
from fxlab.live.policy import ReloadPlan, plan_reload
from fxlab.live.watcher import FileChange, FileWatcher
from fxlab.params.spec import ParamSpec
from fxlab.presets.model import Preset, PresetError, dump_preset
from fxlab.presets.store import save_preset
from fxlab.runtime.executor import Renderer, RenderError, default_timing
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.introspect import mark_effect_active
from fxlab.runtime.supersample import SupersampleError, downsample, supersampled_size
from fxlab.scene.camera import OrbitCamera
from fxlab.viewtransform import View, apply_view

LINEAR_SUFFIXES = (".exr", ".npy")
TURNTABLE_DEG_PER_S = 30.0
TIME_UNIFORMS = frozenset({"u_time", "u_timeDelta", "u_frame"})


@dataclass
class ReloadRecord:
    """When a reload's first file event happened, when it was applied and first presented."""

    reasons: list[str]
    first_event: float | None
    applied: float
    ok: bool
    presented: float | None = None

    @property
    def latency_ms(self) -> float | None:
        if self.presented is None or self.first_event is None:
            return None
        return (self.presented - self.first_event) * 1000.0


class Session:
    def __init__(
        self,
        ctx: Any,
        effect: str | Path | OpenedEffect,
        *,
        preset: str | None = None,
        size: tuple[int, int] = (640, 360),
        watch: bool = True,
        wake: Callable[[], None] | None = None,
        ss: int = 1,
    ) -> None:
        self.ctx = ctx
        self.log = LogBook()
        self.size = size
        self.ss = ss  # supersampling: the renderer draws at ss times `size`; screenshots average it down
        supersampled_size(size, ss)
        opened = effect if isinstance(effect, OpenedEffect) else open_effect(effect, preset)
        self.project = opened.project
        self.effect: Effect = opened.effect
        self.renderer: Renderer | None = None
        self.errors: list[LogEntry] = []
        self.broken = False
        self.timings: list[PassTiming] = []
        self.skipped: list[str] = []  # passes the last frame left out (switched off, enabled_by off)
        self.render_ms = 0.0
        self.readouts: list[Readout] = []  # the effect's `readouts:` on the last frame
        self.rendered_frames = 0
        self.reloads = 0
        self.last_reload: ReloadRecord | None = None
        self.disabled: set[str] = set()
        self.time = 0.0
        self.frame = 0
        self.playing = True
        self._preset: Preset | None = None
        self._last_key: tuple[Any, ...] | None = None
        self._generation = 0  # bumps whenever the renderer's programs or textures change
        self._pending_present: ReloadRecord | None = None
        for w in self.effect.warnings:
            self.log.add("warning", w)
        self._preset = opened.preset
        # slot -> file of the designer's own meshes (picked, dropped or from the preset); open_effect applied them
        self.mesh_overrides: dict[str, str] = dict(opened.preset.meshes) if opened.preset else {}
        self._meshes_pending: str | None = None  # why the effect must be rebuilt with new mesh overrides
        # cube resource -> the designer's HDRI in it (from the preset or set_environment); open_effect applied them
        self.env_overrides: dict[str, EnvOverride] = preset_env_overrides(opened.preset) if opened.preset else {}
        values: dict[str, Any] = dict(opened.values)
        preset_path = opened.preset_path
        for w in opened.preset_warnings:
            self.log.add("warning", w)
        self._build_renderer()
        self.model = ParamModel(self._marked(self.effect), values,
                                preset_name=self._preset.name if self._preset else None, preset_path=preset_path)
        self.model.on_view = self._set_view
        self.camera = OrbitCamera.from_spec(self.effect.spec.camera)
        self._camera_spec = self.effect.spec.camera
        self.save_camera = False  # a save writes the current view into the preset (`camera:`)
        self.view = View()  # how a float (HDR) output becomes a picture: viewport and screenshots
        self.compare = Compare()  # A/B shown together (wipe, side by side): the other slot's picture
        self.turntable = False  # the camera orbits on its own (TURNTABLE_DEG_PER_S), playing or not
        self.views: dict[str, dict[str, Any]] = {}
        self.thumbnails = ThumbnailCache()
        self._thumbs_wanted: dict[str, Path] = {}  # content hash -> preset file, rendered one per frame
        self._thumbs_failed: set[str] = set()
        self._thumb_keys: dict[Path, tuple[tuple[int, int, int], str | None]] = {}
        self.load_views()
        self._use_preset_camera(self._preset)
        self.deps: DependencyMap = effect_dependencies(self.effect, self.effect.preset_roots, self.model.values)
        self._watched_textures = self._texture_values()
        self.watcher: FileWatcher | None = None
        if watch:
            self.watcher = FileWatcher(self.deps.directories(), on_change=(lambda _c: wake()) if wake else None)
            self.watcher.track(self.deps.files())
            self.watcher.track(effect_presets(self.effect).values())
            self.watcher.start()
            for note in self.watcher.notes:
                self.log.add("warning", note)
        where = _short(str(self.effect.root), Path.cwd())
        self.log.add("info", f"opened {self.effect.name} ({where}) at {size[0]}x{size[1]}, watching "
                             f"{len(self.deps.directories())} folders ({self.watcher.mode if self.watcher else 'off'})")

    # -- building ---------------------------------------------------------------------------

    def _build_renderer(self) -> bool:
        bind_screen(self.ctx)  # a framebuffer released by someone else must not stay bound
        try:
            self.renderer = Renderer(self.ctx, self.effect, supersampled_size(self.size, self.ss),
                                     timing=default_timing(self.ctx))
        except RenderError as exc:
            self._fail(exc.messages, "the effect does not build yet; fix it and save")
            return False
        self._generation += 1
        return True

    def _marked(self, effect: Effect) -> list[ParamSpec]:
        built = self.renderer.programs if self.renderer is not None and self.renderer.effect is effect else None
        params, note = mark_effect_active(effect, self.ctx, built)  # reuses the renderer's programs: one compile
        if note and not self.broken:
            self.log.add("info", note.splitlines()[0])
        return params

    def _fail(self, messages: list[str], what: str) -> None:
        entries = parse_messages(messages, self._display)
        self.errors = entries
        self.broken = True
        for e in entries:
            self.log.add(e.level, e.text, e.location)
        self.log.add("warning", what)

    def _display(self, path: str) -> str:
        return self.deps.display(Path(path)) if hasattr(self, "deps") else _short(path, self.effect.root)

    @property
    def generation(self) -> int:
        """Bumps whenever the renderer's programs or textures change (a cached read-back is stale)."""
        return self._generation

    @property
    def uses_time(self) -> bool:
        r = self.renderer
        return r is not None and any(p.active_uniforms() & TIME_UNIFORMS for p in r.programs.values())

    @property
    def animating(self) -> bool:
        return (self.playing and self.uses_time) or self.turntable

    # -- file changes -----------------------------------------------------------------------

    def poll(self) -> ReloadPlan | None:
        """Apply what the watcher queued since the last frame (call on the GL thread)."""
        if self.watcher is None:
            return None
        changes = self.watcher.drain()
        return self.apply_changes(changes) if changes else None

    def apply_changes(self, changes: list[FileChange]) -> ReloadPlan:
        plan = plan_reload(changes, self.deps, broken=self.broken)
        if plan.effect:
            self.reload_effect(plan.reasons, plan.first_event)
        elif plan.textures:
            self.reload_effect(plan.reasons, plan.first_event, same_effect=True)
        for path in plan.presets:
            self._preset_changed(path)
        return plan

    def reload_effect(self, reasons: list[str], first_event: float | None = None, same_effect: bool = False) -> bool:
        """Load and build the edited effect; on any failure, whatever raised it, keep the last good one."""
        t0 = time.monotonic()
        why = "; ".join(reasons) or "manual reload"
        try:
            return self._reload(reasons, first_event, same_effect, t0, why)
        except Exception as exc:  # noqa: BLE001 - no error of a reload may close the window
            bind_screen(self.ctx)
            self._fail([f"{type(exc).__name__}: {exc}"], f"reload failed ({why}); still showing the last good image")
            self._record(reasons, first_event, t0, ok=False)
            return False

    def _reload(self, reasons: list[str], first_event: float | None, same_effect: bool, t0: float, why: str) -> bool:
        try:
            effect = self.effect if same_effect else load_effect(self.effect.ref, self.project)
            effect = with_meshes(effect, self.mesh_overrides)  # the designer's meshes survive a reload
            effect = with_environments(effect, self.env_overrides)  # and so do their HDRIs
        except (EffectError, MeshOverrideError, EnvOverrideError) as exc:
            messages = exc.messages if isinstance(exc, EffectError) else [str(exc)]
            self._fail(messages, f"reload failed ({why}); still showing the last good image")
            self._record(reasons, first_event, t0, ok=False)
            return False
        bind_screen(self.ctx)  # releasing the old build must not leave a deleted framebuffer bound
        if self.renderer is None:
            self.effect = effect
            if not self._build_renderer():
                self._record(reasons, first_event, t0, ok=False)
                return False
        else:
            errors = self.renderer.reload(effect)
            if errors:
                self._fail(errors, f"reload failed ({why}); still showing the last good image")
                self._record(reasons, first_event, t0, ok=False)
                return False
        self._generation += 1
        self.effect = effect
        self.broken, self.errors = False, []
        added, removed = self.model.adopt(self._marked(effect))
        if effect.spec.camera != self._camera_spec:
            self.camera, self._camera_spec = OrbitCamera.from_spec(effect.spec.camera), effect.spec.camera
        self._refresh_deps()
        ms = (time.monotonic() - t0) * 1000.0
        self.log.add("reload", f"reloaded: {why} ({ms:.0f} ms)")
        for n in added:
            self.log.add("info", f"new parameter {n}")
        for n in removed:
            self.log.add("info", f"parameter {n} is gone (its value comes back if the uniform does)")
        self.reloads += 1
        self._record(reasons, first_event, t0, ok=True)
        return True

    def mesh_slots(self) -> list[str]:
        """The effect's named meshes, in effect.yaml order: what a mesh file can replace."""
        return list(self.effect.spec.meshes)

    def set_mesh(self, slot: str, path: str | None) -> bool:
        """Draw `path` (a mesh file) in mesh slot `slot`, or the effect's own mesh again (None).

        The effect is rebuilt with the file; on any failure (unknown slot, format, size limit,
        unreadable file) the log says why and the last good image stays.
        """
        overrides = dict(self.mesh_overrides)
        if path is None:
            overrides.pop(slot, None)
        else:
            try:
                check_override(self.effect, slot, path)
            except MeshOverrideError as exc:
                self.log.add("error", str(exc))
                return False
            overrides[slot] = path
        before, self.mesh_overrides = self.mesh_overrides, overrides
        what = f"mesh {slot} = {path}" if path else f"mesh {slot} = the effect's own"
        if not self.reload_effect([what]):
            self.mesh_overrides = before
            return False
        return True

    def environment_slots(self) -> list[str]:
        """The effect's input cube resources, in effect.yaml order: what an HDRI file can replace."""
        return environment_cubes(self.effect)

    def set_environment(self, resource: str, override: EnvOverride | None) -> bool:
        """Draw cube `resource` from an HDRI file (rotation, intensity), or its own content again (None).

        The effect is rebuilt; on any failure (no such cube, format, size limit, unreadable file)
        the log says why and the last good image stays.
        """
        overrides = dict(self.env_overrides)
        if override is None:
            overrides.pop(resource, None)
        else:
            try:
                check_env_override(self.effect, resource, override)
            except EnvOverrideError as exc:
                self.log.add("error", str(exc))
                return False
            overrides[resource] = override
        before, self.env_overrides = self.env_overrides, overrides
        what = f"environment {resource} = {override.file}" if override else f"environment {resource} = its own"
        if not self.reload_effect([what]):
            self.env_overrides = before
            return False
        return True

    def _record(self, reasons: list[str], first_event: float | None, t0: float, ok: bool) -> None:
        self.last_reload = ReloadRecord(list(reasons), first_event, t0, ok)
        self._pending_present = self.last_reload if ok else None

    def _texture_values(self) -> tuple[object, ...]:
        return tuple(self.model.values.get(p.name) for p in self.model.params if p.glsl.is_sampler)

    def _refresh_deps(self) -> None:
        self._watched_textures = self._texture_values()
        old = set(self.deps.directories())
        self.deps = effect_dependencies(self.effect, self.effect.preset_roots, self.model.values)
        if self.watcher is not None:
            for d in self.deps.directories():
                if d not in old:
                    self.watcher.watch(d)
            known = self.watcher.tracked()
            self.watcher.track(p for p in self.deps.files() if p not in known)

    def _preset_changed(self, path: Path) -> None:
        current = self.model.preset_path
        name = self.deps.display(path)
        if current is None or Path(current).resolve() != path:
            self.log.add("info", f"{name} changed on disk")
            return
        if self.model.dirty:
            self.log.add("warning", f"{name} changed on disk; your unsaved edits stay (Revert loads the file)")
            return
        if self.switch_preset(str(path)):
            self.log.add("reload", f"{name} changed on disk: reloaded")

    def graph_bound(self) -> dict[str, str]:
        """Sampler uniforms the render graph binds to its resources (pass `reads`) -> the resource.

        These are wiring, not looks: the passes panel shows them, the parameters panel does not.
        A sampler with a @texture file of its own stays a parameter.
        """
        r = self.renderer
        if r is None:
            return {}
        bound = {u: res for planned in r.plan.passes for u, res in planned.spec.reads}
        return {n: res for n, res in bound.items() if (spec := self.model.spec(n)) is None or not spec.texture}

    # -- presets ----------------------------------------------------------------------------

    def presets(self) -> dict[str, Path]:
        return effect_presets(self.effect)

    def switch_preset(self, ref: str) -> bool:
        """Load a preset of the effect into the parameter model (one undo step); False with the issues logged."""
        try:
            preset, path, issues = read_preset(self.effect, ref, params=self.model.params)
        except PresetError as exc:
            for issue in exc.issues:
                self.log.add(issue.severity, str(issue))
            return False
        except Exception as exc:  # noqa: BLE001 - an unreadable preset file is a message, not an exit
            self.log.add("error", f"could not load preset {ref}: {exc}")
            return False
        for issue in issues:
            self.log.add("warning", str(issue))
        before = self.model.preset_name or "the defaults"
        self._preset = preset
        if dict(preset.meshes) != self.mesh_overrides:
            # rebuilt by the next render(), not here: a preset click comes while the UI is drawn
            self.mesh_overrides = dict(preset.meshes)
            self._meshes_pending = f"preset {preset.name} meshes"
        try:
            envs = preset_env_overrides(preset)
        except PresetError as exc:
            for issue in exc.issues:
                self.log.add(issue.severity, str(issue))
            envs = {}
        if envs != self.env_overrides:
            self.env_overrides = envs
            self._meshes_pending = f"preset {preset.name} environments"
        camera = preset_camera(self.effect, preset)
        views = None if camera is None else (self.camera.view_state(), camera.view_state())
        dropped = self.model.apply_preset(preset.name, path, preset.values, views)  # undo gives the view back
        self._use_preset_camera(preset)
        self.log.add("info", f"loaded preset {preset.name}")
        if dropped:
            names = ", ".join(n for n, _, _ in dropped[:4]) + (" ..." if len(dropped) > 4 else "")
            self.log.add("warning", f"loading {preset.name} replaced {len(dropped)} unsaved edit"
                                    f"{'s' if len(dropped) > 1 else ''} of {before} ({names}); "
                                    "Undo (Ctrl+Z) brings them back with that preset")
        return True

    def _set_view(self, view: Any) -> None:
        """Undo or redo of a preset load that set the camera: the view it replaced (or set)."""
        self.camera = self.camera.with_view(view)

    def _use_preset_camera(self, preset: Preset | None) -> None:
        """A preset saved with a view shows it; saving it again keeps the view unless switched off."""
        camera = preset_camera(self.effect, preset)
        if camera is not None:
            self.camera = camera
        self.save_camera = bool(preset is not None and preset.camera)

    def preset_values(self, ref: str) -> dict[str, Any] | None:
        """A preset's values without applying them (for the A/B slots)."""
        try:
            preset, _, _ = read_preset(self.effect, ref, params=self.model.params)
        except Exception as exc:  # noqa: BLE001 - PresetError and anything a broken file raises
            self.log.add("error", str(exc))
            return None
        return dict(preset.values)

    def save_dir(self) -> Path:
        """Where new presets go: beside the current preset, the project's presets folder, or the effect's own."""
        if self.model.preset_path is not None:
            return Path(self.model.preset_path).parent
        return self._presets_home()

    # -- camera views -----------------------------------------------------------------------

    def views_path(self) -> Path:
        """The effect's camera bookmarks: views.json in the folder its new presets go to."""
        return self._presets_home() / bookmarks.FILE_NAME

    def load_views(self) -> dict[str, dict[str, Any]]:
        try:
            self.views = bookmarks.load_views(self.views_path())
        except (bookmarks.BookmarkError, OSError) as exc:
            self.log.add("error", f"camera views: {exc} (left as it is)")
            self.views = {}
        return self.views

    def store_view(self, name: str) -> bool:
        """Bookmark the current view under `name` (replacing one of that name)."""
        try:
            self.views = bookmarks.store_view(self.views_path(), self.views, name, self.camera.view_state())
        except (bookmarks.BookmarkError, OSError) as exc:
            self.log.add("error", f"cannot store the view: {exc}")
            return False
        self.log.add("info", f"stored view {name.strip()} in {_short(str(self.views_path()), self.effect.root)}")
        return True

    def recall_view(self, name: str) -> bool:
        view = self.views.get(name)
        if view is None:
            self.log.add("error", f"no view {name!r}")
            return False
        self.camera = self.camera.with_view(view)
        return True

    def remove_view(self, name: str) -> bool:
        try:
            self.views = bookmarks.remove_view(self.views_path(), self.views, name)
        except OSError as exc:
            self.log.add("error", f"cannot remove the view: {exc}")
            return False
        return True

    # -- jump to editor ---------------------------------------------------------------------

    def open_editor(self, entry: LogEntry) -> bool:
        """Open the file:line a log entry names in the editor (fxlab.toml `editor`, $VISUAL, $EDITOR)."""
        if not entry.location:
            return False
        where, _, line = entry.location.rpartition(":")
        if not where or not line.isdigit():
            where, line = entry.location, "1"
        path = Path(where)
        if not path.is_absolute():
            path = next((base / path for base in (self.effect.root, Path.cwd()) if (base / path).exists()),
                        self.effect.root / path)
        try:
            argv = open_in_editor(path, int(line), self.project.editor)
        except EditorError as exc:
            self.log.add("error", f"jump to editor: {exc}")
            return False
        self.log.add("info", f"opened {path.name}:{line} in {argv[0]}")
        return True

    def _presets_home(self) -> Path:
        where = self.project.save_dir(self.effect.root, self.effect.name)
        if self.effect.peer_format is not None and where == self.effect.root / "presets":
            return where / self.effect.name  # shaders share a folder: each keeps presets/<its name>/
        return where

    def save_preset(self, name: str | None = None) -> Path | None:
        """Save to the current preset (name None) or as a new one; fxlab's own write is not a reload."""
        if not (name or self.model.preset_name):
            self.log.add("error", "cannot save: no preset is loaded; type a name and press Save as")
            return None
        name = (name or self.model.preset_name or "").strip()
        if not name or any(c in name for c in "/\\") or name.startswith("."):
            self.log.add("error", f"cannot save: {name!r} is not a preset name (letters, digits, - and _)")
            return None
        same = name == self.model.preset_name and self.model.preset_path is not None
        path = Path(self.model.preset_path) if same and self.model.preset_path else self.save_dir() / f"{name}.yaml"
        base = self._preset if self._preset is not None else Preset(self.effect.name, name)
        camera = self.camera.view_state() if self.save_camera else {}
        preset = dataclasses.replace(base, name=name, effect=self.effect.name, values=self.model.values_to_save(),
                                     path=path, camera=camera, meshes=dict(self.mesh_overrides),
                                     environments={k: v.as_data() for k, v in self.env_overrides.items()})
        try:
            if self.watcher is not None:
                self.watcher.note_own_write(path, dump_preset(preset, self.model.params))
            save_preset(preset, self.model.params, path)
        except Exception as exc:  # noqa: BLE001 - a failed save is a message; the edits stay in the window
            self.log.add("error", f"could not save preset {name}: {exc}")
            return None
        if self.watcher is not None and path.parent not in self.watcher.directories:
            self.watcher.watch(path.parent)
        self._preset = preset
        self.model.mark_saved(name, path)
        self.log.add("info", f"saved preset {name} to {_short(str(path), self.effect.root)}")
        return path

    def revert(self) -> bool:
        if self.model.preset_path is not None and Path(self.model.preset_path).is_file():
            return self.switch_preset(str(self.model.preset_path))
        return self.model.revert()

    # -- frames -----------------------------------------------------------------------------

    def advance(self, dt: float) -> None:
        if self.turntable:
            self.camera.orbit(TURNTABLE_DEG_PER_S * min(dt, 0.25), 0.0)
        if self.playing:
            self.time += dt
            self.frame += 1

    def inputs(self) -> FrameInputs:
        return FrameInputs(time=self.time, frame=self.frame, camera=self.camera)

    def _key(self) -> tuple[Any, ...]:
        c = self.camera
        cam = (c.yaw, c.pitch, c.distance, tuple(c.target), tuple(c.extent))
        clock = (self.time, self.frame) if self.uses_time else ()
        return (self.model.revision, cam, clock, self.size, frozenset(self.disabled), self._generation,
                self.compare.key(self.model))

    def image_key(self) -> tuple[Any, ...]:
        """Everything the rendered image depends on, as one comparable value (fxlab.app.settled compares it)."""
        return self._key()

    def needs_render(self) -> bool:
        """Something that affects the image changed since the last render (or its failure)."""
        return self.renderer is not None and (self._key() != self._last_key or bool(self._thumbs_wanted))

    # -- preset thumbnails ------------------------------------------------------------------

    def preset_thumbnail(self, name: str) -> tuple[str, np.ndarray] | None:
        """(content hash, RGBA8 image) of a preset's thumbnail; a missing one is rendered by a later render()."""
        path = self.presets().get(name)
        key = None if path is None or self.renderer is None else self._thumbnail_key(path)
        if path is None or key is None or key in self._thumbs_failed:
            return None
        image = self.thumbnails.get(key)
        if image is None:
            self._thumbs_wanted[key] = path
            return None
        return key, image

    def _thumbnail_key(self, path: Path) -> str | None:
        """thumbnail_key, hashed again only when the file's size or time or the generation changed."""
        try:
            st = path.stat()
        except OSError:
            return None
        stamp = (st.st_mtime_ns, st.st_size, self._generation)
        known = self._thumb_keys.get(path)
        if known is None or known[0] != stamp:
            known = (stamp, thumbnail_key(path, self._generation))
            self._thumb_keys[path] = known
        return known[1]

    def _render_thumbnail(self) -> None:
        """One wanted thumbnail, before the frame's own render (which then runs again)."""
        key, path = self._thumbs_wanted.popitem()
        assert self.renderer is not None
        try:
            preset, _, _ = read_preset(self.effect, str(path), params=self.model.params)
            values = {**{p.name: p.default for p in self.model.params}, **preset.values}
            camera = preset_camera(self.effect, preset) or OrbitCamera.from_spec(self.effect.spec.camera)
            self.renderer.render(values, FrameInputs(time=0.0, frame=0, camera=camera), skip=frozenset(self.disabled))
            image = self.renderer.output_image()
        except Exception:  # noqa: BLE001 - a broken preset gets no thumbnail; loading it says why
            self._thumbs_failed.add(key)
            return
        image = image[0] if image.ndim == 4 else image
        small = shrink(image.astype(np.float64) / (255.0 if image.dtype == np.uint8 else 1.0))
        if image.dtype != np.uint8:
            small = apply_view(small, self.view)
        self.thumbnails.put(key, imageio.to_uint8(small))

    def render(self, force: bool = False) -> bool:
        """Render a frame if anything that affects it changed; True when it did."""
        if self._meshes_pending is not None:
            why, self._meshes_pending = self._meshes_pending, None
            self.reload_effect([why])
        if self.renderer is None:
            return False
        if self._thumbs_wanted:
            self._render_thumbnail()
            force = True  # the renderer's textures now hold the thumbnail's look
        key = self._key()
        if key == self._last_key and not force:
            return False
        if self._texture_values() != self._watched_textures:
            self._refresh_deps()  # a texture slot now names another file: watch that one
        t0 = time.perf_counter()
        try:
            other = self.compare.other_values(self.model)
            if other is not None:  # the other slot first, so the textures hold the look on screen after
                self.renderer.render(other, self.inputs(), skip=frozenset(self.disabled))
                self.compare.keep(self.ctx, self.renderer.output_image())
            result = self.renderer.render(self.model.frame_values(), self.inputs(), skip=frozenset(self.disabled))
        except RenderError as exc:
            if key[-1] != (self._last_key or (None,))[-1] or not self.errors:
                self._fail(exc.messages, "rendering failed")
            self._last_key = key
            return False
        self.render_ms = (time.perf_counter() - t0) * 1000.0
        self.timings = result.timings
        self.skipped = list(result.skipped)
        if self.effect.spec.readouts:
            self.readouts = evaluate_readouts(self.effect.spec, self.model.values, self._read_back)
        self.rendered_frames += 1
        self._last_key = key
        self.model.frame_rendered()  # a clicked @button was true for this frame only
        return True

    def _read_back(self, resource: str) -> np.ndarray | None:
        """A resource's texels after the frame, or None when the renderer cannot give them (a readout shows '-')."""
        if self.renderer is None:
            return None
        try:
            return self.renderer.read(resource)
        except RenderError:
            return None

    def presented(self, now: float | None = None) -> None:
        """The window showed the latest render: completes a pending reload's latency record."""
        if self._pending_present is not None:
            self._pending_present.presented = time.monotonic() if now is None else now
            self._pending_present = None

    def resize(self, size: tuple[int, int]) -> bool:
        if size == self.size or self.renderer is None:
            self.size = size if self.renderer is None else self.size
            return False
        try:
            bind_screen(self.ctx)
            self.renderer.resize(supersampled_size(size, self.ss))
        except SupersampleError as exc:
            self.log.add("error", f"cannot render at {size[0]}x{size[1]}: {exc}")
            return False
        except RenderError as exc:
            self.log.add("error", f"cannot render at {size[0]}x{size[1]}: {'; '.join(exc.messages)}")
            return False
        self.size = size
        self._generation += 1
        self.log.add("info", f"render size {size[0]}x{size[1]}")
        return True

    def screenshot_path(self, suffix: str) -> Path:
        """out/screenshots/EFFECT-YYYYmmdd-HHMMSS.SUFFIX under the working folder."""
        return Path("out") / "screenshots" / f"{self.effect.name}-{time.strftime('%Y%m%d-%H%M%S')}{suffix}"

    def screenshot(self, path: Path | None = None) -> Path | None:
        """The output at render resolution as PNG (default out/screenshots/EFFECT-TIME.png).

        A float (HDR) output goes through the session's view transform, as in the viewport; a
        path ending in .exr or .npy gets the linear values instead.
        """
        if self.renderer is None:
            self.log.add("error", "nothing rendered yet: no screenshot")
            return None
        target = path or self.screenshot_path(".png")
        try:
            image = self.renderer.output_image()
            if image.ndim == 4:
                image = image[0]
            if self.ss > 1 and image.shape[:2] == (self.size[1] * self.ss, self.size[0] * self.ss):
                image = downsample(image, self.ss)
            suffix = target.suffix.lower()
            if suffix in LINEAR_SUFFIXES:
                out = imageio.save_linear(target, image)
            else:
                out = imageio.save_png(target, apply_view(image, self.view) if image.dtype != np.uint8 else image)
        except Exception as exc:  # noqa: BLE001 - an unwritable folder must not close the window
            self.log.add("error", f"screenshot failed: {exc}")
            return None
        self.log.add("info", f"screenshot {out} ({image.shape[1]}x{image.shape[0]})")
        return out

    def close(self) -> None:
        if self.watcher is not None:
            self.watcher.stop()
        self.compare.release()
        if self.renderer is not None:
            self.renderer.release()
            self.renderer = None


def _short(path: str, root: Path) -> str:
    """A path relative to `root` (or the working folder) when it lies inside, else as given."""
    p = Path(path)
    for base in (root, Path.cwd()):
        try:
            rel = p.resolve().relative_to(base.resolve())
        except (ValueError, OSError):
            continue
        if str(rel) != ".":
            return str(rel)
    return str(p)

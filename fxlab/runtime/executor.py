"""Runs a compiled Plan on a GL context: one `render()` call is one frame.

The renderer draws into textures it owns; the CLI reads them back, the workbench shows
them. Everything an effect needs (plan, programs, meshes, textures) is built as one unit and
adopted only when all of it succeeded, so a broken edit keeps the last good image on screen
(`reload`). Every failure, GL's included, ends as a RenderError that names the pass,
resource or file:line at fault. A frame whose structure is the one of a frame before is
replayed from that frame's recording (fxlab.runtime.replay) instead of being derived again.
"""

from __future__ import annotations

import functools
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fxlab import imageio
from fxlab.effects import Effect
from fxlab.gl import context as glcontext
from fxlab.gl.context import GL_EXCEPTIONS, NO_ERROR, error_flag, pending_error
from fxlab.gl.draw import FRAME_STATE, Geometry, upload_geometry
from fxlab.gl.program import Program, ShaderBuildError, UniformError, build_program
from fxlab.gl.textures import GpuTexture, create_texture
from fxlab.gl.timing import PassTimer, PassTiming
from fxlab.graph.compile import compile_plan
from fxlab.graph.errors import GraphError
from fxlab.graph.plan import Plan
from fxlab.graph.spec import condition_holds, condition_param
from fxlab.params.spec import ParamSpec, Value
from fxlab.runtime import TIMING_METHODS, audio
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.introspect import without_initializers
from fxlab.runtime.passes import CAMERA_STATE, FrameEnv, PassRunner
from fxlab.runtime.programs import ProgramPool
from fxlab.runtime.replay import MAX_RECORDINGS, Changes, Frame, Keys, Recorder, Recording
from fxlab.runtime.resources import ResourceError, ResourceSet, SceneMesh, build_mesh, mesh_key
from fxlab.runtime.texture_pool import TexturePool
from fxlab.sandbox import outside_message
from fxlab.scene.camera import OrbitCamera

_FAILURES: tuple[type[Exception], ...] = (ValueError, *GL_EXCEPTIONS)
_PASS_FAILURES: tuple[type[Exception], ...] = (UniformError, ResourceError, *_FAILURES)


class RenderError(Exception):
    """The effect cannot run: every message names the pass, resource or file:line at fault."""

    def __init__(self, messages: list[str]) -> None:
        self.messages = messages
        super().__init__("\n".join(messages))


@dataclass
class FrameResult:
    timings: list[PassTiming] = field(default_factory=list)
    captures: dict[str, np.ndarray] = field(default_factory=dict)  # "pass" or "pass:resource" -> data
    skipped: list[str] = field(default_factory=list)


def _plan(effect: Effect, keep: Collection[str]) -> Plan:
    try:
        return compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params(), keep=keep)
    except GraphError as exc:
        raise RenderError([str(d) for d in exc.diagnostics]) from None


@dataclass
class _Build:
    """Everything one effect needs at one output size, created and released together."""

    plan: Plan
    programs: dict[str, Program] = field(default_factory=dict)
    program_keys: dict[str, tuple[Any, ...]] = field(default_factory=dict)  # the sources each was linked from
    borrowed_programs: set[str] = field(default_factory=set)  # programs still owned by the build they came from
    meshes: dict[str, SceneMesh] = field(default_factory=dict)
    mesh_keys: dict[str, tuple[Any, ...]] = field(default_factory=dict)  # what each mesh was built from
    borrowed_meshes: set[str] = field(default_factory=set)  # meshes still owned by the build they came from
    resources: ResourceSet | None = None
    runners: list[PassRunner] = field(default_factory=list)
    keys: Keys | None = None  # None: this build is never replayed (an @audio texture is written every frame)
    recordings: dict[tuple[Any, ...], Recording] = field(default_factory=dict)  # by Keys.key

    def release(self, keep_programs: bool = False) -> None:
        self.recordings.clear()
        for r in self.runners:
            r.release()
        if self.resources is not None:
            self.resources.release()
        for name, m in self.meshes.items():
            if name not in self.borrowed_meshes:
                m.geometry.release()
        if not keep_programs:
            for name, p in self.programs.items():
                if name not in self.borrowed_programs:
                    p.release()


def _where(effect: Effect, line: int) -> str:
    return f"{effect.spec.path}:{line}" if line else str(effect.spec.path)


class Renderer:
    """Owns programs, textures and meshes of one effect at one output size."""

    def __init__(self, ctx: Any, effect: Effect, output_size: tuple[int, int], *,
                 keep: Collection[str] = (), timing: str | None = None,
                 pool: ProgramPool | None = None, textures: TexturePool | None = None,
                 replay: bool = True) -> None:  # fmt: skip
        """`pool` lends programs kept from earlier Renderers (fxlab.runtime.programs) and `textures`
        input textures (fxlab.runtime.texture_pool); they stay the pools'.

        `replay` False derives every frame through the executor (the reference the replay is tested against)."""
        if timing == "auto":
            timing = default_timing(ctx)
        if timing is not None and timing not in TIMING_METHODS:
            raise RenderError([f"unknown timing method '{timing}' (valid: auto, {', '.join(TIMING_METHODS)})"])
        self.ctx = ctx
        self.effect = effect
        self.pool = pool
        self.texture_pool = textures
        self.keep = tuple(keep)
        self.output_size = output_size
        self.timing = timing
        self.replay = replay
        self.warnings: list[str] = []
        self._changes = Changes()
        self._gl_error = error_flag(ctx)
        self._frame_start = functools.partial(FRAME_STATE.pop, id(ctx), None)  # draw.frame_start, one C call
        self.camera = OrbitCamera.from_spec(effect.spec.camera)
        self._file_textures: dict[str, GpuTexture] = {}
        self._sounds: dict[str, audio.Sound | None] = {}  # @audio slots: decoded once per bound file
        self._written: dict[str, float] = {}  # @audio slot -> the frame time its texture holds
        self._frame_time = 0.0
        self._cameras: dict[tuple[Any, ...], Any] = {}  # camera matrices by camera state and target size
        self._defaults: tuple[Effect | None, dict[str, Value]] = (None, {})  # parameter defaults of self.effect
        glcontext.set_seamless_cube(ctx, True)
        self._b = self._build(effect, output_size)
        self._check_each_pass = True  # the first frame after any build checks GL after every pass
        self._timer = PassTimer(ctx, timing) if timing else None  # after the build: nothing to leak if it fails

    # -- building ---------------------------------------------------------------------------

    def _build(self, effect: Effect, size: tuple[int, int], programs: dict[str, Program] | None = None,
               reuse: ResourceSet | None = None) -> _Build:  # fmt: skip
        """Build plan, programs, meshes and textures; on any failure release what was made and raise.

        `reuse` is the current build's resources: unchanged input textures, render targets,
        meshes and programs are borrowed from the current build (the caller adopts them once it
        swaps builds)."""
        b = _Build(_plan(effect, self.keep) if programs is None else self.plan)
        lender = None if reuse is None else self._b
        try:
            if programs is not None:
                b.programs = programs
            else:
                self._programs(b, effect, lender)
            self._meshes(b, effect, size, lender)
            try:
                b.plan.check_size(size)  # refuse oversized or empty targets before allocating any
                b.resources = ResourceSet(self.ctx, b.plan, effect.root, size, reuse=reuse, pool=self.texture_pool)
            except GraphError as exc:
                raise RenderError([str(d) for d in exc.diagnostics]) from None
            except ResourceError as exc:
                raise RenderError(exc.messages) from None
            params = {p.name: p for p in effect.params}
            for planned in b.plan.passes:
                name = planned.spec.name
                geometry = effect.sources[name].geometry
                try:
                    b.runners.append(PassRunner(self.ctx, planned, b.programs[name], params, b.meshes,
                                                geometry.text if geometry else None))  # fmt: skip
                except _FAILURES as exc:
                    raise RenderError([f"pass '{name}' ({_where(effect, planned.spec.line)}): {exc}"]) from None
            b.keys = _replay_keys(effect, b)
        except BaseException:
            b.release(keep_programs=programs is not None or self.pool is not None)
            raise
        return b

    def _programs(self, b: _Build, effect: Effect, reuse: _Build | None) -> None:
        """Link every pass's program into `b`, or take it from the pool, or borrow it from `reuse`
        (the running build) when the pass's sources are unchanged.

        An edit changes one stage; the other passes keep their programs, and with them the
        machine code llvmpipe compiled for them at their first draws. A Renderer writes every
        parameter uniform each frame and binds every sampler, so a kept program draws as a new one.
        """
        errors: list[str] = []
        programs = b.programs
        params = frozenset(p.name for p in effect.params)
        for planned in b.plan.passes:
            name = planned.spec.name
            # Parameters' initializers go (every frame writes their values): Mesa keeps a uniform that
            # has one in the linked program even when nothing reads it, so the programs' active
            # uniforms are then the true set, and the workbench needs no second compile to find it.
            src = without_initializers(effect.sources[name], params)
            key = (name, src.vertex.text, src.fragment.text, src.geometry.text if src.geometry else None)
            own = (*key, *(s.files if s else None for s in (src.vertex, src.fragment, src.geometry)))
            try:
                build = functools.partial(build_program, self.ctx, src.vertex, src.fragment, src.geometry)
                if self.pool is not None:
                    programs[name] = self.pool.get(key, build)
                elif reuse is not None and name in reuse.programs and reuse.program_keys.get(name) == own:
                    programs[name] = reuse.programs[name]
                    b.borrowed_programs.add(name)
                else:
                    programs[name] = build()
                b.program_keys[name] = own
            except ShaderBuildError as exc:
                errors.append(f"pass '{name}': shader build failed:\n{exc}")
        if errors:
            raise RenderError(errors)  # the caller releases what was built

    def active_uniforms(self) -> frozenset[str]:
        """Uniforms some built program reads (passes the plan culled are not built)."""
        return frozenset().union(*(p.active_uniforms() for p in self.programs.values()))

    def _meshes(self, b: _Build, effect: Effect, size: tuple[int, int], reuse: _Build | None) -> None:
        """Build (or borrow from `reuse`, the running build) every mesh the plan draws, into `b`.

        A mesh whose `mesh_key` is unchanged is borrowed: a shader edit does not touch meshes,
        and the suit's are 54k triangles whose level of detail, generation and upload cost tens
        of milliseconds per rebuild. `b` takes them over when the builds are swapped.
        """
        needed = {m for p in b.plan.passes for m in p.spec.draw.meshes}
        for name in sorted(needed):
            spec = effect.spec.meshes[name]
            key = b.mesh_keys[name] = mesh_key(spec, effect.root, (self.camera, size))
            if reuse is not None and name in reuse.meshes and reuse.mesh_keys.get(name) == key:
                b.meshes[name] = reuse.meshes[name]
                b.borrowed_meshes.add(name)
                continue
            try:
                data, model = build_mesh(spec, effect.root, (self.camera, size))
            except Exception as exc:  # scene and loader errors carry their own message
                raise RenderError([f"mesh '{name}' ({_where(effect, spec.line)}): {exc}"]) from None
            geo: Geometry = upload_geometry(self.ctx, data.interleaved(), data.indices)
            b.meshes[name] = SceneMesh(name, data, model, geo)

    @property
    def plan(self) -> Plan:
        return self._b.plan

    @property
    def programs(self) -> dict[str, Program]:
        return self._b.programs

    @property
    def meshes(self) -> dict[str, SceneMesh]:
        return self._b.meshes

    @property
    def resources(self) -> ResourceSet:
        assert self._b.resources is not None
        return self._b.resources

    @property
    def textures(self) -> dict[str, GpuTexture]:
        """Resource name -> its current texture (pooled resources share one)."""
        return self.resources.textures

    def resize(self, output_size: tuple[int, int]) -> None:
        """Reallocate targets for a new output size; an empty or oversized one raises RenderError.

        On failure the renderer keeps its previous size and textures.
        """
        if output_size == self.output_size:
            return
        new = self._build(self.effect, output_size, programs=self.programs, reuse=self._b.resources)
        self._swap(new, keep_programs=True)
        self.output_size = output_size
        self._check_each_pass = True

    def reload(self, effect: Effect) -> list[str]:
        """Adopt an edited effect if everything builds; otherwise keep running the last good one.

        Returns the errors (empty on success). Parameter values live with the caller, so they
        survive either way.
        """
        try:
            new = self._build(effect, self.output_size, reuse=self._b.resources)
        except RenderError as exc:
            return exc.messages
        self._swap(new, keep_programs=self.pool is not None)
        self._check_each_pass = True
        self.effect = effect
        self.camera = OrbitCamera.from_spec(effect.spec.camera)
        self._release_file_textures()
        return []

    def _swap(self, new: _Build, keep_programs: bool) -> None:
        """Make `new` the current build: it takes the input textures it borrowed, the rest of the old one goes."""
        if new.resources is not None:
            new.resources.adopt_inputs()
        for name in new.borrowed_meshes:  # the new build owns them now
            del self._b.meshes[name]
        new.borrowed_meshes.clear()
        for name in new.borrowed_programs:
            del self._b.programs[name]
        new.borrowed_programs.clear()
        self._b.release(keep_programs=keep_programs)
        self._b = new

    def _release_file_textures(self) -> None:
        for t in self._file_textures.values():
            t.release()
        self._file_textures.clear()
        self._written.clear()

    def release(self) -> None:
        self._b.release(keep_programs=self.pool is not None)
        self._release_file_textures()
        if self._timer is not None:
            self._timer.release()

    # -- running ----------------------------------------------------------------------------

    def render(self, values: Mapping[str, Value] | None = None, inputs: FrameInputs | None = None,
               capture: Collection[str] = (), skip: Collection[str] = ()) -> FrameResult:  # fmt: skip
        """Run every planned pass once (repeat passes N times) and return timings and captures.

        `capture` names passes whose written resources are read back right after they run
        (before pooling can reuse the texture), keyed "pass" (first target) and "pass:resource".
        `skip` names passes to leave out of this frame, as if their `enabled_by` were off.
        """
        inputs = inputs or FrameInputs()
        self._frame_start()  # GL state set by others since the last frame is set again by the first bind
        self._frame_time = float(inputs.time)
        if self._defaults[0] is not self.effect:  # per effect, not per frame: the frame of small passes is Python
            self._defaults = (self.effect, {p.name: p.default for p in self.effect.params})
        defaults = self._defaults[1]
        vals: dict[str, Value]
        if not values:
            vals = dict(defaults)
        elif defaults.keys() >= values.keys():  # the common case, merged in one step
            vals = {**defaults, **values}
        else:
            vals = {**defaults, **{k: v for k, v in values.items() if k in defaults}}
        camera = inputs.camera or self.camera
        changed = self._changes.update(vals, inputs, CAMERA_STATE(camera))
        b = self._b
        recorder, key = None, None
        if self.replay and not capture and b.keys is not None:
            key = b.keys.key(vals, skip)
            recording = b.recordings.get(key) if key is not None else None
            if recording is not None and not self._check_each_pass and self._timer is None:
                replayed = self._play(recording, vals, inputs, changed, camera)
                if replayed is not None:
                    return replayed
                return self.render(values, inputs, capture, skip)  # derived, naming the pass at fault
            if recording is None and key is not None:
                recorder = Recorder()
        env = FrameEnv(self.resources, vals, inputs, camera, self.output_size, self._file_texture, self._cameras,
                       recorder)  # fmt: skip
        result = FrameResult()
        # glGetError costs Mesa more than a small pass: after a clean first frame the flag is read
        # once per frame, and a frame that raised it is run again checking after every pass, so
        # that the error still names its pass.
        each = self._check_each_pass or self._timer is not None
        if each:
            pending_error(self.ctx)  # an error left by someone else must not be blamed on the first pass
        for runner in self._b.runners:
            spec = runner.planned.spec
            try:
                if spec.name in skip or not condition_holds(spec.enabled_by, vals):
                    result.skipped.append(spec.name)
                    runner.skip(env)
                else:
                    if self._timer:
                        self._timer.begin()
                    runner.run(env)
                    if self._timer:
                        result.timings.append(self._timer.end(spec.name))
                err = pending_error(self.ctx) if each else None
                if err is not None:
                    raise glcontext.GLError(f"GL reported {err}")
                if spec.name in capture:
                    self._capture(runner, result)
            except _PASS_FAILURES as exc:
                if self._timer:
                    self._timer.cancel()
                self._check_each_pass = True
                raise RenderError([f"pass '{spec.name}' ({_where(self.effect, spec.line)}): {exc}"]) from None
        if not each and pending_error(self.ctx) is not None:
            self._check_each_pass = True
            return self.render(values, inputs, capture, skip)  # again, naming the pass this time
        self._check_each_pass = False
        if recorder is not None and key is not None:
            if len(b.recordings) >= MAX_RECORDINGS:
                b.recordings.clear()
            b.recordings[key] = recorder.finish(result.skipped)
        return result

    def _play(self, recording: Recording, vals: dict[str, Value], inputs: FrameInputs, changed: set[str],
              camera: OrbitCamera) -> FrameResult | None:  # fmt: skip
        """Replay a recorded frame; None when it failed (the caller derives the frame again to name the pass)."""
        try:
            recording.play(Frame(vals, inputs, changed, functools.partial(self._replay_env, vals, inputs, camera)))
            failed = self._gl_error() != NO_ERROR
        except _PASS_FAILURES:
            failed = True
        if failed:
            self._b.recordings.clear()
            self._check_each_pass = True
            self._changes = Changes()  # the next frame writes every uniform
            return None
        return FrameResult([], {}, list(recording.skipped))

    def _replay_env(self, vals: dict[str, Value], inputs: FrameInputs, camera: OrbitCamera) -> FrameEnv:
        """The executor's FrameEnv for a replayed frame (made only when a draw context is derived again)."""
        return FrameEnv(self.resources, vals, inputs, camera, self.output_size, self._file_texture, self._cameras)

    def _capture(self, runner: PassRunner, result: FrameResult) -> None:
        spec = runner.planned.spec
        for n, res in enumerate(spec.writes):
            data = self.textures[res].read()
            result.captures[f"{spec.name}:{res}"] = data
            if n == 0:
                result.captures[spec.name] = data

    def read(self, resource: str, face: int | None = None) -> np.ndarray:
        """Current contents of a resource (see GpuTexture.read for layouts)."""
        if resource not in self.textures:
            known = ", ".join(sorted(self.textures))
            raise RenderError([f"no resource '{resource}' in the compiled plan (have: {known})"])
        try:
            return self.resources.readable(resource).read(face)
        except ResourceError as exc:
            raise RenderError(exc.messages) from None

    def captured(self, result: FrameResult, name: str) -> np.ndarray:
        """What `fxlab render --pass NAME` dumps: a pass's first target, "pass:resource", or a resource."""
        if name in result.captures:
            return result.captures[name]
        pass_name, _, res = name.partition(":")
        planned = self.plan.planned(pass_name)
        if planned is not None and res:
            have = ", ".join(planned.spec.writes)
            raise RenderError([f"pass '{pass_name}' does not write '{res}' (it writes: {have})"])
        if planned is not None:
            raise RenderError([f"pass '{pass_name}' was not captured (pass it in capture=)"])
        return self.read(name)

    def output_image(self) -> np.ndarray:
        return self.read(self.plan.effect.output)

    def _audio_texture(self, p: ParamSpec, path: str) -> GpuTexture:
        """An @audio slot: the bound WAV's waveform/spectrum at this frame's time, silence without one."""
        key = f"audio:{p.name}:{path}"
        if key not in self._sounds:
            sound = None
            if path:
                full = self.effect.root / path
                try:
                    outside = outside_message(full, self.effect.spec.readable_folders(), "audio file")
                    if outside is not None:
                        raise ValueError(outside)
                    sound = audio.read_wav(full)
                except (OSError, ValueError) as exc:
                    self.warnings.append(f"audio '{p.name}': cannot read '{path}' ({exc}); using silence")
            self._sounds[key] = sound
        img = audio.audio_image(p.audio, self._sounds[key], self._frame_time)
        tex = self._file_textures.get(key)
        if tex is None or tuple(tex.size[:2]) != (img.shape[1], img.shape[0]):
            tex = create_texture(self.ctx, "2d", "rgba32f", (img.shape[1], img.shape[0]))
            self._file_textures[key] = tex
        if self._written.get(key) != self._frame_time:
            tex.write(img)
            self._written[key] = self._frame_time
        return tex

    def _file_texture(self, p: ParamSpec, value: Value) -> GpuTexture:
        """Texture parameters load their file once; a missing file gets a placeholder and a warning."""
        if p.audio:
            return self._audio_texture(p, str(value or p.texture or ""))
        path = str(value or p.texture or "")
        key = f"{p.type}:{path}"
        tex = self._file_textures.get(key)
        if tex is not None:
            return tex
        full = (self.effect.root / path) if path else None
        try:
            if full is None:
                raise FileNotFoundError("no texture given")
            outside = outside_message(full, self.effect.spec.readable_folders(), "texture")
            if outside is not None:
                raise ValueError(outside)
            if p.type == "samplerCube":
                data = imageio.load_cross(full)
                tex = create_texture(self.ctx, "cube", "rgba8", (data.shape[2], data.shape[1]))
            else:
                data = imageio.load_image(full)
                tex = create_texture(self.ctx, "2d", "rgba8", (data.shape[1], data.shape[0]),
                                     wrap="repeat", mipmaps=True)  # fmt: skip
            tex.write(data)
        except (OSError, ValueError) as exc:
            self.warnings.append(f"texture '{p.name}': cannot load '{path}' ({exc}); using a placeholder")
            tex = _placeholder(self.ctx, p.type)
        self._file_textures[key] = tex
        return tex


def _replay_keys(effect: Effect, b: _Build) -> Keys | None:
    """What a recording of this build depends on besides uniforms; None when it cannot be replayed."""
    assert b.resources is not None
    params = {p.name: p for p in effect.params}
    if any(p.audio for r in b.runners for p in r.samplers):
        return None  # its texture follows the frame's time: written by the executor every frame
    names: set[str] = {p.name for r in b.runners for p in r.samplers}  # the texture files they pick
    conditions = [r.planned.spec.enabled_by for r in b.runners]
    conditions += [effect.spec.meshes[m.name].enabled_by for r in b.runners for m in r.meshes]
    names.update(condition_param(c) for c in conditions if c)
    for r in b.runners:
        spec = r.planned.spec
        names.update(spec.polygon_offset_params or ())
        if spec.seamless_param is not None:
            names.add(spec.seamless_param)
    return Keys(sorted(n for n in names if n in params), sorted(b.plan.pingpong), b.resources)


def _placeholder(ctx: Any, sampler_type: str) -> GpuTexture:
    """Magenta/black checker: impossible to mistake for real content."""
    check = (np.indices((8, 8)).sum(axis=0) % 2).astype(np.float32)
    img = np.stack([check, np.zeros_like(check), check, np.ones_like(check)], axis=-1)
    if sampler_type == "samplerCube":
        tex = create_texture(ctx, "cube", "rgba8", (8, 8), filter="nearest")
        tex.write(np.stack([img] * 6))
    else:
        tex = create_texture(ctx, "2d", "rgba8", (8, 8), filter="nearest", wrap="repeat")
        tex.write(img)
    return tex


def default_timing(ctx: Any) -> str:
    """'finish' on software renderers (their timer queries miss rasterisation), else 'timer-query'."""
    return "finish" if glcontext.renderer_info(ctx).is_software else "timer-query"

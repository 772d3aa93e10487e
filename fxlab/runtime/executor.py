"""Runs a compiled Plan on a GL context: one `render()` call is one frame.

The renderer draws into textures it owns; the CLI reads them back, the workbench shows
them. Shader programs are swapped only when a new build succeeds, so a broken edit keeps
the last good image on screen (`reload`).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fxlab import imageio
from fxlab.effects import Effect
from fxlab.gl import context as glcontext
from fxlab.gl.draw import (
    PassState,
    apply_state,
    fullscreen_vertex_array,
    mesh_vertex_array,
    upload_geometry,
)
from fxlab.gl.program import Program, ShaderBuildError, build_program
from fxlab.gl.targets import RenderTarget, clear_attachments, create_target
from fxlab.gl.textures import GpuTexture, create_texture
from fxlab.gl.timing import PassTimer, PassTiming
from fxlab.graph.compile import compile_plan
from fxlab.graph.errors import GraphError
from fxlab.graph.plan import Plan, PlannedPass
from fxlab.params.spec import ParamSpec, Value
from fxlab.runtime.frame import DrawContext, FrameInputs, camera_context, cube_context
from fxlab.runtime.resources import (
    ResourceError,
    SceneMesh,
    allocate,
    build_mesh,
    load_input,
    texture_size,
)
from fxlab.scene.camera import OrbitCamera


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


class Renderer:
    """Owns programs, textures and meshes of one effect at one output size."""

    def __init__(
        self,
        ctx: Any,
        effect: Effect,
        output_size: tuple[int, int],
        *,
        keep: Collection[str] = (),
        timing: str | None = None,
    ) -> None:
        self.ctx = ctx
        self.effect = effect
        self.keep = tuple(keep)
        self.output_size = output_size
        self.timing = timing
        self.warnings: list[str] = []
        self.plan = _plan(effect, self.keep)
        self.programs: dict[str, Program] = {}
        self._vaos: dict[tuple[str, str], Any] = {}
        self.textures: dict[str, GpuTexture] = {}
        self._spares: dict[str, GpuTexture] = {}  # second textures of ping-pong resources
        self._inputs: dict[str, GpuTexture] = {}
        self._file_textures: dict[str, GpuTexture] = {}
        self._targets: dict[tuple[Any, ...], RenderTarget] = {}
        self.meshes: dict[str, SceneMesh] = {}
        self.camera = OrbitCamera.from_spec(effect.spec.camera)
        self._timer = PassTimer(ctx, timing) if timing else None
        glcontext_enable_seamless(ctx)
        errors = self._build_programs(effect)
        if errors:
            raise RenderError(errors)
        self._build_meshes()
        self._allocate()

    # -- building ---------------------------------------------------------------------------

    def _build_programs(self, effect: Effect) -> list[str]:
        errors: list[str] = []
        programs: dict[str, Program] = {}
        for planned in self.plan.passes:
            name = planned.spec.name
            src = effect.sources[name]
            try:
                programs[name] = build_program(self.ctx, src.vertex, src.fragment, src.geometry)
            except ShaderBuildError as exc:
                errors.append(f"pass '{name}': shader build failed:\n{exc}")
        if not errors:
            for old in self.programs.values():
                old.release()
            self.programs = programs
            self._vaos.clear()
        else:
            for p in programs.values():
                p.release()
        return errors

    def _build_meshes(self) -> None:
        needed = {m for p in self.plan.passes for m in p.spec.draw.meshes}
        for name in sorted(needed):
            spec = self.effect.spec.meshes[name]
            try:
                data, model = build_mesh(spec, self.effect.root)
            except Exception as exc:  # scene errors carry their own message
                raise RenderError([f"mesh '{name}' (effect.yaml:{spec.line}): {exc}"]) from None
            geo = upload_geometry(self.ctx, data.interleaved(), data.indices)
            self.meshes[name] = SceneMesh(name, data, model, geo)

    def _allocate(self) -> None:
        try:
            self.plan.check_size(self.output_size)  # refuse oversized targets before allocating any
        except GraphError as exc:
            raise RenderError([str(d) for d in exc.diagnostics]) from None
        errors: list[str] = []
        slot_textures: dict[int, GpuTexture] = {}
        pingpong = {r for p in self.plan.passes for r in p.pingpong}
        for name, res in self.plan.resources.items():
            try:
                if res.is_input:
                    if name not in self._inputs:
                        self._inputs[name] = load_input(self.ctx, res, self.effect.root)
                    self.textures[name] = self._inputs[name]
                    continue
                size = texture_size(res, self.output_size)
                slot = self.plan.pool_slots.get(name)
                if slot is not None and slot in slot_textures:
                    self.textures[name] = slot_textures[slot]
                    continue
                tex = allocate(self.ctx, res, size)
                self.textures[name] = tex
                if slot is not None:
                    slot_textures[slot] = tex
                if name in pingpong:
                    self._spares[name] = allocate(self.ctx, res, size)
                if res.persistent:
                    init = tuple(res.initial_clear())
                    self._clear_texture(tex, (init * 4)[:4] if len(init) == 1 else init)  # type: ignore[arg-type]
            except (ResourceError, ValueError) as exc:
                errors.append(str(exc))
        if errors:
            raise RenderError(errors)

    def resize(self, output_size: tuple[int, int]) -> None:
        """Reallocate size-relative targets; a zero-sized output is refused (the caller skips frames)."""
        if output_size == self.output_size:
            return
        if output_size[0] < 1 or output_size[1] < 1:
            raise RenderError([f"output size {output_size} has no pixels"])
        self._release_targets()
        self.output_size = output_size
        self._allocate()

    def reload(self, effect: Effect) -> list[str]:
        """Adopt an edited effect if everything builds; otherwise keep running the last good one.

        Returns the errors (empty on success). Parameter values live with the caller, so they
        survive either way.
        """
        try:
            plan = _plan(effect, self.keep)
        except RenderError as exc:
            return exc.messages
        old_plan, self.plan = self.plan, plan
        errors = self._build_programs(effect)
        if errors:
            self.plan = old_plan
            return errors
        self.effect = effect
        self._release_targets()
        for m in self.meshes.values():
            m.geometry.release()
        self.meshes.clear()
        for t in self._inputs.values():
            t.release()
        self._inputs.clear()
        try:
            self._build_meshes()
            self._allocate()
        except RenderError as exc:
            return exc.messages
        return []

    def _release_targets(self) -> None:
        for t in self._targets.values():
            t.release()
        self._targets.clear()
        released: set[int] = set()
        for name, tex in list(self.textures.items()):
            if name in self._inputs or id(tex) in released:
                continue
            released.add(id(tex))
            tex.release()
        for tex in self._spares.values():
            tex.release()
        self.textures.clear()
        self._spares.clear()

    def release(self) -> None:
        self._release_targets()
        for t in [*self._inputs.values(), *self._file_textures.values()]:
            t.release()
        for p in self.programs.values():
            p.release()
        for m in self.meshes.values():
            m.geometry.release()

    # -- running ----------------------------------------------------------------------------

    def render(
        self,
        values: Mapping[str, Value] | None = None,
        inputs: FrameInputs | None = None,
        capture: Collection[str] = (),
    ) -> FrameResult:
        """Run every planned pass once (repeat passes N times) and return timings and captures.

        `capture` names passes whose written resources are read back right after they run
        (before pooling can reuse the texture), keyed "pass" (first target) and "pass:resource".
        """
        inputs = inputs or FrameInputs()
        params = {p.name: p for p in self.effect.params}
        vals: dict[str, Value] = {p.name: p.default for p in self.effect.params}
        if values:
            vals.update({k: v for k, v in values.items() if k in params})
        camera = inputs.camera or self.camera
        result = FrameResult()
        for planned in self.plan.passes:
            spec = planned.spec
            if spec.enabled_by and not vals.get(spec.enabled_by, True):
                result.skipped.append(spec.name)
                self._clear_disabled(planned)
                if spec.name in capture:
                    self._capture(planned, result)
                continue
            if self._timer:
                self._timer.begin()
            self._run_pass(planned, vals, params, inputs, camera)
            if self._timer:
                result.timings.append(self._timer.end(spec.name))
            if spec.name in capture:
                self._capture(planned, result)
        return result

    def _capture(self, planned: PlannedPass, result: FrameResult) -> None:
        names = list(planned.spec.color_writes) + ([planned.spec.depth_write] if planned.spec.depth_write else [])
        for n, res in enumerate(names):
            data = self.textures[res].read()
            result.captures[f"{planned.spec.name}:{res}"] = data
            if n == 0:
                result.captures[planned.spec.name] = data

    def read(self, resource: str, face: int | None = None) -> np.ndarray:
        """Current contents of a resource (see GpuTexture.read for layouts)."""
        if resource not in self.textures:
            known = ", ".join(sorted(self.textures))
            raise RenderError([f"no resource '{resource}' in the compiled plan (have: {known})"])
        return self.textures[resource].read(face)

    def output_image(self) -> np.ndarray:
        return self.read(self.plan.effect.output)

    def _clear_texture(self, tex: GpuTexture, value: tuple[float, float, float, float] | None = None) -> None:
        """Fill every face of a texture with its resource's initial value (colour 0, depth 1)."""
        rgba = value or (0.0, 0.0, 0.0, 0.0)
        for face in range(tex.faces):
            colors = [] if tex.fmt.depth else [tex]
            target = self._target(colors, tex if tex.fmt.depth else None, face if tex.faces == 6 else None, None)
            clear_attachments(target, {} if tex.fmt.depth else {0: rgba}, rgba[0] if tex.fmt.depth else None)

    def _clear_disabled(self, planned: PlannedPass) -> None:
        """A disabled pass contributes nothing: targets it would start are cleared, later ones untouched."""
        for res in planned.first_writer_of:
            tex = self.textures.get(res)
            if tex is not None and not self.plan.resources[res].persistent:
                self._clear_texture(tex)

    def _target(
        self, colors: list[GpuTexture], depth: GpuTexture | None, face: int | None, layer: int | None
    ) -> RenderTarget:
        key = (tuple(id(c) for c in colors), id(depth) if depth else None, face, layer)
        target = self._targets.get(key)
        if target is None:
            def index_for(t: GpuTexture) -> int | None:
                if t.faces == 6:
                    return face
                if t.kind in ("3d", "2d_array"):
                    return layer
                return None

            target = create_target(
                self.ctx,
                [(c, index_for(c)) for c in colors],
                (depth, index_for(depth)) if depth else None,
            )
            self._targets[key] = target
        return target

    def _run_pass(
        self,
        planned: PlannedPass,
        vals: Mapping[str, Value],
        params: Mapping[str, ParamSpec],
        inputs: FrameInputs,
        camera: OrbitCamera,
    ) -> None:
        spec = planned.spec
        program = self.programs[spec.name]
        pingpong = set(planned.pingpong)
        for iteration in range(max(1, spec.repeat)):
            colors = [self._write_texture(r, pingpong) for r in spec.color_writes]
            depth = self._write_texture(spec.depth_write, pingpong) if spec.depth_write else None
            first = colors[0] if colors else depth
            assert first is not None
            size = (first.width, first.height)
            faces: list[int | None] = list(spec.faces or range(6)) if first.faces == 6 else [None]
            origin = np.asarray(spec.cube_origin if spec.cube_origin is not None else camera.eye(), dtype=np.float64)
            for face in faces:
                target = self._target(colors, depth, face, spec.layer)
                target.use(spec.viewport)
                if iteration == 0 or all(r in pingpong for r in spec.writes):
                    self._clear(target, planned, spec.viewport)
                if face is None:
                    draw_ctx = camera_context(camera, self.output_size, size)
                else:
                    draw_ctx = cube_context(origin, spec.cube_near, spec.cube_far, self.output_size, size)
                    draw_ctx.face = face
                    draw_ctx.view = draw_ctx.face_views[face] if draw_ctx.face_views is not None else draw_ctx.view
                draw_ctx.iteration = iteration
                draw_ctx.layer = spec.layer or 0
                self._bind_inputs(program, spec.reads, pingpong, vals, params)
                self._set_params(program, vals, params)
                apply_state(self.ctx, target.fbo, _state(planned))
                self._draw(planned, program, draw_ctx, inputs)
            for res in spec.color_writes:
                self.textures[res].build_mipmaps()
            if pingpong:
                for res in pingpong:
                    # the texture just written becomes the resource; the old one is next iteration's target
                    self.textures[res], self._spares[res] = self._spares[res], self.textures[res]

    def _write_texture(self, res: str, pingpong: set[str]) -> GpuTexture:
        return self._spares[res] if res in pingpong else self.textures[res]

    def _clear(
        self, target: RenderTarget, planned: PlannedPass, viewport: tuple[int, int, int, int] | None
    ) -> None:
        """Apply the resolved clear to the attachments it targets (first writers by default)."""
        clear = planned.clear
        spec = planned.spec
        chosen = set(planned.clear_targets)
        colors: dict[int, tuple[float, float, float, float]] = {}
        if clear.color is not None:
            colors = {i: clear.color for i, r in enumerate(spec.color_writes) if r in chosen}
        depth = clear.depth if spec.depth_write and spec.depth_write in chosen else None
        if colors or depth is not None:
            clear_attachments(target, colors, depth, viewport)

    def _bind_inputs(
        self,
        program: Program,
        reads: tuple[tuple[str, str], ...],
        pingpong: set[str],
        vals: Mapping[str, Value],
        params: Mapping[str, ParamSpec],
    ) -> None:
        unit = 0
        for uniform, res in reads:
            tex = self.textures[res]  # for ping-pong this is the previous iteration's result
            tex.use(unit)
            program.set(uniform, unit)
            unit += 1
        bound = {u for u, _ in reads}
        for name in program.active_uniforms():
            p = params.get(name)
            if p is None or name in bound or not p.glsl.is_sampler:
                continue
            tex = self._file_texture(p, vals.get(name))
            tex.use(unit)
            program.set(name, unit)
            unit += 1

    def _file_texture(self, p: ParamSpec, value: Value) -> GpuTexture:
        """Texture parameters load their file once; a missing file gets a placeholder and a warning."""
        path = str(value or p.texture or "")
        key = f"{p.type}:{path}"
        tex = self._file_textures.get(key)
        if tex is not None:
            return tex
        full = (self.effect.root / path) if path else None
        try:
            if full is None:
                raise FileNotFoundError("no texture given")
            if p.type == "samplerCube":
                data = imageio.load_cross(full)
                tex = create_texture(self.ctx, "cube", "rgba8", (data.shape[2], data.shape[1]))
            else:
                data = imageio.load_image(full)
                tex = create_texture(self.ctx, "2d", "rgba8", (data.shape[1], data.shape[0]),
                                     wrap="repeat", mipmaps=True)
            tex.write(data)
        except (OSError, ValueError) as exc:
            self.warnings.append(f"texture '{p.name}': cannot load '{path}' ({exc}); using a placeholder")
            tex = _placeholder(self.ctx, p.type)
        self._file_textures[key] = tex
        return tex

    def _set_params(self, program: Program, vals: Mapping[str, Value], params: Mapping[str, ParamSpec]) -> None:
        for name in program.active_uniforms():
            p = params.get(name)
            if p is None or p.glsl.is_sampler:
                continue
            program.set(name, _gl_value(p, vals.get(name, p.default)))

    def _draw(self, planned: PlannedPass, program: Program, draw_ctx: DrawContext, inputs: FrameInputs) -> None:
        spec = planned.spec
        if spec.draw.kind == "fullscreen":
            for k, v in draw_ctx.values(inputs).items():
                program.set(k, v)
            vao = self._vao(spec.name, "", program)
            vao.render(vertices=3)
            return
        for mesh_name in spec.draw.meshes:
            mesh = self.meshes[mesh_name]
            draw_ctx.model = mesh.model
            for k, v in draw_ctx.values(inputs).items():
                program.set(k, v)
            self._vao(spec.name, mesh_name, program).render()

    def _vao(self, pass_name: str, mesh_name: str, program: Program) -> Any:
        key = (pass_name, mesh_name)
        vao = self._vaos.get(key)
        if vao is None:
            if mesh_name:
                vao = mesh_vertex_array(self.ctx, program, self.meshes[mesh_name].geometry)
            else:
                vao = fullscreen_vertex_array(self.ctx, program)
            self._vaos[key] = vao
        return vao


def _state(planned: PlannedPass) -> PassState:
    spec = planned.spec
    b = spec.blend
    return PassState(
        blend=(b.src, b.dst, b.op, b.src_alpha, b.dst_alpha, b.op_alpha) if b else None,
        depth_test=planned.depth_test,
        depth_func=spec.depth.func,
        depth_write=spec.depth.write,
        cull=spec.cull,
        polygon_offset=spec.polygon_offset,
        color_mask=spec.color_mask,
    )


def _gl_value(p: ParamSpec, value: Value) -> Any:
    """fxlab values to what moderngl's uniform setter wants."""
    if p.type in ("int", "uint") and isinstance(value, bool | float):
        return int(value)
    if p.type == "float" and isinstance(value, int | bool):
        return float(value)
    if isinstance(value, tuple) and p.array_size and p.glsl.components > 1:
        return value
    return value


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


def glcontext_enable_seamless(ctx: Any) -> None:
    glcontext.set_seamless_cube(ctx, True)


def default_timing(ctx: Any) -> str:
    return "finish" if glcontext.renderer_info(ctx).is_software else "timer-query"


def render_paths(effect: Effect) -> list[Path]:
    return sorted(effect.dependencies())

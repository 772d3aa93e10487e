"""Running one planned pass: clears, targets, fixed-function state, bindings, uniforms, draws, ping-pong.

A `PassRunner` is built once per pass and program, so that a frame does no more Python work
than it must: which built-ins and parameters the program uses, its vertex arrays and its
state are decided here, not on every draw. While a frame is recorded (`FrameEnv.recorder`),
every call of a pass that reaches GL is also handed to the recorder (fxlab.runtime.replay),
so that the next frames can make the same calls without deciding them again.
"""

from __future__ import annotations

import copy
import operator
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from functools import partial
from typing import Any

import numpy as np

from fxlab.gl.context import set_seamless_cube
from fxlab.gl.draw import PassState, TargetState, check_state, draw_call, fullscreen_vertex_array, mesh_vertex_array
from fxlab.gl.program import Program
from fxlab.gl.targets import Clear
from fxlab.gl.textures import GpuTexture
from fxlab.graph.plan import PlannedPass
from fxlab.graph.spec import condition_holds
from fxlab.params.spec import ParamSpec, Value
from fxlab.runtime.frame import MODEL_BUILTINS, DrawContext, FrameInputs, camera_context, cube_context
from fxlab.runtime.replay import Recorder
from fxlab.runtime.resources import ResourceSet, SceneMesh
from fxlab.scene.camera import OrbitCamera
from fxlab.shaders.builtins import BUILTIN_NAMES

_SETS_LAYER = re.compile(r"\bgl_Layer\s*=")


@dataclass
class FrameEnv:
    """What every pass of one frame shares."""

    resources: ResourceSet
    values: Mapping[str, Value]
    inputs: FrameInputs
    camera: OrbitCamera
    output_size: tuple[int, int]
    file_texture: Callable[[ParamSpec, Value], GpuTexture]
    cameras: dict[tuple[Any, ...], DrawContext] = field(default_factory=dict)  # kept across frames
    recorder: Recorder | None = None  # set while this frame is recorded for replay

    def camera_context(self, size: tuple[int, int], planes: tuple[float, float] | None = None) -> DrawContext:
        """The camera seen through a target of `size`, recomputed only when the camera moved.

        `planes` replaces the camera's near and far planes (a pass's `camera_near`/`camera_far`:
        the depth-of-field layers split the view volume). numpy is slow for 4x4 matrices:
        recomputing the view per pass cost more than a blur pass.
        """
        c = self.camera
        near, far = planes if planes is not None else (c.near, c.far)
        key = (*camera_state(c, near, far), size, self.output_size)
        base = self.cameras.get(key)
        if base is None:
            if len(self.cameras) > 64:
                self.cameras.clear()
            if planes is not None:
                c = copy.copy(c)
                c.near, c.far = near, far
            base = self.cameras[key] = camera_context(c, self.output_size, size)
        return copy.copy(base)  # a shallow copy: dataclasses.replace costs ten times more


# camera_state(c) as one C call, for what runs before every frame
_CAMERA_FIELDS = ("type", "fov", "extent", "near", "far", "target", "distance", "yaw", "pitch", "up")
CAMERA_STATE: Callable[[OrbitCamera], tuple[Any, ...]] = operator.attrgetter(*_CAMERA_FIELDS)


def camera_state(c: OrbitCamera, near: float | None = None, far: float | None = None) -> tuple[Any, ...]:
    """Everything the camera's matrices follow (with near and far replaced when given)."""
    if near is None and far is None:
        return CAMERA_STATE(c)
    return (c.type, c.fov, c.extent, c.near if near is None else near, c.far if far is None else far, c.target,
            c.distance, c.yaw, c.pitch, c.up)  # fmt: skip


def _do(rec: Recorder | None, fn: Callable[..., object], *args: Any, **kwargs: Any) -> None:
    """Call `fn`; while the frame is recorded, keep the call for the frames that replay it."""
    fn(*args, **kwargs)
    if rec is not None:
        rec.call(fn, *args, **kwargs)


def _prepared(rec: Recorder | None, op: Callable[[], object]) -> None:
    """Make a prepared call (a clear, a bind); while the frame is recorded, keep it."""
    op()
    if rec is not None:
        rec.call(op)


def pass_state(planned: PlannedPass) -> PassState:
    """The fixed-function state of a pass, as GL needs it.

    GL writes no depth while the depth test is off, so a pass that turns the test off but
    still writes depth gets the test on with `always`: the depth is written unconditionally.
    """
    spec = planned.spec
    b = spec.blend
    test, func = planned.depth_test, spec.depth.func
    if not test and spec.depth_write is not None and spec.depth.write:
        test, func = True, "always"
    return PassState(
        blend=(b.src, b.dst, b.op, b.src_alpha, b.dst_alpha, b.op_alpha) if b else None,
        blend_constant=b.constant if b else (0.0, 0.0, 0.0, 0.0),
        depth_test=test,
        depth_func=func,
        depth_write=spec.depth.write,
        cull=spec.cull,
        polygon_offset=spec.polygon_offset,
        color_mask=spec.color_mask,
        alpha_to_coverage=spec.alpha_to_coverage and planned.samples > 1,
    )


class PassRunner:
    """One pass bound to its program: call `run` once per frame (or `skip` when it is disabled)."""

    def __init__(self, ctx: Any, planned: PlannedPass, program: Program, params: Mapping[str, ParamSpec],
                 meshes: Mapping[str, SceneMesh], geometry_text: str | None) -> None:  # fmt: skip
        self.ctx = ctx
        self.planned = planned
        self.program = program
        spec = planned.spec
        self.state = pass_state(planned)
        check_state(self.state)
        self.layered = (geometry_text is not None and spec.layer is None and planned.target_kind in ("cube", "array")
                        and _SETS_LAYER.search(geometry_text) is not None)  # fmt: skip
        active = program.active_uniforms()
        bound = {u for u, _ in spec.reads}
        builtins = active & BUILTIN_NAMES
        self.meshes = [meshes[m] for m in spec.draw.meshes] if spec.draw.kind == "meshes" else []
        self.instances = spec.draw.instances
        self.model_builtins = builtins & MODEL_BUILTINS if self.meshes else frozenset()
        self.pass_builtins = builtins - self.model_builtins
        self.params = [p for n, p in params.items() if n in active and not p.glsl.is_sampler and n not in builtins]
        self.samplers = [p for n, p in params.items() if n in active and p.glsl.is_sampler and n not in bound]
        self.reads = [(u, r) for u, r in spec.reads if u in active]
        self._cube: tuple[tuple[Any, ...], DrawContext] | None = None
        self._bindings: dict[tuple[Any, ...], TargetState] = {}  # (id(target), id(state), clear) -> its bind
        # decided once, not per frame: a frame of small passes is mostly this Python
        self._pingpong = frozenset(planned.pingpong)
        self._writes = spec.writes
        self._values = [(p.name, p.default) for p in self.params]
        # parameters the draw contexts follow: a replayed frame derives them again when one changed
        self.context_params = tuple(n for n in (spec.cube_origin_param, spec.camera_near, spec.camera_far)
                                    if isinstance(n, str))  # fmt: skip
        self._per_face = planned.target_kind == "cube" and not self.layered
        self._indices: list[int | None] = list(planned.faces) if self._per_face else [spec.layer]
        self._uses_builtins = bool(builtins)
        self._msaa = planned.samples > 1  # the targets' MSAA renderbuffers, resolved after the draws
        # u_mouse may be declared vec2 (glslViewer): it then gets the pointer's xy
        self._mouse_xy = program.uniform_type("u_mouse") == ("2f", 1)
        # Ping-pong textures whose spare must first copy the resource: the pass leaves texels unwritten.
        partial = (spec.viewport is not None or spec.draw.kind == "meshes" or spec.blend is not None
                   or not all(spec.color_mask) or (self._per_face and len(planned.faces) < 6))  # fmt: skip
        self._carry = tuple(planned.pingpong) if partial else ()
        if self.meshes:
            self.vaos = [mesh_vertex_array(ctx, program, m.geometry) for m in self.meshes]
        else:
            self.vaos = [fullscreen_vertex_array(ctx, program)]

    @property
    def name(self) -> str:
        return self.planned.spec.name

    @property
    def param_defaults(self) -> list[tuple[str, Value]]:
        """(name, default) of the parameter uniforms the program reads."""
        return self._values

    def release(self) -> None:
        for vao in self.vaos:
            vao.release()
        self.vaos = []

    # -- a frame ----------------------------------------------------------------------------

    def skip(self, env: FrameEnv) -> None:
        """A disabled pass contributes nothing: targets it would start are cleared, later ones untouched."""
        res, rec = env.resources, env.recorder
        for name in self.planned.first_writer_of:
            if not res.plan.resources[name].persistent:
                _do(rec, res.fill_resource, name, res.plan.resources[name].initial_clear)
                _do(rec, res.written, name)

    def run(self, env: FrameEnv) -> None:
        spec = self.planned.spec
        if spec.polygon_offset_params is not None:  # load_effect checked they are float parameters
            offset = tuple(float(env.values.get(n, 0.0)) for n in spec.polygon_offset_params)  # type: ignore[arg-type]
            if offset != self.state.polygon_offset:
                self.state = replace(self.state, polygon_offset=(offset[0], offset[1]))
        seamless = spec.seamless if spec.seamless_param is None else bool(env.values.get(spec.seamless_param, True))
        if seamless:
            self._run(env)
            return
        _do(env.recorder, set_seamless_cube, self.ctx, False)  # context state: only for this pass's draws
        try:
            self._run(env)
        finally:
            _do(env.recorder, set_seamless_cube, self.ctx, True)

    def _run(self, env: FrameEnv) -> None:
        spec = self.planned.spec
        res, rec = env.resources, env.recorder
        pingpong = self._pingpong
        values, program = env.values, self.program
        for name, default in self._values:
            program.set(name, values.get(name, default))
        if rec is not None:
            rec.begin_pass(self)
        for iteration in range(max(1, spec.repeat)):
            for name in self._carry:
                if not self._fully_cleared(name, iteration, pingpong):
                    _do(rec, res.refresh_spare, name)
            colors = [res.write_texture(r, r in pingpong) for r in spec.color_writes]
            depth = res.write_texture(spec.depth_write, spec.depth_write in pingpong) if spec.depth_write else None
            clear = self._clear_with_bind(colors, depth, iteration, pingpong)
            if clear is None:
                self._default_clear(res, colors, depth, iteration, pingpong, rec)
            lead = colors[0] if colors else depth
            assert lead is not None
            size = (lead.width, lead.height)
            base = self._context(env, size, iteration) if self._uses_builtins else None
            self._bind(env, res)
            for index in self._indices:
                target = (res.multisample_target(list(spec.color_writes), spec.depth_write) if self._msaa
                          else res.target(colors, depth, index))  # fmt: skip
                self._explicit_clear(target, iteration, pingpong, rec)
                _prepared(rec, self._binding(target, clear))
                face = base.for_face(index) if base is not None and self._per_face and index is not None else base
                self._draw(face, env, (size, iteration, index))
            if self._msaa:
                for name in spec.writes:
                    _do(rec, res.resolve, name)
            for tex in colors:
                if tex.mipmaps:
                    _do(rec, tex.build_mipmaps)
            for name in pingpong:
                _do(rec, res.swap, name)
        pooled = res.plan.pool_slots
        for name in self._writes:
            if name in pooled:  # for the others, written() has nothing to note
                res.written(name)
                if rec is not None:
                    rec.written(res, name)

    def _binding(self, target: Any, clear: tuple[Any, float | None] | None) -> TargetState:
        """The prepared bind of `target` with this pass's viewport and state (a new state: a new bind)."""
        key = (id(target), id(self.state), clear)  # target and state kept alive by the bind: ids not reused
        bind = self._bindings.get(key)
        if bind is None:
            if len(self._bindings) > 64:
                self._bindings.clear()
            bind = TargetState(self.ctx, target, self.planned.spec.viewport, self.state, clear)
            self._bindings[key] = bind
        return bind

    def _clear_with_bind(self, colors: list[GpuTexture], depth: GpuTexture | None, iteration: int,
                         pingpong: frozenset[str]) -> tuple[Any, float | None] | None:  # fmt: skip
        """The first-writer clear as one glClear right after the bind, when that is the same as clearing first.

        It is when the pass draws one whole 2d target (no cube faces, layers or MSAA), clears every
        texture of it and writes with full masks: then one glClear on the bound framebuffer clears
        exactly what the separate clears would have, and saves binding each texture's own. Returns
        (colour, depth) to clear, or None for the clears of `_default_clear`.
        """
        spec = self.planned.spec
        whole_2d = all(t.attach_kind == "2d" for t in [*colors, *([depth] if depth is not None else [])])
        if spec.clear is not None or self._msaa or self._indices != [None] or not all(spec.color_mask) or not whole_2d:
            return None
        clear, chosen = self.planned.clear, self._chosen(iteration, pingpong)
        if colors and (clear.color is None or not all(r in chosen for r in spec.color_writes)):
            return None
        if depth is not None and (clear.depth is None or spec.depth_write not in chosen or not spec.depth.write):
            return None
        if not colors and depth is None:
            return None
        return (clear.color if colors else None, clear.depth if depth is not None else None)

    def draw_context(self, size: tuple[int, int], iteration: int, index: int | None, mesh: int | None,
                     env: FrameEnv) -> DrawContext:  # fmt: skip
        """The built-ins of one draw as `_run` derives them: a replayed frame asks again when the camera moved."""
        dc = self._context(env, size, iteration)
        if self._per_face and index is not None:
            dc = dc.for_face(index)
        if mesh is not None:
            dc.model = self.meshes[mesh].model
            dc.mesh_index = mesh
        return dc

    def _context(self, env: FrameEnv, size: tuple[int, int], iteration: int) -> DrawContext:
        spec = self.planned.spec
        if self.planned.target_kind == "cube":
            if spec.cube_origin_param is not None:  # load_effect checked it names a vec3 parameter
                origin = np.asarray(env.values[spec.cube_origin_param], dtype=float).reshape(3)
            else:
                origin = np.asarray(spec.cube_origin if spec.cube_origin is not None else env.camera.eye(), dtype=float)
            key = (tuple(origin.tolist()), spec.cube_near, spec.cube_far, env.output_size, size)
            if self._cube is None or self._cube[0] != key:  # six look_at matrices: reuse while nothing moved
                self._cube = (key, cube_context(origin, spec.cube_near, spec.cube_far, env.output_size, size))
            dc = copy.copy(self._cube[1])
        else:
            dc = env.camera_context(size, self._planes(env))
        dc.iteration = iteration
        dc.layer = spec.layer or 0
        return dc

    def _planes(self, env: FrameEnv) -> tuple[float, float] | None:
        """This pass's near and far planes when it sets `camera_near`/`camera_far` (numbers or float parameters).

        A near plane at or below zero means the camera's own; far is kept beyond near, so a slider
        dragged past the other plane gives an empty layer, never a failed frame.
        """
        spec = self.planned.spec
        if spec.camera_near is None and spec.camera_far is None:
            return None

        def value(v: float | str | None, default: float) -> float:
            if v is None:
                return default
            x = env.values.get(v, default) if isinstance(v, str) else v
            return float(x) if isinstance(x, int | float) else default

        near = value(spec.camera_near, env.camera.near)
        near = near if near > 0.0 else env.camera.near
        far = value(spec.camera_far, env.camera.far)
        return near, max(far, near * (1.0 + 1e-6))

    def _chosen(self, iteration: int, pingpong: frozenset[str]) -> tuple[str, ...]:
        """Targets cleared in this iteration: all at the first, only fresh ping-pong textures after."""
        chosen = self.planned.clear_targets
        return chosen if iteration == 0 else tuple(x for x in chosen if x in pingpong)

    def _fully_cleared(self, name: str, iteration: int, pingpong: frozenset[str]) -> bool:
        """Whether the default clear of this iteration sets every texel of `name`'s new texture."""
        if self.planned.spec.clear is not None or name not in self._chosen(iteration, pingpong):
            return False
        clear = self.planned.clear
        return (clear.depth if name == self.planned.spec.depth_write else clear.color) is not None

    def _default_clear(self, res: ResourceSet, colors: list[GpuTexture], depth: GpuTexture | None,
                       iteration: int, pingpong: frozenset[str], rec: Recorder | None) -> None:  # fmt: skip
        """The first-writer rule clears the whole texture (every face, layer and pixel), whatever the viewport."""
        spec = self.planned.spec
        if spec.clear is not None:
            return
        chosen = self._chosen(iteration, pingpong)
        clear = self.planned.clear
        for name, tex in zip(spec.color_writes, colors, strict=True):
            if name in chosen and clear.color is not None:
                if self._msaa:
                    _do(rec, res.fill_resource, name, clear.color)
                else:
                    _prepared(rec, res.filler(tex, clear.color))
        if depth is not None and spec.depth_write in chosen and clear.depth is not None:
            if self._msaa and spec.depth_write is not None:
                _do(rec, res.fill_resource, spec.depth_write, (clear.depth,))
            else:
                _prepared(rec, res.filler(depth, (clear.depth,)))

    def _explicit_clear(self, target: Any, iteration: int, pingpong: frozenset[str], rec: Recorder | None) -> None:
        """A `clear:` written on the pass covers its viewport on the face or layer it draws."""
        spec = self.planned.spec
        if spec.clear is None:
            return
        chosen = self._chosen(iteration, pingpong)
        clear = self.planned.clear
        colors = {i: clear.color for i, r in enumerate(spec.color_writes) if r in chosen and clear.color is not None}
        depth = clear.depth if spec.depth_write in chosen else None
        if colors or depth is not None:
            _prepared(rec, Clear(target, colors, depth, spec.viewport))

    def _bind(self, env: FrameEnv, res: ResourceSet) -> None:
        rec = env.recorder
        units: list[tuple[str, int]] = []
        for uniform, name in self.reads:
            _prepared(rec, res.textures[name].binder(len(units)))  # for ping-pong: the previous iteration's result
            units.append((uniform, len(units)))
        for p in self.samplers:
            _prepared(rec, env.file_texture(p, env.values.get(p.name, p.default)).binder(len(units)))
            units.append((p.name, len(units)))
        for uniform, unit in units:
            self.program.set(uniform, unit)
        if rec is not None:
            rec.constants(units)

    def _draw(self, dc: DrawContext | None, env: FrameEnv, slot: tuple[tuple[int, int], int, int | None]) -> None:
        """Set the built-ins (none when the program declares none: `dc` is None) and draw.

        `slot` (target size, iteration, face or layer) says how to derive `dc` again in a replay."""
        program, inputs, rec = self.program, env.inputs, env.recorder
        if dc is not None:
            for name, value in dc.values(inputs, self.pass_builtins).items():
                program.set(name, value[:2] if name == "u_mouse" and self._mouse_xy else value)
            if rec is not None and self.pass_builtins:
                rec.builtins(self.pass_builtins, copy.copy(dc), partial(self.draw_context, *slot, None),
                             self._mouse_xy, per_mesh=False)  # fmt: skip
        if not self.meshes:
            _prepared(rec, draw_call(self.vaos[0], vertices=3))
            return
        meshes = env.resources.plan.effect.meshes
        for index, (mesh, vao) in enumerate(zip(self.meshes, self.vaos, strict=True)):
            if not condition_holds(meshes[mesh.name].enabled_by, env.values):
                continue  # switched off by its bool parameter (`enabled_by` on the mesh)
            if self.model_builtins and dc is not None:
                dc.model = mesh.model
                dc.mesh_index = index
                for name, value in dc.values(inputs, self.model_builtins).items():
                    program.set(name, value)
                if rec is not None:
                    rec.builtins(self.model_builtins, copy.copy(dc), partial(self.draw_context, *slot, index),
                                 False, per_mesh=True)  # fmt: skip
            _prepared(rec, draw_call(vao, instances=self.instances))

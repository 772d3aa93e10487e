"""Checks of one pass against the effect: references, render targets and shader bindings.

Each problem is recorded with the YAML line of the exact entry at fault; nothing stops at
the first one. What the targets turn out to be (kind, faces, size) is returned for the plan.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

from fxlab.graph.errors import Diagnostics, did_you_mean
from fxlab.graph.plan import ShaderInterface
from fxlab.graph.spec import CUBE_FACES, EffectSpec, PassSpec, ResourceSpec, SizeSpec, condition_param

# resource kind -> the kind of framebuffer a pass writing it draws into
TARGET_KINDS = {"2d": "2d", "depth": "2d", "cube": "cube", "depth_cube": "cube", "2d_array": "array",
                "3d": "3d"}  # fmt: skip


def sampler_types(r: ResourceSpec) -> tuple[str, ...]:
    """GLSL sampler types that may read resource `r` (shadow samplers need `compare`)."""
    shadow = r.compare != "none"
    return {
        "2d": ("sampler2D",),
        "depth": ("sampler2DShadow",) if shadow else ("sampler2D",),
        "cube": ("samplerCube",),
        "depth_cube": ("samplerCubeShadow",) if shadow else ("samplerCube",),
        "3d": ("sampler3D",),
        "2d_array": ("sampler2DArray",),
    }.get(r.kind, ())


@dataclass(frozen=True)
class Targets:
    """What a pass draws into, as the plan needs it."""

    kind: str = "2d"
    faces: tuple[int, ...] = ()
    size: SizeSpec | None = None
    samples: int = 1  # of every attachment (a pass that mixes counts is an error)


def _wh(size: SizeSpec) -> tuple[object, ...]:
    return ("x", size.factor) if size.absolute is None else tuple(size.absolute[:2])


def _check_writes(d: Diagnostics, spec: EffectSpec, p: PassSpec) -> None:
    res, ps, who = spec.resources, (p.name,), f"pass '{p.name}'"
    for x in p.writes:
        line, r = p.line_of(f"writes.{x}"), res.get(x)
        as_depth = x == p.depth_write
        if r is None:
            d.error(line, f"{who}: writes unknown resource '{x}'{did_you_mean(x, res)}", ps)
        elif r.is_input:
            src = f"file '{r.file[0]}'" if r.file else f"generator '{r.generator}'"
            d.error(line, f"{who}: writes '{x}', an input loaded from {src}; inputs are read-only", ps)
        elif r.is_depth and not as_depth:
            d.error(line, f"{who}: writes depth resource '{x}' ({r.format}) as a colour target; "
                          f"use writes: {{color: [...], depth: {x}}}", ps)  # fmt: skip
        elif as_depth and not r.is_depth:
            d.error(line, f"{who}: writes colour resource '{x}' ({r.format}) as its depth target; "
                          "a depth target needs kind depth or depth_cube", ps)  # fmt: skip
    if not p.writes:
        d.error(p.line, f"{who}: writes nothing", ps)


def _check_targets(d: Diagnostics, spec: EffectSpec, p: PassSpec) -> Targets:
    res, ps, who = spec.resources, (p.name,), f"pass '{p.name}'"
    colors = [res[x] for x in p.color_writes if x in res and not res[x].is_input and not res[x].is_depth]
    depth = res.get(p.depth_write or "")
    depth = depth if depth is not None and depth.is_depth and not depth.is_input else None
    ckinds = {TARGET_KINDS[r.kind] for r in colors}
    if len(ckinds) > 1:
        listing = ", ".join(f"{r.name} ({r.kind})" for r in colors)
        d.error(p.line_of("writes"), f"{who}: colour targets of different kinds: {listing}", ps)
    kind = next(iter(ckinds)) if len(ckinds) == 1 else TARGET_KINDS[depth.kind] if depth else "2d"
    if depth is not None and depth.kind == "depth_cube" and kind != "cube":
        d.error(p.line_of(f"writes.{depth.name}"), f"{who}: depth_cube '{depth.name}' needs cube colour "
                                                   "targets (or none)", ps)  # fmt: skip
    attached = colors + ([depth] if depth is not None else [])
    sizes = {_wh(r.size) for r in attached}
    if len(sizes) > 1:
        listing = ", ".join(f"{r.name} ({r.size})" for r in attached)
        d.error(p.line_of("writes"), f"{who}: targets of different sizes in one pass: {listing}", ps)
    samples = _check_samples(d, p, attached)
    layered = [r for r in colors if r.kind in ("2d_array", "3d")]
    if layered and p.layer is None:
        if any(r.kind == "3d" for r in layered):
            d.error(p.line_of("writes"), f"{who}: a 3d target is drawn one slice at a time: give 'layer'", ps)
        elif p.geometry is None:
            d.error(p.line_of("writes"), f"{who}: a 2d_array target needs 'layer', or a geometry shader "
                                         "that sets gl_Layer", ps)  # fmt: skip
        elif depth is not None:
            d.error(p.line_of("writes"), f"{who}: layered rendering into a 2d_array cannot use a 2d "
                                         f"depth target ('{depth.name}')", ps)  # fmt: skip
    elif p.layer is not None:
        if not layered:
            d.error(p.line_of("layer"), f"{who}: 'layer' is only for 2d_array and 3d targets", ps)
        for r in layered:
            if p.layer >= r.layers:
                d.error(p.line_of("layer"), f"{who}: layer {p.layer} is outside '{r.name}' "
                                            f"({r.layers} layers)", ps)  # fmt: skip
    faces: tuple[int, ...] = ()
    if kind == "cube":
        faces = p.faces if p.faces is not None else CUBE_FACES
    elif p.faces is not None:
        d.error(p.line_of("faces"), f"{who}: 'faces' is only for cube targets", ps)
    size = attached[0].size if attached else None
    if p.viewport is not None and size is not None and size.absolute is not None:
        x, y, w, h = p.viewport
        if x + w > size.absolute[0] or y + h > size.absolute[1]:
            d.error(p.line_of("viewport"), f"{who}: viewport {list(p.viewport)} does not fit the "
                                           f"{size} target", ps)  # fmt: skip
    if p.depth.test and depth is None:
        d.warning(p.line_of("depth"), f"{who}: depth test is on but the pass writes no depth target", ps)
    return Targets(kind, faces, size, samples)


def _check_samples(d: Diagnostics, p: PassSpec, attached: list[ResourceSpec]) -> int:
    """One sample count per pass (GL's framebuffer rule); MSAA targets are never ping-ponged."""
    ps, who = (p.name,), f"pass '{p.name}'"
    counts = {r.samples for r in attached}
    if len(counts) > 1:
        listing = ", ".join(f"{r.name} ({r.samples} sample{'s' if r.samples > 1 else ''})" for r in attached)
        d.error(p.line_of("writes"), f"{who}: its targets mix sample counts: {listing}; give every target "
                                     "of one pass the same 'samples'", ps)  # fmt: skip
    samples = max(counts, default=1)
    both = [r.name for r in attached if r.multisampled and r.name in p.read_resources]
    if both:
        d.error(p.line_of("reads"), f"{who}: reads and writes the multisampled '{both[0]}'; ping-pong "
                                    "needs single-sample targets", ps)  # fmt: skip
    if p.alpha_to_coverage and samples == 1:
        d.warning(p.line_of("alpha_to_coverage"), f"{who}: alpha_to_coverage does nothing on single-sample "
                                                  "targets; give its targets 'samples'", ps)  # fmt: skip
    return samples


def _check_shaders(d: Diagnostics, spec: EffectSpec, p: PassSpec, iface: ShaderInterface) -> None:
    res, ps, who = spec.resources, (p.name,), f"pass '{p.name}'"
    bound = dict(p.reads)
    for uniform, x in p.reads:
        line = p.line_of(f"reads.{uniform}")
        glsl = iface.samplers.get(uniform)
        r = res.get(x)
        if glsl is None:
            d.error(line, f"{who}: binds '{uniform}' but its shaders declare no sampler '{uniform}'"
                          f"{did_you_mean(uniform, iface.samplers)}", ps)  # fmt: skip
        elif r is not None and glsl not in sampler_types(r):
            want = " or ".join(sampler_types(r))
            d.error(line, f"{who}: '{uniform}' is a {glsl} but '{x}' is a {r.kind} resource"
                          f"{' with compare ' + r.compare if r.compare != 'none' else ''} (needs {want})", ps)
        if uniform in iface.file_bound:
            d.warning(line, f"{who}: '{uniform}' is bound by 'reads' and by a @texture annotation; "
                            "the graph binding wins", ps)  # fmt: skip
    for uniform, glsl in iface.samplers.items():
        if uniform not in bound and uniform not in iface.file_bound:
            hint = did_you_mean(uniform, [u for u in bound if u not in iface.samplers])
            d.error(p.line_of("reads"), f"{who}: sampler '{uniform}' ({glsl}) is not bound: add "
                                        f"'{uniform}: RESOURCE' to 'reads' or give it a @texture{hint}", ps)


def check_pass(d: Diagnostics, spec: EffectSpec, p: PassSpec, iface: ShaderInterface | None,
               bool_params: Collection[str] | None) -> Targets:  # fmt: skip
    """Record every problem of pass `p`; return what its targets are."""
    res, ps, who = spec.resources, (p.name,), f"pass '{p.name}'"
    for uniform, x in p.reads:
        if x not in res:
            d.error(p.line_of(f"reads.{uniform}"), f"{who}: '{uniform}' reads unknown resource '{x}'"
                                                   f"{did_you_mean(x, res)}", ps)  # fmt: skip
    _check_writes(d, spec, p)
    if p.draw.kind == "meshes":
        for m in p.draw.meshes:
            if m not in spec.meshes:
                hint = did_you_mean(m, spec.meshes)
                d.error(p.line_of(f"draw.{m}"), f"{who}: draws unknown mesh '{m}'{hint}", ps)
        if p.vertex is None:
            d.error(p.line_of("draw"), f"{who}: draws meshes but has no 'vertex' shader (the default one "
                                       "only draws the fullscreen triangle)", ps)  # fmt: skip
    both = [x for x in p.read_resources if x in p.writes]
    if both and p.repeat <= 1:
        d.error(p.line_of("reads"), f"{who}: reads and writes '{both[0]}' without 'repeat' > 1; add "
                                    "repeat: N for ping-pong or write another resource", ps)  # fmt: skip
    cond = condition_param(p.enabled_by) if p.enabled_by is not None else None
    if cond is not None and bool_params is not None and cond not in bool_params:
        d.error(p.line_of("enabled_by"), f"{who}: enabled_by '{p.enabled_by}' is not a bool parameter"
                                         f"{did_you_mean(cond, bool_params)}", ps)  # fmt: skip
    targets = _check_targets(d, spec, p)
    if iface is not None:
        _check_shaders(d, spec, p, iface)
    return targets


def check_mesh_conditions(d: Diagnostics, spec: EffectSpec, bool_params: Collection[str] | None) -> None:
    """A mesh's `enabled_by` must name a bool parameter (with or without `!`)."""
    if bool_params is None:
        return
    for m in spec.meshes.values():
        cond = condition_param(m.enabled_by) if m.enabled_by is not None else None
        if cond is not None and cond not in bool_params:
            d.error(m.line, f"mesh '{m.name}': enabled_by '{m.enabled_by}' is not a bool parameter"
                            f"{did_you_mean(cond, bool_params)}")  # fmt: skip


def check_readouts(d: Diagnostics, spec: EffectSpec, bool_params: Collection[str] | None) -> None:
    """A readout counts a resource that exists, or shows an argument its mesh's generator has."""
    for ro in spec.readouts:
        who = f"readout '{ro.label}'"
        if ro.resource is not None and ro.resource not in spec.resources:
            hint = did_you_mean(ro.resource, spec.resources)
            d.error(ro.line, f"{who}: counts unknown resource '{ro.resource}'{hint}")
        if ro.mesh is not None:
            mesh = spec.meshes.get(ro.mesh)
            if mesh is None:
                d.error(ro.line, f"{who}: unknown mesh '{ro.mesh}'{did_you_mean(ro.mesh, spec.meshes)}")
            elif ro.arg is not None and ro.arg not in mesh.args:
                d.error(ro.line, f"{who}: mesh '{ro.mesh}' has no generator argument '{ro.arg}'"
                                 f"{did_you_mean(ro.arg, mesh.args)}")  # fmt: skip
        cond = condition_param(ro.enabled_by) if ro.enabled_by is not None else None
        if cond is not None and bool_params is not None and cond not in bool_params:
            d.error(ro.line, f"{who}: enabled_by '{ro.enabled_by}' is not a bool parameter"
                             f"{did_you_mean(cond, bool_params)}")  # fmt: skip

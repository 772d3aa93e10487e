"""`EFFECT_graph.tscn`: a multi-pass graph as a chain of SubViewports in a Godot 4 scene.

Each colour target the graph writes becomes a SubViewport (`target_<name>`, UPDATE_ALWAYS) holding
its writer passes in graph order: a full-screen pass is a ColorRect with the pass's canvas_item
shader (`passes/EFFECT_<pass>.gdshader`), a mesh pass a MeshInstance3D per mesh (mesh left for the
user to assign) with the pass's spatial shader as material_override, seen by a Camera3D placed as
fxlab's camera; where that shader reads u_meshIndex, each MeshInstance3D gets its own copy of the
material holding the mesh's place in draw.meshes, as fxlab's renderer sets it per draw.
Full-screen passes drawn before the meshes sit on a CanvasLayer behind the 3D (the camera's
Environment shows the canvas as background), those after on a layer in front. A
sampler the graph binds to a target is a ViewportTexture of that target's SubViewport; one bound
to a file is the exported texture. Godot renders a SubViewport's children before it, so the
SubViewports are nested in reverse graph order: the first target written is the deepest.
A TextureRect at the root shows the output target.

A pass with several colour targets (MRT) is drawn as an engine port would: once per target, in each
target's SubViewport, with a shader variant that writes the fragment output at that target's
location to COLOR/ALBEDO and drops the others (`passes/EFFECT_<pass>_<target>.gdshader`).

What a SubViewport chain cannot hold is reported by name and left out: cube, 3D and array
targets, depth targets read as textures (a SubViewport's depth is not a texture), depth-only
passes, and a target drawn again after a later target read it (or by a pass that reads a later
target). Sizes relative to the output are resolved for BASE_SIZE.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fxlab.atomic import atomic_write_text
from fxlab.export.common import ExportJob, ExportResult, asset_target, slot_file
from fxlab.graph.compile import compile_plan
from fxlab.graph.plan import PlannedPass
from fxlab.graph.spec import PassSpec, condition_holds
from fxlab.scene.camera import OrbitCamera

BASE_SIZE = (1280, 720)
_MESH_INDEX = re.compile(r"^uniform\s+int\s+u_meshIndex\s*;", re.M)
TARGET_KINDS = ("2d",)
BLEND_MODES = {("one", "one", "add"): "blend_add", ("src_alpha", "one_minus_src_alpha", "add"): "blend_mix",
               ("one", "one", "subtract"): "blend_sub",
               ("one", "one_minus_src_alpha", "add"): "blend_premul_alpha"}  # fmt: skip


@dataclass
class ChainPass:
    """A pass as one SubViewport draws it: a pass with several colour targets is one ChainPass per
    target, each drawing the fragment output at that target's location (`location`; None: a pass with
    one target, drawing its lowest output) with a shader variant of its own."""

    planned: PlannedPass
    location: int | None = None

    @property
    def spec(self) -> PassSpec:
        return self.planned.spec

    @property
    def name(self) -> str:
        return self.planned.spec.name

    @property
    def stem(self) -> str:
        """The pass's name in file names and resource ids, with the target of a variant."""
        base = self.name.replace(".", "_")
        if self.location is None:
            return base
        return f"{base}_{self.spec.color_writes[self.location].replace('.', '_')}"


@dataclass
class ChainTarget:
    """One SubViewport: a colour target and the passes that draw into it, in graph order."""

    name: str
    size: tuple[int, int]
    passes: list[ChainPass] = field(default_factory=list)


@dataclass
class Chain:
    """The SubViewports in graph order, and the passes left out with the reason."""

    targets: list[ChainTarget] = field(default_factory=list)
    skipped: dict[str, str] = field(default_factory=dict)

    def writer_of(self, resource: str) -> ChainTarget | None:
        return next((t for t in self.targets if t.name == resource), None)


def _redrawn(chain: Chain, target: str, spec: PassSpec) -> str | None:
    """Why `spec` cannot draw into `target` again once later targets were drawn (None: it can).
    The chain renders each target's passes at once, before the later targets: a pass may join an
    earlier target if it reads none of the later ones and none of their passes read that target."""
    names = [t.name for t in chain.targets]
    if target not in names or names[-1] == target:
        return None
    later = chain.targets[names.index(target) + 1 :]
    read = {res for _, res in spec.reads}
    once = "a SubViewport chain draws each target once"
    if any(t.name in read for t in later):
        return f"it draws into '{target}' again after reading a later target; {once}"
    if any(target in {res for _, res in q.spec.reads} for t in later for q in t.passes):
        return f"it draws into '{target}' again after a later target read it; {once}"
    return None


def plan_chain(job: ExportJob) -> Chain:
    """Which passes go into which SubViewport, in graph order (enabled_by folded with the job's values);
    a pass with several colour targets goes into each of their SubViewports."""
    effect = job.effect
    plan = compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    chain = Chain()
    geometry = {p.name for p in effect.spec.passes if "geometry" in effect.sources[p.name].stages()}
    for planned in plan.passes:
        p = planned.spec
        if not condition_holds(p.enabled_by, job.values):
            continue
        why = None
        if p.name in geometry:
            why = "a geometry shader, which Godot's shaders cannot hold"
        elif p.draw.instances > 1:
            why = (f"an instanced draw ({p.draw.instances} instances placed by its own vertex shader, "
                   "gl_InstanceID); not carried to a MultiMesh")  # fmt: skip
        elif not p.color_writes:
            why = "no colour target (a depth-only pass)"
        for target in p.color_writes:
            res = plan.resources[target]
            if why is None and res.kind not in TARGET_KINDS:
                why = f"a {res.kind} target ('{target}'); a SubViewport is one 2D image"
        if why is None and p.blend is not None and (p.blend.src, p.blend.dst, p.blend.op) not in BLEND_MODES:
            why = f"blend {p.blend.src}/{p.blend.dst}/{p.blend.op}, which Godot's render modes do not have"
        for target in p.color_writes:
            why = why or _redrawn(chain, target, p)
        if why is not None:
            chain.skipped[p.name] = why
            continue
        several = len(p.color_writes) > 1
        for location, target in enumerate(p.color_writes):
            existing = chain.writer_of(target)
            if existing is None:
                w, h = plan.resources[target].size.resolve(BASE_SIZE)[:2]
                existing = ChainTarget(target, (w, h))
                chain.targets.append(existing)
            existing.passes.append(ChainPass(planned, location if several else None))
    return chain


def _camera_transform(job: ExportJob) -> str:
    """Godot's Transform3D (basis columns, origin) of fxlab's camera: the inverse of its view matrix."""
    cam = OrbitCamera.from_spec(job.effect.spec.camera)
    world = np.linalg.inv(cam.view())
    cols = [world[:3, i] for i in range(3)]
    nums = [*(c for col in cols for c in col), *world[:3, 3]]
    return "Transform3D(" + ", ".join(f"{float(x):.9g}" for x in nums) + ")"


class _Scene:
    """Resources and nodes of the .tscn being written."""

    def __init__(self) -> None:
        self.ext: list[str] = []
        self.sub: list[str] = []
        self.nodes: list[str] = []
        self.ids: dict[str, str] = {}

    def ext_resource(self, kind: str, path: str) -> str:
        key = f"{kind}:{path}"
        if key not in self.ids:
            rid = f"{len(self.ext) + 1}_{Path(path).stem}"
            self.ext.append(f'[ext_resource type="{kind}" path="{path}" id="{rid}"]')
            self.ids[key] = rid
        return self.ids[key]

    def sub_resource(self, kind: str, rid: str, lines: list[str]) -> str:
        self.sub += ["", f'[sub_resource type="{kind}" id="{rid}"]', *lines]
        return rid

    def node(self, name: str, kind: str, parent: str | None, props: list[str]) -> None:
        head = f'[node name="{name}" type="{kind}"' + (f' parent="{parent}"' if parent is not None else "") + "]"
        self.nodes += ["", head, *props]

    def text(self) -> str:
        steps = len(self.ext) + sum(1 for s in self.sub if s.startswith("[sub_resource")) + 1
        return "\n".join([f"[gd_scene load_steps={steps} format=3]", "", *self.ext, *self.sub, *self.nodes, ""])


def write_chain(job: ExportJob, out_dir: Path, result: ExportResult) -> Path:
    """Write `passes/EFFECT_<pass>.gdshader` for each chained pass and `EFFECT_graph.tscn`."""
    from fxlab.export.godot import gdshader, unsupported
    from fxlab.export.godot import tres_value as value_text
    chain = plan_chain(job)
    folder = out_dir.name
    scene = _Scene()
    specs = {p.name: p for p in job.params()}
    for name, why in chain.skipped.items():
        result.unsupported.append(f"pass '{name}' is left out of the Godot graph scene: {why}")
    nesting = list(reversed(chain.targets))  # the output's SubViewport outermost, the first target deepest
    node_path = {t.name: "/".join(f"target_{n.name}" for n in nesting[: i + 1]) for i, t in enumerate(nesting)}
    indexed: set[str] = set()  # the passes whose Godot shader reads u_meshIndex: one material per mesh
    for target in chain.targets:
        for cp in target.passes:
            p = cp.spec
            blend = None
            if p.blend is not None:
                blend = BLEND_MODES[(p.blend.src, p.blend.dst, p.blend.op)]
            shader_rel = f"passes/{job.effect.name}_{cp.stem}.gdshader"
            text = gdshader(job, None, p.name, blend, cp.location)
            if p.draw.kind == "meshes" and _MESH_INDEX.search(text):
                indexed.add(cp.stem)
            atomic_write_text(out_dir / shader_rel, text, make_parents=True)
            result.files.append(out_dir / shader_rel)
    # materials and the viewport textures they read
    materials: dict[str, str] = {}
    for target in chain.targets:
        for cp in target.passes:
            p = cp.spec
            shader_rel = f"passes/{job.effect.name}_{cp.stem}.gdshader"
            sid = scene.ext_resource("Shader", f"res://{folder}/{shader_rel}")
            lines = ["resource_local_to_scene = true", f'shader = ExtResource("{sid}")']
            bound = dict(p.reads)
            for spec in job.params():
                if p.name not in spec.passes or unsupported(spec) is not None:
                    continue
                if spec.glsl.is_sampler:
                    value = _sampler(job, scene, chain, node_path, spec.name, bound, folder, result, p.name)
                    lines.append(f"shader_parameter/{spec.name} = {value}")
                    continue
                lines.append(f"shader_parameter/{spec.name} = {value_text(spec, job.values[spec.name])}")
            for uniform in bound:  # graph bindings of samplers that are not parameters (u_* inputs)
                if uniform not in specs:
                    value = _sampler(job, scene, chain, node_path, uniform, bound, folder, result, p.name)
                    lines.append(f"shader_parameter/{uniform} = {value}")
            if cp.stem not in indexed:
                materials[cp.stem] = scene.sub_resource("ShaderMaterial", f"mat_{cp.stem}", lines)
                continue
            for i, m in enumerate(p.draw.meshes):  # fxlab's u_meshIndex: the mesh's place in draw.meshes
                materials[f"{cp.stem}/{m}"] = scene.sub_resource(
                    "ShaderMaterial", f"mat_{cp.stem}_{m}", [*lines, f"shader_parameter/u_meshIndex = {i}"])
    root = f"{job.effect.name}_graph"
    scene.node(root, "Control", None, ["anchors_preset = 15", "anchor_right = 1.0", "anchor_bottom = 1.0",
                                       "grow_horizontal = 2", "grow_vertical = 2"])  # fmt: skip
    for i, target in enumerate(nesting):
        parent = "." if i == 0 else node_path[nesting[i - 1].name]
        name = f"target_{target.name}"
        scene.node(name, "SubViewport", parent, [f"size = Vector2i({target.size[0]}, {target.size[1]})",
                                                 "render_target_update_mode = 4", "own_world_3d = true"])  # fmt: skip
        _target_nodes(job, scene, target, f"{node_path[target.name]}", materials)
    output = chain.writer_of(job.effect.spec.output)
    if output is not None:
        vt = scene.sub_resource("ViewportTexture", "view_output", [
            "resource_local_to_scene = true", f'viewport_path = NodePath("{node_path[output.name]}")'])  # fmt: skip
        scene.node("output", "TextureRect", ".", ["anchors_preset = 15", "anchor_right = 1.0", "anchor_bottom = 1.0",
                                                 f'texture = SubResource("{vt}")', "expand_mode = 1",
                                                 "stretch_mode = 5"])  # fmt: skip
    else:
        result.notes.append("Godot graph scene: no chained pass draws the output target; the scene shows nothing")
    path = out_dir / f"{job.effect.name}_graph.tscn"
    atomic_write_text(path, scene.text())
    result.files.append(path)
    return path


def _sampler(job: ExportJob, scene: _Scene, chain: Chain, node_path: dict[str, str], uniform: str,
             bound: dict[str, str], folder: str, result: ExportResult, pass_name: str) -> str:  # fmt: skip
    """The .tscn value of a sampler: a ViewportTexture of the target it reads, a texture file, or null."""
    res = bound.get(uniform)
    effect = job.effect
    if res is not None:
        spec = effect.spec.resources.get(res)
        if spec is not None and not spec.is_input:
            if chain.writer_of(res) is None:
                why = "a depth target" if spec.is_depth else "a target no chained pass draws"
                result.notes.append(f"Godot graph scene: pass '{pass_name}' reads '{uniform}' from {why}; left null")
                return "null"
            rid = f"view_{res.replace('.', '_')}"
            if not any(f'id="{rid}"' in s for s in scene.sub):
                scene.sub_resource("ViewportTexture", rid,
                                   ["resource_local_to_scene = true", f'viewport_path = NodePath("{node_path[res]}")'])
            return f'SubResource("{rid}")'
    spec_param = next((p for p in job.params() if p.name == uniform), None)
    if spec_param is None:
        return "null"
    path = slot_file(effect, spec_param, job.values.get(uniform))
    if path is None:
        return "null"
    _, inside = asset_target(effect, path)
    kind = "Cubemap" if spec_param.type == "samplerCube" else "Texture2D"
    return f'ExtResource("{scene.ext_resource(kind, f"res://{folder}/{inside}")}")'


def _target_nodes(job: ExportJob, scene: _Scene, target: ChainTarget, parent: str, materials: dict[str, str]) -> None:
    """A target's passes: canvas layers behind (full-screen before the meshes) and in front, the meshes."""
    first_mesh = next((i for i, p in enumerate(target.passes) if p.spec.draw.kind == "meshes"), None)
    has_meshes = first_mesh is not None
    if has_meshes:
        cam = OrbitCamera.from_spec(job.effect.spec.camera)
        env = scene.sub_resource("Environment", f"env_{target.name.replace('.', '_')}",
                                 ["background_mode = 4"])  # fmt: skip  # BG_CANVAS: canvas layers <= 0 behind the 3D
        fov = cam.fov
        scene.node("camera", "Camera3D", parent, [f"transform = {_camera_transform(job)}", f"fov = {fov}",
                                                   f'environment = SubResource("{env}")',
                                                   "current = true"])  # fmt: skip
    for i, cp in enumerate(target.passes):
        p = cp.spec
        node = p.name.replace(".", "_")
        mat = materials.get(cp.stem, "")
        if p.draw.kind == "meshes":
            for m in p.draw.meshes:
                own = materials.get(f"{cp.stem}/{m}", mat)
                scene.node(f"{node}_{m}", "MeshInstance3D", parent,
                           [f'material_override = SubResource("{own}")'])  # fmt: skip
            continue
        behind = has_meshes and first_mesh is not None and i < first_mesh
        layer = f"{node}_layer"
        scene.node(layer, "CanvasLayer", parent, [f"layer = {-1 if behind else 1}"])
        scene.node(node, "ColorRect", f"{parent}/{layer}",
                   ["anchors_preset = 15", "anchor_right = 1.0", "anchor_bottom = 1.0",
                    f"offset_right = {target.size[0]}.0", f"offset_bottom = {target.size[1]}.0",
                    f'material = SubResource("{mat}")'])  # fmt: skip


__all__ = ["BASE_SIZE", "Chain", "ChainPass", "ChainTarget", "plan_chain", "write_chain"]

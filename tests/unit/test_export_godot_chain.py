"""The Godot graph scene: every multi-pass shipped effect's EFFECT_graph.tscn loads in godot-parser, and
its SubViewport chain is the graph: each chained pass's node carries a material with that pass's own
shader, every sampler a pass reads from a target is a ViewportTexture of that target's SubViewport,
which is nested inside the reader's (Godot renders a SubViewport's children first), passes sit in
graph order, and what a SubViewport cannot hold is reported by pass."""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path
from typing import Any

import godot_parser
import pytest

from fxlab.effects import list_effects
from fxlab.export.common import ExportResult, prepare
from fxlab.export.godot import unsupported
from fxlab.export.godot_chain import plan_chain, write_chain
from fxlab.graph.compile import compile_plan
from fxlab.graph.spec import condition_holds
from tests.unit.test_export_common import shipped_effect

MULTI = sorted(n for n in list_effects() if len(shipped_effect(n).spec.passes) > 1)


@cache
def _exported(effect: str, folder: str) -> tuple[Path, ExportResult]:
    out = Path(folder) / effect
    out.mkdir(parents=True)
    result = ExportResult()
    path = write_chain(prepare(shipped_effect(effect), {}), out, result)
    return path, result


@pytest.fixture(scope="module")
def exports(tmp_path_factory: pytest.TempPathFactory) -> str:
    return str(tmp_path_factory.mktemp("godot_chain"))


def _scene(path: Path) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """(nodes by path, sub_resources by id, ext_resources by id) as godot-parser reads the file."""
    scene = godot_parser.load(str(path))
    nodes: dict[str, Any] = {}
    subs: dict[str, Any] = {}
    exts: dict[str, Any] = {}
    for section in scene.get_sections():
        if section.header.name == "node":
            parent = section.header.get("parent")
            name = section.header["name"]
            key = name if parent is None else (name if parent == "." else f"{parent}/{name}")
            nodes[key] = section
        elif section.header.name == "sub_resource":
            subs[section.header["id"]] = section
        elif section.header.name == "ext_resource":
            exts[section.header["id"]] = section
    return nodes, subs, exts


def _ref_id(value: Any) -> str:
    assert isinstance(value, godot_parser.GDObject), value
    return str(value.args[0])


@pytest.mark.parametrize("effect", MULTI)
def test_the_scene_wires_the_graph(exports: str, effect: str) -> None:
    path, result = _exported(effect, exports)
    loaded = shipped_effect(effect)
    nodes, subs, exts = _scene(path)
    root = f"{effect}_graph"
    chain = plan_chain(prepare(loaded, {}))
    plan = compile_plan(loaded.spec, loaded.shader_interfaces(), loaded.bool_params())
    viewport_of: dict[str, str] = {}  # target -> node path of its SubViewport (root's children have no prefix)
    for key, node in nodes.items():
        if node.header["type"] == "SubViewport":
            viewport_of[node.header["name"].removeprefix("target_")] = key
    assert set(viewport_of) == {t.name for t in chain.targets}
    order: list[str] = []
    for planned in plan.passes:  # graph order, as the chain keeps it
        p = planned.spec
        if not condition_holds(p.enabled_by, {k: v for k, v in prepare(loaded, {}).values.items()}):
            continue
        if p.name in chain.skipped:
            left_out = f"pass '{p.name}' is left out of the Godot graph scene"
            assert any(u.startswith(left_out) for u in result.unsupported)
            continue
        order.append(p.name)
        for location, target in enumerate(p.color_writes):  # a pass with several targets: one pass per target
            _check_pass(path, effect, loaded, plan, p, location, target, nodes, subs, exts, viewport_of, result)
    by_target: dict[str, list[int]] = {}
    for name in order:  # within one SubViewport, passes appear in graph order
        p = next(q.spec for q in plan.passes if q.name == name)
        node = name.replace(".", "_")
        first = f"{node}_{p.draw.meshes[0]}" if p.draw.kind == "meshes" else f"{node}_layer/{node}"
        for target in p.color_writes:
            prefix = viewport_of[target] + "/"
            index = list(nodes).index(prefix + first)  # nodes keep the file's order
            by_target.setdefault(target, []).append(index)
    for positions in by_target.values():
        assert positions == sorted(positions)
    output = nodes["output"]  # the output target is always drawn (iris's passes draw it as their second target)
    assert str(subs[_ref_id(output["texture"])]["viewport_path"].args[0]) == viewport_of[loaded.spec.output]
    assert root in nodes


def _output_name(loaded: Any, pass_name: str, location: int) -> str:
    """The name of a pass's fragment output at `location`, as its GLSL declares it."""
    text = loaded.sources[pass_name].stages()["fragment"].text
    found = {int(m[1]): m[2] for m in re.finditer(r"layout\(location\s*=\s*(\d+)\)\s*out\s+\w+\s+(\w+)", text)}
    return found[location]


def _check_pass(path: Path, effect: str, loaded: Any, plan: Any, p: Any, location: int, target: str,
                nodes: dict[str, Any], subs: dict[str, Any], exts: dict[str, Any], viewport_of: dict[str, str],
                result: ExportResult) -> None:  # fmt: skip
    """One chained pass (or one target's variant of a pass with several) is wired as the graph says."""
    here = viewport_of[target]
    node_name = p.name.replace(".", "_")
    drawn: list[Any] = []
    if p.draw.kind == "meshes":
        drawn = [nodes[f"{here}/{node_name}_{m}"] for m in p.draw.meshes]
        assert all(n.header["type"] == "MeshInstance3D" for n in drawn)
        material = _ref_id(drawn[0]["material_override"])
    else:
        layer = nodes[f"{here}/{node_name}_layer"]
        assert layer.header["type"] == "CanvasLayer"
        rect = nodes[f"{here}/{node_name}_layer/{node_name}"]
        assert rect.header["type"] == "ColorRect"
        material = _ref_id(rect["material"])
    mat = subs[material]
    shader = exts[_ref_id(mat["shader"])]
    shader_rel = shader.header["path"].removeprefix(f"res://{effect}/")
    several = len(p.color_writes) > 1
    assert shader_rel == f"passes/{effect}_{node_name}" + (f"_{target}" if several else "") + ".gdshader"
    text = (path.parent / shader_rel).read_text()
    spatial = p.draw.kind == "meshes"
    assert f"shader_type {'spatial' if spatial else 'canvas_item'};" in text
    if spatial:  # fxlab sets u_meshIndex per mesh draw: each MeshInstance3D's material holds its own
        materials = [subs[_ref_id(n["material_override"])] for n in drawn]
        if re.search(r"^uniform int u_meshIndex;", text, re.M):
            assert [m["shader_parameter/u_meshIndex"] for m in materials] == list(range(len(drawn)))
            assert {_ref_id(m["shader"]) for m in materials} == {_ref_id(mat["shader"])}
        else:
            assert all(m is mat for m in materials)
    assert "void fragment()" in text
    if several:  # the variant writes the output at its target's location, and only that one
        written = set(re.findall(r"\b(?:ALBEDO|COLOR) = (\w+)", text))
        assert written == {_output_name(loaded, p.name, location)}, (p.name, target, written)
    params = {q.name: q for q in loaded.params}
    for uniform, res in p.reads:
        spec = plan.resources[res]
        if spec.is_input:
            continue
        key = f"shader_parameter/{uniform}"
        if key not in mat.properties:  # a sampler Godot cannot declare (a shadow sampler)
            assert uniform in params and unsupported(params[uniform]) is not None, uniform
            continue
        value = mat[key]
        if res not in viewport_of:
            assert value is None  # a depth target or one no chained pass draws: reported as a note
            assert any(f"pass '{p.name}' reads '{uniform}'" in n for n in result.notes)
            continue
        vt = subs[_ref_id(value)]
        assert vt.header["type"] == "ViewportTexture"
        source = str(vt["viewport_path"].args[0])
        assert source == viewport_of[res]
        assert source.startswith(here + "/"), f"{res} must render before {target}: nested inside it"


def test_a_full_screen_pass_before_the_meshes_is_drawn_behind_them(exports: str) -> None:
    path, _ = _exported("suit", exports)
    nodes, subs, _ = _scene(path)
    hdr = "target_output/target_hdr"
    assert nodes[f"{hdr}/background_layer"]["layer"] == -1
    camera = nodes[f"{hdr}/camera"]
    env = subs[_ref_id(camera["environment"])]
    assert env["background_mode"] == 4  # BG_CANVAS: canvas layers up to 0 show behind the 3D
    assert nodes["target_output/tone_tonemap_layer"]["layer"] == 1


def test_a_pass_with_two_targets_is_two_godot_passes_each_writing_its_own_output(exports: str) -> None:
    # iris's face writes hdr (location 0, fragColor) and output (location 1, displayColor) at once
    path, result = _exported("iris", exports)
    nodes, subs, exts = _scene(path)
    assert "face" not in plan_chain(prepare(shipped_effect("iris"), {})).skipped
    assert not any("'face'" in u for u in result.unsupported)
    variants = {}
    for target, viewport in (("hdr", "target_output/target_hdr"), ("output", "target_output")):
        mat = subs[_ref_id(nodes[f"{viewport}/face_face"]["material_override"])]
        rel = exts[_ref_id(mat["shader"])].header["path"].removeprefix("res://iris/")
        assert rel == f"passes/iris_face_{target}.gdshader"
        variants[target] = (path.parent / rel).read_text()
    assert "ALBEDO = fragColor.rgb;" in variants["hdr"] and "ALBEDO = displayColor" not in variants["hdr"]
    assert "ALBEDO = displayColor.rgb;" in variants["output"] and "ALBEDO = fragColor" not in variants["output"]
    assert "layout(location" not in variants["hdr"] + variants["output"]  # the outputs are locals of fragment()
    output = subs[_ref_id(nodes["output"]["texture"])]
    assert str(output["viewport_path"].args[0]) == "target_output"


def test_each_mesh_of_a_pass_reading_u_mesh_index_gets_its_index(exports: str) -> None:
    path, _ = _exported("omnishadow", exports)  # scene.frag picks each mesh's material by u_meshIndex
    nodes, subs, _ = _scene(path)
    meshes = shipped_effect("omnishadow").spec.pass_named("scene").draw.meshes
    drawn = {k.rsplit("/", 1)[-1]: n for k, n in nodes.items() if k.rsplit("/", 1)[-1].startswith("scene_")}
    indices = [subs[_ref_id(drawn[f"scene_{m}"]["material_override"])]["shader_parameter/u_meshIndex"]
               for m in meshes]  # fmt: skip
    assert indices == list(range(len(meshes))) and len(meshes) > 1


def test_passes_a_subviewport_cannot_hold_are_reported(exports: str) -> None:
    _, result = _exported("hair", exports)  # deform's three targets are three passes now; strands are chained after
    assert not any("pass 'deform'" in u for u in result.unsupported)
    _, result = _exported("indirect", exports)
    assert any("pass 'radiance' is left out of the Godot graph scene: a cube target" in u for u in result.unsupported)
    assert any("pass 'lamps' is left out of the Godot graph scene: an instanced draw (3 instances" in u
               for u in result.unsupported)  # fmt: skip

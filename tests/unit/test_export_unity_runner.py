"""The generated Unity graph scripts: every multi-pass shipped effect's C# compiles with Mono's C#
compiler (mcs) against declarations of the Unity API written from Unity's scripting reference
(tests/unity/UnityStubs.cs), and, run on those declarations (which log each call), allocates the
targets effect.yaml declares and records the graph's passes in fxlab's execution order with each
pass's reads bound, its targets, clears and cube faces, its Pass index in the shader, and u_meshIndex
set before each mesh draw of a pass that reads it."""

from __future__ import annotations

import re
import shutil
import subprocess
from functools import cache
from pathlib import Path

import pytest

from fxlab.effects import Effect, list_effects, load_effect
from fxlab.export.common import prepare
from fxlab.export.unity import export_unity
from fxlab.export.unity_runner import class_name, feature_name, graph_script
from fxlab.export.unity_shader import unity_pass_names
from fxlab.graph.compile import compile_plan
from fxlab.graph.spec import condition_holds, condition_param
from tests.unit.test_export_common import shipped_effect

STUBS = Path(__file__).resolve().parents[1] / "unity"
MULTI = sorted(n for n in list_effects() if len(shipped_effect(n).spec.passes) > 1)
WIDTH, HEIGHT = 256, 128
UNITY_FORMAT = {"r8": "R8", "rg8": "RG16", "rgba8": "ARGB32", "r16f": "RHalf", "rg16f": "RGHalf",
                "rgba16f": "ARGBHalf", "r32f": "RFloat", "rg32f": "RGFloat", "rgba32f": "ARGBFloat"}  # fmt: skip
DIMENSION = {"2d": "Tex2D", "depth": "Tex2D", "cube": "Cube", "depth_cube": "Cube", "3d": "Tex3D",
             "2d_array": "Tex2DArray"}  # fmt: skip


def _mcs() -> str:
    mcs = shutil.which("mcs")
    if mcs is None:
        pytest.fail("Mono's C# compiler (mcs, Debian package mono-mcs) is missing: run tools/setup.sh as root")
    return mcs


@cache
def _driver(folder: str) -> Path:
    """All effects' scripts, the Unity declarations and the driver compiled into one program."""
    out = Path(folder)
    sources = [STUBS / "UnityStubs.cs", STUBS / "GraphDriver.cs"]
    for name in MULTI:
        effect = shipped_effect(name)
        graph, feature, _ = graph_script(prepare(effect, {}), unity_pass_names(effect))
        cls = class_name(name)
        for file, text in ((cls, graph), (feature_name(cls), feature)):
            path = out / f"{file}.cs"
            path.write_text(text)
            sources.append(path)
    exe = out / "driver.exe"
    done = subprocess.run([_mcs(), "-warnaserror", "-nowarn:0649", f"-out:{exe}", *map(str, sources)],
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    return exe


@pytest.fixture(scope="module")
def driver(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _driver(str(tmp_path_factory.mktemp("unity_graph")))


def run_graph(exe: Path, effect: str, floats: dict[str, float] | None = None) -> list[str]:
    args = [f"{k}={v}" for k, v in (floats or {}).items()]
    done = subprocess.run(["mono", str(exe), f"Fxlab.{class_name(effect)}", str(WIDTH), str(HEIGHT), *args],
                          capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout.splitlines()


def _g(x: float) -> str:
    """A float as Mono's float.ToString() writes it (7 significant digits, no trailing zeros)."""
    return f"{x:.7g}"


def expected_recording(effect: Effect, toggles: dict[str, bool]) -> list[str]:
    """The calls a correct script records, from fxlab's own plan of the graph."""
    plan = compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    names = unity_pass_names(effect)
    inputs = {r.name for r in plan.resources.values() if r.is_input}

    def tex(res: str) -> str:
        return f"input_{res}" if res in inputs else f"fxlab {res}"

    out: list[str] = []
    for planned in plan.passes:
        p = planned.spec
        if p.name not in names:
            out.append(f"warning fxlab: pass '{p.name}' has no Unity Pass (a geometry shader); skipped")
            continue
        if not condition_holds(p.enabled_by, toggles):
            continue
        mat = f"material/{p.name}"
        out += [f"bind {mat} {u} {tex(r)}" for u, r in p.reads]
        colors = [f"fxlab {r}" for r in p.color_writes]
        depth = f"fxlab {p.depth_write}" if p.depth_write else None
        if not colors:
            out.append(f"target {depth} | -")
        elif len(colors) == 1:
            out.append(f"target {colors[0]} | {depth or '-'}")
        else:
            out.append(f"target {','.join(colors)} | {depth or 'None'}")
        clear = planned.clear
        clear_color = clear.color is not None and bool(set(planned.clear_targets) & set(p.color_writes))
        clear_depth = clear.depth is not None and p.depth_write is not None and p.depth_write in planned.clear_targets
        faces = planned.faces if planned.target_kind == "cube" else (None,)
        for face in faces:
            if face is not None:
                first = colors[0] if colors else depth
                out.append(f"target {first} | {depth if colors and depth else '-'} face={face} slice=0")
                out.append(f"global u_face {face}")
            if p.viewport is not None:
                out.append("viewport " + " ".join(str(v) for v in p.viewport))
            if clear_color or clear_depth:
                c = clear.color or (0.0, 0.0, 0.0, 0.0)
                d = clear.depth if clear.depth is not None else 1.0
                out.append(f"clear depth={int(clear_depth)} color={int(clear_color)} "
                           f"({', '.join(_g(v) for v in c)}) {_g(d)}")  # fmt: skip
            for _ in range(max(1, p.repeat)):
                index = names.index(p.name)
                if p.draw.kind == "meshes":
                    n = p.draw.instances
                    indexed = any(d.name == "u_meshIndex" for d in effect.uniforms.get(p.name, []))
                    for i, m in enumerate(p.draw.meshes):
                        out += [f"global u_meshIndex {i}"] if indexed else []
                        out.append(f"draw mesh_{m} {mat} pass={index}" + (f" instances={n}" if n > 1 else ""))
                else:
                    out.append(f"draw quad {mat} pass={index}")
    out.append(f"blit fxlab {plan.output} CameraTarget")
    return out


KINDS = ("bind ", "target ", "global ", "viewport ", "clear ", "draw ", "warning ", "blit ")


def _calls(log: list[str]) -> list[str]:
    return [line for line in log if line.startswith(KINDS)]


def _toggles(effect: Effect) -> dict[str, bool]:
    """The effect's enabled_by parameters at their defaults, as the exported material holds them."""
    conditions = {condition_param(p.enabled_by) for p in effect.spec.passes if p.enabled_by}
    return {p.name: bool(p.default) for p in effect.params if p.name in conditions}


@pytest.mark.parametrize("effect", MULTI)
def test_the_script_records_the_graph_in_fxlab_order_with_its_bindings(driver: Path, effect: str) -> None:
    loaded = shipped_effect(effect)
    toggles = _toggles(loaded)
    log = run_graph(driver, effect, {k: float(v) for k, v in toggles.items()})
    assert _calls(log) == expected_recording(loaded, toggles)


@pytest.mark.parametrize("effect", MULTI)
def test_the_script_allocates_the_declared_targets(driver: Path, effect: str) -> None:
    loaded = shipped_effect(effect)
    plan = compile_plan(loaded.spec, loaded.shader_interfaces(), loaded.bool_params())
    want = set()
    for r in plan.resources.values():
        if r.is_input:
            continue
        w, h = (r.size.absolute[0], r.size.absolute[1]) if r.size.absolute else r.size.resolve((WIDTH, HEIGHT))
        fmt = "Depth" if r.is_depth else UNITY_FORMAT[r.format]
        bits = (32 if r.format == "depth32f" else 24) if r.is_depth else 0
        want.add(f"alloc fxlab {r.name} {w}x{h} {fmt} depth={bits} {DIMENSION[r.kind]} volume={r.layers} "
                 f"mips={int(r.mipmaps)} {'Point' if r.filter == 'nearest' else 'Bilinear'} "
                 f"{r.wrap.capitalize()}")  # fmt: skip
    got = [line for line in run_graph(driver, effect) if line.startswith("alloc ")]
    assert len(got) == len(want) and set(got) == want


def test_enabled_by_follows_the_material_toggles(driver: Path) -> None:
    hair = shipped_effect("hair")
    toggles = {"beard": True}
    log = _calls(run_graph(driver, "hair", {"beard": 1.0}))
    assert log == expected_recording(hair, toggles)
    assert any("strands_mike" in line for line in log) and not any("strands_luna" in line for line in log)
    focus = shipped_effect("focus")
    conditions = {condition_param(p.enabled_by) for p in focus.spec.passes if p.enabled_by}
    on = dict.fromkeys(conditions, 1.0)
    assert _calls(run_graph(driver, "focus", on)) == expected_recording(focus, dict.fromkeys(conditions, True))


def test_cube_passes_draw_each_face_with_its_face_index(driver: Path) -> None:
    log = _calls(run_graph(driver, "indirect"))
    faces = [int(m.group(1)) for line in log if (m := re.match(r"target fxlab env \| fxlab envDepth face=(\d)", line))]
    assert faces == [0, 1, 2, 3, 4, 5]


def test_the_instanced_lamps_pass_is_one_draw_mesh_instanced_of_three(driver: Path) -> None:
    effect = shipped_effect("indirect")
    assert unity_pass_names(effect)[-1] == "lamps" and effect.spec.passes[-1].draw.instances == 3
    log = run_graph(driver, "indirect")
    assert not [line for line in log if line.startswith("warning ")]
    index = unity_pass_names(effect).index("lamps")
    assert [ln for ln in log if "material/lamps" in ln] == [f"draw mesh_lamp material/lamps pass={index} instances=3"]


def test_each_mesh_of_indirects_room_and_radiance_passes_is_drawn_with_its_own_mesh_index(driver: Path) -> None:
    """radiance.frag and room.vert pick each mesh's material by u_meshIndex: the script sets the mesh's
    place in draw.meshes right before its draw (in every cube face of radiance), and no other pass's."""
    log = _calls(run_graph(driver, "indirect"))
    for name, faces in (("room", 1), ("radiance", 6)):
        drawn = [(prev, ln.split()[1]) for prev, ln in zip(log, log[1:], strict=False)
                 if ln.startswith("draw ") and f" material/{name} " in ln]  # fmt: skip
        meshes = shipped_effect("indirect").spec.pass_named(name).draw.meshes
        assert drawn == [(f"global u_meshIndex {i}", f"mesh_{m}") for i, m in enumerate(meshes)] * faces
    character = [i for i, ln in enumerate(log) if " material/character " in ln]
    assert character and not log[character[0] - 1].startswith("global u_meshIndex")


def test_a_geometry_pass_gets_no_unity_pass_and_the_script_skips_it_with_a_warning(tmp_path: Path) -> None:
    from fxlab.export.unity_shader import unity_passes
    from tests.helpers import write_effect

    geom = "#version 330\nlayout(triangles) in;\nlayout(triangle_strip, max_vertices = 3) out;\n" \
           "void main() { for (int i = 0; i < 3; ++i) { gl_Position = gl_in[i].gl_Position; EmitVertex(); } }\n"
    frag = "#version 330\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
    vert = "#version 330\nin vec3 a_position;\nvoid main() { gl_Position = vec4(a_position, 1.0); }\n"
    effect = load_effect(write_effect(tmp_path / "geo", {
        "effect.yaml": """
            name: geo
            meshes: {ball: {generator: sphere}}
            passes:
              - name: back
                fragment: f.frag
              - name: copies
                vertex: v.vert
                geometry: g.geom
                fragment: f.frag
                draw: {mesh: ball}
            """,
        "f.frag": frag, "v.vert": vert, "g.geom": geom}))  # fmt: skip
    assert unity_pass_names(effect) == ["back"]
    job = prepare(effect, {})
    assert any(u.startswith("pass 'copies': a geometry shader") for u in unity_passes(job).unsupported)
    graph, _feature, notes = graph_script(job, unity_pass_names(effect))
    assert "Debug.LogWarning(\"fxlab: pass 'copies' has no Unity Pass (a geometry shader); skipped\");" in graph
    assert any("skips copies" in n for n in notes)


def test_the_export_writes_the_scripts_whose_pass_indices_are_the_shaders(tmp_path: Path) -> None:
    effect = shipped_effect("suit")
    result = export_unity(prepare(effect, {}), tmp_path / "suit")
    names = {p.name for p in result.files}
    assert {"SuitFxlabGraph.cs", "SuitFxlabFeature.cs"} <= names
    assert (tmp_path / "suit" / "SuitFxlabGraph.cs.meta").is_file()
    shader = (tmp_path / "suit" / "suit.shader").read_text()
    urp = shader.split("// Built-in render pipeline")[0]
    assert re.findall(r'Name "([^"]+)"', urp) == unity_pass_names(effect)
    script = (tmp_path / "suit" / "SuitFxlabGraph.cs").read_text()
    for i, name in enumerate(unity_pass_names(effect)):
        assert f"// pass '{name}'" in script
        assert f"passMaterials[{i}].CopyPropertiesFromMaterial" in script


def test_single_pass_effects_get_no_script(tmp_path: Path) -> None:
    result = export_unity(prepare(shipped_effect("lookdev"), {}), tmp_path / "l")
    assert not [p for p in result.files if p.suffix == ".cs"]

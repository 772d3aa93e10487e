"""The render graph compiler on hand-built specs: edges, cull, order, lifetimes, pool, errors."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType

import pytest

from fxlab.graph.compile import compile_plan
from fxlab.graph.dot import plan_to_dot
from fxlab.graph.errors import GraphError
from fxlab.graph.plan import Plan, ShaderInterface
from fxlab.graph.spec import (
    ClearSpec,
    DepthSpec,
    DrawSpec,
    EffectSpec,
    MeshSpec,
    PassSpec,
    ResourceSpec,
    SizeSpec,
    load_effect_spec,
)

DATA = Path(__file__).parent / "data" / "graphs"


def P(name: str, reads: Mapping[str, str] | None = None, writes: tuple[str, ...] = ("output",),
      **kw: object) -> PassSpec:  # fmt: skip
    """A fake pass: reads as {uniform: resource}, colour writes as a tuple."""
    return PassSpec(name, fragment=f"{name}.frag", reads=tuple((reads or {}).items()), color_writes=writes,
                    **kw)  # type: ignore[arg-type]  # fmt: skip


def R(name: str, **kw: object) -> ResourceSpec:
    return ResourceSpec(name, **kw)  # type: ignore[arg-type]


def fx(*passes: PassSpec, resources: tuple[ResourceSpec, ...] = (), output: str = "output",
       meshes: tuple[str, ...] = ()) -> EffectSpec:  # fmt: skip
    """A fake effect; passes without a line get 10, 20, 30... and resources 100, 101..."""
    numbered = tuple(p if p.line else PassSpec(**{**p.__dict__, "line": 10 * (i + 1)})
                     for i, p in enumerate(passes))  # fmt: skip
    res = {r.name: (r if r.line else ResourceSpec(**{**r.__dict__, "line": 100 + i}))
           for i, r in enumerate(resources)}  # fmt: skip
    res.setdefault("output", ResourceSpec("output", implicit=True))
    mesh_map = {m: MeshSpec(m, generator="sphere") for m in meshes}
    return EffectSpec("fake", path=Path("fx/effect.yaml"), output=output, passes=numbered,
                      resources=MappingProxyType(res), meshes=MappingProxyType(mesh_map))  # fmt: skip


def names(plan: Plan) -> list[str]:
    return [p.name for p in plan.passes]


def errors_of(spec: EffectSpec, **kw: object) -> list[str]:
    with pytest.raises(GraphError) as info:
        compile_plan(spec, **kw)  # type: ignore[arg-type]
    return [str(d) for d in info.value.diagnostics]


def test_unused_pass_is_culled_and_order_follows_dependencies() -> None:
    spec = fx(P("final", {"u_a": "a"}), P("debug", writes=("dbg",)), P("make_a", writes=("a",)),
              resources=(R("a"), R("dbg")))  # fmt: skip
    plan = compile_plan(spec)
    assert names(plan) == ["make_a", "final"]
    assert plan.culled == ("debug",)
    assert set(plan.resources) == {"a", "output"}
    assert plan.passes[1].depends_on == ("make_a",) and plan.passes[1].order == 1
    kept = compile_plan(spec, keep=["dbg"])
    assert names(kept) == ["debug", "make_a", "final"] and kept.culled == ()


def test_cycle_is_reported_as_its_path_with_lines() -> None:
    spec = fx(P("a", {"u_y": "y"}, ("x",)), P("b", {"u_x": "x"}, ("y",)), P("c", {"u_x": "x"}),
              resources=(R("x"), R("y")))  # fmt: skip
    with pytest.raises(GraphError) as info:
        compile_plan(spec)
    (d,) = info.value.diagnostics
    assert d.line == 10 and d.passes == ("a", "b")
    assert "cycle: a -> b -> a" in d.message
    assert "'b' (line 20) reads 'x' written by 'a' (line 10)" in d.message
    assert "'a' (line 10) reads 'y' written by 'b' (line 20)" in d.message


def test_renamed_resource_suggests_the_new_name() -> None:
    spec = fx(P("blur", writes=("blurred",)), P("show", {"u_img": "blur"}), resources=(R("blurred"),))
    (err,) = [e for e in errors_of(spec) if "unknown" in e]
    assert err == "fx/effect.yaml:20: error: pass 'show': 'u_img' reads unknown resource 'blur' " \
                  "(did you mean 'blurred'?)"  # fmt: skip


def test_deferred_chain_from_yaml() -> None:
    spec = load_effect_spec(DATA / "deferred")
    plan = compile_plan(spec)
    assert names(plan) == ["gbuffer", "lighting", "tonemap"] and plan.culled == ("debug",)
    gbuffer, lighting, tonemap = plan.passes
    assert gbuffer.depth_test and not lighting.depth_test
    assert gbuffer.clear == ClearSpec((0, 0, 0, 0), 1.0)
    assert gbuffer.first_writer_of == ("albedo", "normal", "gdepth")
    assert lighting.depends_on == ("gbuffer",) and tonemap.depends_on == ("lighting",)
    assert plan.lifetimes["albedo"].first == 0 and plan.lifetimes["albedo"].last == 1
    assert plan.lifetimes["output"].last == 2 and "output" not in plan.pool_slots
    assert "debug" not in plan.resources
    with_debug = compile_plan(spec, keep=["debug"])
    assert names(with_debug) == ["gbuffer", "lighting", "debug", "tonemap"]
    assert "debug" not in with_debug.pool_slots  # kept for inspection: never aliased
    text = plan.describe((1280, 720))
    assert "0. gbuffer" in text and "culled: debug" in text and "1280x720" in text
    assert "meshes ball" in text and "u_albedo <- albedo" in text and "with pooling" in text


def test_two_transient_blurs_share_a_pool_slot() -> None:
    f16 = {"format": "rgba16f", "size": SizeSpec(0.5)}
    spec = fx(
        P("scene", writes=("s",)), P("blur_h", {"u_src": "s"}, ("h",)), P("blur_v", {"u_src": "h"}, ("v",)),
        P("blur_h2", {"u_src": "v"}, ("h2",)), P("blur_v2", {"u_src": "h2"}, ("v2",)),
        P("compose", {"u_blur": "v2"}), P("other", writes=("odd",)),
        resources=(R("s", **f16), R("h", **f16), R("v", **f16), R("h2", **f16), R("v2", **f16),
                   R("odd", format="rgba8", size=SizeSpec(0.5))),
    )  # fmt: skip
    plan = compile_plan(spec)
    slots = plan.pool_slots
    assert slots["h"] == slots["h2"] and slots["s"] == slots["v"] == slots["v2"] and slots["h"] != slots["s"]
    assert plan.lifetimes["h"].first == 1 and plan.lifetimes["h"].last == 2
    naive, pooled = plan.memory((100, 100))
    assert naive == 5 * 50 * 50 * 8 + 100 * 100 * 4 and pooled == 2 * 50 * 50 * 8 + 100 * 100 * 4
    assert "5 transient targets in 2 slots" in plan.describe((100, 100))


def test_a_target_its_first_writer_does_not_clear_is_never_pooled() -> None:
    f16 = {"format": "rgba16f"}
    keep_old = ClearSpec(None, None)
    base = (P("a", writes=("x",)), P("b", {"u_x": "x"}, ("y",)), P("c", {"u_y": "y"}, ("z",)),
            P("d", {"u_z": "z"}))  # fmt: skip
    resources = (R("x", **f16), R("y", **f16), R("z", **f16))
    pooled = compile_plan(fx(*base, resources=resources)).pool_slots
    assert pooled["x"] == pooled["z"]  # x is dead when c starts: its texture can be reused
    c_keeps = PassSpec(**{**base[2].__dict__, "clear": keep_old})
    plan = compile_plan(fx(base[0], base[1], c_keeps, base[3], resources=resources))
    assert "z" not in plan.pool_slots  # z would otherwise start with x's pixels


def test_pool_never_shares_overlapping_or_different_targets() -> None:
    spec = fx(P("a", writes=("x",)), P("b", {"u_x": "x"}, ("y",)), P("c", {"u_x": "x", "u_y": "y"}, ("z",)),
              P("d", {"u_z": "z", "u_p": "p"}, ("p2",)), P("e", {"u": "p2"}),
              resources=(R("x"), R("y"), R("z", format="r8"), R("p", persistent=True),
                         R("p2", filter="nearest")))  # fmt: skip
    plan = compile_plan(spec)
    assert plan.pool_slots["x"] != plan.pool_slots["y"]  # both live during c
    assert plan.pool_slots["z"] not in (plan.pool_slots["x"], plan.pool_slots["y"])  # r8 vs rgba8
    assert plan.pool_slots["p2"] not in (plan.pool_slots["x"], plan.pool_slots["y"])  # nearest vs linear
    assert "p" not in plan.pool_slots and plan.lifetimes["p"].first == 0


def test_persistent_read_before_write_is_no_cycle_and_keeps_the_writer() -> None:
    spec = fx(P("feedback", {"u_prev": "prev"}), P("store", {"u_out": "output"}, ("prev",)),
              resources=(R("prev", format="rgba16f", persistent=True),))  # fmt: skip
    plan = compile_plan(spec)
    assert names(plan) == ["feedback", "store"] and plan.culled == ()
    assert plan.passes[0].previous_frame_reads == ("prev",) and plan.passes[0].depends_on == ()
    assert plan.passes[1].clear_targets == ()  # the default clear never wipes persistent contents
    assert "prev" not in plan.pool_slots


def test_previous_frame_reader_runs_before_the_writer() -> None:
    spec = fx(P("late", {"u_prev": "prev", "u_t": "t"}), P("store", writes=("prev",)),
              P("make_t", writes=("t",)), resources=(R("prev", persistent=True), R("t")))  # fmt: skip
    plan = compile_plan(spec)
    assert names(plan) == ["make_t", "late", "store"]  # store waits so that late sees the previous frame


def test_ping_pong_needs_repeat_and_a_second_texture() -> None:
    res = (R("tmp", format="rgba16f"),)
    spec = fx(P("seed", writes=("tmp",)), P("blur", {"u_src": "tmp"}, ("tmp",), repeat=4),
              P("show", {"u_t": "tmp"}), resources=res)  # fmt: skip
    plan = compile_plan(spec)
    assert names(plan) == ["seed", "blur", "show"]
    assert plan.passes[1].pingpong == ("tmp",) and plan.pingpong == {"tmp"}
    assert "tmp" not in plan.pool_slots
    assert plan.memory((10, 10))[0] == 2 * 10 * 10 * 8 + 10 * 10 * 4
    assert not plan.passes[1].first_writer_of and plan.passes[1].clear_targets == ()
    no_repeat = fx(P("seed", writes=("tmp",)), P("blur", {"u_src": "tmp"}, ("tmp",)),
                   P("show", {"u_t": "tmp"}), resources=res)  # fmt: skip
    assert any("reads and writes 'tmp' without 'repeat' > 1" in e for e in errors_of(no_repeat))
    unseeded = fx(P("blur", {"u_src": "tmp"}, ("tmp",), repeat=2), P("show", {"u_t": "tmp"}), resources=res)
    assert any("reads 'tmp', which no pass writes before" in e for e in errors_of(unseeded))


def test_write_after_write_and_the_default_clear_rule() -> None:
    spec = fx(P("base"), P("overlay", blend=None, clear=None), P("more", clear=ClearSpec(None, None)))
    plan = compile_plan(spec)
    base, overlay, more = plan.passes
    assert overlay.depends_on == ("base",) and more.depends_on == ("overlay",)
    assert base.clear == ClearSpec((0, 0, 0, 0), None) and base.clear_targets == ("output",)
    assert overlay.clear == ClearSpec(None, None) and overlay.clear_targets == ()
    assert plan.writers["output"] == ("base", "overlay", "more")
    assert plan.lifetimes["output"] == type(plan.lifetimes["output"])(0, 2)


def test_targets_cube_layers_and_kinds() -> None:
    cube = R("env", kind="cube", size=SizeSpec(None, (64, 64)))
    arr = R("arr", kind="2d_array", size=SizeSpec(None, (32, 32)), layers=4)
    vol = R("vol", kind="3d", format="r32f", size=SizeSpec(None, (8, 8, 8)), layers=8)
    spec = fx(P("sky", writes=("env",), faces=(0, 1)), P("slice", writes=("arr",), layer=3),
              P("show", {"u_env": "env", "u_arr": "arr"}), resources=(cube, arr))  # fmt: skip
    plan = compile_plan(spec)
    sky, sl, _ = plan.passes
    assert sky.target_kind == "cube" and sky.faces == (0, 1)
    assert sl.target_kind == "array" and sl.target_size == SizeSpec(None, (32, 32))
    bad = fx(P("v", writes=("vol",)), P("a", writes=("arr",), layer=4),
             P("c", writes=("output",), faces=(1,)), P("d", writes=("output", "env")),
             P("show", {"u_v": "vol", "u_a": "arr", "u_e": "env"}), resources=(cube, arr, vol))  # fmt: skip
    text = "\n".join(errors_of(bad))
    assert "a 3d target is drawn one slice at a time" in text
    assert "layer 4 is outside 'arr' (4 layers)" in text
    assert "'faces' is only for cube targets" in text
    assert "colour targets of different kinds: output (2d), env (cube)" in text


def test_sampler_bindings_are_checked_against_the_shaders() -> None:
    res = (R("env", kind="cube", size=SizeSpec(None, (16, 16))), R("sh", kind="depth", compare="less_equal"))
    spec = fx(P("sky", writes=("env",)), P("shadow", writes=(), depth_write="sh"),
              P("main", {"u_env": "env", "u_sh": "sh", "u_extra": "env"}), resources=res)  # fmt: skip
    shaders = {
        "main": ShaderInterface({"u_env": "sampler2D", "u_sh": "sampler2DShadow", "u_noise": "sampler2D",
                                 "u_veins": "sampler2D"}, frozenset({"u_veins"})),
        "sky": ShaderInterface({}), "shadow": ShaderInterface({}),
    }  # fmt: skip
    text = "\n".join(errors_of(spec, shaders=shaders))
    assert "'u_env' is a sampler2D but 'env' is a cube resource (needs samplerCube)" in text
    assert "binds 'u_extra' but its shaders declare no sampler 'u_extra'" in text
    assert "sampler 'u_noise' (sampler2D) is not bound" in text
    assert "u_sh" not in text and "u_veins" not in text
    fixed = {"u_env": "samplerCube", "u_sh": "sampler2DShadow", "u_extra": "samplerCube"}
    shaders["main"] = ShaderInterface(fixed)
    assert compile_plan(spec, shaders=shaders).passes[1].depth_test


def test_every_compile_problem_is_reported_at_once_with_lines() -> None:
    res = (R("img", file=("img.png",)), R("d", kind="depth", format="depth24"), R("half", size=SizeSpec(0.5)),
           R("lonely"), R("used"), R("odd", format="depth24"))  # fmt: skip
    spec = fx(
        P("a", {"u": "nothing"}, ("used",)),  # 10 unknown resource
        P("a", {"u": "lonely"}, ("img",)),  # 20 duplicate, unwritten read, input write
        P("b", writes=("d",)),  # 30 depth as colour
        P("c", writes=("output", "half")),  # 40 sizes differ
        P("m", {"u": "used"}, draw=DrawSpec("meshes", ("bal",)), enabled_by="shwo"),  # 50
        P("e", writes=("output",), depth_write="used", depth=DepthSpec(test=True)),  # 60 depth, cycle with m
        P("f", {"u": "odd"}),  # 70 reads a resource whose format does not fit its kind (105)
        meshes=("ball",), resources=res,
    )  # fmt: skip
    with pytest.raises(GraphError) as info:
        compile_plan(spec, bool_params={"show"})
    diags = info.value.diagnostics
    got = [(d.line, d.message) for d in diags]
    assert [line for line, _ in got] == sorted(line or 0 for line, _ in got)
    expected = [
        (10, "'u' reads unknown resource 'nothing'"), (20, "duplicate pass name 'a' (first at line 10)"),
        (20, "reads 'lonely', which no pass writes"),
        (20, "writes 'img', an input loaded from file 'img.png'"),
        (30, "writes depth resource 'd' (depth24) as a colour target"),
        (40, "targets of different sizes in one pass: output (1x output), half (0.5x output)"),
        (50, "draws unknown mesh 'bal' (did you mean 'ball'?)"), (50, "has no 'vertex' shader"),
        (50, "enabled_by 'shwo' is not a bool parameter (did you mean 'show'?)"),
        (60, "writes colour resource 'used' (rgba8) as its depth target"),
        (50, "cycle: m -> e -> m ('e' (line 60) writes 'output' after 'm' (line 50); 'm' (line 50) reads"),
        (105, "resource 'odd': format 'depth24' does not fit kind '2d'"),
    ]  # fmt: skip
    for line, fragment in expected:
        assert any(ln == line and fragment in msg for ln, msg in got), (line, fragment, got)
    assert all(str(d).startswith(f"fx/effect.yaml:{d.line}: error: ") for d in diags)
    assert str(info.value).count("\n") == len(diags) - 1


def test_compile_never_mutates_the_spec() -> None:
    spec = load_effect_spec(DATA / "deferred")
    before = repr(spec)
    resources, passes = dict(spec.resources), spec.passes
    compile_plan(spec, keep=["debug"])
    compile_plan(spec)
    assert repr(spec) == before and dict(spec.resources) == resources and spec.passes is passes
    with pytest.raises(TypeError):
        spec.resources["x"] = R("x")  # type: ignore[index]


def test_size_limits_are_checked_before_allocation() -> None:
    big = fx(P("a", writes=("huge",)), P("b", {"u": "huge"}),
             resources=(R("huge", format="rgba32f", size=SizeSpec(None, (16384, 16384))),))  # fmt: skip
    assert any("over the 2.0 GiB limit" in e for e in errors_of(big))
    spec = fx(P("a", writes=("twice",)), P("b", {"u": "twice"}), resources=(R("twice", size=SizeSpec(4.0)),))
    plan = compile_plan(spec)
    plan.check_size((1920, 1080))
    with pytest.raises(GraphError, match="would be 40000x40000, over 16384"):
        plan.check_size((10000, 10000))
    with pytest.raises(GraphError, match="output size 0x10"):
        compile_plan(spec, output_size=(0, 10))


def test_output_and_keep_must_exist() -> None:
    text = "\n".join(errors_of(fx(P("a", writes=("x",)), resources=(R("x"),), output="x2"), keep=["bogus"]))
    assert "output 'x2' is not a resource (did you mean 'x'?)" in text
    assert "'bogus' is neither a pass nor a resource" in text
    assert any("no pass writes the output 'output'" in e for e in errors_of(fx(P("a", writes=("x",)),
                                                                               resources=(R("x"),))))


def test_dot_dump_names_passes_resources_and_culled() -> None:
    plan = compile_plan(load_effect_spec(DATA / "deferred"))
    dot = plan_to_dot(plan)
    assert dot.startswith('digraph "deferred" {') and dot.rstrip().endswith("}")
    assert '"pass:gbuffer" -> "res:gdepth" [label="depth"];' in dot
    assert '"res:albedo" -> "pass:lighting" [label="u_albedo"];' in dot
    assert '"pass:debug" [shape=box label="debug (culled)"' in dot
    assert '"res:output" [shape=doubleoctagon' in dot


def test_the_plan_text_names_an_instanced_draw() -> None:
    from fxlab.effects import load_effect

    effect = load_effect("indirect")
    plan = compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    lamps = [ln for ln in plan.describe((128, 128)).splitlines() if "draws   meshes lamp" in ln]
    assert lamps == ["       draws   meshes lamp x3 instances"]

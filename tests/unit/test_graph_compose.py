"""Render-graph composition (`uses:`): expansion, bindings, diagnostics naming both files, cycles,
parameter groups and presets of a host holding a chain's values. Real YAML files, no GL."""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.effects import EffectError, load_effect
from fxlab.graph.compile import compile_plan
from fxlab.graph.dot import plan_to_dot
from fxlab.graph.errors import GraphError
from fxlab.graph.spec import load_effect_spec
from fxlab.presets.model import Preset, load_preset
from fxlab.presets.store import save_preset
from tests.helpers import REPO as REPO_ROOT

CHAIN = """\
name: glow
inputs:
  src: {kind: 2d}
resources:
  half: {format: rgba16f, size: 0.5}
passes:
  - name: down
    fragment: down.frag
    reads: {u_src: src}
    writes: [half]
  - name: up
    fragment: up.frag
    reads: {u_src: src, u_half: half}
    writes: [output]
"""
DOWN = "uniform sampler2D u_src;\nuniform float glowGain = 0.5;  // @range(0, 2)\nout vec4 c;\n" \
       "void main() { c = texture(u_src, vec2(0.5)) * glowGain; }\n"  # fmt: skip
UP = "uniform sampler2D u_src;\nuniform sampler2D u_half;\nout vec4 c;\n" \
     "void main() { c = texture(u_src, vec2(0.5)) + texture(u_half, vec2(0.5)); }\n"  # fmt: skip
HOST = """\
name: {name}
resources:
  hdr: {{format: rgba16f}}
uses:
  glow:
    chain: ../glow
    group: Glow
    bind: {{src: hdr}}
passes:
  - name: shade
    fragment: shade.frag
    writes: [hdr]
"""
SHADE = "uniform float {param} = 1.0;\nout vec4 c;\nvoid main() {{ c = vec4({param}); }}\n"


def _write(folder: Path, files: dict[str, str]) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (folder / name).write_text(text)
    return folder


def _setup(tmp: Path, chain: str = CHAIN, host_param: str = "brightness") -> Path:
    _write(tmp / "glow", {"chain.yaml": chain, "down.frag": DOWN, "up.frag": UP})
    return _write(tmp / "host", {"effect.yaml": HOST.format(name="host"),
                                 "shade.frag": SHADE.format(param=host_param)})  # fmt: skip


def _messages(exc: pytest.ExceptionInfo[GraphError]) -> list[str]:
    return [str(d) for d in exc.value.diagnostics]


def test_passes_and_resources_come_in_under_the_prefix_with_inputs_bound(tmp_path: Path) -> None:
    spec = load_effect_spec(_setup(tmp_path))
    assert [p.name for p in spec.passes] == ["shade", "glow.down", "glow.up"]
    down, up = spec.passes[1], spec.passes[2]
    assert down.reads == (("u_src", "hdr"),) and down.color_writes == ("glow.half",)
    assert up.color_writes == ("output",)  # the chain's output is the host's output
    assert "glow.half" in spec.resources and spec.resources["glow.half"].size.factor == 0.5
    assert (spec.root / down.fragment).resolve() == (tmp_path / "glow" / "down.frag").resolve()
    plan = compile_plan(spec)
    assert [p.spec.name for p in plan.passes] == ["shade", "glow.down", "glow.up"]
    (sub,) = spec.subgraphs
    assert sub.prefix == "glow" and sub.group == "Glow" and sub.path == (tmp_path / "glow" / "chain.yaml").resolve()
    assert sub.used_at.endswith("effect.yaml:5")


def test_errors_in_the_used_folder_name_its_own_file_and_line_and_the_use(tmp_path: Path) -> None:
    _setup(tmp_path, CHAIN.replace("    writes: [half]", "    writes: [half]\n    blend: glue"))
    with pytest.raises(GraphError) as exc:
        load_effect_spec(tmp_path / "host")
    (msg,) = _messages(exc)
    chain = (tmp_path / "glow" / "chain.yaml").resolve()
    assert msg.startswith(f"{chain}:11: error:") and "unknown blend 'glue'" in msg
    assert f"used as 'glow' at {tmp_path / 'host' / 'effect.yaml'}:5" in msg


def test_compile_errors_of_a_chain_pass_are_reported_in_the_chain_file(tmp_path: Path) -> None:
    _setup(tmp_path, CHAIN.replace("u_half: half}", "u_half: halff}"))
    spec = load_effect_spec(tmp_path / "host")
    with pytest.raises(GraphError) as exc:
        compile_plan(spec)
    (msg,) = _messages(exc)
    assert msg.startswith(f"{(tmp_path / 'glow' / 'chain.yaml').resolve()}:13: error: pass 'glow.up'")
    assert "unknown resource 'glow.halff'" in msg and "used at" in msg and "host/effect.yaml:5" in msg


def test_bindings_are_checked_against_both_files(tmp_path: Path) -> None:
    _setup(tmp_path)
    yaml = tmp_path / "host" / "effect.yaml"
    yaml.write_text(HOST.format(name="host").replace("bind: {src: hdr}", "bind: {source: hdr}"))
    with pytest.raises(GraphError) as exc:
        load_effect_spec(tmp_path / "host")
    text = "\n".join(_messages(exc))
    assert f"{yaml}:8: error: use 'glow': 'source' is not an input of" in text and "did you mean 'src'" in text
    assert f"input 'src' ({(tmp_path / 'glow' / 'chain.yaml').resolve()}:3, kind 2d) is not bound" in text
    yaml.write_text(HOST.format(name="host").replace("bind: {src: hdr}", "bind: {src: nope}"))
    with pytest.raises(GraphError, match="bound to unknown resource 'nope'"):
        load_effect_spec(tmp_path / "host")


def test_a_resource_input_of_the_wrong_kind_is_refused(tmp_path: Path) -> None:
    _setup(tmp_path, CHAIN.replace("src: {kind: 2d}", "src: {kind: depth}"))
    with pytest.raises(GraphError, match=r"wants a depth resource, but 'hdr' \(.*effect.yaml:3\) is 2d"):
        load_effect_spec(tmp_path / "host")


def test_two_hosts_use_one_chain(tmp_path: Path) -> None:
    _setup(tmp_path)
    other = _write(tmp_path / "other", {"effect.yaml": HOST.format(name="other"),
                                        "shade.frag": SHADE.format(param="level")})  # fmt: skip
    a, b = load_effect(tmp_path / "host"), load_effect(other)
    for effect in (a, b):
        assert effect.param("glowGain") is not None and effect.param("glowGain").group == "Glow"  # type: ignore[union-attr]
        compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    assert a.param("brightness") is not None and b.param("level") is not None
    assert (tmp_path / "glow" / "chain.yaml").resolve() in a.dependencies()  # live reload follows the chain


def test_a_chain_parameter_saved_in_a_host_preset_round_trips(tmp_path: Path) -> None:
    effect = load_effect(_setup(tmp_path))
    path = tmp_path / "presets" / "bright.yaml"
    save_preset(Preset("host", "bright", {"glowGain": 1.25, "brightness": 0.5}), effect.params, path)
    loaded, issues = load_preset(path, effect.params, "host")
    assert dict(loaded.values) == {"glowGain": 1.25, "brightness": 0.5} and not [i for i in issues if
                                                                                  i.severity == "error"]
    assert "# Glow" in path.read_text()  # saved under the chain's group


def test_a_cycle_of_uses_is_refused_naming_the_chain(tmp_path: Path) -> None:
    loop = CHAIN + "uses:\n  again:\n    chain: ../glow\n    bind: {src: half}\n"
    _setup(tmp_path, loop)
    with pytest.raises(GraphError) as exc:
        load_effect_spec(tmp_path / "host")
    text = "\n".join(_messages(exc))
    chain = (tmp_path / "glow" / "chain.yaml").resolve()
    assert f"use 'again': cycle of uses through '../glow' ({chain})" in text
    assert f"{chain} -> {chain}" in text


def test_a_parameter_declared_by_host_and_chain_is_refused_naming_both(tmp_path: Path) -> None:
    _setup(tmp_path, host_param="glowGain")
    with pytest.raises(EffectError) as exc:
        load_effect(tmp_path / "host")
    msg = str(exc.value)
    assert "down.frag:2" in msg and "shade.frag:1" in msg and "parameter 'glowGain' of 'glow'" in msg


def test_a_chain_cannot_be_opened_on_its_own(tmp_path: Path) -> None:
    _setup(tmp_path)
    with pytest.raises(GraphError, match="this folder is a chain"):
        load_effect_spec(tmp_path / "glow")


def test_dof_chain_rerenders_the_host_scene_pass_with_its_own_targets() -> None:
    spec = load_effect_spec(REPO_ROOT / "effects" / "focus")
    scene = spec.pass_named("scene")
    far, near = spec.pass_named("dof.far"), spec.pass_named("dof.near")
    assert scene is not None and far is not None and near is not None
    for p in (far, near):
        assert (p.vertex, p.fragment, p.draw) == (scene.vertex, scene.fragment, scene.draw)
    assert far.writes == ("dof.far", "dof.farDepth") and far.camera_near == "zSplit"
    assert near.depth.func == "less" and near.camera_far == "zSplit" and near.clear is not None
    assert spec.pass_named("dof.near_seam").depth.func == "less_equal"  # type: ignore[union-attr]
    assert spec.resources["dof.far"].size.factor == 0.71
    assert [s.prefix for s in spec.subgraphs] == ["dof", "tone"]
    effect = load_effect("focus")
    assert effect.param("focusDistance").group == "Depth of field / Lens"  # type: ignore[union-attr]
    assert effect.param("shininess").group == "Scene"  # type: ignore[union-attr]


def test_graphviz_shows_each_use_as_a_cluster(tmp_path: Path) -> None:
    spec = load_effect_spec(_setup(tmp_path))
    dot = plan_to_dot(compile_plan(spec))
    cluster = dot.split('subgraph "cluster_0" {', 1)[1].split("}", 1)[0]
    assert '"pass:glow.down"' in cluster and '"res:glow.half"' in cluster and '"pass:shade"' not in cluster
    assert "glow/chain.yaml (used at host/effect.yaml:5)" in cluster


def test_camera_planes_must_name_float_parameters(tmp_path: Path) -> None:
    _setup(tmp_path, CHAIN.replace("    writes: [half]", "    writes: [half]\n    camera_far: glowGainn"))
    with pytest.raises(EffectError, match=r"chain.yaml:11: error: pass 'glow.down': camera_far 'glowGainn' is not "
                                          r"a float parameter \(did you mean 'glowGain'\?\)"):  # fmt: skip
        load_effect(tmp_path / "host")


def test_a_host_sets_its_own_defaults_for_chain_parameters(tmp_path: Path) -> None:
    _setup(tmp_path)
    yaml = tmp_path / "host" / "effect.yaml"
    host = HOST.format(name="host")
    yaml.write_text(host.replace("bind: {src: hdr}", "bind: {src: hdr}\n    values: {glowGain: 1.5}"))
    assert load_effect(tmp_path / "host").param("glowGain").default == 1.5  # type: ignore[union-attr]
    yaml.write_text(HOST.format(name="host").replace("bind: {src: hdr}", "bind: {src: hdr}\n    values:\n"
                                                     "      glowGan: 1.5"))  # fmt: skip
    with pytest.raises(EffectError, match=r"effect.yaml:10: error: use 'glow': values.glowGan: not a parameter of "
                                          r".*glow/chain.yaml \(did you mean 'glowGain'\?\)"):  # fmt: skip
        load_effect(tmp_path / "host")


def test_shipped_effects_share_the_tone_map_chain() -> None:
    suit, focus = load_effect("suit"), load_effect("focus")
    for effect in (suit, focus):
        assert any(s.name == "tonemap" for s in effect.spec.subgraphs)
        assert effect.param("toneOperator").group == "Tone map"  # type: ignore[union-attr]
    assert suit.param("toneOperator").default == 0 and focus.param("toneOperator").default == 1  # type: ignore[union-attr]


def test_live_reload_watches_the_used_folder(tmp_path: Path) -> None:
    from fxlab.live.deps import Role, effect_dependencies

    deps = effect_dependencies(load_effect(_setup(tmp_path)))
    glow = (tmp_path / "glow").resolve()
    assert Role.EFFECT in deps.roles_of(glow / "chain.yaml")
    assert deps.passes_of(glow / "down.frag") == {"glow.down"}
    assert glow in deps.directories()


def test_a_chain_uses_a_chain_passing_its_input_on(tmp_path: Path) -> None:
    _setup(tmp_path)
    outer = CHAIN.replace("name: glow", "name: double") + "uses:\n  inner:\n    chain: ../glow\n" \
        "    bind: {src: src}\n    output: half\n"  # fmt: skip
    outer = outer.replace("  - name: down\n    fragment: down.frag\n    reads: {u_src: src}\n    writes: [half]\n", "")
    _write(tmp_path / "double", {"chain.yaml": outer, "down.frag": DOWN, "up.frag": UP})
    yaml = tmp_path / "host" / "effect.yaml"
    yaml.write_text(HOST.format(name="host").replace("chain: ../glow", "chain: ../double"))
    spec = load_effect_spec(tmp_path / "host")
    names = [p.name for p in spec.passes]
    assert names == ["shade", "glow.up", "glow.inner.down", "glow.inner.up"]
    inner_down = spec.pass_named("glow.inner.down")
    assert inner_down is not None and inner_down.reads == (("u_src", "hdr"),)  # through both bindings
    assert [s.prefix for s in spec.subgraphs] == ["glow", "glow.inner"]
    plan = compile_plan(spec)
    assert [p.spec.name for p in plan.passes] == ["shade", "glow.inner.down", "glow.inner.up", "glow.up"]
    dot = plan_to_dot(plan)
    outer_cluster = dot.split('subgraph "cluster_0" {', 1)[1]
    assert outer_cluster.index('subgraph "cluster_1"') < outer_cluster.index('"pass:glow.inner.down"')

"""Dependency map and reload policy on a real effect folder copied to a temp dir."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from fxlab.effects import load_effect
from fxlab.live.deps import Role, effect_dependencies
from fxlab.live.policy import plan_reload
from fxlab.live.watcher import FileChange

REPO_ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def effect_dir(tmp_path: Path) -> Path:
    dst = tmp_path / "lookdev"
    shutil.copytree(REPO_ROOT / "effects" / "lookdev", dst)
    (dst / "presets").mkdir()
    (dst / "presets" / "warm.yaml").write_text("effect: lookdev\nversion: 1\nvalues: {wrap: 0.4}\n")
    return dst


def change(path: Path, deleted: bool = False, t: float = 1.0) -> FileChange:
    return FileChange(path.resolve(), None if deleted else "d", t)


def test_the_include_graph_is_in_the_map(effect_dir: Path) -> None:
    deps = effect_dependencies(load_effect(effect_dir))
    inc = effect_dir / "common" / "lighting.glsl"
    assert deps.roles_of(inc) == {Role.SHADER}
    assert deps.passes_of(inc) == {"main"}
    assert deps.roles_of(effect_dir / "effect.yaml") == {Role.EFFECT}
    assert deps.roles_of(effect_dir / "textures" / "checker.png") == {Role.TEXTURE}
    assert deps.roles_of(effect_dir / "presets" / "warm.yaml") == {Role.PRESET}
    assert deps.roles_of(effect_dir / "notes.txt") == frozenset()
    dirs = deps.directories()
    for d in (effect_dir, effect_dir / "common", effect_dir / "textures", effect_dir / "presets"):
        assert d.resolve() in dirs
    assert deps.display(inc) == "common/lighting.glsl"


def test_a_texture_path_held_by_a_parameter_is_watched(effect_dir: Path) -> None:
    (effect_dir / "textures" / "other.png").write_bytes(b"")
    deps = effect_dependencies(load_effect(effect_dir), values={"albedoMap": "textures/other.png"})
    assert Role.TEXTURE in deps.roles_of(effect_dir / "textures" / "other.png")


def test_an_include_edit_reloads_the_effect_and_names_the_pass(effect_dir: Path) -> None:
    deps = effect_dependencies(load_effect(effect_dir))
    plan = plan_reload([change(effect_dir / "common" / "lighting.glsl", t=2.0),
                        change(effect_dir / "lookdev.frag", t=1.5)], deps)
    assert plan.effect and not plan.presets and not plan.textures
    assert plan.reasons == ["common/lighting.glsl changed (pass main)", "lookdev.frag changed (pass main)"]
    assert plan.first_event == 1.5


def test_presets_textures_and_unrelated_files(effect_dir: Path) -> None:
    deps = effect_dependencies(load_effect(effect_dir))
    preset = effect_dir / "presets" / "warm.yaml"
    tex = effect_dir / "textures" / "checker.png"
    plan = plan_reload([change(preset), change(tex), change(effect_dir / "README.md")], deps)
    assert not plan.effect
    assert plan.presets == [preset.resolve()] and plan.textures == [tex.resolve()]
    assert plan.reasons == ["presets/warm.yaml changed (preset)", "textures/checker.png changed (texture)"]
    assert plan_reload([change(effect_dir / "README.md")], deps).empty


def test_a_broken_effect_retries_on_any_source_file(effect_dir: Path) -> None:
    deps = effect_dependencies(load_effect(effect_dir))
    new_include = effect_dir / "common" / "noise.glsl"  # not yet a dependency
    assert plan_reload([change(new_include)], deps).empty
    plan = plan_reload([change(new_include)], deps, broken=True)
    assert plan.effect and plan.reasons == ["common/noise.glsl changed (retrying the broken effect)"]


def test_deletions_are_named(effect_dir: Path) -> None:
    deps = effect_dependencies(load_effect(effect_dir))
    plan = plan_reload([change(effect_dir / "lookdev.frag", deleted=True)], deps)
    assert plan.effect and plan.reasons == ["lookdev.frag deleted (pass main)"]

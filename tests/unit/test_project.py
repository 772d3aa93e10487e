"""Project discovery on real folders: fxlab.toml and [tool.fxlab], defaults, the shipped library, errors."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from fxlab.app.opening import effect_presets, open_effect
from fxlab.effects import EffectError, list_effects
from fxlab.project import ProjectError, current_project, discover, open_project, shipped_library, use_project

EFFECT_YAML = "description: {desc}\npasses:\n  - name: main\n    fragment: main.frag\n"
FRAG = "in vec2 v_uv;\nout vec4 fragColor;\nuniform float gain = 0.5; // @range(0, 1)\n" \
       "void main() { fragColor = vec4(v_uv * gain, 0.0, 1.0); }\n"


@pytest.fixture(autouse=True)
def _no_chosen_project(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    monkeypatch.delenv("FXLAB_PROJECT", raising=False)
    monkeypatch.delenv("FXLAB_EFFECTS_PATH", raising=False)
    yield
    use_project(None)


def make_effect(folder: Path, desc: str = "mine") -> Path:
    folder.mkdir(parents=True)
    (folder / "effect.yaml").write_text(EFFECT_YAML.format(desc=desc))
    (folder / "main.frag").write_text(FRAG)
    return folder


def test_fxlab_toml_is_found_from_a_subfolder_and_its_paths_are_relative_to_it(tmp_path: Path) -> None:
    (tmp_path / "fxlab.toml").write_text('effects = ["fx"]\npresets = "looks"\ngolden = "ci/golden"\n'
                                         '[snapshot]\nsize = [64, 32]\njobs = 2\n[export]\nout = "build"\n')
    make_effect(tmp_path / "fx" / "glow")
    deep = tmp_path / "src" / "deep"
    deep.mkdir(parents=True)
    project = discover(deep)
    assert project.config == (tmp_path / "fxlab.toml").resolve()
    assert project.effect_dirs == ((tmp_path / "fx").resolve(),)
    assert project.preset_dirs == ((tmp_path / "looks").resolve(),)
    assert project.golden_dir == (tmp_path / "ci" / "golden").resolve()
    assert project.snapshot.size == (64, 32) and project.snapshot.jobs == 2
    assert project.export_dir == (tmp_path / "build").resolve()
    assert list(project.own_effects()) == ["glow"]


def test_pyproject_without_tool_fxlab_is_passed_over_for_one_with_it(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text('[tool.fxlab]\neffects = ["shaders/effects"]\n')
    inner = tmp_path / "pkg"
    inner.mkdir()
    (inner / "pyproject.toml").write_text('[project]\nname = "pkg"\n')
    project = discover(inner)
    assert project.config == (tmp_path / "pyproject.toml").resolve()
    assert project.effect_dirs == ((tmp_path / "shaders" / "effects").resolve(),)


def test_without_a_project_file_the_folder_defaults_apply(tmp_path: Path) -> None:
    project = discover(tmp_path)
    assert project.config is None
    assert project.effect_dirs == (tmp_path.resolve() / "effects",)
    assert project.preset_dirs == (tmp_path.resolve() / "presets",)
    assert project.golden_dir == tmp_path.resolve() / "tests" / "golden"


@pytest.mark.parametrize(("text", "expected"), [
    ('effect = ["fx"]\n', "'effect' is not a setting; did you mean 'effects'?"),
    ('golden = 3\n', "'golden' must be a folder"),
    ('library = "yes"\n', "'library' must be true or false"),
    ('[snapshot]\nsize = [64]\n', "'snapshot.size' must be [width, height]"),
    ('[snapshot]\njobs = -1\n', "'snapshot.jobs' must be a whole number"),
    ('[snapshot]\nsizes = [1, 1]\n', "'snapshot.sizes' is not a setting; did you mean 'snapshot.size'?"),
    ('effects = [\n', "not valid TOML"),
])
def test_a_bad_project_file_is_refused_naming_file_and_key(tmp_path: Path, text: str, expected: str) -> None:
    (tmp_path / "fxlab.toml").write_text(text)
    with pytest.raises(ProjectError) as err:
        discover(tmp_path)
    assert str(tmp_path / "fxlab.toml") in str(err.value)
    assert expected in str(err.value)


def test_shipped_effects_are_a_library_below_the_projects_own(tmp_path: Path) -> None:
    library = shipped_library()
    assert library is not None and (library.effects / "suit" / "effect.yaml").is_file()
    make_effect(tmp_path / "effects" / "lookdev", desc="my own lookdev")
    make_effect(tmp_path / "effects" / "glow")
    project = discover(tmp_path)
    assert sorted(project.own_effects()) == ["glow", "lookdev"]
    assert "lookdev" not in project.library_effects() and "suit" in project.library_effects()
    assert project.effects()["lookdev"] == tmp_path / "effects" / "lookdev"  # the project's wins
    assert open_effect("lookdev", project=project).effect.spec.description == "my own lookdev"
    assert open_effect("suit", project=project).effect.root == library.effects / "suit"


def test_library_false_hides_the_shipped_effects(tmp_path: Path) -> None:
    (tmp_path / "fxlab.toml").write_text("library = false\n")
    make_effect(tmp_path / "effects" / "glow")
    project = discover(tmp_path)
    assert project.library_effects() == {}
    with pytest.raises(EffectError, match="unknown effect 'suit'.*Available effects: glow"):
        open_effect("suit", project=project)


def test_two_projects_side_by_side_do_not_see_each_other(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    for side in ("a", "b"):
        (tmp_path / side).mkdir()
        (tmp_path / side / "fxlab.toml").write_text("")
        make_effect(tmp_path / side / "effects" / f"only_{side}")
    monkeypatch.chdir(tmp_path / "a")
    assert "only_a" in list_effects() and "only_b" not in list_effects()
    monkeypatch.chdir(tmp_path / "b")
    assert "only_b" in list_effects() and "only_a" not in list_effects()
    with pytest.raises(EffectError, match="unknown effect 'only_a'"):
        open_effect("only_a")
    use_project(open_project(tmp_path / "a"))  # --project wins over the working folder
    assert current_project().root == (tmp_path / "a").resolve()
    assert open_effect("only_a").effect.name == "only_a"


def test_presets_come_from_the_project_and_for_shipped_effects_from_the_library_too(tmp_path: Path) -> None:
    library = shipped_library()
    assert library is not None
    (tmp_path / "presets" / "lookdev").mkdir(parents=True)
    (tmp_path / "presets" / "lookdev" / "mine.yaml").write_text("effect: lookdev\nversion: 1\nvalues: {}\n")
    make_effect(tmp_path / "effects" / "glow")
    (tmp_path / "presets" / "glow").mkdir(parents=True)
    (tmp_path / "presets" / "glow" / "warm.yaml").write_text("effect: glow\nversion: 1\nvalues:\n  gain: 0.9\n")
    project = discover(tmp_path)
    shipped = open_effect("lookdev", project=project).effect
    assert set(effect_presets(shipped)) == {"mine", *(p.stem for p in (library.presets / "lookdev").glob("*.yaml"))}
    glow = open_effect("glow", "warm", project=project)
    assert glow.values == {"gain": 0.9} and glow.preset_path == tmp_path / "presets" / "glow" / "warm.yaml"
    assert project.save_dir(glow.effect.root, "glow") == (tmp_path / "presets" / "glow").resolve()


def test_project_include_folders_reach_every_effect(tmp_path: Path) -> None:
    (tmp_path / "fxlab.toml").write_text('include = ["shared"]\n')
    (tmp_path / "shared").mkdir()
    (tmp_path / "shared" / "tone.glsl").write_text("vec3 tone(vec3 c) { return c / (1.0 + c); }\n")
    fx = make_effect(tmp_path / "effects" / "glow")
    (fx / "main.frag").write_text('in vec2 v_uv;\nout vec4 fragColor;\n#include "tone.glsl"\n'
                                  "void main() { fragColor = vec4(tone(vec3(v_uv, 1.0)), 1.0); }\n")
    effect = open_effect("glow", project=discover(tmp_path)).effect
    assert (tmp_path / "shared" / "tone.glsl").resolve() in {p.resolve() for p in effect.dependencies()}
    with pytest.raises(EffectError, match="tone.glsl"):
        open_effect(fx, project=discover(fx.parent.parent.parent / "elsewhere"))

"""Peer-format shaders (ISF, Shadertoy, glslViewer) through the commands, in a user project (in-process)."""

from __future__ import annotations

import json
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from fxlab.cli import main
from fxlab.project import use_project

DATA = Path(__file__).parent.parent / "gl" / "data" / "peer"


@pytest.fixture(autouse=True)
def _fresh(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    monkeypatch.delenv("FXLAB_PROJECT", raising=False)
    monkeypatch.delenv("FXLAB_EFFECTS_PATH", raising=False)
    yield
    use_project(None)


@pytest.fixture
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    root = tmp_path / "vj"
    (root / "effects").mkdir(parents=True)
    (root / "fxlab.toml").write_text('effects = ["effects"]\n')
    for name in ("isf_inputs.fs", "toy_uniforms.glsl", "viewer_mouse.frag", "isf_bad_header.fs"):
        shutil.copy(DATA / name, root / "effects" / name)
    shutil.copytree(DATA / "toy_multi", root / "effects" / "toy_multi")
    monkeypatch.chdir(root)
    return root


def test_list_shows_format_categories_and_credit(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    rows = {line.split()[0]: line.split(None, 1)[1] for line in out.splitlines() if line.strip()}
    assert rows["isf_inputs"] == ("Writes its inputs and built-ins so a test can read them back "
                                  "[isf] (Generator, Test) by fxlab tests")
    assert rows["toy_multi"] == "[shadertoy]" and rows["viewer_mouse"] == "[glslviewer]"
    assert rows["isf_bad_header"] == "(isf shader has errors: run fxlab check)"


def test_params_lists_isf_inputs_with_types_and_ranges(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["params", "isf_inputs", "--no-gl", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)["params"]}
    assert set(rows) == {"level", "tint", "flip", "mode", "steps_choice", "center", "kick", "inputImage"}
    level = rows["level"]
    assert level["type"] == "float" and (level["min"], level["max"]) == (0.0, 2.0) and level["default"] == 0.25
    assert rows["level"]["label"] == "Level"
    assert rows["tint"]["widget"] == "color" and rows["mode"]["widget"] == "combo"
    assert rows["steps_choice"]["default"] == 1 and rows["steps_choice"]["choices"] == ["Two", "Four", "Eight"]
    assert rows["inputImage"]["widget"] == "texture" and rows["flip"]["default"] is True


def test_check_names_the_header_line(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "isf_bad_header"]) == 1  # check's exit for an effect with problems
    assert main(["render", "isf_bad_header", "--size", "8x8"]) == 2
    err = capsys.readouterr()
    assert "isf_bad_header.fs:4: error: ISF header" in err.out + err.err and "Traceback" not in err.err


def test_render_a_file_path_and_refuse_a_glsl_bake(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", "effects/toy_uniforms.glsl", "--size", "32x16", "--out", "toy.png"]) == 0
    assert (project / "toy.png").is_file()
    assert main(["export", "viewer_mouse", "--to", "glsl", "--out", "baked"]) == 2
    assert "glslviewer shader has no effect.yaml to bake" in capsys.readouterr().err
    assert not (project / "baked").exists()


def test_presets_beside_the_file_set_values_and_bind_textures(project: Path, tmp_path: Path) -> None:
    import numpy as np

    from fxlab.app.opening import effect_presets, open_effect
    from fxlab.imageio import save_png

    loose = tmp_path / "loose"
    (loose / "presets" / "x").mkdir(parents=True)
    shutil.copy(DATA / "isf_inputs.fs", loose / "x.fs")
    shutil.copy(DATA / "toy_uniforms.glsl", loose / "other.glsl")  # a neighbour: its presets are its own
    save_png(loose / "pic.png", np.full((4, 4, 4), 255, np.uint8))
    (loose / "presets" / "x" / "loud.yaml").write_text("effect: x\nversion: 1\nvalues:\n  level: 1.5\n"
                                                       "  inputImage: pic.png\n")  # fmt: skip
    opened = open_effect(loose / "x.fs", "loud", strict=True)
    assert opened.values == {"level": 1.5, "inputImage": "pic.png"}
    assert set(effect_presets(opened.effect)) == {"loud"}
    assert effect_presets(open_effect(loose / "other.glsl").effect) == {}
    assert main(["render", str(loose / "x.fs"), "--preset", "loud", "--size", "16x8", "--out", "x.png"]) == 0

"""`fxlab init`, `new`, `list`, `info` and `--project` in a user project outside the checkout (in-process)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fxlab.app.templates import TEMPLATES
from fxlab.cli import main
from fxlab.project import use_project


@pytest.fixture(autouse=True)
def _fresh(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    monkeypatch.delenv("FXLAB_PROJECT", raising=False)
    monkeypatch.delenv("FXLAB_EFFECTS_PATH", raising=False)
    yield
    use_project(None)  # --project sets it for the process


@pytest.fixture
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    root = tmp_path / "game"
    root.mkdir()
    monkeypatch.chdir(root)
    assert main(["init"]) == 0
    return root


def test_init_writes_a_project_file_folders_and_a_pytest_entry(project: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    assert (project / "fxlab.toml").is_file()
    assert all((project / d).is_dir() for d in ("effects", "presets", "tests/golden"))
    assert "fxlab_snapshot" in (project / "tests" / "test_fxlab_goldens.py").read_text()
    capsys.readouterr()
    assert main(["init"]) == 2  # never over an existing project file without --force
    assert "exists; pass --force" in capsys.readouterr().err


@pytest.mark.gl
@pytest.mark.parametrize("template", TEMPLATES)
def test_new_writes_an_effect_that_checks_and_renders(project: Path, template: str,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    name = f"my_{template}"
    assert main(["new", name, "--template", template]) == 0
    assert (project / "effects" / name / "effect.yaml").is_file()
    assert (project / "presets" / name / "default.yaml").is_file()
    capsys.readouterr()
    assert main(["check", name]) == 0, capsys.readouterr().out
    out = capsys.readouterr().out
    assert f"{name}: ok" in out and "note: no presets" not in out
    png = project / f"{name}.png"
    assert main(["render", name, "--preset", "default", "--size", "64x48", "--out", str(png)]) == 0
    img = np.asarray(Image.open(png))[..., :3].astype(float)
    assert img.shape[:2] == (48, 64) and img.std() > 3, "blank render"
    capsys.readouterr()
    assert main(["params", name, "--no-gl", "--json"]) == 0
    params = json.loads(capsys.readouterr().out)["params"]
    assert len([p for p in params if not p["hidden"] and p["min"] is not None]) >= 2  # annotated sliders


def test_new_refuses_to_overwrite_and_bad_names(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["new", "glow"]) == 0
    frag = project / "effects" / "glow" / "main.frag"
    frag.write_text("// my edits\n")
    capsys.readouterr()
    assert main(["new", "glow"]) == 2
    assert "exists; pass --force" in capsys.readouterr().err
    assert frag.read_text() == "// my edits\n"
    assert main(["new", "../escape"]) == 2
    assert "not an effect name" in capsys.readouterr().err
    assert not (project.parent / "escape").exists()


def test_list_shows_the_projects_effects_then_the_library(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["new", "glow"]) == 0
    capsys.readouterr()
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    own, _, library = out.partition("library:")
    assert own.startswith("glow ") and "suit" not in own
    assert "shipped with fxlab" in library and any(line.startswith("suit ") for line in library.splitlines())


def test_info_names_the_project_file_and_folders(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["new", "glow"]) == 0
    capsys.readouterr()
    assert main(["info", "--no-gl"]) == 0
    out = capsys.readouterr().out
    assert f"project   {(project / 'fxlab.toml').resolve()}" in out
    assert "(1: glow)" in out and "snapshot  size 128x128" in out
    assert main(["info", "--no-gl", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["effects"] == {"glow": str((project / "effects" / "glow").resolve())}
    assert data["golden_dir"] == str((project / "tests" / "golden").resolve())
    assert "suit" in data["library_effects"]


def test_project_option_from_another_folder(project: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["new", "glow"]) == 0
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    capsys.readouterr()
    assert main(["params", "glow", "--no-gl"]) == 2  # not visible from here
    assert "unknown effect 'glow'" in capsys.readouterr().err
    assert main(["params", "glow", "--no-gl", "--project", str(project)]) == 0
    assert "gain" not in capsys.readouterr().err
    use_project(None)
    assert main(["--project", str(project), "info", "--no-gl"]) == 0
    assert str((project / "fxlab.toml").resolve()) in capsys.readouterr().out


def test_a_broken_project_file_is_one_message(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (project / "fxlab.toml").write_text('effects = ["effects"]\ngoldne = "x"\n')
    capsys.readouterr()
    assert main(["list"]) == 2
    err = capsys.readouterr().err
    assert "fxlab.toml: 'goldne' is not a setting; did you mean 'golden'?" in err and "Traceback" not in err
    assert main(["--project", str(project / "nope"), "list"]) == 2
    assert "no such project folder" in capsys.readouterr().err

"""The real `fxlab` console script, run as a user runs it."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fxlab.effects import list_effects
from tests.helpers import REPO, run_fxlab, write_effect

pytestmark = pytest.mark.gl


def _no_traceback(text: str) -> None:
    assert "Traceback" not in text, text


def test_list_names_every_effect_with_a_description() -> None:
    res = run_fxlab("list")
    assert res.returncode == 0, res.stderr
    for name in ("lookdev", "iris"):
        line = next(ln for ln in res.stdout.splitlines() if ln.startswith(name))
        assert len(line.split(None, 1)[1]) > 10


@pytest.mark.parametrize("name", sorted(list_effects()))
def test_render_every_shipped_effect_to_a_non_blank_png(name: str, tmp_path: Path) -> None:
    out = tmp_path / f"{name}.png"
    res = run_fxlab("render", name, "--size", "96x64", "--out", str(out))
    assert res.returncode == 0, res.stderr
    img = np.asarray(Image.open(out))
    assert img.shape[:2] == (64, 96)
    assert img[..., :3].std() > 3, "blank render"


def test_unknown_effect_lists_the_available_ones() -> None:
    res = run_fxlab("render", "lookdve")
    assert res.returncode == 2
    _no_traceback(res.stderr)
    assert "lookdev" in res.stderr and "Did you mean 'lookdev'" in res.stderr


def test_effect_given_as_a_path_outside_the_repository(tmp_path: Path) -> None:
    shutil.copytree(REPO / "effects" / "lookdev", tmp_path / "mine")
    out = tmp_path / "mine.png"
    res = run_fxlab("render", str(tmp_path / "mine"), "--size", "32x32", "--out", str(out), cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert out.is_file()


def test_params_json_on_a_shader_written_by_someone_else(tmp_path: Path) -> None:
    folder = write_effect(tmp_path / "forms", {
        "effect.yaml": "passes:\n  - name: main\n    fragment: all_forms.glsl\n",
    })
    source = (REPO / "tests" / "unit" / "data" / "all_forms.glsl").read_text()
    # layout(binding)/layout(location) on uniforms need GLSL 4.3; llvmpipe offers 4.5
    (folder / "all_forms.glsl").write_text(source.replace("#version 330 core", "#version 450 core", 1))
    res = run_fxlab("params", str(folder), "--json")
    assert res.returncode == 0, res.stderr
    doc = json.loads(res.stdout)
    assert doc["note"] == ""
    params = {p["name"]: p for p in doc["params"]}
    assert "u_time" not in params and "notAUniform" not in params
    spec = params["specExp"]
    assert (spec["type"], spec["default"], spec["min"], spec["max"], spec["log"], spec["group"], spec["label"]) == (
        "float", 4000.0, 1.0, 8000.0, True, "Cornea", "Specular exponent")
    assert params["marchMode"]["widget"] == "combo" and params["marchMode"]["choices"] == ["Parallax", "Distance"]
    assert params["tint"]["widget"] == "color" and params["tint"]["default"] == [0.5, 0.5, 0.5]
    assert params["veinMap"]["widget"] == "texture" and params["veinMap"]["texture"] == "textures/veins.png"
    assert params["noiseFreq"]["group"] == "Noise" and params["noiseFreq"]["step"] == 1.0
    assert {params[n]["default"] for n in ("a", "c")} == {1.0, 2.0} and params["b"]["max"] == 5.0
    assert params["gain"]["range_inferred"] and params["gain"]["max"] == 2.0
    assert params["debugView"]["hidden"]
    # fragColor only reads specExp and wrap: the rest are reported inactive, not dropped
    assert params["specExp"]["active"] and params["wrap"]["active"]
    assert not params["gain"]["active"]
    # malformed annotations are warnings naming file:line, never a crash
    assert any("all_forms.glsl:" in w and "rnage" in w for w in doc["warnings"])


def test_compile_error_inside_an_include_names_that_files_own_line(tmp_path: Path) -> None:
    folder = write_effect(tmp_path / "broken", {
        "effect.yaml": "passes:\n  - name: main\n    fragment: main.frag\n",
        "main.frag": """
            #include "lib/shade.glsl"
            out vec4 fragColor;
            void main() { fragColor = shade(); }
        """,
        "lib/shade.glsl": """
            // helper
            vec4 shade() {
                float k = 1.0;
                return vec4(undefinedThing * k);
            }
        """,
    })
    res = run_fxlab("check", str(folder))
    assert res.returncode == 1
    _no_traceback(res.stdout + res.stderr)
    assert "lib/shade.glsl:4:" in res.stdout, res.stdout
    assert "undefinedThing" in res.stdout


def test_malformed_preset_is_refused_with_key_and_line_and_left_unchanged(tmp_path: Path) -> None:
    folder = tmp_path / "lookdev"
    shutil.copytree(REPO / "effects" / "lookdev", folder)
    bad = folder / "presets" / "bad.yaml"
    bad.parent.mkdir()
    text = "effect: lookdev\nversion: 1\nvalues:\n  baseColor: [1, 0, 0]\n  specExponnet: 12.0\n  wrap: lots\n"
    bad.write_text(text)
    before = bad.read_bytes()
    res = run_fxlab("check", str(folder), "--no-gl")
    assert res.returncode == 1
    _no_traceback(res.stdout + res.stderr)
    assert "bad.yaml:5" in res.stdout and "specExponnet" in res.stdout and "specExponent" in res.stdout
    assert "bad.yaml:6" in res.stdout and "wrap" in res.stdout
    assert bad.read_bytes() == before


def test_check_passes_on_the_shipped_effects() -> None:
    res = run_fxlab("check", "lookdev", "iris")
    assert res.returncode == 0, res.stdout + res.stderr


def test_missing_gl_names_what_to_install(tmp_path: Path) -> None:
    res = run_fxlab("render", "lookdev", "--out", str(tmp_path / "x.png"),
                    env={"__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json"), "DISPLAY": ""})
    assert res.returncode == 2
    _no_traceback(res.stderr)
    assert "apt-get install" in res.stderr and "EGL" in res.stderr


def test_render_options_time_frame_and_preset_path(tmp_path: Path) -> None:
    preset = REPO / "presets" / "lookdev" / "porcelain.yaml"
    out = tmp_path / "p.png"
    res = run_fxlab("render", "lookdev", "--preset", str(preset), "--size", "48x40", "--time", "1.5",
                    "--frame", "3", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert Image.open(out).size == (48, 40)
    res = run_fxlab("render", "lookdev", "--size", "0x4")
    assert res.returncode == 2 and "size" in res.stderr


def test_start_without_a_display_renders_the_default_effect(tmp_path: Path) -> None:
    res = run_fxlab("start", env={"DISPLAY": "", "WAYLAND_DISPLAY": ""}, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "no display" in res.stdout
    written = tmp_path / "out" / "suit.png"
    assert "wrote out/suit.png" in res.stdout and written.is_file()
    assert np.asarray(Image.open(written))[..., :3].std() > 3


def test_start_with_an_unreachable_display_falls_back_to_a_png(tmp_path: Path) -> None:
    res = run_fxlab("start", "lookdev", "--out", str(tmp_path / "x.png"), env={"DISPLAY": ":987"})
    assert res.returncode == 0, res.stderr
    _no_traceback(res.stderr)
    assert "rendering headlessly" in res.stdout and (tmp_path / "x.png").is_file()


def test_check_reports_a_bad_snapshot_block_with_its_line(tmp_path: Path) -> None:
    folder = tmp_path / "lookdev"
    shutil.copytree(REPO / "effects" / "lookdev", folder)
    yaml_path = folder / "effect.yaml"
    yaml_path.write_text(yaml_path.read_text() + "snapshot:\n  size: lots\n")
    res = run_fxlab("check", str(folder), "--no-gl")
    assert res.returncode == 1
    _no_traceback(res.stdout + res.stderr)
    assert "effect.yaml:" in res.stdout and "size" in res.stdout


def test_open_with_an_unknown_preset_fails_before_any_window(tmp_path: Path) -> None:
    # DISPLAY points nowhere: had fxlab tried to open a window first, the error would be about the display
    res = run_fxlab("open", "lookdev", "--preset", "porcelian", env={"DISPLAY": ":987"})
    assert res.returncode == 2
    _no_traceback(res.stderr)
    assert "porcelian" in res.stderr and "porcelain" in res.stderr and "display" not in res.stderr.lower()


def test_open_with_a_bad_settle_delay_says_so_before_any_window() -> None:
    # FXLAB_SETTLE_S goes through the same parser (tests/unit/test_settled.py)
    res = run_fxlab("open", "lookdev", "--settle", "soon", env={"DISPLAY": ":987"})
    assert res.returncode == 2
    _no_traceback(res.stderr)
    assert "settle delay" in res.stderr and "display" not in res.stderr.lower()

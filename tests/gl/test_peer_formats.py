"""ISF, Shadertoy and glslViewer shaders rendered on real GL, their inputs read back as numbers.

The sample shaders in tests/gl/data/peer/ are written to each format's published conventions
(ISF spec v2, Shadertoy's uniform list, glslViewer's names), each writing what it was fed.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.app.opening import open_effect
from fxlab.effects import EffectError
from fxlab.imageio import save_png
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.render import render_effect

pytestmark = pytest.mark.gl
DATA = Path(__file__).parent / "data" / "peer"


def _px(img: np.ndarray, x: float, y: float) -> np.ndarray:
    """The pixel at fractions (x, y) of the image, as floats (rgba8 scaled to 0..1)."""
    h, w = img.shape[:2]
    v = img[int(y * h), int(x * w)].astype(np.float64)
    return v / 255.0 if img.dtype == np.uint8 else v


def test_isf_inputs_and_builtins_read_back(gl_ctx: Any) -> None:
    opened = open_effect(DATA / "isf_inputs.fs")
    eff = opened.effect
    assert eff.peer_format == "isf" and eff.categories == ("Generator", "Test") and eff.credit == "fxlab tests"
    out = render_effect(eff, {"level": 0.5}, (128, 64), FrameInputs(time=2.0, frame=51), ctx=gl_ctx)
    img = out.image
    np.testing.assert_allclose(_px(img, 0.1, 0.5), [128 / 255, 64 / 255, 0.2, 51 / 255], atol=0.6 / 255)
    # level from the values, mode 1 of VALUES [0, 1, 2], steps 4 picked from VALUES [2, 4, 8], flip true
    np.testing.assert_allclose(_px(img, 0.4, 0.5), [0.5, 0.25, 0.25, 1.0], atol=0.6 / 255)
    np.testing.assert_allclose(_px(img, 0.6, 0.5), [1.0, 0.5, 0.0, 0.75], atol=0.6 / 255)
    # PASSINDEX 0, the event idle, an unbound image input is the 8x8 placeholder
    np.testing.assert_allclose(_px(img, 0.9, 0.5), [0.0, 0.0, 8 / 255, 8 / 255], atol=0.6 / 255)
    out = render_effect(eff, {"steps_choice": 2, "mode": 2}, (128, 64), ctx=gl_ctx)
    np.testing.assert_allclose(_px(out.image, 0.4, 0.5)[1:3], [0.5, 0.5], atol=0.6 / 255)


def test_isf_image_input_bound_by_value(gl_ctx: Any, tmp_path: Path) -> None:
    shutil.copy(DATA / "isf_inputs.fs", tmp_path / "x.fs")
    save_png(tmp_path / "pic.png", np.full((5, 20, 4), 255, np.uint8))
    out = render_effect(open_effect(tmp_path / "x.fs").effect, {"inputImage": "pic.png"}, (128, 64), ctx=gl_ctx)
    np.testing.assert_allclose(_px(out.image, 0.9, 0.5)[2:], [20 / 255, 5 / 255], atol=0.6 / 255)


def test_isf_passes_persistent_float_and_scaled_targets(gl_ctx: Any) -> None:
    eff = open_effect(DATA / "isf_feedback.fs").effect
    assert eff.spec.resources["accum"].format == "rgba32f" and eff.spec.resources["small"].size.factor == 0.5
    out = render_effect(eff, {"gain": 1.5}, (64, 32), frames=4, capture_pass="small", ctx=gl_ctx)
    half = out.image
    assert half.shape[:2] == (16, 32)
    # accumulated four frames of gain 1.5 in the persistent target; the half pass's RENDERSIZE is its own
    np.testing.assert_allclose(half[8, 16, :3], [6.0, 32.0, 16.0], atol=1e-4)
    final = render_effect(eff, {"gain": 1.5}, (64, 32), frames=4, ctx=gl_ctx).image
    assert abs(_px(final, 0.5, 0.5)[0] - 6.0 / 255) < 0.6 / 255


def test_isf_header_error_names_the_json_line() -> None:
    with pytest.raises(EffectError) as exc:
        open_effect(DATA / "isf_bad_header.fs")
    assert f"{DATA / 'isf_bad_header.fs'}:4: error: ISF header" in str(exc.value)


def test_shadertoy_uniforms_read_back(gl_ctx: Any) -> None:
    eff = open_effect(DATA / "toy_uniforms.glsl").effect
    assert eff.peer_format == "shadertoy"
    inputs = FrameInputs(time=3.0, frame=17, mouse=(10.0, 20.0, 30.0, 40.0))
    img = render_effect(eff, None, (128, 64), inputs, ctx=gl_ctx).image
    np.testing.assert_allclose(_px(img, 0.25, 0.5), [128 / 255, 0.3, 17 / 255, 1.0], atol=0.6 / 255)
    np.testing.assert_allclose(_px(img, 0.75, 0.5)[:3], [10 / 255, 20 / 255, 30 / 255], atol=0.6 / 255)
    assert _px(img, 0.75, 0.5)[3] == 1.0  # the Image tab's alpha is opaque, as Shadertoy shows it


def test_shadertoy_folder_buffer_reads_its_previous_frame(gl_ctx: Any) -> None:
    eff = open_effect(DATA / "toy_multi").effect
    assert [p.name for p in eff.spec.passes][0] == "bufferA"
    inputs = FrameInputs(time=1.0, time_delta=0.5, frame=0)
    buf = render_effect(eff, None, (32, 16), inputs, frames=5, capture_pass="bufferA", ctx=gl_ctx).image
    # five frames of +1 from the Common tab's stepSize(); the last frame's iTime, iFrame, iResolution.x
    np.testing.assert_allclose(buf[4, 4], [5.0, 3.0, 4.0, 32.0], atol=1e-5)
    img = render_effect(eff, None, (32, 16), inputs, frames=5, ctx=gl_ctx).image
    assert abs(_px(img, 0.5, 0.5)[0] - 5 / 255) < 0.6 / 255


def test_glslviewer_vec2_mouse_optional_sampler_and_renames(gl_ctx: Any) -> None:
    eff = open_effect(DATA / "viewer_mouse.frag").effect
    assert eff.peer_format == "glslviewer"
    assert [p.name for p in eff.params] == ["u_tex0"]  # u_delta and u_tex0Resolution are fed, not sliders
    assert any("'u_tex0' has no binding" in w for w in eff.warnings)
    assert not any("u_mouse" in w for w in eff.warnings)  # a vec2 u_mouse is fed its xy, not refused
    out = render_effect(eff, None, (128, 64), FrameInputs(time_delta=0.05, mouse=(30.0, 60.0, 1.0, 1.0)), ctx=gl_ctx)
    np.testing.assert_allclose(_px(out.image, 0.25, 0.5), [30 / 255, 60 / 255, 0.5, 8 / 255], atol=0.6 / 255)
    assert abs(_px(out.image, 0.75, 0.75)[3] - 0.75) < 2 / 255  # v_texcoord from the generated vertex stage
    assert any("placeholder" in w for w in out.warnings)


def test_glslviewer_buffer_pass_accumulates(gl_ctx: Any) -> None:
    eff = open_effect(DATA / "viewer_buffers.frag").effect
    buf = render_effect(eff, None, (32, 16), FrameInputs(time=2.0), frames=3, capture_pass="buffer_0",
                        ctx=gl_ctx).image  # fmt: skip
    np.testing.assert_allclose(buf[8, 8], [3.0, 2.0 + 2 / 60, 32.0, 16.0], atol=1e-4)


def test_glslviewer_es300_source_compiles_on_desktop_gl(gl_ctx: Any) -> None:
    eff = open_effect(DATA / "viewer_es300.frag").effect
    img = render_effect(eff, None, (32, 32), FrameInputs(mouse=(0.0, 0.0, 51.0, 0.0)), ctx=gl_ctx).image
    np.testing.assert_allclose(_px(img, 0.75, 0.25)[:3], [0.75 + 1 / 64, 0.25 + 1 / 64, 0.2], atol=1 / 255)


def test_a_compile_error_names_the_users_file_and_line(gl_ctx: Any, tmp_path: Path) -> None:
    (tmp_path / "typo.glsl").write_text("// line 1\nvoid mainImage(out vec4 c, in vec2 p) {\n"
                                        "    c = vec4(p, undefinedThing, 1.0);\n}\n")  # fmt: skip
    with pytest.raises(Exception) as exc:
        render_effect(open_effect(tmp_path / "typo.glsl").effect, None, (8, 8), ctx=gl_ctx)
    assert f"{tmp_path / 'typo.glsl'}:3: error" in str(exc.value) and "undefinedThing" in str(exc.value)


def test_shadertoy_tabs_date_time_delta_and_channel_resolution(gl_ctx: Any) -> None:
    eff = open_effect(DATA / "toy_multi").effect
    inputs = FrameInputs(time=1.0, time_delta=0.25)
    b = render_effect(eff, None, (32, 16), inputs, frames=2, capture_pass="bufferB", ctx=gl_ctx).image
    assert 2024 <= b[3, 3, 0] <= 2200  # this year, local time
    np.testing.assert_allclose(b[3, 3, 1:], [0.25, 32.0, 2.0], atol=1e-5)  # Buffer A this frame: 2 steps


def test_isf_imported_image_by_pixel_and_normalised_coordinate(gl_ctx: Any) -> None:
    eff = open_effect(DATA / "isf_imported" / "isf_imported.fs").effect
    assert eff.spec.resources["ramp"].file == ("ramp.png",)
    img = render_effect(eff, None, (16, 16), ctx=gl_ctx).image
    np.testing.assert_allclose(_px(img, 0.5, 0.5), [170 / 255, 255 / 255, 4 / 255, 1 / 255], atol=1 / 255)


def test_a_lifted_shadertoy_shader_opens_with_sliders_and_renders_the_same(gl_ctx: Any, tmp_path: Path) -> None:
    from fxlab.cli import main

    lifted = tmp_path / "rings_lifted.glsl"
    assert main(["lift", str(DATA / "toy_rings.glsl"), "--out", str(lifted)]) == 0
    eff = open_effect(lifted).effect
    sliders = [p.name for p in eff.params if not p.glsl.is_sampler]
    assert len(sliders) >= 5
    inputs = FrameInputs(time=1.0)
    a = render_effect(open_effect(DATA / "toy_rings.glsl").effect, None, (64, 36), inputs, ctx=gl_ctx).image
    b = render_effect(eff, None, (64, 36), inputs, ctx=gl_ctx).image
    assert a.std() > 10 and np.array_equal(a, b)


def test_export_to_isf_round_trips_pixel_identical_with_the_presets_values(gl_ctx: Any, tmp_path: Path) -> None:
    import json

    from fxlab.cli import main

    preset = tmp_path / "wide.yaml"
    preset.write_text("effect: glow\nversion: 1\nvalues:\n  radius: 0.6\n  shape: Round\n"
                      "  tint: [0.2, 0.9, 0.4, 1.0]\n")
    out = tmp_path / "glow.fs"
    assert main(["export", str(DATA / "glow"), "--preset", str(preset), "--to", "isf", "--out", str(out)]) == 0
    header = json.loads(out.read_text().split("*/", 1)[0][2:])
    types = {i["NAME"]: (i["TYPE"], i.get("DEFAULT")) for i in header["INPUTS"]}
    assert types == {"radius": ("float", 0.6), "shape": ("long", 0), "pulse": ("bool", True),
                     "tint": ("color", [0.2, 0.9, 0.4, 1.0]), "center": ("point2D", [0.5, 0.5])}  # fmt: skip
    inputs = FrameInputs(time=1.0)
    values = {"radius": 0.6, "shape": 0, "tint": (0.2, 0.9, 0.4, 1.0)}
    a = render_effect(open_effect(DATA / "glow").effect, values, (48, 48), inputs, ctx=gl_ctx).image
    b = render_effect(open_effect(out).effect, None, (48, 48), inputs, ctx=gl_ctx).image
    assert a.std() > 10 and np.array_equal(a, b)


def test_export_to_isf_refuses_what_isf_cannot_hold(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from fxlab.cli import main

    out = tmp_path / "lookdev.fs"
    assert main(["export", "lookdev", "--to", "isf", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "built-in 'u_viewInverse' has no ISF counterpart" in err and "'baseColor' (vec3)" in err
    assert not out.exists()

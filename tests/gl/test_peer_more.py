"""Peer-format cases found in real corpora: ISF whose every pass has a TARGET, includes from a sibling
folder, ISF vertex shaders, momentary events. Small shaders written here to the published specs."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.app.opening import open_effect
from fxlab.effects import EffectError
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.render import render_effect

pytestmark = pytest.mark.gl


def _px(img: np.ndarray, x: float, y: float) -> np.ndarray:
    h, w = img.shape[:2]
    v = img[int(y * h), int(x * w)].astype(np.float64)
    return v / 255.0 if img.dtype == np.uint8 else v


ALL_TARGETS = """/*{
  "ISFVSN": "2",
  "INPUTS": [{"NAME": "level", "TYPE": "float", "MIN": 0.0, "MAX": 1.0, "DEFAULT": 0.25}],
  "PASSES": [{"TARGET": "first"}, {"TARGET": "second", "WIDTH": "floor($WIDTH/2.0)", "HEIGHT": "floor($HEIGHT/2.0)"}]
}*/
void main() {
    if (PASSINDEX == 0) gl_FragColor = vec4(level, 0.0, 0.0, 1.0);
    else gl_FragColor = IMG_NORM_PIXEL(first, isf_FragNormCoord) + vec4(0.0, isf_FragNormCoord.x, 0.5, 0.0);
}
"""


def test_isf_last_pass_with_a_target_is_what_shows(gl_ctx: Any, tmp_path: Path) -> None:
    # ISF spec: the output is what the last pass renders, TARGET or not (Vidvox's Bloom, Edge Blur...)
    (tmp_path / "t.fs").write_text(ALL_TARGETS)
    eff = open_effect(tmp_path / "t.fs").effect
    assert [p.name for p in eff.spec.passes][-1] == "show"
    img = render_effect(eff, {"level": 0.5}, (64, 64), ctx=gl_ctx).image
    np.testing.assert_allclose(_px(img, 0.25, 0.5)[[0, 2, 3]], [0.5, 0.5, 1.0], atol=1 / 255)
    # the half-size target is stretched over the whole output, its gradient across it
    assert _px(img, 0.1, 0.5)[1] < 0.2 < 0.8 < _px(img, 0.9, 0.5)[1]


def test_an_include_from_a_sibling_folder_the_file_names_is_read(gl_ctx: Any, tmp_path: Path) -> None:
    (tmp_path / "lib").mkdir()
    (tmp_path / "examples").mkdir()
    (tmp_path / "lib" / "half.glsl").write_text("float half_of(float x) { return x * 0.5; }\n")
    (tmp_path / "private").mkdir()
    (tmp_path / "private" / "p.glsl").write_text("float secret() { return 1.0; }\n")
    shader = tmp_path / "examples" / "uses_lib.frag"
    shader.write_text('uniform vec2 u_resolution;\n#include "../lib/half.glsl"\n'
                      "void main() { gl_FragColor = vec4(half_of(1.0), 0.0, 0.0, 1.0); }\n")  # fmt: skip
    img = render_effect(open_effect(shader).effect, None, (16, 16), ctx=gl_ctx).image
    assert _px(img, 0.5, 0.5)[0] == pytest.approx(0.5, abs=1 / 255)
    # only the folders the shader itself names open: an include inside the library reaching further is refused
    (tmp_path / "lib" / "half.glsl").write_text('#include "../private/p.glsl"\nfloat half_of(float x) { return x; }\n')
    with pytest.raises(EffectError) as err:
        render_effect(open_effect(shader).effect, None, (16, 16), ctx=gl_ctx)
    assert "outside the folders" in str(err.value)


def _corpus_tool() -> Any:
    import importlib.util

    script = Path(__file__).resolve().parents[2] / "tools" / "peer_corpus.py"
    spec = importlib.util.spec_from_file_location("fxlab_tool_peer_corpus", script)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_corpus_tool_counts_shares_and_failure_classes(gl_ctx: Any, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    isf = tmp_path / "isf"
    isf.mkdir()
    (isf / "ok.fs").write_text(ALL_TARGETS)
    (isf / "filter.fs").write_text('/*{"INPUTS": [{"NAME": "inputImage", "TYPE": "image"},'
                                   '{"NAME": "amt", "TYPE": "float", "LABEL": "Amount", "DEFAULT": 0.5}]}*/\n'
                                   "void main() { gl_FragColor = IMG_THIS_PIXEL(inputImage) * amt; }\n")  # fmt: skip
    (isf / "flat.fs").write_text('/*{"INPUTS": []}*/\nvoid main() { gl_FragColor = vec4(0.2); }\n')
    (isf / "broken.fs").write_text('/*{"INPUTS": []}*/\nvoid main() { gl_FragColor = nope; }\n')
    toy = tmp_path / "shadertoy"
    toy.mkdir()
    (toy / "t.glsl").write_text("void mainImage(out vec4 c, in vec2 p) { c = vec4(p / iResolution.xy, 0.0, 1.0); }\n")
    assert _corpus_tool().main([str(tmp_path), "--size", "32"]) == 0
    out = capsys.readouterr().out
    assert "isf: 4 files; check 3/4 (75%); render non-blank 2/4 (50%); check + non-blank + inputs right 2/4" in out
    assert "  1 x check: `nope' undeclared  [broken.fs]" in out
    assert "1 x blank: render is one colour" in out
    assert "shadertoy: 1 files; check 1/1 (100%); render non-blank 1/1 (100%)" in out


VS_PAIR_FS = """/*{
  "ISFVSN": "2",
  "INPUTS": [{"NAME": "shift", "TYPE": "float", "MIN": 0.0, "MAX": 1.0, "DEFAULT": 0.25}],
  "PASSES": [{"TARGET": "a"}, {}]
}*/
varying vec2 shifted;
varying float pass_seen;
void main() { gl_FragColor = vec4(shifted, pass_seen, 1.0); }
"""
VS_PAIR_VS = """varying vec2 shifted;
varying float pass_seen;
void main() {
    isf_vertShaderInit();
    shifted = vec2(isf_FragNormCoord.x * 0.5 + shift, isf_FragNormCoord.y);
    pass_seen = float(PASSINDEX) * 0.5;
}
"""


def test_isf_vertex_shader_pair_feeds_its_varyings(gl_ctx: Any, tmp_path: Path) -> None:
    # ISF spec v2: X.vs beside X.fs is the vertex stage; it calls isf_vertShaderInit() and may read inputs
    (tmp_path / "pair.fs").write_text(VS_PAIR_FS)
    (tmp_path / "pair.vs").write_text(VS_PAIR_VS)
    eff = open_effect(tmp_path / "pair.fs").effect
    assert not any(".vs" in w for w in eff.warnings)
    img = render_effect(eff, {"shift": 0.25}, (64, 64), ctx=gl_ctx).image
    for x, y in ((0.2, 0.3), (0.7, 0.9)):
        xc, yc = (int(x * 64) + 0.5) / 64, (int(y * 64) + 0.5) / 64
        np.testing.assert_allclose(_px(img, x, y)[:3], [xc * 0.5 + 0.25, yc, 0.5], atol=1 / 255)
    a = render_effect(eff, {"shift": 0.0}, (64, 64), capture_pass="a", ctx=gl_ctx).image
    assert _px(a, 0.5, 0.5)[2] == pytest.approx(0.0, abs=1 / 255)  # PASSINDEX 0 in the vertex stage too


def test_an_isf_event_exports_back_as_an_event(tmp_path: Path) -> None:
    import json

    from fxlab.cli import main

    src = tmp_path / "ev.fs"
    src.write_text('/*{"ISFVSN": "2", "INPUTS": [{"NAME": "kick", "TYPE": "event"},'
                   '{"NAME": "on", "TYPE": "bool", "DEFAULT": true}]}*/\n'
                   "void main() { gl_FragColor = vec4(kick ? 1.0 : 0.0, on ? 1.0 : 0.0, 0.0, 1.0); }\n")  # fmt: skip
    out = tmp_path / "back.fs"
    assert main(["export", str(src), "--to", "isf", "--out", str(out)]) == 0
    header = json.loads(out.read_text().split("*/", 1)[0][2:])
    assert {i["NAME"]: i["TYPE"] for i in header["INPUTS"]} == {"kick": "event", "on": "bool"}


AUDIO_FS = """/*{"ISFVSN": "2", "INPUTS": [{"NAME": "spec", "TYPE": "audioFFT"}, {"NAME": "wav", "TYPE": "audio"}]}*/
void main() {
    float x = floor(gl_FragCoord.x);
    gl_FragColor = vec4(IMG_PIXEL(spec, vec2(x + 0.5, gl_FragCoord.y)).r,
                        IMG_PIXEL(wav, vec2(x * 2.0 + 0.5, gl_FragCoord.y)).r, 0.0, 1.0);
}
"""


def _write_wav(path: Path, left: np.ndarray, right: np.ndarray, rate: int) -> np.ndarray:
    import wave

    pcm = np.round(np.stack([left, right], axis=1) * 32767.0).astype("<i2")
    with wave.open(str(path), "wb") as w:
        w.setnchannels(2)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(pcm.tobytes())
    return pcm.astype(np.float64) / 32768.0


def test_isf_audio_inputs_are_fed_from_a_wav_file_or_silence(gl_ctx: Any, tmp_path: Path) -> None:
    # ISF spec v2: audio is an image of samples, audioFFT of magnitudes, one row per channel
    rate, t = 44100, 0.5
    n = np.arange(rate)
    freq = 12 * rate / 512  # the centre of FFT bin 12 of a 512-sample window
    samples = _write_wav(tmp_path / "tone.wav", 0.5 * np.sin(2 * np.pi * freq * n / rate), np.zeros(rate), rate)
    (tmp_path / "a.fs").write_text(AUDIO_FS)
    eff = open_effect(tmp_path / "a.fs").effect
    assert {p.name: p.audio for p in eff.params} == {"spec": "fft", "wav": "wave"}
    out = render_effect(eff, {"spec": "tone.wav", "wav": "tone.wav"}, (256, 2), FrameInputs(time=t), ctx=gl_ctx)
    img = out.image.astype(np.float64) / 255.0
    assert not out.warnings
    left, right = img[0], img[1]
    assert int(np.argmax(left[:, 0])) == 12 and left[12, 0] == pytest.approx(0.5, abs=0.02)
    assert right[:, 0].max() < 1 / 255  # the silent channel has no spectrum
    end = int(round(t * rate))
    expected = 0.5 + 0.5 * samples[end - 512 : end : 2, 0]
    np.testing.assert_allclose(left[:, 1], expected, atol=1 / 255)
    np.testing.assert_allclose(right[:, 1], 0.5, atol=1 / 255)
    later = render_effect(eff, {"spec": "tone.wav", "wav": "tone.wav"}, (256, 2), FrameInputs(time=t + 0.01),
                          ctx=gl_ctx).image  # fmt: skip
    assert np.abs(later[0, :, 1].astype(float) - left[:, 1] * 255).max() > 20  # the window moves with time
    silent = render_effect(eff, None, (256, 2), FrameInputs(time=t), ctx=gl_ctx)
    np.testing.assert_allclose(silent.image[..., :2].astype(float) / 255.0, np.broadcast_to([0.0, 0.5], (2, 256, 2)),
                               atol=1 / 255)  # fmt: skip
    assert not silent.warnings


CAPPED = """float rand(vec2 co) { return fract(sin(dot(co, vec2(12.9898, 78.233))) * 43758.5453); }
void mainImage(out vec4 c, in vec2 f) {
    vec2 uv = f / iResolution.xy;
    float faint = 0.0001 * uv.x + 0.0002 * uv.y + 0.0003;
    float strong = uv.x * 0.9 + 0.05;
    c = vec4(strong, uv.y * 0.6, rand(floor(f / 8.0)) * 0.3 + faint, 1.0);
}
"""


def test_lift_caps_by_visual_effect_and_renders_bit_identically(gl_ctx: Any, tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    from fxlab.cli import main

    src, out = tmp_path / "toy.glsl", tmp_path / "lifted.glsl"
    src.write_text(CAPPED)
    assert main(["lift", str(src), "--max", "3", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "8 literals; kept the 3 with the largest visual effect" in err and "hash noise" in err
    assert "renders identically at the defaults" in err
    lifted = {p.name: p.default for p in open_effect(out).effect.params if p.type == "float"}
    assert sorted(lifted.values()) == pytest.approx([0.6, 0.9, 8.0])  # the faint offsets stay literals
    for size, t in (((64, 40), 2.0), ((33, 17), 0.25)):
        a = render_effect(open_effect(src).effect, None, size, FrameInputs(time=t), ctx=gl_ctx).image
        b = render_effect(open_effect(out).effect, None, size, FrameInputs(time=t), ctx=gl_ctx).image
        assert a.std() > 10 and np.array_equal(a, b)


def test_lift_leaves_alone_the_literals_whose_uniform_changes_pixels(gl_ctx: Any, tmp_path: Path) -> None:
    # a uniform can change pixels where the constant did not (no folding or fused multiply-add); the
    # bisection finds which: here a lift variant whose uniform 2 is made to change the image stands in
    from fxlab.lift import lift_source
    from fxlab.lift.check import identical_subset

    text = "void mainImage(out vec4 c, in vec2 f) { c = vec4(0.2, 0.3, 0.4, 1.0) * 0.7 + 0.05 * f.x + 0.25; }\n"
    src = tmp_path / "toy.glsl"
    src.write_text(text)

    def relift(only: list[int], why: dict[int, str] | None = None) -> Any:
        result = lift_source(text, src.name, only=only, why=why)
        if 2 in only:
            result.text = result.text.replace("* f.x", "* f.x * 1.5")
        return result

    assert len(lift_source(text).lifted) == 4
    assert identical_subset(src, text, [0, 1, 2, 3], relift) == ([0, 1, 3], [2])


SECTIONED = """// ==== Common (common) ====
float step_size() { return 0.125; }

// ==== Buffer A (buffer) ====
void mainImage(out vec4 c, in vec2 f) {
    c = texture(iChannel0, f / iResolution.xy) + vec4(step_size(), 0.0, 0.0, 0.0);
}

// ==== Image (image) ====
void mainImage(out vec4 c, in vec2 f) {
    vec2 uv = f / iResolution.xy;
    float count = texture(iChannel0, uv).r;
    float mine = texture(iChannel1, uv).g;
    float key = texture(iChannel2, vec2(65.5 / 256.0, 0.25)).r;
    vec3 side = texture(iChannel3, vec3(1.0, 0.0, 0.0)).rgb;
    c = vec4(count, min(mine + 0.25, 1.0), key + side.r * 0.5, 1.0);
}
"""


def test_shadertoy_sections_in_one_file_and_declared_channels(gl_ctx: Any, tmp_path: Path) -> None:
    import json

    from fxlab.imageio import save_png

    src = tmp_path / "toy.glsl"
    src.write_text(SECTIONED)
    n = 4
    cross = np.zeros((3 * n, 4 * n, 4), np.uint8)  # top-down, as in the file: +X at row 1, column 2
    cross[..., 3] = 255
    cross[n : 2 * n, 2 * n : 3 * n, 0] = 255
    save_png(tmp_path / "sky.png", cross[::-1])
    (tmp_path / "toy.channels.json").write_text(json.dumps(
        {"image": {"iChannel1": "self", "iChannel2": "keyboard", "iChannel3": {"cube": "sky.png"}}}))  # fmt: skip
    opened = open_effect(src)
    eff = opened.effect
    assert any("keyboard" in w for w in eff.warnings)
    img = render_effect(eff, None, (16, 16), frames=3, ctx=gl_ctx).image.astype(np.float64) / 255.0
    # Buffer A read itself (the default: iChannel0 is Buffer A) three times, with Common's step;
    # the Image read its own previous frame (0.25 a frame), a blank keyboard and the cube's +X face
    np.testing.assert_allclose(img[8, 8, :3], [0.375, 0.75, 0.5], atol=1 / 255)
    (tmp_path / "toy.channels.json").write_text('{"image": {"iChannel7": "self"}}')
    with pytest.raises(EffectError, match="not iChannel0..iChannel3"):
        open_effect(src)


MODEL_FRAG = """#ifdef GL_ES
precision mediump float;
#endif
uniform vec3 u_light;
uniform vec3 u_camera;
varying vec4 v_position;
#ifdef MODEL_VERTEX_NORMAL
varying vec3 v_normal;
#endif
void main() {
    vec3 n = vec3(0.0);
#ifdef MODEL_VERTEX_NORMAL
    n = normalize(v_normal);
#endif
    float facing = dot(n, normalize(u_camera - v_position.xyz));
    gl_FragColor = vec4(facing, length(u_light) / 16.0, 0.0, 1.0);
}
"""
MODEL_VERT = """attribute vec4 a_position;
attribute vec3 a_normal;
uniform mat4 u_modelViewProjectionMatrix;
uniform mat4 u_modelMatrix;
varying vec4 v_position;
varying vec3 v_normal;
void main() {
    v_position = u_modelMatrix * a_position;
    v_normal = a_normal;
    gl_Position = u_modelViewProjectionMatrix * a_position;
}
"""


@pytest.mark.parametrize("with_vert", [False, True], ids=["default-vertex", "own-vert"])
def test_glslviewer_model_shader_draws_a_default_sphere(gl_ctx: Any, tmp_path: Path, with_vert: bool) -> None:
    # glslViewer: a shader reading v_normal / MODEL_VERTEX_* shades a model; fxlab's default model is a sphere
    (tmp_path / "m.frag").write_text(MODEL_FRAG)
    if with_vert:
        (tmp_path / "m.vert").write_text(MODEL_VERT)
    eff = open_effect(tmp_path / "m.frag").effect
    light = next(p for p in eff.params if p.name == "u_light")
    assert light.group == "Light" and light.default == pytest.approx((4.0, 6.0, 8.0))
    img = render_effect(eff, {"u_light": (0.0, 0.0, 8.0)}, (64, 64), ctx=gl_ctx).image.astype(np.float64) / 255
    assert img[32, 32, 0] > 0.95 and img[32, 32, 1] == pytest.approx(0.5, abs=1 / 255)  # faces the camera
    assert img[1, 1, :3].max() == 0.0  # the background around the sphere
    rim = img[32, :, 0][img[32, :, 3] > 0]
    assert rim.min() < 0.5 < rim.max()  # normals turn away towards the silhouette


def test_a_shadertoy_file_with_its_own_main_binding_opens(gl_ctx: Any, tmp_path: Path) -> None:
    # tools that run Shadertoy code elsewhere append `out vec4 fragColor; void main() { mainImage(..); }`
    src = tmp_path / "own.glsl"
    src.write_text("void mainImage(out vec4 c, in vec2 f) { c = vec4(0.25, f.x / iResolution.x, 0.0, 1.0); }\n"
                   "// a binding\nout vec4 fragColor; void main() { mainImage(fragColor, gl_FragCoord.xy); }\n"
                   "int after_it = 1; void nope() { int x = after_it; }\n")  # fmt: skip
    img = render_effect(open_effect(src).effect, None, (16, 4), ctx=gl_ctx).image
    assert _px(img, 0.0, 0.5)[0] == pytest.approx(0.25, abs=1 / 255) and _px(img, 0.9, 0.5)[1] > 0.85
